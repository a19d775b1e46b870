"""The properties every retargeting law must have, whatever the sequence of new
targets: the commanded head stays within its ranges and under its velocity ceiling,
its velocity never steps (no acceleration beyond the ceiling between samples), and it
ends at rest on the last target. Checked on the positions actually commanded, one per
50 Hz cycle, by finite differences (not the trajectories' own velocity columns), for
both laws: a quintic replanned from the commanded state (``motion.retarget``) and a
minimum-jerk move added to the plan under way (``superposition.GazePlan``)."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from attention_bt.model.geometry import HeadAngles
from attention_bt.model.limits import PEPPER_HEAD
from attention_bt.model.motion import HUMAN_HEAD_PEAK_ACCELERATION, MotionState, retarget
from attention_bt.model.superposition import GazePlan

PEAK = math.radians(200.0)
DT = 0.02  # the control cycle: targets arrive on it, samples are on it

targets = st.builds(
    HeadAngles,
    yaw=st.floats(PEPPER_HEAD.yaw_min, PEPPER_HEAD.yaw_max),
    pitch=st.floats(PEPPER_HEAD.pitch_min, PEPPER_HEAD.pitch_max),
)
retargets = st.lists(st.tuples(st.integers(1, 30), targets), min_size=1, max_size=12)

Plan = list[tuple[int, HeadAngles]]


def by_replanning(start: HeadAngles, plan: Plan) -> np.ndarray:
    """Each new target replaces the trajectory under way, after its number of
    samples, with a quintic from the commanded state."""
    samples = [np.array([start.pitch, start.yaw])]
    trajectory = retarget(MotionState.at_rest(start), plan[0][1], PEAK)
    for after, target in plan[1:]:
        n = min(after, len(trajectory.times))
        samples.extend(trajectory.positions[:n])
        state = trajectory.state_at(n * DT)
        trajectory = retarget(state, target, PEAK)
    samples.extend(trajectory.positions)
    samples.extend([trajectory.positions[-1]] * 2)  # and then it rests there
    return np.array(samples)


def by_superposition(start: HeadAngles, plan: Plan) -> np.ndarray:
    """Each new target adds a move to the plan under way, its number of cycles after
    the one before; the head follows the summed plan."""
    gaze = GazePlan.at(start).retarget(0.0, plan[0][1], PEAK)
    samples = [gaze.evaluate(np.array([0.0]))[0]]
    tick = 0
    for after, target in plan[1:]:
        ticks = np.arange(tick + 1, tick + after + 1, dtype=np.float64) * DT
        samples.append(gaze.evaluate(ticks)[0])
        tick += after
        gaze = gaze.retarget(tick * DT, target, PEAK)
    rest = np.arange(tick + 1, math.ceil(gaze.end / DT) + 5, dtype=np.float64) * DT
    samples.append(gaze.evaluate(rest)[0])
    return np.vstack(samples)


# the law, and how far beyond the acceleration ceiling its finite differences may read
# (the replanning law's samples are its own, up to a cycle off the grid: 15 %)
LAWS: dict[str, tuple[Callable[[HeadAngles, Plan], np.ndarray], float]] = {
    "replanning": (by_replanning, 1.15),
    "superposition": (by_superposition, 1.1),
}


@pytest.mark.parametrize("law", sorted(LAWS))
@settings(max_examples=80, deadline=None)
@given(start=targets, plan=retargets)
def test_any_sequence_of_retargets_stays_within_the_ranges_and_the_velocity_ceiling(
    law: str, start: HeadAngles, plan: Plan
) -> None:
    q = LAWS[law][0](start, plan)
    low = np.array([PEPPER_HEAD.pitch_min, PEPPER_HEAD.yaw_min]) - 1e-9
    high = np.array([PEPPER_HEAD.pitch_max, PEPPER_HEAD.yaw_max]) + 1e-9
    assert np.all((q >= low) & (q <= high))
    v = np.diff(q, axis=0) / DT
    vmax = np.array([min(PEAK, PEPPER_HEAD.pitch_velocity), min(PEAK, PEPPER_HEAD.yaw_velocity)])
    assert np.all(np.abs(v) <= vmax * 1.02 + 1e-6), "faster than the peak velocity"


@pytest.mark.parametrize("law", sorted(LAWS))
@settings(max_examples=80, deadline=None)
@given(start=targets, plan=retargets)
def test_the_velocity_never_steps_when_a_new_target_arrives(
    law: str, start: HeadAngles, plan: Plan
) -> None:
    commanded, slack = LAWS[law]
    v = np.diff(commanded(start, plan), axis=0) / DT
    a = np.abs(np.diff(v, axis=0)) / DT  # a velocity step reads as a huge acceleration
    assert np.all(a <= HUMAN_HEAD_PEAK_ACCELERATION * slack), np.max(a)


@pytest.mark.parametrize("law", sorted(LAWS))
@settings(max_examples=60, deadline=None)
@given(start=targets, plan=retargets)
def test_any_sequence_of_retargets_ends_at_rest_on_the_last_target(
    law: str, start: HeadAngles, plan: Plan
) -> None:
    q = LAWS[law][0](start, plan)
    last = plan[-1][1]
    assert np.allclose(q[-1], [last.pitch, last.yaw], atol=1e-9)
    assert np.allclose(q[-1], q[-3], atol=1e-12), "still moving at the end"
