"""The attention node under cProfile, for ``performance.py --node-wrapper``.

    .venv/bin/python benchmarks/performance.py --quick --node-wrapper benchmarks/profile_node.py
    .venv/bin/python -m pstats build/node.prof    # then: sort tottime, stats 30

cProfile follows only the thread that enables it: here the main thread, which runs the
tick loop (``AttentionNode.run``), so the profile is the tick's critical path (tree,
goal sending, status publishing) without rospy's receive threads. For every thread
use py-spy from a separate tool venv (``py-spy record -p PID``, or ``top``).

The profile is written to ``$NODE_PROFILE`` (default ``build/node.prof``) when the
node stops. The CPU figures of a profiled run are inflated: use them only to compare.
"""

from __future__ import annotations

import cProfile
import os
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def main() -> int:
    from ros_adapter.node.main import main as node_main

    out = Path(os.environ.get("NODE_PROFILE", REPO / "build" / "node.prof"))
    out.parent.mkdir(parents=True, exist_ok=True)
    profile = cProfile.Profile()
    profile.enable()
    try:
        return node_main()
    finally:
        profile.disable()
        profile.dump_stats(str(out))


if __name__ == "__main__":
    sys.exit(main())
