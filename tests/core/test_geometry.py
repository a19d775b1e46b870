"""Gaze geometry: pixel <-> angle signs, field of view, frames, wrapping."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from attention_bt.model.config import CAMERA_NAMES, AttentionConfig
from attention_bt.model.geometry import (
    CameraSpec,
    HeadAngles,
    Pose2D,
    base_to_head,
    base_to_pixel_array,
    base_to_world_xy,
    base_to_world_yaw,
    head_to_base,
    head_to_pixel,
    head_to_pixel_array,
    in_image,
    in_image_array,
    pixel_to_head,
    pixel_to_head_array,
    world_to_base_xy,
    world_to_base_yaw,
    wrap_angle,
    wrap_angle_array,
)

CONFIG = AttentionConfig()
CAMERAS = [CONFIG.camera_spec(name) for name in CAMERA_NAMES]
FRONT = CONFIG.camera_spec("FrontCamera")

angles = st.floats(-20.0, 20.0, allow_nan=False)
offsets = st.floats(-0.2, 0.2, allow_nan=False)


# --- wrapping ------------------------------------------------------------------------


@given(angles)
def test_wrap_angle_lands_in_half_open_interval_and_keeps_the_direction(a: float) -> None:
    w = wrap_angle(a)
    assert -math.pi < w <= math.pi
    assert math.cos(w) == pytest.approx(math.cos(a), abs=1e-9)
    assert math.sin(w) == pytest.approx(math.sin(a), abs=1e-9)


def test_wrap_angle_sends_both_ends_to_plus_pi() -> None:
    assert wrap_angle(math.pi) == math.pi
    assert wrap_angle(-math.pi) == math.pi
    assert wrap_angle(3 * math.pi) == pytest.approx(math.pi)
    assert wrap_angle(0.25) == 0.25


def test_wrap_angle_refuses_non_finite() -> None:
    for bad in (math.nan, math.inf, -math.inf):
        with pytest.raises(ValueError):
            wrap_angle(bad)


@given(st.lists(angles, min_size=1, max_size=20))
def test_wrap_angle_array_agrees_with_scalar(values: list[float]) -> None:
    expected = [wrap_angle(v) for v in values]
    np.testing.assert_allclose(wrap_angle_array(values), expected, atol=1e-9)


# --- pixels <-> angles ---------------------------------------------------------------


@pytest.mark.parametrize("camera", CAMERAS, ids=CAMERA_NAMES)
@settings(max_examples=200, deadline=None)
@given(
    x=st.floats(0.0, 640.0, allow_nan=False),
    y=st.floats(0.0, 480.0, allow_nan=False),
    yaw_offset=offsets,
    pitch_offset=offsets,
)
def test_pixel_to_angle_to_pixel_round_trip(
    camera: CameraSpec, x: float, y: float, yaw_offset: float, pitch_offset: float
) -> None:
    dyaw, dpitch = pixel_to_head(x, y, camera, yaw_offset, pitch_offset)
    back = head_to_pixel(dyaw, dpitch, camera, yaw_offset, pitch_offset)
    assert back == pytest.approx((x, y), abs=1e-9)


def test_centre_pixel_needs_no_head_motion() -> None:
    assert pixel_to_head(320.0, 240.0, FRONT) == (0.0, 0.0)
    assert pixel_to_head(320.0, 240.0, FRONT, 0.05, -0.02) == (0.05, -0.02)


def test_pixel_left_of_centre_turns_left_and_right_of_centre_turns_right() -> None:
    left_yaw, _ = pixel_to_head(100.0, 240.0, FRONT)
    right_yaw, _ = pixel_to_head(500.0, 240.0, FRONT)
    assert left_yaw > 0.0
    assert right_yaw < 0.0  # the original node turned LEFT (+0.278 rad) here
    assert right_yaw == pytest.approx(-(500 - 320) / 640 * FRONT.hfov)


def test_pixel_below_centre_looks_down_and_above_looks_up() -> None:
    _, below = pixel_to_head(320.0, 400.0, FRONT)
    _, above = pixel_to_head(320.0, 50.0, FRONT)
    assert below > 0.0
    assert above < 0.0


@pytest.mark.parametrize("camera", CAMERAS, ids=CAMERA_NAMES)
def test_corner_pixels_give_half_fields_of_view_not_swapped(camera: CameraSpec) -> None:
    top_left = pixel_to_head(0.0, 0.0, camera)
    bottom_right = pixel_to_head(camera.width, camera.height, camera)
    assert top_left == pytest.approx((camera.hfov / 2, -camera.vfov / 2))
    assert bottom_right == pytest.approx((-camera.hfov / 2, camera.vfov / 2))
    assert camera.hfov != camera.vfov  # else this test could not tell them apart


def test_pixel_to_head_refuses_non_finite_pixels() -> None:
    with pytest.raises(ValueError):
        pixel_to_head(math.nan, 10.0, FRONT)
    with pytest.raises(ValueError):
        head_to_pixel(0.0, math.inf, FRONT)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)), min_size=1, max_size=30))
def test_array_projection_agrees_with_scalar(pairs: list[tuple[float, float]]) -> None:
    dyaw = np.array([p[0] for p in pairs])
    dpitch = np.array([p[1] for p in pairs])
    xs, ys = head_to_pixel_array(dyaw, dpitch, FRONT, 0.01, -0.03)
    for i, (a, b) in enumerate(pairs):
        assert (xs[i], ys[i]) == pytest.approx(head_to_pixel(a, b, FRONT, 0.01, -0.03))
    back_yaw, back_pitch = pixel_to_head_array(xs, ys, FRONT, 0.01, -0.03)
    np.testing.assert_allclose(back_yaw, dyaw, atol=1e-12)
    np.testing.assert_allclose(back_pitch, dpitch, atol=1e-12)


def test_in_image_is_half_open_and_rejects_nan() -> None:
    assert in_image(0.0, 0.0, FRONT)
    assert in_image(639.9, 479.9, FRONT)
    assert not in_image(640.0, 100.0, FRONT)
    assert not in_image(100.0, 480.0, FRONT)
    assert not in_image(-0.1, 100.0, FRONT)
    assert not in_image(math.nan, 100.0, FRONT)
    inside = in_image_array([0.0, 640.0, np.nan, 300.0], [0.0, 10.0, 10.0, -1.0], FRONT)
    assert inside.tolist() == [True, False, False, False]


# --- pixels <-> angles against a pinhole camera: physical examples ---------------------
#
# The expectations come from a pinhole camera written here, not from the library. A
# point at (X forward, Y left, Z up) metres from the camera (REP 103) images at
#
#     u = W/2 - fx * Y / X,   v = H/2 - fy * Z / X,   fx = (W/2) / tan(hfov/2), fy likewise
#
# (pixel x right, y down), and the head angles that point the camera at it are
# yaw = atan2(Y, X) (LEFT positive), then pitch = atan2(-Z, hypot(X, Y)) (DOWN
# positive): HeadYaw first, HeadPitch on it, as Pepper's joints chain. The camera's
# offset from the head's pivot is left out: this pins the pixel <-> angle law, not the
# parallax. D5.3's law is linear in pixels, a pinhole is linear in tan(angle): their
# difference, computed below from the field of view alone, is the bound.

SEEN_FROM = 2.0  # m: a face two metres ahead of the camera


def pinhole(camera: CameraSpec, x: float, y: float, z: float) -> tuple[float, float]:
    """The pixel (u, v) at which a pinhole with ``camera``'s size and field of view
    images the point (x forward, y left, z up), metres from the camera."""
    fx = (camera.width / 2.0) / math.tan(camera.hfov / 2.0)
    fy = (camera.height / 2.0) / math.tan(camera.vfov / 2.0)
    return camera.width / 2.0 - fx * y / x, camera.height / 2.0 - fy * z / x


def pointing_at(x: float, y: float, z: float) -> tuple[float, float]:
    """(yaw, pitch) that turn the camera's optical axis onto the point: the truth."""
    return math.atan2(y, x), math.atan2(-z, math.hypot(x, y))


def axis_error(fov: float) -> float:
    """The most a law linear in pixels can be off along an axis through the centre.

    A pinhole images angle a at a distance from the centre proportional to tan(a); a
    linear law that is right at the edge (a = fov/2) reads it back as
    (fov/2) * tan(a) / tan(fov/2): exact at the centre and at the edge, short between.
    """
    a = np.linspace(0.0, fov / 2.0, 200_001)
    return float(np.max(np.abs((fov / 2.0) * np.tan(a) / math.tan(fov / 2.0) - a)))


def corner_foreshortening(camera: CameraSpec) -> float:
    """How much shallower than the vertical half field of view the pitch of the image's
    corner is: off the vertical axis, a row of the image is not a line of constant
    pitch. The corner is at (1, tan(hfov/2), tan(vfov/2)) from the camera, so its pitch
    is atan(tan(vfov/2) * cos(hfov/2)); it is the worst row/pitch mismatch in view."""
    return camera.vfov / 2.0 - math.atan(math.tan(camera.vfov / 2.0) * math.cos(camera.hfov / 2.0))


def test_the_bounds_are_those_of_the_original_nodes_front_camera() -> None:
    # 640x480, 55.2 x 44.3 degrees (figures.md); the bounds in numbers, for the record
    assert (FRONT.width, FRONT.height) == (640, 480)
    assert (math.degrees(FRONT.hfov), math.degrees(FRONT.vfov)) == pytest.approx((55.2, 44.3))
    assert math.degrees(axis_error(FRONT.hfov)) == pytest.approx(0.862, abs=1e-3)
    assert math.degrees(axis_error(FRONT.vfov)) == pytest.approx(0.438, abs=1e-3)
    assert math.degrees(corner_foreshortening(FRONT)) == pytest.approx(2.31, abs=0.01)


@pytest.mark.parametrize("camera", CAMERAS, ids=CAMERA_NAMES)
def test_a_face_straight_ahead_at_camera_height_is_centred_without_moving(
    camera: CameraSpec,
) -> None:
    x, y = pinhole(camera, SEEN_FROM, 0.0, 0.0)
    assert (x, y) == (camera.width / 2.0, camera.height / 2.0)
    dyaw, dpitch = pixel_to_head(x, y, camera)
    true_yaw, true_pitch = pointing_at(SEEN_FROM, 0.0, 0.0)
    assert abs(dyaw - true_yaw) <= 1e-9
    assert abs(dpitch - true_pitch) <= 1e-9


@pytest.mark.parametrize("camera", CAMERAS, ids=CAMERA_NAMES)
@pytest.mark.parametrize("side", [0.5, -0.5], ids=["0.5 m left", "0.5 m right"])
def test_a_face_half_a_metre_to_the_side_at_two_metres(camera: CameraSpec, side: float) -> None:
    x, y = pinhole(camera, SEEN_FROM, side, 0.0)  # at camera height
    dyaw, dpitch = pixel_to_head(x, y, camera)
    true_yaw, true_pitch = pointing_at(SEEN_FROM, side, 0.0)  # 14.0 degrees
    assert math.copysign(1.0, dyaw) == math.copysign(1.0, side)  # left: positive yaw
    assert abs(dyaw - true_yaw) <= axis_error(camera.hfov)
    assert abs(dpitch - true_pitch) <= 1e-9  # at camera height: no pitch at all


@pytest.mark.parametrize("camera", CAMERAS, ids=CAMERA_NAMES)
@pytest.mark.parametrize("drop", [0.4, -0.4], ids=["0.4 m below", "0.4 m above"])
def test_a_face_below_camera_height_looks_down(camera: CameraSpec, drop: float) -> None:
    x, y = pinhole(camera, SEEN_FROM, 0.0, -drop)  # straight ahead, someone seated
    dyaw, dpitch = pixel_to_head(x, y, camera)
    true_yaw, true_pitch = pointing_at(SEEN_FROM, 0.0, -drop)
    assert math.copysign(1.0, dpitch) == math.copysign(1.0, drop)  # below: positive pitch
    assert abs(dpitch - true_pitch) <= axis_error(camera.vfov)
    assert abs(dyaw - true_yaw) <= 1e-9


@pytest.mark.parametrize("camera", CAMERAS, ids=CAMERA_NAMES)
def test_at_the_edges_of_the_view_the_angle_is_half_the_field_of_view(camera: CameraSpec) -> None:
    # a face at the very left edge, at camera height, and one at the bottom edge, ahead
    left = (SEEN_FROM, SEEN_FROM * math.tan(camera.hfov / 2.0), 0.0)
    bottom = (SEEN_FROM, 0.0, -SEEN_FROM * math.tan(camera.vfov / 2.0))
    for point in (left, bottom):
        x, y = pinhole(camera, *point)
        assert in_image(min(x, camera.width - 1e-6), min(y, camera.height - 1e-6), camera)
        got = pixel_to_head(x, y, camera)
        assert got == pytest.approx(pointing_at(*point), abs=1e-9)


@pytest.mark.parametrize("camera", CAMERAS, ids=CAMERA_NAMES)
def test_at_the_corner_of_the_view_pitch_is_off_by_the_foreshortening_only(
    camera: CameraSpec,
) -> None:
    corner = (  # bottom left: left and below, at the edge of the view both ways
        SEEN_FROM,
        SEEN_FROM * math.tan(camera.hfov / 2.0),
        -SEEN_FROM * math.tan(camera.vfov / 2.0),
    )
    x, y = pinhole(camera, *corner)
    assert (x, y) == pytest.approx((0.0, camera.height))
    dyaw, dpitch = pixel_to_head(x, y, camera)
    true_yaw, true_pitch = pointing_at(*corner)
    assert abs(dyaw - true_yaw) <= 1e-9
    assert 0.0 < dpitch - true_pitch <= corner_foreshortening(camera) + 1e-9
    assert dpitch - true_pitch < math.radians(4.0)  # 2.3 deg front, 3.5 deg RealSense


@pytest.mark.parametrize("camera", CAMERAS, ids=CAMERA_NAMES)
@settings(max_examples=200, deadline=None)
@given(
    ahead=st.floats(0.5, 5.0),
    across=st.floats(-1.0, 1.0),  # fractions of the half view at that distance
    up=st.floats(-1.0, 1.0),
)
def test_any_face_in_view_is_pointed_at_within_the_linear_laws_error(
    camera: CameraSpec, ahead: float, across: float, up: float
) -> None:
    point = (
        ahead,
        across * ahead * math.tan(camera.hfov / 2.0),
        up * ahead * math.tan(camera.vfov / 2.0),
    )
    dyaw, dpitch = pixel_to_head(*pinhole(camera, *point), camera)
    true_yaw, true_pitch = pointing_at(*point)
    # a column is a plane of constant yaw: only the law's own error
    assert abs(dyaw - true_yaw) <= axis_error(camera.hfov) + 1e-9
    # a row is not a cone of constant pitch: the law's error and the foreshortening
    bound = axis_error(camera.vfov) + corner_foreshortening(camera) + 1e-9
    assert abs(dpitch - true_pitch) <= bound
    if abs(point[1]) > 1e-6:
        assert math.copysign(1.0, dyaw) == math.copysign(1.0, point[1])  # left: positive
    if abs(point[2]) > 1e-6:
        assert math.copysign(1.0, dpitch) == -math.copysign(1.0, point[2])  # below: positive


# --- head-relative <-> base-frame, base <-> world ---------------------------------------


@given(dyaw=st.floats(-0.7, 0.7), dpitch=st.floats(-0.5, 0.5), yaw=angles, pitch=angles)
def test_head_to_base_and_back(dyaw: float, dpitch: float, yaw: float, pitch: float) -> None:
    head = HeadAngles(yaw=wrap_angle(yaw) * 0.66, pitch=pitch / 40.0)
    absolute = head_to_base(dyaw, dpitch, head)
    assert base_to_head(absolute, head) == pytest.approx((dyaw, dpitch), abs=1e-9)


def test_head_to_base_adds_the_joint_angles_at_image_time() -> None:
    absolute = head_to_base(0.1, -0.05, HeadAngles(yaw=0.5, pitch=0.2))
    assert absolute.yaw == pytest.approx(0.6)
    assert absolute.pitch == pytest.approx(0.15)


def test_remembered_direction_projects_back_to_its_pixel_after_the_head_moved() -> None:
    seen_at = HeadAngles(yaw=0.3, pitch=-0.1)
    remembered = head_to_base(*pixel_to_head(500.0, 100.0, FRONT), seen_at)
    now = HeadAngles(yaw=0.3 + 0.1, pitch=-0.1)  # head turned 0.1 rad further left
    xs, ys = base_to_pixel_array([remembered.yaw], [remembered.pitch], now, FRONT)
    expected_x = 500.0 + 0.1 / FRONT.hfov * FRONT.width  # the point moved right
    assert xs[0] == pytest.approx(expected_x)
    assert ys[0] == pytest.approx(100.0)


def test_base_yaw_is_counter_clockwise_in_the_world() -> None:
    facing_north = Pose2D(1.0, 2.0, math.pi / 2)
    assert base_to_world_yaw(0.0, facing_north) == pytest.approx(math.pi / 2)
    assert base_to_world_yaw(math.pi / 2, facing_north) == pytest.approx(math.pi)
    assert world_to_base_yaw(math.pi, facing_north) == pytest.approx(math.pi / 2)
    # a point north of the robot is straight ahead
    assert world_to_base_xy(1.0, 5.0, facing_north) == pytest.approx((3.0, 0.0))


@given(yaw=angles, theta=angles, x=st.floats(-50, 50), y=st.floats(-50, 50))
def test_base_world_round_trips(yaw: float, theta: float, x: float, y: float) -> None:
    pose = Pose2D(0.5, -1.5, wrap_angle(theta))
    back = world_to_base_yaw(base_to_world_yaw(yaw, pose), pose)
    assert -math.pi < back <= math.pi
    assert abs(wrap_angle(back - yaw)) < 1e-9
    assert base_to_world_xy(*world_to_base_xy(x, y, pose), pose) == pytest.approx((x, y), abs=1e-9)


def test_pose_from_wire_takes_degrees_and_holds_radians() -> None:
    pose = Pose2D.from_wire(1.0, 2.0, 90.0)
    assert pose.theta == pytest.approx(math.pi / 2)
    assert pose.theta_degrees == pytest.approx(90.0)
    assert Pose2D.from_wire(0.0, 0.0, 270.0).theta == pytest.approx(-math.pi / 2)


def test_pose_refuses_non_finite_values() -> None:
    with pytest.raises(ValueError):
        Pose2D(math.nan, 0.0, 0.0)
    with pytest.raises(ValueError):
        Pose2D.from_wire(0.0, 0.0, math.inf)
