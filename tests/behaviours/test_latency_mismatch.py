"""Social mode when the face detector's true latency is not the configured one (0.15 s):
the world reports faces 0 or 0.3 s after their images, the controller keeps its
default. A re-aim computed with the head pose of the wrong moment while the head moves
is contradicted by the next message and puts the gaze into a limit cycle (on 4fcc222:
on the face 2-22 % of the time); the node measures the latency from its own head turns
(:mod:`attention_bt.model.latency`) and dates faces with it. The oracle is the world:
its true delay, its placement of a person (the head at their yaw looks straight at
them), a walker's path.
"""

from __future__ import annotations

import math
import statistics

import py_trees
import pytest

from attention_bt.model.config import AttentionConfig

from .rig import Delays, Rig, deg

PERSON_YAW_DEG = 5.0
WITHIN_DEG = 4.0


def warmed_up(true_face_latency_s: float) -> Rig:
    """Social mode after 6 s with two people standing at +-15 deg: social turns between
    them, and each turn lets the node measure the detector's latency. Then they leave."""
    py_trees.blackboard.Blackboard.clear()  # one tree at a time: each run its own
    rig = Rig.attention(AttentionConfig(), delays=Delays(true_face_latency_s, 0.10, 0.03))
    standing = [rig.world.add_person(15.0, label="ana"), rig.world.add_person(-15.0, label="ben")]
    rig.request("social")
    rig.tick(int(6.0 / 0.05))
    for person in standing:
        rig.world.people.remove(person)
    return rig


@pytest.mark.parametrize("true_face_latency_s", [0.0, 0.15, 0.3])
def test_the_latency_is_measured_from_the_heads_own_turns(true_face_latency_s: float) -> None:
    estimate = warmed_up(true_face_latency_s).robot.sensors.cache.face_latency()
    assert estimate.trusted
    assert estimate.value == pytest.approx(true_face_latency_s, abs=0.03)


@pytest.mark.parametrize("true_face_latency_s", [0.0, 0.15, 0.3])
def test_the_gaze_converges_on_a_still_face_and_holds_it(true_face_latency_s: float) -> None:
    rig = warmed_up(true_face_latency_s)
    rig.world.add_person(PERSON_YAW_DEG, label="cleo")  # a newcomer: the head turns 10 or 20 deg
    errors = []
    for _ in range(int(5.0 / 0.05)):
        rig.tick()
        errors.append(abs(deg(rig.head().yaw) - PERSON_YAW_DEG))
    first = next((i for i, e in enumerate(errors) if e <= WITHIN_DEG), None)
    assert first is not None, f"never within {WITHIN_DEG} deg: closest {min(errors):.1f}"
    assert first * 0.05 <= 1.0, f"reached the face only after {first * 0.05:.2f} s"
    after = errors[first : first + int(4.0 / 0.05)]
    held = sum(e <= WITHIN_DEG for e in after) / len(after)
    assert held >= 0.95, f"on the face {held:.0%} of the 4 s after reaching it"


def walker_lags(true_face_latency_s: float) -> list[float]:
    """After the warm-up (:func:`warmed_up`) a walker crosses at 1 m/s, 2 m away, from
    27 deg right to 45 deg left: the head's yaw error against the world's truth during
    the crossing, after its first second."""
    rig = warmed_up(true_face_latency_s)
    start = rig.robot.clock.now()
    rig.world.add_walker([(start, 2.0, -1.0), (start + 3.0, 2.0, 2.0)], label="walker")
    lags = []
    for k in range(int(3.0 / 0.05)):
        rig.tick()
        t = (k + 1) * 0.05
        truth = math.degrees(math.atan2(-1.0 + t, 2.0))  # where the walker is now
        if t >= 1.0:
            lags.append(abs(deg(rig.head().yaw) - truth))
    return lags


@pytest.mark.parametrize("true_face_latency_s", [0.0, 0.3])
def test_a_walker_is_followed_as_well_as_with_the_latency_known(true_face_latency_s: float) -> None:
    matched = statistics.median(walker_lags(0.15))
    lags = walker_lags(true_face_latency_s)
    median = statistics.median(lags)
    assert median <= matched + 1.0, (
        f"median lag {median:.1f} deg (max {max(lags):.1f}); {matched:.1f} with the latency known"
    )


def test_a_walker_met_before_the_latency_is_measured_is_not_run_away_from() -> None:
    """No warm-up: the first person is a walker crossing at 1 m/s, 2 m away, and back,
    while the faces arrive 0.3 s after their images and the node still dates them
    0.15 s (its estimate is not yet trusted). Each face is then posed with the head of
    the wrong moment, off by 0.15 s times the head's speed, and while the head speeds
    up that error grows with it: a head that caught up onto the walk within 0.1 s fed
    back 1.5 times what it corrected and ran away to the joint limit within 2 s."""
    py_trees.blackboard.Blackboard.clear()
    rig = Rig.attention(AttentionConfig(), delays=Delays(0.3, 0.10, 0.03))
    start = rig.robot.clock.now()
    path = [(start + 2.4 * k, 2.0, -1.2 if k % 2 == 0 else 1.2) for k in range(4)]
    rig.world.add_walker(path, label="walker")
    rig.request("social")
    errors = []
    for k in range(int(7.0 / 0.05)):
        rig.tick()
        t = (k + 1) * 0.05
        leg = t % 4.8
        y = -1.2 + leg if leg < 2.4 else 3.6 - leg
        truth = math.degrees(math.atan2(y, 2.0))  # where the walker is now
        if t >= 1.5:
            errors.append(abs(deg(rig.head().yaw) - truth))
    assert max(errors) <= 30.0, f"the head strayed {max(errors):.0f} deg from the walker"
    assert statistics.median(errors) <= 5.0, f"median {statistics.median(errors):.1f} deg"
