# Ideal servos and batched forward kinematics: no dynamics, no contacts (reach only)
defaults:
  - /schema/engine/kinematic@_here_
  - _self_

name: kinematic
threads: 0  # 0: all cores
fused: true  # each trial in one compiled loop where every part has a kernel (reach); false: the step loop
