# Ideal servos and batched forward kinematics: no dynamics, no contacts (reach only)
defaults:
  - kinematic_schema
  - _self_

name: kinematic
