"""Pursuit: a walker is led, a person standing still is not, however scattered the
sightings of them are (a face dated with 30 ms of jitter while the head turns at
100 deg/s lands up to 3 deg off)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from attention_bt.model.geometry import WorldAngles
from attention_bt.model.pursuit import LEAD_S, Track


def sightings(speed_dps: float, scatter_deg: float, seed: int) -> Track:
    """Sightings at 10 Hz for half a second of a person at 10 deg moving at
    ``speed_dps``, each off by up to ``scatter_deg`` (uniform)."""
    rng = np.random.default_rng(seed)
    track = Track()
    for k in range(6):
        t = 0.1 * k
        yaw = 10.0 + speed_dps * t + rng.uniform(-scatter_deg, scatter_deg)
        track.add(t, WorldAngles(math.radians(yaw), 0.0))
    return track


def test_a_person_standing_still_is_not_led_however_scattered_the_sightings() -> None:
    """Standing at 10 deg, each sighting up to 3 deg off: the aim is led off (beyond
    the scatter, by a velocity read into the scatter) for few of them, and is nearer
    the person than the newest sighting alone, which sent the head a few degrees back
    and forth."""
    aim_errors, newest_errors = [], []
    for seed in range(200):
        track = sightings(0.0, 3.0, seed)
        predicted = track.predict(0.5)
        assert predicted is not None
        aim_errors.append(abs(math.degrees(predicted.yaw) - 10.0))
        newest_errors.append(abs(math.degrees(track.sightings[-1][1]) - 10.0))
    led = sum(1 for e in aim_errors if e > 3.0)
    assert led <= 10, f"{led} of 200 static people were led"
    assert np.median(aim_errors) < 0.6 * np.median(newest_errors)


def test_a_walker_is_led_to_where_they_are_now() -> None:
    """29 deg/s (1 m/s at 2 m), the same scatter: the prediction for 0.1 s after the
    last sighting is within a few degrees of where they really are then."""
    errors = []
    for seed in range(50):
        track = sightings(29.0, 3.0, seed)
        predicted = track.predict(0.5)
        assert predicted is not None
        truth = 10.0 + 29.0 * (0.5 + LEAD_S)
        errors.append(abs(math.degrees(predicted.yaw) - truth))
    assert np.median(errors) < 2.0
    assert max(errors) < 6.0


def test_exact_sightings_of_a_slow_walker_are_led() -> None:
    """No scatter at all: a slope above the still speed is significant however small
    the standard error (here zero)."""
    track = sightings(6.0, 0.0, 0)
    predicted = track.predict(0.5)
    assert predicted is not None
    assert abs(math.degrees(predicted.yaw) - (10.0 + 6.0 * (0.5 + LEAD_S))) < 1e-9


def test_a_sighting_only_a_jump_could_reach_starts_the_track_afresh() -> None:
    """A face 24 deg from the last one 0.1 s later (240 deg/s) is not someone walking:
    it is not led, and the next sightings of a person standing there are not either."""
    track = sightings(29.0, 0.0, 0)  # a walker, led
    walker_led = track.predict(0.5)
    assert walker_led is not None and walker_led.yaw > track.sightings[-1][1]
    jumped = math.radians(10.0 + 29.0 * 0.5 + 24.0)
    for k in range(3):
        track.add(0.6 + 0.1 * k, WorldAngles(jumped, 0.0))
    predicted = track.predict(0.9)
    assert predicted is not None
    assert math.degrees(predicted.yaw) == pytest.approx(math.degrees(jumped), abs=1e-9)
    assert len(track.sightings) == 3  # the walker's sightings are gone


def test_sightings_a_walker_can_reach_stay_on_the_track() -> None:
    track = sightings(29.0, 0.0, 0)
    track.add(1.0, WorldAngles(math.radians(10.0 + 29.0 * 1.0), 0.0))  # after a dropout
    assert len(track.sightings) == 7


def test_a_walker_seen_while_the_head_catches_up_stays_on_the_track() -> None:
    """Walking at 29 deg/s; the next image is taken while the head turns at 200 deg/s
    to catch up, so its 60 ms of dating error may place the face 12 deg off: 12 deg
    ahead of the walk here (149 deg/s from the last sighting; a walker's 86 deg/s,
    over the 0.1 s between the stamps and the 60 ms they may be off, reaches 13.7
    deg). Within that slack it is the same walker, still led; without it, a jump."""
    for slack, kept in ((math.radians(200.0 * 0.06), True), (0.0, False)):
        track = sightings(29.0, 0.0, 0)
        off = math.radians(10.0 + 29.0 * 0.6 + 12.0)
        track.add(0.6, WorldAngles(off, 0.0), slack)
        assert (len(track.sightings) == 7) is kept
        velocity = track.velocity()
        assert (velocity is not None and velocity.yaw > 0.0) is kept


def test_two_images_dated_close_together_are_not_a_jump() -> None:
    """A walker at 29 deg/s. The image taken 0.1 s after the last one came out of the
    detector early and the last one late, so by their stamps they are 13 ms apart:
    2.9 deg in 13 ms reads as 220 deg/s, but the time between two stamps can be
    ``DATING_ERROR_S`` longer than they say. It is the same walker, still led (the
    track started afresh, and the head went on with no velocity)."""
    track = sightings(29.0, 0.0, 0)  # t = 0 .. 0.5
    track.add(0.513, WorldAngles(math.radians(10.0 + 29.0 * 0.6), 0.0))
    assert len(track.sightings) == 7
    velocity = track.velocity()
    assert velocity is not None and math.degrees(velocity.yaw) > 20.0


def test_a_walker_who_turns_round_after_a_second_is_led_back_after_two_images() -> None:
    """Left at 29 deg/s for a second, seen exactly at 10 Hz, then back the same way:
    after the second image of the way back, the turn and those two images (taken 0.1 s
    apart, spanning 0.2 s less a rounding error) give the new direction (a fit that
    wanted a full 0.2 s waited one more image, and the head went on without a
    velocity)."""
    track = Track()
    for k in range(11):
        track.add(0.1 * k, WorldAngles(math.radians(10.0 + 2.9 * k), 0.0))
    top = 10.0 + 2.9 * 10
    for k in (1, 2):
        track.add(1.0 + 0.1 * k, WorldAngles(math.radians(top - 2.9 * k), 0.0))
    velocity = track.velocity()
    assert velocity is not None
    assert math.degrees(velocity.yaw) == pytest.approx(-29.0, abs=3.0)


def test_a_walker_who_turns_round_is_led_the_new_way_after_three_sightings() -> None:
    """Left at 29 deg/s for half a second, then back the same way, seen exactly at
    10 Hz: three sightings after the turn, the track has the new direction (the half
    second before the turn, kept in the fit, held it at about no velocity)."""
    track = Track()
    for k in range(6):
        track.add(0.1 * k, WorldAngles(math.radians(10.0 + 2.9 * k), 0.0))
    top = 10.0 + 2.9 * 5
    for k in range(1, 4):
        track.add(0.5 + 0.1 * k, WorldAngles(math.radians(top - 2.9 * k), 0.0))
    velocity = track.velocity()
    assert velocity is not None
    assert math.degrees(velocity.yaw) == pytest.approx(-29.0, abs=3.0)


def test_sightings_taken_while_the_head_swung_weigh_less_than_steady_ones() -> None:
    """A walker at 29 deg/s, seen five times while the head followed smoothly, then
    twice while it swung at 150 deg/s: those two images were dated 40 ms off, which at
    that speed placed the face 6 deg behind where it was. Weighed by their dating
    error (the slack: 60 ms times the head's speed), they barely move the fitted walk;
    taken as exact, they bring its speed down to 15 deg/s and the head falls behind."""
    swing = math.radians(150.0 * 0.06)
    for slack, within in ((swing, 3.0), (0.0, None)):
        track = sightings(29.0, 0.0, 0)  # t = 0 .. 0.5
        for t in (0.6, 0.7):
            track.add(t, WorldAngles(math.radians(10.0 + 29.0 * t - 6.0), 0.0), slack)
        velocity = track.velocity()
        assert velocity is not None
        speed = math.degrees(velocity.yaw)
        if within is None:
            assert speed < 29.0 - 2 * 3.0, "exact sightings bend the walk"
        else:
            assert speed == pytest.approx(29.0, abs=within)


def test_a_swing_dated_a_little_wrong_does_not_make_a_still_person_walk() -> None:
    """Cid stands at -29 deg. The head swung to him at up to 150 deg/s, and the three
    images taken on the way, each dated 20-50 ms off, place him 8, 5 and 2 deg to
    his left: on a line, as if he walked at 30 deg/s (their slack: 9 deg). One image
    with the head at rest puts him where he is. The line has no residual to speak of,
    but its slope is within what the swing's images allow, and he is not led (he was
    "led" 35 deg past himself)."""
    swing = math.radians(150.0 * 0.06)
    track = Track()
    for t, off in ((0.1, 8.0), (0.2, 5.0), (0.3, 2.0)):
        track.add(t, WorldAngles(math.radians(-29.0 + off), 0.0), swing)
    track.add(0.4, WorldAngles(math.radians(-29.0), 0.0))
    velocity = track.velocity()
    assert velocity is not None and velocity.yaw == 0.0
    predicted = track.predict(0.75)
    assert predicted is not None
    assert math.degrees(predicted.yaw) == pytest.approx(-29.0, abs=1.0)


def test_a_steady_walker_is_pursued_at_their_speed() -> None:
    """29 deg/s seen at 10 Hz, each sighting up to 1 deg off: the head may move with
    them, at their speed."""
    for seed in range(20):
        rate = sightings(29.0, 1.0, seed).pursuit_rate()
        assert rate is not None, f"seed {seed}: a steady walk not pursued"
        assert math.degrees(rate.yaw) == pytest.approx(29.0, abs=4.0)


def test_a_face_that_jumped_between_messages_is_not_pursued() -> None:
    """Someone at 15 deg for half a second, then (another person the detector's tracker
    took for them) at 5 deg: a step, within a walker's reach of the last sighting, but
    on no line: the head is not moved with it, though it leads the step."""
    track = Track()
    for k in range(6):
        track.add(0.1 * k, WorldAngles(math.radians(15.0), 0.0))
    for k in range(6, 8):
        track.add(0.1 * k, WorldAngles(math.radians(5.0), 0.0))
    velocity = track.velocity()
    assert velocity is not None and velocity.yaw < 0.0  # read as moving
    assert track.pursuit_rate() is None


def test_a_walker_seen_again_after_a_gap_keeps_their_speed() -> None:
    """A walker at 29 deg/s seen at 10 Hz, then missed for 0.45 s (four messages in a
    row): the first sighting after the gap still fits their walk, and the head keeps
    moving with them instead of being sent to where that image saw them."""
    track = Track()
    times = [0.1 * k for k in range(6)] + [0.95]
    for t in times:
        track.add(t, WorldAngles(math.radians(10.0 + 29.0 * t), 0.0))
    rate = track.pursuit_rate()
    assert rate is not None
    assert math.degrees(rate.yaw) == pytest.approx(29.0, abs=1.0)
