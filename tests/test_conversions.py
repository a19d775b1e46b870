"""Message <-> core conversions, without a master: bad input is data plus problems."""

from __future__ import annotations

import io
import math

import genpy
import numpy as np
import pytest
from cssr_system.msg import face_detection_msg_file
from geometry_msgs.msg import Point
from geometry_msgs.msg import Pose2D as Pose2DMsg
from sensor_msgs.msg import Image, JointState

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import CameraSpec, HeadAngles
from attention_bt.model.limits import PEPPER_HEAD, within_limits
from attention_bt.model.motion import JOINT_NAMES, HeadTrajectory, minimum_jerk
from ros_adapter import conversions as cv

CAMERA = CameraSpec("RealSenseCamera", 640, 480, math.radians(69.5), math.radians(42.5))
HEAD = HeadAngles(yaw=0.1, pitch=-0.2)


def faces_msg(
    labels: list[str],
    points: list[tuple[float, float, float]],
    gaze: list[bool] | None = None,
    width: list[float] | None = None,
    height: list[float] | None = None,
) -> face_detection_msg_file:
    return face_detection_msg_file(
        face_label_id=labels,
        centroids=[Point(*p) for p in points],
        width=width or [],
        height=height or [],
        mutualGaze=gaze or [],
    )


def round_trip(msg: genpy.Message) -> genpy.Message:
    """Serialize and deserialize: what a subscriber really gets."""
    buff = io.BytesIO()
    msg.serialize(buff)
    return type(msg)().deserialize(buff.getvalue())


# --- faces -------------------------------------------------------------------------


def test_well_formed_faces_convert_with_no_problems() -> None:
    msg = round_trip(
        faces_msg(["a", "b"], [(100, 200, 1.5), (500, 100, 0.0)], [True, False], [30, 40], [30, 40])
    )
    frame, problems = cv.faces_from_msg(msg, CAMERA, 12.5, HEAD)
    assert problems == []
    assert frame.stamp == 12.5 and frame.head == HEAD
    assert [(f.index, f.x, f.y, f.depth, f.mutual_gaze, f.label) for f in frame.faces] == [
        (0, 100.0, 200.0, 1.5, True, "a"),
        (1, 500.0, 100.0, 0.0, False, "b"),
    ]


@pytest.mark.parametrize(
    ("labels", "points", "expected"),
    [
        (["a", "b", "c"], [(10, 10, 1), (20, 20, 1)], 2),
        (["a"], [(10, 10, 1), (20, 20, 1), (30, 30, 1)], 1),
    ],
)
def test_unequal_label_and_centroid_arrays_use_the_common_prefix(
    labels: list[str], points: list[tuple[float, float, float]], expected: int
) -> None:
    frame, problems = cv.faces_from_msg(faces_msg(labels, points), CAMERA, 0.0, None)
    assert len(frame.faces) == expected
    assert any(f"using the first {expected}" in p for p in problems)


def test_centroids_without_labels_are_faces_without_labels() -> None:
    frame, problems = cv.faces_from_msg(faces_msg([], [(10, 10, 1), (20, 20, 1)]), CAMERA, 0, None)
    assert [f.label for f in frame.faces] == ["", ""]
    assert any("empty" in p for p in problems)


def test_empty_mutual_gaze_with_centroids_means_no_gaze() -> None:
    msg = round_trip(faces_msg(["a", "b"], [(10, 10, 1), (20, 20, 1)], gaze=[]))
    frame, problems = cv.faces_from_msg(msg, CAMERA, 0.0, None)
    assert [f.mutual_gaze for f in frame.faces] == [False, False]
    assert any("mutualGaze is empty" in p for p in problems)


def test_short_mutual_gaze_and_width_default_the_missing_entries() -> None:
    msg = faces_msg(["a", "b"], [(10, 10, 1), (20, 20, 1)], gaze=[True], width=[5.0])
    frame, problems = cv.faces_from_msg(msg, CAMERA, 0.0, None)
    assert [f.mutual_gaze for f in frame.faces] == [True, False]
    assert any("mutualGaze is 1 entries" in p for p in problems)
    assert any(p.startswith("width has 1") for p in problems)


@pytest.mark.parametrize(
    "point",
    [
        (math.nan, 10.0, 1.0),
        (10.0, math.nan, 1.0),
        (math.inf, 10.0, 1.0),
        (10.0, -math.inf, 1.0),
        (-1.0, 10.0, 1.0),
        (10.0, -0.5, 1.0),
        (640.0, 10.0, 1.0),
        (10.0, 480.0, 1.0),
        (1e9, 1e9, 1.0),
    ],
)
def test_bad_pixels_are_skipped_and_said(point: tuple[float, float, float]) -> None:
    msg = round_trip(faces_msg(["bad", "good"], [point, (639.5, 479.5, 2.0)], [True, True]))
    frame, problems = cv.faces_from_msg(msg, CAMERA, 0.0, None)
    assert [(f.index, f.label) for f in frame.faces] == [(1, "good")]
    assert len(problems) == 1 and problems[0].startswith("face 0:")
    assert "skipped" in problems[0]


@pytest.mark.parametrize("z", [math.nan, -1.0, math.inf, -math.inf])
def test_bad_depth_becomes_unknown(z: float) -> None:
    frame, problems = cv.faces_from_msg(faces_msg(["a"], [(10, 10, z)], [True]), CAMERA, 0, None)
    assert frame.faces[0].depth == 0.0
    assert any("unknown" in p for p in problems)


def test_five_hundred_faces_keep_the_first_fifty() -> None:
    points = [(float(i % 640), 100.0, 1.0) for i in range(500)]
    msg = faces_msg([str(i) for i in range(500)], points, [False] * 500)
    frame, problems = cv.faces_from_msg(msg, CAMERA, 0.0, None)
    assert len(frame.faces) == cv.MAX_FACES
    assert [f.label for f in frame.faces] == [str(i) for i in range(cv.MAX_FACES)]
    assert any("500 faces" in p for p in problems)


def test_an_empty_message_is_no_faces_and_no_problem() -> None:
    frame, problems = cv.faces_from_msg(face_detection_msg_file(), CAMERA, 3.0, None)
    assert frame.faces == () and problems == []


def test_garbage_instead_of_a_message_does_not_raise() -> None:
    class Junk:
        face_label_id = ["a", "b"]
        centroids = [object(), None]
        mutualGaze = 5  # not a list

    frame, problems = cv.faces_from_msg(Junk(), CAMERA, 0.0, None)
    assert frame.faces == ()
    assert len([p for p in problems if "not a point" in p]) == 2


def test_legacy_unit_tests_face_message_is_accepted() -> None:
    legacy = cv.legacy_face_class()
    assert legacy._md5sum == cv.LEGACY_FACE_MD5
    msg = round_trip(
        legacy(face_labels=[7, 8], centroids=[Point(10, 20, 1), Point(30, 40, 0)], mutualGaze=[1])
    )
    frame, problems = cv.faces_from_msg(msg, CAMERA, 0.0, None)
    assert [(f.label, f.mutual_gaze) for f in frame.faces] == [("7", True), ("8", False)]
    assert len(problems) == 1 and "mutualGaze" in problems[0]


# --- voice, joints, pose ----------------------------------------------------------


def test_voice_degrees_become_radians() -> None:
    voice, problems = cv.voice_from_msg(30.0, 4.0, HEAD)
    assert problems == [] and voice is not None
    assert voice.yaw == pytest.approx(math.radians(30.0))
    assert (voice.stamp, voice.head) == (4.0, HEAD)
    left, _ = cv.voice_from_msg(-70.0, 0.0, None)
    assert left is not None and left.yaw == pytest.approx(math.radians(-70.0))


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, 180.5, -400.0])
def test_bad_sound_direction_is_none_and_said(value: float) -> None:
    voice, problems = cv.voice_from_msg(value, 0.0, None)
    assert voice is None and len(problems) == 1


def test_joint_state_is_looked_up_by_name_in_any_order() -> None:
    msg = JointState(
        name=["LShoulderPitch", "HeadPitch", "KneePitch", "HeadYaw"],
        position=[1.0, -0.25, 0.0, 0.5],
    )
    assert cv.head_from_joint_state(round_trip(msg)) == HeadAngles(yaw=0.5, pitch=-0.25)
    swapped = JointState(name=["HeadYaw", "HeadPitch"], position=[-1.0, 0.3])
    assert cv.head_from_joint_state(swapped) == HeadAngles(yaw=-1.0, pitch=0.3)


def test_the_head_joints_published_velocities_are_looked_up_by_name() -> None:
    msg = JointState(
        name=["KneePitch", "HeadPitch", "HeadYaw"],
        position=[0.0, -0.25, 0.5],
        velocity=[9.0, -0.5, 2.0],
    )
    assert cv.head_velocity_from_joint_state(round_trip(msg)) == (2.0, -0.5)


@pytest.mark.parametrize(
    ("names", "velocities"),
    [
        (["HeadYaw", "HeadPitch"], []),  # the field is optional: no velocities at all
        (["HeadYaw", "HeadPitch"], [0.1]),
        (["HeadYaw", "KneePitch"], [0.1, 0.2]),
        (["HeadYaw", "HeadPitch"], [math.nan, 0.0]),
    ],
)
def test_joint_states_without_usable_head_velocities_have_none(
    names: list[str], velocities: list[float]
) -> None:
    msg = JointState(name=names, position=[0.0] * len(names), velocity=velocities)
    assert cv.head_velocity_from_joint_state(msg) is None


@pytest.mark.parametrize(
    ("names", "positions", "why"),
    [
        (["HeadYaw", "HeadPitch"], [0.1], "positions"),
        (["HeadYaw"], [0.1], "HeadPitch"),
        (["LShoulderPitch"], [0.1], "HeadYaw or HeadPitch"),
        (["HeadYaw", "HeadPitch"], [math.nan, 0.0], "finite"),
        (["HeadYaw", "HeadPitch"], [0.0, math.inf], "finite"),
        ([], [], "HeadYaw or HeadPitch"),
    ],
)
def test_unusable_joint_states_are_none(names: list[str], positions: list[float], why: str) -> None:
    msg = JointState(name=names, position=positions)
    assert cv.head_from_joint_state(msg) is None
    assert why in cv.joint_state_problem(msg)


def test_pose_theta_degrees_become_radians() -> None:
    pose = cv.pose_from_msg(round_trip(Pose2DMsg(x=1.0, y=-2.0, theta=90.0)))
    assert pose is not None
    assert (pose.x, pose.y) == (1.0, -2.0)
    assert pose.theta == pytest.approx(math.pi / 2)
    wrapped = cv.pose_from_msg(Pose2DMsg(x=0.0, y=0.0, theta=270.0))
    assert wrapped is not None and wrapped.theta == pytest.approx(-math.pi / 2)


@pytest.mark.parametrize("bad", [(math.nan, 0, 0), (0, math.inf, 0), (0, 0, math.nan)])
def test_non_finite_pose_is_none(bad: tuple[float, float, float]) -> None:
    assert cv.pose_from_msg(Pose2DMsg(*bad)) is None


# --- images ------------------------------------------------------------------------


def rgb_pattern(height: int = 4, width: int = 5) -> np.ndarray:
    rows, cols = np.mgrid[0:height, 0:width]
    return np.stack([rows * 10, cols * 10, rows + cols], axis=-1).astype(np.uint8)


def image_msg(encoding: str, pixels: np.ndarray, pad: int = 0) -> Image:
    height, width = pixels.shape[:2]
    channels = 1 if pixels.ndim == 2 else pixels.shape[2]
    rows = pixels.reshape(height, width * channels)
    padded = np.concatenate([rows, np.full((height, pad), 77, np.uint8)], axis=1)
    return Image(
        height=height,
        width=width,
        encoding=encoding,
        step=width * channels + pad,
        data=padded.tobytes(),
    )


def test_rgb8_image_round_trips() -> None:
    pixels = rgb_pattern()
    msg = round_trip(cv.image_to_msg(pixels, "rgb8", 2.5))
    assert msg.header.stamp.to_sec() == 2.5 and msg.step == 15
    out, problems = cv.image_from_msg(msg, None)
    assert problems == [] and out is not None
    np.testing.assert_array_equal(out, pixels)
    assert not out.flags.writeable and out.flags.c_contiguous


def test_bgr8_and_bgra8_become_rgb() -> None:
    pixels = rgb_pattern()
    out, problems = cv.image_from_msg(image_msg("bgr8", pixels[:, :, ::-1].copy()), None)
    assert problems == [] and out is not None
    np.testing.assert_array_equal(out, pixels)
    bgra = np.concatenate([pixels[:, :, ::-1], np.full((4, 5, 1), 255, np.uint8)], axis=2)
    out, _ = cv.image_from_msg(image_msg("bgra8", bgra), None)
    assert out is not None and out.shape == (4, 5, 3)
    np.testing.assert_array_equal(out, pixels)
    rgba = np.concatenate([pixels, np.zeros((4, 5, 1), np.uint8)], axis=2)
    out, _ = cv.image_from_msg(image_msg("rgba8", rgba), None)
    assert out is not None
    np.testing.assert_array_equal(out, pixels)


def test_mono8_image_round_trips() -> None:
    grey = rgb_pattern()[:, :, 0].copy()
    out, problems = cv.image_from_msg(round_trip(cv.image_to_msg(grey, "mono8")), None)
    assert problems == [] and out is not None and out.shape == (4, 5)
    np.testing.assert_array_equal(out, grey)


@pytest.mark.parametrize("encoding", ["rgb8", "bgr8", "mono8"])
def test_row_padding_in_step_is_honoured(encoding: str) -> None:
    pixels = rgb_pattern() if encoding != "mono8" else rgb_pattern()[:, :, 1].copy()
    source = pixels[:, :, ::-1].copy() if encoding == "bgr8" else pixels
    out, problems = cv.image_from_msg(round_trip(image_msg(encoding, source, pad=3)), None)
    assert problems == [] and out is not None
    np.testing.assert_array_equal(out, pixels)


def test_image_of_another_size_is_used_and_said() -> None:
    out, problems = cv.image_from_msg(image_msg("rgb8", rgb_pattern()), CAMERA)
    assert out is not None and out.shape == (4, 5, 3)
    assert problems == ["image is 5x4, the configured RealSenseCamera is 640x480"]


def test_image_of_the_configured_size_has_no_problem() -> None:
    frame = np.zeros((480, 640, 3), np.uint8)
    out, problems = cv.image_from_msg(cv.image_to_msg(frame), CAMERA)
    assert out is not None and problems == []


@pytest.mark.parametrize(
    ("change", "why"),
    [
        ({"encoding": "yuv422"}, "encoding"),
        ({"encoding": "16UC1"}, "encoding"),
        ({"width": 0}, "empty"),
        ({"height": 0}, "empty"),
        ({"step": 4}, "step"),
        ({"data": bytes(10)}, "bytes"),
        ({"data": bytes(61)}, "bytes"),
        ({"width": 6}, "step"),
        ({"height": 5}, "bytes"),
    ],
)
def test_unusable_images_are_none_and_said(change: dict[str, object], why: str) -> None:
    msg = image_msg("rgb8", rgb_pattern())
    for key, value in change.items():
        setattr(msg, key, value)
    out, problems = cv.image_from_msg(msg, CAMERA)
    assert out is None
    assert len(problems) == 1 and why in problems[0]


def test_image_data_as_a_list_of_ints_is_accepted() -> None:
    pixels = rgb_pattern()
    msg = image_msg("rgb8", pixels)
    msg.data = list(msg.data)
    out, _ = cv.image_from_msg(msg, None)
    assert out is not None
    np.testing.assert_array_equal(out, pixels)


def test_zero_step_is_taken_as_packed() -> None:
    pixels = rgb_pattern()
    msg = image_msg("rgb8", pixels)
    msg.step = 0
    out, problems = cv.image_from_msg(msg, None)
    assert out is not None and "step is 0" in problems[0]
    np.testing.assert_array_equal(out, pixels)


def test_image_to_msg_refuses_wrong_shapes() -> None:
    with pytest.raises(ValueError, match="rgb8"):
        cv.image_to_msg(np.zeros((4, 5), np.uint8), "rgb8")
    with pytest.raises(ValueError, match="uint8"):
        cv.image_to_msg(np.zeros((4, 5, 3), np.float32), "rgb8")


# --- head goal -----------------------------------------------------------------------


def test_trajectory_goal_is_in_joint_order_and_within_limits() -> None:
    config = AttentionConfig()
    traj = minimum_jerk(
        HeadAngles(yaw=0.0, pitch=0.0), HeadAngles(yaw=1.0, pitch=0.3), config.peak_head_velocity
    )
    goal = round_trip(cv.trajectory_to_goal(traj))
    assert goal._md5sum == "69636787b6ecbde4d61d711979bc7ecb"
    assert list(goal.trajectory.joint_names) == list(JOINT_NAMES) == ["HeadPitch", "HeadYaw"]
    points = goal.trajectory.points
    assert len(points) == len(traj.times)
    for point, t, pos, vel, acc in zip(
        points, traj.times, traj.positions, traj.velocities, traj.accelerations, strict=True
    ):
        assert point.time_from_start.to_sec() == pytest.approx(t, abs=1e-9)
        assert list(point.positions) == pytest.approx(list(pos))
        assert list(point.velocities) == pytest.approx(list(vel))
        assert list(point.accelerations) == pytest.approx(list(acc))
    last = cv.goal_positions(goal)[-1]
    assert last == pytest.approx({"HeadPitch": 0.3, "HeadYaw": 1.0})


def test_trajectory_goal_is_stamped_with_the_tick_that_planned_it() -> None:
    """A planned move carries its start time, so a controller that gets it late skips
    what is past; a move without one starts when it arrives (stamp zero)."""
    from attention_bt.model.superposition import GazePlan

    config = AttentionConfig()
    plan = GazePlan.at(HeadAngles(0.0, 0.0)).retarget(
        1234.5, HeadAngles(0.5, 0.0), config.peak_head_velocity
    )
    stamped = round_trip(cv.trajectory_to_goal(plan.trajectory(1234.5)))
    assert stamped.trajectory.header.stamp.to_sec() == pytest.approx(1234.5, abs=1e-6)
    unstamped = minimum_jerk(HeadAngles(0.0, 0.0), HeadAngles(0.5, 0.0), 3.0)
    assert round_trip(cv.trajectory_to_goal(unstamped)).trajectory.header.stamp.is_zero()


def test_trajectory_goal_clamps_positions_outside_the_limits() -> None:
    """Defence in depth: a trajectory built by hand past the limits is clamped."""
    n = 3
    times = np.array([0.1, 0.2, 0.3])
    positions = np.array([[0.0, 1.0], [1.5, 3.0], [-2.0, -3.0]])  # (pitch, yaw)
    traj = HeadTrajectory(
        start=HeadAngles(0.0, 0.0),
        times=times,
        positions=positions,
        velocities=np.zeros((n, 2)),
        accelerations=np.zeros((n, 2)),
    )
    assert len(cv.trajectory_limit_problems(traj)) == 2
    for p in cv.goal_positions(cv.trajectory_to_goal(traj)):
        assert within_limits(HeadAngles(yaw=p["HeadYaw"], pitch=p["HeadPitch"]), PEPPER_HEAD)
    first, second, third = cv.goal_positions(cv.trajectory_to_goal(traj))
    assert first == {"HeadPitch": 0.0, "HeadYaw": 1.0}
    assert second == {"HeadPitch": PEPPER_HEAD.pitch_max, "HeadYaw": PEPPER_HEAD.yaw_max}
    assert third == {"HeadPitch": PEPPER_HEAD.pitch_min, "HeadYaw": PEPPER_HEAD.yaw_min}


def test_trajectory_goal_follows_another_joint_order() -> None:
    traj = HeadTrajectory(
        joint_names=("HeadYaw", "HeadPitch"),
        start=HeadAngles(0.0, 0.0),
        times=np.array([0.5]),
        positions=np.array([[0.4, -0.1]]),  # (yaw, pitch)
        velocities=np.zeros((1, 2)),
        accelerations=np.zeros((1, 2)),
    )
    goal = cv.trajectory_to_goal(traj)
    assert list(goal.trajectory.joint_names) == ["HeadYaw", "HeadPitch"]
    assert list(goal.trajectory.points[0].positions) == [0.4, -0.1]


# --- base twist --------------------------------------------------------------------


def test_moveto_twist_carries_the_angle() -> None:
    twist = cv.twist_for_rotation(-0.7, "moveto", 1.0)
    assert twist.angular.z == -0.7
    assert (twist.linear.x, twist.linear.y, twist.angular.x) == (0.0, 0.0, 0.0)


@pytest.mark.parametrize(("angle", "z"), [(0.5, 0.8), (-2.0, -0.8), (0.0, 0.0)])
def test_velocity_twist_carries_the_signed_speed(angle: float, z: float) -> None:
    assert cv.twist_for_rotation(angle, "velocity", 0.8).angular.z == z
    assert cv.rotation_duration(angle, 0.8) == pytest.approx(abs(angle) / 0.8)


def test_twist_refuses_bad_values() -> None:
    with pytest.raises(ValueError):
        cv.twist_for_rotation(math.nan, "moveto", 1.0)
    with pytest.raises(ValueError):
        cv.twist_for_rotation(0.1, "teleport", 1.0)
    with pytest.raises(ValueError):
        cv.twist_for_rotation(0.1, "velocity", 0.0)
