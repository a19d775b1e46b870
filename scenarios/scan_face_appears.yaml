# Scanning an empty room, then people appear inside the scanning range, one at a time,
# looking at the robot: person 1 at 34 s (1.8 m at +20 deg; leaves at 41 s), person 2
# at 41 s (1.8 m at -20 deg). The empty part measures how the robot scans (distinct
# directions, revisits), the rest how soon it fixates a face that appears while it
# scans (benchmarks/quality.py reads the appearance times from this file).
name: scan_face_appears
description: an empty room for 34 s, then a person appears at +20 deg, then one at -20 deg
seed: 0
robot: {x: 0.0, y: 0.0, theta_deg: 0.0}
people:
  - id: "1"
    position: [1.691, 0.616]
    face_height: 1.6
    looking: true
    appear: 34
    leave: 41
  - id: "2"
    position: [1.691, -0.616]
    face_height: 1.65
    looking: true
    appear: 41
