"""ROS messages <-> core values: the only place the two meet.

Pure functions: no rospy calls (genpy message classes only), so every rule here is
tested without a master. Bad input never raises out of a ``*_from_msg`` function: it
returns whatever is usable plus a list of human-readable problems, which the caller
logs as a rejection (throttled). Functions that build messages from core values
(``*_to_msg``, :func:`trajectory_to_goal`, :func:`twist_for_rotation`) are given
values the core produced; a programming error there raises ValueError.

Units on the wire, as the original system speaks them:

- ``/faceDetection/data``: centroid x, y in pixels of the camera image, z depth in
  metres (0.0 unknown).
- ``/soundDetection/direction``: DEGREES, head-relative, same sign as HeadYaw
  (positive left); the core holds radians.
- ``/robotLocalization/pose``: x, y metres, theta DEGREES; the core holds radians.
- ``/joint_states``: radians, looked up by joint name.
- ``sensor_msgs/Image``: rgb8, bgr8, rgba8, bgra8, mono8; the core holds H x W x 3
  rgb or H x W mono uint8 arrays.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Literal

import genpy
import numpy as np
import numpy.typing as npt
from control_msgs.msg import FollowJointTrajectoryGoal
from geometry_msgs.msg import Twist
from sensor_msgs.msg import Image
from std_msgs.msg import Header
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from attention_bt.model.geometry import CameraSpec, HeadAngles, Pose2D
from attention_bt.model.limits import PEPPER_HEAD, JointLimits, clamp_head, within_limits
from attention_bt.model.motion import HeadTrajectory
from attention_bt.model.percepts import Face, FaceFrame, VoiceReading

MAX_FACES = 50
"""At most this many faces are read from one message; the rest are dropped (and said)."""

MAX_VOICE_DEGREES = 180.0
"""A sound direction beyond +-180 degrees is not an angle the detector can mean."""

FACE_TYPE = "cssr_system/face_detection_msg_file"
LEGACY_FACE_TYPE = "unit_tests/faceDetection"
LEGACY_FACE_MD5 = "965cbff92a89a1b8bc40cf16fa28881f"
_LEGACY_FACE_DEFINITION = (
    "int32[] face_labels\n"
    "geometry_msgs/Point[] centroids\n"
    "bool[] mutualGaze\n"
    "================================================================================\n"
    "MSG: geometry_msgs/Point\n"
    "float64 x\nfloat64 y\nfloat64 z\n"
)
_legacy_face_class: type[Any] | None = None

# encoding -> (channels in the message, how to turn it into the core's layout)
ENCODINGS: dict[str, int] = {"rgb8": 3, "bgr8": 3, "rgba8": 4, "bgra8": 4, "mono8": 1}


def legacy_face_class() -> type[Any]:
    """The genpy class of the older test driver's ``unit_tests/faceDetection``.

    Generated once from its definition (md5 965cbff9...); it is not shipped as a
    package, so nothing can shadow a real one.
    """
    global _legacy_face_class
    if _legacy_face_class is None:
        import genpy.dynamic

        classes = genpy.dynamic.generate_dynamic(LEGACY_FACE_TYPE, _LEGACY_FACE_DEFINITION)
        _legacy_face_class = classes[LEGACY_FACE_TYPE]
    return _legacy_face_class


# ----------------------------------------------------------------------------------
# Faces
# ----------------------------------------------------------------------------------


def _as_list(value: object) -> list[Any]:
    if value is None:
        return []
    try:
        items: list[Any] = list(value)  # type: ignore[call-overload]
    except TypeError:
        return []
    return items


def _label_text(label: object) -> str:
    if isinstance(label, bytes):
        return label.decode("utf-8", errors="replace")
    return str(label)


def faces_from_msg(
    msg: Any, camera: CameraSpec, stamp: float, head: HeadAngles | None
) -> tuple[FaceFrame, list[str]]:
    """The faces of a ``face_detection_msg_file`` (or ``unit_tests/faceDetection``).

    ``Face.index`` is the face's position in the message. Rules for a faulty publisher:

    - label and centroid arrays of unequal length: the common prefix is used (an empty
      label array counts as "no labels": every centroid is a face, labelled "");
    - missing ``mutualGaze`` entries are False; ``width``/``height`` are not used;
    - a centroid with a non-finite pixel, or one outside the image
      (0 <= x < W, 0 <= y < H), is skipped;
    - a depth (``z``) that is negative or not finite becomes 0.0 (unknown);
    - only the first :data:`MAX_FACES` entries are read.
    """
    problems: list[str] = []
    legacy = hasattr(msg, "face_labels") and not hasattr(msg, "face_label_id")
    labels = _as_list(getattr(msg, "face_labels" if legacy else "face_label_id", None))
    centroids = _as_list(getattr(msg, "centroids", None))
    gaze = _as_list(getattr(msg, "mutualGaze", None))
    label_field = "face_labels" if legacy else "face_label_id"

    if not labels and centroids:
        count = len(centroids)
        problems.append(f"{label_field} is empty: {count} centroid(s) taken without labels")
        labels = [""] * count
    elif len(labels) != len(centroids):
        count = min(len(labels), len(centroids))
        problems.append(
            f"{label_field} has {len(labels)} entries but centroids {len(centroids)}: "
            f"using the first {count}"
        )
    else:
        count = len(centroids)

    if count and len(gaze) < count:
        what = "empty" if not gaze else f"{len(gaze)} entries for {count} faces"
        problems.append(f"mutualGaze is {what}: missing entries taken as no mutual gaze")
    if not legacy:
        for name in ("width", "height"):
            values = _as_list(getattr(msg, name, None))
            if values and len(values) != count:
                problems.append(f"{name} has {len(values)} entries for {count} faces (unused)")

    if count > MAX_FACES:
        problems.append(f"{count} faces in one message: only the first {MAX_FACES} are read")
        count = MAX_FACES

    faces: list[Face] = []
    for i in range(count):
        try:
            c = centroids[i]
            x, y = float(c.x), float(c.y)
            z = float(c.z)
        except (AttributeError, TypeError, ValueError):
            problems.append(f"face {i}: centroid {centroids[i]!r} is not a point: skipped")
            continue
        if not (math.isfinite(x) and math.isfinite(y)):
            problems.append(f"face {i}: pixel ({x}, {y}) is not finite: skipped")
            continue
        if not (0.0 <= x < camera.width and 0.0 <= y < camera.height):
            problems.append(
                f"face {i}: pixel ({x:.1f}, {y:.1f}) is outside the "
                f"{camera.width}x{camera.height} image: skipped"
            )
            continue
        if not (math.isfinite(z) and z >= 0.0):
            problems.append(f"face {i}: depth {z} is not a distance: taken as unknown (0)")
            z = 0.0
        mutual = bool(gaze[i]) if i < len(gaze) else False
        faces.append(Face(i, x, y, z, mutual, _label_text(labels[i])))
    return FaceFrame(tuple(faces), stamp, head), problems


# ----------------------------------------------------------------------------------
# Voice, joints, pose
# ----------------------------------------------------------------------------------


def voice_from_msg(
    value: float, stamp: float, head: HeadAngles | None
) -> tuple[VoiceReading | None, list[str]]:
    """A sound direction in DEGREES (std_msgs Float32/Float64 ``data``) as radians."""
    try:
        degrees = float(value)
    except (TypeError, ValueError):
        return None, [f"sound direction {value!r} is not a number"]
    if not math.isfinite(degrees):
        return None, [f"sound direction {degrees} is not finite"]
    if abs(degrees) > MAX_VOICE_DEGREES:
        return None, [f"sound direction {degrees} deg is beyond +-{MAX_VOICE_DEGREES:.0f} deg"]
    return VoiceReading(math.radians(degrees), stamp, head), []


def head_from_joint_state(msg: Any) -> HeadAngles | None:
    """HeadYaw and HeadPitch looked up by name in a JointState; None if unusable.

    Unusable: names and positions of unequal length, a joint missing, a non-finite
    position.
    """
    names = _as_list(getattr(msg, "name", None))
    positions = _as_list(getattr(msg, "position", None))
    if len(names) != len(positions):
        return None
    try:
        by_name = dict(zip((str(n) for n in names), positions, strict=True))
        yaw = float(by_name["HeadYaw"])
        pitch = float(by_name["HeadPitch"])
    except (KeyError, TypeError, ValueError):
        return None
    if not (math.isfinite(yaw) and math.isfinite(pitch)):
        return None
    return HeadAngles(yaw=yaw, pitch=pitch)


def head_velocity_from_joint_state(msg: Any) -> tuple[float, float] | None:
    """HeadYaw's and HeadPitch's published velocities (rad/s), looked up by name; None
    when the message has no velocities for both (the field is optional in JointState)
    or one is not a finite number."""
    names = [str(n) for n in _as_list(getattr(msg, "name", None))]
    velocities = _as_list(getattr(msg, "velocity", None))
    if len(names) != len(velocities) or not {"HeadYaw", "HeadPitch"} <= set(names):
        return None
    try:
        by_name = dict(zip(names, (float(v) for v in velocities), strict=True))
    except (TypeError, ValueError):
        return None
    yaw, pitch = by_name["HeadYaw"], by_name["HeadPitch"]
    if not (math.isfinite(yaw) and math.isfinite(pitch)):
        return None
    return yaw, pitch


def joint_state_problem(msg: Any) -> str:
    """Why :func:`head_from_joint_state` returned None (for the log)."""
    names = _as_list(getattr(msg, "name", None))
    positions = _as_list(getattr(msg, "position", None))
    if len(names) != len(positions):
        return f"{len(names)} joint names but {len(positions)} positions"
    missing = [j for j in ("HeadYaw", "HeadPitch") if j not in names]
    if missing:
        return f"no {' or '.join(missing)} among {len(names)} joints"
    return "HeadYaw or HeadPitch position is not a finite number"


def pose_from_msg(msg: Any) -> Pose2D | None:
    """A geometry_msgs/Pose2D (theta in DEGREES) as a core Pose2D (radians); None if bad."""
    try:
        return Pose2D.from_wire(float(msg.x), float(msg.y), float(msg.theta))
    except (AttributeError, TypeError, ValueError):
        return None


# ----------------------------------------------------------------------------------
# Images
# ----------------------------------------------------------------------------------


def _image_bytes(data: object) -> npt.NDArray[np.uint8] | None:
    if isinstance(data, (bytes, bytearray, memoryview)):
        return np.frombuffer(data, dtype=np.uint8)
    try:
        arr = np.asarray(data)
    except (TypeError, ValueError):
        return None
    if arr.ndim != 1 or not np.issubdtype(arr.dtype, np.integer):
        return None
    if arr.size and (arr.min() < 0 or arr.max() > 255):
        return None
    return arr.astype(np.uint8)


def image_from_msg(
    msg: Any, expected: CameraSpec | None
) -> tuple[npt.NDArray[np.uint8] | None, list[str]]:
    """A sensor_msgs/Image as an H x W x 3 rgb (or H x W mono) uint8 array, no cv_bridge.

    rgb8 and bgr8 (reordered to rgb), rgba8 and bgra8 (alpha dropped), mono8. Row
    padding (``step`` > width x channels) is honoured; ``step`` 0 is taken as packed.
    Zero size, an unknown encoding, a short step or a data length other than
    step x height give None. A size other than ``expected``'s is accepted and said.
    The array is read-only (it may be a view of the message's bytes).
    """
    try:
        width, height, step = int(msg.width), int(msg.height), int(msg.step)
        encoding = str(msg.encoding)
    except (AttributeError, TypeError, ValueError):
        return None, ["not an image message"]
    problems: list[str] = []
    if width <= 0 or height <= 0:
        return None, [f"image size {width}x{height} is empty"]
    channels = ENCODINGS.get(encoding.lower())
    if channels is None:
        return None, [f"image encoding '{encoding}' not supported ({', '.join(ENCODINGS)})"]
    row = width * channels
    if step == 0:
        problems.append("image step is 0: rows taken as unpadded")
        step = row
    if step < row:
        return None, [f"image step {step} is less than width x channels = {row}"]
    data = _image_bytes(getattr(msg, "data", None))
    if data is None:
        return None, ["image data is not a byte array"]
    if data.size != step * height:
        return None, [
            f"image data has {data.size} bytes, expected step x height = {step}x{height} "
            f"= {step * height}"
        ]
    rows = data.reshape(height, step)[:, :row]
    pixels = rows.reshape(height, width, channels) if channels > 1 else rows
    enc = encoding.lower()
    if enc in ("bgr8", "bgra8"):
        pixels = pixels[:, :, 2::-1]
    elif enc == "rgba8":
        pixels = pixels[:, :, :3]
    out = np.ascontiguousarray(pixels, dtype=np.uint8)
    out.setflags(write=False)  # frames are shared by snapshots: nobody draws on them
    size = image_size_problem(width, height, expected)
    if size is not None:
        problems.append(size)
    return out, problems


def image_size_problem(width: int, height: int, expected: CameraSpec | None) -> str | None:
    """The text :func:`image_from_msg` reports for a frame not of ``expected``'s size."""
    if expected is None or (width, height) == (expected.width, expected.height):
        return None
    return (
        f"image is {width}x{height}, the configured {expected.name} is "
        f"{expected.width}x{expected.height}"
    )


def image_to_msg(
    array: npt.NDArray[np.uint8],
    encoding: Literal["rgb8", "mono8"] = "rgb8",
    stamp: float = 0.0,
    frame_id: str = "",
) -> Any:
    """An H x W x 3 (rgb8) or H x W (mono8) uint8 array as a sensor_msgs/Image.

    ``data`` is ``array.tobytes()`` (``rospy.numpy_msg`` is broken on numpy >= 2.3).
    """
    arr = np.asarray(array)
    if arr.dtype != np.uint8:
        raise ValueError(f"image_to_msg: dtype {arr.dtype}, expected uint8")
    if encoding == "rgb8":
        if arr.ndim != 3 or arr.shape[2] != 3:
            raise ValueError(f"image_to_msg: rgb8 needs H x W x 3, got {arr.shape}")
    elif encoding == "mono8":
        if arr.ndim != 2:
            raise ValueError(f"image_to_msg: mono8 needs H x W, got {arr.shape}")
    else:
        raise ValueError(f"image_to_msg: encoding '{encoding}' (rgb8 or mono8)")
    height, width = int(arr.shape[0]), int(arr.shape[1])
    channels = 3 if encoding == "rgb8" else 1
    header = Header(stamp=genpy.Time.from_sec(stamp), frame_id=frame_id)
    return Image(
        header=header,
        height=height,
        width=width,
        encoding=encoding,
        is_bigendian=0,
        step=width * channels,
        data=np.ascontiguousarray(arr).tobytes(),
    )


# ----------------------------------------------------------------------------------
# Actuators
# ----------------------------------------------------------------------------------


def trajectory_limit_problems(traj: HeadTrajectory, limits: JointLimits = PEPPER_HEAD) -> list[str]:
    """The samples of ``traj`` outside ``limits`` (which :func:`trajectory_to_goal` clamps)."""
    yaw_col, pitch_col = traj.joint_names.index("HeadYaw"), traj.joint_names.index("HeadPitch")
    bad: list[str] = []
    for k, row in enumerate(traj.positions):
        angles = HeadAngles(yaw=float(row[yaw_col]), pitch=float(row[pitch_col]))
        if not within_limits(angles, limits):
            bad.append(
                f"sample {k}: yaw {angles.yaw:.4f}, pitch {angles.pitch:.4f} outside the "
                "head limits: clamped"
            )
    return bad


def trajectory_to_goal(traj: HeadTrajectory, limits: JointLimits = PEPPER_HEAD) -> Any:
    """A FollowJointTrajectoryGoal of ``traj``, joints in ``traj.joint_names`` order.

    Every position is passed through :func:`attention_bt.model.limits.clamp_head` once more
    (defence in depth: the head is never driven outside its limits, whatever made the
    trajectory). ``time_from_start`` is a genpy.Duration. The header stamp is the
    trajectory's ``start_time`` (the tick that planned it: a controller that gets the
    goal later skips the points already past, as ros_control's trajectory controller
    does, and the move is not shifted by the delivery time), or zero, "start now",
    when it has none.
    """
    yaw_col, pitch_col = traj.joint_names.index("HeadYaw"), traj.joint_names.index("HeadPitch")
    points = []
    for t, pos, vel, acc in zip(
        traj.times, traj.positions, traj.velocities, traj.accelerations, strict=True
    ):
        safe = clamp_head(HeadAngles(yaw=float(pos[yaw_col]), pitch=float(pos[pitch_col])), limits)
        positions = [0.0, 0.0]
        positions[yaw_col], positions[pitch_col] = safe.yaw, safe.pitch
        points.append(
            JointTrajectoryPoint(
                positions=positions,
                velocities=[float(v) for v in vel],
                accelerations=[float(a) for a in acc],
                time_from_start=genpy.Duration.from_sec(float(t)),
            )
        )
    trajectory = JointTrajectory(joint_names=list(traj.joint_names), points=points)
    if traj.start_time is not None and traj.start_time > 0.0:
        trajectory.header.stamp = genpy.Time.from_sec(traj.start_time)
    return FollowJointTrajectoryGoal(trajectory=trajectory)


def goal_positions(goal: Any) -> list[dict[str, float]]:
    """The positions of a FollowJointTrajectoryGoal by joint name (for checks and logs)."""
    names: Sequence[str] = goal.trajectory.joint_names
    return [dict(zip(names, p.positions, strict=True)) for p in goal.trajectory.points]


def twist_for_rotation(angle: float, semantics: str, angular_velocity: float) -> Any:
    """The Twist that turns the base by ``angle`` radians (CCW positive).

    ``moveto`` (``/pepper_dcm/cmd_moveto``, ALMotion moveTo): ``angular.z`` is the
    relative displacement itself, in radians. ``velocity`` (``/cmd_vel``): ``angular.z``
    is ``sign(angle) * angular_velocity`` rad/s (zero for a zero angle); the caller
    publishes it for ``|angle| / angular_velocity`` seconds, then a zero Twist.
    """
    if not math.isfinite(angle):
        raise ValueError(f"twist_for_rotation: angle {angle!r} is not finite")
    twist = Twist()
    if semantics == "moveto":
        twist.angular.z = float(angle)
    elif semantics == "velocity":
        if not (math.isfinite(angular_velocity) and angular_velocity > 0.0):
            raise ValueError(
                f"twist_for_rotation: angular_velocity {angular_velocity!r} must be > 0"
            )
        twist.angular.z = math.copysign(angular_velocity, angle) if angle != 0.0 else 0.0
    else:
        raise ValueError(f"twist_for_rotation: semantics '{semantics}' (moveto or velocity)")
    return twist


def rotation_duration(angle: float, angular_velocity: float) -> float:
    """Seconds a ``velocity`` Twist must be held to turn ``angle``: ``|angle| / w``."""
    return abs(angle) / angular_velocity
