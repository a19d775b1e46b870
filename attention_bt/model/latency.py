"""A perception latency estimated from the robot's own motion.

One concept: a face detector's latency (image to message) depends on the machine, the
image and the number of faces, and the configured ``faceDetectionLatency`` is a guess.
Every face message is dated by its arrival less the latency and posed with the head of
that moment, so a latency 0.15 s off places a face 15° off while the head turns at
100°/s, and the gaze re-aims from that into a limit cycle.

The robot's own head turns measure the latency: a person standing still stays put in
the room while the head turns, so the image shift of their face mirrors the head's
turn, delayed by the detector. For a candidate latency ``L``, each sighting's room
direction is the head's yaw at ``arrival - L`` plus the face's offset in the image;
the true ``L`` makes the sightings of one face agree (their spread is least). Each head
turn of at least :data:`MIN_TURN` seen in :data:`MIN_SIGHTINGS` messages of one face
gives one measurement (every face in view counts); the estimate is the median of the
last :data:`MEASUREMENTS_KEPT`, and the configured value until
:data:`MEASUREMENTS_TO_TRUST` are made or two agree to within :data:`AGREE_S`. A
person walking during the turn biases one measurement; the median keeps such outliers
out.

Times in seconds of the injected clock, angles in radians.
"""

from __future__ import annotations

import math
import statistics
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field

from attention_bt.model.geometry import CameraSpec, wrap_angle

CANDIDATES_S: tuple[float, ...] = tuple(round(0.01 * k, 2) for k in range(0, 51))
"""The latencies tried: 0 to 0.5 s in 10 ms steps."""

WINDOW_S = 0.6
"""The sightings of one face compared: those that arrived within this much of the
newest one (a head turn and the detector's latency)."""

MIN_TURN = math.radians(8.0)
"""The head must turn at least this much across the window's candidate moments for the
sightings to tell latencies apart (a still head gives the same place for every one),
and the face must cross this much of the image: while the head follows someone who
walks, their face stays in one place of the image and the person moves with the head
(such windows biased the latency by 0.06-0.09 s, and the pursuit lagged twice as far)."""

MIN_SIGHTINGS = 4
"""Messages showing the face in the window."""

MAX_SPREAD = math.radians(2.0)
"""A measurement counts only if its best latency makes the sightings agree to within
this (rms): a face that moved on its own, or one mislabelled, agrees with no latency."""

DISTINCT = math.radians(0.5)
"""The worst candidate must spread the sightings at least twice as much as the best,
and this much more: otherwise the turn does not tell the latencies apart."""

MAX_DRIFT = math.radians(1.0)
"""rad/s: posed with the best latency, a face whose sightings still drift this fast
(a least-squares line over the window) is someone walking, and the measurement is not
made: a walker followed by the head biased it by 0.06 s (0.21 s measured, 0.15 true),
and the pursuit lagged twice as far."""

MEASUREMENTS_KEPT = 9
MEASUREMENTS_TO_TRUST = 3
AGREE_S = 0.05
"""Measurements agree when within this (two of them) or when their median absolute
deviation is (three or more): :func:`agree`. Two are trusted before a third (their
mean): the first seconds of a session, the latency still unknown, are the ones it
costs."""

HeadYawAt = Callable[[float], float | None]
"""The head's yaw (rad) at a clock time; None where the joint history does not reach."""


@dataclass(frozen=True)
class Sighting:
    arrival: float
    label: str
    offset: float  # yaw of the face in the image, relative to the camera axis (rad)


@dataclass
class LatencyEstimate:
    """The estimate and what it rests on."""

    value: float
    measurements: int
    spread: float | None = None  # rms agreement of the last measurement (rad)

    trusted: bool = False
    """Measured (enough head turns agree), not the configured guess."""


@dataclass
class LatencyEstimator:
    """Measures a detector's latency from face messages and the head's yaw history."""

    configured: float
    camera: CameraSpec
    yaw_offset: float = 0.0  # the calibration constant added to pixel-derived yaw
    sightings: deque[Sighting] = field(default_factory=lambda: deque(maxlen=64))
    measured: deque[float] = field(default_factory=lambda: deque(maxlen=MEASUREMENTS_KEPT))
    last_spread: float | None = None
    _last_measured_at: float = -math.inf

    @property
    def estimate(self) -> LatencyEstimate:
        """The median of the measurements once they agree (:func:`agree`), else the
        configured latency."""
        n = len(self.measured)
        if not agree(list(self.measured)):
            return LatencyEstimate(self.configured, n, self.last_spread)
        return LatencyEstimate(statistics.median(self.measured), n, self.last_spread, True)

    def forget(self) -> None:
        """The clock jumped: the sightings are not of now (the measurements stay)."""
        self.sightings.clear()
        self._last_measured_at = -math.inf

    def observe(
        self, arrival: float, faces: list[tuple[str, float]], head_yaw_at: HeadYawAt
    ) -> None:
        """A face message that arrived at ``arrival``: its labelled faces as (label,
        pixel x). Measures once the window holds a head turn with one face in it."""
        for label, x in faces:
            if label and math.isfinite(x):
                offset = self.camera.yaw_of(float(x)) + self.yaw_offset
                self.sightings.append(Sighting(arrival, label, offset))
        while self.sightings and self.sightings[0].arrival < arrival - WINDOW_S:
            self.sightings.popleft()
        if arrival - self._last_measured_at < WINDOW_S:
            return  # one measurement per window: the same turn is not counted twice
        best = self._measure(head_yaw_at)
        if best is not None:
            self.measured.append(best)
            self._last_measured_at = arrival

    def _measure(self, head_yaw_at: HeadYawAt) -> float | None:
        by_label: dict[str, list[Sighting]] = {}
        for s in self.sightings:
            by_label.setdefault(s.label, []).append(s)
        groups = [g for g in by_label.values() if len(g) >= MIN_SIGHTINGS]
        if not groups:
            return None
        costs: list[tuple[float, float]] = []
        for latency in CANDIDATES_S:
            cost = _misfit(groups, latency, head_yaw_at)
            if cost is not None:
                costs.append((cost, latency))
        if len(costs) < 3:
            return None
        rms, latency = min(costs)
        self.last_spread = rms
        if rms > MAX_SPREAD or max(costs)[0] < 2.0 * rms + DISTINCT:
            return None  # the sightings agree with no latency, or with all alike
        if _drift(groups, latency, head_yaw_at) > MAX_DRIFT:
            return None  # someone walked: no latency makes them stand still
        if max(max(s.offset for s in g) - min(s.offset for s in g) for g in groups) < MIN_TURN:
            return None  # the face stayed in one place of the image: the head followed it
        return latency


def _misfit(groups: list[list[Sighting]], latency: float, head_yaw_at: HeadYawAt) -> float | None:
    """How far the sightings, posed with the head at ``arrival - latency``, are from
    agreeing that each face stood still in the room: the rms distance of each sighting
    from its face's mean place, over every face. None when the head did not turn
    :data:`MIN_TURN` over any face's sightings there (nothing to tell latencies by)."""
    squares, count, turned = 0.0, 0, False
    for group in groups:
        heads = [head_yaw_at(s.arrival - latency) for s in group]
        if any(h is None for h in heads):
            return None
        yaws = [h for h in heads if h is not None]
        turned = turned or max(yaws) - min(yaws) >= MIN_TURN
        places = [y + s.offset for y, s in zip(yaws, group, strict=True)]
        mean = math.atan2(sum(math.sin(p) for p in places), sum(math.cos(p) for p in places))
        squares += sum(wrap_angle(p - mean) ** 2 for p in places)
        count += len(places)
    if not turned or count == 0:
        return None
    return math.sqrt(squares / count)


def _drift(groups: list[list[Sighting]], latency: float, head_yaw_at: HeadYawAt) -> float:
    """The fastest any face's sightings move in the room (rad/s, a least-squares line
    over their arrival times), posed with the head at ``arrival - latency``."""
    fastest = 0.0
    for group in groups:
        heads = [head_yaw_at(s.arrival - latency) for s in group]
        if any(h is None for h in heads) or len(group) < 2:
            continue
        t0 = group[0].arrival
        ts = [s.arrival - t0 for s in group]
        ref = (heads[0] or 0.0) + group[0].offset
        places = [
            wrap_angle((h or 0.0) + s.offset - ref) for h, s in zip(heads, group, strict=True)
        ]
        mt, mp = sum(ts) / len(ts), sum(places) / len(places)
        stt = sum((t - mt) ** 2 for t in ts)
        if stt > 0.0:
            slope = sum((t - mt) * (p - mp) for t, p in zip(ts, places, strict=True)) / stt
            fastest = max(fastest, abs(slope))
    return fastest


def agree(measured: list[float]) -> bool:
    """Whether measurements can be trusted: two within :data:`AGREE_S` of each other,
    or :data:`MEASUREMENTS_TO_TRUST` or more whose median absolute deviation is within
    it. Measurements of people standing still agree to 0.01-0.02 s; windows in which
    the head followed someone walking scatter by 0.1 s and more (0.12-0.32 s measured
    against 0.15 s true), and are left untrusted rather than averaged."""
    if len(measured) == 2:
        return abs(measured[0] - measured[1]) <= AGREE_S
    if len(measured) < MEASUREMENTS_TO_TRUST:
        return False
    mid = statistics.median(measured)
    return statistics.median(abs(m - mid) for m in measured) <= AGREE_S
