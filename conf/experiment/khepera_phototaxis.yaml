# @package _global_
# FARSA's Khepera goes to the lamp: 8 IR and 8 light sensors on the same sites, two wheels.
defaults:
  - /robot: khepera
  - /task: phototaxis
  - override /engine: kinematic2d   # engine=dynamic for MuJoCo physics
  - _self_

task:
  sensors:
    - {name: infrared, sites: [ir0, ir1, ir2, ir3, ir4, ir5, ir6, ir7], range: 0.05, saturation: 0.005,
       noise: {kind: uniform, amount: 0.05}}
    - {name: light, sites: [ir0, ir1, ir2, ir3, ir4, ir5, ir6, ir7], half_distance: 0.3,
       noise: {kind: uniform, amount: 0.05}}
  actuators:
    - {name: wheels, max_speed: 0.1}
