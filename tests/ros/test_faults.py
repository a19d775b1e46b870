"""Inputs that stop arriving, on a real master: joint states and face messages.

The simulator publishes joint states and face messages under ``/sim/...``; test relays
(:mod:`tests.ros.nodes.relay`) carry them to the topics the attention node listens
to, and fall silent on a signal, as a publisher that stops does (not an empty
message). Everything the node does is judged from the simulator's ground truth (its
JSON log: the head goals it received, the camera and the people), never from what the
node says about itself; the node's log is read only for the warning it must give.

How soon the node answers an input's return is measured between stamps: from the
relay's ROS time as it publishes the first message back to the stamp of the node's goal
or to the ground truth record that shows the head there (the records put on the ROS
clock by :mod:`tests.ros.nodes.timing_recorder`), not by when this process notices.
"""

from __future__ import annotations

import json
import math
import re
import signal
import subprocess
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from attention_bt.model.config import load_config

from .harness import REPO, RosMaster, wait_for
from .nodes.timing_recorder import truth_clock

VENV_BIN = REPO / ".venv" / "bin"
NODES = Path(__file__).resolve().parent / "nodes"
CONFIG = load_config(REPO / "config" / "overtAttentionConfiguration.ini")


TRUTH_PERIOD_S = 0.1
"""The ground truth comes at 10 Hz: the record that shows a change is up to this late."""


@dataclass
class Rig:
    ros: RosMaster
    truth_log: Path
    joints: subprocess.Popen[str]
    faces: subprocess.Popen[str]
    node_log: Path

    def truth(self) -> list[dict[str, Any]]:
        if not self.truth_log.exists():
            return []
        out = []
        for raw in self.truth_log.read_text(encoding="utf-8").splitlines():
            try:
                out.append(json.loads(raw))
            except json.JSONDecodeError:
                continue  # a line being written
        return out

    def latest(self) -> dict[str, Any]:
        records = self.truth()
        assert records, "no ground truth yet"
        return records[-1]

    def goals(self) -> int:
        return int(self.latest()["head_goals"]["goals"])

    def set_mode(self, state: str, *xyz: float) -> None:
        args = [str(v) for v in (xyz or (0.0, 0.0, 0.0))]
        reply = self.ros.run(
            ["rosservice", "call", "/overtAttention/set_mode", "--", state, *args], 30
        )
        assert "mode_set_success: 1" in reply.stdout, reply.stdout + reply.stderr

    def back_at(self, relay: str) -> float:
        """The ROS time at which ``relay`` (its log's name) published again after its
        pause: the input's return, as the node sees it."""

        def said() -> float | None:
            found = re.search(r"back at=([\d.]+)", _read(self.ros.log_dir / f"{relay}.log"))
            return float(found.group(1)) if found else None

        return wait_for(f"{relay} publishing again", said)

    def timing(self) -> list[dict[str, Any]]:
        """The timing recorder's lines: goals sent, ground truth arrivals."""
        out = []
        for raw in _read(self.ros.log_dir / "timing.log").splitlines():
            try:
                out.append(json.loads(raw))
            except json.JSONDecodeError:
                continue  # a line being written
        return out

    def goal_sent_after(self, at: float) -> float | None:
        """The stamp of the first head goal sent at ROS time ``at`` or later."""
        return next((g["goal"] for g in self.timing() if "goal" in g and g["goal"] >= at), None)


def sim_topics(directory: Path) -> Path:
    """The simulator's topic file with joint states and faces moved under /sim."""
    text = (REPO / "config" / "simulatorTopics.dat").read_text(encoding="utf-8")
    text = re.sub(r"(JointStates\s+)/joint_states", r"\1/sim/joint_states", text)
    text = re.sub(r"(FaceDetection\s+)/faceDetection/data", r"\1/sim/faces", text)
    path = directory / "faultTopics.dat"
    path.write_text(text, encoding="utf-8")
    return path


def _read(path: Path) -> str:
    return path.read_text(encoding="utf-8", errors="replace") if path.exists() else ""


@pytest.fixture
def rig(request: pytest.FixtureRequest) -> Iterator[Rig]:
    scenario, *node_params = getattr(request, "param", "one_person.yaml").split()
    with RosMaster.private() as ros:
        ros.start_master()
        log = ros.log_dir
        truth = log / "truth.jsonl"
        python = str(VENV_BIN / "python")
        relay = str(NODES / "relay.py")
        joints = ros.start(
            [python, relay, "/sim/joint_states", "/joint_states", "sensor_msgs/JointState"],
            "relay-joints",
        )
        faces = ros.start(
            [
                python,
                relay,
                "/sim/faces",
                "/faceDetection/data",
                "cssr_system/face_detection_msg_file",
            ],
            "relay-faces",
        )
        ros.start(
            [
                str(VENV_BIN / "attention-sim"),
                "--scenario",
                str(REPO / "scenarios" / scenario),
                "--topics",
                str(sim_topics(ros.home)),
                "--seed",
                "2",
                "--log",
                str(truth),
            ],
            "sim",
        )
        node_log = log / "node.log"
        node = [str(VENV_BIN / "attention-node"), "_platform:=simulator", *node_params]
        ros.start(node, "node")
        ros.start([python, str(NODES / "timing_recorder.py")], "timing")
        rig = Rig(ros, truth, joints, faces, node_log)
        wait_for("the relays", lambda: _read(log / "relay-faces.log").count("ready") == 1, 20)
        wait_for("the timing recorder", lambda: "ready" in _read(log / "timing.log"), 20)
        wait_for(
            "the node",
            lambda: "running" in _read(node_log) or "got /joint_states" in _read(node_log),
            40,
        )
        wait_for("the ground truth", lambda: rig.truth(), 20)
        yield rig


def wait_wall(seconds: float) -> None:
    time.sleep(seconds)


# a slow head (60 deg/s): the moves last seconds, so "mid-move" holds on a busy machine
@pytest.mark.parametrize("rig", ["one_person.yaml _peakHeadVelocity:=60"], indirect=True)
def test_lost_joint_states_hold_the_head_and_it_moves_again_within_half_a_second(
    rig: Rig, record_property: Any
) -> None:
    rig.set_mode("location", 1.5, 1.2, 1.0)  # ahead-left (39 deg)
    wait_for("the first move", lambda: rig.goals() >= 1, 20)
    wait_wall(3.5)
    first = rig.goals()
    rig.set_mode("location", 1.5, -1.2, 1.0)  # ahead-right: a move of 77 deg, 2.4 s
    wait_for("the move right", lambda: rig.goals() > first)
    # under way (10 deg gone, not just sent: on a loaded machine the goal may take a
    # while to reach the head), then /joint_states falls silent mid-move
    wait_for("the head turning right", lambda: camera_yaw(rig.latest()) < 29.0)
    rig.joints.send_signal(signal.SIGUSR1)
    wait_wall(0.2)
    moving = rig.goals()
    # the target jumps back left: the last joint reading is from before the head moved
    # on (planning from such a one asked the original node's head for 20.7 rad/s)
    rig.set_mode("location", 1.5, 1.2, 1.0)
    wait_wall(2.0)
    assert rig.goals() == moving, "a goal was planned without fresh joint states"
    wait_for("the move under way stopped", lambda: rig.latest()["head_goals"]["preempted"] >= 1)
    wait_for("the node's warning", lambda: "no fresh /joint_states" in _read(rig.node_log))
    rig.joints.send_signal(signal.SIGUSR2)
    back = rig.back_at("relay-joints")
    sent = wait_for("a goal after joint states return", lambda: rig.goal_sent_after(back))
    wait_for("the goal at the head", lambda: rig.goals() > moving)
    record_property("moved_again_s", round(sent - back, 3))
    assert sent - back <= 0.5, f"the head moved {sent - back:.3f} s after the joint states"
    wait_wall(2.0)
    latest = rig.latest()
    assert latest["velocity_violations"] == 0, latest["head_goals"]["last_violation"]
    assert latest["limit_violations"] == 0
    wait_for("the node's notice", lambda: "joint states are back" in _read(rig.node_log))


def camera_yaw(record: dict[str, Any]) -> float:
    """Where the camera looks in the world (deg), from a ground-truth record."""
    return float(record["camera"]["world_yaw_deg"])


def _off_axis_deg(record: dict[str, Any], pid: str) -> float:
    person = next(p for p in record["people"] if p["id"] == pid)
    return math.hypot(person["camera_yaw_deg"], person["camera_pitch_deg"])


# motion off: with it on, the camera still sees the walker move and social mode, with
# no face to attend, rightly looks at what moves (tests/behaviours/test_social_motion.py)
@pytest.mark.parametrize("rig", ["walker.yaml _motionStimulus:=false"], indirect=True)
def test_a_face_that_stops_arriving_is_not_chased_and_social_comes_back(
    rig: Rig, record_property: Any
) -> None:
    rig.set_mode("social")
    wait_for("social following the walker", lambda: rig.goals() >= 3, 20)
    rig.faces.send_signal(signal.SIGUSR1)  # the face detector falls silent
    wait_wall(CONFIG.staleness_s + 0.3)
    stopped = rig.goals()
    wait_wall(2.5)  # the walker goes on walking
    assert rig.goals() == stopped, "the head chased a face that stopped arriving"
    rig.faces.send_signal(signal.SIGUSR2)
    back = rig.back_at("relay-faces")

    def back_on_the_walker() -> float | None:
        """When (ROS time) the first record after the faces' return has the camera on
        the walker."""
        timing = rig.timing()
        if not any("truth" in line for line in timing):
            return None  # (the recorder has had the ground truth from the start)
        zero = truth_clock(timing)
        on = (r for r in rig.truth() if zero + r["t"] >= back and _off_axis_deg(r, "1") < 8.0)
        return next((zero + r["t"] for r in on), None)

    on = wait_for("the head back on the walker", back_on_the_walker)
    took = on - back
    record_property("back_on_the_walker_s", round(took, 3))
    assert took <= 1.5 + TRUTH_PERIOD_S, f"back on the walker {took:.2f} s after the faces"
