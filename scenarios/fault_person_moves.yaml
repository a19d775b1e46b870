# One silent person 1.5 m away, 10 deg left, looking at the robot. The benchmark makes
# the head's action server misbehave from 6 s for 5 s (attention-sim --realism
# head_fault=abort|vanish|reject head_fault_start_s=6 head_fault_duration_s=5; the
# file itself keeps the robot's defaults, as every scenario does), and meanwhile the
# person walks 24 deg further left (7 s to 9 s). After the fault the gaze must find
# them again where they are, and no goal may be planned from where the head was told
# to be rather than where it is. Format:
# attention_bt/sim/scenario.py (metres, seconds, degrees).
name: fault_person_moves
description: a silent person who moves 24 deg while the head's server is faulty
seed: 1
robot: {x: 0.0, y: 0.0, theta_deg: 0.0}
people:
  - id: "1"
    path:
      - {t: 0.0, x: 1.477, y: 0.260}
      - {t: 7.0, x: 1.477, y: 0.260}
      - {t: 9.0, x: 1.244, y: 0.839}
    face_height: 1.6
    looking: true
