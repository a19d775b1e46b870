"""Inputs that stop arriving, on a real master: joint states and face messages.

The simulator publishes joint states and face messages under ``/sim/...``; test relays
(:mod:`tests.ros.nodes.relay`) carry them to the topics the attention node listens
to, and fall silent on a signal, as a publisher that stops does (not an empty
message). Everything the node does is judged from the simulator's ground truth (its
JSON log: the head goals it received, the camera and the people), never from what the
node says about itself; the node's log is read only for the warning it must give.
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

VENV_BIN = REPO / ".venv" / "bin"
NODES = Path(__file__).resolve().parent / "nodes"
CONFIG = load_config(REPO / "config" / "overtAttentionConfiguration.ini")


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
        rig = Rig(ros, truth, joints, faces, node_log)
        wait_for("the relays", lambda: _read(log / "relay-faces.log").count("ready") == 1, 20)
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
    rig: Rig,
) -> None:
    rig.set_mode("location", 1.5, 1.2, 1.0)  # ahead-left (39 deg)
    wait_for("the first move", lambda: rig.goals() >= 1, 20)
    wait_wall(3.5)
    first = rig.goals()
    rig.set_mode("location", 1.5, -1.2, 1.0)  # ahead-right: a move of 77 deg, 2.4 s
    wait_for("the move right", lambda: rig.goals() > first, 10)
    # under way (10 deg gone, not just sent: on a loaded machine the goal may take a
    # while to reach the head), then /joint_states falls silent mid-move
    wait_for("the head turning right", lambda: camera_yaw(rig.latest()) < 29.0, 5)
    rig.joints.send_signal(signal.SIGUSR1)
    wait_wall(0.2)
    moving = rig.goals()
    # the target jumps back left: the last joint reading is from before the head moved
    # on (planning from such a one asked the original node's head for 20.7 rad/s)
    rig.set_mode("location", 1.5, 1.2, 1.0)
    wait_wall(2.0)
    assert rig.goals() == moving, "a goal was planned without fresh joint states"
    assert rig.latest()["head_goals"]["preempted"] >= 1, "the move under way was not stopped"
    assert "no fresh /joint_states" in _read(rig.node_log)
    resumed = time.monotonic()
    rig.joints.send_signal(signal.SIGUSR2)
    wait_for("a goal after joint states return", lambda: rig.goals() > moving, 5)
    # measured to the ground truth record that shows it (they come at 10 Hz)
    assert time.monotonic() - resumed <= 0.5 + 0.15
    wait_wall(2.0)
    latest = rig.latest()
    assert latest["velocity_violations"] == 0, latest["head_goals"]["last_violation"]
    assert latest["limit_violations"] == 0
    assert "joint states are back" in _read(rig.node_log)


def camera_yaw(record: dict[str, Any]) -> float:
    """Where the camera looks in the world (deg), from a ground-truth record."""
    return float(record["camera"]["world_yaw_deg"])


def _off_axis_deg(record: dict[str, Any], pid: str) -> float:
    person = next(p for p in record["people"] if p["id"] == pid)
    return math.hypot(person["camera_yaw_deg"], person["camera_pitch_deg"])


# motion off: with it on, the camera still sees the walker move and social mode, with
# no face to attend, rightly looks at what moves (tests/behaviours/test_social_motion.py)
@pytest.mark.parametrize("rig", ["walker.yaml _motionStimulus:=false"], indirect=True)
def test_a_face_that_stops_arriving_is_not_chased_and_social_comes_back(rig: Rig) -> None:
    rig.set_mode("social")
    wait_for("social following the walker", lambda: rig.goals() >= 3, 20)
    rig.faces.send_signal(signal.SIGUSR1)  # the face detector falls silent
    wait_wall(CONFIG.staleness_s + 0.3)
    stopped = rig.goals()
    wait_wall(2.5)  # the walker goes on walking
    assert rig.goals() == stopped, "the head chased a face that stopped arriving"
    resumed = time.monotonic()
    rig.faces.send_signal(signal.SIGUSR2)

    def back_on_the_walker() -> bool:
        return _off_axis_deg(rig.latest(), "1") < 8.0

    wait_for("the head back on the walker", back_on_the_walker, 5)
    assert time.monotonic() - resumed <= 1.5 + 0.15
