# xNES (Glasmachers et al. 2010) as in FARSA's Evoga: population 4 + floor(3 ln d), the paper's
# learning rates (0: automatic), a full covariance from sigma0 = 1 around 0
defaults:
  - /schema/algorithm/xnes@_here_
  - _self_

name: xnes
generations: 1000
population: 0
sigma0: 1.0
centre_rate: 1.0
scale_rate: 0.0
weight_range: 5.0
