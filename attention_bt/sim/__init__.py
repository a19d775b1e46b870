"""The simulated Pepper and world, ROS-free: people and scenarios (:mod:`.world`),
camera frames (:mod:`.camera`), the head executing trajectories with a joint lag
(:mod:`.head`), the base turning (:mod:`.base`), the sensors' imperfections as on the
robot — latency, misses, false positives, label changes (:mod:`.realism`) — and the
recording ports tests and benchmarks run the tree on (:mod:`.fakes`).
``ros_adapter.sim`` puts the same models on a ROS graph.
"""
