"""The simulated Pepper and world, ROS-free: people and scenarios (:mod:`.world`),
camera frames (:mod:`.camera`), the head executing trajectories (:mod:`.head`), the
base turning (:mod:`.base`), and the recording ports tests and benchmarks run the
tree on (:mod:`.fakes`). ``ros_adapter.sim`` puts the same models on a ROS graph.
"""
