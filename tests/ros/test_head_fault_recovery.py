"""A head controller that stops doing what it is told, on a real master: the simulator's
action server aborts every goal (or vanishes) for 5 s while the person social mode
looks at walks 24 deg away (``scenarios/fault_person_moves.yaml``). After the fault the
gaze must be back on them within 3 s, and no goal may be planned from where the head
was commanded to be rather than where it is: the simulator counts a goal whose first
point, when it takes effect, is more than 0.05 rad from the measured head and out of
the joint's reach in the time given (``head_goals.stale_start_goals``, judged by
joint_trajectory_controller's replacement rules). Everything is judged from the
simulator's ground truth, on its own clock."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from attention_bt.metrics.trace import aimed_at

from .harness import REPO, RosMaster, wait_for

VENV_BIN = REPO / ".venv" / "bin"
FAULT_START_S, FAULT_S = 6.0, 5.0
RECOVERY_S = 3.0
WITHIN_DEG = 4.0


def _records(path: Path) -> list[dict[str, Any]]:
    out = []
    text = path.read_text(encoding="utf-8", errors="replace") if path.exists() else ""
    for raw in text.splitlines():
        try:
            out.append(json.loads(raw))
        except json.JSONDecodeError:
            continue  # a line being written
    return out


@pytest.mark.parametrize("fault", ["abort", "vanish"])
def test_after_a_head_fault_the_gaze_is_back_on_the_person_and_nothing_is_planned_stale(
    fault: str,
) -> None:
    with RosMaster.private() as ros:
        ros.start_master()
        truth = ros.log_dir / "truth.jsonl"
        node_log = ros.log_dir / "node.log"
        node = [str(VENV_BIN / "attention-node"), "_platform:=simulator", "_initialMode:=social"]
        ros.start(node, "node")
        wait_for("the node", lambda: node_log.exists() and " Hz, head " in node_log.read_text(), 30)
        window = [
            f"head_fault={fault}",
            f"head_fault_start_s={FAULT_START_S:g}",
            f"head_fault_duration_s={FAULT_S:g}",
        ]
        sim = [
            str(VENV_BIN / "attention-sim"),
            "--scenario",
            str(REPO / "scenarios" / "fault_person_moves.yaml"),
            "--log",
            str(truth),
            *[a for kv in window for a in ("--realism", kv)],
        ]
        ros.start(sim, "sim")
        end = FAULT_START_S + FAULT_S + RECOVERY_S + 1.0

        def until_end() -> list[dict[str, Any]] | None:
            records = _records(truth)
            return records if records and records[-1]["t"] >= end else None

        records = wait_for("the ground truth past the fault", until_end, 60)
    closed = next(
        r["t"] for r in records if r["t"] > FAULT_START_S and not r["head_fault"]["active"]
    )
    fault_record = records[-1]["head_fault"]
    spoiled = fault_record["aborted"] + fault_record["vanished"]
    assert fault_record["started_at"] is not None and (fault == "vanish" or spoiled >= 1), (
        fault_record
    )
    back = next(
        (r["t"] for r in records if r["t"] >= closed and aimed_at(r, WITHIN_DEG) is not None), None
    )
    assert back is not None and back - closed <= RECOVERY_S, (closed, back)
    assert records[-1]["head_goals"]["stale_start_goals"] == 0, records[-1]["head_goals"]
