"""Attention quality, measured: the metrics of ``docs/metrics.md`` computed from traces
of the simulator's ground truth, the joint states and the published status.

ROS-free and py_trees-free: :mod:`benchmarks/quality.py` records the traces, these
modules turn them into figures, and the tests check them on hand-made traces.
"""

from attention_bt.metrics.quality import Summary, Trace, format_table, summarise, truth_offset

__all__ = ["Summary", "Trace", "format_table", "summarise", "truth_offset"]
