# Ten people at various bearings, 1-4 m away; some look at the robot, some speak.
# Comments give distance and bearing from the robot (degrees, left positive).
name: crowd
description: ten people around the robot, 1-4 m, some looking, some speaking
seed: 10
repeat: 24
robot: {x: 0.0, y: 0.0, theta_deg: 0.0}
people:
  - {id: "1", position: [1.195, 0.105], face_height: 1.6, looking: true, speaks: [[0, 3], [12, 14]]}    # 1.2 m, +5
  - {id: "2", position: [1.631, -0.761], face_height: 1.7, looking: false, speaks: [[4, 6]]}            # 1.8 m, -25
  - {id: "3", position: [1.915, 1.607], face_height: 1.5, looking: true}                                # 2.5 m, +40
  - {id: "4", position: [1.75, -3.031], face_height: 1.75, looking: false}                              # 3.5 m, -60
  - {id: "5", position: [0.388, 1.449], face_height: 1.2, looking: true, speaks: [[7, 10]]}            # 1.5 m, +75 (seated)
  - {id: "6", position: [-0.752, -2.067], face_height: 1.65, looking: false, speaks: [[15, 17]]}        # 2.2 m, -110
  - {id: "7", position: [-2.598, 1.5], face_height: 1.6, looking: true}                                 # 3.0 m, +150
  - {id: "8", position: [-3.939, -0.695], face_height: 1.8, looking: false}                             # 4.0 m, -170
  - {id: "9", position: [0.707, -0.707], face_height: 1.3, looking: [[0, 8], [16, 24]], speaks: [[19, 22]]}  # 1.0 m, -45 (child)
  - {id: "10", position: [2.705, 0.725], face_height: 1.6, looking: true}                               # 2.8 m, +15
