"""What the robot perceives, as the core carries it: faces, voices, frames, readings.

One concept: a stimulus with the time it was sensed and the head pose it was sensed
with. Pure data (no py_trees, no ROS); the ROS adapter fills these from messages
(:mod:`ros_adapter.conversions`) and the tree reads them from the blackboard.
Angles in radians, pixels as in :mod:`attention_bt.model.geometry`, stamps in seconds
of the injected clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from attention_bt.model.geometry import HeadAngles, Pose2D


@dataclass(frozen=True)
class Face:
    """A detected face: centre (x, y) in camera pixels, depth in metres (0 = unknown)."""

    index: int
    x: float
    y: float
    depth: float
    mutual_gaze: bool
    label: str


# Every stimulus carries its capture instant (``stamp``, clock seconds), the head's
# joint angles and the base's world heading at that instant (None: unknown), and when
# it arrived (``received``; None: at ``stamp``). See :mod:`attention_bt.model.capture`.


@dataclass(frozen=True)
class FaceFrame:
    """The faces of one detector message, and the pose when its image was taken."""

    faces: tuple[Face, ...]
    stamp: float  # seconds, clock time of the image (capture)
    head: HeadAngles | None = None  # joint angles at image time (None: unknown)
    heading: float | None = None  # base heading in the world at image time (rad)
    received: float | None = None  # when the message arrived
    head_speed: float | None = None  # rad/s the head turned at image time (None: unknown)
    dated: bool = True  # stamped by a measured latency (False: the configured guess)
    latency: float = 0.0  # s: the latency it was dated with (stamp = received - latency)


@dataclass(frozen=True)
class VoiceReading:
    """Direction of arrival of speech, head-relative yaw in radians (positive left)."""

    yaw: float
    stamp: float  # when it was heard (capture)
    head: HeadAngles | None = None  # joint angles when it was heard
    heading: float | None = None
    received: float | None = None


@dataclass(frozen=True)
class CameraFrame:
    """One camera image (H x W x 3 rgb8 or H x W mono8) and the pose at its time."""

    pixels: npt.NDArray[np.uint8]
    stamp: float  # capture time (the image header's stamp)
    seq: int
    head: HeadAngles | None = None
    heading: float | None = None
    received: float | None = None


@dataclass(frozen=True)
class Stamped:
    """A joint or pose reading with its arrival time."""

    value: HeadAngles | Pose2D
    stamp: float


@dataclass(frozen=True)
class SensorSnapshot:
    """The newest of each input, whatever its age (the tree judges staleness)."""

    faces: FaceFrame | None = None
    voice: VoiceReading | None = None
    joints: Stamped | None = None
    pose: Stamped | None = None
    image: CameraFrame | None = None
    head_velocity: HeadAngles | None = None  # rad/s over the newest joint states


def face_distance(face: Face, unknown_depth_m: float) -> tuple[float, bool]:
    """The face's depth in metres, and whether it was measured (0 means unknown)."""
    if math.isfinite(face.depth) and face.depth > 0.0:
        return face.depth, True
    return unknown_depth_m, False


def engaged_face(
    frame: FaceFrame | None, within_m: float, unknown_depth_m: float, mutual_gaze: bool
) -> tuple[Face, float] | None:
    """The nearest face within ``within_m`` (with mutual gaze, if asked), or None."""
    if frame is None:
        return None
    best: tuple[Face, float] | None = None
    for face in frame.faces:
        if mutual_gaze and not face.mutual_gaze:
            continue
        distance, _ = face_distance(face, unknown_depth_m)
        if distance <= within_m and (best is None or distance < best[1]):
            best = (face, distance)
    return best
