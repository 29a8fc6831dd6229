# @package _global_
# The paper's reaching experiment (section 4) on the iCub: left arm + torso, 6 DOFs, 46 parameters.
defaults:
  - /robot: icub
  - /task: reach
  - override /engine: kinematic   # engine=dynamic for MuJoCo physics
  - _self_

task:
  hand_site: l_palm
  # Table 1 (degrees): every combination gives one reachable target
  grid:
    torso_yaw: [-25.0, 0.0, 25.0]
    torso_pitch: [-2.5, 5.0, 12.5]
    l_shoulder_roll: [32.16, 64.32, 96.48, 128.64]
    l_shoulder_yaw: [-13.6, 9.8, 33.2, 56.6]
    l_shoulder_pitch: [-74.4, -53.3, -32.2, -11.1]
    l_elbow: [33.2, 51.4, 69.6, 87.8]

  # Choices the paper leaves open, all documented in docs/studies/massera2014.md:
  # the joints move within the robot's own limits (iCubGenova01's URDF, in degrees), which hold
  # Table 1's angles with room to spare; clamping at Table 1's extremes instead left the targets
  # on the grid's faces hard to reach. Every trial starts at the grid's centre.
  joint_ranges:
    torso_yaw: [-50.0, 50.0]
    torso_pitch: [-20.0, 70.0]
    l_shoulder_roll: [0.0, 160.8]
    l_shoulder_yaw: [-37.0, 80.0]
    l_shoulder_pitch: [-95.5, 10.0]
    l_elbow: [15.0, 106.0]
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
