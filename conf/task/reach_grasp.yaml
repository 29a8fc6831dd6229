# The paper's reach-grasp-lift experiment (section 5): right arm + hand, 15 sensors, 10 motors.
defaults:
  - /schema/task/reach_grasp@_here_
  - override /network@_global_.network: reach_grasp
  - override /algorithm@_global_.algorithm: reach_grasp
  - _self_

name: reach_grasp
control_hz: 25.0
trial_steps: 300       # 12 s at 25 Hz (the paper says both "25 Hz" and "50 ms per step"), then
hold_steps: 10         # 10 steps with the table removed
post_evaluation_trials: 100
ball_radius: 0.03
ball_mass: 0.05
table_top: -0.05       # m below the robot's root (waist) frame; all four areas reachable palm-down
table_centre: [-0.36, 0.0]
table_half_size: [0.18, 0.2, 0.02]
areas: [[-0.25, 0.0], [-0.35, 0.0], [-0.30, -0.10], [-0.30, 0.10]]   # the robot faces -x; -y is its left
area_side: 0.04
hand_site: r_palm
palm_geom: r_palm_geom
digits: {thumb: r_thumb_1, index: r_index_1, middle: r_middle_1, ring: r_ring_1, little: r_little_1}
success_drop: 0.05
curriculum:
  trials: [4, 8, 12, 16, 20, 24, 28]
  advance_at: [0.5, 0.6, 0.7, 0.8, 0.9, 1.0]

# the start posture (degrees); the left arm is welded here and never moves
posture:
  torso_pitch: 0.0
  torso_yaw: 0.0
  neck_pitch: -25.0
  neck_yaw: 0.0
  r_shoulder_pitch: -45.0
  r_shoulder_roll: 30.0
  r_shoulder_yaw: 0.0
  r_elbow: 60.0
  r_wrist_prosup: 0.0
  r_wrist_pitch: 0.0
  r_wrist_yaw: 0.0
  l_shoulder_pitch: 0.0   # the left arm hangs out to the side, clear of the table
  l_shoulder_roll: 50.0
  l_elbow: 15.0

sensors:
  - {name: image_offset, camera: eye, point: ball, reference: r_palm}       # dx, dy
  - {name: joint_position, joints: [neck_pitch, neck_yaw]}                  # n0, n1
  - {name: joint_position, joints: [torso_pitch, torso_yaw]}                # t0, t1
  - name: touch                                                             # Rf1-5, Rp1-4
    sites: [r_thumb_tip, r_index_tip, r_middle_tip, r_ring_tip, r_little_tip, r_palm_1, r_palm_2, r_palm_3, r_palm_4]
  - {name: image_offset, camera: eye, point: ball, reference: centre, tag: red_blob}   # the reflex's eyes
actuators:
  - {name: joint_angle, joints: [torso_pitch, torso_yaw], max_speed: 45.0, gain: 5.0}  # T0, T1
  - name: joint_angle                                                                   # RA0-RA6
    joints: [r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow, r_wrist_prosup, r_wrist_pitch, r_wrist_yaw]
    max_speed: 45.0
    gain: 5.0
  - name: hand_flexion                                                                  # RF0
    closure: {r_index_1: 100, r_index_2: 100, r_index_3: 80, r_middle_1: 100, r_middle_2: 100, r_middle_3: 80,
              r_ring_1: 100, r_ring_2: 100, r_ring_3: 80, r_little_1: 100, r_little_2: 100, r_little_3: 80,
              r_thumb_1: 90, r_thumb_2: 60}
    kp: 1.0
    force_limit: 0.1
  - {name: joint_velocity, joints: [neck_pitch, neck_yaw], max_speed: 60.0, tag: neck}  # N0, N1 (reflex only)
