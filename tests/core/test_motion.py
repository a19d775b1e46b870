"""Joint limits and minimum-jerk head moves: never beyond the head, human-like in pace."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from attention_bt.model.geometry import HeadAngles
from attention_bt.model.limits import PEPPER_HEAD, JointLimits, clamp_head, within_limits
from attention_bt.model.motion import (
    HUMAN_HEAD_PEAK_ACCELERATION,
    HUMAN_HEAD_PEAK_JERK,
    PEAK_ACCELERATION_FACTOR,
    HeadTrajectory,
    minimum_jerk,
    move_duration,
)

DEG = math.radians(1.0)
HUMAN_PEAK = math.radians(200.0)
PITCH, YAW = 0, 1  # columns, in HeadTrajectory.joint_names order

yaws = st.floats(-2.0857, 2.0857)
pitches = st.floats(-0.7069, 0.6371)
anywhere = st.floats(-4.0, 4.0)  # targets may lie beyond the limits
peaks = st.floats(0.3, 12.0)


def numeric_velocities(traj: HeadTrajectory) -> np.ndarray:
    """Finite differences of positions, the start included, per joint."""
    start = np.array([[traj.start.pitch, traj.start.yaw]])
    positions = np.vstack([start, traj.positions])
    times = np.concatenate([[0.0], traj.times])
    return np.diff(positions, axis=0) / np.diff(times)[:, None]


# --- joint limits ------------------------------------------------------------------


def test_pepper_head_limits_are_the_urdf_figures() -> None:
    urdf = JointLimits(-2.0857, 2.0857, -0.7069, 0.6371, 7.34, 9.23)
    assert urdf == PEPPER_HEAD


def test_clamp_head_holds_angles_in_range_and_leaves_good_ones_alone() -> None:
    assert clamp_head(HeadAngles(3.0, -1.0)) == HeadAngles(2.0857, -0.7069)
    assert clamp_head(HeadAngles(-3.0, 1.0)) == HeadAngles(-2.0857, 0.6371)
    assert clamp_head(HeadAngles(0.4, 0.1)) == HeadAngles(0.4, 0.1)


def test_clamp_head_refuses_non_finite_angles() -> None:
    for bad in (HeadAngles(math.nan, 0.0), HeadAngles(0.0, math.inf)):
        with pytest.raises(ValueError, match="not finite"):
            clamp_head(bad)
        assert not within_limits(bad)


def test_within_limits() -> None:
    assert within_limits(HeadAngles(2.0857, 0.6371))
    assert not within_limits(HeadAngles(2.09, 0.0))
    assert within_limits(HeadAngles(2.09, 0.0), tolerance=0.01)


def test_bad_limits_are_refused() -> None:
    with pytest.raises(ValueError):
        JointLimits(1.0, -1.0, -0.5, 0.5, 1.0, 1.0)
    with pytest.raises(ValueError):
        JointLimits(-1.0, 1.0, -0.5, 0.5, 0.0, 1.0)


# --- durations ----------------------------------------------------------------------


def test_a_30_degree_move_is_slowed_from_0_28_s_to_keep_its_jerk_human_like() -> None:
    # at 200 deg/s alone it would take 1.875 A / V = 0.28 s and start with a jerk of
    # 60 A / T^3 = 1430 rad/s^3; the jerk ceiling makes it T = cbrt(60 A / J)
    amplitude = 30 * DEG
    by_jerk = (60.0 * amplitude / HUMAN_HEAD_PEAK_JERK) ** (1.0 / 3.0)
    assert by_jerk > 1.875 * amplitude / HUMAN_PEAK
    assert move_duration(amplitude, HUMAN_PEAK, PEPPER_HEAD.yaw_velocity) == pytest.approx(by_jerk)
    traj = minimum_jerk(HeadAngles(0.0, 0.0), HeadAngles(amplitude, 0.0), HUMAN_PEAK)
    assert by_jerk <= traj.duration < by_jerk + 0.02 + 1e-9  # whole 50 Hz samples


def test_a_30_degree_move_at_200_deg_per_s_takes_0_28_s_without_the_jerk_ceiling() -> None:
    duration = move_duration(30 * DEG, HUMAN_PEAK, PEPPER_HEAD.yaw_velocity, max_jerk=1e9)
    assert duration == pytest.approx(0.28, abs=0.005)


def test_a_90_degree_move_at_200_deg_per_s_takes_about_0_84_s() -> None:
    assert move_duration(90 * DEG, HUMAN_PEAK, PEPPER_HEAD.yaw_velocity) == pytest.approx(
        0.84, abs=0.005
    )


def test_the_joint_limit_caps_a_too_fast_peak_setting() -> None:
    no_floor = 1e6
    duration = move_duration(1.0, 100.0, 7.34, max_acceleration=no_floor, max_jerk=no_floor)
    assert duration == pytest.approx(1.875 / 7.34)


def test_small_moves_are_slowed_to_keep_acceleration_human_like() -> None:
    amplitude = 5 * DEG
    duration = move_duration(amplitude, HUMAN_PEAK, PEPPER_HEAD.yaw_velocity)
    assert duration > 1.875 * amplitude / HUMAN_PEAK
    peak_acceleration = PEAK_ACCELERATION_FACTOR * amplitude / duration**2
    assert peak_acceleration <= HUMAN_HEAD_PEAK_ACCELERATION * (1 + 1e-9)


def test_no_move_is_shorter_than_one_controller_cycle() -> None:
    assert move_duration(0.0, HUMAN_PEAK, 7.34) == 0.02
    assert move_duration(1e-6, HUMAN_PEAK, 7.34) == 0.02


def test_move_duration_refuses_nonsense() -> None:
    for args in ((-1.0, 1.0, 1.0), (math.nan, 1.0, 1.0), (1.0, 0.0, 1.0), (1.0, 1.0, -2.0)):
        with pytest.raises(ValueError):
            move_duration(*args)


# --- trajectories -----------------------------------------------------------------


@settings(max_examples=200, deadline=None)
@given(
    start_yaw=yaws,
    start_pitch=pitches,
    target_yaw=anywhere,
    target_pitch=anywhere,
    peak=peaks,
)
def test_no_trajectory_point_is_beyond_position_or_velocity_limits(
    start_yaw: float, start_pitch: float, target_yaw: float, target_pitch: float, peak: float
) -> None:
    traj = minimum_jerk(
        HeadAngles(start_yaw, start_pitch), HeadAngles(target_yaw, target_pitch), peak
    )
    eps = 1e-9
    assert np.all(traj.positions[:, YAW] >= PEPPER_HEAD.yaw_min - eps)
    assert np.all(traj.positions[:, YAW] <= PEPPER_HEAD.yaw_max + eps)
    assert np.all(traj.positions[:, PITCH] >= PEPPER_HEAD.pitch_min - eps)
    assert np.all(traj.positions[:, PITCH] <= PEPPER_HEAD.pitch_max + eps)
    yaw_cap = min(peak, PEPPER_HEAD.yaw_velocity) * (1 + 1e-6)
    pitch_cap = min(peak, PEPPER_HEAD.pitch_velocity) * (1 + 1e-6)
    for velocities in (traj.velocities, numeric_velocities(traj)):
        assert np.all(np.abs(velocities[:, YAW]) <= yaw_cap)
        assert np.all(np.abs(velocities[:, PITCH]) <= pitch_cap)


@settings(max_examples=200, deadline=None)
@given(start_yaw=yaws, start_pitch=pitches, target_yaw=anywhere, target_pitch=anywhere)
def test_trajectory_ends_exactly_at_the_clamped_target_at_rest(
    start_yaw: float, start_pitch: float, target_yaw: float, target_pitch: float
) -> None:
    target = HeadAngles(target_yaw, target_pitch)
    traj = minimum_jerk(HeadAngles(start_yaw, start_pitch), target, HUMAN_PEAK)
    assert traj.target == clamp_head(target)
    assert traj.at(traj.duration) == clamp_head(target)
    assert traj.times[-1] == traj.duration
    assert np.all(traj.velocities[-1] == 0.0)
    assert np.all(traj.accelerations[-1] == 0.0)
    assert np.all(np.diff(traj.times) > 0.0)
    assert traj.times[0] > 0.0
    np.testing.assert_allclose(np.diff(traj.times), 0.02, atol=1e-9)  # one 50 Hz sample apart


def test_peak_velocity_is_the_setting_for_a_long_move() -> None:
    peak = math.radians(150.0)
    traj = minimum_jerk(HeadAngles(-1.0, 0.0), HeadAngles(1.0, 0.0), peak)
    fastest = float(np.max(np.abs(traj.velocities[:, YAW])))
    assert fastest <= peak * (1 + 1e-9)
    assert fastest == pytest.approx(peak, rel=0.02)


def test_both_joints_arrive_together_and_move_in_a_straight_line() -> None:
    start, target = HeadAngles(0.0, -0.3), HeadAngles(1.0, 0.3)
    traj = minimum_jerk(start, target, HUMAN_PEAK)
    yaw_progress = (traj.positions[:, YAW] - start.yaw) / (target.yaw - start.yaw)
    pitch_progress = (traj.positions[:, PITCH] - start.pitch) / (target.pitch - start.pitch)
    np.testing.assert_allclose(yaw_progress, pitch_progress, atol=1e-12)


def test_position_at_time_is_clamped_and_passes_halfway_at_half_time() -> None:
    start, target = HeadAngles(0.0, 0.0), HeadAngles(0.8, -0.2)
    traj = minimum_jerk(start, target, HUMAN_PEAK)
    assert traj.at(-1.0) == start
    assert traj.at(0.0) == start
    assert traj.at(traj.duration + 5.0) == target
    half = traj.at(traj.duration / 2)
    assert half.yaw == pytest.approx(0.4, abs=1e-3)
    assert half.pitch == pytest.approx(-0.1, abs=1e-3)


def test_zero_amplitude_move_is_one_point_at_one_controller_cycle() -> None:
    here = HeadAngles(0.3, -0.1)
    traj = minimum_jerk(here, here, HUMAN_PEAK)
    assert traj.times.tolist() == [0.02]
    assert traj.target == here
    assert traj.joint_names == ("HeadPitch", "HeadYaw")


def test_non_finite_start_or_target_is_refused() -> None:
    with pytest.raises(ValueError):
        minimum_jerk(HeadAngles(math.nan, 0.0), HeadAngles(0.0, 0.0), HUMAN_PEAK)
    with pytest.raises(ValueError):
        minimum_jerk(HeadAngles(0.0, 0.0), HeadAngles(0.0, math.inf), HUMAN_PEAK)


def test_trajectory_arrays_are_read_only() -> None:
    traj = minimum_jerk(HeadAngles(0.0, 0.0), HeadAngles(0.5, 0.0), HUMAN_PEAK)
    with pytest.raises(ValueError):
        traj.positions[0, 0] = 1.0


def test_trajectory_refuses_times_that_do_not_increase() -> None:
    with pytest.raises(ValueError, match="strictly increasing"):
        HeadTrajectory(
            start=HeadAngles(0.0, 0.0),
            times=np.array([0.02, 0.02]),
            positions=np.zeros((2, 2)),
            velocities=np.zeros((2, 2)),
            accelerations=np.zeros((2, 2)),
        )
