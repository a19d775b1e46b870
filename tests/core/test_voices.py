"""Voices heard in the room: when each one began, by its own direction."""

from __future__ import annotations

import math

from attention_bt.model.voices import SILENCE_S, VoiceTrack

SPREAD = math.radians(25.0)
BEN, CAI = math.radians(30.0), math.radians(-30.0)


def heard(track: VoiceTrack, yaw: float, start: float, seconds: float) -> None:
    """Readings from ``yaw`` at 10 Hz from ``start`` for ``seconds``."""
    for k in range(round(seconds * 10)):
        track.add(start + 0.1 * k, yaw)


def test_a_second_voice_that_starts_while_the_first_talks_has_its_own_onset() -> None:
    track = VoiceTrack()
    heard(track, BEN, 10.0, 0.5)  # ben from 10.0 s to 10.4 s
    heard(track, CAI, 10.5, 1.0)  # cai from 10.5 s, no silence between them
    assert track.onset(11.0, CAI, SPREAD) == 10.5
    assert track.onset(11.0, BEN, SPREAD) == 10.0  # ben's still counts as his


def test_a_voice_after_a_second_of_silence_from_there_is_a_new_one() -> None:
    track = VoiceTrack()
    heard(track, BEN, 10.0, 0.5)
    assert track.onset(10.4 + SILENCE_S + 0.01, BEN, SPREAD) is None  # his voice ended
    heard(track, BEN, 12.0, 0.3)
    assert track.onset(12.3, BEN, SPREAD) == 12.0


def test_noisy_readings_of_one_voice_keep_one_onset() -> None:
    track = VoiceTrack()
    for k, noise_deg in enumerate((0.0, 15.0, -12.0, 8.0, -18.0)):  # a localiser's scatter
        track.add(20.0 + 0.2 * k, BEN + math.radians(noise_deg))
    last = BEN + math.radians(-18.0)
    assert track.onset(20.9, last, SPREAD) == 20.0
