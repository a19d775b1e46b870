"""The node's health on /diagnostics, and the camera subscribed only when a mode needs
it (scanning; social while motionStimulus is on), on a real master of this module's own.

The simulator (``--ideal``, nobody in the room) serves the head and publishes joint
states, the pose, faces and frames; its faces go to ``/sim/faces`` and reach the node
through a relay (:mod:`tests.ros.nodes.relay`) that falls silent on SIGUSR1, and its
sound goes to ``/sim/sound``, which nothing relays: the node's sound never arrives.
/diagnostics is read by a recorder subprocess
(:mod:`tests.ros.nodes.diagnostics_recorder`), the camera's subscribers from the master's
system state, and whether scanning works from the simulator's ground truth (the head
goals it received).

Rates and delays are judged from what the node measured on its own clock (a status's
age, its tick's periods) and from the simulator's own count of what it published,
never from how soon this process sees a status: a loaded machine delays everything.
"""

from __future__ import annotations

import json
import re
import signal
import subprocess
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from attention_bt.blackboard import AttentionStatus
from attention_bt.model.config import load_config, load_topics
from attention_bt.model.latency import LatencyEstimate
from attention_bt.model.modes import ModeRequest
from ros_adapter.node.health import (
    ERROR,
    OK,
    TICK_RATE_ERROR,
    WARN,
    head_verdict,
    input_verdict,
    latency_verdict,
    mode_verdict,
    tick_verdict,
)

from .harness import REPO, RosMaster, wait_for

VENV_BIN = REPO / ".venv" / "bin"
NODES = Path(__file__).resolve().parent / "nodes"
CONFIG = load_config(REPO / "config" / "overtAttentionConfiguration.ini")
CAMERA_TOPIC = load_topics(REPO / "config" / "simulatorTopics.dat").get(CONFIG.camera)
NODE = "/overtAttention"
DIAGNOSTIC_PERIOD_S = 1.0
"""diagnostic_updater's period (``~diagnostic_period``, not set here: its default)."""


# --- the verdicts, without ROS ---------------------------------------------------------


def test_an_input_is_ok_fresh_warn_stale_and_error_when_it_never_came() -> None:
    common: dict[str, Any] = {"now": 10.0, "since": 0.0, "rate_hz": 10.0, "budget_s": 0.5}
    fresh = input_verdict("/f", newest=9.8, ever=True, **common)
    assert (fresh.level, fresh.message) == (OK, "10.0 Hz, newest 0.20 s old")
    stale = input_verdict("/f", newest=9.4, ever=True, **common)
    assert stale.level == WARN and stale.message.startswith("stale: newest 0.60 s old")
    never = input_verdict("/f", newest=None, ever=False, **common)
    assert (never.level, never.message) == (ERROR, "never arrived (10.0 s since subscribing)")
    early = input_verdict("/f", newest=None, ever=False, **{**common, "since": 9.7})
    assert early.level == OK and "no message yet" in early.message
    jumped = input_verdict("/f", newest=12.0, ever=True, **common)
    assert jumped.level == WARN and "clock jumped back" in jumped.message
    unsubscribed: dict[str, Any] = {**common, "since": None}
    unneeded = input_verdict(
        "/c", newest=None, ever=False, needed=False, mode="seeking", **unsubscribed
    )
    assert (unneeded.level, unneeded.message) == (OK, "not needed in seeking")
    again = input_verdict("/c", newest=3.0, ever=True, **{**common, "since": 8.0})
    assert again.level == WARN and "nothing since subscribing 2.0 s ago" in again.message


def test_the_tick_warns_when_slow_or_irregular_and_errs_when_far_too_slow() -> None:
    assert tick_verdict([0.05] * 100, 20.0).level == OK
    assert tick_verdict([0.05] * 94 + [0.2] * 6, 20.0).level == WARN  # p95 off by 150 ms
    assert tick_verdict([0.06] * 100, 20.0).level == WARN  # 16.7 Hz
    assert tick_verdict([0.2] * 100, 20.0).level == ERROR  # 5 Hz
    assert tick_verdict([], 20.0).level == OK


def test_head_and_mode_verdicts() -> None:
    assert head_verdict("/h", True).level == OK
    assert head_verdict("/h", False).level == ERROR
    verdict = mode_verdict(
        ModeRequest("seeking", 3), ModeRequest("seeking", 3), AttentionStatus("seeking", 1)
    )
    assert (verdict.level, verdict.message) == (OK, "seeking/1")
    assert ("running", "seeking") in verdict.values
    assert mode_verdict(None, None, None).message == "no mode requested yet"


def test_the_face_latency_warns_when_measured_far_from_the_configured_one() -> None:
    unmeasured = latency_verdict(LatencyEstimate(0.15, 1), 0.15)
    assert unmeasured.level == OK and unmeasured.message.startswith("not measured yet")
    near = latency_verdict(LatencyEstimate(0.12, 5, 0.01, trusted=True), 0.15)
    assert (near.level, near.message) == (OK, "measured 0.12 s from the head's turns")
    far = latency_verdict(LatencyEstimate(0.0, 5, 0.01, trusted=True), 0.15)
    assert far.level == WARN and "faceDetectionLatency says 0.15 s" in far.message
    assert ("dated_with_s", "0.00") in far.values


def test_the_camera_is_needed_in_scanning_in_social_while_motion_is_on_and_when_verbose() -> None:
    from ros_adapter.node.sensors import camera_needed

    assert camera_needed(["scanning", "scanning"], False, False) == "scanning reads frames"
    assert camera_needed(["social", "social"], False, True) == "social watches for motion"
    assert camera_needed(["social", "social"], False, False) is None  # motionStimulus false
    assert camera_needed(["disabled", "scanning"], False, False) == "scanning reads frames"
    assert camera_needed(["social", None], False, True) == "social watches for motion"
    for state in ("seeking", "location", "disabled", None):
        assert camera_needed([state, state], False, True) is None
        assert camera_needed([state, state], True, True) == "verbose mode draws on them"


# --- on a real master ------------------------------------------------------------------


@dataclass
class Rig:
    ros: RosMaster
    faces: subprocess.Popen[str]
    diagnostics_log: Path
    truth_log: Path
    node_log: Path

    def statuses(self, name: str, since: float) -> list[dict[str, Any]]:
        """The node's status ``name`` as the recorder got it, from wall time ``since``."""
        out = []
        for raw in _read(self.diagnostics_log).splitlines():
            try:
                line = json.loads(raw)
            except json.JSONDecodeError:
                continue  # a line being written
            if line.get("name") == f"overtAttention: {name}" and line["t"] >= since:
                out.append(line)
        return out

    def newest(self, name: str, since: float = 0.0) -> dict[str, Any] | None:
        found = self.statuses(name, since)
        return found[-1] if found else None

    def wait_level(self, name: str, level: int, since: float) -> dict[str, Any]:
        def reached() -> dict[str, Any] | None:
            status = self.newest(name, since)
            return status if status is not None and status["level"] == level else None

        return wait_for(f"{name} at level {level} on /diagnostics", reached)

    def first_at_level(self, name: str, level: int, since: float) -> dict[str, Any]:
        """The first status ``name`` at ``level`` since ``since`` (not the newest: one
        that this process reads late may have had a later one come meanwhile)."""

        def found() -> dict[str, Any] | None:
            return next((s for s in self.statuses(name, since) if s["level"] == level), None)

        return wait_for(f"{name} at level {level} on /diagnostics", found)

    def beside(self, status: dict[str, Any], name: str) -> dict[str, Any]:
        """The status ``name`` that came in the same DiagnosticArray as ``status``."""
        same = [s for s in self.statuses(name, status["t"]) if s["t"] == status["t"]]
        assert same, f"no {name} status beside {status}"
        return same[0]

    def faces_published_hz(self, window_s: float = 5.0) -> float:
        """The simulator's face messages a second over the last ``window_s`` of its own
        clock (its ground truth counts them): what the node should measure."""
        records = []
        for raw in _read(self.truth_log).splitlines():
            try:
                records.append(json.loads(raw))
            except json.JSONDecodeError:
                continue  # a line being written
        last = records[-1]
        first = next(r for r in records if r["t"] >= last["t"] - window_s)
        count = last["realism"]["face_messages_published"]
        count -= first["realism"]["face_messages_published"]
        return float(count / (last["t"] - first["t"]))

    def goals(self) -> int:
        for raw in reversed(_read(self.truth_log).splitlines()):
            try:
                return int(json.loads(raw)["head_goals"]["goals"])
            except (json.JSONDecodeError, KeyError):
                continue
        return 0

    def set_mode(self, state: str, *xyz: float) -> None:
        args = [str(v) for v in (xyz or (0.0, 0.0, 0.0))]
        reply = self.ros.run(["rosservice", "call", f"{NODE}/set_mode", "--", state, *args], 30)
        assert "mode_set_success: 1" in reply.stdout, reply.stdout + reply.stderr

    def camera_subscribers(self) -> list[str]:
        import rosgraph.masterapi

        master = rosgraph.masterapi.Master(
            "/health_test", master_uri=self.ros.env["ROS_MASTER_URI"]
        )
        _pubs, subs, _srvs = master.getSystemState()
        return next((list(nodes) for topic, nodes in subs if topic == CAMERA_TOPIC), [])

    def node_says(self) -> str:
        return _read(self.node_log)


def _read(path: Path) -> str:
    return path.read_text(encoding="utf-8", errors="replace") if path.exists() else ""


def sim_topics(directory: Path) -> Path:
    """The simulator's topic file with its faces and sound moved under /sim."""
    text = (REPO / "config" / "simulatorTopics.dat").read_text(encoding="utf-8")
    text = re.sub(r"(FaceDetection\s+)/faceDetection/data", r"\1/sim/faces", text)
    text = re.sub(r"(SoundLocalization\s+)/soundDetection/direction", r"\1/sim/sound", text)
    path = directory / "healthTopics.dat"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def rig() -> Iterator[Rig]:
    with RosMaster.private() as ros:
        ros.start_master()
        log = ros.log_dir
        python = str(VENV_BIN / "python")
        recorder = ros.start([python, str(NODES / "diagnostics_recorder.py")], "diagnostics")
        faces = ros.start(
            [
                python,
                str(NODES / "relay.py"),
                "/sim/faces",
                "/faceDetection/data",
                "cssr_system/face_detection_msg_file",
            ],
            "relay-faces",
        )
        truth = log / "truth.jsonl"
        ros.start(
            [
                str(VENV_BIN / "attention-sim"),
                "--scenario",
                str(REPO / "scenarios" / "nobody.yaml"),
                "--topics",
                str(sim_topics(ros.home)),
                "--ideal",
                "--log",
                str(truth),
            ],
            "sim",
        )
        ros.start(
            [str(VENV_BIN / "attention-node"), "_platform:=simulator", "_initialMode:=disabled"],
            "node",
        )
        rig = Rig(ros, faces, log / "diagnostics.log", truth, log / "node.log")
        wait_for(
            "the relay and the recorder",
            lambda: (
                "ready" in _read(log / "relay-faces.log")
                and "ready" in _read(log / "diagnostics.log")
            ),
            20,
        )
        wait_for(
            "fresh faces on /diagnostics",
            lambda: (rig.newest("faces") or {}).get("level") == OK,
            40,
        )
        assert recorder.poll() is None
        yield rig


def test_diagnostics_report_every_input_the_tick_the_head_and_the_mode(
    rig: Rig, record_property: Any
) -> None:
    t0 = time.time()
    rig.wait_level("head", OK, t0)
    ok = {name: rig.wait_level(name, OK, t0) for name in ("faces", "joints", "pose", "mode")}
    for status in ok.values():
        assert status["hardware_id"] == "pepper-attention"
    joints = ok["joints"]
    assert float(joints["values"]["rate_hz"]) > 30.0  # 50 Hz
    assert float(joints["values"]["budget_s"]) == CONFIG.joint_state_timeout_s
    # 10 Hz, as the simulator published them (its clock and count, not a nominal rate
    # that a loaded simulator may not keep)
    faces = float(ok["faces"]["values"]["rate_hz"])
    published = rig.faces_published_hz()
    record_property("faces_hz", {"node": faces, "simulator": round(published, 2)})
    assert abs(faces - published) <= 0.2 * published, (faces, published)
    # The tick's rate and jitter as the node measured them on its clock, and a verdict
    # that says what they show: never faster than tickRate (its deadlines are a period
    # apart; 3 %: the window's first tick may be late), and OK, or WARN (slow or
    # irregular) when a loaded machine wakes the node late, never ERROR (half the rate)
    tick = wait_for("the tick on /diagnostics", lambda: rig.newest("tick", t0))
    assert tick["hardware_id"] == "pepper-attention"
    assert float(tick["values"]["target_hz"]) == CONFIG.tick_rate_hz
    rate = float(tick["values"]["rate_hz"])
    record_property("tick", tick["message"])
    assert TICK_RATE_ERROR * CONFIG.tick_rate_hz <= rate <= 1.03 * CONFIG.tick_rate_hz, tick
    assert tick["level"] == OK or (
        tick["level"] == WARN and tick["message"].startswith(("slow:", "irregular:"))
    ), tick
    # nothing relays the simulator's sound: it never arrived
    sound = rig.wait_level("sound", ERROR, t0)
    assert sound["message"].startswith("never arrived")
    assert ok["mode"]["values"]["requested"] == "disabled"
    camera = rig.wait_level("camera", OK, t0)
    assert camera["message"] == "not needed in disabled"
    latency = rig.wait_level("face latency", OK, t0)  # the head has not turned: unmeasured
    assert latency["values"]["configured_s"] == f"{CONFIG.face_detection_latency_s:.2f}"


def test_faces_that_stop_read_warn_within_2_s_and_ok_once_back(
    rig: Rig, record_property: Any
) -> None:
    rig.faces.send_signal(signal.SIGUSR1)  # the face detector falls silent
    paused = time.time()
    try:
        stale = rig.first_at_level("faces", WARN, paused)
    finally:
        resumed = time.time()
        rig.faces.send_signal(signal.SIGUSR2)
    assert stale["message"].startswith("stale: newest")
    # Within 2 s by the node's own clock: the first status after the newest face grew
    # older than the budget, one updater period later at most, plus the tick that
    # published it (the longest of the node's recent tick periods, in the same array)
    age = float(stale["values"]["age_s"])
    tick = rig.beside(stale, "tick")
    longest = float(tick["values"]["longest_period_ms"]) / 1000.0
    record_property("stale_at_age_s", age)
    assert CONFIG.staleness_s < age <= CONFIG.staleness_s + DIAGNOSTIC_PERIOD_S + longest + 0.01
    back = rig.wait_level("faces", OK, resumed)
    assert float(back["values"]["age_s"]) <= CONFIG.staleness_s


def test_the_camera_is_subscribed_only_while_scanning_or_social_and_scanning_still_works(
    rig: Rig,
) -> None:
    assert NODE not in rig.camera_subscribers(), "subscribed to the camera in disabled"
    waiting = [line for line in rig.node_says().splitlines() if "waiting for" in line]
    assert waiting and not any(CAMERA_TOPIC in line for line in waiting)

    goals = rig.goals()
    t0 = time.time()
    rig.set_mode("scanning")
    wait_for("the node subscribed to the camera", lambda: NODE in rig.camera_subscribers())
    wait_for("scanning head goals", lambda: rig.goals() >= goals + 2)
    camera = rig.wait_level("camera", OK, t0)
    wait_for(
        "camera frames counted on /diagnostics",
        lambda: float((rig.newest("camera", t0) or camera)["values"]["rate_hz"]) > 3.0,
    )

    # social watches for motion while nobody is there (motionStimulus is on): it keeps
    # the camera, and its frames keep arriving
    t_social = time.time()
    rig.set_mode("social")

    def social_reported() -> dict[str, Any] | None:
        mode = rig.newest("mode", t_social)
        return mode if mode is not None and mode["values"]["requested"] == "social" else None

    since = float(wait_for("social on /diagnostics", social_reported)["t"])
    assert NODE in rig.camera_subscribers(), "no camera subscription in social"
    camera = rig.wait_level("camera", OK, since)
    assert not camera["message"].startswith("not needed"), camera["message"]

    def frames_arriving() -> bool:
        newest = rig.newest("camera", since) or camera
        return newest["level"] == OK and float(newest["values"]["rate_hz"]) > 3.0

    # (the node's count over 5 s: waited for, as a loaded simulator renders frames late)
    wait_for("camera frames in social counted on /diagnostics", frames_arriving)

    for state, xyz in (("seeking", ()), ("location", (2.0, 0.5, 1.0)), ("disabled", ())):
        t1 = time.time()
        rig.set_mode(state, *xyz)

        def reported(state: str = state, t1: float = t1) -> bool:
            mode = rig.newest("mode", t1)
            return mode is not None and mode["values"]["requested"] == state

        wait_for(f"{state} on /diagnostics", reported)
        wait_for(f"no camera subscription in {state}", lambda: NODE not in rig.camera_subscribers())
        camera = rig.wait_level("camera", OK, t1)
        assert camera["message"] == f"not needed in {state}"
    said = rig.node_says()
    assert said.count(f"camera {CAMERA_TOPIC}: subscribing (scanning reads frames)") == 1
    assert said.count(f"camera {CAMERA_TOPIC}: not subscribed (not needed in seeking)") == 1
    assert f"camera {CAMERA_TOPIC}: not subscribed (not needed in social)" not in said


def test_the_node_asks_the_master_for_a_cached_parameter_once(rig: Rig) -> None:
    # diagnostic_updater reads ~diagnostic_period every 0.25 s and rospy's logging
    # /rosout_disable_topics_generation on every line: from rospy's cache when set,
    # from the master (blocking the caller) when not; the node sets both
    wait_for("two updates of the node's diagnostics", lambda: len(rig.statuses("tick", 0.0)) >= 2)
    master_log = Path(rig.ros.env["ROS_LOG_DIR"]) / "master.log"
    lookups = [
        line
        for line in master_log.read_text(encoding="utf-8").splitlines()
        if "+CACHEDPARAM" in line and line.endswith(" by /overtAttention")
    ]
    for param in ("/overtAttention/diagnostic_period", "/rosout_disable_topics_generation"):
        asked = sum(f"[{param}]" in line for line in lookups)
        assert asked <= 1, f"{param}: {asked} lookups on the master"
