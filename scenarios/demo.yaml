# A ~30 s scripted demo. The robot starts alone with one visitor in front; a second
# visitor joins on the left, in view, and speaks a few seconds in (so a short demo's
# social phase shows the head turning to a speaker); a third speaks from far right, out
# of view (D5.3: not turned to while a face is in view); a fourth walks in from
# behind-right, then the first speaks again. The script repeats every 30 s.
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
  - id: "2"                      # joins at 4 s, 1.8 m at +30 deg (left, in view)
    position: [1.559, 0.900]
    face_height: 1.55
    looking: true
    speaks: [[5, 9]]
    appear: 4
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
