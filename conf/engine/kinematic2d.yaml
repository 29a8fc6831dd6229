# Differential-drive kinematics on a flat floor: no dynamics, circle collisions, IR by ray casts
defaults:
  - /schema/engine/kinematic2d@_here_
  - _self_

name: kinematic2d
timestep: 0.02  # s; must divide the task's control period (arcs are exact: it only paces collisions)
threads: 0      # 0: all cores
