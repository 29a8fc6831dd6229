# The marxbot (dimensions and their sources: robots/marxbot/README.md)
defaults:
  - /schema/robot/marxbot@_here_
  - _self_

name: marxbot
base_pos: [0.0, 0.0, 0.0]
colour: null  # rgba of the body; null: the robot's own
