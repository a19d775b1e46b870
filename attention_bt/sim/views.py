"""What the simulated sensors see: people and objects seen from the camera through
Pepper's head kinematics (a face's pixel, size, visibility, mutual gaze), and the sound
localiser's noisy direction of the speaker. Pure: every function takes the time, the
head angles and the base pose it needs. Pixels are the world camera's: ``camera`` (the
true one), or ``lens`` when given (its true fields of view and distortion,
:mod:`attention_bt.sim.lens`). Angles in radians, yaw positive LEFT, pitch
positive DOWN (:mod:`attention_bt.model.geometry`)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from attention_bt.model.geometry import (
    CameraSpec,
    HeadAngles,
    Pose2D,
    head_to_pixel_array,
    in_image_array,
    wrap_angle,
)
from attention_bt.model.kinematics import PEPPER_TOP_CAMERA, HeadKinematics, camera_transform
from attention_bt.sim.lens import Lens
from attention_bt.sim.scenario import MovingObject, Person

FACE_SIZE_M = 0.16
"""Width and height of a face (metres): gives the pixel size of a detection."""

MAX_FACE_DISTANCE_M = 6.0
"""Faces farther than this from the camera are not detected."""

MUTUAL_GAZE_CONE = math.radians(10.0)
"""Mutual gaze needs the face within this angle of the optical axis..."""

MUTUAL_GAZE_DISTANCE_M = 3.0
"""...and within this distance of the camera (and the person looking at the robot)."""


# ----------------------------------------------------------------------------------
# What the sensors see
# ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class PersonView:
    """Where one present person is, seen from the camera and the head, at one instant.

    ``dyaw``/``dpitch``: direction of the face from the camera relative to its optical
    axis (rad; left and down positive). ``distance``: camera to face (m).
    ``base_bearing``: bearing of the person from the head pivot in the base frame (rad).
    ``x_px``/``y_px``/``width_px``/``height_px``: the face in the image (may lie
    outside). ``visible``: in front of the camera, inside the image and within
    :data:`MAX_FACE_DISTANCE_M`. ``mutual_gaze``: visible, looking at the robot, within
    :data:`MUTUAL_GAZE_CONE` of the centre and :data:`MUTUAL_GAZE_DISTANCE_M`.
    """

    person: Person
    x: float
    y: float
    dyaw: float
    dpitch: float
    distance: float
    base_bearing: float
    x_px: float
    y_px: float
    width_px: float
    height_px: float
    visible: bool
    looking: bool
    speaking: bool
    mutual_gaze: bool


def camera_relative(
    points: npt.ArrayLike,
    head: HeadAngles,
    pose: Pose2D,
    *,
    kinematics: HeadKinematics = PEPPER_TOP_CAMERA,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """``(dyaw, dpitch, distance)`` of world points (N, 3) from the camera.

    Angles are the azimuth (left positive) and the depression (down positive) of each
    point in the camera frame, relative to the optical axis; a point behind the camera
    has ``|dyaw| > pi/2``.
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    t = camera_transform(head, pose, kinematics=kinematics)
    rel = (pts - t[:3, 3]) @ t[:3, :3]  # rows: R^T (p - o)
    xc, yc, zc = rel[:, 0], rel[:, 1], rel[:, 2]
    dyaw = np.arctan2(yc, xc)
    dpitch = np.arctan2(-zc, np.hypot(xc, yc))
    distance = np.sqrt(np.sum(rel * rel, axis=1))
    return dyaw, dpitch, distance


def _pivot_xy(pose: Pose2D, kin: HeadKinematics) -> tuple[float, float]:
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    return pose.x + c * kin.pivot_forward, pose.y + s * kin.pivot_forward


def observe(
    people: Sequence[Person],
    t: float,
    head: HeadAngles,
    pose: Pose2D,
    camera: CameraSpec,
    *,
    kinematics: HeadKinematics = PEPPER_TOP_CAMERA,
    lens: Lens | None = None,
) -> list[PersonView]:
    """Every person present at scenario time ``t``, seen with the head and base as given
    (through ``lens`` when given: then ``camera`` is ignored for its ``spec``)."""
    present = [p for p in people if p.present(t)]
    if not present:
        return []
    if lens is not None:
        camera = lens.spec
    xy = [p.position(t) for p in present]
    pts = np.array([(x, y, p.face_height) for p, (x, y) in zip(present, xy, strict=True)])
    dyaw, dpitch, dist = camera_relative(pts, head, pose, kinematics=kinematics)
    halves = np.arctan2(FACE_SIZE_M / 2.0, np.maximum(dist, 1e-3))
    if lens is not None and lens.distorts:
        xs, ys, widths, heights = lens.box(dyaw, dpitch, halves, halves)
    else:
        xs, ys = head_to_pixel_array(dyaw, dpitch, camera)
        widths = 2.0 * halves / camera.hfov * camera.width
        heights = 2.0 * halves / camera.vfov * camera.height
    inside = in_image_array(xs, ys, camera)
    px, py = _pivot_xy(pose, kinematics)
    views: list[PersonView] = []
    for i, person in enumerate(present):
        d = float(dist[i])
        width = float(widths[i])
        height = float(heights[i])
        front = abs(float(dyaw[i])) < math.pi / 2.0
        visible = bool(inside[i]) and front and d <= MAX_FACE_DISTANCE_M
        looking = person.looking_at_robot(t)
        off_axis = math.hypot(float(dyaw[i]), float(dpitch[i]))
        mutual = (
            visible and looking and off_axis <= MUTUAL_GAZE_CONE and d <= MUTUAL_GAZE_DISTANCE_M
        )
        x, y = xy[i]
        bearing = wrap_angle(math.atan2(y - py, x - px) - pose.theta)
        views.append(
            PersonView(
                person=person,
                x=x,
                y=y,
                dyaw=float(dyaw[i]),
                dpitch=float(dpitch[i]),
                distance=d,
                base_bearing=bearing,
                x_px=float(xs[i]),
                y_px=float(ys[i]),
                width_px=width,
                height_px=height,
                visible=visible,
                looking=looking,
                speaking=person.speaking(t),
                mutual_gaze=mutual,
            )
        )
    return views


@dataclass(frozen=True)
class ObjectView:
    """Where one present object is, seen from the camera, at one instant.

    ``yaw``/``pitch``: its world direction (rad). ``dyaw``/``dpitch``: from the optical
    axis (rad; left and down positive), the camera's world direction being the base
    heading plus the head yaw and the head pitch (far away, as the panorama: the
    camera's offset from the head's pivot does not matter). ``x_px``/``y_px``: its
    centre in the image (may lie outside); ``rx_px``/``ry_px``: its radius in image
    columns and rows. ``visible``: its centre in the image, in front. ``moving``:
    :meth:`MovingObject.moving`.
    """

    object: MovingObject
    yaw: float
    pitch: float
    dyaw: float
    dpitch: float
    x_px: float
    y_px: float
    rx_px: float
    ry_px: float
    visible: bool
    moving: bool


def observe_objects(
    objects: Sequence[MovingObject],
    t: float,
    head: HeadAngles,
    pose: Pose2D,
    camera: CameraSpec,
    lens: Lens | None = None,
) -> list[ObjectView]:
    """Every object present at scenario time ``t``, seen with the head and base as given
    (through ``lens`` when given: then ``camera`` is ignored for its ``spec``)."""
    if lens is not None:
        camera = lens.spec
    views: list[ObjectView] = []
    aim = wrap_angle(pose.theta + head.yaw)
    for obj in objects:
        if not obj.present(t):
            continue
        d = obj.direction(t)
        dyaw = wrap_angle(d.yaw - aim)
        dpitch = d.pitch - head.pitch
        rx = obj.radius / camera.hfov * camera.width
        ry = obj.radius / camera.vfov * camera.height
        if lens is not None and lens.distorts:
            bx, by, bw, bh = lens.box(dyaw, dpitch, obj.radius, obj.radius)
            x, y, rx, ry = float(bx), float(by), float(bw) / 2.0, float(bh) / 2.0
        else:
            x, y = float(camera.column_of(dyaw)), float(camera.row_of(dpitch))
        front = abs(dyaw) < math.pi / 2.0
        visible = front and 0.0 <= x < camera.width and 0.0 <= y < camera.height
        views.append(
            ObjectView(
                object=obj,
                yaw=d.yaw,
                pitch=d.pitch,
                dyaw=dyaw,
                dpitch=dpitch,
                x_px=x,
                y_px=y,
                rx_px=rx,
                ry_px=ry,
                visible=visible,
                moving=obj.moving(t),
            )
        )
    return views


def visible_faces(views: Sequence[PersonView]) -> list[PersonView]:
    """The views a face detector reports: visible ones, nearest first."""
    return sorted((v for v in views if v.visible), key=lambda v: v.distance)


def speaker(views: Sequence[PersonView]) -> PersonView | None:
    """The person the microphones hear: the nearest one speaking, or None in silence."""
    talking = [v for v in views if v.speaking]
    return min(talking, key=lambda v: v.distance) if talking else None


def sound_direction_deg(
    views: Sequence[PersonView],
    head: HeadAngles,
    rng: np.random.Generator | None = None,
    noise_deg: float = 0.0,
) -> float | None:
    """Direction of the current speaker relative to the HEAD (degrees, left positive).

    Base-frame bearing from the head pivot minus the head yaw, plus Gaussian noise of
    standard deviation ``noise_deg`` drawn from ``rng``, wrapped into (-180, 180].
    None when nobody speaks.
    """
    who = speaker(views)
    if who is None:
        return None
    direction = math.degrees(wrap_angle(who.base_bearing - head.yaw))
    if rng is not None and noise_deg > 0.0:
        direction += float(rng.normal(0.0, noise_deg))
    return math.degrees(wrap_angle(math.radians(direction)))
