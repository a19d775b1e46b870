"""The face latency measured from the head's own turns: a person standing still stays
put in the room, so a candidate latency that makes their sightings agree is the true
one. The sightings are made here by hand from a head turn and a true latency."""

from __future__ import annotations

import math
from collections.abc import Callable

import pytest

from attention_bt.model.capture import SensorCache
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles
from attention_bt.model.latency import LatencyEstimator, agree
from attention_bt.model.percepts import Face

CAMERA = AttentionConfig().camera_spec()
D = math.radians


def turning_head(t: float, start: float = 1.0) -> float:
    """Head yaw (rad) turning from 0 to 20 deg over 0.4 s from ``start`` (a smooth
    minimum-jerk profile), then back 0.6 s later, and so on every 2 s."""
    phase = (t - start) % 2.0

    def profile(u: float) -> float:
        u = min(max(u, 0.0), 1.0)
        return 10 * u**3 - 15 * u**4 + 6 * u**5

    if phase < 1.0:
        return D(20.0) * profile(phase / 0.4)
    return D(20.0) * (1.0 - profile((phase - 1.0) / 0.4))


def pixel_of(offset: float) -> float:
    """The pixel column at which a face ``offset`` rad left of the camera axis appears
    (the pinhole the node assumes, so only the latency is unknown)."""
    lo, hi = 0.0, float(CAMERA.width)
    for _ in range(60):  # yaw_of decreases with x: bisect for the column
        mid = (lo + hi) / 2
        if CAMERA.yaw_of(mid) > offset:
            lo = mid
        else:
            hi = mid
    return (lo + hi) / 2


def standing(yaw: float) -> Callable[[float], float]:
    return lambda t: yaw


def walking_to_and_fro(t: float) -> float:
    """A person's world yaw (rad) walking at 25 deg/s from -25 to +25 deg and back, and
    so on (turning round every 2 s, at once)."""
    phase = t % 4.0
    return D(-25.0 + 25.0 * phase) if phase < 2.0 else D(25.0 - 25.0 * (phase - 2.0))


def run(
    true_latency: float,
    person: Callable[[float], float] | None = None,
    seconds: float = 8.0,
) -> LatencyEstimator:
    """Face messages at 10 Hz, each of the image taken ``true_latency`` before, of a
    person whose world yaw is ``person(t)`` (standing at 12 deg unless given), while the
    head turns as :func:`turning_head`."""
    person = person or standing(D(12.0))
    estimator = LatencyEstimator(configured=0.15, camera=CAMERA)
    t = 0.5
    while t < seconds:
        capture = t - true_latency
        offset = person(capture) - turning_head(capture)
        estimator.observe(t, [("ana", pixel_of(offset))], turning_head)
        t += 0.1
    return estimator


@pytest.mark.parametrize("true_latency", [0.0, 0.1, 0.25])
def test_the_latency_is_measured_from_the_heads_turns(true_latency: float) -> None:
    estimate = run(true_latency).estimate
    assert estimate.trusted
    assert estimate.value == pytest.approx(true_latency, abs=0.02)


@pytest.mark.parametrize("true_latency", [0.0, 0.15, 0.3])
def test_a_person_walking_past_measures_it_too(true_latency: float) -> None:
    # the head's turns do not follow the walker: its accelerations tell latencies apart
    estimator = run(true_latency, person=walking_to_and_fro, seconds=12.0)
    assert estimator.estimate.trusted
    assert estimator.estimate.value == pytest.approx(true_latency, abs=0.02)
    # a window in which they turned round fits no line: measured not at all, or a
    # little off (a turn at the window's edge bends the path less than MAX_BEND)
    assert all(m == pytest.approx(true_latency, abs=0.06) for m in estimator.measured)


def test_until_enough_turns_agree_the_configured_latency_is_used() -> None:
    estimate = run(0.0, seconds=1.6).estimate  # one turn only
    assert not estimate.trusted
    assert estimate.value == 0.15


def test_two_turns_that_agree_are_trusted_before_a_third() -> None:
    estimate = run(0.0, seconds=2.6).estimate  # the turn out and the turn back
    assert estimate.measurements == 2
    assert estimate.trusted
    assert estimate.value == pytest.approx(0.0, abs=0.02)


def test_measurements_that_scatter_are_not_trusted() -> None:
    # windows in which the head followed a walker: 0.12-0.32 s for a true 0.15 s
    assert not agree([0.30, 0.28, 0.13, 0.12, 0.32, 0.19])
    # people standing still, with the detector's 30 ms jitter
    assert agree([0.13, 0.17, 0.13, 0.13, 0.12, 0.15])
    assert agree([0.02, 0.05]) and not agree([0.02, 0.12]) and not agree([0.1])


def test_a_still_head_measures_nothing() -> None:
    estimator = LatencyEstimator(configured=0.15, camera=CAMERA)
    for k in range(80):
        estimator.observe(0.1 * k, [("ana", pixel_of(D(5.0)))], lambda t: 0.0)
    assert estimator.estimate.measurements == 0


def test_sightings_that_agree_with_no_latency_measure_nothing() -> None:
    estimator = LatencyEstimator(configured=0.15, camera=CAMERA)
    for k in range(80):  # the face jumps about the image: no latency explains it
        t = 0.5 + 0.1 * k
        offset = D(12.0) - turning_head(t) + D(6.0) * math.sin(7.3 * k)
        estimator.observe(t, [("ana", pixel_of(offset))], turning_head)
    estimate = estimator.estimate  # a window may agree by chance; never enough of them
    assert not estimate.trusted
    assert estimate.value == 0.15


def test_the_sensor_cache_dates_faces_with_the_measured_latency() -> None:
    true_latency = 0.0
    cache = SensorCache(face_latency_s=0.15, camera=CAMERA)
    t = 0.0
    while t < 8.0:
        cache.put_joints(HeadAngles(turning_head(t), 0.0), now=t)
        if round(t * 50) % 5 == 0 and t >= 0.5:  # a face message every 0.1 s
            offset = D(12.0) - turning_head(t - true_latency)
            frame = cache.put_faces((Face(1, pixel_of(offset), 240.0, 1.5, False, "ana"),), now=t)
        t = round(t + 0.02, 2)
    assert cache.face_latency().trusted
    assert frame.stamp == pytest.approx(8.0 - 0.1 + 0.0, abs=0.03)
