# Self-assembly: marXbots find each other and grip on with the attachment gripper.
defaults:
  - /schema/task/assembly@_here_
  - _self_

name: assembly
robots: 2
control_hz: 10.0
duration_s: 20.0
trials: 4
post_evaluation_trials: 10
arena_side: 1.0
wall_height: 0.1

