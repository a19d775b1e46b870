# One person about 1.5 m straight in front of the robot, looking at it, speaking now
# and then. Format: ros_adapter/sim/world.py (metres, seconds, degrees).
name: one_person
description: one person 1.5 m ahead, looking at the robot, speaking now and then
seed: 1
repeat: 20          # s: the speech script repeats every 20 s
robot: {x: 0.0, y: 0.0, theta_deg: 0.0}
people:
  - id: "1"
    position: [1.5, 0.0]
    face_height: 1.6
    looking: true
    speaks: [[1, 4], [8, 11], [15, 18]]
