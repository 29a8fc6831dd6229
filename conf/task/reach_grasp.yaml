# Reaching, grasping and lifting a ball (paper section 5): eqs. 4-11 fitness, the trial curriculum.
# The wiring to a robot (hand, digits, devices, network, budget) is its preset:
# conf/experiment/icub_reach_grasp.yaml.
defaults:
  - /schema/task/reach_grasp@_here_
  - _self_

name: reach_grasp
control_hz: 20.0
trial_steps: 300       # 15 s of 50 ms steps (the paper: "300 steps, i.e. 15 s", "50 ms per step"), then
hold_steps: 10         # 10 steps with the table removed
long_hold_steps: 100   # the post-evaluation also reports the ball still held this long without the table (5 s)
post_evaluation_trials: 100
ball_radius: 0.03
ball_mass: 0.05
ball_friction: [1.0, 0.005, 0.0001]   # sliding, torsional, rolling (MuJoCo's default); the hand's own rules its contacts
table_friction: [1.0, 0.005, 0.0001]
table_top: -0.05       # m below the robot's root (waist) frame; all four areas reachable palm-down
table_centre: [-0.36, 0.0]
table_half_size: [0.18, 0.2, 0.02]
areas: [[-0.25, 0.0], [-0.35, 0.0], [-0.30, -0.10], [-0.30, 0.10]]   # the robot faces -x; -y is its left
area_side: 0.04
success_drop: 0.05
table_lowering_steps: 0     # 0: the table goes at once (the paper's); N: lowered N steps first, at
table_lowering_speed: 0.2   # this speed (m/s): an arm pressed on it follows it down instead of springing
post_evaluation_lowering_steps: 20   # the post-evaluation's balls again, the table lowered 1 s first (0: not run)
lost_drop: 0.1         # a trial ends once its ball is 10 cm below its start (off the table)
lost_beyond: 0.15      # or 15 cm beyond the areas' squares (out of reach); G is then 0
end_lost_trials: true
curriculum:
  trials: [4, 8, 12, 16, 20, 24, 28]
  advance_at: [0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
