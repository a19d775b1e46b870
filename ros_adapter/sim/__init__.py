"""The simulated Pepper and world.

ROS-free parts (importable and tested without rospy): :mod:`.world` (people,
scenarios, projection, sound, ground truth), :mod:`.camera` (panorama frames),
:mod:`.head` and :mod:`.base` (kinematic models). :mod:`.node` wires them to ROS;
:mod:`.main` is the ``attention-sim`` command.
"""

GROUND_TRUTH_TOPIC = "/attention_sim/ground_truth"
"""Default topic of the simulator's ground truth (std_msgs/String, one JSON object)."""
