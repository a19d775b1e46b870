"""Head/base realignment: the base turns, the head counter-rotates, the gaze stays put."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from attention_bt.model.geometry import HeadAngles
from attention_bt.model.limits import PEPPER_HEAD
from attention_bt.model.realignment import (
    base_rotation_profile,
    base_rotation_time,
    needs_realignment,
    plan_realignment,
)

THRESHOLD = math.radians(50.0)
PITCH, YAW = 0, 1  # columns, in HeadTrajectory.joint_names order

beyond_threshold = st.floats(THRESHOLD + 1e-3, PEPPER_HEAD.yaw_max)
signs = st.sampled_from([1.0, -1.0])
pitches = st.floats(PEPPER_HEAD.pitch_min, PEPPER_HEAD.pitch_max)
base_speeds = st.floats(0.2, 2.0)


def test_needs_realignment_only_beyond_the_threshold() -> None:
    assert needs_realignment(math.radians(60.0), THRESHOLD)
    assert needs_realignment(math.radians(-60.0), THRESHOLD)
    assert not needs_realignment(math.radians(50.0), THRESHOLD)
    assert not needs_realignment(0.0, THRESHOLD)
    with pytest.raises(ValueError):
        needs_realignment(math.nan, THRESHOLD)


def test_no_plan_within_the_threshold() -> None:
    assert plan_realignment(HeadAngles(math.radians(40.0), 0.1), THRESHOLD, 1.0) is None


def test_head_turned_left_turns_the_base_left_by_the_same_angle() -> None:
    plan = plan_realignment(HeadAngles(1.2, 0.1), THRESHOLD, 1.0)
    assert plan is not None
    assert plan.base_rotation == pytest.approx(1.2)
    assert plan.duration == pytest.approx(1.2)  # 1.2 rad at 1 rad/s
    assert plan.head_trajectory.duration == plan.duration


def test_head_turned_right_turns_the_base_right() -> None:
    plan = plan_realignment(HeadAngles(-1.0, 0.0), THRESHOLD, 0.5)
    assert plan is not None
    assert plan.base_rotation == pytest.approx(-1.0)
    assert plan.duration == pytest.approx(2.0)


@settings(max_examples=200, deadline=None)
@given(
    magnitude=beyond_threshold,
    sign=signs,
    pitch=pitches,
    speed=base_speeds,
    ramp=st.one_of(st.none(), st.floats(0.3, 3.0)),
)
def test_world_gaze_direction_stays_constant_and_the_head_ends_aligned(
    magnitude: float, sign: float, pitch: float, speed: float, ramp: float | None
) -> None:
    gaze = HeadAngles(sign * magnitude, pitch)
    plan = plan_realignment(gaze, THRESHOLD, speed, base_angular_acceleration=ramp)
    assert plan is not None
    traj = plan.head_trajectory
    base_angles = np.array([plan.base_angle_at(float(t)) for t in traj.times])
    world_gaze = base_angles + traj.positions[:, YAW]
    np.testing.assert_allclose(world_gaze, gaze.yaw, atol=1e-9)
    assert plan.base_angle_at(0.0) == 0.0
    assert plan.base_angle_at(plan.duration) == pytest.approx(gaze.yaw)
    assert traj.target.yaw == 0.0
    assert traj.velocities[-1, YAW] == 0.0
    np.testing.assert_array_equal(traj.positions[:, PITCH], pitch)
    assert traj.times[-1] == plan.duration
    # the head never outruns its joint, nor the base it follows
    start = np.concatenate([[gaze.yaw], traj.positions[:, YAW]])
    numeric = np.diff(start) / np.diff(np.concatenate([[0.0], traj.times]))
    assert np.all(np.abs(numeric) <= min(speed, PEPPER_HEAD.yaw_velocity) * (1 + 1e-9))


def test_constant_velocity_base_gives_a_linear_head_counter_rotation() -> None:
    plan = plan_realignment(HeadAngles(1.0, 0.0), THRESHOLD, 1.0)
    assert plan is not None
    traj = plan.head_trajectory
    np.testing.assert_allclose(traj.positions[:, YAW], 1.0 - traj.times, atol=1e-12)
    np.testing.assert_allclose(traj.velocities[:-1, YAW], -1.0)


def test_ramped_base_profile_matches_naoqi_acceleration() -> None:
    # 50° at MaxVelTheta 1.0 rad/s and MaxAccTheta 0.75 rad/s^2: never reaches 1 rad/s
    angle = math.radians(50.0)
    total = base_rotation_time(angle, 1.0, 0.75)
    assert total == pytest.approx(2.0 * math.sqrt(angle / 0.75))
    turned, velocity, _ = base_rotation_profile(angle, 1.0, 0.75, total / 2)
    assert turned == pytest.approx(angle / 2)
    assert velocity < 1.0
    assert base_rotation_profile(angle, 1.0, 0.75, total) == (angle, 0.0, 0.0)


def test_a_base_faster_than_the_head_cannot_be_followed() -> None:
    with pytest.raises(ValueError, match="counter-rotate"):
        plan_realignment(HeadAngles(1.5, 0.0), THRESHOLD, PEPPER_HEAD.yaw_velocity + 1.0)


def test_non_finite_gaze_is_refused() -> None:
    with pytest.raises(ValueError):
        plan_realignment(HeadAngles(math.nan, 0.0), THRESHOLD, 1.0)
