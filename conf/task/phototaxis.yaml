# FARSA's Khepera phototaxis: go to the lamp and stay under it, avoiding the walls.
defaults:
  - /schema/task/phototaxis@_here_
  - override /engine@_global_.engine: kinematic2d   # engine=dynamic for MuJoCo physics
  - _self_

name: phototaxis
control_hz: 10.0
duration_s: 30.0       # 300 steps of 100 ms
trials: 8
post_evaluation_trials: 20
arena_side: 0.6
near: 0.1              # m from the lamp's foot
lamps: [[0.2, 0.2, 0.05]]
sensors:
  - {name: infrared, sites: [ir0, ir1, ir2, ir3, ir4, ir5, ir6, ir7], range: 0.05, saturation: 0.005,
     noise: {kind: uniform, amount: 0.05}}
  - {name: light, sites: [ir0, ir1, ir2, ir3, ir4, ir5, ir6, ir7], half_distance: 0.3,
     noise: {kind: uniform, amount: 0.05}}
actuators:
  - {name: wheels, max_speed: 0.1}
