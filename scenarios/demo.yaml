# A ~30 s scripted demo. The robot starts alone with one visitor in front; a second
# visitor joins on the left, a third speaks from far right (beyond the head's comfortable
# range: the base realigns), a fourth walks in from behind-right, then the first speaks
# again. The script repeats every 30 s.
name: demo
description: 30 s demo - four visitors arrive, speak in turn, one walks in
seed: 7
repeat: 30
robot: {x: 0.0, y: 0.0, theta_deg: 0.0, head_yaw_deg: 0.0, head_pitch_deg: -11.5}
people:
  - id: "1"                      # 1.5 m ahead, there throughout
    position: [1.5, 0.0]
    face_height: 1.65
    looking: true
    speaks: [[1, 4], [26, 29]]
  - id: "2"                      # joins at 6 s, 1.8 m at +40 deg (left)
    position: [1.379, 1.157]
    face_height: 1.55
    looking: true
    speaks: [[7, 11]]
    appear: 6
  - id: "3"                      # at 12 s, 2.0 m at -70 deg (far right), looks away at first
    position: [0.684, -1.879]
    face_height: 1.7
    looking: [[15, 30]]
    speaks: [[13, 17]]
    appear: 12
  - id: "4"                      # walks in from behind-right between 18 and 24 s
    path:
      - {t: 18, x: -2.0, y: -2.0}
      - {t: 24, x: 1.2, y: -1.0}
    face_height: 1.75
    looking: [[22, 30]]
    speaks: [[22, 25]]
    appear: 18
