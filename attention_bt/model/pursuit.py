"""Pursuit: where a moving person is now, from where their last images saw them.

One concept: a face message describes its image, taken a detection latency ago, and
the head needs a moment to get anywhere; following someone who walks past by looking
where they were lags behind them by their speed times both (1 m/s at 2 m is 29°/s:
about 9° here). A :class:`Track` keeps the directions (world frame, capture times) at
which the person the robot stays with was seen, fits their angular velocity by least
squares over the last half second, and predicts their direction now plus a short lead.
A person standing still has no velocity to speak of: the fit's slope is within a
few standard errors of zero (the sightings' scatter) and the prediction stays where
they are.

Angles in radians (world / odometry frame, yaw positive LEFT, pitch positive DOWN),
times in seconds of the injected clock.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import NamedTuple

from attention_bt.model.geometry import HeadAngles, WorldAngles, wrap_angle

WINDOW_S = 0.5
"""Sightings this recent fit the velocity: long enough to average the detector's
jitter (5 sightings at 10 Hz), short enough to follow a person who turns round."""

GAP_WINDOW_S = 1.0
"""After a gap in the sightings (the detector missed the face in a few messages in a
row: the simulator's misses leave 0.4-0.5 s without a sighting now and then) fewer
than three are left in :data:`WINDOW_S`; the last three still fit a walk if they span
no more than this. Without it the first sighting after the gap had no velocity, the
head was sent to where that image saw the walker, and fell 16 deg behind them."""

MIN_SPAN_S = 0.15
"""The fit needs sightings spanning at least this long (and three of them): three
sightings at 10 Hz span 0.2 s less the detector's timing jitter (at 0.2 s, the three
sightings kept after a turn round, taken 0.1 s apart, failed it by a rounding error,
and the head went on without a velocity for one more message)."""

MAX_SPEED = 1.5
"""rad/s: faster is not a person walking (a track that jumped to someone else)."""

DATING_ERROR_S = 0.06
"""How far off a face message's capture time can be: twice the 30 ms (1 sigma) of a
detector's delivery jitter (the simulator's; about one message in 20 is further off:
three times, 0.09 s, held the head back while it caught up with a walker).
A face message is dated by its arrival less ``faceDetectionLatency``, so an image
taken while the head turned at ``w`` places the face up to ``w`` times this off:
100°/s, 9°. A re-aim of the fixation by less than that is within the error of the
image itself and is not made (re-aiming from such images turned the head back and
forth by as much after every shift; at twice the jitter, one image in 20 still did,
5° off at the end of a turn, and the head turned back); a larger one, as when
catching up with someone walking, is. The next image, taken with the head at rest,
places the face exactly.

Two sightings' capture times are each as far off, so the time between them is too:
two messages that arrived 13 ms apart put a walker's 2.4° step at 185°/s, a jump,
and the track started afresh; the speed test of :meth:`Track.add` allows for it."""

MAX_JUMP = math.radians(20.0)
"""A sighting this far from the last is someone else (or the same person seen by a
detector after a long gap): the track starts again from it whatever the time between
(a face that jumped 24° between messages read as a person walking fast, and the head
led them 22-30° past the next face)."""

STILL_SPEED = math.radians(3.0)
"""rad/s below which the person counts as standing still: no prediction."""

SIGNIFICANCE = 3.0
"""A fitted velocity is a person's only if it is this many standard errors from zero.
A face message is dated by its arrival less the detection latency, so the detector's
timing jitter times the head's own speed scatters the sightings of someone standing
still (30 ms at 100°/s: 3°); without this test such a scatter reads as walking a
third of the time after a fast head turn, and the head "leads" a static face by up to
8° and comes back. A walker at 29°/s stands 10 standard errors clear."""

SCATTER = math.radians(0.5)
"""A sighting's own scatter (the detector's pixel noise) when the head was still; one
taken while the head turned is off by its dating error times the head's speed as well
(the ``slack`` of :meth:`Track.add`, two standard deviations of it), and the fit
weighs each sighting by the inverse of its variance: the images of a fast head turn,
each a few degrees off, no longer pull the walk's line off the steady ones (a walker
seen while the head swung back after they turned round was placed 5 deg behind where
they were, and the head stopped behind them)."""

LEAD_S = 0.05
"""How far ahead of now the prediction aims: the head's own lag behind its plan."""

STEADY_SIGHTINGS = 3
"""A walk is steady enough to move the head with it (:meth:`Track.pursuit_rate`) once
this many sightings lie on its line..."""

STEADY_SPAN_S = 0.15
"""... spanning this long (four messages at 10 Hz)..."""

LINEARITY = 3.0
"""... and scattering about it by no more than this many times what their spreads
allow (the square root of the fit's reduced chi-square). A face that jumped 10 deg
between messages (another person the detector's tracker took for the same one) fits
a line too, as a step: its slope passed as a walk of 30 deg/s, and a head moving with
it overshot the face by 13 deg; a walker's sightings scatter about their line by
their spreads."""


class Sighting(NamedTuple):
    """One sighting: its capture time (s), direction (world frame, rad) and standard
    deviation (rad: the detector's scatter, and its dating error times the head's
    speed when the image was taken)."""

    stamp: float
    yaw: float
    pitch: float
    spread: float


@dataclass
class Track:
    """The recent sightings of one person and their angular velocity."""

    sightings: deque[Sighting] = field(default_factory=lambda: deque(maxlen=32))
    # the fit of the sightings as they were (newest stamp, count): refitted only after
    # a sighting is added, not in every tick that asks
    _fitted: tuple[tuple[float, int], _Fit | None] | None = field(
        default=None, repr=False, compare=False
    )
    _against: bool = field(default=False, repr=False, compare=False)  # the last step: back
    _latency: float | None = field(default=None, repr=False, compare=False)  # their dating

    def add(
        self, stamp: float, world: WorldAngles, slack: float = 0.0, latency: float | None = None
    ) -> None:
        """A sighting at capture time ``stamp``; an older or equal one is ignored. One
        that only a jump could reach from the last (faster than :data:`MAX_SPEED`, or
        farther than :data:`MAX_JUMP`, beyond ``slack``: how far the sighting itself may
        be off, its dating error times the head's speed when its image was taken)
        starts the track afresh: it is not walking (the time between two sightings may
        be :data:`DATING_ERROR_S` longer than their stamps say). Without the slack, a
        walker seen while the head caught up with them at 150 deg/s read as a jump, the
        track started again with no velocity, and the head stopped behind them.

        ``latency``: the detector latency its capture time was dated with (None: not
        known). A sighting dated with a latency more than half :data:`DATING_ERROR_S`
        from the one before (a measured latency in place of the configured guess)
        starts the track afresh: the two are posed with the head of different moments,
        and together, 0.15 s apart, they fitted a walk of 79 deg/s to someone walking
        at 28."""
        if not (math.isfinite(stamp) and world.is_finite):
            return
        if latency is not None:
            if self._latency is not None and abs(latency - self._latency) > DATING_ERROR_S / 2:
                self.sightings.clear()
            self._latency = latency
        if self.sightings:
            last, yaw, pitch, _ = self.sightings[-1]
            if stamp <= last:
                return
            step = (wrap_angle(world.yaw - yaw), world.pitch - pitch)
            moved = math.hypot(*step) - slack
            if moved > MAX_JUMP or moved > MAX_SPEED * (stamp - last + DATING_ERROR_S):
                self.sightings.clear()
            elif self._turned_round(step):
                # two steps in a row against the fitted walk: they turned round, and
                # the sightings before the turn would hold the fit at no velocity
                while len(self.sightings) > 2:
                    self.sightings.popleft()
        spread = math.hypot(SCATTER, max(0.0, slack) / 2.0)
        self.sightings.append(Sighting(stamp, world.yaw, world.pitch, spread))

    def _turned_round(self, step: tuple[float, float]) -> bool:
        """Whether ``step`` (from the newest sighting to the next) and the one before
        both go against the fitted velocity, which is a walk (at least
        :data:`STILL_SPEED`)."""
        fitted = self._fit()
        rate = None if fitted is None else fitted.rate
        walking = rate is not None and math.hypot(rate.yaw, rate.pitch) >= STILL_SPEED
        against = walking and rate is not None and step[0] * rate.yaw + step[1] * rate.pitch < 0.0
        before, self._against = self._against, bool(against)
        return bool(against and before)

    def at(self, stamp: float) -> WorldAngles | None:
        """Where the fitted line puts the person at capture time ``stamp`` (their newest
        sighting if the fit has no velocity); None before any sighting."""
        return self.predict(stamp, lead_s=0.0)

    def velocity(self) -> HeadAngles | None:
        """Yaw and pitch rates (rad/s) fitted over the last :data:`WINDOW_S`, each zero
        unless :data:`SIGNIFICANCE` standard errors from it; None when there are too
        few sightings, or the fit is no person's speed."""
        fitted = self._fit()
        return None if fitted is None else fitted.rate

    def pursuit_rate(self) -> HeadAngles | None:
        """The velocity, if it is a walk (at least :data:`STILL_SPEED`) steady enough to
        move the head with: :data:`STEADY_SIGHTINGS` sightings over
        :data:`STEADY_SPAN_S` on one line (:data:`LINEARITY`); else None."""
        fitted = self._fit()
        if fitted is None or not fitted.steady:
            return None
        rate = fitted.rate
        return rate if math.hypot(rate.yaw, rate.pitch) >= STILL_SPEED else None

    def _fit(self) -> _Fit | None:
        """The velocity (as :meth:`velocity`), the fitted line's direction at the
        newest sighting's time (less scattered than that sighting alone), and whether
        the sightings are a steady walk."""
        if not self.sightings:
            return None
        key = (self.sightings[-1].stamp, len(self.sightings))
        if self._fitted is not None and self._fitted[0] == key:
            return self._fitted[1]
        fitted = self._fit_now()
        self._fitted = (key, fitted)
        return fitted

    def _fit_now(self) -> _Fit | None:
        recent, weights = self._recent()
        if len(recent) < 3 or recent[-1].stamp - recent[0].stamp < MIN_SPAN_S:
            return None
        t0, y0 = recent[0].stamp, recent[0].yaw
        ts = [s.stamp - t0 for s in recent]
        yaws = [wrap_angle(s.yaw - y0) for s in recent]  # unwrapped around the first
        pitches = [s.pitch for s in recent]
        yaw = _line(ts, yaws, weights)
        pitch = _line(ts, pitches, weights)
        if math.hypot(yaw.slope, pitch.slope) > MAX_SPEED:
            return None
        rate = HeadAngles(yaw.significant_slope, pitch.significant_slope)
        at = WorldAngles(wrap_angle(y0 + yaw.value_at(ts[-1])), pitch.value_at(ts[-1]))
        steady = (
            len(recent) >= STEADY_SIGHTINGS
            and ts[-1] >= STEADY_SPAN_S - 1e-9
            and yaw.scatter <= LINEARITY
            and pitch.scatter <= LINEARITY
        )
        return _Fit(rate, at, steady)

    def _still_at(self) -> WorldAngles:
        """Where someone standing still is: the weighted mean of their sightings over
        the last :data:`WINDOW_S` (each sighting scatters by the detector's pixel noise
        and, while the head turns, its timing jitter times the head's speed; the newest
        alone sent the head a few degrees back and forth about a still face)."""
        recent, weights = self._recent()
        y0, total = recent[-1].yaw, sum(weights)
        pairs = list(zip(recent, weights, strict=True))
        off = sum(w * wrap_angle(s.yaw - y0) for s, w in pairs) / total
        return WorldAngles(wrap_angle(y0 + off), sum(w * s.pitch for s, w in pairs) / total)

    def _recent(self) -> tuple[list[Sighting], list[float]]:
        """The sightings of the last :data:`WINDOW_S`, or the last three if fewer are
        and those span no more than :data:`GAP_WINDOW_S` (the detector missed the
        face for a moment), and their weights (inverse variances, 1/rad²)."""
        since = self.sightings[-1].stamp - WINDOW_S
        recent = [s for s in self.sightings if s.stamp >= since]
        last = list(self.sightings)[-3:]
        if len(recent) < 3 and last[-1].stamp - last[0].stamp <= GAP_WINDOW_S:
            recent = last
        return recent, [1.0 / (s.spread * s.spread) for s in recent]

    def predict(self, now: float, lead_s: float = LEAD_S) -> WorldAngles | None:
        """Where the person is at ``now + lead_s`` if they keep their velocity (from
        the fitted line); the mean of their recent sightings if they stand still (their
        newest sighting while too few fit); None before any sighting."""
        if not self.sightings:
            return None
        stamp, yaw, pitch, _ = self.sightings[-1]
        fitted = self._fit()
        if fitted is None:
            return WorldAngles(yaw, pitch)
        if math.hypot(fitted.rate.yaw, fitted.rate.pitch) < STILL_SPEED:
            return self._still_at()
        rate, at = fitted.rate, fitted.at
        ahead = max(0.0, now - stamp) + lead_s
        return WorldAngles(wrap_angle(at.yaw + rate.yaw * ahead), at.pitch + rate.pitch * ahead)


class _Fit(NamedTuple):
    """A track's fit: the velocity, the line's direction at the newest sighting, and
    whether the sightings are a steady walk (:meth:`Track.pursuit_rate`)."""

    rate: HeadAngles
    at: WorldAngles
    steady: bool


@dataclass(frozen=True)
class _Line:
    """A least-squares line through (t, value) points, its slope's standard error, and
    how far the points scatter about it in units of their spreads (the square root of
    the reduced chi-square; 0 for three or fewer points)."""

    mean_t: float
    mean_value: float
    slope: float
    error: float
    scatter: float = 0.0

    @property
    def significant_slope(self) -> float:
        """The slope, or zero if within :data:`SIGNIFICANCE` standard errors of it."""
        return self.slope if abs(self.slope) >= SIGNIFICANCE * self.error else 0.0

    def value_at(self, t: float) -> float:
        return self.mean_value + self.slope * (t - self.mean_t)


def _line(ts: list[float], values: list[float], weights: list[float]) -> _Line:
    """The weighted least-squares line of ``values`` over ``ts``, weighed by ``weights``
    (each value's inverse variance, 1/rad²) and the slope's standard error: from the
    residuals (n - 2 degrees of freedom; zero for three points on a line), and at least
    what the values' variances alone allow (the images of a head
    swing, each dated a little wrong, can lie on a line as if the person walked; with
    no residual to speak of, their slope passed as significant and a person standing
    still was "led" 35 deg past themselves)."""
    n = len(ts)
    points = list(zip(weights, ts, values, strict=True))
    total = sum(weights)
    mt = sum(w * t for w, t, _ in points) / total
    mv = sum(w * v for w, _, v in points) / total
    var = sum(w * (t - mt) ** 2 for w, t, _ in points)
    if var <= 0.0:
        return _Line(mt, mv, 0.0, 0.0)
    slope = sum(w * (t - mt) * (v - mv) for w, t, v in points) / var
    residuals = sum(w * (v - mv - slope * (t - mt)) ** 2 for w, t, v in points)
    chi = math.sqrt(residuals / (n - 2)) if n > 2 else 0.0
    scattered = chi / math.sqrt(var)
    return _Line(mt, mv, slope, max(scattered, math.sqrt(1.0 / var)), chi)
