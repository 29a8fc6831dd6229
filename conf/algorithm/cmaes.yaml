# CMA-ES through pycma, real genomes bounded to [-weight_range, weight_range]
defaults:
  - /schema/algorithm/cmaes@_here_
  - _self_

name: cmaes
generations: 1000
population: 40
sigma0: 1.0
diagonal: false  # true: separable CMA-ES, a diagonal covariance (faster for many parameters)
weight_range: 5.0
