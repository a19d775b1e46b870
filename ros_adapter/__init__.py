"""The rospy side of the attention controller, in four parts and three shared modules.

- :mod:`ros_adapter.node`: the attention node (``attention-node``, :mod:`.node.main`)
  and its parts: subscribers, the head's action client, the base, the node's services
  and topics, diagnostics, health, live tuning.
- :mod:`ros_adapter.sim`: the simulated Pepper and world on topics (``attention-sim``).
- :mod:`ros_adapter.tools`: the other command-line tools (``attention-demo``,
  ``attention-watch``, ``attention-drivers``, ``attention-record``,
  ``attention-quality``) and the launcher that starts masters and nodes for the demo,
  the benchmarks and the ROS tests.
- :mod:`ros_adapter.codegen`: the set-up's code generators (``msg/`` and
  ``config/Attention.cfg`` into importable Python).

Shared, at this level: :mod:`.conversions` (messages <-> core values, for the node and
``attention-record``), :mod:`.lifecycle` (how ``attention-sim`` and
``attention-drivers`` live and stop) and :mod:`.clients` (behaviours for a behaviour
controller in another process that talks to the node).

Imports point one way: ``node``, ``sim`` and ``tools`` use the shared modules and never
each other (they meet over ROS); ``codegen`` uses none of them and no rospy.
"""
