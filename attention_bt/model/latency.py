"""A perception latency estimated from the robot's own motion.

One concept: a face detector's latency (image to message) depends on the machine, the
image and the number of faces, and the configured ``faceDetectionLatency`` is a guess.
Every face message is dated by its arrival less the latency and posed with the head of
that moment, so a latency 0.15 s off places a face 15° off while the head turns at
100°/s, and the gaze re-aims from that into a limit cycle.

The robot's own head turns measure the latency: a person standing still stays put in
the room while the head turns, and one walking past keeps their pace over half a
second, so the image shift of their face mirrors the head's turn, delayed by the
detector, plus a steady drift of their own. For a candidate latency ``L``, each
sighting's room direction is the head's yaw at ``arrival - L`` plus the face's offset
in the image; the true ``L`` makes the sightings of one face lie on a line over time
(a flat one for someone standing): the residual of that line is least. The head's
accelerations tell the candidates apart; a head that turns steadily with a walker (or
not at all) does not, and measures nothing. Each window of :data:`WINDOW_S` in which
the head turned at least :data:`MIN_TURN`, seen in :data:`MIN_SIGHTINGS` messages of
one face, gives one measurement (every face in view counts); the estimate is the
median of the last :data:`MEASUREMENTS_KEPT`, and the configured value until
:data:`MEASUREMENTS_TO_TRUST` are made or two agree to within :data:`AGREE_S`. A
person who turns round fits no line (:data:`MAX_BEND`); the median keeps what such a
window still biases out.

Times in seconds of the injected clock, angles in radians.
"""

from __future__ import annotations

import math
import statistics
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from attention_bt.model.geometry import CameraSpec, wrap_angle

CANDIDATES_S: tuple[float, ...] = tuple(round(0.01 * k, 2) for k in range(0, 51))
"""The latencies tried: 0 to 0.5 s in 10 ms steps."""

WINDOW_S = 0.6
"""The sightings of one face compared: those that arrived within this much of the
newest one (a head turn and the detector's latency)."""

MIN_TURN = math.radians(8.0)
"""The head must turn at least this much across the best candidate's moments for the
sightings to tell latencies apart (a still head poses the face alike for every one;
a window whose head moved only for the longest candidates once measured 0.45 s for a
true 0)."""

MIN_SIGHTINGS = 4
"""Messages showing the face in the window."""

MAX_SPREAD = math.radians(2.0)
"""A measurement counts only if its best latency puts the sightings on their line to
within this (rms): a face that jumped about, or one mislabelled, fits no latency."""

DISTINCT = math.radians(0.5)
"""The worst candidate must spread the sightings at least twice as much as the best,
and this much more: otherwise the turn does not tell the latencies apart."""

MAX_BEND = math.radians(1.0)
"""Posed with the best latency, a face whose path bends more than this over the window
(:func:`_bend`) is someone turning round, and the measurement is not made: a walker
turning back at the end of their crossing measured 0.38-0.50 s for a true 0.15 s. A
person walking straight past at 2 m bends less than half this."""

MEASUREMENTS_KEPT = 9
MEASUREMENTS_TO_TRUST = 3
AGREE_S = 0.05
"""Measurements agree when within this (two of them) or when their median absolute
deviation is (three or more): :func:`agree`. Two are trusted before a third (their
mean): the first seconds of a session, the latency still unknown, are the ones it
costs."""

HeadYawAt = Callable[[float], float | None]
"""The head's yaw (rad) at a clock time; None where the joint history does not reach."""
HeadYawsAt = Callable[[np.ndarray], np.ndarray]
"""The same for many times at once: NaN where the joint history does not reach."""
HeadYawRange = Callable[[float, float], float | None]
"""How far the head's yaw ranged between two clock times (rad; None: no reading)."""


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
        self,
        arrival: float,
        faces: list[tuple[str, float]],
        head_yaw_at: HeadYawAt,
        head_yaws_at: HeadYawsAt | None = None,
        head_yaw_range: HeadYawRange | None = None,
    ) -> None:
        """A face message that arrived at ``arrival``: its labelled faces as (label,
        pixel x). Measures once the window holds a head turn with one face in it.
        ``head_yaws_at``, if given, answers as ``head_yaw_at`` for many times at once
        (the search asks for hundreds); ``head_yaw_range``, if given, says how far the
        head turned over a span, so that a window in which it stayed still (most of
        them) is passed over before the search."""
        for label, x in faces:
            if label and math.isfinite(x):
                offset = self.camera.yaw_of(float(x)) + self.yaw_offset
                self.sightings.append(Sighting(arrival, label, offset))
        while self.sightings and self.sightings[0].arrival < arrival - WINDOW_S:
            self.sightings.popleft()
        if arrival - self._last_measured_at < WINDOW_S:
            return  # one measurement per window: the same turn is not counted twice
        best = self._measure(head_yaw_at, head_yaws_at, head_yaw_range)
        if best is not None:
            self.measured.append(best)
            self._last_measured_at = arrival

    def _measure(
        self,
        head_yaw_at: HeadYawAt,
        head_yaws_at: HeadYawsAt | None,
        head_yaw_range: HeadYawRange | None,
    ) -> float | None:
        by_label: dict[str, list[Sighting]] = {}
        for s in self.sightings:
            by_label.setdefault(s.label, []).append(s)
        groups = [g for g in by_label.values() if len(g) >= MIN_SIGHTINGS]
        if not groups:
            return None
        if head_yaw_range is not None:  # every candidate's moments lie in this span
            first = min(g[0].arrival for g in groups)
            last = max(g[-1].arrival for g in groups)
            span = head_yaw_range(first - CANDIDATES_S[-1], last - CANDIDATES_S[0])
            if span is not None and span < MIN_TURN:
                return None  # the head was still: every latency poses the faces alike
        heads, column = _heads(groups, head_yaw_at, head_yaws_at)
        if not np.any(np.fmax.reduce(heads, axis=1) - np.fmin.reduce(heads, axis=1) >= MIN_TURN):
            return None  # the head was still: every latency poses the faces alike
        rms, turned = _misfits(groups, heads, column)
        valid = np.flatnonzero(np.isfinite(rms))
        if len(valid) < 3:
            return None
        best = int(valid[np.argmin(rms[valid])])  # the least latency of any tie
        self.last_spread = float(rms[best])
        if turned[best] < MIN_TURN:
            return None  # the head was still then: every latency poses the face alike
        if rms[best] > MAX_SPREAD or float(np.max(rms[valid])) < 2.0 * rms[best] + DISTINCT:
            return None  # the sightings agree with no latency, or with all alike
        latency = CANDIDATES_S[best]
        if _bend(groups, latency, head_yaw_at) > MAX_BEND:
            return None  # someone turned round: no line fits them
        return latency


def _heads(
    groups: list[list[Sighting]], head_yaw_at: HeadYawAt, head_yaws_at: HeadYawsAt | None
) -> tuple[np.ndarray, dict[float, int]]:
    """The head's yaw at each message's arrival less each candidate latency: one row
    per candidate, one column per message (the faces of one message share its
    moments; NaN where the joint history does not reach), and each arrival's column."""
    arrivals = sorted({s.arrival for group in groups for s in group})
    column = {a: j for j, a in enumerate(arrivals)}
    moments = np.asarray(arrivals)[None, :] - np.asarray(CANDIDATES_S)[:, None]
    if head_yaws_at is not None:
        return np.asarray(head_yaws_at(moments.ravel()), dtype=float).reshape(moments.shape), column
    heads = np.full(moments.shape, np.nan)
    for index, moment in np.ndenumerate(moments):
        yaw = head_yaw_at(float(moment))
        if yaw is not None:
            heads[index] = yaw
    return heads, column


def _misfits(
    groups: list[list[Sighting]], heads: np.ndarray, column: dict[float, int]
) -> tuple[np.ndarray, np.ndarray]:
    """For every candidate latency at once: how far the sightings, posed with the head
    at ``arrival - latency``, are from agreeing that each face kept one angular
    velocity in the room (standing still is velocity zero): the rms residual of a
    least-squares line through each face's places over time, over every face (NaN
    where the joint history does not reach); and the most the head turned over any
    face's sightings at those moments."""
    squares = np.zeros(len(CANDIDATES_S))
    turned = np.zeros(len(CANDIDATES_S))
    count = 0
    for group in groups:
        yaws = heads[:, [column[s.arrival] for s in group]]  # candidates x sightings
        offsets = np.array([s.offset for s in group])
        places = yaws + offsets
        places = np.remainder(places - places[:, :1] + math.pi, 2.0 * math.pi) - math.pi
        ts = np.array([s.arrival - group[0].arrival for s in group])
        dt = ts - ts.mean()
        dp = places - places.mean(axis=1, keepdims=True)
        var = float(np.sum(dt * dt))
        residual = np.sum(dp * dp, axis=1)
        if var > 0.0:
            residual -= (dp @ dt) ** 2 / var
        squares += np.maximum(residual, 0.0)
        turned = np.maximum(turned, yaws.max(axis=1) - yaws.min(axis=1))
        count += len(group) - 2  # a line through them has two degrees of freedom
    if count <= 0:
        return np.full(len(CANDIDATES_S), np.nan), turned
    return np.sqrt(squares / count), turned


def _places(
    group: list[Sighting], latency: float, head_yaw_at: HeadYawAt
) -> tuple[np.ndarray, np.ndarray, float] | None:
    """One face's sightings posed with the head at ``arrival - latency``: their arrival
    times (from the first), their room yaws (unwrapped around the first) and how far the
    head turned over them; None where the joint history does not reach."""
    heads = [head_yaw_at(s.arrival - latency) for s in group]
    if any(h is None for h in heads):
        return None
    yaws = np.array(heads, dtype=float)
    ref = yaws[0] + group[0].offset
    places = [wrap_angle(y + s.offset - ref) for y, s in zip(yaws, group, strict=True)]
    ts = np.array([s.arrival - group[0].arrival for s in group])
    return ts, np.array(places), float(yaws.max() - yaws.min())


def _bend(groups: list[list[Sighting]], latency: float, head_yaw_at: HeadYawAt) -> float:
    """How far any face's path, posed with the head at ``arrival - latency``, bends
    away from a straight line over the window (rad): a parabola's departure from its
    chord at mid-window. A person turning round bends; the line of :func:`_misfit` then
    fits no latency and the least bad one is biased."""
    worst = 0.0
    for group in groups:
        posed = _places(group, latency, head_yaw_at)
        if posed is None:
            continue
        ts, places, _ = posed
        curvature = float(np.polyfit(ts, places, 2)[0])
        worst = max(worst, abs(curvature) * (float(ts[-1] - ts[0]) / 2.0) ** 2)
    return worst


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
