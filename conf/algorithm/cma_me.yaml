# CMA-ME through pyribs: the grid archive of map_elites (cells x cells over the task's two
# behaviour descriptors), filled by CMA-ES improvement emitters (2 x 20 genomes a generation)
defaults:
  - /schema/algorithm/cma_me@_here_
  - _self_

name: cma_me
generations: 1000
cells: 10
emitters: 2
batch_size: 20
sigma: 1.5  # each CMA-ES's first step: at 0.5 they stayed near their start (docs/concepts/algorithms.md)
candidates: 20
weight_range: 5.0
