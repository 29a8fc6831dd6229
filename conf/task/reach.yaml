# The paper's reaching experiment (section 4): left arm + torso, 6 DOFs, 46 parameters.
defaults:
  - /schema/task/reach@_here_
  - override /engine@_global_.engine: kinematic   # engine=dynamic for MuJoCo physics
  - _self_

name: reach
encoding: unsteady   # steady | unsteady
incremental: false
trials: 400          # a crowding-distance subset of the 2304 reachable targets
crowding: euclidean  # euclidean (nearest neighbour) | per_axis (Deb's, as printed): see README
duration_s: 17.5
control_hz: 25.0
jitter_diameter: 0.02
distance_scale: 0.04
success_distance: 0.05
hand_site: l_palm
settle:              # end a trial early once the arm is still: 0.1 deg/s for 10 steps
  speed: 0.1         # cut ~70 % of the steps of random genomes here, mean distance change 3e-5 m;
  steps: 10          # steps: 0 runs every trial the full 17.5 s
incremental_threshold:
  start: 0.05
  shrink: 0.2
  mean_trial_fitness_above: 0.6
  zero_below: 0.01

# Table 1 (degrees): every combination gives one reachable target
grid:
  torso_yaw: [-25.0, 0.0, 25.0]
  torso_pitch: [-2.5, 5.0, 12.5]
  l_shoulder_roll: [32.16, 64.32, 96.48, 128.64]
  l_shoulder_yaw: [-13.6, 9.8, 33.2, 56.6]
  l_shoulder_pitch: [-74.4, -53.3, -32.2, -11.1]
  l_elbow: [33.2, 51.4, 69.6, 87.8]

# Choices the paper leaves open, all documented in README.md:
# joints are clamped to the Table 1 extremes, and every trial starts at the grid's centre
joint_ranges:
  torso_yaw: [-25.0, 25.0]
  torso_pitch: [-2.5, 12.5]
  l_shoulder_roll: [32.16, 128.64]
  l_shoulder_yaw: [-13.6, 56.6]
  l_shoulder_pitch: [-74.4, -11.1]
  l_elbow: [33.2, 87.8]
posture:
  torso_yaw: 0.0
  torso_pitch: 5.0
  l_shoulder_roll: 80.4
  l_shoulder_yaw: 21.5
  l_shoulder_pitch: -42.75
  l_elbow: 60.5

encodings:
  steady:    # the target seen from the body centre; motors give the final joint angles
    sensors:
      - {name: relative_position, point: target, origin: base, bounds: null}
    actuators:
      - name: joint_angle
        joints: [torso_yaw, torso_pitch, l_shoulder_roll, l_shoulder_yaw, l_shoulder_pitch, l_elbow]
        ranges: ${task.joint_ranges}
        max_speed: 45.0
        gain: 5.0
  unsteady:  # the target seen from the left palm (+-20 cm -> [0, 1]); motors give velocities
    sensors:
      - {name: relative_position, point: target, origin: l_palm, bounds: [[-0.2, -0.2, -0.2], [0.2, 0.2, 0.2]]}
    actuators:
      - name: joint_velocity
        joints: [torso_yaw, torso_pitch, l_shoulder_roll, l_shoulder_yaw, l_shoulder_pitch, l_elbow]
        ranges: ${task.joint_ranges}
        max_speed: 45.0
