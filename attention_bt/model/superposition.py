"""Retargeting by superposition: a new target adds a minimum-jerk move, it does not replan.

One concept, from how people correct a reach on its way (Flash & Henis 1991, J Cogn
Neurosci 3:220): when the target jumps, the hand does not abandon its movement; a second
minimum-jerk unit, from rest to rest over the jump, is *added* to the first, which runs
on unchanged. The head here does the same. A :class:`GazePlan` is a resting position
plus a list of segments; each segment is a quintic that starts at zero (with its own
velocity and acceleration) at its own time and ends at rest, and the commanded head is
the sum of all of them. A new target adds one segment: a minimum-jerk move over
``target - where the plan ends`` (:meth:`GazePlan.retarget`).

Why this matters: a segment added at rest adds no position, velocity or acceleration
at its start, so nothing steps; and the jerk it adds is that of its own move, a 3°
correction adds the jerk of a 3° move. A quintic replanned from the head's state
instead starts with a jerk of about ``9 a0 / T`` from the acceleration it must undo,
which a minimum-jerk law cannot bring under a ceiling without seconds of coasting.

The added move is the shortest one (its duration a multiple of the control cycle, at
least :func:`~attention_bt.model.motion.move_duration` for its amplitude, possibly
started a little later) for which the summed trajectory stays within the joint ranges,
the velocity and acceleration ceilings, and :data:`JUNCTION_JERK` times the jerk
ceiling (or, if the plan under way already jerks harder, within that). When no such
sum exists (reversing from speed toward a far target so that the ranges would be
left), the plan falls back to
:func:`~attention_bt.model.motion.retarget` from the commanded state, which brakes
first if it must: that one segment replaces the ones under way.

Arrays are (pitch, yaw), :data:`~attention_bt.model.motion.JOINT_NAMES` order, rad;
times are seconds of the injected clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from attention_bt.model.geometry import FloatArray, HeadAngles
from attention_bt.model.limits import PEPPER_HEAD, JointLimits, clamp_head
from attention_bt.model.motion import (
    CONTROL_PERIOD_S,
    HUMAN_HEAD_PEAK_ACCELERATION,
    HUMAN_HEAD_PEAK_JERK,
    JOINT_NAMES,
    HeadTrajectory,
    MotionState,
    move_duration,
    quintic_coefficients,
    retarget,
    sample_times,
)

STRETCHES = (1.0, 1.15, 1.3, 1.5, 1.75, 2.0, 2.5, 3.0)
"""Candidate durations of an added move, as multiples of its plain duration."""

LONGEST_DELAY_S = 0.3
"""An added move may start up to this much later (while the move under way slows down
enough for the two to fit within the ceilings together)."""

LONGEST_WAIT_S = 0.5
"""An added move may wait for the move under way to end if that is this close: the
two then follow each other, which always fits (a move from rest does). Beyond it, a
target that no overlapping move reaches within the ceilings is replanned from the
commanded state instead, braking at once (that reacts sooner, but jerks up to five
times the ceiling)."""

JUNCTION_JERK = 1.0
"""Where an added move overlaps the one under way, their jerks add; the sum may reach
this times the jerk ceiling. At 1.25, a turn back from a 30° move 0.15 s into it, to
30° the other way, ends 0.14 s sooner (0.93 against 1.07 s after the first move
began), but social runs then peaked at 1.6–1.7 times the jerk of their largest
single move, against a goal of 1.5."""

PROBE_S = 0.01
"""Spacing of the points at which a candidate sum is checked against the ceilings."""

MEASURED_REST = 0.05
"""rad/s: a head measured turning slower than this (3 deg/s, a joint state's jitter
over two periods) is at rest."""

_SLACK = 1.0 + 1e-6

_AFTER_S = 1e-6
"""A move that follows another starts this long after it ends, not at the same instant
(where both would count, each at its peak jerk)."""


@dataclass(frozen=True)
class Segment:
    """A quintic contribution that starts at zero at ``start`` and ends at rest after
    ``duration``; ``coeffs`` (6, 2) in powers of ``t - start``, ``coeffs[0]`` zero.
    Before ``start`` it contributes nothing, after its end its final offset."""

    start: float
    duration: float
    coeffs: FloatArray

    @property
    def end(self) -> float:
        return self.start + self.duration

    @property
    def offset(self) -> FloatArray:
        """Where the segment has moved the head once it is over."""
        c = self.coeffs
        t = self.duration
        return np.asarray(c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5])))))

    def derivatives(
        self, times: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Position, velocity, acceleration and jerk contributions at ``times`` ((N, 2))."""
        c = self.coeffs
        t = np.clip(times - self.start, 0.0, self.duration)[:, None]
        p = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))))
        v = c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])))
        a = 2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5]))
        j = 6 * c[3] + t * (24 * c[4] + t * 60 * c[5])
        live = ((times >= self.start) & (times <= self.end))[:, None]
        return p, v * live, a * live, j * live


def minimum_jerk_segment(start: float, amplitude: FloatArray, duration: float) -> Segment:
    """A minimum-jerk move over ``amplitude`` (rad, per joint) from rest to rest."""
    zero = np.zeros(2)
    return Segment(start, duration, quintic_coefficients(zero, zero, zero, amplitude, duration))


def stop_segment(
    start: float, velocity: FloatArray, max_acceleration: float, max_jerk: float
) -> Segment:
    """A minimum-jerk stop from ``velocity`` (rad/s, per joint) at ``start``: from
    ``(0, v, 0)`` to rest half as far as it would coast in that time, in the shortest
    whole cycles ``T`` for which its peak acceleration (``1.5 v / T``) and jerk
    (``6 v / T^2``) are within the ceilings (0.27 s from 170 deg/s)."""
    speed = float(np.max(np.abs(velocity)))
    duration = _cycles(max(1.5 * speed / max_acceleration, math.sqrt(6.0 * speed / max_jerk)))
    zero = np.zeros(2)
    coeffs = quintic_coefficients(zero, velocity, zero, velocity * duration / 2.0, duration)
    return Segment(start, duration, coeffs)


@dataclass(frozen=True)
class Ceilings:
    """What every commanded point must stay within ((2,) arrays, JOINT_NAMES order)."""

    low: FloatArray
    high: FloatArray
    velocity: FloatArray
    acceleration: float
    jerk: float

    @classmethod
    def of(
        cls, limits: JointLimits, peak_velocity: float, max_acceleration: float, max_jerk: float
    ) -> Ceilings:
        return cls(
            low=np.array([limits.pitch_min, limits.yaw_min]),
            high=np.array([limits.pitch_max, limits.yaw_max]),
            velocity=np.array(
                [min(peak_velocity, limits.pitch_velocity), min(peak_velocity, limits.yaw_velocity)]
            ),
            acceleration=max_acceleration,
            jerk=max_jerk,
        )


@dataclass(frozen=True)
class GazePlan:
    """The head's commanded motion: ``rest`` plus the sum of ``segments``, which comes
    to rest on ``goal`` (exactly the clamped target, where a sum of floats would be a
    round-off away from it; None for a plan at rest)."""

    rest: FloatArray
    segments: tuple[Segment, ...] = ()
    goal: HeadAngles | None = None

    @classmethod
    def at(cls, angles: HeadAngles) -> GazePlan:
        """The head at rest at ``angles``."""
        return cls(np.array([angles.pitch, angles.yaw], dtype=np.float64))

    @classmethod
    def measured(
        cls,
        now: float,
        angles: HeadAngles,
        velocity: HeadAngles | None,
        *,
        max_acceleration: float = HUMAN_HEAD_PEAK_ACCELERATION,
        max_jerk: float = HUMAN_HEAD_PEAK_JERK,
    ) -> GazePlan:
        """The head as its joint states show it at ``now``, for a plan to start from
        when the commanded one no longer describes it (a goal that did not succeed, a
        head that lags): at rest at ``angles``, or, turning at ``velocity`` (rad/s),
        coming smoothly to rest from that speed (:func:`stop_segment`), so a move added
        to it starts at the speed the head has instead of stepping it to zero."""
        plan = cls.at(angles)
        if velocity is None:
            return plan
        v0 = np.array([velocity.pitch, velocity.yaw], dtype=np.float64)
        if not np.all(np.isfinite(v0)) or float(np.max(np.abs(v0))) < MEASURED_REST:
            return plan
        return cls(plan.rest, (stop_segment(now, v0, max_acceleration, max_jerk),))

    @property
    def end(self) -> float:
        """When the last segment ends (-inf for a plan at rest)."""
        return max((s.end for s in self.segments), default=-math.inf)

    @property
    def target(self) -> HeadAngles:
        """Where the plan comes to rest."""
        if self.goal is not None:
            return self.goal
        final = self.rest + sum((s.offset for s in self.segments), np.zeros(2))
        return HeadAngles(yaw=float(final[1]), pitch=float(final[0]))

    def moving_at(self, now: float) -> bool:
        return now < self.end

    def evaluate(self, times: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Commanded position, velocity, acceleration and jerk at ``times`` ((N, 2))."""
        n = len(times)
        p = np.tile(np.asarray(self.rest, dtype=np.float64), (n, 1))
        v = np.zeros((n, 2))
        a = np.zeros((n, 2))
        j = np.zeros((n, 2))
        for segment in self.segments:
            dp, dv, da, dj = segment.derivatives(times)
            p += dp
            v += dv
            a += da
            j += dj
        return p, v, a, j

    def state(self, now: float) -> MotionState:
        """The commanded state at ``now``."""
        p, v, a, _ = self.evaluate(np.array([now]))
        return MotionState(p[0], v[0], a[0])

    def settled(self, now: float) -> GazePlan:
        """The same motion from ``now`` on, with the segments that are over folded into
        the resting position."""
        over = [s for s in self.segments if s.end <= now]
        if not over:
            return self
        rest = self.rest + sum((s.offset for s in over), np.zeros(2))
        return GazePlan(rest, tuple(s for s in self.segments if s.end > now), self.goal)

    def peak_jerk(self, now: float) -> float:
        """The largest jerk of either joint from ``now`` to the plan's end."""
        if not self.moving_at(now):
            return 0.0
        _, _, _, j = self.evaluate(_probe(now, self.end))
        return float(np.max(np.abs(j)))

    def fits(self, now: float, ceilings: Ceilings, jerk: float) -> bool:
        """Every point from ``now`` to the end within the ranges and the ceilings."""
        p, v, a, j = self.evaluate(_probe(now, self.end))
        return bool(
            np.all(p >= ceilings.low - 1e-9)
            and np.all(p <= ceilings.high + 1e-9)
            and np.all(np.abs(v) <= ceilings.velocity * _SLACK)
            and np.all(np.abs(a) <= ceilings.acceleration * _SLACK)
            and np.all(np.abs(j) <= jerk * _SLACK)
        )

    def retarget(
        self,
        now: float,
        target: HeadAngles,
        peak_velocity: float,
        limits: JointLimits = PEPPER_HEAD,
        *,
        max_acceleration: float = HUMAN_HEAD_PEAK_ACCELERATION,
        max_jerk: float = HUMAN_HEAD_PEAK_JERK,
    ) -> GazePlan:
        """This plan, with a move added at ``now`` (or a little later) that makes it
        end at rest on ``target`` (clamped to ``limits``); see the module text."""
        if not math.isfinite(now):
            raise ValueError(f"GazePlan.retarget: now = {now!r} is not finite")
        goal = clamp_head(target, limits)
        base = self.settled(now)
        amplitude = np.array([goal.pitch, goal.yaw]) - np.array(
            [base.target.pitch, base.target.yaw]
        )
        plain = max(
            move_duration(abs(float(amplitude[k])), peak_velocity, vmax, max_acceleration, max_jerk)
            for k, vmax in enumerate((limits.pitch_velocity, limits.yaw_velocity))
        )
        if not base.moving_at(now):
            segment = minimum_jerk_segment(now, amplitude, _cycles(plain))
            return GazePlan(base.rest, (segment,), goal)
        ceilings = Ceilings.of(limits, peak_velocity, max_acceleration, max_jerk)
        jerk = max(max_jerk * JUNCTION_JERK, base.peak_jerk(now))
        for delay, duration in _candidates(plain, base.end - now):
            added = minimum_jerk_segment(now + delay, amplitude, duration)
            plan = GazePlan(base.rest, base.segments + (added,), goal)
            if plan.fits(now, ceilings, jerk):
                return plan
        return base._replanned(now, goal, peak_velocity, limits, max_acceleration, max_jerk)

    def _replanned(
        self,
        now: float,
        goal: HeadAngles,
        peak_velocity: float,
        limits: JointLimits,
        max_acceleration: float,
        max_jerk: float,
    ) -> GazePlan:
        """One quintic from the commanded state at ``now`` to rest on ``goal``, braking
        first if it must (:func:`~attention_bt.model.motion.retarget`), in place of the
        segments under way."""
        state = self.state(now)
        move = retarget(
            state,
            goal,
            peak_velocity,
            limits,
            1.0 / CONTROL_PERIOD_S,
            max_acceleration=max_acceleration,
            max_jerk=max_jerk,
        )
        return _from_trajectory(now, state, move)

    def trajectory(
        self,
        now: float,
        rate_hz: float = 1.0 / CONTROL_PERIOD_S,
        limits: JointLimits = PEPPER_HEAD,
    ) -> HeadTrajectory:
        """The commanded samples from ``now`` to the plan's end, ``k / rate_hz`` after
        ``now`` (the last one at the end itself), for the head controller, with
        ``start_time`` ``now``; positions clipped to ``limits`` (round-off only: every
        sum was checked against them)."""
        state = self.state(now)
        origin = clamp_head(state.angles, limits)
        duration = max(self.end - now, CONTROL_PERIOD_S)
        times = sample_times(duration, rate_hz)
        p, v, a, _ = self.evaluate(now + times)
        ceilings = Ceilings.of(limits, 1.0, 1.0, 1.0)
        p = np.clip(p, ceilings.low, ceilings.high)
        final = self.target
        p[-1] = [final.pitch, final.yaw]
        v[-1] = 0.0
        a[-1] = 0.0
        return HeadTrajectory(
            joint_names=JOINT_NAMES,
            start=origin,
            times=times,
            positions=p,
            velocities=v,
            accelerations=a,
            start_velocity=state.velocities,
            start_acceleration=state.accelerations,
            start_time=now,
        )


def _cycles(duration: float) -> float:
    """``duration`` rounded up to whole control cycles."""
    return max(1, math.ceil(duration / CONTROL_PERIOD_S - 1e-9)) * CONTROL_PERIOD_S


def _candidates(plain: float, remaining: float) -> list[tuple[float, float]]:
    """(delay, duration) pairs for an added move, the earliest-ending first: started
    now or a little later, while the move under way runs, or as it ends (then the two
    follow each other and nothing adds up: that one fits whenever a move from rest
    would, so a retarget near the end of a move need not replan)."""
    remaining = max(remaining, 0.0)
    delays = list(np.arange(0.0, min(LONGEST_DELAY_S, remaining) + 1e-9, 2 * CONTROL_PERIOD_S))
    if remaining <= LONGEST_WAIT_S:
        delays.append(remaining + _AFTER_S)
    pairs = {(float(d), _cycles(plain * s)) for d in delays for s in STRETCHES}
    return sorted(pairs, key=lambda pair: (pair[0] + pair[1], pair[0]))


def _probe(start: float, end: float) -> FloatArray:
    """Check points from ``start`` to ``end``, :data:`PROBE_S` apart, both included."""
    n = max(2, math.ceil((end - start) / PROBE_S) + 1)
    return np.linspace(start, end, n)


def _from_trajectory(now: float, state: MotionState, move: HeadTrajectory) -> GazePlan:
    """A plan through ``move``'s samples: the state at ``now`` as the rest point plus
    one quintic segment per stretch between rest points (a retarget is one quintic, or
    a brake to rest and a move from there)."""
    order = [move.joint_names.index(name) for name in JOINT_NAMES]
    positions = move.positions[:, order]
    velocities = move.velocities[:, order]
    stops = [k for k in range(len(move.times)) if np.all(np.abs(velocities[k]) < 1e-9)]
    segments: list[Segment] = []
    t0, p0 = 0.0, state.positions
    v0, a0 = state.velocities, state.accelerations
    for k in stops:
        t1 = float(move.times[k])
        duration = t1 - t0
        coeffs = quintic_coefficients(np.zeros(2), v0, a0, positions[k] - p0, duration)
        segments.append(Segment(now + t0, duration, coeffs))
        t0, p0 = t1, positions[k]
        v0, a0 = np.zeros(2), np.zeros(2)
    return GazePlan(np.array(state.positions, dtype=np.float64), tuple(segments), move.target)
