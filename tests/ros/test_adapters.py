"""The ROS adapters against a real master: sensors, head action, base, mode service.

Inputs and action servers run as subprocesses (``nodes/adapter_*.py``); the adapter
under test lives in the test process, on the session's one rospy node. Every test
uses names of its own, so servers other tests leave running cannot answer for it.
Nothing sleeps for a fixed time to make something happen: waits poll with deadlines,
long ones (a loaded machine is slow, and a wait ends as soon as what it waits for
comes); how fast something happens is judged from stamps, never from a wait's timeout.
"""

from __future__ import annotations

import itertools
import logging
import math
import queue
import re
import subprocess
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
import pytest

from attention_bt.blackboard import AttentionStatus
from attention_bt.model.config import AttentionConfig, TopicMap
from attention_bt.model.geometry import HeadAngles
from attention_bt.model.limits import PEPPER_HEAD
from attention_bt.model.modes import ModeInbox
from attention_bt.model.motion import minimum_jerk
from attention_bt.ports import MoveStatus

from .harness import WAIT_S, RosMaster, wait_for
from .nodes import adapter_publisher as pub

NODES = Path(__file__).parent / "nodes"
_names = itertools.count(1)
T = TypeVar("T")


def unique(stem: str) -> str:
    return f"/adapter_test/{stem}_{next(_names)}"


class Lines:
    """A subprocess's output lines, read on a thread so a wait can time out."""

    def __init__(self, proc: subprocess.Popen[str]) -> None:
        self.proc = proc
        self._queue: queue.Queue[str] = queue.Queue()
        self.seen: list[str] = []
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            self._queue.put(line.rstrip("\n"))

    def expect(self, pattern: str, timeout: float = WAIT_S) -> re.Match[str]:
        for line in self.seen:
            match = re.search(pattern, line)
            if match:
                self.seen.remove(line)
                return match
        deadline = time.monotonic() + timeout
        while (left := deadline - time.monotonic()) > 0:
            try:
                line = self._queue.get(timeout=min(left, 0.1))
            except queue.Empty:
                if self.proc.poll() is not None and self._queue.empty():
                    break
                continue
            match = re.search(pattern, line)
            if match:
                return match
            self.seen.append(line)
        raise AssertionError(f"no line matching {pattern!r}; got {self.seen}")


@pytest.fixture
def spawn(ros_node: RosMaster) -> Iterator[Callable[..., Lines]]:
    """Start a node script from nodes/; every one started is stopped after the test."""
    procs: list[subprocess.Popen[str]] = []

    def start(script: str, *args: str) -> Lines:
        proc = ros_node.spawn([str(NODES / script), *args])
        procs.append(proc)
        return Lines(proc)

    yield start
    for proc in procs:
        RosMaster.stop_process(proc)


# --- sensors -------------------------------------------------------------------------


def topic_map(prefix: str) -> TopicMap:
    return TopicMap(
        {
            "FrontCamera": f"{prefix}/image",
            "JointStates": f"{prefix}/joints",
            "FaceDetection": f"{prefix}/faces",
            "SoundLocalization": f"{prefix}/sound",
            "RobotPose": f"{prefix}/pose",
        },
        source="test",
    )


@pytest.fixture
def sensors(ros_node: RosMaster) -> Iterator[Callable[[str], Any]]:
    import rospy

    from ros_adapter.node.sensors import RosSensorSource

    made: list[RosSensorSource] = []

    def make(prefix: str) -> RosSensorSource:
        source = RosSensorSource(
            topic_map(prefix), AttentionConfig(camera="FrontCamera"), clock=rospy.get_time
        )
        made.append(source.start())
        return source

    yield make
    for source in made:
        source.stop()


def all_inputs(source: Any) -> Any:
    """A snapshot holding every input, each (but the pose) seen with a joint reading.

    Topics connect in any order, so the first face or voice may come before the first
    joint state (and then rightly carries ``head=None``); the publisher repeats.
    """
    snap = source.snapshot()
    fields = (snap.faces, snap.voice, snap.joints, snap.pose, snap.image)
    if any(f is None for f in fields):
        return None
    with_head = (snap.faces, snap.voice, snap.image)
    return snap if all(f.head is not None for f in with_head) else None


@pytest.mark.parametrize(
    "flags", [(), ("--sound-type", "Float64", "--legacy-faces")], ids=["current", "legacy"]
)
def test_sensor_source_caches_the_newest_inputs(
    spawn: Callable[..., Lines], sensors: Callable[[str], Any], flags: tuple[str, ...]
) -> None:
    import rospy

    prefix = unique("inputs")
    source = sensors(prefix)
    assert sorted(source.waiting_for()) == sorted(
        f"{prefix}/{t}" for t in ("image", "joints", "faces", "sound", "pose")
    )
    before = rospy.get_time()
    spawn("adapter_publisher.py", "--prefix", prefix, *flags)
    snap = wait_for("every input cached", lambda: all_inputs(source))

    head = HeadAngles(yaw=0.3, pitch=-0.1)
    assert snap.joints.value == head
    faces = snap.faces
    assert [(f.index, f.x, f.y, f.depth, f.mutual_gaze, f.label) for f in faces.faces] == [
        (i, x, y, z, g, label)
        for i, ((x, y, z), g, label) in enumerate(
            zip(pub.FACE_POINTS, pub.FACE_GAZE, pub.FACE_LABELS, strict=True)
        )
    ]
    assert faces.head == head
    assert snap.voice.yaw == pytest.approx(math.radians(pub.SOUND_DEGREES))
    assert snap.voice.head == head
    pose = snap.pose.value
    assert (pose.x, pose.y, pose.theta) == pytest.approx((1.0, 2.0, math.pi / 2))
    image = snap.image
    assert image.pixels.shape == (480, 640, 3)
    np.testing.assert_array_equal(image.pixels, pub.rgb_frame())  # bgr8 + padding -> rgb
    assert image.seq >= 1 and image.head == head

    first, last = source.first_arrivals(), source.arrivals()
    assert source.waiting_for() == []
    for topic, t in first.items():
        assert t is not None and before <= t <= (last[topic] or 0.0), topic
    assert source.problems() == {}


def test_sensor_source_reports_and_survives_faulty_inputs(
    spawn: Callable[..., Lines], sensors: Callable[[str], Any]
) -> None:
    prefix = unique("faulty")
    source = sensors(prefix)
    spawn("adapter_publisher.py", "--prefix", prefix, "--faulty")

    def faulty_seen() -> bool:
        problems = source.problems()
        return all(f"{prefix}/{t}" in problems for t in ("faces", "sound", "joints"))

    wait_for("problems reported on faces, sound and joints", faulty_seen)
    problems = source.problems()
    assert any("mutualGaze is empty" in p for p in problems[f"{prefix}/faces"])
    assert any("not finite" in p for p in problems[f"{prefix}/sound"])
    assert any("HeadPitch" in p for p in problems[f"{prefix}/joints"])
    snap = wait_for("a pose and a face frame", lambda: all_inputs_but(source))
    assert [(f.label, f.depth, f.mutual_gaze) for f in snap.faces.faces] == [("good", 0.0, False)]
    assert snap.voice is None and snap.joints is None
    assert snap.faces.head is None  # no usable joint reading: head pose unknown
    wait_for("every topic's arrival", lambda: not source.waiting_for())
    assert all(t is not None for t in source.arrivals().values())


def test_sensor_source_shares_a_topic_with_a_typed_subscriber(
    spawn: Callable[..., Lines], sensors: Callable[[str], Any]
) -> None:
    """rospy gives every subscriber of a topic in a process the FIRST one's class."""
    import rospy
    from cssr_system.msg import face_detection_msg_file
    from std_msgs.msg import Float32

    prefix = unique("typed_first")
    typed = [
        rospy.Subscriber(f"{prefix}/faces", face_detection_msg_file, lambda _m: None),
        rospy.Subscriber(f"{prefix}/sound", Float32, lambda _m: None),
    ]
    try:
        source = sensors(prefix)
        spawn("adapter_publisher.py", "--prefix", prefix)
        snap = wait_for("faces and voice", lambda: all_inputs(source))
        assert len(snap.faces.faces) == 2
        assert snap.voice.yaw == pytest.approx(math.radians(pub.SOUND_DEGREES))
    finally:
        for sub in typed:
            sub.unregister()


def all_inputs_but(source: Any) -> Any:
    snap = source.snapshot()
    return snap if snap.faces is not None and snap.pose is not None else None


# --- head ----------------------------------------------------------------------------


@pytest.fixture
def head_ports(ros_node: RosMaster) -> Iterator[Callable[[str], Any]]:
    from ros_adapter.node.head import ActionHeadPort

    made: list[ActionHeadPort] = []

    def make(action: str) -> ActionHeadPort:
        port = ActionHeadPort(action).start()
        made.append(port)
        return port

    yield make
    for port in made:
        port.cancel()
        port.shutdown()


def move(yaw: float, pitch: float = 0.1) -> Any:
    return minimum_jerk(HeadAngles(0.0, 0.0), HeadAngles(yaw=yaw, pitch=pitch), math.radians(200))


def test_head_goal_arrives_in_joint_order_and_within_limits(
    spawn: Callable[..., Lines], head_ports: Callable[[str], Any], record_property: Any
) -> None:
    action = unique("head")
    server = spawn("adapter_trajectory_server.py", action)
    server.expect("ready")
    port = head_ports(action)
    wait_for("the head action server", lambda: port.server_available)

    traj = move(yaw=3.0, pitch=0.2)  # yaw beyond the limit: clamped by minimum_jerk
    sent = time.time()
    port.send(traj)
    returned = time.time()
    assert port.status() is MoveStatus.ACTIVE
    goal = server.expect(r"goal n=1 .*")
    line = goal.group(0)
    assert "joints=HeadPitch,HeadYaw" in line
    assert f"points={len(traj.times)}" in line
    assert "within_limits=True" in line
    assert f"last=0.2000,{PEPPER_HEAD.yaw_max:.4f}" in line
    times = re.search(r"stamp=([\d.]+) recv=([\d.]+)", line)
    assert times is not None, line
    stamp, recv = float(times.group(1)), float(times.group(2))
    # The goal went out during send(), not later: actionlib stamps it as it publishes
    # (ROS time is wall time here; 1 ms of rounding). How long the delivery then takes
    # is the machine's, not the port's: recorded, not bounded.
    assert sent - 1e-3 <= stamp <= returned + 1e-3, (sent, stamp, returned)
    assert recv >= stamp - 1e-3
    record_property("goal_delivery_s", round(recv - stamp, 4))
    wait_for("the move to succeed", lambda: port.status() is MoveStatus.SUCCEEDED)
    assert "SUCCEEDED" in port.last_reason


def test_cancel_preempts_the_running_goal(
    spawn: Callable[..., Lines], head_ports: Callable[[str], Any]
) -> None:
    action = unique("head_cancel")
    # every goal is held 60 s: one that ends sooner was preempted (the server says which)
    server = spawn("adapter_trajectory_server.py", action, "--hold", "60")
    server.expect("ready")
    port = head_ports(action)
    wait_for("the head action server", lambda: port.server_available)

    port.send(move(yaw=0.5))
    server.expect("goal n=1")
    wait_for("the goal to be active", lambda: port.status() is MoveStatus.ACTIVE)
    port.cancel()
    assert port.status() is MoveStatus.IDLE
    server.expect("preempted n=1")  # by the cancel: the hold was far from over
    time.sleep(0.1)  # let the PREEMPTED status come back: still IDLE, not FAILED
    assert port.status() is MoveStatus.IDLE

    # a new goal preempts the one under way without a cancel
    port.send(move(yaw=-0.5))
    server.expect("goal n=2")
    port.send(move(yaw=0.2))
    server.expect("preempted n=2")
    server.expect("goal n=3")
    assert port.status() is MoveStatus.ACTIVE


class RosoutErrors(logging.Handler):
    """Collects ERROR records of rospy's ``rosout`` logger (actionlib logs there)."""

    def __init__(self) -> None:
        super().__init__(logging.ERROR)
        self.records: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.records.append(record.getMessage())


def test_repeated_and_late_cancels_are_quiet(
    spawn: Callable[..., Lines], head_ports: Callable[[str], Any]
) -> None:
    """A second cancel, or one after the goal finished, sends nothing (actionlib#126)."""
    action = unique("head_quiet")
    server = spawn("adapter_trajectory_server.py", action, "--hold", "0.3")
    server.expect("ready")
    port = head_ports(action)
    wait_for("the head action server", lambda: port.server_available)
    errors = RosoutErrors()
    logging.getLogger("rosout").addHandler(errors)
    try:
        port.send(move(yaw=0.2))
        server.expect("goal n=1")
        port.cancel()
        port.cancel()
        server.expect("preempted n=1")
        port.cancel()
        port.send(move(yaw=0.1))
        server.expect("succeeded n=2")
        wait_for("the move to succeed", lambda: port.status() is MoveStatus.SUCCEEDED)
        port.cancel()
        assert port.status() is MoveStatus.SUCCEEDED
        time.sleep(0.2)  # any late status or result would log now
    finally:
        logging.getLogger("rosout").removeHandler(errors)
    assert errors.records == []


class FakeTime:
    """``time.monotonic`` and ``time.sleep`` on a clock that moves only when slept on:
    ``ros_adapter.node.head.time`` while there is no server, so what is asserted is how long
    the port waits by its own schedule, not how long this machine took to run it."""

    def __init__(self) -> None:
        self.now = 1000.0
        self.slept = 0.0

    def monotonic(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        self.slept += seconds
        self.now += seconds


def test_send_without_a_server_fails_at_once_and_works_once_it_starts(
    spawn: Callable[..., Lines], head_ports: Callable[[str], Any], monkeypatch: pytest.MonkeyPatch
) -> None:
    import ros_adapter.node.head

    action = unique("head_late")
    port = head_ports(action)
    clock = FakeTime()
    with monkeypatch.context() as patch:
        patch.setattr(ros_adapter.node.head, "time", clock)
        started = time.monotonic()
        port.send(move(yaw=0.3))
        # at once: no wait at all for the server; and not blocked on anything else
        # either (that would be the wait's timeout, or for ever: a second is ample)
        assert clock.slept == 0.0
        assert time.monotonic() - started < 1.0
        assert port.status() is MoveStatus.FAILED
        assert "not available" in port.last_reason
        port.cancel()  # nothing under way: harmless, and clears the failure
        assert port.status() is MoveStatus.IDLE

        # neutral waits for a server up to its timeout, and no longer (it polls every
        # 20 ms), then fails as send does
        assert port.neutral(move(yaw=0.0, pitch=-0.2), timeout_s=0.3) is MoveStatus.FAILED
        assert 0.3 - 1e-9 <= clock.slept <= 0.3 + 0.02 + 1e-9, clock.slept

    server = spawn("adapter_trajectory_server.py", action)
    server.expect("ready")
    wait_for("the late head action server", lambda: port.server_available)
    port.send(move(yaw=0.3))
    server.expect("goal n=1 joints=HeadPitch,HeadYaw")
    wait_for("the move to succeed", lambda: port.status() is MoveStatus.SUCCEEDED)
    # at shutdown the node sends the head to neutral and waits for it
    # (its timeout is a wall-time wait that returns once the move is done: long here)
    assert port.neutral(move(yaw=0.0, pitch=-0.2), timeout_s=WAIT_S) is MoveStatus.SUCCEEDED
    server.expect("succeeded n=2")


def test_a_server_lost_during_a_move_fails_the_move(
    spawn: Callable[..., Lines], head_ports: Callable[[str], Any]
) -> None:
    action = unique("head_lost")
    server = spawn("adapter_trajectory_server.py", action, "--hold", "5")
    server.expect("ready")
    port = head_ports(action)
    wait_for("the head action server", lambda: port.server_available)
    port.send(move(yaw=0.4))
    server.expect("goal n=1")
    RosMaster.stop_process(server.proc)
    wait_for("the move to fail", lambda: port.status() is MoveStatus.FAILED)
    assert "lost" in port.last_reason
    assert not port.server_available


# --- base ----------------------------------------------------------------------------


class TwistLog:
    def __init__(self, topic: str) -> None:
        import rospy
        from geometry_msgs.msg import Twist

        self.msgs: list[float] = []  # angular.z of each Twist, as they arrive
        self._lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, Twist, self._cb, queue_size=100)

    def _cb(self, msg: Any) -> None:
        with self._lock:
            self.msgs.append(msg.angular.z)

    def values(self) -> list[float]:
        with self._lock:
            return list(self.msgs)


@pytest.fixture
def base(ros_node: RosMaster) -> Iterator[Callable[[str, float], tuple[Any, TwistLog]]]:
    from ros_adapter.node.base import TwistBasePort

    made: list[tuple[TwistBasePort, TwistLog]] = []

    def make(semantics: str, omega: float) -> tuple[TwistBasePort, TwistLog]:
        topic = unique("wheels")
        log = TwistLog(topic)
        port = TwistBasePort(topic, semantics, omega).start()
        wait_for("the Twist subscriber", lambda: port.subscriber_count > 0)
        made.append((port, log))
        return port, log

    yield make
    for port, log in made:
        port.stop()
        log.sub.unregister()


def test_moveto_publishes_one_twist_with_the_angle(base: Callable[..., Any]) -> None:
    port, log = base("moveto", 1.0)
    port.rotate(0.5)
    port.rotate(-1.2)
    assert wait_for("two Twists", lambda: len(log.values()) >= 2 or None)
    time.sleep(0.25)  # and nothing more follows
    assert log.values() == [0.5, -1.2]


def publish_times(port: Any) -> list[float]:
    """When ``port`` publishes each Twist from now on (monotonic s): when its timers
    fired, without the delivery that a Twist's arrival adds (a Twist has no stamp)."""
    times: list[float] = []
    publish = port._pub.publish

    def timed(msg: Any) -> None:
        times.append(time.monotonic())
        publish(msg)

    port._pub.publish = timed
    return times


LATE_TIMER_S = 0.25
"""How late the port's one-shot timer may end a rotation (s). rospy timers never fire
early; how late they fire is the machine's, and this only has to tell a timer late on a
loaded machine from a wrong duration (for 0.3 s: twice as long, or angle times speed,
1.2 s)."""


def test_velocity_publishes_the_speed_for_the_duration_then_zero(
    base: Callable[..., Any],
) -> None:
    port, log = base("velocity", 2.0)
    published = publish_times(port)
    port.rotate(-0.6)  # 0.3 s at -2 rad/s
    assert port.rotating
    wait_for("the zero Twist", lambda: 0.0 in log.values())
    values = log.values()
    assert values[-1] == 0.0 and set(values[:-1]) == {-2.0}
    assert len(published) == len(values)
    lasted = published[-1] - published[0]  # the first speed to the zero
    assert 0.3 - 1e-3 <= lasted <= 0.3 + LATE_TIMER_S, lasted
    # one at once, then at 10 Hz until the zero: never faster (a late timer, fewer)
    assert len(values) - 2 <= lasted / 0.1 + 1e-6, (len(values), lasted)
    assert not port.rotating


def test_velocity_stop_publishes_zero_and_ends_the_timer(base: Callable[..., Any]) -> None:
    port, log = base("velocity", 1.0)
    port.rotate(5.0)  # 5 s
    wait_for("two velocity Twists", lambda: len(log.values()) >= 2 or None)
    port.stop()
    wait_for("the zero Twist", lambda: 0.0 in log.values())
    count = len(log.values())
    time.sleep(0.3)  # three timer periods: nothing more
    assert len(log.values()) == count and log.values()[-1] == 0.0
    assert not port.rotating


# --- mode service and status -----------------------------------------------------------


@pytest.fixture
def mode_service(ros_node: RosMaster) -> Iterator[tuple[Any, ModeInbox]]:
    import rospy

    from ros_adapter.node.mode_service import SET_MODE_SERVICE, ModeService

    inbox = ModeInbox()
    service = ModeService(inbox).start()
    assert service.name == SET_MODE_SERVICE == "/overtAttention/set_mode"
    rospy.wait_for_service(SET_MODE_SERVICE, timeout=WAIT_S)
    yield service, inbox
    service.shutdown()


def call_set_mode(ros_node: RosMaster, *args: str) -> int:
    done = ros_node.run(["rosservice", "call", "/overtAttention/set_mode", *args])
    assert done.returncode == 0, done.stderr
    match = re.search(r"mode_set_success:\s*(\d+)", done.stdout)
    assert match is not None, done.stdout
    return int(match.group(1))


def test_set_mode_through_rosservice_feeds_the_inbox(
    ros_node: RosMaster, mode_service: tuple[Any, ModeInbox]
) -> None:
    service, inbox = mode_service
    assert call_set_mode(ros_node, "seeking", "0", "0", "0") == 1
    request = inbox.take()
    assert request is not None and (request.state, request.location) == ("seeking", None)

    assert call_set_mode(ros_node, "seek", "0", "0", "0") == 0
    assert inbox.take() is None
    assert service.last_refusal is not None and "unknown state 'seek'" in service.last_refusal

    assert call_set_mode(ros_node, "location", "1.0", "2.0", "1.2") == 1
    request = inbox.take()
    assert request is not None and request.location == (1.0, 2.0, 1.2)


def test_set_mode_refuses_a_nan_location(
    ros_node: RosMaster, mode_service: tuple[Any, ModeInbox]
) -> None:
    """rosservice parses arguments as YAML: ``.nan`` is a float NaN (``nan`` a string)."""
    service, inbox = mode_service
    assert call_set_mode(ros_node, "location", ".nan", "0", "0") == 0
    assert inbox.take() is None
    assert service.last_refusal is not None and "not finite" in service.last_refusal
    plain = ros_node.run(
        ["rosservice", "call", "/overtAttention/set_mode", "location", "nan", "0", "0"]
    )
    assert plain.returncode != 0 and "incorrect type" in plain.stdout + plain.stderr
    assert inbox.take() is None


def test_status_publisher_publishes_the_status(ros_node: RosMaster) -> None:
    import rospy
    from cssr_system.msg import Status as StatusMsg

    from ros_adapter.node.mode_service import STATUS_TOPIC, StatusPublisher

    assert StatusPublisher().name == STATUS_TOPIC == "/overtAttention/mode"
    topic = unique("mode")
    received: queue.Queue[Any] = queue.Queue()
    sub = rospy.Subscriber(topic, StatusMsg, received.put, queue_size=10)
    publisher = StatusPublisher(topic).start()
    try:
        wait_for("the Status subscriber", lambda: publisher.subscriber_count > 0)
        publisher.publish(AttentionStatus("scanning", 2))
        msg = received.get(timeout=WAIT_S)
        assert (msg.state, msg.value) == ("scanning", 2)
    finally:
        publisher.shutdown()
        sub.unregister()
