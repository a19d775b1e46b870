"""The simulator node against a real master: it runs as a subprocess, we are a client."""

from __future__ import annotations

import json
import math
import re
import subprocess
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from .harness import REPO, RosMaster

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

    def wait_ready(self, timeout: float = 15.0) -> None:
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


def poll(condition: Callable[[], bool], timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.02)
    return condition()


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


def head_client() -> Any:
    import actionlib
    import rospy
    from control_msgs.msg import FollowJointTrajectoryAction

    client = actionlib.SimpleActionClient(HEAD, FollowJointTrajectoryAction)
    assert client.wait_for_server(rospy.Duration(10))
    return client


# --- tests -------------------------------------------------------------------------


def test_joint_states_arrive_at_about_50_hz(sim: Sim) -> None:
    from sensor_msgs.msg import JointState

    joints = Latest(f"{PREFIX}/joint_states", JointState)
    try:
        assert poll(lambda: joints.count > 0, 10.0)
        start, t0 = joints.count, time.monotonic()
        time.sleep(2.0)
        rate = (joints.count - start) / (time.monotonic() - t0)
        assert 40.0 <= rate <= 60.0, rate
        assert {"HeadYaw", "HeadPitch"} <= set(joints.msg.name)
    finally:
        joints.close()


def test_a_trajectory_goal_moves_the_head_and_a_new_goal_preempts(sim: Sim) -> None:
    import rospy
    from actionlib_msgs.msg import GoalStatus
    from sensor_msgs.msg import JointState

    joints = Latest(f"{PREFIX}/joint_states", JointState)
    first, second = head_client(), head_client()
    try:
        assert poll(lambda: joints.msg is not None, 5.0)
        first.send_goal(trajectory_goal([(0.25, 0.0, 0.25), (0.5, 0.0, 0.5)]))
        assert first.wait_for_result(rospy.Duration(5))
        assert first.get_state() == GoalStatus.SUCCEEDED
        assert first.get_result().error_code == 0
        assert poll(lambda: abs(head_yaw(joints.msg) - 0.5) < 1e-3, 2.0)

        first.send_goal(trajectory_goal([(3.0, 0.0, -0.5)]))  # slow: 1 rad in 3 s
        assert poll(lambda: head_yaw(joints.msg) < 0.4, 3.0)  # it is moving
        second.send_goal(trajectory_goal([(0.3, 0.1, 0.3)]))
        assert second.wait_for_result(rospy.Duration(5))
        assert second.get_state() == GoalStatus.SUCCEEDED
        assert poll(lambda: first.get_state() == GoalStatus.PREEMPTED, 2.0)
        assert poll(lambda: abs(head_yaw(joints.msg) - 0.3) < 1e-3, 2.0)
        time.sleep(0.3)  # the preempted goal must not pull the head on
        assert abs(head_yaw(joints.msg) - 0.3) < 1e-3
    finally:
        joints.close()


def test_a_cancelled_goal_stops_the_head_where_it_is(sim: Sim) -> None:
    import rospy
    from actionlib_msgs.msg import GoalStatus
    from sensor_msgs.msg import JointState

    joints = Latest(f"{PREFIX}/joint_states", JointState)
    client = head_client()
    try:
        assert poll(lambda: joints.msg is not None, 2.0)
        start = head_yaw(joints.msg)
        client.send_goal(trajectory_goal([(4.0, 0.0, start - 1.0)]))
        assert poll(lambda: head_yaw(joints.msg) < start - 0.05, 3.0)
        client.cancel_goal()
        assert client.wait_for_result(rospy.Duration(3))
        assert client.get_state() == GoalStatus.PREEMPTED
        time.sleep(0.1)
        here = head_yaw(joints.msg)
        time.sleep(0.3)
        assert head_yaw(joints.msg) == pytest.approx(here, abs=1e-6)
        assert start - 1.0 < here < start
    finally:
        joints.close()


def test_an_out_of_limit_goal_is_aborted_as_invalid_and_counted(sim: Sim) -> None:
    import rospy
    from actionlib_msgs.msg import GoalStatus
    from control_msgs.msg import FollowJointTrajectoryResult
    from std_msgs.msg import String

    truth = Latest(TRUTH, String)
    client = head_client()
    try:
        client.send_goal(trajectory_goal([(1.0, 0.0, 3.0)]))
        assert client.wait_for_result(rospy.Duration(5))
        assert client.get_state() == GoalStatus.ABORTED
        result = client.get_result()
        assert result.error_code == FollowJointTrajectoryResult.INVALID_GOAL
        assert "HeadYaw" in result.error_string
        assert poll(
            lambda: truth.msg is not None and json.loads(truth.msg.data)["limit_violations"] >= 1,
            3.0,
        )
    finally:
        truth.close()


def test_a_too_fast_goal_is_rate_limited_and_counted_as_a_violation(sim: Sim) -> None:
    import rospy
    from actionlib_msgs.msg import GoalStatus
    from std_msgs.msg import String

    truth = Latest(TRUTH, String)
    client = head_client()
    try:
        assert poll(lambda: truth.msg is not None, 3.0)
        before = json.loads(truth.msg.data)
        target = -0.8 if before["head"]["yaw_deg"] > 0 else 0.8  # >= 0.8 rad in 0.02 s
        client.send_goal(trajectory_goal([(0.02, 0.0, target)]))
        assert client.wait_for_result(rospy.Duration(5))
        assert client.get_state() == GoalStatus.SUCCEEDED  # late, at 7.34 rad/s
        assert poll(
            lambda: (
                json.loads(truth.msg.data)["velocity_violations"] > before["velocity_violations"]
            ),
            3.0,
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
        assert poll(lambda: pose.msg is not None and pub.get_num_connections() > 0, 10.0)
        start = pose.msg.theta
        twist = Twist()
        twist.angular.z = 0.5  # radians, relative
        pub.publish(twist)
        target = start + math.degrees(0.5)
        assert poll(lambda: abs(pose.msg.theta - target) < 0.05, 6.0), pose.msg.theta
    finally:
        pose.close()
        pub.unregister()


def test_face_detections_arrive_with_the_right_type(sim: Sim) -> None:
    import rospy
    from cssr_system.msg import face_detection_msg_file

    msg = rospy.wait_for_message(
        f"{PREFIX}/faceDetection/data", face_detection_msg_file, timeout=10
    )
    assert msg._type == "cssr_system/face_detection_msg_file"
    # After the moveto test the person may be out of view; the arrays always agree.
    n = len(msg.face_label_id)
    assert len(msg.centroids) == len(msg.width) == len(msg.height) == len(msg.mutualGaze) == n
    if n:
        assert msg.face_label_id == ["7"]
        assert 0.0 <= msg.centroids[0].x < 640 and 0.0 <= msg.centroids[0].y < 480
        assert msg.centroids[0].z == pytest.approx(1.5, abs=0.2)


def test_an_image_arrives_640_by_480_rgb8(sim: Sim) -> None:
    import rospy
    from sensor_msgs.msg import Image

    msg = rospy.wait_for_message(f"{PREFIX}/camera/color/image_raw", Image, timeout=10)
    assert (msg.width, msg.height, msg.encoding, msg.step) == (640, 480, "rgb8", 1920)
    assert len(msg.data) == 640 * 480 * 3


def test_sound_and_ground_truth_arrive(sim: Sim) -> None:
    import rospy
    from std_msgs.msg import Float32, String

    sound = rospy.wait_for_message(f"{PREFIX}/soundDetection/direction", Float32, timeout=10)
    assert math.isfinite(sound.data) and -180.0 <= sound.data <= 180.0
    truth = json.loads(rospy.wait_for_message(TRUTH, String, timeout=10).data)
    assert truth["speaking"] == ["7"]
    assert {"t", "base", "head", "camera", "people", "velocity_violations"} <= truth.keys()
    assert truth["people"][0]["id"] == "7"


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
        assert poll(lambda: pose.msg is not None and pub.get_num_connections() > 0, 10.0)
        twist = Twist()
        twist.angular.z = 1.0
        start = time.monotonic()
        first = pose.msg.theta
        while time.monotonic() - start < 1.5:
            pub.publish(twist)
            time.sleep(0.1)
        assert pose.msg.theta > first + 20.0  # >= ~0.4 rad in 1.5 s with the ramp
        time.sleep(2.0)  # 0.5 s timeout plus braking from 1 rad/s at 0.75 rad/s^2
        settled = pose.msg.theta
        time.sleep(0.3)
        assert pose.msg.theta == pytest.approx(settled, abs=1e-3)
    finally:
        pose.close()
        pub.unregister()
        code = running.stop()
    assert code == 0, "".join(running.lines)[-2000:]
    records = [json.loads(line) for line in log.read_text(encoding="utf-8").splitlines()]
    assert len(records) >= 20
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
