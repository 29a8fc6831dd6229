# MuJoCo physics on a GPU through MuJoCo Warp (pip install -e ".[gpu]"); float32, so final results come from engine=dynamic
defaults:
  - /schema/engine/warp@_here_
  - _self_

name: warp
timestep: 0.005
substeps: null
threads: 0       # unused: the device runs every world
integrator: implicitfast
cone: elliptic
impratio: 10.0
device: null     # null: the first CUDA GPU; cpu: warp's CPU backend (slow; for checks)
nconmax: null
njmax: null
deterministic: true   # MuJoCo Warp's DeterminismType.ALL: one GPU repeats its own results
