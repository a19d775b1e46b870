# Two people, both looking at the robot: one silent straight ahead (the nearer, so the
# more salient face), one 25 deg to the right who starts speaking at 2 s and goes on.
# Social mode should end up looking at the speaker, not at the nearer silent face.
name: social_speaker
description: a silent person ahead, a speaker 25 deg to the right from 2 s on
seed: 5
robot: {x: 0.0, y: 0.0, theta_deg: 0.0}
people:
  - id: "1"                  # 0 deg, 1.4 m, silent
    position: [1.4, 0.0]
    face_height: 1.6
    looking: true
  - id: "2"                  # -25 deg (right), 1.8 m, speaking from 2 s on
    position: [1.631, -0.761]
    face_height: 1.65
    looking: true
    speaks: [[2, 100000]]
