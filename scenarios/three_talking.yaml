# Three people at about +30 deg (left), 0 deg and -30 deg (right), 1.6-1.8 m away, all
# looking at the robot, taking turns to speak (3 s each, 1 s pauses).
name: three_talking
description: three people at +30, 0 and -30 degrees taking turns to speak
seed: 3
repeat: 12
robot: {x: 0.0, y: 0.0, theta_deg: 0.0}
people:
  - id: "1"                  # +30 deg (left), 1.8 m
    position: [1.559, 0.9]
    face_height: 1.65
    speaks: [[0, 3]]
  - id: "2"                  # 0 deg, 1.6 m
    position: [1.6, 0.0]
    face_height: 1.55
    speaks: [[4, 7]]
  - id: "3"                  # -30 deg (right), 1.7 m
    position: [1.472, -0.85]
    face_height: 1.7
    speaks: [[8, 11]]
