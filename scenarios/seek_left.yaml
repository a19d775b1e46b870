# One person 1.5 m away on the robot's left and a little behind it (110 deg), looking
# at it, silent: out of the head's reach from the start heading (40 deg of head yaw and
# half the camera's 70 deg field of view reach 75 deg), met in the sweep after the base's
# first quarter turn. The demo's seeking phase: a search that shows its sweep, its turn
# and its end in about 12 s (behind.yaml's person is met after two turns, about 17 s).
name: seek_left
description: one silent person 1.5 m away at 110 deg (left, a little behind), looking at the robot
seed: 0
robot: {x: 0.0, y: 0.0, theta_deg: 0.0}
people:
  - id: "1"
    position: [-0.513, 1.410]
    face_height: 1.6
    looking: true
