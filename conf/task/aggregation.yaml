# Collective aggregation: task.robots marXbots, clones of one genome, gather into a group.
defaults:
  - /schema/task/aggregation@_here_
  - _self_

name: aggregation
robots: 4
control_hz: 10.0
duration_s: 40.0
trials: 4
post_evaluation_trials: 10
arena_side: 2.0
wall_height: 0.1
scored_fraction: 0.25
nest_radius: 0.3      # a dark disc at the centre (ground sensors); 0: none

