"""The quality scenarios, short (``benchmarks/quality.py --quick``), asserting only what
must always hold: no head goal outside the joint limits or faster than the joints can
go; seeking finds someone who looks at the robot; seeking reports failure when nobody
is there. The figures themselves (latencies, shares, smoothness, pursuit) are the
benchmark's business; the quick run computes them too (a walker is among its runs).

The benchmark starts a ROS master of its own on a free port, so processes other test
modules leave on the session's master (a trajectory server on the default head action
name, a status publisher) cannot answer for the node or the simulator. The quick runs
shorten seeking's dwell at each head angle (``_seekingDwellTime:=0.6`` instead of
1.5 s: the same poses and base turns, faster). It does not take the benchmark lock:
nothing here is a timing figure.
"""

from __future__ import annotations

import json
import subprocess
import sys

from .harness import REPO


def test_quick_quality_run_keeps_the_invariants() -> None:
    done = subprocess.run(
        [
            sys.executable,
            str(REPO / "benchmarks" / "quality.py"),
            "--quick",
            "--no-lock",
            "--no-plots",
        ],
        capture_output=True,
        text=True,
        timeout=200,
        check=False,
        cwd=REPO,
    )
    out = done.stdout
    assert done.returncode == 0, out + done.stderr[-3000:]
    figures = json.loads(out.strip().splitlines()[-1])
    assert figures["limit_violations"] == 0, out
    assert figures["seek_success_rate"] == 1.0, out
    assert figures["seek_fail_report_s"] is not None, out
    assert figures["seek_fail_report_s"] <= 90.0, out
    # the smoothness and pursuit figures are computed (their targets are the full
    # benchmark's business: docs/quality.md)
    for key in ("peak_jerk_ratio", "velocity_steps", "pursuit_lag_deg", "settled_aim_deg"):
        assert key in figures, out
