"""The overtAttention node on a real master, in its own process, as other nodes see it.

The simulator (empty room) stands in for the head action server and the joint and pose
topics; its face, sound and camera topics are moved aside so that this test alone
publishes what the node perceives. Head goals and cancels are read off actionlib's own
topics, as any ROS tool would see them.
"""

from __future__ import annotations

import contextlib
import math
import re
import subprocess
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from attention_bt.model.limits import PEPPER_HEAD

from .harness import REPO, WAIT_S, RosMaster, wait_for

HEAD = "/pepper_dcm/Head_controller/follow_joint_trajectory"
VENV_BIN = REPO / ".venv" / "bin"


class Watcher:
    """The test process's view of the node: statuses, head goals and cancels."""

    def __init__(self) -> None:
        import rospy
        from actionlib_msgs.msg import GoalID
        from control_msgs.msg import FollowJointTrajectoryActionGoal
        from cssr_system.msg import Status

        self.lock = threading.Lock()
        self.statuses: list[tuple[float, str, int]] = []
        self.goals: list[tuple[float, Any]] = []
        self.cancels: list[float] = []
        self.subs = [
            rospy.Subscriber("/overtAttention/mode", Status, self._status, queue_size=100),
            rospy.Subscriber(
                f"{HEAD}/goal", FollowJointTrajectoryActionGoal, self._goal, queue_size=100
            ),
            rospy.Subscriber(f"{HEAD}/cancel", GoalID, self._cancel, queue_size=100),
        ]

    def _status(self, msg: Any) -> None:
        with self.lock:
            self.statuses.append((time.monotonic(), msg.state, msg.value))

    def _goal(self, msg: Any) -> None:
        with self.lock:
            self.goals.append((time.monotonic(), msg.goal.trajectory))

    def _cancel(self, msg: Any) -> None:
        with self.lock:
            self.cancels.append(time.monotonic())

    def status_since(self, t0: float, state: str, value: int) -> bool:
        with self.lock:
            return any(t >= t0 and s == state and v == value for t, s, v in self.statuses)

    def goals_since(self, t0: float) -> list[Any]:
        with self.lock:
            return [g for t, g in self.goals if t >= t0]

    def cancels_since(self, t0: float) -> int:
        with self.lock:
            return sum(1 for t in self.cancels if t >= t0)


def set_mode(state: str, x: float = 0.0, y: float = 0.0, z: float = 0.0) -> int:
    import rospy
    from cssr_system.srv import setMode

    rospy.wait_for_service("/overtAttention/set_mode", timeout=WAIT_S)
    return int(
        rospy.ServiceProxy("/overtAttention/set_mode", setMode)(state, x, y, z).mode_set_success
    )


@pytest.fixture(scope="module")
def sim_topics(tmp_path_factory: pytest.TempPathFactory) -> Path:
    text = (REPO / "config" / "simulatorTopics.dat").read_text()
    for key in ("FaceDetection", "SoundLocalization", "RealSenseCamera"):
        text = re.sub(rf"^{key}\s+\S+", f"{key} /unused_sim/{key}", text, flags=re.MULTILINE)
    path = tmp_path_factory.mktemp("sim") / "topics.dat"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def node(ros_node: RosMaster, sim_topics: Path) -> Iterator[subprocess.Popen[str]]:
    """The node, started BEFORE any head action server exists; then the simulator."""
    proc = ros_node.spawn(
        [
            str(VENV_BIN / "attention-node"),
            "_platform:=simulator",
            "_initialMode:=disabled",
            "_verboseMode:=true",  # so the diagnostic images can be checked too
        ],
        python=False,
    )
    import rospy

    rospy.wait_for_service("/overtAttention/set_mode", timeout=WAIT_S)
    yield proc
    RosMaster.stop_process(proc)
    # Private parameters outlive the node: leave none for the next overtAttention.
    with contextlib.suppress(KeyError):
        rospy.delete_param("/overtAttention")


@pytest.fixture(scope="module")
def watcher(node: subprocess.Popen[str]) -> Watcher:
    return Watcher()


@pytest.fixture(scope="module")
def sim(
    ros_node: RosMaster, node: subprocess.Popen[str], sim_topics: Path, watcher: Watcher
) -> Iterator[subprocess.Popen[str]]:
    t0 = time.monotonic()
    proc = ros_node.spawn(
        [
            str(VENV_BIN / "attention-sim"),
            "--scenario",
            str(REPO / "scenarios" / "nobody.yaml"),
            "--topics",
            str(sim_topics),
        ],
        python=False,
    )
    # The node had no action server at start; once the simulator serves one, the
    # seeking search's first goal gets through.
    wait_for(
        "the simulated head action server",
        lambda: ros_node.run(["rostopic", "list"]).stdout.count(HEAD) > 0,
    )
    assert set_mode("seeking") == 1
    wait_for("a head goal once the server appears", lambda: watcher.goals_since(t0), 30)
    yield proc
    RosMaster.stop_process(proc)


class Inputs:
    """Publishers for what the node perceives (the test process owns them)."""

    def __init__(self) -> None:
        import rospy
        from cssr_system.msg import face_detection_msg_file
        from sensor_msgs.msg import Image
        from std_msgs.msg import Float32

        self.faces = rospy.Publisher("/faceDetection/data", face_detection_msg_file, queue_size=10)
        self.sound = rospy.Publisher("/soundDetection/direction", Float32, queue_size=10)
        self.image = rospy.Publisher("/camera/color/image_raw", Image, queue_size=1)
        wait_for("the node's face subscriber", lambda: self.faces.get_num_connections() > 0)

    def face(self, x: float, y: float, depth: float, gaze: bool, label: str = "1") -> Any:
        from cssr_system.msg import face_detection_msg_file
        from geometry_msgs.msg import Point

        return face_detection_msg_file(
            face_label_id=[label],
            centroids=[Point(x, y, depth)],
            width=[40.0],
            height=[40.0],
            mutualGaze=[gaze],
        )

    def nobody(self) -> Any:
        from cssr_system.msg import face_detection_msg_file

        return face_detection_msg_file()

    def keep_publishing(self, msg: Any, seconds: float, pub: Any = None) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            (pub or self.faces).publish(msg)
            time.sleep(0.05)

    def publish_until(self, msg: Any, what: str, done: Callable[[], bool]) -> None:
        """Publish ``msg`` at 20 Hz, as a detector does, until ``done()`` (a wait: how
        soon the node answers is the machine's; :data:`WAIT_S` at most)."""

        def published() -> bool:
            self.faces.publish(msg)
            time.sleep(0.05)
            return done()

        wait_for(what, published)


@pytest.fixture(scope="module")
def inputs(sim: subprocess.Popen[str]) -> Inputs:
    return Inputs()


def in_limits(traj: Any) -> bool:
    pitch_i = traj.joint_names.index("HeadPitch")
    yaw_i = traj.joint_names.index("HeadYaw")
    for point in traj.points:
        pitch, yaw = point.positions[pitch_i], point.positions[yaw_i]
        if not (PEPPER_HEAD.yaw_min <= yaw <= PEPPER_HEAD.yaw_max):
            return False
        if not (PEPPER_HEAD.pitch_min <= pitch <= PEPPER_HEAD.pitch_max):
            return False
    return True


# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("state", ["social", "scanning", "seeking", "disabled"])
def test_every_mode_is_accepted_and_reported(inputs: Inputs, watcher: Watcher, state: str) -> None:
    t0 = time.monotonic()
    assert set_mode(state) == 1
    wait_for(
        f"{state} on /overtAttention/mode",
        lambda: any(t >= t0 and s == state for t, s, _ in watcher.statuses),
    )


def test_location_is_accepted_and_reported_on_target(inputs: Inputs, watcher: Watcher) -> None:
    t0 = time.monotonic()
    assert set_mode("location", 2.0, 0.5, 1.0) == 1
    wait_for("location/2", lambda: watcher.status_since(t0, "location", 2))
    assert all(in_limits(g) for g in watcher.goals_since(t0))


def test_unknown_state_and_nan_location_are_refused(inputs: Inputs) -> None:
    assert set_mode("seek") == 0
    assert set_mode("location", math.nan, 0.0, 0.0) == 0
    assert set_mode("location", 1.0, math.inf, 0.0) == 0


def test_modes_through_the_rosservice_command_line(ros_node: RosMaster, inputs: Inputs) -> None:
    for state, expected in (("seeking", 1), ("disabled", 1), ("bogus", 0)):
        done = ros_node.run(
            ["rosservice", "call", "/overtAttention/set_mode", state, "0", "0", "0"]
        )
        match = re.search(r"mode_set_success:\s*(\d+)", done.stdout)
        assert match is not None, done.stdout + done.stderr
        assert int(match.group(1)) == expected, state


def test_social_reports_2_while_a_person_is_near(inputs: Inputs, watcher: Watcher) -> None:
    assert set_mode("social") == 1
    t0 = time.monotonic()
    inputs.publish_until(
        inputs.face(400, 200, 1.2, False),
        "social/2 and the head turning to the face",
        lambda: watcher.status_since(t0, "social", 2) and bool(watcher.goals_since(t0)),
    )
    assert all(in_limits(g) for g in watcher.goals_since(t0))


def test_seeking_reports_2_on_mutual_gaze(inputs: Inputs, watcher: Watcher) -> None:
    t0 = time.monotonic()
    assert set_mode("seeking") == 1
    inputs.publish_until(
        inputs.face(320, 240, 1.0, True),
        "seeking/2",
        lambda: watcher.status_since(t0, "seeking", 2),
    )


def test_a_mode_switch_cancels_the_running_head_goal(inputs: Inputs, watcher: Watcher) -> None:
    inputs.keep_publishing(inputs.nobody(), 0.3)  # nobody in view: the search goes on
    t0 = time.monotonic()
    assert set_mode("seeking") == 1  # the search starts moving the head at once
    wait_for("a seeking head goal", lambda: watcher.goals_since(t0))
    t1 = time.monotonic()
    assert set_mode("disabled") == 1
    wait_for("a cancel of the seeking goal", lambda: watcher.cancels_since(t1))


def test_malformed_input_does_not_stop_the_node(
    node: subprocess.Popen[str], inputs: Inputs, watcher: Watcher
) -> None:
    from cssr_system.msg import face_detection_msg_file
    from geometry_msgs.msg import Point
    from sensor_msgs.msg import Image
    from std_msgs.msg import Float32

    assert set_mode("social") == 1
    bad_faces = [
        face_detection_msg_file(
            face_label_id=["a", "b"],
            centroids=[Point(1, 2, 3)],
            width=[],
            height=[1.0, 2.0, 3.0],
            mutualGaze=[],
        ),
        face_detection_msg_file(
            face_label_id=["a"],
            centroids=[Point(math.nan, math.inf, 1)],
            width=[1.0],
            height=[1.0],
            mutualGaze=[True],
        ),
        face_detection_msg_file(
            face_label_id=["a"],
            centroids=[Point(-50, 9000, -1)],
            width=[1.0],
            height=[1.0],
            mutualGaze=[True],
        ),
        face_detection_msg_file(
            face_label_id=[str(i) for i in range(500)],
            centroids=[Point(i % 640, i % 480, 1.0) for i in range(500)],
            width=[10.0] * 500,
            height=[10.0] * 500,
            mutualGaze=[False] * 500,
        ),
    ]
    for msg in bad_faces:
        inputs.keep_publishing(msg, 0.3)
    inputs.keep_publishing(Float32(math.nan), 0.3, inputs.sound)
    inputs.keep_publishing(Float32(math.inf), 0.3, inputs.sound)
    for image in (
        Image(height=10, width=10, encoding="rgb8", step=30, data=bytes(10)),  # short data
        Image(height=480, width=640, encoding="yuv422", step=1280, data=bytes(640 * 480 * 2)),
        Image(height=48, width=64, encoding="rgb8", step=192, data=bytes(64 * 48 * 3)),
    ):
        inputs.keep_publishing(image, 0.3, inputs.image)
    assert set_mode("scanning") == 1
    inputs.keep_publishing(
        Image(height=48, width=64, encoding="rgb8", step=192, data=bytes(range(256)) * 36),
        0.5,
        inputs.image,
    )
    assert node.poll() is None, "the node is still running"
    t0 = time.monotonic()
    assert set_mode("social") == 1
    wait_for(
        "statuses after the bad input",
        lambda: any(t >= t0 and s == "social" for t, s, _ in watcher.statuses),
    )


def test_attention_watch_shows_the_running_tree(ros_node: RosMaster, inputs: Inputs) -> None:
    assert set_mode("disabled") == 1

    held = r"--> Hold still \[\*\] -- disabled: head centred"
    seen: list[str] = []

    def watched() -> str | None:
        """attention-watch's output once its latched snapshot shows the head centred and
        held (a snapshot period after the head got there, however long the centring
        took on this machine: asked again until then)."""
        done = ros_node.run([str(VENV_BIN / "attention-watch"), "--once", "--no-colour"])
        assert done.returncode == 0, done.stderr
        seen.append(done.stdout)
        return done.stdout if re.search(held, done.stdout) else None

    try:
        out = wait_for("attention-watch showing the head held", watched)
    except TimeoutError as err:
        raise AssertionError(seen[-1] if seen else "attention-watch printed nothing") from err
    assert "mode: disabled" in out
    assert "Disabled" in out and "Centre head" in out
    assert "inputs: faces" in out


def test_client_behaviours_drive_the_node_from_a_py_trees_controller(inputs: Inputs) -> None:
    import py_trees

    from ros_adapter.clients import (
        SetAttentionMode,
        WaitForAttentionStatus,
        is_mutual_gaze_discovered,
    )

    root = py_trees.composites.Sequence(
        "Controller",
        memory=True,
        children=[
            SetAttentionMode("seeking", timeout_s=WAIT_S),
            is_mutual_gaze_discovered(timeout_s=WAIT_S),
            SetAttentionMode("bogus", name="Refused mode", timeout_s=WAIT_S),
        ],
    )
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup(timeout=WAIT_S)
    face = inputs.face(320, 240, 1.0, True)
    deadline = time.monotonic() + 3 * WAIT_S  # the three waits above, one after another
    while root.status != py_trees.common.Status.FAILURE and time.monotonic() < deadline:
        tree.tick()
        inputs.faces.publish(face)
        time.sleep(0.05)
    waited, refused = root.children[1], root.children[2]
    assert waited.status == py_trees.common.Status.SUCCESS, waited.feedback_message
    assert "seeking/2" in waited.feedback_message
    assert refused.status == py_trees.common.Status.FAILURE
    assert "refused" in refused.feedback_message
    timeout = WaitForAttentionStatus("scanning", (2,), timeout_s=0.3)
    timeout.setup()
    timeout.tick_once()
    time.sleep(0.4)
    timeout.tick_once()
    assert timeout.status == py_trees.common.Status.FAILURE
    assert "within" in timeout.feedback_message


def camera_frame(shift: int) -> Any:
    import numpy as np
    from skimage import data

    from ros_adapter.conversions import image_to_msg

    photo = data.astronaut()  # type: ignore[no-untyped-call]  # 512 x 512 rgb
    frame = np.zeros((480, 640, 3), np.uint8)
    frame[:, :512] = np.roll(photo, shift, axis=1)[16:496]
    return image_to_msg(frame)


def test_verbose_mode_publishes_diagnostic_images(inputs: Inputs) -> None:
    import rospy
    from sensor_msgs.msg import Image

    assert set_mode("scanning") == 1
    got: dict[str, Any] = {}
    subs = [
        rospy.Subscriber(
            f"/overtAttention/{name}",
            Image,
            lambda msg, name=name: got.setdefault(name, msg),
            queue_size=1,
        )
        for name in ("saliency", "memory", "annotated")
    ]
    deadline = time.monotonic() + WAIT_S
    shift = 0
    while len(got) < 3 and time.monotonic() < deadline:
        inputs.image.publish(camera_frame(shift))
        shift += 7
        time.sleep(0.1)
    for sub in subs:
        sub.unregister()
    assert set(got) == {"saliency", "memory", "annotated"}
    annotated = got["annotated"]
    assert (annotated.width, annotated.height, annotated.encoding) == (640, 480, "rgb8")
    assert got["saliency"].encoding == "rgb8" and got["saliency"].width == 320


def test_verbose_mode_keeps_the_camera_subscribed_in_every_mode(inputs: Inputs) -> None:
    """Without verbose mode only scanning subscribes (``tests/ros/test_health.py``); the
    annotated image draws on the camera's frames in every mode."""
    import rosgraph.masterapi

    def camera_subscribers() -> list[str]:
        _pubs, subs, _srvs = rosgraph.masterapi.Master("/camera_check").getSystemState()
        return next((list(n) for t, n in subs if t == "/camera/color/image_raw"), [])

    for state in ("disabled", "social"):
        assert set_mode(state) == 1
        time.sleep(0.2)  # a few ticks: a change would be under way
        assert "/overtAttention" in camera_subscribers(), state


def test_on_shutdown_the_head_returns_to_neutral(
    node: subprocess.Popen[str], inputs: Inputs, watcher: Watcher
) -> None:
    """Last in this module: it stops the node."""
    import rospy

    from attention_bt.model.config import AttentionConfig

    assert set_mode("location", 1.0, 1.5, 0.5) == 1  # look away from neutral first
    t_aim = time.monotonic()
    wait_for("the head to leave neutral", lambda: watcher.goals_since(t_aim))
    time.sleep(1.0)
    t0 = time.monotonic()
    RosMaster.stop_process(node)
    assert node.returncode == 0
    goals = watcher.goals_since(t0)
    assert goals, "a goal was sent on shutdown"
    last = goals[-1].points[-1]
    names = goals[-1].joint_names
    neutral = AttentionConfig()
    assert last.positions[names.index("HeadYaw")] == pytest.approx(neutral.neutral_yaw, abs=1e-4)
    assert last.positions[names.index("HeadPitch")] == pytest.approx(
        neutral.neutral_pitch, abs=1e-4
    )
    del rospy
