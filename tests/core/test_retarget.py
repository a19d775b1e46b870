"""Retargeting from the head's current motion (``motion.retarget``): a move mid-way
goes on at the speed the head has, from rest it is the minimum-jerk move, and aiming
at what the camera saw centres it. The properties every sequence of retargets must
have, for this law and superposition's: ``test_retarget_properties.py``."""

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
