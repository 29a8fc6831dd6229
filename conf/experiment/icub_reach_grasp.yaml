# @package _global_
# The paper's reach-grasp-lift experiment (section 5) on the iCub: right arm + hand, 15 sensors,
# 10 motors, the network of Fig. 3 and the paper's GA for 2000 generations.
defaults:
  - /robot: icub
  - /task: reach_grasp
  - _self_

task:
  hand_site: r_palm
  palm_geom: r_palm_geom
  arm_body: r_forearm      # forearm, wrist and hand: a ball held against the upper arm, trunk or hips is braced, not held
  digits: {thumb: r_thumb_1, index: r_index_1, middle: r_middle_1, ring: r_ring_1, little: r_little_1}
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
    # the iCub's joint torques (N·m), from icub-models' URDFs that list them (iCubGenova03,
    # iCubLisboa01, iCubNancy01; the model's own iCubGenova01 gives placeholders of 50000): without
    # them an arm pressed on the table stored hundreds of N·m and sprang when the table went
    - {name: joint_angle, joints: [torso_pitch, torso_yaw], max_speed: 45.0, gain: 5.0,   # T0, T1
       torque_limits: {torso_pitch: 36, torso_yaw: 80}}
    - name: joint_angle                                                                   # RA0-RA6
      joints: [r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow, r_wrist_prosup, r_wrist_pitch, r_wrist_yaw]
      max_speed: 45.0
      gain: 5.0
      torque_limits: {r_shoulder_pitch: 84, r_shoulder_roll: 84, r_shoulder_yaw: 34, r_elbow: 20, r_wrist_prosup: 0.45,
                      r_wrist_pitch: 0.65, r_wrist_yaw: 0.65}
    - name: hand_flexion                                                                  # RF0
      closure: {r_index_1: 100, r_index_2: 100, r_index_3: 80, r_middle_1: 100, r_middle_2: 100, r_middle_3: 80,
                r_ring_1: 100, r_ring_2: 100, r_ring_3: 80, r_little_1: 100, r_little_2: 100, r_little_3: 80,
                r_thumb_1: 90, r_thumb_2: 60}
      kp: 1.0
      force_limit: 0.1
    - {name: joint_velocity, joints: [neck_pitch, neck_yaw], max_speed: 60.0, tag: neck}  # N0, N1 (reflex only)

# Paper Fig. 3: 15 sensors -> 7 leaky integrators -> 10 motors (evolved), plus the neck
# reflex (Fig. 3a): the red blob's image offset drives the neck motors through 4 weights
# and 2 biases set here by hand and never evolved.
network:
  hidden: 7
  neuron: leaky_integrator
  circuits:
    - sensor: red_blob      # [horizontal, vertical] offset in the image, 0.5 = centred
      actuator: neck        # [neck_pitch, neck_yaw] velocities, 0.5 = still
      weights: [[0.0, -8.0], [8.0, 0.0]]
      biases: [-4.0, 4.0]   # -weight/2: no motion once the ball is centred

# the paper's GA, for the grasp experiment's 2000 generations
algorithm:
  generations: 2000
