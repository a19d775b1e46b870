# One person 1.5 m behind the robot, looking at it, silent: only a base turn (or a
# scan beyond the head's range) can find them.
name: behind
description: one silent person 1.5 m behind the robot, looking at it
seed: 0
robot: {x: 0.0, y: 0.0, theta_deg: 0.0}
people:
  - id: "1"
    position: [-1.5, 0.0]
    face_height: 1.6
    looking: true
