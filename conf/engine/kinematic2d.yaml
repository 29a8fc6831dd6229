# Differential-drive kinematics on a flat floor: no dynamics, circle collisions, IR by ray casts
defaults:
  - /schema/engine/kinematic2d@_here_
  - _self_

name: kinematic2d
timestep: 0.05  # s, the longest substep (arcs are exact: it only paces the collision checks)
threads: 0      # 0: all cores
