# FARSA's steady-state GA: 20 parents + 20 offspring, 8-bit genes, 5 % bit flips
defaults:
  - /schema/algorithm/steady_state@_here_
  - _self_

name: steady_state
generations: 5000
parents: 20
mutation_rate: 0.05
weight_range: 5.0
