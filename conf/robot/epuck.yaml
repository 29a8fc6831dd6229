# The epuck (dimensions and their sources: robots/epuck/README.md)
defaults:
  - /schema/robot/epuck@_here_
  - _self_

name: epuck
base_pos: [0.0, 0.0, 0.0]
colour: null  # rgba of the body; null: the robot's own
