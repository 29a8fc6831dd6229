# The iCub upper body, derived from the official icub-models URDF (CC BY-SA 4.0).
defaults:
  - /schema/robot/icub@_here_
  - _self_

name: icub
urdf_model: iCubGenova01
right_hand: true  # five fingers from primitives (robots/icub/hand.py)
hull_links: [r_forearm, r_wrist_1]  # links that collide as their mesh's convex hull; []: fitted capsules (the pinch model's)
hand_friction: [1.5, 0.02, 0.0001]  # sliding, torsional, rolling; the hand's geoms have priority: this rules their contacts
link_friction: [1.0, 0.005, 0.0001]  # every other link's (MuJoCo's default)
base_pos: [0.0, 0.0, 0.0]
# start posture, degrees; a joint no actuator drives is welded here
posture:
  r_shoulder_pitch: -30.0
  r_shoulder_roll: 30.0
  r_elbow: 45.0
