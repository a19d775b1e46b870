"""A voice that persists: several readings of one direction, smoothed.

One concept: one sound direction is a guess (Pepper's localisation is good to about
±20°, and a door slams once); a voice is someone talking: several readings within a
short window, from about one direction. :class:`VoiceTrack` keeps the recent readings
(world frame, capture times) and says whether they make a persisting voice, and
where: their circular mean, which averages the localiser's noise away.

Angles in radians (world / odometry frame, yaw positive LEFT), times in seconds.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

from attention_bt.model.geometry import wrap_angle

SILENCE_S = 1.0
"""A reading after this much silence starts a new voice."""


@dataclass
class VoiceTrack:
    """The sound directions heard lately."""

    readings: deque[tuple[float, float]] = field(default_factory=lambda: deque(maxlen=64))

    def add(self, stamp: float, world_yaw: float) -> None:
        """A reading heard at ``stamp``; one older than the newest (or equal) is ignored."""
        if not (math.isfinite(stamp) and math.isfinite(world_yaw)):
            return
        if self.readings and stamp <= self.readings[-1][0]:
            return
        self.readings.append((stamp, wrap_angle(world_yaw)))

    def persisting(self, now: float, count: int, window_s: float, spread: float) -> float | None:
        """The smoothed direction of a voice heard ``count`` times or more within the
        last ``window_s`` seconds, every reading within ``spread`` of their mean; None
        if there is no such voice (too few readings, or from all over)."""
        recent = [yaw for stamp, yaw in self.readings if now - stamp <= window_s]
        if len(recent) < count or not recent:
            return None
        mean = math.atan2(sum(math.sin(y) for y in recent), sum(math.cos(y) for y in recent))
        if any(abs(wrap_angle(y - mean)) > spread for y in recent):
            return None
        return mean

    def around(self, world_yaw: float, since: float, spread: float) -> float:
        """The circular mean of the readings since ``since`` within ``spread`` of
        ``world_yaw`` (a reading just heard: it counts itself), ``world_yaw`` if none:
        where a voice is, with the localiser's scatter averaged away, while a voice
        from elsewhere (beyond ``spread``) is not mixed in."""
        near = [
            yaw
            for stamp, yaw in self.readings
            if stamp >= since and abs(wrap_angle(yaw - world_yaw)) <= spread
        ]
        if not near:
            return wrap_angle(world_yaw)
        return math.atan2(sum(math.sin(y) for y in near), sum(math.cos(y) for y in near))

    def onset(self, now: float, world_yaw: float, spread: float) -> float | None:
        """When the voice from ``world_yaw`` began: the first of the readings within
        ``spread`` of it that no :data:`SILENCE_S` of silence separates from the newest;
        None if none of them came in the last :data:`SILENCE_S` (that voice has ended).
        Only readings from about there count, so a second voice that starts elsewhere
        while the first still talks has an onset of its own."""
        near = [stamp for stamp, yaw in self.readings if abs(wrap_angle(yaw - world_yaw)) <= spread]
        if not near or now - near[-1] > SILENCE_S:
            return None
        begun = near[-1]
        for stamp in reversed(near[:-1]):
            if begun - stamp >= SILENCE_S:
                break
            begun = stamp
        return begun
