"""Retargeting from the head's current motion: whatever the sequence of new targets,
the commanded head stays within its position, velocity and acceleration limits and
its velocity never steps. Checked on the positions actually commanded, splice by
splice, with finite differences (not the trajectories' own velocity columns)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.model.kinematics import aim_at_seen, aim_error, camera_ray
from attention_bt.model.limits import PEPPER_HEAD
from attention_bt.model.motion import (
    HUMAN_HEAD_PEAK_ACCELERATION,
    MotionState,
    minimum_jerk,
    retarget,
)

PEAK = math.radians(200.0)
DT = 0.02  # the trajectories' 50 Hz samples

targets = st.builds(
    HeadAngles,
    yaw=st.floats(PEPPER_HEAD.yaw_min, PEPPER_HEAD.yaw_max),
    pitch=st.floats(PEPPER_HEAD.pitch_min, PEPPER_HEAD.pitch_max),
)
retargets = st.lists(st.tuples(st.integers(1, 30), targets), min_size=1, max_size=12)


def commanded(start: HeadAngles, plan: list[tuple[int, HeadAngles]]) -> np.ndarray:
    """The (pitch, yaw) samples the head is commanded through: each new target
    replaces the trajectory under way after its number of samples."""
    samples = [np.array([start.pitch, start.yaw])]
    trajectory = retarget(MotionState.at_rest(start), plan[0][1], PEAK)
    for after, target in plan[1:]:
        n = min(after, len(trajectory.times))
        samples.extend(trajectory.positions[:n])
        state = trajectory.state_at(n * DT)
        trajectory = retarget(state, target, PEAK)
    samples.extend(trajectory.positions)
    return np.array(samples)


@settings(max_examples=80, deadline=None)
@given(start=targets, plan=retargets)
def test_any_sequence_of_retargets_stays_within_the_limits(
    start: HeadAngles, plan: list[tuple[int, HeadAngles]]
) -> None:
    q = commanded(start, plan)
    low = np.array([PEPPER_HEAD.pitch_min, PEPPER_HEAD.yaw_min]) - 1e-9
    high = np.array([PEPPER_HEAD.pitch_max, PEPPER_HEAD.yaw_max]) + 1e-9
    assert np.all((q >= low) & (q <= high))
    v = np.diff(q, axis=0) / DT
    vmax = np.array([min(PEAK, PEPPER_HEAD.pitch_velocity), min(PEAK, PEPPER_HEAD.yaw_velocity)])
    assert np.all(np.abs(v) <= vmax * 1.02 + 1e-6), "faster than the peak velocity"


@settings(max_examples=80, deadline=None)
@given(start=targets, plan=retargets)
def test_the_velocity_never_steps_when_a_new_target_arrives(
    start: HeadAngles, plan: list[tuple[int, HeadAngles]]
) -> None:
    q = commanded(start, plan)
    v = np.diff(q, axis=0) / DT
    steps = np.abs(np.diff(v, axis=0)) / DT  # acceleration between samples
    # the acceleration ceiling, with room for the finite differences' sampling
    assert np.all(steps <= HUMAN_HEAD_PEAK_ACCELERATION * 1.15), np.max(steps)


def test_a_retarget_mid_move_starts_at_the_speed_the_head_has() -> None:
    first = minimum_jerk(HeadAngles(0.0, 0.0), HeadAngles(math.radians(60.0), 0.0), PEAK)
    half = first.duration / 2.0
    state = first.state_at(half)
    assert state.velocities[1] > math.radians(100.0)  # flying
    second = retarget(state, HeadAngles(math.radians(63.0), 0.0), PEAK)
    # the first sample continues from there (no drop to rest: the old way went from
    # 194 to 9 deg/s within one sample)
    first_speed = (second.positions[0][1] - state.positions[1]) / DT
    assert abs(first_speed - state.velocities[1]) < HUMAN_HEAD_PEAK_ACCELERATION * DT * 1.1
    assert second.target.yaw == math.radians(63.0)
    assert second.velocities[-1][1] == 0.0  # ends at rest on the target


def test_from_rest_a_retarget_is_the_minimum_jerk_move() -> None:
    a = HeadAngles(0.1, -0.2)
    b = HeadAngles(-0.6, 0.3)
    plain = minimum_jerk(a, b, PEAK)
    again = retarget(MotionState.at_rest(a), b, PEAK)
    assert np.allclose(plain.positions, again.positions)
    assert np.allclose(plain.times, again.times)
    # the minimum-jerk shape, written out: x0 + A (10 s^3 - 15 s^4 + 6 s^5)
    tau = plain.times / plain.duration
    shape = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    assert np.allclose(plain.positions[:, 1], a.yaw + (b.yaw - a.yaw) * shape)


@settings(max_examples=60, deadline=None)
@given(
    head=st.builds(HeadAngles, yaw=st.floats(-1.5, 1.5), pitch=st.floats(-0.5, 0.4)),
    dyaw=st.floats(-0.5, 0.5),
    dpitch=st.floats(-0.3, 0.3),
    distance=st.floats(0.5, 6.0),
)
def test_aiming_at_what_the_camera_saw_puts_it_on_the_optical_axis(
    head: HeadAngles, dyaw: float, dpitch: float, distance: float
) -> None:
    origin = Pose2D(0.0, 0.0, 0.0)
    at, axis = camera_ray(head, origin)
    # the seen point: the axis turned by (dyaw, dpitch) in the camera frame, by hand
    forward = axis
    left = np.array([-axis[1], axis[0], 0.0]) / max(math.hypot(axis[0], axis[1]), 1e-12)
    up = np.cross(forward, left)
    c = math.cos(dpitch)
    ray = c * math.cos(dyaw) * forward + c * math.sin(dyaw) * left - math.sin(dpitch) * up
    point = at + distance * ray
    aim = aim_at_seen(head, dyaw, dpitch, distance)
    if not (PEPPER_HEAD.pitch_min <= aim.pitch <= PEPPER_HEAD.pitch_max):
        return  # out of the pitch range: no pose centres it
    assert math.degrees(aim_error(aim, origin, point)) < 1e-6
