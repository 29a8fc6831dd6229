# The khepera (dimensions and their sources: robots/khepera/README.md)
defaults:
  - /schema/robot/khepera@_here_
  - _self_

name: khepera
base_pos: [0.0, 0.0, 0.0]
colour: null  # rgba of the body; null: the robot's own
