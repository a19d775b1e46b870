"""Smooth pursuit: the head is planned onto a walker's line and moves at their speed,
smoothly and within the human ceilings, and stops inside the joint range.

The oracle is the walker's line itself (where they are at each moment) and the
trajectory sampled as the head controller gets it, differentiated numerically here.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest

from attention_bt.model.geometry import HeadAngles
from attention_bt.model.limits import PEPPER_HEAD
from attention_bt.model.motion import HUMAN_HEAD_PEAK_ACCELERATION, HUMAN_HEAD_PEAK_JERK
from attention_bt.model.smooth_pursuit import pursue
from attention_bt.model.superposition import GazePlan

PEAK = math.radians(200.0)  # the default peakHeadVelocity
WALK = math.radians(29.0)  # 1 m/s at 2 m


def walker(at_deg: float, t0: float, rate: float = WALK) -> Callable[[float], float]:
    """A walker's yaw (rad) at time t: at ``at_deg`` at ``t0``, moving at ``rate``."""
    return lambda t: math.radians(at_deg) + rate * (t - t0)


def sampled(plan: GazePlan, start: float, rate_hz: float = 500.0) -> tuple[np.ndarray, ...]:
    """Times, yaw, and its first three derivatives by finite differences."""
    t = np.arange(start, plan.end, 1.0 / rate_hz)
    p, _, _, _ = plan.evaluate(t)
    yaw = p[:, 1]
    v = np.gradient(yaw, t)
    a = np.gradient(v, t)
    j = np.gradient(a, t)
    return t, yaw, v, a, j


def test_a_head_at_rest_moves_onto_the_walkers_line_at_their_speed() -> None:
    where = walker(10.0, 0.0)
    plan = pursue(
        GazePlan.at(HeadAngles(0.0, 0.0)),
        0.0,
        HeadAngles(where(0.0), 0.0),
        HeadAngles(WALK, 0.0),
        PEAK,
    )
    assert plan is not None
    for t in np.arange(0.5, 0.6, 0.02):  # past the catch-up, on the ride
        yaw = plan.state(float(t)).angles.yaw
        assert math.degrees(yaw) == pytest.approx(math.degrees(where(float(t))), abs=0.01)
        assert plan.state(float(t)).velocities[1] == pytest.approx(WALK, rel=1e-3)
    final = plan.state(plan.end + 0.1)
    assert np.allclose(final.velocities, 0.0)
    assert final.positions[1] > where(0.6)  # it stops ahead, along their way


def test_the_pursuit_stays_within_the_human_ceilings() -> None:
    plan = pursue(
        GazePlan.at(HeadAngles(0.0, 0.0)),
        0.0,
        HeadAngles(math.radians(20.0), 0.0),
        HeadAngles(WALK, 0.0),
        PEAK,
    )
    assert plan is not None
    _, _, v, a, j = sampled(plan, 0.0)
    assert np.max(np.abs(v)) <= PEAK
    assert np.max(np.abs(a)) <= HUMAN_HEAD_PEAK_ACCELERATION * 1.02
    # the jerk steps where the ride begins and ends; away from those steps it is within
    core = np.abs(j)[np.abs(np.diff(j, prepend=j[0])) < 1.0]
    assert np.max(core) <= HUMAN_HEAD_PEAK_JERK * 1.02


def test_turning_round_after_a_walker_keeps_the_head_smooth() -> None:
    """The head pursues a walker leftwards; 0.2 s later they are seen walking back:
    the new plan starts where and as fast as the old one had the head (no step), and
    has the head on their new line within a second."""
    left = pursue(
        GazePlan.at(HeadAngles(math.radians(20.0), 0.0)),
        0.0,
        HeadAngles(math.radians(20.0), 0.0),
        HeadAngles(WALK, 0.0),
        PEAK,
    )
    assert left is not None
    back = walker(24.0, 0.6, -WALK)
    right = pursue(left, 0.6, HeadAngles(back(0.6), 0.0), HeadAngles(-WALK, 0.0), PEAK)
    assert right is not None
    before, after = left.state(0.6), right.state(0.6)
    assert np.allclose(before.positions, after.positions)
    assert np.allclose(before.velocities, after.velocities)
    assert np.allclose(before.accelerations, after.accelerations)
    t, yaw, v, _, _ = sampled(right, 0.6)
    on = [
        float(tk)
        for tk, y, vk in zip(t, yaw, v, strict=True)
        if abs(math.degrees(y - back(float(tk)))) < 0.05 and abs(vk + WALK) < 1e-3
    ]
    assert on, "never on the walker's new line at their speed"
    assert on[0] <= 1.6, f"on their new line only {on[0] - 0.6:.2f} s after they were seen back"
    _, _, _, a, _ = sampled(right, 0.6)
    assert np.max(np.abs(a)) <= HUMAN_HEAD_PEAK_ACCELERATION * 1.02


def test_a_walk_into_the_joint_limit_stops_inside_it() -> None:
    """0.25 rad from the yaw limit at 0.5 rad/s: riding their line for the full
    horizon would cross it; the ride is cut so that the stop ends inside."""
    edge = PEPPER_HEAD.yaw_max
    plan = pursue(
        GazePlan.at(HeadAngles(edge - 0.3, 0.0)),
        0.0,
        HeadAngles(edge - 0.25, 0.0),
        HeadAngles(0.5, 0.0),
        PEAK,
    )
    assert plan is not None
    _, yaw, _, _, _ = sampled(plan, 0.0)
    assert np.max(yaw) <= edge + 1e-9
    assert np.allclose(plan.state(plan.end + 0.1).velocities, 0.0)


def test_a_target_beyond_the_range_is_not_pursued() -> None:
    beyond = HeadAngles(PEPPER_HEAD.yaw_max + 0.1, 0.0)
    assert (
        pursue(GazePlan.at(HeadAngles(0.0, 0.0)), 0.0, beyond, HeadAngles(0.5, 0.0), PEAK) is None
    )


def test_non_finite_input_is_refused() -> None:
    with pytest.raises(ValueError):
        pursue(
            GazePlan.at(HeadAngles(0.0, 0.0)),
            0.0,
            HeadAngles(math.nan, 0.0),
            HeadAngles(0.5, 0.0),
            PEAK,
        )
