"""Record a session and judge it from the bag alone, then check the judgement against
what the simulator knows really happened (its ground truth, recorded in the same bag
for this test only: ``attention-quality`` never reads it)."""

from __future__ import annotations

import json
import math
import subprocess
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from .harness import REPO, RosMaster, wait_for

VENV_BIN = REPO / ".venv" / "bin"
SECONDS = 24.0


def _read(path: Path) -> str:
    return path.read_text(encoding="utf-8", errors="replace") if path.exists() else ""


@pytest.fixture(scope="module")
def session() -> Iterator[tuple[Path, dict[str, Any]]]:
    with RosMaster.private() as ros:
        ros.start_master()
        log = ros.log_dir
        ros.start(
            [
                str(VENV_BIN / "attention-sim"),
                "--scenario",
                str(REPO / "scenarios" / "three_talking.yaml"),
                "--seed",
                "3",
            ],
            "sim",
        )
        wait_for("the simulator", lambda: "attention-sim ready" in _read(log / "sim.log"), 30)
        ros.start([str(VENV_BIN / "attention-node"), "_platform:=simulator"], "node")
        wait_for("the node", lambda: "got /joint_states" in _read(log / "node.log"), 40)
        bag = ros.home / "session.bag"
        recorder = ros.start(
            [
                str(VENV_BIN / "attention-record"),
                "--platform",
                "simulator",
                "--with-truth",
                "--duration",
                str(SECONDS),
                "--out",
                str(bag),
            ],
            "record",
        )
        wait_for("the recorder", lambda: "recording" in _read(log / "record.log"), 20)
        reply = ros.run(["rosservice", "call", "/overtAttention/set_mode", "social", "0", "0", "0"])
        assert "mode_set_success: 1" in reply.stdout, reply.stdout + reply.stderr
        recorder.wait(SECONDS + 30)
        assert "wrote" in _read(log / "record.log"), _read(log / "record.log")
        analysed = subprocess.run(
            [
                str(VENV_BIN / "attention-quality"),
                "--bag",
                str(bag),
                "--platform",
                "simulator",
                "--out",
                str(ros.home / "plots"),
            ],
            capture_output=True,
            text=True,
            timeout=120,
            check=False,
        )
        assert analysed.returncode == 0, analysed.stderr
        figures = json.loads(analysed.stdout.strip().splitlines()[-1])
        yield bag, figures


def truth_records(bag: Path) -> list[tuple[float, dict[str, Any]]]:
    import rosbag

    out = []
    with rosbag.Bag(str(bag)) as b:
        for _, msg, stamp in b.read_messages(topics=["/attention_sim/ground_truth"]):
            out.append((stamp.to_sec(), json.loads(msg.data)))
    return out


def test_the_bag_judges_the_time_on_a_face_as_the_ground_truth_does(
    session: tuple[Path, dict[str, Any]],
) -> None:
    bag, figures = session
    records = truth_records(bag)
    with_faces = on_face = 0
    for _, truth in records:
        visible = [p for p in truth["people"] if p["visible"]]
        if not visible:
            continue
        with_faces += 1
        off = min(math.hypot(p["camera_yaw_deg"], p["camera_pitch_deg"]) for p in visible)
        on_face += off <= 5.0
    true_share = on_face / with_faces
    assert figures["face_centred_share"] is not None
    # the detector misses 10 % of messages and reports faces late: within 10 points
    assert abs(figures["face_centred_share"] - true_share) <= 0.10, (figures, true_share)


def test_the_bag_times_the_turn_to_a_new_voice_as_the_ground_truth_does(
    session: tuple[Path, dict[str, Any]],
) -> None:
    bag, figures = session
    records = truth_records(bag)
    onsets: list[tuple[float, str]] = []
    speaking_before: set[str] = set()
    for t, truth in records:
        now = set(truth["speaking"])
        onsets.extend((t, pid) for pid in now - speaking_before)
        speaking_before = now
    times = []
    for t, pid in onsets:
        for t2, truth in records:
            person = next((p for p in truth["people"] if p["id"] == pid), None)
            if t2 >= t and person is not None and abs(person["camera_yaw_deg"]) <= 10.0:
                times.append(t2 - t)
                break
    assert times and figures["orient_voice_s"] is not None
    # From the bag: timed from the first sound message (0.1 s after speech starts) to
    # the head within 10 deg of where that one noisy reading (+-10 deg) put the voice,
    # not of the person: a reading that lands near the head counts at once. With six
    # onsets, half of them from a neighbour already nearly in view (0.1 s in the truth),
    # the two medians may fall in different halves (0.14 s against 0.70 s, seen once),
    # so the bag's median must lie among the truth's middle times, 0.4 s either way.
    middle = sorted(times)[1:-1] if len(times) > 2 else sorted(times)
    low, high = middle[0] - 0.4, middle[-1] + 0.4
    assert low <= figures["orient_voice_s"] <= high, (figures, times)


def test_the_bag_reports_motion_limits_and_the_status_timeline(
    session: tuple[Path, dict[str, Any]],
) -> None:
    bag, figures = session
    last = truth_records(bag)[-1][1]
    assert figures["limit_violations"] == last["limit_violations"] == 0
    assert 0.0 < figures["peak_velocity_dps"] <= 200.0 * 1.05
    assert figures["dwells"] >= 3 and 0.25 <= figures["median_dwell_s"] <= 5.0
    assert ("social", 2) in {(s["state"], s["value"]) for s in figures["statuses"]}
