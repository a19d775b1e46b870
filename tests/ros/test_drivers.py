"""attention-drivers: the original unit-test drivers, for trying the node without a
simulator. The generators are checked without ROS; then the drivers run as a
subprocess on a real master, their messages are read back by type, and the node, on
the robot's topics with no head action server anywhere, takes social mode from them.

All topics live under :data:`PREFIX` (the session's master may hold processes other
modules left, e.g. a trajectory server on the default head action name), and only
statuses published by the node itself are counted.
"""

from __future__ import annotations

import contextlib
import random
import re
import statistics
import subprocess
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from ros_adapter.tools.drivers import (
    DEPTH_RANGE_M,
    IMAGE_HEIGHT,
    IMAGE_WIDTH,
    MAX_FACES,
    SOUND_LIMIT_DEG,
    build_parser,
    options_from,
    random_direction,
    random_faces,
)

from .harness import REPO, RosMaster

PREFIX = "/drivertest"
NODE = "/overtAttention"
VENV_BIN = REPO / ".venv" / "bin"
POSE = (1.5, -0.5, 30.0)  # x m, y m, theta deg
ENGAGE_S = 30.0
"""How long the node may take to report social/2 from the drivers' faces: a wait, which
ends as soon as it comes (on a loaded machine the node takes seconds to start)."""


# --- without ROS ---------------------------------------------------------------------


def test_random_faces_lie_in_the_image_at_plausible_depths() -> None:
    rng = random.Random(1)
    draws = [random_faces(rng) for _ in range(500)]
    assert {len(d) for d in draws} == set(range(1, MAX_FACES + 1))
    faces = [f for d in draws for f in d]
    assert all(0.0 <= f.x < IMAGE_WIDTH and 0.0 <= f.y < IMAGE_HEIGHT for f in faces)
    assert all(DEPTH_RANGE_M[0] <= f.depth <= DEPTH_RANGE_M[1] for f in faces)
    assert all(f.size > 0.0 for f in faces)
    gazes = sum(f.mutual_gaze for f in faces) / len(faces)
    assert 0.3 < gazes < 0.7, "mutual gaze is random, not constant"


def test_random_sound_directions_stay_within_the_microphones_range() -> None:
    rng = random.Random(2)
    directions = [random_direction(rng) for _ in range(1000)]
    assert all(abs(d) <= SOUND_LIMIT_DEG for d in directions)
    assert min(directions) < -60.0 and max(directions) > 60.0


def test_the_command_line_gives_the_pose_and_the_streams() -> None:
    args = build_parser().parse_args(["--x", "1.5", "--theta", "-90", "--no-sound"])
    options = options_from(args)
    assert (options.x, options.y, options.theta_deg) == (1.5, 0.0, -90.0)
    assert (options.faces, options.sound, options.joints) == (True, False, True)


# --- on a real master -------------------------------------------------------------------


def within(check: Callable[[], Any], timeout: float) -> bool:
    """Whether ``check()`` comes true within ``timeout`` seconds."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if check():
            return True
        time.sleep(0.05)
    return bool(check())


def poll(check: Callable[[], Any], timeout: float, what: str) -> Any:
    if not within(check, timeout):
        raise AssertionError(f"timed out after {timeout:.0f} s waiting for {what}")
    return check()


def forget_parameters(node: str) -> None:
    """Delete ``node``'s private parameters: ``_key:=value`` outlives the node that was
    given it, and the next node of that name would read it as its own."""
    import rospy

    with contextlib.suppress(KeyError):  # none set
        rospy.delete_param(node)


def set_social() -> int:
    import rospy
    from cssr_system.srv import setMode

    call = rospy.ServiceProxy("/overtAttention/set_mode", setMode)
    return int(call("social", 0.0, 0.0, 0.0).mode_set_success)


@pytest.fixture(scope="module")
def topics_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    source = (REPO / "config" / "pepperTopics.dat").read_text(encoding="utf-8")
    path = tmp_path_factory.mktemp("drivers") / "driverTopics.dat"
    path.write_text(re.sub(r"(\s)/", rf"\1{PREFIX}/", source), encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def drivers(ros_node: RosMaster, topics_file: Path) -> Iterator[subprocess.Popen[str]]:
    x, y, theta = POSE
    proc = ros_node.spawn(
        [
            str(VENV_BIN / "attention-drivers"),
            *("--x", str(x), "--y", str(y), "--theta", str(theta)),
            *("--seed", "4", "--topics", str(topics_file)),
        ],
        python=False,
    )
    yield proc
    RosMaster.stop_process(proc)


def test_drivers_publish_faces_sound_pose_and_joints_of_the_right_types(
    drivers: subprocess.Popen[str],
) -> None:
    import rospy
    from cssr_system.msg import face_detection_msg_file
    from geometry_msgs.msg import Pose2D
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float32

    def wait(topic: str, msg_type: Any) -> Any:
        return rospy.wait_for_message(f"{PREFIX}{topic}", msg_type, timeout=15)

    faces = wait("/faceDetection/data", face_detection_msg_file)
    n = len(faces.face_label_id)
    assert 1 <= n <= MAX_FACES
    assert len(faces.centroids) == len(faces.width) == len(faces.height) == n
    assert len(faces.mutualGaze) == n
    for c in faces.centroids:
        assert 0.0 <= c.x < IMAGE_WIDTH and 0.0 <= c.y < IMAGE_HEIGHT
        assert DEPTH_RANGE_M[0] <= c.z <= DEPTH_RANGE_M[1]
    assert abs(wait("/soundDetection/direction", Float32).data) <= SOUND_LIMIT_DEG
    pose = wait("/robotLocalization/pose", Pose2D)
    assert (pose.x, pose.y, pose.theta) == pytest.approx(POSE)
    joints = wait("/joint_states", JointState)
    assert set(joints.name) == {"HeadYaw", "HeadPitch"}
    assert len(joints.position) == 2


TICKS = 200
"""How many of the drivers' loop ticks (50 Hz: 4 s) the rates are read over."""


def test_drivers_publish_at_their_rates(drivers: subprocess.Popen[str]) -> None:
    """One loop publishes the joint states every tick (stamped), the faces every 5th and
    the sound every 10th, so the rates are read off the joint states' stamps and the
    others counted against them, never over a wall-time window: a loaded machine delays
    the delivery, and a late loop skips a tick rather than bursting."""
    import rospy
    from cssr_system.msg import face_detection_msg_file
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float32

    counts = {"faces": 0, "sound": 0}
    ticks: list[tuple[float, int, int]] = []  # each joint state: stamp, faces, sound so far
    lock = threading.Lock()

    def counter(stream: str) -> Callable[[Any], None]:
        def count(_msg: Any) -> None:
            with lock:
                counts[stream] += 1

        return count

    def tick(msg: Any) -> None:
        with lock:
            ticks.append((msg.header.stamp.to_sec(), counts["faces"], counts["sound"]))

    subs = [
        rospy.Subscriber(f"{PREFIX}/faceDetection/data", face_detection_msg_file, counter("faces")),
        rospy.Subscriber(f"{PREFIX}/soundDetection/direction", Float32, counter("sound")),
        rospy.Subscriber(f"{PREFIX}/joint_states", JointState, tick),
    ]
    try:
        poll(lambda: all(s.get_num_connections() > 0 for s in subs), 30, "connections")
        skip = 10  # the first messages of every connection come in whatever order
        poll(lambda: len(ticks) > skip + TICKS, 60, f"{skip + TICKS} joint states")
    finally:
        for sub in subs:
            sub.unregister()
    with lock:
        (start, faces0, sound0), (end, faces1, sound1) = ticks[skip], ticks[skip + TICKS]
        stamps = [t for t, _, _ in ticks[skip : skip + TICKS + 1]]
    periods = [b - a for a, b in zip(stamps, stamps[1:], strict=False)]
    # 50 Hz: the loop's period is what most ticks take (a late tick is followed by a
    # short one, or skips), and it is never faster
    assert statistics.median(periods) == pytest.approx(1 / 50, rel=0.1), periods
    assert TICKS / (end - start) <= 50.5, end - start
    # 10 and 5 Hz: every 5th and 10th tick, so 40 and 20 of 200; the two ends of the
    # window are arrivals on three connections, each a message or so apart
    assert abs(faces1 - faces0 - TICKS / 5) <= 3, faces1 - faces0
    assert abs(sound1 - sound0 - TICKS / 10) <= 3, sound1 - sound0


def test_the_node_takes_social_mode_from_the_drivers_without_a_head_server(
    ros_node: RosMaster, drivers: subprocess.Popen[str], topics_file: Path
) -> None:
    import rospy
    import rosservice
    from cssr_system.msg import Status

    forget_parameters(NODE)  # e.g. another module's _platform:=simulator
    node = ros_node.spawn(
        [
            str(VENV_BIN / "attention-node"),  # the robot platform, as on Pepper
            f"_robotTopics:={topics_file}",  # ... but on the drivers' prefixed topics
        ],
        python=False,
    )
    statuses: list[tuple[str, int]] = []

    def on_status(msg: Any) -> None:
        if msg._connection_header.get("callerid") == NODE:  # not a stray publisher's
            statuses.append((msg.state, int(msg.value)))

    sub = rospy.Subscriber("/overtAttention/mode", Status, on_status, queue_size=100)
    try:
        served = within(
            lambda: (
                node.poll() is not None
                or rosservice.get_service_node("/overtAttention/set_mode") == NODE
            ),
            20,
        )
        replied = served and node.poll() is None and set_social() == 1
        engaged = replied and within(lambda: ("social", 2) in statuses, ENGAGE_S)
        alive = node.poll() is None
    finally:
        sub.unregister()
        out = RosMaster.stop_process(node)
        forget_parameters(NODE)
    said = f"the node said:\n{out[-3000:]}"
    assert replied, f"set_mode social did not answer 1; {said}"
    assert engaged, f"no social/2 (a face within 3 m) in {ENGAGE_S:.0f} s; {said}"
    assert alive, f"the node stopped without a head action server; {said}"
    assert node.returncode == 0, said
    assert "Traceback" not in out, said


def test_drivers_publish_only_what_is_asked_and_stop_cleanly_on_ctrl_c(
    ros_node: RosMaster, topics_file: Path
) -> None:
    import rosgraph.masterapi
    import rospy
    from geometry_msgs.msg import Pose2D

    name = "/drivers_ctrl_c"  # beside the module's drivers, on the same topics
    proc = ros_node.spawn(
        [
            str(VENV_BIN / "attention-drivers"),
            *("--no-faces", "--no-sound", "--no-joints", "--theta", "-45"),
            *("--topics", str(topics_file), f"__name:={name[1:]}"),
        ],
        python=False,
    )
    poses: list[float] = []

    def on_pose(msg: Any) -> None:
        if msg._connection_header.get("callerid") == name:
            poses.append(msg.theta)

    sub = rospy.Subscriber(f"{PREFIX}/robotLocalization/pose", Pose2D, on_pose)
    try:
        # it publishes once every publisher is advertised: then ask the master which
        published = within(lambda: bool(poses), 15)
    finally:
        sub.unregister()
    publishers, _, _ = rosgraph.masterapi.Master("/drivers_test").getSystemState()
    topics = {topic for topic, nodes in publishers if name in nodes}
    out = RosMaster.stop_process(proc)
    assert published, out
    assert set(poses) == {-45.0}
    assert topics == {f"{PREFIX}/robotLocalization/pose", "/rosout"}
    assert proc.returncode == 0, out
    assert "publishing pose;" in out
    assert "attention-drivers stopped" in out
