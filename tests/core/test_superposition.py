"""Retargeting by superposition: from rest the plan is the minimum-jerk move, a small
correction mid-move adds only the jerk of a small move, turning back keeps near the
jerk ceiling; checked on the positions commanded, by finite differences, against the
minimum-jerk formula written out here. The properties of any sequence of retargets,
for this law and the replanning one: ``test_retarget_properties.py``."""

from __future__ import annotations

import math

import numpy as np

from attention_bt.model.geometry import HeadAngles
from attention_bt.model.motion import (
    HUMAN_HEAD_PEAK_ACCELERATION,
    HUMAN_HEAD_PEAK_JERK,
    MotionState,
    retarget,
)
from attention_bt.model.superposition import JUNCTION_JERK, GazePlan

PEAK = math.radians(200.0)
DT = 0.02  # the control cycle: targets arrive on it, samples are on it


def min_jerk(a: float, t: np.ndarray, duration: float) -> np.ndarray:
    tau = np.clip(t / duration, 0.0, 1.0)
    q: np.ndarray = a * (10 * tau**3 - 15 * tau**4 + 6 * tau**5)
    return q


def peak_jerk(q: np.ndarray) -> float:
    return float(np.max(np.abs(np.diff(q, n=3, axis=0)))) / DT**3


def test_from_rest_the_plan_is_the_minimum_jerk_move() -> None:
    gaze = GazePlan.at(HeadAngles(0.0, 0.0)).retarget(
        1.0, HeadAngles(math.radians(60.0), 0.0), PEAK
    )
    duration = gaze.end - 1.0
    t = np.linspace(0.0, duration, 50)
    positions, _, _, _ = gaze.evaluate(1.0 + t)
    assert np.allclose(positions[:, 1], min_jerk(math.radians(60.0), t, duration), atol=1e-12)


def test_a_small_correction_mid_move_adds_the_jerk_of_a_small_move_only() -> None:
    """Halfway through a 60 deg shift the target moves 3 deg on. The first move runs
    on; the correction adds a 3 deg minimum-jerk move, whose peak jerk is 60 A / T^3
    for its own A and T. The sum never jerks more than the two peaks together."""
    first = math.radians(60.0)
    gaze = GazePlan.at(HeadAngles(0.0, 0.0)).retarget(0.0, HeadAngles(first, 0.0), PEAK)
    t1 = gaze.end
    halfway = round(t1 / 2 / DT) * DT
    corrected = gaze.retarget(halfway, HeadAngles(first + math.radians(3.0), 0.0), PEAK)
    added = corrected.segments[-1]
    t = np.arange(0.0, corrected.end + DT, 0.001)
    sum_of_two = min_jerk(first, t, t1) + min_jerk(
        math.radians(3.0), t - added.start, added.duration
    )
    positions, _, _, _ = corrected.evaluate(t)
    assert np.allclose(positions[:, 1], sum_of_two, atol=1e-12), "the first move did not run on"
    own = 60.0 * first / t1**3
    small = 60.0 * math.radians(3.0) / added.duration**3
    assert small < own
    q = corrected.evaluate(np.arange(0.0, corrected.end + DT, DT))[0]
    assert peak_jerk(q) <= own + small


def test_turning_back_mid_move_keeps_the_jerk_near_the_ceiling() -> None:
    """0.15 s into a 30 deg shift the target jumps to 30 deg the other way. A quintic
    replanned from the head's state must undo its acceleration at once; the added move
    does not have to."""
    start = HeadAngles(0.0, 0.0)
    there, back = HeadAngles(math.radians(30.0), 0.0), HeadAngles(math.radians(-30.0), 0.0)
    gaze = GazePlan.at(start).retarget(0.0, there, PEAK).retarget(0.15, back, PEAK)
    q = gaze.evaluate(np.arange(0.0, gaze.end + DT, DT))[0]
    assert peak_jerk(q) <= HUMAN_HEAD_PEAK_JERK * JUNCTION_JERK * 1.01

    first = retarget(MotionState.at_rest(start), there, PEAK)
    replanned = retarget(first.state_at(0.15), back, PEAK)
    q_old = np.vstack([[0.0, 0.0], first.positions[:7], replanned.positions])
    assert peak_jerk(q_old) > 5 * peak_jerk(q), "replanning from the state was not harsher"


def test_a_correction_as_a_move_ends_follows_it_within_the_jerk_ceiling() -> None:
    """60 ms before a 25 deg shift comes to rest the target moves 5 deg on. Added at
    once, the small move's starting jerk sums with the big one's stopping jerk, both
    the same way and each near the ceiling: no overlap fits, and the plan used to be
    replanned from the head's state. Now the correction follows as the first move ends:
    the first runs on, the 5 deg minimum-jerk move after it, within the ceiling."""
    there = math.radians(25.0)
    gaze = GazePlan.at(HeadAngles(0.0, 0.0)).retarget(0.0, HeadAngles(there, 0.0), PEAK)
    t1 = gaze.end
    now = round((t1 - 0.06) / DT) * DT
    corrected = gaze.retarget(now, HeadAngles(there + math.radians(5.0), 0.0), PEAK)
    added = corrected.segments[-1]
    assert corrected.segments[:-1] == gaze.segments, "the move under way was replanned"
    assert added.start >= t1
    t = np.arange(0.0, corrected.end + DT, 0.001)
    one_then_other = min_jerk(there, t, t1) + min_jerk(
        math.radians(5.0), t - added.start, added.duration
    )
    positions, _, _, _ = corrected.evaluate(t)
    assert np.allclose(positions[:, 1], one_then_other, atol=1e-12)
    q = corrected.evaluate(np.arange(0.0, corrected.end + DT, DT))[0]
    assert peak_jerk(q) <= HUMAN_HEAD_PEAK_JERK * JUNCTION_JERK * 1.01


def test_the_trajectory_sent_starts_where_the_plan_is_now_and_moving_as_it_is() -> None:
    gaze = GazePlan.at(HeadAngles(0.0, 0.0)).retarget(0.0, HeadAngles(1.0, 0.2), PEAK)
    gaze = gaze.retarget(0.2, HeadAngles(1.1, 0.1), PEAK)
    sent = gaze.trajectory(0.2)
    now = gaze.state(0.2)
    assert math.isclose(sent.start.yaw, float(now.positions[1]), abs_tol=1e-12)
    assert np.allclose(sent.start_velocity, now.velocities)
    assert sent.target == HeadAngles(1.1, 0.1)
    assert math.isclose(0.2 + sent.duration, gaze.end, abs_tol=1e-9)
    first = gaze.evaluate(np.array([0.2 + DT]))[0][0]
    assert np.allclose(sent.positions[0], first)


def test_a_plan_from_a_measured_speed_stops_within_the_acceleration_and_jerk_ceilings() -> None:
    """Rebuilt from the joint states of a head turning at 170 deg/s (after a goal that
    did not succeed): the plan goes on at that speed and comes to rest within the
    ceilings, by finite differences of its positions, and a move added to it does too."""
    now = 5.0
    turning = HeadAngles(yaw=math.radians(170.0), pitch=0.0)
    plan = GazePlan.measured(now, HeadAngles(0.4, -0.2), turning)
    assert math.degrees(plan.state(now).velocities[1]) == 170.0
    for q in (
        plan.evaluate(now + np.arange(0, 60) * DT)[0],
        plan.retarget(now, HeadAngles(-0.3, -0.2), PEAK).evaluate(now + np.arange(0, 90) * DT)[0],
    ):
        v = np.diff(q, axis=0) / DT
        a = np.diff(v, axis=0) / DT
        assert np.all(np.abs(a) <= HUMAN_HEAD_PEAK_ACCELERATION * 1.1)
        assert peak_jerk(q) <= HUMAN_HEAD_PEAK_JERK * 1.1, peak_jerk(q)
