# Evoga's generational GA: the best 20 of 100 each make 5 mutated copies (truncation selection),
# 8-bit genes, bit flips at 5 %; elitism keeps the best one unmutated
defaults:
  - /schema/algorithm/generational@_here_
  - _self_

name: generational
generations: 1000
parents: 20
offspring: 5
mutation_rate: 0.05
elitism: false
weight_range: 5.0
