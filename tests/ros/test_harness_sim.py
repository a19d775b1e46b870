"""The original unit-test harness (D5.3 section 6), on the simulator.

As in the original: one test per mode, each of which sets the mode through
``/overtAttention/set_mode``, checks that the reply is 1, and lets the node run. Where
the original then only slept, these tests check what the node *did* against the
simulator's ground truth (where the head, base and camera point; who speaks; who
meets the robot's eyes), never against what the node says about itself.

The node runs for the whole module; each test starts the simulator afresh with its own
scenario, so the robot always starts at the scenario's pose.

Isolation on the session's shared master: other modules leave processes running (a
trajectory server on the default head action name, a status publisher on
``/overtAttention/mode``, a set_mode server). So every topic of this module's
simulator and node lives under :data:`PREFIX`, only statuses whose publisher is our
node are counted, and the module waits until the master hands
``/overtAttention/set_mode`` to our node. The node's private parameters are deleted
from the parameter server before it starts and after it stops: they outlive the node,
and the next node named ``overtAttention`` would take them for its own.

Figures measured (seek times, aim errors, directions) are recorded as test properties:
``pytest --junitxml=report.xml`` writes them into the report.
"""

from __future__ import annotations

import contextlib
import json
import math
import re
import subprocess
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from attention_bt.model.config import load_config
from attention_bt.model.geometry import HeadAngles, Pose2D, wrap_angle
from attention_bt.model.kinematics import aim_error

from .harness import REPO, WAIT_S, RosMaster, wait_for

PREFIX = "/harness"
TRUTH = f"{PREFIX}/ground_truth"
NODE = "/overtAttention"
SIM = "/attention_sim_harness"
VENV_BIN = REPO / ".venv" / "bin"
SCENARIOS = REPO / "scenarios"
SERVICE = "/overtAttention/set_mode"

DWELL_S = 0.8
"""Seeking's dwell per head pose for this module. The default 1.5 s makes the full
circle with nobody there take ~42 s; 0.8 s still spans 8 face detections at each pose
(the simulator's camera runs at 10 Hz, and mutual gaze is checked on every tick, not
only at the end of a dwell), so it finds the same people, in ~30 s."""

CONFIG = load_config(REPO / "config" / "overtAttentionConfiguration.ini")
"""What the node runs with (it reads the same file), for the neutral pose and ranges."""
NEUTRAL = HeadAngles(CONFIG.neutral_yaw, CONFIG.neutral_pitch)
RANGE_TOLERANCE_DEG = 1.0

Record = Callable[[str, object], None]
"""pytest's ``record_property``: measured figures go into the JUnit XML report."""


# --- helpers --------------------------------------------------------------------------


def prefixed_topics(directory: Path) -> Path:
    """The simulator's topics file with every topic moved under :data:`PREFIX`."""
    source = (REPO / "config" / "simulatorTopics.dat").read_text(encoding="utf-8")
    path = directory / "harnessTopics.dat"
    path.write_text(re.sub(r"(\s)/", rf"\1{PREFIX}/", source), encoding="utf-8")
    return path


def topic_names(path: Path) -> dict[str, str]:
    pairs = (line.split() for line in path.read_text(encoding="utf-8").splitlines())
    return {p[0]: p[1] for p in pairs if len(p) == 2 and not p[0].startswith("#")}


def set_mode(state: str, x: float = 0.0, y: float = 0.0, z: float = 0.0) -> int:
    import rospy
    from cssr_system.srv import setMode

    rospy.wait_for_service(SERVICE, timeout=WAIT_S)
    return int(rospy.ServiceProxy(SERVICE, setMode)(state, x, y, z).mode_set_success)


def head(truth: dict[str, Any]) -> HeadAngles:
    h = truth["head"]
    return HeadAngles(math.radians(h["yaw_deg"]), math.radians(h["pitch_deg"]))


def pose(truth: dict[str, Any]) -> Pose2D:
    b = truth["base"]
    return Pose2D.from_wire(b["x"], b["y"], b["theta_deg"])


def camera_yaw(truth: dict[str, Any]) -> float:
    return float(truth["camera"]["world_yaw_deg"])


def person(truth: dict[str, Any], pid: str) -> dict[str, Any]:
    found: dict[str, Any] = next(p for p in truth["people"] if p["id"] == pid)
    return found


def degrees_apart(a: float, b: float) -> float:
    return abs(math.degrees(wrap_angle(math.radians(a - b))))


def fixations(samples: Sequence[dict[str, Any]], still_deg: float = 0.3) -> list[float]:
    """Camera world yaws (degrees) where the head stood still for 3 samples (0.3 s)."""
    found: list[float] = []
    for a, b, c in zip(samples, samples[1:], samples[2:], strict=False):
        yaws = [camera_yaw(s) for s in (a, b, c)]
        if max(yaws) - min(yaws) <= still_deg:
            found.append(yaws[-1])
    return found


def distinct(directions: Sequence[float], apart_deg: float) -> list[float]:
    """Directions that are each at least ``apart_deg`` from every one kept before."""
    kept: list[float] = []
    for d in directions:
        if all(degrees_apart(d, k) >= apart_deg for k in kept):
            kept.append(d)
    return kept


# --- what the test sees ----------------------------------------------------------------


class Observer:
    """The simulator's ground truth and our node's statuses, with arrival times."""

    def __init__(self) -> None:
        import rospy
        from cssr_system.msg import Status
        from std_msgs.msg import String

        self._lock = threading.Lock()
        self._truth: list[tuple[float, dict[str, Any]]] = []
        self._statuses: list[tuple[float, str, int]] = []
        self._subs = [
            rospy.Subscriber(TRUTH, String, self._on_truth, queue_size=50),
            rospy.Subscriber("/overtAttention/mode", Status, self._on_status, queue_size=100),
        ]

    def _on_truth(self, msg: Any) -> None:
        with self._lock:
            self._truth.append((time.monotonic(), json.loads(msg.data)))

    def _on_status(self, msg: Any) -> None:
        if msg._connection_header.get("callerid") != NODE:
            return  # a stray status publisher left by another module
        with self._lock:
            self._statuses.append((time.monotonic(), msg.state, int(msg.value)))

    def forget_truth(self) -> None:
        with self._lock:
            self._truth.clear()

    def truth_since(self, t0: float) -> list[dict[str, Any]]:
        with self._lock:
            return [r for t, r in self._truth if t >= t0]

    def latest(self) -> dict[str, Any] | None:
        with self._lock:
            return self._truth[-1][1] if self._truth else None

    def fresh_truth(self, after: float, timeout: float = WAIT_S) -> dict[str, Any]:
        """The first ground truth record that arrives after ``after``."""
        records: list[dict[str, Any]] = wait_for(
            "fresh ground truth", lambda: self.truth_since(after), timeout
        )
        return records[0]

    def status(self, state: str, values: Sequence[int], since: float) -> tuple[float, int] | None:
        """(arrival, value) of our node's first ``state`` status in ``values`` since then."""
        with self._lock:
            for t, s, v in self._statuses:
                if t >= since and s == state and v in values:
                    return t, v
        return None

    def wait_status(
        self, state: str, values: Sequence[int], since: float, timeout: float
    ) -> tuple[float, int]:
        found: tuple[float, int] = wait_for(
            f"{state}/{'|'.join(map(str, values))} from {NODE}",
            lambda: self.status(state, values, since),
            timeout,
        )
        return found

    def wait_still(self, since: float, timeout: float = WAIT_S) -> dict[str, Any]:
        """The first record after ``since`` at which head and base stopped moving."""

        def settled() -> dict[str, Any] | None:
            records = self.truth_since(since)
            for a, b in zip(records, records[1:], strict=False):
                moved = max(
                    abs(a["head"]["yaw_deg"] - b["head"]["yaw_deg"]),
                    abs(a["head"]["pitch_deg"] - b["head"]["pitch_deg"]),
                    degrees_apart(a["base"]["theta_deg"], b["base"]["theta_deg"]),
                )
                if moved < 0.05:
                    return b
            return None

        record: dict[str, Any] = wait_for("head and base at rest", settled, timeout)
        return record


def ask(observer: Observer, state: str, *location: float) -> float:
    """Set ``state`` through the service, check the reply is 1, and return the time
    from which our node's ``state`` statuses answer this very request.

    Asked for the mode it is already in, the node publishes the previous request's
    status for one more tick (``ReportStatus`` keeps a status of the same state while
    the guard restarts the subtree: see the report), so a test that asked for seeking
    twice could take the first search's seeking/2 for the second's. Asking for
    another mode first, and waiting for its status, rules that out: statuses arrive
    in the order they were sent, and the node was in the other mode then.
    """
    other = "social" if state == "disabled" else "disabled"
    asked = time.monotonic()
    assert set_mode(other) == 1
    since, _ = observer.wait_status(other, (1, 2, 3), asked, timeout=WAIT_S)
    assert set_mode(state, *location) == 1
    return since


def forget_parameters(node: str) -> None:
    """Delete ``node``'s private parameters from the parameter server.

    ``_key:=value`` on a node's command line stays on the server after the node has
    gone, and the next node of that name reads it as its own: this module's
    ``_simulatorTopics`` would move a later module's node onto our topics.
    """
    import rospy

    with contextlib.suppress(KeyError):  # none set
        rospy.delete_param(node)


def connected_peers(node: str, peer: str) -> set[str]:
    """Topics on which ``node`` has a live connection with the node ``peer``."""
    import xmlrpc.client

    import rosgraph.masterapi

    master = rosgraph.masterapi.Master("/harness_probe")
    try:
        node_uri, peer_uri = master.lookupNode(node), master.lookupNode(peer)
        reply: Any = xmlrpc.client.ServerProxy(node_uri).getBusInfo("/harness_probe")
    except (rosgraph.masterapi.Error, OSError):
        return set()
    # outbound rows name the subscriber's caller id, inbound ones the publisher's URI
    return {str(r[4]) for r in reply[2] if r[1] in (peer, peer_uri) and r[5]}


# --- fixtures ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def topics_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return prefixed_topics(tmp_path_factory.mktemp("harness"))


@pytest.fixture(scope="module")
def observer(ros_node: RosMaster) -> Observer:
    return Observer()


@pytest.fixture(scope="module")
def node(ros_node: RosMaster, topics_file: Path, observer: Observer) -> Iterator[Any]:
    """attention-node on the simulator's (prefixed) topics, for the whole module."""
    import rosservice

    forget_parameters(NODE)  # what an earlier module's node was given is not ours
    proc = ros_node.spawn(
        [
            str(VENV_BIN / "attention-node"),
            "_platform:=simulator",
            f"_simulatorTopics:={topics_file}",  # absolute: used as it is
            f"_seekingDwellTime:={DWELL_S}",
            "_initialMode:=disabled",
        ],
        python=False,
    )
    wait_for(
        f"{SERVICE} served by {NODE}",
        lambda: proc.poll() is not None or rosservice.get_service_node(SERVICE) == NODE,
    )
    assert proc.poll() is None, RosMaster.stop_process(proc)
    yield proc
    RosMaster.stop_process(proc)
    forget_parameters(NODE)


@pytest.fixture
def world(
    ros_node: RosMaster, node: Any, topics_file: Path, observer: Observer
) -> Iterator[Callable[[Path], None]]:
    """``world(scenario)`` starts the simulator with it; the test's end stops it."""
    topics = topic_names(topics_file)
    # not the camera: the node subscribes to it only in a mode that reads frames
    inputs = ("JointStates", "RobotPose", "FaceDetection", "SoundLocalization")
    needed = {topics[k] for k in (*inputs, "Wheels")} | {
        f"{topics['Head']}/{t}" for t in ("goal", "cancel", "status", "result", "feedback")
    }
    procs: list[subprocess.Popen[str]] = []

    def start(scenario: Path) -> None:
        assert not procs, "one simulator at a time"
        observer.forget_truth()
        proc = ros_node.spawn(
            [
                str(VENV_BIN / "attention-sim"),
                "--scenario",
                str(scenario),
                "--topics",
                str(topics_file),
                "--truth-topic",
                TRUTH,
                f"__name:={SIM[1:]}",
            ],
            python=False,
        )
        procs.append(proc)
        wait_for(f"{scenario.name} running", lambda: proc.poll() is not None or observer.latest())
        assert proc.poll() is None, RosMaster.stop_process(proc)
        wait_for(
            "the node connected to the simulator's head, base and every input",
            lambda: needed <= connected_peers(NODE, SIM),
        )

    yield start
    for proc in procs:
        out = RosMaster.stop_process(proc)
        assert proc.wait(5) == 0, out[-2000:]


@pytest.fixture
def scenario_file(tmp_path: Path) -> Callable[[str], Path]:
    def write(text: str) -> Path:
        path = tmp_path / "scenario.yaml"
        path.write_text(text, encoding="utf-8")
        return path

    return write


# --- seeking ----------------------------------------------------------------------------


@pytest.mark.parametrize("scenario", ["one_person.yaml", "behind.yaml"])
def test_seeking_reports_2_when_someone_looks_at_the_robot(
    world: Callable[[Path], None], observer: Observer, record_property: Record, scenario: str
) -> None:
    world(SCENARIOS / scenario)
    t0 = ask(observer, "seeking")
    at, value = observer.wait_status("seeking", (2, 3), t0, timeout=60)
    assert value == 2, "seeking gave up with someone looking at the robot"
    truth = observer.fresh_truth(at)
    assert "1" in truth["mutual_gaze"], f"the simulator sees no mutual gaze: {truth}"
    record_property("seek_s", round(at - t0, 1))
    record_property("found_at_base_deg", truth["base"]["theta_deg"])
    record_property("found_at_head_yaw_deg", truth["head"]["yaw_deg"])
    if scenario == "behind.yaml":
        assert degrees_apart(truth["base"]["theta_deg"], 0.0) > 90.0, "found without a turn?"


def test_seeking_reports_3_after_a_full_circle_when_nobody_is_there(
    world: Callable[[Path], None], observer: Observer, record_property: Record
) -> None:
    world(SCENARIOS / "nobody.yaml")
    before = observer.fresh_truth(time.monotonic())
    t0 = ask(observer, "seeking")
    at, value = observer.wait_status("seeking", (2, 3), t0, timeout=90)  # ~30 s
    assert value == 3, "seeking found mutual gaze in an empty room"
    after = observer.wait_still(at)
    turns = after["base_commands"]["commands"] - before["base_commands"]["commands"]
    turned = after["base_commands"]["turned_deg"] - before["base_commands"]["turned_deg"]
    record_property("seek_s", round(at - t0, 1))
    record_property("base_turns", turns)
    record_property("turned_deg", turned)
    record_property("ends_at_base_deg", after["base"]["theta_deg"])
    assert turns == 4
    assert turned == pytest.approx(360.0, abs=5.0)
    assert degrees_apart(after["base"]["theta_deg"], before["base"]["theta_deg"]) <= 3.0


# --- social -----------------------------------------------------------------------------


def test_social_ends_aimed_at_the_person_who_speaks(
    world: Callable[[Path], None], observer: Observer, record_property: Record
) -> None:
    """social_speaker.yaml: a silent face ahead (the nearer, so the more salient) and a
    speaker 25 deg to the right from 2 s on. Social mode glances at the silent face now
    and then (habituation) and darts at noisy voice directions (sound noise ~10 deg),
    so it is judged over the speech: mostly on the speaker, and at rest on them at the
    end."""
    world(SCENARIOS / "social_speaker.yaml")
    t0 = ask(observer, "social")
    observer.wait_status("social", (2,), t0, timeout=WAIT_S)
    wait_for("9 s of the scenario", lambda: (observer.latest() or {}).get("t", 0.0) >= 9.0)
    speech = [r for r in observer.truth_since(t0) if r["t"] >= 3.0]  # 1 s to turn to them
    assert speech and all(r["speaking"] == ["2"] for r in speech)

    def off(record: dict[str, Any], pid: str) -> float:
        bearing = record["base"]["theta_deg"] + person(record, pid)["base_bearing_deg"]
        return degrees_apart(camera_yaw(record), bearing)

    on_speaker = sum(off(r, "2") <= 10.0 for r in speech) / len(speech)
    on_silent = sum(off(r, "1") <= 10.0 for r in speech) / len(speech)
    record_property("share_on_speaker", round(on_speaker, 2))
    record_property("share_on_silent_face", round(on_silent, 2))
    assert on_speaker >= 0.6
    assert on_speaker >= 3 * on_silent
    at_rest = observer.wait_still(time.monotonic())
    record_property("at_rest_off_speaker_deg", round(off(at_rest, "2"), 2))
    assert off(at_rest, "2") <= 10.0, f"at rest {camera_yaw(at_rest):+.1f} deg, not on the speaker"


# --- location ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "point",
    [(1.5, 1.0, 0.8), (-2.0, -0.8, 1.2)],
    ids=["ahead-left at table height", "behind-right: the base turns first"],
)
def test_location_camera_ray_passes_within_2_degrees_of_the_point(
    world: Callable[[Path], None],
    observer: Observer,
    record_property: Record,
    point: tuple[float, float, float],
) -> None:
    world(SCENARIOS / "nobody.yaml")
    t0 = ask(observer, "location", *point)
    at, _ = observer.wait_status("location", (2,), t0, timeout=WAIT_S)
    truth = observer.wait_still(at)
    error = math.degrees(aim_error(head(truth), pose(truth), np.array(point)))
    record_property("aimed_s", round(at - t0, 1))
    record_property("aim_error_deg", round(error, 3))
    record_property("base_deg", truth["base"]["theta_deg"])
    assert error <= 2.0
    if point[0] < 0.0:
        assert degrees_apart(truth["base"]["theta_deg"], 0.0) > 90.0, "the base did not turn"


# --- disabled ---------------------------------------------------------------------------

HEAD_TURNED = """
name: head_turned
description: an empty room, the head turned left and down
robot: {head_yaw_deg: 30.0, head_pitch_deg: 10.0}
people: []
"""


def test_disabled_centres_the_head_and_then_stays_still(
    world: Callable[[Path], None], observer: Observer, scenario_file: Callable[[str], Path]
) -> None:
    world(scenario_file(HEAD_TURNED))
    t0 = ask(observer, "disabled")
    at, _ = observer.wait_status("disabled", (2,), t0, timeout=WAIT_S)
    centred = observer.wait_still(at)
    assert centred["head"]["yaw_deg"] == pytest.approx(math.degrees(NEUTRAL.yaw), abs=2.0)
    assert centred["head"]["pitch_deg"] == pytest.approx(math.degrees(NEUTRAL.pitch), abs=2.0)
    watch_from = time.monotonic()
    time.sleep(3.0)  # disabled: nothing may happen, for a while
    held = observer.truth_since(watch_from)
    # watched for most of the 3 s of the simulator's own clock (not counted in records,
    # which a loaded machine delays or the simulator skips)
    assert held and held[-1]["t"] - held[0]["t"] >= 2.0, "ground truth stopped"
    for record in held:
        assert record["head"] == centred["head"]
        assert record["head_goals"]["goals"] == centred["head_goals"]["goals"]
        assert record["base_commands"]["commands"] == centred["base_commands"]["commands"]


# --- scanning ---------------------------------------------------------------------------


def test_scanning_looks_in_several_directions_within_its_range(
    world: Callable[[Path], None], observer: Observer, record_property: Record
) -> None:
    world(SCENARIOS / "nobody.yaml")
    t0 = ask(observer, "scanning")

    def three_directions() -> list[float]:
        samples = observer.truth_since(t0)
        start = camera_yaw(samples[0]) if samples else 0.0
        moved = [i for i, r in enumerate(samples) if degrees_apart(camera_yaw(r), start) > 1.0]
        # fixations from the first move on: where the head happened to be does not count
        looked = distinct(fixations(samples[moved[0] :]), apart_deg=8.0) if moved else []
        return looked if len(looked) >= 3 else []

    looked = wait_for("fixations in 3 directions at least 8 deg apart", three_directions)
    samples = observer.truth_since(t0)
    record_property("fixation_yaws_deg", [round(d, 1) for d in looked])
    yaw_limit = math.degrees(CONFIG.scan_yaw_limit) + RANGE_TOLERANCE_DEG
    low = math.degrees(CONFIG.scan_pitch_min) - RANGE_TOLERANCE_DEG
    high = math.degrees(CONFIG.scan_pitch_max) + RANGE_TOLERANCE_DEG
    for record in samples:
        assert abs(record["head"]["yaw_deg"]) <= yaw_limit, record["head"]
        assert low <= record["head"]["pitch_deg"] <= high, record["head"]
    assert {r["base"]["theta_deg"] for r in samples} == {0.0}, "scanning turned the base"
