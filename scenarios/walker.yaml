# One person walking across in front of the robot at 1 m/s, 2 m away, looking at it:
# from 1.2 m on its right to 1.2 m on its left and back (about +-31 deg, 0.5 rad/s as
# they pass in front). Format: attention_bt/sim/world.py (metres, seconds, degrees).
name: walker
description: one person walking across at 1 m/s, 2 m away, and back
seed: 4
repeat: 4.8         # s: across (2.4 s) and back (2.4 s)
robot: {x: 0.0, y: 0.0, theta_deg: 0.0}
people:
  - id: "1"
    path:
      - {t: 0.0, x: 2.0, y: -1.2}
      - {t: 2.4, x: 2.0, y: 1.2}
      - {t: 4.8, x: 2.0, y: -1.2}
    face_height: 1.6
    looking: true
