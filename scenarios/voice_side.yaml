# Voices from the side, for the time to orient to a new voice (benchmarks/quality.py).
# The robot starts looking ahead at an empty spot; nobody is in the camera's view.
# Person 1 stands at -60 deg (right) and person 2 at +50 deg (left), both outside the
# view at the start and 110 deg apart, so whoever the robot looks at, the other is out
# of view. Person 1 speaks first: a voice with no face in view (D5.3 case 3: turn to
# the sound). Then person 2, person 1 again, person 2 again: each a voice from outside
# the view while a face is in view. Silent pauses between.
# Comments give distance and bearing from the robot's start heading (left positive).
name: voice_side
description: two people, one at -60 deg and one at +50 deg, speaking in turn from silence
seed: 5
robot: {x: 0.0, y: 0.0, theta_deg: 0.0}
people:
  - id: "1"                  # 1.6 m at -60 deg (right)
    position: [0.8, -1.386]
    face_height: 1.6
    looking: true
    speaks: [[2.5, 5.5], [12.5, 15.5]]
  - id: "2"                  # 1.8 m at +50 deg (left)
    position: [1.157, 1.379]
    face_height: 1.65
    looking: true
    speaks: [[7.5, 10.5], [17.5, 20.5]]
