seed: 1
action: evolve
resume: true
test:
  run: null
  engine: null
  lesion: []
  clamp: null
replay:
  on_improvement: true
  at_end: true
  every: 0
  trial: 0
selection:
  parents: true
  champions: 20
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
task:
  name: reach
  control_hz: 25.0
  posture:
    torso_yaw: 0.0
    torso_pitch: 5.0
    l_shoulder_roll: 80.4
    l_shoulder_yaw: 21.5
    l_shoulder_pitch: -42.75
    l_elbow: 60.5
  encoding: unsteady
  incremental: false
  trials: 400
  duration_s: 17.5
  crowding: euclidean
  jitter_diameter: 0.02
  distance_scale: 0.04
  success_distance: 0.05
  hand_site: l_palm
  grid:
    torso_yaw:
    - -25.0
    - 0.0
    - 25.0
    torso_pitch:
    - -2.5
    - 5.0
    - 12.5
    l_shoulder_roll:
    - 32.16
    - 64.32
    - 96.48
    - 128.64
    l_shoulder_yaw:
    - -13.6
    - 9.8
    - 33.2
    - 56.6
    l_shoulder_pitch:
    - -74.4
    - -53.3
    - -32.2
    - -11.1
    l_elbow:
    - 33.2
    - 51.4
    - 69.6
    - 87.8
  joint_ranges:
    torso_yaw:
    - -50.0
    - 50.0
    torso_pitch:
    - -20.0
    - 70.0
    l_shoulder_roll:
    - 0.0
    - 160.8
    l_shoulder_yaw:
    - -37.0
    - 80.0
    l_shoulder_pitch:
    - -95.5
    - 10.0
    l_elbow:
    - 15.0
    - 106.0
  incremental_threshold:
    start: 0.05
    shrink: 0.2
    mean_trial_fitness_above: 0.6
    zero_below: 0.01
  settle:
    speed: 0.1
    steps: 10
  encodings:
    steady:
      sensors:
      - name: relative_position
        point: target
        origin: base
        bounds: null
      actuators:
      - name: joint_angle
        joints:
        - torso_yaw
        - torso_pitch
        - l_shoulder_roll
        - l_shoulder_yaw
        - l_shoulder_pitch
        - l_elbow
        ranges: ${task.joint_ranges}
        max_speed: 45.0
        gain: 5.0
    unsteady:
      sensors:
      - name: relative_position
        point: target
        origin: l_palm
        bounds:
        - - -0.2
          - -0.2
          - -0.2
        - - 0.2
          - 0.2
          - 0.2
      actuators:
      - name: joint_velocity
        joints:
        - torso_yaw
        - torso_pitch
        - l_shoulder_roll
        - l_shoulder_yaw
        - l_shoulder_pitch
        - l_elbow
        ranges: ${task.joint_ranges}
        max_speed: 45.0
network:
  name: layered
  hidden: 4
  neuron: logistic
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
  circuits: []
  clamp: null
algorithm:
  name: steady_state
  generations: 5000
  weight_range: 5.0
  parents: 20
  mutation_rate: 0.05
  initial_mutation_rate: 0.5
  mutation_decay: 0.01
  average_parent_fitness: true
engine:
  name: kinematic
  threads: 2
  fused: true
evaluator:
  name: local
