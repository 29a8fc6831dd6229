# Floreano & Mondada (1994): move fast and straight, away from obstacles (an e-puck).
defaults:
  - /schema/task/obstacle_avoidance@_here_
  - override /engine@_global_.engine: kinematic2d   # engine=dynamic for MuJoCo physics
  - _self_

name: obstacle_avoidance
control_hz: 10.0
duration_s: 30.0
trials: 4
post_evaluation_trials: 10
arena_side: 0.8
obstacles: 4
obstacle_radius: 0.04
sensors:
  - {name: infrared, sites: [ir0, ir1, ir2, ir3, ir4, ir5, ir6, ir7], range: 0.04, saturation: 0.005,
     noise: {kind: gaussian, amount: 0.02}}
  - {name: wheel_speed, max_speed: 0.13}   # the encoders: what the wheels really did last step
actuators:
  - {name: wheels, max_speed: 0.13}   # the e-puck's top speed, about 13 cm/s
