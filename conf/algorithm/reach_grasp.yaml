# The paper's GA for the grasp experiment: as for reaching, for 2000 generations
defaults:
  - /schema/algorithm/steady_state@_here_
  - _self_

name: steady_state
generations: 2000
parents: 20
mutation_rate: 0.05
weight_range: 5.0
