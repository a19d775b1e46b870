# An empty room (no people, no voices) with one thing in it: a white disc in a dark rim,
# 4 deg in radius, 6 deg above the horizon. It lies still for 5 s at -15 deg (to the
# right of where the robot first looks, straight ahead), slides to +15 deg in 2.5 s
# (12 deg/s: a person walking past 3 m away), lies still for 5 s and slides back; the
# script repeats every 15 s. Scanning looks first at the salient photographs; what
# draws the gaze to the disc within a second of each start is its motion
# (tests/ros/test_motion_stimulus.py; attention_bt/metrics/stimulus.py measures it).
# Format: attention_bt/sim/world.py (seconds, degrees).
name: moving_object
description: an empty room; a disc lies still, then slides 30 deg and back, every 15 s
seed: 5
repeat: 15
robot: {x: 0.0, y: 0.0, theta_deg: 0.0}
people: []
objects:
  - id: "o1"
    pitch_deg: -6
    radius_deg: 4
    path:
      - {t: 0.0, yaw_deg: -15}
      - {t: 5.0, yaw_deg: -15}
      - {t: 7.5, yaw_deg: 15}
      - {t: 12.5, yaw_deg: 15}
      - {t: 15.0, yaw_deg: -15}
