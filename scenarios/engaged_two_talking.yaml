# Engagement modes (issue 14; benchmarks/quality.py's engaged_full and engaged_semi):
# one person close to the robot, straight ahead and silent, looking at it (the one it
# engages with: the nearest face, and the only one within the engaged distance, 3 m),
# and two others farther away at +25 deg (left) and -25 deg (right), in the camera's
# view while it looks at the near one, who talk in turn: 2 s each, 2 s pauses, a new
# voice every 4 s from 2 s on. Fully engaged, the gaze stays on person 1; semi-engaged,
# it glances at each new voice and comes back.
# Comments give distance and bearing from the robot's start heading (left positive).
name: engaged_two_talking
description: a silent person close ahead, two farther off at +-25 deg talking in turn
seed: 6
repeat: 8
robot: {x: 0.0, y: 0.0, theta_deg: 0.0}
people:
  - id: "1"                  # 1.2 m at 0 deg, silent: the engaged person
    position: [1.2, 0.0]
    face_height: 1.6
    looking: true
  - id: "2"                  # 3.3 m at +25 deg (left)
    position: [2.991, 1.395]
    face_height: 1.65
    looking: true
    speaks: [[2, 4]]
  - id: "3"                  # 3.3 m at -25 deg (right)
    position: [2.991, -1.395]
    face_height: 1.7
    looking: true
    speaks: [[6, 8]]
