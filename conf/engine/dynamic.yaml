# MuJoCo physics, every individual x trial stepped together in mujoco.batch.Batch
defaults:
  - /schema/engine/dynamic@_here_
  - _self_

name: dynamic
timestep: 0.005  # s; must divide the task's control period
substeps: null   # physics steps per control step; set, it gives the timestep (e.g. 6: 50/6 ms for the grasp)
threads: 0       # 0: all cores
integrator: implicitfast
cone: elliptic
impratio: 10.0
persistent: true  # one MjData per simulation: steps start from the positions the last one computed (faster, more memory)
