# MAP-Elites through pyribs: a grid archive of cells x cells over the task's two behaviour
# descriptors, filled by Gaussian emitters around its elites (2 x 20 genomes a generation)
defaults:
  - /schema/algorithm/map_elites@_here_
  - _self_

name: map_elites
generations: 1000
cells: 10
emitters: 2
batch_size: 20
sigma: 0.5
candidates: 20
weight_range: 5.0
