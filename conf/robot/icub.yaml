# The iCub upper body, derived from the official icub-models URDF (CC BY-SA 4.0).
defaults:
  - /schema/robot/icub@_here_
  - _self_

name: icub
urdf_model: iCubGenova01
right_hand: true  # five fingers from primitives (robots/icub/hand.py)
base_pos: [0.0, 0.0, 0.0]
# start posture, degrees; a joint no actuator drives is welded here
posture:
  r_shoulder_pitch: -30.0
  r_shoulder_roll: 30.0
  r_elbow: 45.0
