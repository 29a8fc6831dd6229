"""Names and numbers of the iCub model, kept apart from any task logic."""

URDF_MODEL = "iCubGenova01"  # a real-robot model: CAD inertias, not the Gazebo stand-ins

TORSO_JOINTS = ("torso_pitch", "torso_roll", "torso_yaw")
NECK_JOINTS = ("neck_pitch", "neck_roll", "neck_yaw")
ARM_JOINTS = ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow", "wrist_prosup", "wrist_pitch", "wrist_yaw")
LEFT_ARM_JOINTS = tuple(f"l_{j}" for j in ARM_JOINTS)
RIGHT_ARM_JOINTS = tuple(f"r_{j}" for j in ARM_JOINTS)
JOINTS = TORSO_JOINTS + NECK_JOINTS + LEFT_ARM_JOINTS + RIGHT_ARM_JOINTS

# links with a convex-hull collision shape beside their capsule (robots/icub/model_builder.py)
HULL_LINKS = ("l_forearm", "r_forearm", "l_wrist_1", "r_wrist_1")

HAND_FRAME_SITES = ("l_hand_dh_frame", "r_hand_dh_frame")

# Palm centre in the hand DH frame (metres). iKin puts the arm's end-effector at the palm
# centre; the official hand mesh's median vertex lies within 2 cm of it.
PALM_OFFSET = {"l": [0.0, 0.0, 0.0], "r": [0.0, 0.0, 0.0]}

JOINT_DAMPING = 1.0  # N·m·s/rad; the URDF's 0.06 leaves the servos underdamped
JOINT_ARMATURE = 0.01  # kg·m²; reflected motor inertia, keeps small links stable at 5 ms

# The cyclopean eye at rest, in the robot's root frame (m): midway between the iCub's eyes,
# which sit about 10 cm above and 5.5 cm in front of the neck's yaw axis.
EYE_POSITION = (-0.065, 0.0, 0.342)
EYE_FOVY = 60.0  # degrees
EYE_TILT_DEG = 25.0  # the eyes' tilt (a joint on the real robot, fixed here), downward
