# NSGA-II (Deb et al. 2002) over the task's objectives (Task.objectives), pymoo's SBX,
# polynomial mutation, non-dominated sorting and crowding; 40 parents and 40 children a generation
defaults:
  - /schema/algorithm/nsga2@_here_
  - _self_

name: nsga2
generations: 1000
population: 40
crossover_rate: 0.9
crossover_eta: 15.0
mutation_eta: 20.0
weight_range: 5.0
