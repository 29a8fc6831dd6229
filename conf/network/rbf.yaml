# sensors -> Gaussian RBF units (evolved centres and widths) -> logistic motors
defaults:
  - /schema/network/rbf@_here_
  - _self_

name: rbf
units: 8
centres: evolved  # evolved | fixed (drawn uniform in [0, 1] from seed)
widths: evolved  # evolved | fixed (width)
width: 0.5
seed: 0
clamp: null
