"""Location mode: the closed-form aim agrees with independent forward kinematics."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from attention_bt.model.geometry import HeadAngles, Pose2D, base_to_world_xy, wrap_angle
from attention_bt.model.kinematics import PEPPER_TOP_CAMERA, aim_at_point, aim_error, camera_ray
from attention_bt.model.limits import PEPPER_HEAD, within_limits

HOME = Pose2D(0.0, 0.0, 0.0)
TENTH_OF_A_DEGREE = math.radians(0.1)
CAMERA_HEIGHT = PEPPER_TOP_CAMERA.pivot_height + PEPPER_TOP_CAMERA.camera_up


# --- forward kinematics ------------------------------------------------------------


def test_camera_ray_at_zero_angles_looks_straight_ahead_from_above_the_base() -> None:
    origin, direction = camera_ray(HeadAngles(0.0, 0.0), HOME)
    np.testing.assert_allclose(origin, [-0.038 + 0.0860, 0.0, 0.9899 + 0.1628], atol=1e-12)
    np.testing.assert_allclose(direction, [1.0, 0.0, 0.0], atol=1e-12)


def test_positive_yaw_looks_left_and_positive_pitch_looks_down() -> None:
    _, left = camera_ray(HeadAngles(yaw=0.5, pitch=0.0), HOME)
    _, down = camera_ray(HeadAngles(yaw=0.0, pitch=0.3), HOME)
    assert left[1] > 0.0
    assert down[2] < 0.0
    assert np.linalg.norm(left) == pytest.approx(1.0)


def test_camera_ray_follows_the_base_pose() -> None:
    origin, direction = camera_ray(HeadAngles(0.0, 0.0), Pose2D(2.0, 3.0, math.pi / 2))
    np.testing.assert_allclose(origin, [2.0, 3.0 + 0.048, 1.1527], atol=1e-12)
    np.testing.assert_allclose(direction, [0.0, 1.0, 0.0], atol=1e-12)


def test_aim_error_is_zero_on_the_axis_and_pi_behind_the_camera() -> None:
    origin, direction = camera_ray(HeadAngles(0.2, 0.1), HOME)
    assert aim_error(HeadAngles(0.2, 0.1), HOME, origin + 3.0 * direction) < 1e-9
    assert aim_error(HeadAngles(0.2, 0.1), HOME, origin - 3.0 * direction) == pytest.approx(math.pi)


# --- inverse kinematics: simple cases ----------------------------------------------


def test_point_straight_ahead_at_camera_height_needs_no_head_motion() -> None:
    solution = aim_at_point(3.0, 0.0, CAMERA_HEIGHT, HOME)
    assert solution.reachable
    assert solution.yaw == pytest.approx(0.0, abs=1e-12)
    assert solution.pitch == pytest.approx(0.0, abs=1e-12)
    assert solution.base_rotation == 0.0


def test_point_to_the_left_and_below_needs_positive_yaw_and_pitch() -> None:
    solution = aim_at_point(2.0, 1.0, 0.5, HOME)
    assert solution.reachable
    assert solution.yaw > 0.0
    assert solution.pitch > 0.0
    assert "ahead-left" in solution.reason


def test_world_point_is_taken_relative_to_the_pose() -> None:
    facing_north = Pose2D(1.0, 2.0, math.pi / 2)
    solution = aim_at_point(1.0, 5.0, CAMERA_HEIGHT, facing_north)
    assert solution.yaw == pytest.approx(0.0, abs=1e-12)
    assert solution.pitch == pytest.approx(0.0, abs=1e-12)


def test_point_behind_is_unreachable_and_the_base_turns_by_its_bearing() -> None:
    x, y = -1.8, 1.05  # 2.1 m at a bearing of about 150°
    solution = aim_at_point(x, y, 1.0, HOME)
    bearing = math.atan2(y, x)
    assert not solution.reachable
    assert solution.base_rotation == pytest.approx(bearing)
    assert solution.yaw == pytest.approx(0.0)
    assert "behind-left" in solution.reason and "turn base" in solution.reason
    turned = Pose2D(0.0, 0.0, solution.base_rotation)
    assert aim_error(HeadAngles(solution.yaw, solution.pitch), turned, (x, y, 1.0)) < 1e-9


def test_point_on_the_floor_close_by_is_out_of_pitch_range_and_no_base_turn_helps() -> None:
    solution = aim_at_point(0.5, 0.0, 0.0, HOME)
    assert not solution.reachable
    assert solution.base_rotation == 0.0
    assert solution.pitch == PEPPER_HEAD.pitch_max
    assert "no base rotation" in solution.reason


def test_points_inside_the_camera_radius_or_not_finite_are_refused() -> None:
    pivot = (-0.038, 0.0, 0.9899)
    with pytest.raises(ValueError, match="radius"):
        aim_at_point(pivot[0] + 0.05, pivot[1], pivot[2] + 0.1, HOME)
    with pytest.raises(ValueError):
        aim_at_point(math.nan, 0.0, 1.0, HOME)
    with pytest.raises(ValueError):
        aim_at_point(1.0, 0.0, math.inf, HOME)


# --- inverse kinematics: every point around the robot -------------------------------


@settings(max_examples=200, deadline=None)
@given(
    distance=st.floats(0.5, 5.0),
    bearing=st.floats(-math.pi, math.pi),
    height=st.floats(0.0, 2.0),
    px=st.floats(-10.0, 10.0),
    py=st.floats(-10.0, 10.0),
    theta=st.floats(-math.pi, math.pi),
)
def test_camera_axis_passes_within_a_tenth_of_a_degree_of_every_reachable_point(
    distance: float, bearing: float, height: float, px: float, py: float, theta: float
) -> None:
    pose = Pose2D(px, py, theta)
    x, y = base_to_world_xy(distance * math.cos(bearing), distance * math.sin(bearing), pose)
    point = (x, y, height)
    solution = aim_at_point(x, y, height, pose)
    head = HeadAngles(solution.yaw, solution.pitch)
    assert within_limits(head, PEPPER_HEAD)
    if solution.reachable:
        assert solution.base_rotation == 0.0
        assert aim_error(head, pose, point) <= TENTH_OF_A_DEGREE
        return
    assert solution.reason
    if solution.base_rotation != 0.0:
        assert abs(solution.base_rotation) > PEPPER_HEAD.yaw_max - 0.1
        turned = Pose2D(px, py, wrap_angle(theta + solution.base_rotation))
        if "needs pitch" not in solution.reason:
            assert aim_error(head, turned, point) <= TENTH_OF_A_DEGREE
    else:
        assert "no base rotation fixes pitch" in solution.reason
        assert solution.pitch in (PEPPER_HEAD.pitch_min, PEPPER_HEAD.pitch_max)
