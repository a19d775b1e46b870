"""Head/base realignment: the base turns, the head counter-rotates, the gaze stays put."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles
from attention_bt.model.limits import PEPPER_HEAD
from attention_bt.model.realignment import (
    RealignmentPlan,
    base_rotation_profile,
    base_rotation_time,
    needs_realignment,
    plan_realignment,
)
from attention_bt.sim.base import BaseModel
from attention_bt.sim.fakes import STEP_S  # the step the simulator takes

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


GAZE_BOUND = math.radians(2.0)  # the world gaze may wander this far while the base turns
AT_REST = math.radians(0.1)  # the head is aligned (yaw 0) when the base has stopped


def check_counter_rotation(gaze: HeadAngles, plan: RealignmentPlan, base: BaseModel) -> None:
    """The oracle is the simulator's base (moveto, with NAOqi's ramp), not the profile
    the plan was made from: the plan's turn is commanded to ``base``, which is stepped
    as the simulator steps it, and the planned head trajectory is evaluated at the same
    instants. Base heading + head yaw is where the gaze points in the world: it must
    stay within GAZE_BOUND of where it was when the head arrived, and the head must be
    back at yaw 0 when the base has stopped."""
    traj = plan.head_trajectory
    heading = base.theta
    assert base.command(plan.base_rotation)
    world_gaze = [base.theta - heading + traj.at(0.0).yaw]
    pitches_seen = [traj.at(0.0).pitch]
    steps = 0
    while base.moving:
        steps += 1
        assert steps * STEP_S < 30.0, "the simulated base never stopped"
        base.step(STEP_S)
        head = traj.at(steps * STEP_S)
        world_gaze.append(base.theta - heading + head.yaw)
        pitches_seen.append(head.pitch)
    stopped_at = steps * STEP_S
    head_when_stopped = traj.at(stopped_at).yaw
    while steps * STEP_S < plan.duration + STEP_S:  # and on until the head's plan is over
        steps += 1
        base.step(STEP_S)
        world_gaze.append(base.theta - heading + traj.at(steps * STEP_S).yaw)

    drift = np.abs(np.array(world_gaze) - gaze.yaw)
    worst = int(np.argmax(drift))
    assert drift[worst] <= GAZE_BOUND, (
        f"gaze {math.degrees(drift[worst]):.2f} deg off at t = {worst * STEP_S:.2f} s "
        f"(plan {plan.duration:.3f} s, base stopped at {stopped_at:.2f} s)"
    )
    assert abs(head_when_stopped) <= AT_REST, (
        f"head at {math.degrees(head_when_stopped):.2f} deg when the base stopped at "
        f"{stopped_at:.2f} s (plan {plan.duration:.3f} s)"
    )
    assert base.theta - heading == pytest.approx(gaze.yaw, abs=1e-3)  # faces the gaze
    assert traj.at(steps * STEP_S).yaw == 0.0  # and the head ends aligned with it
    np.testing.assert_array_equal(pitches_seen, gaze.pitch)  # pitch held throughout


def test_with_the_nodes_configuration_the_head_follows_naoqis_base() -> None:
    config = AttentionConfig()
    base = BaseModel()  # NAOqi's MaxVelTheta 1.0 rad/s, MaxAccTheta 0.75 rad/s^2
    assert (base.max_velocity, base.acceleration) == (1.0, 0.75)
    for yaw in (math.radians(60.0), -math.radians(60.0), PEPPER_HEAD.yaw_max):
        gaze = HeadAngles(yaw, -0.2)
        plan = plan_realignment(
            gaze,
            config.realignment_threshold,
            config.base_angular_velocity,
            base_angular_acceleration=config.base_angular_acceleration,
        )
        assert plan is not None
        check_counter_rotation(gaze, plan, BaseModel(theta=0.5))


@settings(max_examples=200, deadline=None)
@given(
    magnitude=beyond_threshold,
    sign=signs,
    pitch=pitches,
    speed=base_speeds,
    acceleration=st.floats(0.3, 3.0),
)
def test_the_head_counter_rotates_the_simulated_base_and_the_gaze_stays_put(
    magnitude: float, sign: float, pitch: float, speed: float, acceleration: float
) -> None:
    gaze = HeadAngles(sign * magnitude, pitch)
    plan = plan_realignment(gaze, THRESHOLD, speed, base_angular_acceleration=acceleration)
    assert plan is not None
    check_counter_rotation(gaze, plan, BaseModel(max_velocity=speed, acceleration=acceleration))
    # the head never outruns its joint, nor the base it follows
    traj = plan.head_trajectory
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
