# FARSA's Khepera example: find the cylinder and stay near it; a trial ends on collision.
defaults:
  - /schema/task/discrimination@_here_
  - _self_

name: discrimination
control_hz: 10.0
duration_s: 30.0       # 300 steps of 100 ms
trials: 8
post_evaluation_trials: 20
arena_side: 0.6
cylinder_radius: 0.0125   # a 2.5 cm cylinder, about Nolfi's (1996)
near: 0.05            # m between the bodies: the IR sensors' range
start_clearance: 0.1  # every trial starts at least this far from the cylinder

