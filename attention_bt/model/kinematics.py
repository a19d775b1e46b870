"""Head kinematics for location mode: aim the camera's optical axis at a world point.

One concept: which head angles (and, if the head cannot, which base rotation) make
the top camera look straight at a given point (D5.3 sections 3.7 and 4.4).

Conventions: angles in radians; HeadYaw positive turns LEFT, HeadPitch positive looks
DOWN; base rotation counter-clockwise positive (REP 103); world x, y as in
:class:`~attention_bt.model.geometry.Pose2D`, z up from the floor, metres.

Pepper geometry (pepper_description URDF, ``figures.md``): the head pivot (HeadYaw and
HeadPitch axes) is 0.9899 m above the floor and 0.038 m behind the base centre; the top
camera sits 0.0860 m forward and 0.1628 m up from the pitch pivot and rotates with
pitch; its optical axis is the head's x axis. Yaw turns about the vertical axis at the
pivot, pitch about the head's y axis after yaw.

Inverse kinematics, closed form. The camera lies in the head's x-z plane, so the yaw
that puts the axis through the point is the bearing of the point from the pivot. In
that vertical plane let ``d`` be the horizontal distance and ``h`` the height of the
point relative to the pivot, ``(a, c)`` the camera offset (forward, up). The optical
axis passes through the point when ``d*sin(p) + h*cos(p) = c``, hence::

    p = asin(c / R) - atan2(h, d),    R = hypot(d, h)

and the point then lies ``sqrt(R**2 - c**2) - a`` metres in front of the camera, which
is positive only if ``R > hypot(a, c)``: points inside the sphere the camera sweeps
about the pivot cannot be looked at (ValueError). :func:`camera_ray` is the forward
kinematics, written independently with homogeneous transforms, to check the inverse.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from attention_bt.model.geometry import FloatArray, HeadAngles, Pose2D, world_to_base_xy, wrap_angle
from attention_bt.model.limits import PEPPER_HEAD, JointLimits


@dataclass(frozen=True)
class HeadKinematics:
    """Where the head pivot and the camera are (metres). Defaults: Pepper's top camera.

    ``pivot_forward`` is the pivot's x in the base frame (negative: behind the base
    centre); ``camera_forward`` and ``camera_up`` are the camera's offset from the pitch
    pivot in the head frame (they rotate with pitch).
    """

    pivot_height: float = 0.9899
    pivot_forward: float = -0.038
    camera_forward: float = 0.0860
    camera_up: float = 0.1628

    @property
    def camera_radius(self) -> float:
        """Distance from the pivot to the camera: nearer points cannot be looked at."""
        return math.hypot(self.camera_forward, self.camera_up)


PEPPER_TOP_CAMERA = HeadKinematics()


@dataclass(frozen=True)
class AimSolution:
    """Head angles that aim the camera at a point, and whether the head alone can.

    ``yaw``, ``pitch``: head joint angles to command (radians), always within the joint
    limits. ``reachable``: True when these angles put the optical axis through the
    point with the base where it is. ``base_rotation`` (radians, CCW positive) is 0.0
    unless yaw is out of reach; then it is the base rotation that faces the point, and
    ``yaw``/``pitch`` are the angles to use AFTER that rotation. Pitch out of range is
    clamped; no base rotation fixes it. ``reason`` says why, for a person.
    """

    yaw: float
    pitch: float
    reachable: bool
    base_rotation: float
    reason: str


def _pitch_to(d: float, h: float, kin: HeadKinematics) -> float:
    """Pitch that puts the optical axis through a point at (d, h) from the pivot."""
    return math.asin(kin.camera_up / math.hypot(d, h)) - math.atan2(h, d)


def _deg(angle: float) -> str:
    """Degrees to one decimal, never "-0.0"."""
    return f"{round(math.degrees(angle), 1) + 0.0:.1f}"


def _direction_word(bearing: float) -> str:
    deg = math.degrees(bearing)
    side = "left" if deg > 0 else "right"
    a = abs(deg)
    if a <= 22.5:
        return "ahead"
    if a <= 67.5:
        return f"ahead-{side}"
    if a <= 112.5:
        return side
    if a <= 157.5:
        return f"behind-{side}"
    return "behind"


def aim_at_point(
    x: float,
    y: float,
    z: float,
    pose: Pose2D,
    limits: JointLimits = PEPPER_HEAD,
    *,
    kinematics: HeadKinematics = PEPPER_TOP_CAMERA,
) -> AimSolution:
    """Head angles (and base rotation if needed) that aim the camera at world point (x, y, z).

    Raises ValueError for a non-finite point or one within ``kinematics.camera_radius``
    of the head pivot (0.184 m for Pepper), where no pose looks at it.
    """
    for name, value in (("x", x), ("y", y), ("z", z)):
        if not math.isfinite(value):
            raise ValueError(f"aim_at_point: {name} = {value!r} is not a finite number")
    kin = kinematics
    bx, by = world_to_base_xy(x, y, pose)
    px, py = bx - kin.pivot_forward, by  # relative to the pivot, base axes
    h = z - kin.pivot_height
    d = math.hypot(px, py)
    r = math.hypot(d, h)
    if r <= kin.camera_radius + 1e-9:
        raise ValueError(
            f"aim_at_point: point ({x:.3f}, {y:.3f}, {z:.3f}) is {r:.3f} m from the head "
            f"pivot, inside the camera's {kin.camera_radius:.3f} m offset radius: "
            "no head pose looks at it"
        )

    distance = math.hypot(bx, by)
    bearing = math.atan2(by, bx)
    where = f"point {distance:.1f} m {_direction_word(bearing)} at {z:.2f} m height"

    yaw = math.atan2(py, px)
    base_rotation = 0.0
    notes: list[str] = []
    if not limits.yaw_min <= yaw <= limits.yaw_max:
        # Face the point from the base centre: the pivot lies on the base's x axis, so
        # afterwards the point is straight ahead of the pivot too (yaw exactly 0).
        bound = limits.yaw_max if yaw > 0 else limits.yaw_min
        base_rotation = bearing
        notes.append(
            f"needs yaw {_deg(yaw)}° beyond {_deg(bound)}°, turn base {_deg(base_rotation)}° first"
        )
        yaw = min(max(0.0, limits.yaw_min), limits.yaw_max)
        d = distance - kin.pivot_forward

    pitch = _pitch_to(d, h, kin)
    pitch_ok = limits.pitch_min <= pitch <= limits.pitch_max
    if not pitch_ok:
        bound = limits.pitch_max if pitch > limits.pitch_max else limits.pitch_min
        look = "down" if pitch > 0 else "up"
        notes.append(
            f"needs pitch {_deg(pitch)}° ({look}) beyond "
            f"{_deg(bound)}°, clamped; no base rotation fixes pitch"
        )
        pitch = bound

    reachable = base_rotation == 0.0 and pitch_ok
    if reachable:
        reason = f"{where}: yaw {_deg(yaw)}°, pitch {_deg(pitch)}°"
    else:
        reason = f"{where}: " + "; ".join(notes)
    return AimSolution(
        yaw=yaw, pitch=pitch, reachable=reachable, base_rotation=base_rotation, reason=reason
    )


# ----------------------------------------------------------------------------------
# Forward kinematics
# ----------------------------------------------------------------------------------


def _translation(x: float, y: float, z: float) -> FloatArray:
    t = np.eye(4)
    t[:3, 3] = (x, y, z)
    return t


def _rot_z(a: float) -> FloatArray:
    c, s = math.cos(a), math.sin(a)
    t = np.eye(4)
    t[:2, :2] = ((c, -s), (s, c))
    return t


def _rot_y(a: float) -> FloatArray:
    c, s = math.cos(a), math.sin(a)
    t = np.eye(4)
    t[0, 0], t[0, 2], t[2, 0], t[2, 2] = c, s, -s, c
    return t


def camera_transform(
    head: HeadAngles, pose: Pose2D, *, kinematics: HeadKinematics = PEPPER_TOP_CAMERA
) -> FloatArray:
    """4x4 world-from-camera transform; the camera's x column is its optical axis."""
    kin = kinematics
    t: FloatArray = (
        _translation(pose.x, pose.y, 0.0)
        @ _rot_z(pose.theta)
        @ _translation(kin.pivot_forward, 0.0, kin.pivot_height)
        @ _rot_z(head.yaw)  # HeadYaw: about z, positive turns left
        @ _rot_y(head.pitch)  # HeadPitch: about y (left), positive tips x down
        @ _translation(kin.camera_forward, 0.0, kin.camera_up)
    )
    return t


def camera_ray(
    head: HeadAngles, pose: Pose2D, *, kinematics: HeadKinematics = PEPPER_TOP_CAMERA
) -> tuple[FloatArray, FloatArray]:
    """World origin (metres) and unit direction of the camera's optical axis."""
    t = camera_transform(head, pose, kinematics=kinematics)
    origin = t[:3, 3].copy()
    direction = t[:3, 0] / np.linalg.norm(t[:3, 0])
    return origin, direction


def aim_error(
    head: HeadAngles,
    pose: Pose2D,
    point: npt.ArrayLike,
    *,
    kinematics: HeadKinematics = PEPPER_TOP_CAMERA,
) -> float:
    """Angle (radians) between the optical axis and the direction from camera to ``point``.

    0 when the camera looks straight at the point; pi when the point is right behind it.
    """
    target = np.asarray(point, dtype=np.float64).reshape(3)
    origin, direction = camera_ray(head, pose, kinematics=kinematics)
    to_point = target - origin
    if not np.all(np.isfinite(to_point)) or float(np.linalg.norm(to_point)) == 0.0:
        raise ValueError(f"aim_error: point {target.tolist()} gives no direction from the camera")
    cross = float(np.linalg.norm(np.cross(direction, to_point)))
    dot = float(np.dot(direction, to_point))
    return math.atan2(cross, dot)


def aim_at_seen(
    head: HeadAngles,
    dyaw: float,
    dpitch: float,
    distance: float,
    *,
    kinematics: HeadKinematics = PEPPER_TOP_CAMERA,
) -> HeadAngles:
    """Head angles (base frame) that centre a point the camera saw ``distance`` metres
    away at ``(dyaw, dpitch)`` from its optical axis, the head at ``head`` then.

    Adding the angles to the head's (:func:`attention_bt.model.geometry.head_to_base`)
    treats the camera as if it sat on the pivot; it sits 0.18 m from it, so a face 1 m
    away and 20° aside ends up 1.7° off. Here the point is placed in the base frame
    through the head's kinematics and the aim through it solved as location mode
    does; the result is exact for a point at that distance. Beyond the joints' reach
    the angles are clamped (no base turn: the caller looks as far as it can).
    """
    kin = kinematics
    # the seen point in the head's frame (the camera's axes are the head's): the camera
    # offset plus the ray; then through HeadPitch (about y) and HeadYaw (about z), by
    # hand: this runs for every face every tick (camera_transform does the same with
    # 4x4 matrices, 30 times slower)
    cp = math.cos(dpitch)
    vx = kin.camera_forward + distance * cp * math.cos(dyaw)
    vy = distance * cp * math.sin(dyaw)
    vz = kin.camera_up - distance * math.sin(dpitch)
    ct, st = math.cos(head.pitch), math.sin(head.pitch)
    rx, rz = vx * ct + vz * st, -vx * st + vz * ct
    cy, sy = math.cos(head.yaw), math.sin(head.yaw)
    x = kin.pivot_forward + rx * cy - vy * sy
    y = rx * sy + vy * cy
    z = kin.pivot_height + rz
    px, py = x - kin.pivot_forward, y
    d = math.hypot(px, py)
    h = z - kin.pivot_height
    r = math.hypot(d, h)
    if r <= kin.camera_radius + 1e-6:  # closer than the camera to its pivot
        return HeadAngles(wrap_angle(head.yaw + dyaw), head.pitch + dpitch)
    return HeadAngles(math.atan2(py, px), _pitch_to(d, h, kin))
