seed: 4
action: evolve
resume: true
test:
  run: null
  engine: null
  lesion: []
  clamp: null
  genome: null
replay:
  on_improvement: true
  at_end: true
  every: 0
  trial: 0
selection:
  parents: true
  champions: 20
  rank_by: null
robot:
  name: icub
  base_pos:
  - 0.0
  - 0.0
  - 0.0
  posture:
    r_shoulder_pitch: -30.0
    r_shoulder_roll: 30.0
    r_elbow: 45.0
  urdf_model: iCubGenova01
  right_hand: true
  eye_camera: true
  hull_links:
  - r_forearm
  - r_wrist_1
  hand_friction:
  - 1.5
  - 0.02
  - 0.0001
  link_friction:
  - 1.0
  - 0.005
  - 0.0001
task:
  name: reach_grasp
  control_hz: 20.0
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
    l_shoulder_pitch: 0.0
    l_shoulder_roll: 50.0
    l_elbow: 15.0
  trial_steps: 300
  hold_steps: 10
  long_hold_steps: 100
  post_evaluation_trials: 100
  ball_radius: 0.03
  ball_mass: 0.05
  ball_friction:
  - 1.0
  - 0.005
  - 0.0001
  table_friction:
  - 1.0
  - 0.005
  - 0.0001
  table_top: -0.05
  table_centre:
  - -0.36
  - 0.0
  table_half_size:
  - 0.18
  - 0.2
  - 0.02
  areas:
  - - -0.25
    - 0.0
  - - -0.35
    - 0.0
  - - -0.3
    - -0.1
  - - -0.3
    - 0.1
  area_side: 0.04
  hand_site: r_palm
  palm_geom: r_palm_geom
  arm_body: r_shoulder_1
  digits:
    thumb: r_thumb_1
    index: r_index_1
    middle: r_middle_1
    ring: r_ring_1
    little: r_little_1
  success_drop: 0.05
  lost_drop: 0.1
  lost_beyond: 0.15
  end_lost_trials: true
  curriculum:
    trials:
    - 4
    - 8
    - 12
    - 16
    - 20
    - 24
    - 28
    advance_at:
    - 0.5
    - 0.6
    - 0.7
    - 0.8
    - 0.9
    - 1.0
  sensors:
  - name: image_offset
    camera: eye
    point: ball
    reference: r_palm
  - name: joint_position
    joints:
    - neck_pitch
    - neck_yaw
  - name: joint_position
    joints:
    - torso_pitch
    - torso_yaw
  - name: touch
    sites:
    - r_thumb_tip
    - r_index_tip
    - r_middle_tip
    - r_ring_tip
    - r_little_tip
    - r_palm_1
    - r_palm_2
    - r_palm_3
    - r_palm_4
  - name: image_offset
    camera: eye
    point: ball
    reference: centre
    tag: red_blob
  actuators:
  - name: joint_angle
    joints:
    - torso_pitch
    - torso_yaw
    max_speed: 45.0
    gain: 5.0
  - name: joint_angle
    joints:
    - r_shoulder_pitch
    - r_shoulder_roll
    - r_shoulder_yaw
    - r_elbow
    - r_wrist_prosup
    - r_wrist_pitch
    - r_wrist_yaw
    max_speed: 45.0
    gain: 5.0
  - name: hand_flexion
    closure:
      r_index_1: 100
      r_index_2: 100
      r_index_3: 80
      r_middle_1: 100
      r_middle_2: 100
      r_middle_3: 80
      r_ring_1: 100
      r_ring_2: 100
      r_ring_3: 80
      r_little_1: 100
      r_little_2: 100
      r_little_3: 80
      r_thumb_1: 90
      r_thumb_2: 60
    kp: 1.0
    force_limit: 0.1
  - name: joint_velocity
    joints:
    - neck_pitch
    - neck_yaw
    max_speed: 60.0
    tag: neck
network:
  name: layered
  hidden: 7
  neuron: leaky_integrator
  motor_neuron: logistic
  recurrent_hidden: false
  recurrent_motors: false
  input_to_motors: false
  hidden_bias: true
  motor_bias: true
  plasticity: none
  hebbian_rule: abcd
  max_learning_rate: 0.1
  frozen: {}
  circuits:
  - sensor: red_blob
    actuator: neck
    weights:
    - - 0.0
      - -8.0
    - - 8.0
      - 0.0
    biases:
    - -4.0
    - 4.0
  clamp: null
algorithm:
  name: steady_state
  generations: 600
  weight_range: 5.0
  parents: 20
  mutation_rate: 0.05
  initial_mutation_rate: 0.5
  mutation_decay: 0.01
  average_parent_fitness: true
engine:
  name: dynamic
  timestep: 0.005
  substeps: null
  threads: 1
  integrator: implicitfast
  cone: elliptic
  impratio: 10.0
  persistent: true
evaluator:
  name: local
