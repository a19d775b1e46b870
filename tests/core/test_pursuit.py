"""Pursuit: a walker is led, a person standing still is not, however scattered the
sightings of them are (a face dated with 30 ms of jitter while the head turns at
100 deg/s lands up to 3 deg off)."""

from __future__ import annotations

import math

import numpy as np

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
    led = 0
    for seed in range(200):
        track = sightings(0.0, 3.0, seed)
        newest = track.sightings[-1][1]
        predicted = track.predict(0.5)
        assert predicted is not None
        if abs(predicted.yaw - newest) > 1e-12:
            led += 1
    assert led <= 10, f"{led} of 200 static people were led"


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
