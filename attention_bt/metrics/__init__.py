"""Attention quality, measured: the metrics of ``docs/metrics.md`` computed from traces
of the simulator's ground truth, the joint states and the published status.

ROS-free and py_trees-free: :mod:`benchmarks/quality.py` records the traces, these
modules turn them into figures, and the tests (``tests/test_quality_metrics.py``) check
them on hand-made traces. Only numpy and ``attention_bt.model``'s forward kinematics are
used.

- :mod:`~attention_bt.metrics.trace`: the recorded run, its clock offset, a face's
  off-axis angle and the joint-rate view of the camera's aim;
- :mod:`~attention_bt.metrics.social`: voice onsets, orienting, time on faces, shares,
  dwells;
- :mod:`~attention_bt.metrics.engagement`: social mode's engagement modes: the share of
  time on the engaged person, glances at new voices and the return;
- :mod:`~attention_bt.metrics.search`: seeking's outcome and location's aim error;
- :mod:`~attention_bt.metrics.scanning`: fixations, distinct directions, revisits, the
  first fixation on a face;
- :mod:`~attention_bt.metrics.motion`: head velocity and jerk, the simulator's counters;
- :mod:`~attention_bt.metrics.summary`: every metric against its target, the table and
  the JSON object (it uses the others; none uses it).

Units: seconds, degrees (ground-truth fields end in ``_deg``; joint angles in a trace
are radians, as on ``/joint_states``). Yaw positive LEFT, pitch positive DOWN.
"""

from attention_bt.metrics.engagement import engaged_person, engaged_share, glances
from attention_bt.metrics.scanning import fixations
from attention_bt.metrics.summary import Summary, format_table, summarise
from attention_bt.metrics.trace import Trace, dense_view, truth_offset

__all__ = [
    "Summary",
    "Trace",
    "dense_view",
    "engaged_person",
    "engaged_share",
    "fixations",
    "format_table",
    "glances",
    "summarise",
    "truth_offset",
]
