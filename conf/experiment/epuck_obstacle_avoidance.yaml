# @package _global_
# Floreano & Mondada's obstacle avoidance on an e-puck: 8 IR sensors, wheel encoders, two wheels.
defaults:
  - /robot: epuck
  - /task: obstacle_avoidance
  - override /engine: kinematic2d   # engine=dynamic for MuJoCo physics
  - _self_

task:
  sensors:
    - {name: infrared, sites: [ir0, ir1, ir2, ir3, ir4, ir5, ir6, ir7], range: 0.04, saturation: 0.005,
       noise: {kind: gaussian, amount: 0.02}}
    - {name: wheel_speed, max_speed: 0.13}   # the encoders: what the wheels really did last step
  actuators:
    - {name: wheels, max_speed: 0.13}   # the e-puck's top speed, about 13 cm/s
