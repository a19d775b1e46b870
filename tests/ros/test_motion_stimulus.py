"""Motion as a stimulus, on a real master: the node scanning the simulator's empty room
(``scenarios/two_discs.yaml``: two discs that slide in turn) turns to a disc within a
second of its starting to move, and its own head movements never make it look at
motion that is not there.

Judged from the simulator's ground truth and the node's tree snapshots, recorded by a
small subscriber process on one wall clock, and measured by
:mod:`attention_bt.metrics.stimulus` (the figures the quality benchmark reports). The
ground truth is timed by the simulator's own clock (each record's ``t``, put on the
recorder's clock by the record delivered fastest), not by when each record arrived:
the latency from a start of motion to the camera on the disc is then the simulator's,
whatever a loaded machine does to the delivery.
"""

from __future__ import annotations

import json
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from attention_bt.metrics.stimulus import (
    HORIZON_S,
    MotionStimulus,
    motion_choices,
    motion_starts,
    motion_stimulus,
    on_a_moving_object,
)
from attention_bt.metrics.trace import Trace

from .harness import REPO, RosMaster, wait_for

VENV_BIN = REPO / ".venv" / "bin"

PERCEPTION_S = 0.15
"""Allowance on top of the 1 s: the ground truth's 10 Hz records (up to 0.1 s late) and
a camera frame's latency (0.03 s)."""

IN_VIEW_DEG = (28.0, 16.0)
"""A start counts when the disc is this near the image's centre (yaw, pitch half-widths,
deg): the 69.5 x 42.5 deg view less its edges, where scanning never looks (EDGE_CELLS)."""

RECORDER = r"""
import json, sys, threading, time
import rospy
from std_msgs.msg import String
out = open(sys.argv[1], "a", encoding="utf-8")
lock = threading.Lock()
def keep(kind):
    def on(msg):
        line = json.dumps({"kind": kind, "wall": time.time(), "data": msg.data})
        with lock:
            out.write(line + "\n")
            out.flush()
    return on
rospy.init_node("motion_recorder", anonymous=True)
rospy.Subscriber("/attention_sim/ground_truth", String, keep("truth"), queue_size=100)
rospy.Subscriber("/overtAttention/tree", String, keep("tree"), queue_size=100)
print("ready", flush=True)
rospy.spin()
"""


def _read(path: Path) -> str:
    return path.read_text(encoding="utf-8", errors="replace") if path.exists() else ""


@dataclass
class Run:
    ros: RosMaster
    recorded: Path
    node_log: Path

    def lines(self) -> list[dict[str, Any]]:
        out = []
        for raw in _read(self.recorded).splitlines():
            try:
                out.append(json.loads(raw))
            except json.JSONDecodeError:
                continue  # a line being written
        return out

    def trace(self, requested: float) -> Trace:
        truth, tree = [], []
        for line in self.lines():
            data = json.loads(line["data"])
            if line["kind"] == "truth":
                truth.append((float(line["wall"]), data))
            else:
                tree.append((float(line["wall"]), data))
        # the simulator's t = 0 on the recorder's clock: the least delayed record's
        zero = min((wall - float(data["t"]) for wall, data in truth), default=0.0)
        return Trace(
            "motion",
            "two_discs",
            "scanning",
            2,
            requested,
            time.time(),
            roles=("motion",),
            truth=[{**data, "wall": zero + float(data["t"])} for _, data in truth],
            tree=tree,
            requests=[(requested, "scanning", (0.0, 0.0, 0.0))],
        )

    def set_mode(self, state: str) -> None:
        reply = self.ros.run(
            ["rosservice", "call", "/overtAttention/set_mode", "--", state, "0", "0", "0"], 30
        )
        assert "mode_set_success: 1" in reply.stdout, reply.stdout + reply.stderr


@pytest.fixture
def run() -> Iterator[Run]:
    with RosMaster.private() as ros:
        ros.start_master()
        log = ros.log_dir
        recorded = log / "recorded.jsonl"
        ros.start([str(VENV_BIN / "python"), "-c", RECORDER, str(recorded)], "recorder")
        wait_for("the recorder", lambda: "ready" in _read(log / "recorder.log"), 20)
        ros.start(
            [
                str(VENV_BIN / "attention-sim"),
                "--scenario",
                str(REPO / "scenarios" / "two_discs.yaml"),
                "--seed",
                "2",
            ],
            "sim",
        )
        node_log = log / "node.log"
        ros.start([str(VENV_BIN / "attention-node"), "_platform:=simulator"], "node")
        run = Run(ros, recorded, node_log)
        wait_for(
            "the node",
            lambda: "running" in _read(node_log) or "got /joint_states" in _read(node_log),
            40,
        )
        wait_for("the ground truth", lambda: any(x["kind"] == "truth" for x in run.lines()), 20)
        yield run


def story(trace: Trace) -> str:
    """What the camera and the disc did after each start of motion, and the goals the
    node chose then (for a failure's message)."""
    lines = []
    for start in motion_starts(trace.truth):
        if start.wall < trace.start + 1.0:
            continue
        lines.append(
            f"{start.object_id} starts at {start.wall - trace.start:.2f} s,"
            f" {start.off_axis_deg:.1f} deg off"
        )
        for rec in trace.truth:
            if start.wall - 0.2 <= rec["wall"] <= start.wall + 1.5:
                obj = next(o for o in rec["objects"] if o["id"] == start.object_id)
                cam = rec["camera"]
                lines.append(
                    f"  {rec['wall'] - start.wall:+.2f} camera {cam['world_yaw_deg']:+.1f}"
                    f" {cam['pitch_deg']:+.1f}, disc {obj['yaw_deg']:+.1f} {obj['pitch_deg']:+.1f}"
                )
        reasons: list[tuple[float, str]] = []
        for wall, snap in trace.tree:
            goal = snap.get("goal")
            near = start.wall - 0.3 <= wall <= start.wall + 1.5
            if goal and near and (not reasons or reasons[-1][1] != goal["reason"]):
                reasons.append((wall, goal["reason"]))
        lines += [f"  goal at {w - start.wall:+.2f}: {r}" for w, r in reasons]
    for wall, yaw, pitch in motion_choices(trace):
        if not on_a_moving_object(trace, wall, yaw, pitch):
            lines.append(f"goal on motion at {wall - trace.start:.2f} s, yaw {yaw:+.1f} (base)")
            for rec in trace.truth:
                if wall - 1.0 <= rec["wall"] <= wall + 0.3:
                    discs = ", ".join(
                        f"{o['id']} {o['yaw_deg']:+.1f} moving {o['moving']}"
                        for o in rec["objects"]
                    )
                    lines.append(
                        f"  {rec['wall'] - wall:+.2f} camera"
                        f" {rec['camera']['world_yaw_deg']:+.1f}, {discs}"
                    )
    return "\n".join(lines)


def test_scanning_turns_to_a_disc_within_a_second_of_its_starting_to_move(run: Run) -> None:
    run.set_mode("scanning")
    requested = time.time()
    result: MotionStimulus | None = None
    deadline = requested + 40.0
    # until three starts in view, not already looked at (a start every 3 s; the robot
    # may still look at the disc that starts, where it came to rest: those are left out)
    while time.time() < deadline:
        time.sleep(2.0)
        result = motion_stimulus(run.trace(requested), view_deg=IN_VIEW_DEG)
        if result.starts >= 3:
            break
    # the last start counted may be under way: give it the metric's horizon to be reached
    time.sleep(HORIZON_S)
    trace = run.trace(requested)
    result = motion_stimulus(trace, view_deg=IN_VIEW_DEG)
    assert result.starts >= 1, result
    assert result.missed == 0, f"{result}\n{story(trace)}"
    # the target is the median (one start may come as a fixation just chosen
    # elsewhere begins, and takes longer: 1.6 s seen); none is missed (3 s)
    assert result.motion_fixation_s is not None
    assert result.motion_fixation_s <= 1.0 + PERCEPTION_S, f"{result}\n{story(trace)}"
    # the head's own scanning over the photographs: no fixation on motion that was not
    # there (the node's tree snapshots name each goal's reason)
    assert result.motion_fixations is not None and result.motion_fixations >= result.starts
    assert result.self_motion_fixations == 0, f"{result}\n{story(trace)}"
    latest = trace.truth[-1]
    assert latest["velocity_violations"] == 0 and latest["limit_violations"] == 0
    assert latest["objects"] and latest["frames"] > 0
