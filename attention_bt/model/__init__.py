"""The pure model of attention: configuration, geometry, joint limits, kinematics,
motion, realignment, saliency, attention memory, percepts and mode requests.

Nothing here imports py_trees or ROS: every function is plain Python and numpy, so it
is tested (and reused by the simulator) without a tree or a master.
"""
