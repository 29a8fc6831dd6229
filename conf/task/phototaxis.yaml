# FARSA's Khepera phototaxis: go to the lamp and stay under it, avoiding the walls.
defaults:
  - /schema/task/phototaxis@_here_
  - _self_

name: phototaxis
control_hz: 10.0
duration_s: 30.0       # 300 steps of 100 ms
trials: 8
post_evaluation_trials: 20
arena_side: 0.6
near: 0.1              # m from the lamp's foot
lamps: [[0.2, 0.2, 0.05]]

