"""Engagement and the voice policy on a real master (issue 14): the node under
``_engagementMode:=full`` stays on the person it is engaged with while two others talk,
and under ``_voiceOutsideView:=orient`` it turns to a voice from outside the view
although a face is in view.

Each test has a master of its own (``RosMaster.private()``), the attention node
(``_platform:=simulator``, started in social mode by ``_initialMode:=social`` so that no
service call has to race the script, and the parameter under test), then the simulator
on the scenario (its script starts with it), and a small subscriber process that
records the simulator's ground truth topic. Everything is judged from that ground
truth, by the social metrics' criteria (:mod:`attention_bt.metrics`), on the
simulator's own clock (the records' ``t``: seconds since the script started).
"""

from __future__ import annotations

import json
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from attention_bt.metrics.social import ORIENT_WITHIN_DEG
from attention_bt.metrics.trace import ON_FACE_WITHIN_DEG, WARMUP_S, aimed_at, off_axis_deg
from attention_bt.sim.world import load_scenario

from .harness import REPO, RosMaster, wait_for

VENV_BIN = REPO / ".venv" / "bin"
SCENARIOS = REPO / "scenarios"

RECORDER = r"""
import json, sys, threading, time
import rospy
from std_msgs.msg import String
out = open(sys.argv[1], "a", encoding="utf-8")
lock = threading.Lock()
def on(msg):
    with lock:
        out.write(json.dumps({"wall": time.time(), "data": msg.data}) + "\n")
        out.flush()
rospy.init_node("engagement_recorder", anonymous=True)
rospy.Subscriber("/attention_sim/ground_truth", String, on, queue_size=100)
print("ready", flush=True)
rospy.spin()
"""

FULL_WINDOW_S = 11.0
"""How long the fully engaged test watches (s of the script, after the warm-up): three
whole turns of the others talking (person 2 at 2-4 s, person 3 at 6-8 s, person 2
again at 10-12 s)."""

FULL_SHARE = 0.90
"""The least share of that time on the engaged person (the benchmark's target is 95 %
over 20 s; 10 s of 10 Hz records leave less room for the first aim)."""

ORIENT_WITHIN_S = 1.5
"""A voice from outside the view is turned to within this long (s; the benchmark's
median target is 1.0 s). The records come at 10 Hz, so a latency reads up to 0.1 s
late, never early."""


def _read(path: Path) -> str:
    return path.read_text(encoding="utf-8", errors="replace") if path.exists() else ""


class Rig:
    """The running processes and the recorded ground truth."""

    def __init__(self, ros: RosMaster, recorded: Path) -> None:
        self.ros = ros
        self.recorded = recorded

    def truth(self) -> list[dict[str, Any]]:
        out = []
        for raw in _read(self.recorded).splitlines():
            try:
                line = json.loads(raw)
                out.append(json.loads(line["data"]))
            except (json.JSONDecodeError, KeyError):
                continue  # a line being written
        return out

    def until_script(self, t: float, timeout: float) -> list[dict[str, Any]]:
        """Wait for a record at script time ``t`` or later; all records by then."""

        def probe() -> list[dict[str, Any]] | None:
            records = self.truth()
            return records if records and records[-1]["t"] >= t else None

        return wait_for(f"the ground truth at {t:g} s", probe, timeout)


@contextmanager
def rig(scenario: str, params: Sequence[str]) -> Iterator[Rig]:
    with RosMaster.private() as ros:
        ros.start_master()
        log = ros.log_dir
        recorded = log / "truth.jsonl"
        ros.start([str(VENV_BIN / "python"), "-c", RECORDER, str(recorded)], "recorder")
        node_log = log / "node.log"
        node = [str(VENV_BIN / "attention-node"), "_platform:=simulator", "_initialMode:=social"]
        ros.start([*node, *params], "node")
        # the node is up (its configuration line) and the recorder subscribed: the
        # script starts with the simulator, so nothing of it is missed
        wait_for("the node", lambda: " Hz, head " in _read(node_log), 30)
        wait_for("the recorder", lambda: "ready" in _read(log / "recorder.log"), 20)
        sim = [str(VENV_BIN / "attention-sim"), "--scenario", str(SCENARIOS / scenario)]
        ros.start([*sim, "--seed", "1"], "sim")
        box = Rig(ros, recorded)
        wait_for("the ground truth", box.truth, 20)
        yield box


def story(records: Sequence[dict[str, Any]]) -> str:
    """Where the camera was, each time that changed (for a failure's message)."""
    lines: list[str] = []
    last: str | None = "start"
    for r in records:
        on = aimed_at(r, ON_FACE_WITHIN_DEG)
        if on != last:
            offs = {
                p["id"]: round(off_axis_deg(p["camera_yaw_deg"], p["camera_pitch_deg"]), 1)
                for p in r["people"]
            }
            lines.append(f"{r['t']:6.2f} s on {on}, off-axis {offs}, speaking {r['speaking']}")
            last = on
    return "\n".join(lines)


def test_fully_engaged_stays_on_the_near_person_while_the_others_talk(
    record_property: Any,
) -> None:
    began = time.monotonic()
    with rig("engaged_two_talking.yaml", ["_engagementMode:=full"]) as box:
        records = box.until_script(WARMUP_S + FULL_WINDOW_S, 60)
    watched = [r for r in records if WARMUP_S <= r["t"] < WARMUP_S + FULL_WINDOW_S]
    # the records (10 Hz) cover the window on the simulator's clock (counted, they would
    # also count the ticks a loaded simulator skips)
    assert watched and watched[-1]["t"] - watched[0]["t"] >= 0.9 * FULL_WINDOW_S, len(watched)
    talked = {pid for r in watched for pid in r["speaking"]}
    assert talked == {"2", "3"}, talked  # both others talked meanwhile
    on = sum(1 for r in watched if aimed_at(r, ON_FACE_WITHIN_DEG) == "1")
    share = on / len(watched)
    record_property("share_on_person_1", round(share, 3))
    record_property("wall_s", round(time.monotonic() - began, 1))
    assert share >= FULL_SHARE, f"{share:.2f} on person 1\n{story(watched)}"


def test_orient_policy_turns_to_a_voice_from_outside_the_view(record_property: Any) -> None:
    # voice_side.yaml: person 1 (-60 deg) speaks first, into an empty view, and is
    # turned to (D5.3's case 3); person 2 (+50 deg, 110 deg away: outside the view)
    # speaks next, while person 1's face is in view: D5.3 ignores that voice
    began = time.monotonic()
    scenario = load_scenario(SCENARIOS / "voice_side.yaml")
    assert scenario.repeat is None  # script time is the records' t
    (person2,) = [p for p in scenario.people if p.id == "2"]
    onset, end = person2.speaks[0]
    with rig("voice_side.yaml", ["_voiceOutsideView:=orient"]) as box:
        records = box.until_script(onset + ORIENT_WITHIN_S, 60)
    at_onset = next(r for r in records if r["t"] >= onset)
    seen = {p["id"]: bool(p["visible"]) for p in at_onset["people"]}
    assert seen == {"1": True, "2": False}, f"{seen}\n{story(records)}"  # the case tested
    reached = next(
        (
            r["t"] - onset
            for r in records
            if onset <= r["t"] <= end
            for p in r["people"]
            if p["id"] == "2"
            and off_axis_deg(p["camera_yaw_deg"], p["camera_pitch_deg"]) <= ORIENT_WITHIN_DEG
        ),
        None,
    )
    record_property("orient_s", reached)
    record_property("wall_s", round(time.monotonic() - began, 1))
    assert reached is not None and reached <= ORIENT_WITHIN_S, f"{reached}\n{story(records)}"
