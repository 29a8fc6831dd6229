# FARSA's steady-state GA as Evoga runs it: 20 parents + 20 offspring, 8-bit genes, bit flips
# from 50 % falling by 1 % per generation to 5 %, a parent's fitness the mean of its lifetime.
# The GA of farsa before December 2026: average_parent_fitness=false initial_mutation_rate=0.05
defaults:
  - /schema/algorithm/steady_state@_here_
  - _self_

name: steady_state
generations: 5000
parents: 20
mutation_rate: 0.05
initial_mutation_rate: 0.5
mutation_decay: 0.01
average_parent_fitness: true
weight_range: 5.0
