# An empty room: no faces, no voices (the idle case).
name: nobody
description: an empty room
seed: 0
robot: {x: 0.0, y: 0.0, theta_deg: 0.0}
people: []
