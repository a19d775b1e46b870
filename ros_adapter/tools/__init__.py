"""Command-line tools beside the node, and the process control they share.

:mod:`.demo` (``attention-demo``: master, node and simulator, a narrated walk through
the modes), :mod:`.watch` (``attention-watch``: the live tree in a terminal),
:mod:`.drivers` (``attention-drivers``: random faces and voices, without a simulator),
:mod:`.record` (``attention-record`` and ``attention-quality --bag``), and
:mod:`.launcher` (masters and node processes that are never left behind; the demo's,
the benchmarks' and the ROS tests'). The tools talk to the node over ROS only.
"""
