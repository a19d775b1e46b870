"""Gaze geometry: pixels <-> head-relative angles <-> base-frame angles <-> world yaw.

One concept: where a direction is, expressed in the frame a caller needs. Pure math,
no middleware; ROS messages enter through one conversion (:meth:`Pose2D.from_wire`).

Conventions, held everywhere in the core:

- Angles are radians. ``wrap_angle`` maps into (-pi, pi].
- HeadYaw positive turns the head LEFT; HeadPitch positive looks DOWN (as the Pepper
  URDF and NAOqi define the joints).
- Pixel x grows to the right, y grows downward; (0, 0) is the top-left corner of the
  image, (W, H) the bottom-right one, the centre is (W/2, H/2).
- Hence a pixel LEFT of the image centre needs POSITIVE yaw, a pixel BELOW the centre
  needs POSITIVE pitch. (The original node had the yaw sign inverted: it turned left
  for a face on the right.)
- Head-relative angles (``dyaw``, ``dpitch``) are measured from the camera's optical
  axis; base-frame ("absolute") angles are those joint angles that would put the
  optical axis on the same direction: head-relative + joint angles at image time
  (D5.3 section 4.3).
- Base and world yaw are counter-clockwise positive seen from above (ROS REP 103); the
  world frame is the one of ``/robotLocalization/pose`` (x, y in metres). On the
  wire that topic carries theta in DEGREES; :class:`Pose2D` holds RADIANS.

The pixel <-> angle mapping is D5.3's linear model (equations 1 and 2, with the yaw
sign corrected)::

    dyaw   = -(x - W/2) / W * hfov + yaw_offset
    dpitch =  (y - H/2) / H * vfov + pitch_offset

with hfov the horizontal and vfov the vertical field of view: never swap them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TypeVar

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
_N = TypeVar("_N", float, FloatArray)  # a number or an array of them

_TWO_PI = 2.0 * math.pi


def _require_finite(where: str, **values: float) -> None:
    for name, value in values.items():
        if not math.isfinite(value):
            raise ValueError(f"{where}: {name} = {value!r} is not a finite number")


def wrap_angle(a: float) -> float:
    """The angle equal to ``a`` modulo 2*pi, in (-pi, pi]. Non-finite: ValueError."""
    _require_finite("wrap_angle", a=a)
    r = math.remainder(a, _TWO_PI)  # in [-pi, pi]
    if r <= -math.pi:
        r += _TWO_PI
    return r


def wrap_angle_array(a: npt.ArrayLike) -> FloatArray:
    """Element-wise :func:`wrap_angle` for arrays, into (-pi, pi] (NaN stays NaN)."""
    arr = np.asarray(a, dtype=np.float64)
    r = np.remainder(arr + math.pi, _TWO_PI) - math.pi  # in [-pi, pi)
    return np.where(r <= -math.pi, r + _TWO_PI, r)


@dataclass(frozen=True)
class CameraSpec:
    """A camera's image size and field of view (radians, horizontal and vertical)."""

    name: str
    width: int
    height: int
    hfov: float
    vfov: float

    # D5.3's linear model, each direction written once; works on floats and arrays.

    def yaw_of(self, x: _N) -> _N:
        """Yaw (rad, positive LEFT) from the optical axis of image column ``x``."""
        return -(x - self.width / 2.0) / self.width * self.hfov

    def pitch_of(self, y: _N) -> _N:
        """Pitch (rad, positive DOWN) from the optical axis of image row ``y``."""
        return (y - self.height / 2.0) / self.height * self.vfov

    def column_of(self, dyaw: _N) -> _N:
        """Image column seen at yaw ``dyaw`` from the optical axis: inverse of yaw_of."""
        return self.width / 2.0 - dyaw / self.hfov * self.width

    def row_of(self, dpitch: _N) -> _N:
        """Image row seen at pitch ``dpitch`` from the optical axis: inverse of pitch_of."""
        return self.height / 2.0 + dpitch / self.vfov * self.height

    def cell_directions(
        self, shape: tuple[int, int], yaw_offset: float = 0.0, pitch_offset: float = 0.0
    ) -> tuple[FloatArray, FloatArray]:
        """Head-relative yaw of each column and pitch of each row of the cells' centres
        of an ``(h, w)`` map of this camera's image (a saliency map, a mask)."""
        h, w = shape
        cols = (np.arange(w, dtype=np.float64) + 0.5) * (self.width / w)
        rows = (np.arange(h, dtype=np.float64) + 0.5) * (self.height / h)
        return self.yaw_of(cols) + yaw_offset, self.pitch_of(rows) + pitch_offset


@dataclass(frozen=True)
class HeadAngles:
    """A head pose or gaze direction: yaw (positive LEFT) and pitch (positive DOWN), rad.

    Used for joint angles and for base-frame ("absolute") gaze directions; a direction
    in the room's frame is a :class:`WorldAngles`. It does not
    refuse non-finite values, so that a reading can be carried to the check that
    rejects it (:func:`attention_bt.model.limits.clamp_head`).
    """

    yaw: float
    pitch: float

    @property
    def is_finite(self) -> bool:
        return math.isfinite(self.yaw) and math.isfinite(self.pitch)


@dataclass(frozen=True)
class WorldAngles:
    """A gaze direction in the room (odometry frame): yaw (rad, CCW from the world's x
    axis, positive LEFT) and pitch (rad, positive DOWN).

    A type of its own, not a :class:`HeadAngles`, so a world direction cannot be sent
    where a base-frame one is expected (or the reverse) without the base heading:
    :func:`to_world`, :func:`from_world` and :func:`rebase` are the only ways between
    the two frames.
    """

    yaw: float
    pitch: float

    @property
    def is_finite(self) -> bool:
        return math.isfinite(self.yaw) and math.isfinite(self.pitch)


@dataclass(frozen=True)
class Pose2D:
    """Robot base pose in the world: x, y in metres, theta in RADIANS, CCW positive.

    Refuses non-finite values (ValueError), so a pose that exists can be used.
    """

    x: float
    y: float
    theta: float

    def __post_init__(self) -> None:
        _require_finite("Pose2D", x=self.x, y=self.y, theta=self.theta)

    @classmethod
    def from_wire(cls, x: float, y: float, theta_degrees: float) -> Pose2D:
        """From ``/robotLocalization/pose`` (geometry_msgs/Pose2D, theta in DEGREES)."""
        _require_finite("Pose2D.from_wire", x=x, y=y, theta_degrees=theta_degrees)
        return cls(float(x), float(y), wrap_angle(math.radians(theta_degrees)))

    @property
    def theta_degrees(self) -> float:
        """Heading in degrees, as the wire carries it."""
        return math.degrees(self.theta)


# ----------------------------------------------------------------------------------
# Pixels <-> head-relative angles
# ----------------------------------------------------------------------------------


def pixel_to_head(
    x: float,
    y: float,
    camera: CameraSpec,
    yaw_offset: float = 0.0,
    pitch_offset: float = 0.0,
) -> tuple[float, float]:
    """Head-relative ``(dyaw, dpitch)`` that centres pixel (x, y) (D5.3 eq. 1 and 2).

    Left of centre gives positive dyaw, below centre positive dpitch. The offsets are
    the calibration constants (``xOffsetToHeadYaw``, ``yOffsetToHeadPitch``) added to
    every pixel-derived angle. Pixels outside the image are mapped by the same linear
    law (use :func:`in_image` to refuse them); non-finite input raises ValueError.
    """
    _require_finite("pixel_to_head", x=x, y=y, yaw_offset=yaw_offset, pitch_offset=pitch_offset)
    return camera.yaw_of(float(x)) + yaw_offset, camera.pitch_of(float(y)) + pitch_offset


def head_to_pixel(
    dyaw: float,
    dpitch: float,
    camera: CameraSpec,
    yaw_offset: float = 0.0,
    pitch_offset: float = 0.0,
) -> tuple[float, float]:
    """Pixel ``(x, y)`` seen at head-relative angles: the inverse of :func:`pixel_to_head`.

    The result may lie outside the image; check with :func:`in_image`.
    """
    _require_finite(
        "head_to_pixel", dyaw=dyaw, dpitch=dpitch, yaw_offset=yaw_offset, pitch_offset=pitch_offset
    )
    return camera.column_of(float(dyaw - yaw_offset)), camera.row_of(float(dpitch - pitch_offset))


def pixel_to_head_array(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    camera: CameraSpec,
    yaw_offset: float = 0.0,
    pitch_offset: float = 0.0,
) -> tuple[FloatArray, FloatArray]:
    """Vectorised :func:`pixel_to_head`: arrays of pixels to ``(dyaw, dpitch)`` arrays."""
    xs = np.asarray(x, dtype=np.float64)
    ys = np.asarray(y, dtype=np.float64)
    return camera.yaw_of(xs) + yaw_offset, camera.pitch_of(ys) + pitch_offset


def head_to_pixel_array(
    dyaw: npt.ArrayLike,
    dpitch: npt.ArrayLike,
    camera: CameraSpec,
    yaw_offset: float = 0.0,
    pitch_offset: float = 0.0,
) -> tuple[FloatArray, FloatArray]:
    """Vectorised :func:`head_to_pixel`: arrays of head-relative angles to pixel arrays.

    Non-finite entries give non-finite pixels, which :func:`in_image_array` rejects.
    """
    dy = np.asarray(dyaw, dtype=np.float64)
    dp = np.asarray(dpitch, dtype=np.float64)
    return camera.column_of(dy - yaw_offset), camera.row_of(dp - pitch_offset)


def base_to_pixel_array(
    yaw: npt.ArrayLike,
    pitch: npt.ArrayLike,
    head: HeadAngles,
    camera: CameraSpec,
    yaw_offset: float = 0.0,
    pitch_offset: float = 0.0,
) -> tuple[FloatArray, FloatArray]:
    """Where remembered base-frame directions fall in the image taken at joint angles ``head``.

    ``base_to_head`` (yaw difference wrapped) followed by :func:`head_to_pixel_array`:
    what habituation and inhibition of return need to project past winners.
    """
    dyaw = wrap_angle_array(np.asarray(yaw, dtype=np.float64) - head.yaw)
    dpitch = np.asarray(pitch, dtype=np.float64) - head.pitch
    return head_to_pixel_array(dyaw, dpitch, camera, yaw_offset, pitch_offset)


def in_image(x: float, y: float, camera: CameraSpec) -> bool:
    """True if (x, y) lies in the image: 0 <= x < W and 0 <= y < H (finite only).

    Half-open so that ``int(x), int(y)`` is then always a valid index.
    """
    return (
        math.isfinite(x)
        and math.isfinite(y)
        and 0.0 <= x < camera.width
        and 0.0 <= y < camera.height
    )


def in_image_array(x: npt.ArrayLike, y: npt.ArrayLike, camera: CameraSpec) -> npt.NDArray[np.bool_]:
    """Vectorised :func:`in_image` (NaN compares False, so it is outside)."""
    xs = np.asarray(x, dtype=np.float64)
    ys = np.asarray(y, dtype=np.float64)
    inside: npt.NDArray[np.bool_] = (
        (xs >= 0.0) & (xs < camera.width) & (ys >= 0.0) & (ys < camera.height)
    )
    return inside


# ----------------------------------------------------------------------------------
# Head-relative <-> base-frame angles, base <-> world yaw
# ----------------------------------------------------------------------------------


def head_to_base(dyaw: float, dpitch: float, head: HeadAngles) -> HeadAngles:
    """Base-frame direction of a head-relative one, given joint angles at image time.

    Adds the joint angles (D5.3 section 4.3); yaw is wrapped into (-pi, pi].
    """
    _require_finite("head_to_base", dyaw=dyaw, dpitch=dpitch, yaw=head.yaw, pitch=head.pitch)
    return HeadAngles(wrap_angle(head.yaw + dyaw), head.pitch + dpitch)


def base_to_head(abs: HeadAngles, head: HeadAngles) -> tuple[float, float]:
    """Head-relative ``(dyaw, dpitch)`` of base-frame direction ``abs`` seen at joints ``head``.

    The inverse of :func:`head_to_base`; dyaw is wrapped into (-pi, pi].
    """
    _require_finite(
        "base_to_head", abs_yaw=abs.yaw, abs_pitch=abs.pitch, yaw=head.yaw, pitch=head.pitch
    )
    return wrap_angle(abs.yaw - head.yaw), abs.pitch - head.pitch


Direction = TypeVar("Direction", HeadAngles, WorldAngles)
"""Directions compared or combined are of one frame: both base-frame, or both world."""

Heading = float | None
"""The base's world yaw (rad, odometry frame) at some moment; None: unknown (no pose
has arrived yet)."""


def known_heading(heading_then: Heading, heading_now: Heading) -> Heading:
    """The one rule for a capture whose heading is unknown: it is taken as made at the
    heading of now (no base turn since). Every direction whose capture heading is
    unknown goes into the world frame by this rule, so none is off by the heading (a
    look at motion turned away from the moving thing by the base's 60 deg once).

    Once a pose has arrived the heading of a capture is always known (the pose history
    holds the last pose while none arrives), so this matters for the captures made
    before the first pose only; with no pose at all both are None, and the world frame
    is the base frame."""
    return heading_now if heading_then is None else heading_then


def to_world(direction: HeadAngles, heading: Heading) -> WorldAngles:
    """A base-frame direction as a world (odometry-frame) direction, the base facing
    ``heading``; unknown heading (no pose yet): the base frame is taken as the world."""
    if heading is None:
        return WorldAngles(direction.yaw, direction.pitch)
    return WorldAngles(wrap_angle(direction.yaw + heading), direction.pitch)


def from_world(direction: WorldAngles, heading: Heading) -> HeadAngles:
    """A world (odometry-frame) direction in the base frame of a base facing
    ``heading``: the inverse of :func:`to_world`."""
    if heading is None:
        return HeadAngles(direction.yaw, direction.pitch)
    return HeadAngles(wrap_angle(direction.yaw - heading), direction.pitch)


def captured_in_world(
    direction: HeadAngles, heading_then: Heading, heading_now: Heading
) -> WorldAngles:
    """A base-frame direction captured when the base faced ``heading_then``, in the
    world frame, by the rule of :func:`known_heading` for an unknown capture heading."""
    return to_world(direction, known_heading(heading_then, heading_now))


def rebase(direction: HeadAngles, heading_then: Heading, heading_now: Heading) -> HeadAngles:
    """A base-frame direction found when the base faced ``heading_then`` (world yaw,
    rad), in the base frame of now (the base faces ``heading_now``).

    The world stays put while the base turns, so the direction turns the other way.
    An unknown capture heading follows :func:`known_heading` (no turn since); an
    unknown heading of now leaves the direction as it is (the base frame is the world).
    """
    if heading_now is None:
        return direction
    return from_world(captured_in_world(direction, heading_then, heading_now), heading_now)


def base_to_world_yaw(yaw: float, pose: Pose2D) -> float:
    """World yaw (CCW from world x) of a base-frame yaw, wrapped into (-pi, pi]."""
    return wrap_angle(yaw + pose.theta)


def world_to_base_yaw(yaw: float, pose: Pose2D) -> float:
    """Base-frame yaw (CCW from the robot's forward axis) of a world yaw, wrapped."""
    return wrap_angle(yaw - pose.theta)


def world_to_base_xy(x: float, y: float, pose: Pose2D) -> tuple[float, float]:
    """A world point (metres) in the base frame: x forward, y left, origin base centre."""
    _require_finite("world_to_base_xy", x=x, y=y)
    dx, dy = x - pose.x, y - pose.y
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    return c * dx + s * dy, -s * dx + c * dy


def base_to_world_xy(x: float, y: float, pose: Pose2D) -> tuple[float, float]:
    """A base-frame point (metres) in the world frame: the inverse of world_to_base_xy."""
    _require_finite("base_to_world_xy", x=x, y=y)
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    return pose.x + c * x - s * y, pose.y + s * x + c * y
