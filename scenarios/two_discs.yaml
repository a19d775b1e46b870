# An empty room (no people, no voices) with two things in it that move in turn: white
# discs in dark rims, 4 deg in radius. o1 lies 14 deg above the horizon, o2 2 deg above
# it (12 deg apart: the camera on one is not on the other; both inside scanning's pitch
# range, 0 to 17 deg up). o1 slides from -10 to +10
# deg and back, o2 from +10 to -10 and back (10 deg/s, 2 s: a person walking past 6 m
# away); each sets off 3 s after the other did, so while the robot looks at the one
# that came to rest, the other starts, a start the robot is not already looking at,
# and both stay within a view's width of each other (20 deg at most). The script
# repeats every 12 s. What draws the gaze within a second of each start is its motion
# (tests/ros/test_motion_stimulus.py, benchmarks/quality.py's motion run;
# attention_bt/metrics/stimulus.py measures it). Format: attention_bt/sim/world.py
# (seconds, degrees, pitch positive down).
name: two_discs
description: an empty room; two discs slide 20 deg and back in turn, a start every 3 s
seed: 7
repeat: 12
robot: {x: 0.0, y: 0.0, theta_deg: 0.0}
people: []
objects:
  - id: "o1"
    pitch_deg: -14
    radius_deg: 4
    path:
      - {t: 0.0, yaw_deg: -10}
      - {t: 0.5, yaw_deg: -10}
      - {t: 2.5, yaw_deg: 10}
      - {t: 6.5, yaw_deg: 10}
      - {t: 8.5, yaw_deg: -10}
      - {t: 12.0, yaw_deg: -10}
  - id: "o2"
    pitch_deg: -2
    radius_deg: 4
    path:
      - {t: 0.0, yaw_deg: 10}
      - {t: 3.5, yaw_deg: 10}
      - {t: 5.5, yaw_deg: -10}
      - {t: 9.5, yaw_deg: -10}
      - {t: 11.5, yaw_deg: 10}
      - {t: 12.0, yaw_deg: 10}
