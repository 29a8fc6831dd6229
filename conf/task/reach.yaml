# Reaching (paper section 4): the hand goes to a target; eq. 2 fitness. The wiring to a robot
# (Table 1's joints, the hand, the devices) is its preset: conf/experiment/icub_reach.yaml.
defaults:
  - /schema/task/reach@_here_
  - _self_

name: reach
encoding: unsteady   # steady | unsteady
incremental: false
trials: 400          # a crowding-distance subset of the 2304 reachable targets
crowding: euclidean  # euclidean (nearest neighbour) | per_axis (Deb's, as printed): see docs/studies/massera2014.md
duration_s: 17.5
control_hz: 25.0
jitter_diameter: 0.02
distance_scale: 0.04
success_distance: 0.05
settle:              # end a trial early once the arm is still: 0.1 deg/s for 10 steps
  speed: 0.1         # cut ~70 % of the steps of random genomes here, mean distance change 3e-5 m;
  steps: 10          # steps: 0 runs every trial the full 17.5 s
incremental_threshold:
  start: 0.05
  shrink: 0.2
  mean_trial_fitness_above: 0.6
  zero_below: 0.01
