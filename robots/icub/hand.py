"""A five-finger right hand from primitives (the official full-body models have none).

Built in the `r_hand_dh_frame`, whose axes (read off the official hand mesh) are: +x from
the wrist toward the fingertips, +z out of the palm, thumb toward -y. Dimensions follow
the real iCub hand; what makes it hold a 6 cm ball (REFERENCE.md, measured here):
- the four fingers' first joints sit at the palm surface on its distal edge, so the
  fingers wrap the ball below its equator instead of squeezing it out;
- the thumb sits on the proximal edge and curls toward the fingers, opposing them;
- every flexion joint is a force-limited servo (see components/actuators/hand_flexion.py);
- friction 1.5 with torsional friction (condim 4) on every hand geom (robot.hand_friction),
  at priority 1, so a contact with the hand takes the hand's friction whatever the other
  geom's (MuJoCo's rule for same-priority geoms is the larger of the two).

Touch sites: one per fingertip and four palm quadrants, for MuJoCo touch sensors.
"""

from __future__ import annotations

import numpy as np

PALM_HALF = (0.0325, 0.0275, 0.009)  # m: 6.5 x 5.5 x 1.8 cm
FINGER_RADIUS = 0.0075
PHALANGES = (0.025, 0.022, 0.017)  # m, proximal to distal
CLOSURE_DEG = (100.0, 100.0, 80.0)  # full flexion of each joint
THUMB_PHALANGES = (0.025, 0.022)
THUMB_CLOSURE_DEG = (90.0, 60.0)
FINGERS = ("index", "middle", "ring", "little")  # from the thumb side (-y) outward
FINGER_Y = (-0.02025, -0.00675, 0.00675, 0.02025)
CONTACT = dict(condim=4, priority=1, solref=[0.01, 1], solimp=[0.95, 0.99, 0.001])
HAND_RGBA = [0.3, 0.3, 0.35, 1]


def _chain(parent, prefix: str, lengths, closures, axis, direction, contact: dict) -> None:
    """Phalanges along `direction`, each on a hinge about `axis` at its base."""
    body = parent
    direction = np.asarray(direction, dtype=float)
    for i, (length, closure) in enumerate(zip(lengths, closures)):
        name = f"{prefix}_{i + 1}"
        body = body.add("body", name=name, pos=[0, 0, 0] if i == 0 else (direction * lengths[i - 1]).tolist())
        body.add("joint", name=name, type="hinge", axis=list(axis), range=[0, np.radians(closure)],
                 damping=0.005, armature=0.0002)
        body.add("geom", name=f"{name}_geom", type="capsule", size=[FINGER_RADIUS],
                 fromto=[0, 0, 0] + (direction * length).tolist(), density=1000, rgba=HAND_RGBA, **contact)
    tip = direction * lengths[-1]
    body.add("site", name=f"{prefix}_tip", type="sphere",
             size=[FINGER_RADIUS + 0.002], pos=tip.tolist(), rgba=[0, 0.8, 0, 0.3])


def add_right_hand(robot, friction) -> None:
    """Add palm, fingers and touch sites under r_hand_dh_frame of the robot's MJCF; friction:
    the hand's (sliding, torsional, rolling), which rules every contact it makes."""
    contact = CONTACT | {"friction": list(friction)}
    frame = robot.find("body", "r_hand_dh_frame")
    robot.find("geom", "r_hand_capsule").remove()  # the mesh's capsule: this hand replaces it
    px, py, pz = PALM_HALF
    frame.add("geom", name="r_palm_geom", type="box", size=list(PALM_HALF), pos=[0, 0, -pz],
              mass=0, rgba=HAND_RGBA, **contact)
    for i, (sx, sy) in enumerate(((1, -1), (1, 1), (-1, -1), (-1, 1))):
        # four palm areas, distal/proximal x thumb/little side, just proud of the palm surface
        frame.add("site", name=f"r_palm_{i + 1}", type="box", size=[px / 2, py / 2, 0.004],
                  pos=[sx * px / 2, sy * py / 2, 0.0], rgba=[0, 0.8, 0, 0.3])
    for finger, y in zip(FINGERS, FINGER_Y):
        base = frame.add("body", name=f"r_{finger}_base", pos=[px, y, 0.0])
        _chain(base, f"r_{finger}", PHALANGES, CLOSURE_DEG, axis=(0, -1, 0), direction=(1, 0, 0), contact=contact)
    thumb = frame.add("body", name="r_thumb_base", pos=[-px - FINGER_RADIUS, -0.015, 0.0])
    # open, the thumb points back and out of the palm at 45 degrees; closing turns it to the fingers
    _chain(thumb, "r_thumb", THUMB_PHALANGES, THUMB_CLOSURE_DEG, axis=(0, 1, 0),
           direction=(-np.sqrt(0.5), 0, np.sqrt(0.5)), contact=contact)
