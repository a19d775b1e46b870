"""The simulator node against a real master: it runs as a subprocess, we are a client.

The module's simulator runs with the robot's realism (the defaults: the scenario has no
``realism:``); the latency tests start two more, one with realism and one with
``--ideal``, and measure when messages arrive against the simulator's own ground truth.
Rates and delays are judged on the simulator's clock (message stamps, ground-truth
times, its own counts) or with bounds that a busy machine can only make easier, never
harder; waits for what the simulator does are long, and end as soon as it is done.
"""

from __future__ import annotations

import functools
import json
import math
import re
import subprocess
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from .harness import REPO, WAIT_S, RosMaster, TrajectoryClient, poll

SCENARIO = """
name: test_talker
seed: 3
people:
  - id: "7"
    position: [1.5, 0.0]
    face_height: 1.2
    looking: true
    speaks: [[0, 100000]]
"""
# Every topic of the module's simulator lives under PREFIX, and its node has a name of
# its own, so processes other test modules leave on the session's master (a trajectory
# server on the default head action, another simulator) cannot answer for it.
PREFIX = "/simtest"
HEAD = f"{PREFIX}/pepper_dcm/Head_controller/follow_joint_trajectory"
TRUTH = f"{PREFIX}/ground_truth"


def prefixed_topics(directory: Path, prefix: str) -> Path:
    """The simulator's topics file with ``prefix`` in front of every topic."""
    source = (REPO / "config" / "simulatorTopics.dat").read_text(encoding="utf-8")
    path = directory / f"topics{prefix.replace('/', '_')}.dat"
    path.write_text(re.sub(r"(\s)/", rf"\1{prefix}/", source), encoding="utf-8")
    return path


class Sim:
    """A running ``attention-sim`` and the lines it printed (drained in a thread)."""

    def __init__(self, proc: subprocess.Popen[str]) -> None:
        self.proc = proc
        self.lines: list[str] = []
        self._ready = threading.Event()
        threading.Thread(target=self._drain, daemon=True).start()

    def _drain(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            self.lines.append(line)
            if "attention-sim ready" in line:
                self._ready.set()

    def wait_ready(self, timeout: float = WAIT_S) -> None:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self._ready.wait(0.1):
                return
            if self.proc.poll() is not None:
                break
        raise AssertionError(f"attention-sim not ready: {''.join(self.lines)[-2000:]}")

    def stop(self) -> int:
        RosMaster.stop_process(self.proc)
        return int(self.proc.wait(10))


def start_sim(master: RosMaster, scenario: Path, prefix: str, *extra: str) -> Sim:
    """A simulator whose topics and ground truth live under ``prefix``."""
    topics = prefixed_topics(scenario.parent, prefix)
    args = ["--topics", str(topics), "--truth-topic", f"{prefix}/ground_truth"]
    name = f"__name:=attention_sim{prefix.replace('/', '_')}"
    proc = master.spawn(
        ["-m", "ros_adapter.sim.main", "--scenario", str(scenario), *args, *extra, name]
    )
    sim = Sim(proc)
    sim.wait_ready()
    return sim


@pytest.fixture(scope="module")
def scenario_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("sim") / "talker.yaml"
    path.write_text(SCENARIO, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def sim(ros_node: RosMaster, scenario_file: Path) -> Iterator[Sim]:
    running = start_sim(ros_node, scenario_file, PREFIX, "--camera-rate", "10")
    yield running
    assert running.stop() == 0, "".join(running.lines)[-2000:]


class Arrivals:
    """Subscribes to a topic and keeps every message with its arrival (monotonic and
    ROS time)."""

    def __init__(self, topic: str, msg_type: Any, **kw: Any) -> None:
        import rospy

        self.lock = threading.Lock()
        self.items: list[tuple[float, float, Any]] = []
        self.sub = rospy.Subscriber(topic, msg_type, self._cb, **kw)

    def _cb(self, msg: Any) -> None:
        import rospy

        arrived = (time.monotonic(), rospy.get_time())
        with self.lock:
            self.items.append((*arrived, msg))

    def snapshot(self) -> list[tuple[float, float, Any]]:
        with self.lock:
            return list(self.items)

    def close(self) -> None:
        self.sub.unregister()


class Latest:
    """Subscribes to a topic and keeps the newest message and a count."""

    def __init__(self, topic: str, msg_type: Any, **kw: Any) -> None:
        import rospy

        self.msg: Any = None
        self.count = 0
        self.lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, msg_type, self._cb, **kw)

    def _cb(self, msg: Any) -> None:
        with self.lock:
            self.msg = msg
            self.count += 1

    def close(self) -> None:
        self.sub.unregister()


def head_yaw(msg: Any) -> float:
    return float(msg.position[list(msg.name).index("HeadYaw")])


def yaw_over(joints: Latest, seconds: float) -> tuple[float, float]:
    """The head's yaw now, and the most it moves from there over the next ``seconds``
    of the simulator's joint-state stamps (as many joint states as that takes to
    arrive, however slowly: counted by their stamps, not by this process's clock)."""
    first = joints.msg
    here, since = head_yaw(first), first.header.stamp.to_sec()
    moved = 0.0
    last = first
    deadline = time.monotonic() + WAIT_S
    while last.header.stamp.to_sec() - since < seconds:
        assert time.monotonic() < deadline, f"no joint states spanning {seconds} s"
        time.sleep(0.01)
        if joints.msg is not last:
            last = joints.msg
            moved = max(moved, abs(head_yaw(last) - here))
    return here, moved


def trajectory_goal(points: list[tuple[float, float, float]]) -> Any:
    """(time, pitch, yaw) points as a FollowJointTrajectoryGoal."""
    import rospy
    from control_msgs.msg import FollowJointTrajectoryGoal
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    return FollowJointTrajectoryGoal(
        trajectory=JointTrajectory(
            joint_names=["HeadPitch", "HeadYaw"],
            points=[
                JointTrajectoryPoint(positions=[p, y], time_from_start=rospy.Duration(t))
                for t, p, y in points
            ],
        )
    )


def head_client() -> TrajectoryClient:
    client = TrajectoryClient(HEAD)
    assert client.wait_for_server(WAIT_S)
    return client


# --- tests -------------------------------------------------------------------------


def test_joint_states_come_at_50_hz_of_the_simulators_own_clock(
    sim: Sim, record_property: Any
) -> None:
    """The rate is read from the messages' stamps (the simulator's clock when it
    published them), not from when they reach this process. The simulator never
    publishes faster than 50 Hz (it skips a late tick rather than bursting); on a busy
    machine it may publish slower, so the lower bound only checks that it runs."""
    from sensor_msgs.msg import JointState

    joints = Arrivals(f"{PREFIX}/joint_states", JointState, queue_size=500)

    def stamped_for(seconds: float) -> bool:
        msgs = [m for _, _, m in joints.snapshot()]
        span = msgs[-1].header.stamp.to_sec() - msgs[0].header.stamp.to_sec() if msgs else 0.0
        return bool(span >= seconds)

    try:
        # 3 s of the simulator's clock, however long this process takes to receive them
        assert poll(lambda: stamped_for(3.0), WAIT_S)
        msgs = [m for _, _, m in joints.snapshot()]
    finally:
        joints.close()
    stamps = [m.header.stamp.to_sec() for m in msgs]
    assert all(b > a for a, b in zip(stamps, stamps[1:], strict=False)), "stamps not increasing"
    span = stamps[-1] - stamps[0]
    rate = (len(stamps) - 1) / span
    record_property("joint_state_rate_hz", round(rate, 1))
    assert 10.0 <= rate <= 51.0, rate
    assert {"HeadYaw", "HeadPitch"} <= set(msgs[-1].name)


def test_a_trajectory_goal_moves_the_head_and_a_new_goal_preempts(sim: Sim) -> None:
    from actionlib_msgs.msg import GoalStatus
    from sensor_msgs.msg import JointState

    joints = Latest(f"{PREFIX}/joint_states", JointState)
    first, second = head_client(), head_client()
    try:
        assert poll(lambda: joints.msg is not None, WAIT_S)
        first.send_goal(trajectory_goal([(0.25, 0.0, 0.25), (0.5, 0.0, 0.5)]))
        assert first.wait_for_result(WAIT_S)
        assert first.get_state() == GoalStatus.SUCCEEDED
        assert first.get_result().error_code == 0
        assert poll(lambda: abs(head_yaw(joints.msg) - 0.5) < 1e-3, WAIT_S)

        # slow, 1 rad in 8 s: the second goal comes while it moves, however late this
        # process sees it start
        first.send_goal(trajectory_goal([(8.0, 0.0, -0.5)]))
        assert poll(lambda: head_yaw(joints.msg) < 0.4, WAIT_S)  # it is moving
        second.send_goal(trajectory_goal([(0.3, 0.1, 0.3)]))
        assert second.wait_for_result(WAIT_S)
        assert second.get_state() == GoalStatus.SUCCEEDED
        assert poll(lambda: first.get_state() == GoalStatus.PREEMPTED, WAIT_S)
        assert poll(lambda: abs(head_yaw(joints.msg) - 0.3) < 1e-3, WAIT_S)
        # the preempted goal (1 rad in 8 s) must not pull the head on: 0.3 s of it would
        # move the head 0.04 rad
        here, moved = yaw_over(joints, 0.3)
        assert abs(here - 0.3) < 1e-3 and moved < 1e-3, (here, moved)
    finally:
        joints.close()


def test_a_cancelled_goal_stops_the_head_where_it_is(sim: Sim) -> None:
    from actionlib_msgs.msg import GoalStatus
    from sensor_msgs.msg import JointState

    joints = Latest(f"{PREFIX}/joint_states", JointState)
    client = head_client()
    try:
        assert poll(lambda: joints.msg is not None, WAIT_S)
        start = head_yaw(joints.msg)
        # slow, 1 rad in 8 s: cancelled while it moves, however late this process sees it
        client.send_goal(trajectory_goal([(8.0, 0.0, start - 1.0)]))
        assert poll(lambda: head_yaw(joints.msg) < start - 0.05, WAIT_S)
        client.cancel_goal()
        assert client.wait_for_result(WAIT_S)
        assert client.get_state() == GoalStatus.PREEMPTED
        yaw_over(joints, 0.1)  # the cancel has reached the joints
        here, moved = yaw_over(joints, 0.3)  # and they stay (the goal would move 0.04 rad)
        assert moved < 1e-6, moved
        assert start - 1.0 < here < start
    finally:
        joints.close()


def test_an_out_of_limit_goal_is_aborted_as_invalid_and_counted(sim: Sim) -> None:
    from actionlib_msgs.msg import GoalStatus
    from control_msgs.msg import FollowJointTrajectoryResult
    from std_msgs.msg import String

    truth = Latest(TRUTH, String)
    client = head_client()
    try:
        client.send_goal(trajectory_goal([(1.0, 0.0, 3.0)]))
        assert client.wait_for_result(WAIT_S)
        assert client.get_state() == GoalStatus.ABORTED
        result = client.get_result()
        assert result.error_code == FollowJointTrajectoryResult.INVALID_GOAL
        assert "HeadYaw" in result.error_string
        assert poll(
            lambda: truth.msg is not None and json.loads(truth.msg.data)["limit_violations"] >= 1,
            WAIT_S,
        )
    finally:
        truth.close()


def test_a_too_fast_goal_is_rate_limited_and_counted_as_a_violation(sim: Sim) -> None:
    from actionlib_msgs.msg import GoalStatus
    from std_msgs.msg import String

    truth = Latest(TRUTH, String)
    client = head_client()
    try:
        assert poll(lambda: truth.msg is not None, WAIT_S)
        before = json.loads(truth.msg.data)
        target = -0.8 if before["head"]["yaw_deg"] > 0 else 0.8  # >= 0.8 rad in 0.02 s
        client.send_goal(trajectory_goal([(0.02, 0.0, target)]))
        assert client.wait_for_result(WAIT_S)
        assert client.get_state() == GoalStatus.SUCCEEDED  # late, at 7.34 rad/s
        assert poll(
            lambda: (
                json.loads(truth.msg.data)["velocity_violations"] > before["velocity_violations"]
            ),
            WAIT_S,
        )
        assert json.loads(truth.msg.data)["head_goals"]["rate_limited_steps"] > 0
    finally:
        truth.close()


def test_a_moveto_twist_turns_the_pose_in_degrees(sim: Sim) -> None:
    import rospy
    from geometry_msgs.msg import Pose2D, Twist

    pose = Latest(f"{PREFIX}/robotLocalization/pose", Pose2D)
    pub = rospy.Publisher(f"{PREFIX}/pepper_dcm/cmd_moveto", Twist, queue_size=1)
    try:
        assert poll(lambda: pose.msg is not None and pub.get_num_connections() > 0, WAIT_S)
        start = pose.msg.theta
        twist = Twist()
        twist.angular.z = 0.5  # radians, relative
        pub.publish(twist)
        target = start + math.degrees(0.5)
        assert poll(lambda: abs(pose.msg.theta - target) < 0.05, WAIT_S), pose.msg.theta
    finally:
        pose.close()
        pub.unregister()


def test_face_detections_arrive_with_the_right_type(sim: Sim) -> None:
    import rospy
    from cssr_system.msg import face_detection_msg_file

    msg = rospy.wait_for_message(
        f"{PREFIX}/faceDetection/data", face_detection_msg_file, timeout=WAIT_S
    )
    assert msg._type == "cssr_system/face_detection_msg_file"
    # After the moveto test the person may be out of view, a message may carry a false
    # positive, and the tracker may have relabelled person 7; the arrays always agree.
    n = len(msg.face_label_id)
    assert len(msg.centroids) == len(msg.width) == len(msg.height) == len(msg.mutualGaze) == n
    for label, c in zip(msg.face_label_id, msg.centroids, strict=True):
        assert label and 0.0 <= c.x < 640 and 0.0 <= c.y < 480 and c.z >= 0.0


def test_an_image_arrives_640_by_480_rgb8_stamped_at_its_capture(sim: Sim) -> None:
    from sensor_msgs.msg import Image

    frames = Arrivals(f"{PREFIX}/camera/color/image_raw", Image, buff_size=2**24)
    try:
        assert poll(lambda: len(frames.snapshot()) >= 3, WAIT_S)
        received = frames.snapshot()
    finally:
        frames.close()
    for _, arrived_ros, msg in received:
        assert (msg.width, msg.height, msg.encoding, msg.step) == (640, 480, "rgb8", 1920)
        assert len(msg.data) == 640 * 480 * 3
        # rendered at capture, published frame_latency_s (0.03 s) later: the stamp is
        # the capture, earlier than the arrival by at least that (load only adds)
        assert arrived_ros - msg.header.stamp.to_sec() >= 0.02


def test_sound_and_ground_truth_arrive(sim: Sim) -> None:
    import rospy
    from std_msgs.msg import Float32, String

    sound = rospy.wait_for_message(f"{PREFIX}/soundDetection/direction", Float32, timeout=WAIT_S)
    assert math.isfinite(sound.data) and -180.0 <= sound.data <= 180.0
    truth = json.loads(rospy.wait_for_message(TRUTH, String, timeout=WAIT_S).data)
    assert truth["speaking"] == ["7"]
    assert {"t", "base", "head", "camera", "people", "velocity_violations"} <= truth.keys()
    assert truth["people"][0]["id"] == "7"
    realism = truth["realism"]
    assert realism["active"] is True
    assert realism["settings"]["face_latency_s"] == 0.15  # the robot's defaults
    assert realism["settings"]["head_time_constant_s"] == 0.04
    accounted = (
        realism["face_messages_published"]
        + realism["face_messages_missed"]
        + realism["on_the_way"]["faces"]
    )
    assert accounted == realism["face_messages_captured"] > 0
    assert set(realism["labels"]) <= {"7"}


def test_velocity_semantics_turns_while_commanded_and_stops_after(
    ros_node: RosMaster, scenario_file: Path, tmp_path: Path
) -> None:
    import rospy
    from geometry_msgs.msg import Pose2D, Twist

    # A second simulator beside the module's one: its own node name and topics.
    log = tmp_path / "truth.jsonl"
    running = start_sim(
        ros_node, scenario_file, "/sim2", "--base-semantics", "velocity", "--log", str(log)
    )
    pose = Latest("/sim2/robotLocalization/pose", Pose2D)
    pub = rospy.Publisher("/sim2/pepper_dcm/cmd_moveto", Twist, queue_size=1)
    try:
        assert poll(lambda: pose.msg is not None and pub.get_num_connections() > 0, WAIT_S)
        twist = Twist()
        twist.angular.z = 1.0
        first = pose.msg.theta

        def turned() -> bool:
            pub.publish(twist)  # at 10 Hz while it turns, as a controller does
            time.sleep(0.1)
            return bool(pose.msg.theta > first + 20.0)

        # it turns while commanded (20 deg: 1 s of the 0.75 rad/s^2 ramp), however late
        # a loaded machine delivers the commands
        assert poll(turned, WAIT_S), pose.msg.theta

        def at_rest() -> float | None:
            """The base's heading once the simulator says it stopped (its log: 0.5 s
            without a command, then braking from up to 1 rad/s at 0.75 rad/s^2)."""
            lines = log.read_text(encoding="utf-8").splitlines()
            try:
                last = json.loads(lines[-1]) if lines else None
            except json.JSONDecodeError:
                return None  # a line being written
            if last and abs(last["base_angular_velocity_deg"]) < 1e-3:
                return float(last["base"]["theta_deg"])
            return None

        assert poll(lambda: at_rest() is not None, WAIT_S)
        stopped = at_rest()
        assert stopped is not None
        # ... and this process sees it there (its pose messages come after that record)
        assert poll(lambda: abs(pose.msg.theta - stopped) < 1e-3, WAIT_S), pose.msg.theta
        settled = pose.msg.theta
        time.sleep(0.3)
        assert pose.msg.theta == pytest.approx(settled, abs=1e-3)
    finally:
        pose.close()
        pub.unregister()
        code = running.stop()
    assert code == 0, "".join(running.lines)[-2000:]
    records = [json.loads(line) for line in log.read_text(encoding="utf-8").splitlines()]
    # logged all along: at least the turn, the 0.5 s timeout and the braking (2.4 s of
    # the simulator's clock), whatever the records' count on a loaded machine
    assert records[-1]["t"] - records[0]["t"] >= 2.4
    assert records[-1]["base_semantics"] == "velocity"


def test_bad_scenario_exits_2_naming_the_file_and_field(
    ros_node: RosMaster, tmp_path: Path
) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("people:\n  - id: x\n    position: [1, two]\n", encoding="utf-8")
    done = ros_node.run(
        [str(REPO / ".venv/bin/python"), "-m", "ros_adapter.sim.main", "--scenario", str(bad)]
    )
    assert done.returncode == 2
    assert "bad.yaml" in done.stderr and "people[0].position[1]" in done.stderr
    missing = ros_node.run(
        [str(REPO / ".venv/bin/python"), "-m", "ros_adapter.sim.main", "--scenario", "nope.yaml"]
    )
    assert missing.returncode == 2 and "nope.yaml" in missing.stderr


# --- latency: the robot's against --ideal ---------------------------------------------

APPEAR_S = 5.0
"""Scenario time at which the person of LATENCY_SCENARIO appears (and starts to speak)."""

LATENCY_SCENARIO = f"""
name: latency
seed: 11
# The robot's latencies and misses; the effects that would blur the measurement are
# pinned: no jitter, no false positives, labels that never change.
realism: {{face_jitter_s: 0.0, false_positive_rate: 0.0, label_change_s: 0.0}}
people:
  - id: "5"
    position: [1.5, 0.0]
    face_height: 1.4
    looking: true
    appear: {APPEAR_S}
    speaks: [[{APPEAR_S}, 100000]]
"""


class Watch:
    """Faces, sound and ground truth of one simulator, with arrival times."""

    def __init__(self, prefix: str) -> None:
        from cssr_system.msg import face_detection_msg_file
        from std_msgs.msg import Float32, String

        self.faces = Arrivals(f"{prefix}/faceDetection/data", face_detection_msg_file)
        self.sound = Arrivals(f"{prefix}/soundDetection/direction", Float32)
        self.truth = Arrivals(f"{prefix}/ground_truth", String, queue_size=100)

    def records(self) -> list[tuple[float, dict[str, Any]]]:
        return [(at, json.loads(m.data)) for at, _, m in self.truth.snapshot()]

    def scenario_time_passed(self, t: float) -> bool:
        records = self.records()
        return bool(records) and records[-1][1]["t"] >= t

    def appeared_at(self) -> float:
        """The person's appearance on this process's monotonic clock: the simulator's
        start is read off the ground truth (arrival minus its own time, the smallest
        such difference: the least delayed record)."""
        start = min(at - float(record["t"]) for at, record in self.records())
        return start + APPEAR_S

    def first_face(self, label: str) -> float:
        return next(at for at, _, m in self.faces.snapshot() if label in m.face_label_id)

    def first_visible_truth(self, pid: str) -> int:
        """Index of the first ground truth record in which ``pid`` is in view."""
        records = self.records()
        return next(
            k
            for k, (_, r) in enumerate(records)
            if any(p["id"] == pid and p["visible"] for p in r["people"])
        )

    def close(self) -> None:
        for arrivals in (self.faces, self.sound, self.truth):
            arrivals.close()


@pytest.fixture(scope="module")
def latency_runs(
    ros_node: RosMaster, tmp_path_factory: pytest.TempPathFactory
) -> Iterator[dict[str, Watch]]:
    """The latency scenario on two simulators at once: as it says, and with --ideal."""
    path = tmp_path_factory.mktemp("latency") / "latency.yaml"
    path.write_text(LATENCY_SCENARIO, encoding="utf-8")
    prefixes = {"robot": "/simlat", "ideal": "/simideal"}
    watches = {name: Watch(prefix) for name, prefix in prefixes.items()}  # before they start
    sims = {
        "robot": start_sim(ros_node, path, prefixes["robot"]),
        "ideal": start_sim(ros_node, path, prefixes["ideal"], "--ideal"),
    }
    try:
        for watch in watches.values():
            assert poll(functools.partial(watch.scenario_time_passed, APPEAR_S + 2.5), 30.0)
        yield watches
    finally:
        for watch in watches.values():
            watch.close()
        for sim in sims.values():
            assert sim.stop() == 0, "".join(sim.lines)[-2000:]


def test_face_and_sound_messages_arrive_after_their_latency(
    latency_runs: dict[str, Watch], record_property: Any
) -> None:
    """A person appears at a scripted time: the first face message showing them
    arrives face_latency_s (0.15 s) after the world changed at the earliest, the first
    sound direction sound_latency_s (0.10 s) after it."""
    robot = latency_runs["robot"]
    appeared = robot.appeared_at()
    face_after = robot.first_face("5") - appeared
    sound_after = min(at for at, _, _ in robot.sound.snapshot()) - appeared
    record_property("first_face_after_appearance_s", round(face_after, 3))
    record_property("first_sound_after_appearance_s", round(sound_after, 3))
    assert face_after >= 0.1, face_after
    assert sound_after >= 0.09, sound_after
    truth = robot.records()[-1][1]["realism"]
    assert truth["active"] and truth["settings"]["face_jitter_s"] == 0.0
    assert truth["settings"]["face_miss_rate"] == 0.10


def test_ideal_publishes_faces_at_capture_whatever_the_scenario_says(
    latency_runs: dict[str, Watch], record_property: Any
) -> None:
    """With --ideal the face message of a capture goes out in the same tick as the
    ground truth of that instant (with realism it would be published 0.15 s after its
    capture): by the simulator's own account, no face message is ever on its way when a
    ground truth record is published, and every one captured is out. (Not judged by
    the arrivals here, a period apart on two connections: a loaded machine delays one
    more than the other.)"""
    ideal, robot = latency_runs["ideal"], latency_runs["robot"]
    k = ideal.first_visible_truth("5")
    records = ideal.records()
    face = ideal.first_face("5")
    record_property("ideal_first_face_after_appearance_s", round(face - ideal.appeared_at(), 3))
    for _, record in records[k:]:
        counts = record["realism"]
        assert counts["on_the_way"]["faces"] == 0, counts
        assert counts["face_messages_published"] == counts["face_messages_captured"], counts
    # ... as the robot's latency would show: a face message on its way (two, unless the
    # detector model missed them)
    assert any(r["realism"]["on_the_way"]["faces"] > 0 for _, r in robot.records())
    realism = records[-1][1]["realism"]
    assert realism["active"] is False
    matched = {"fov_scale": 1.0, "head_fault": "none"}  # the world camera and head as modelled
    settings = realism["settings"]
    assert all(value == matched.get(key, 0) for key, value in settings.items()), settings
    assert realism["face_messages_missed"] == 0 and realism["false_positives"] == 0
