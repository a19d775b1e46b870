"""The simulated Pepper and world on a ROS graph.

The models themselves are ROS-free and live in :mod:`attention_bt.sim` (world,
camera, head, base); :mod:`.node` wires them to topics and an action server, and
:mod:`.main` is the ``attention-sim`` command.
"""

GROUND_TRUTH_TOPIC = "/attention_sim/ground_truth"
"""Default topic of the simulator's ground truth (std_msgs/String, one JSON object)."""
