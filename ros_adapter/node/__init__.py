"""The attention node and its parts.

:mod:`.main` is ``attention-node``: it builds the ports and the tree and ticks it. Its
parts, each the ROS side of one thing the tree reaches the world through:
:mod:`.sensors` (subscribers that cache the newest input), :mod:`.head` (the
FollowJointTrajectory client), :mod:`.base` (the Twist publisher), :mod:`.look_at` and
:mod:`.mode_service` (the node's own interfaces), :mod:`.tree_topics` (the live tree
for rqt_py_trees), :mod:`.diagnostics` (verbose mode's images), :mod:`.health`
(``/diagnostics``) and :mod:`.tuning` (dynamic_reconfigure). Messages become core
values in :mod:`ros_adapter.conversions`.
"""
