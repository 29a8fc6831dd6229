# Novelty search: 40 parents, 40 children a generation, selected for behaving unlike the
# others (or, objectives: novelty_fitness, Pareto-ranked on novelty and fitness)
defaults:
  - /schema/algorithm/novelty@_here_
  - _self_

name: novelty
generations: 1000
population: 40
neighbours: 15
archive_add: 4
sigma: 0.5
objectives: novelty
cells: 10
candidates: 20
weight_range: 5.0
