# @package _global_
# FARSA's Khepera example: 8 IR sensors, two wheels.
defaults:
  - /robot: khepera
  - /task: discrimination
  - override /engine: kinematic2d   # engine=dynamic for MuJoCo physics
  - _self_

task:
  sensors:
    - {name: infrared, sites: [ir0, ir1, ir2, ir3, ir4, ir5, ir6, ir7], range: 0.05, saturation: 0.005,
       noise: {kind: uniform, amount: 0.05}}
  actuators:
    - {name: wheels, max_speed: 0.1}
