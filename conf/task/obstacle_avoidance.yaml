# Floreano & Mondada (1994): move fast and straight, away from obstacles (an e-puck).
defaults:
  - /schema/task/obstacle_avoidance@_here_
  - _self_

name: obstacle_avoidance
control_hz: 10.0
duration_s: 30.0
trials: 4
post_evaluation_trials: 10
arena_side: 0.8
obstacles: 4
obstacle_radius: 0.04

