"""Biological head motion: minimum-jerk trajectories for HeadPitch and HeadYaw.

One concept: how the head gets from where it is to where it should look, the way a
person's head would (Flash & Hogan 1985; ``figures.md``)::

    x(tau) = x0 + A * (10 tau^3 - 15 tau^4 + 6 tau^5),   tau = t / T

whose peak velocity is 1.875 A/T (at tau = 0.5) and peak acceleration 5.77 A/T^2
(10/sqrt(3), at tau = 0.211). Both joints share one duration, so the head moves along
a straight line in joint space and both arrive together.

A new target while the head is moving does not start again from rest: the new move is
the quintic that starts from the head's current commanded position, velocity and
acceleration and ends at rest on the target (:func:`retarget`), the minimum-jerk
curve for those boundary conditions, with its duration stretched until its peaks stay
within the velocity, acceleration and jerk ceilings. From rest it is exactly the
minimum-jerk move above. So a retarget mid-move never steps the velocity or the
acceleration (iCub's gaze controller keeps its neck on such curves too).

Conventions: angles in radians, time in seconds from the start of the move, HeadYaw
positive turns LEFT, HeadPitch positive looks DOWN. Trajectory arrays are in
``joint_names`` order, ``("HeadPitch", "HeadYaw")`` by default, the order the head
controller's FollowJointTrajectory goal uses. Samples are at ``k / rate_hz`` for
k = 1..N (the start, t = 0, is the head's current position and is not a sample), so a
trajectory maps one to one onto trajectory points with ``time_from_start``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from attention_bt.model.geometry import FloatArray, HeadAngles
from attention_bt.model.limits import PEPPER_HEAD, JointLimits, clamp_head

JOINT_NAMES: tuple[str, str] = ("HeadPitch", "HeadYaw")

CONTROL_PERIOD_S = 0.02
"""One cycle of the 50 Hz motion controller: no move is shorter."""

PEAK_VELOCITY_FACTOR = 1.875
"""Minimum-jerk peak velocity is this times A/T."""

PEAK_ACCELERATION_FACTOR = 10.0 / math.sqrt(3.0)
"""Minimum-jerk peak acceleration is this (5.77) times A/T^2."""

PEAK_JERK_FACTOR = 60.0
"""Minimum-jerk peak jerk is this times A/T^3 (at the start and the end)."""

HUMAN_HEAD_PEAK_ACCELERATION = math.radians(3000.0)
"""Ceiling on peak head acceleration, rad/s^2 (about 52 rad/s^2).

An assumption, not a figure from ``figures.md``: the order of magnitude reported for
human head movements. It only slows small moves: at 200°/s it binds below about 22°,
so small shifts take T ~ sqrt(A) rather than T ~ A (a 5° shift takes 0.10 s, not
0.05 s) and never jerk the head at the controller's full acceleration.
"""


HUMAN_HEAD_PEAK_JERK = 240.0
"""Ceiling on peak head jerk, rad/s^3 (about 13,800 deg/s^3).

An assumption: 1.5 times the peak jerk of a 90 deg minimum-jerk shift at 200 deg/s
(60 A / T^3 with T = 0.84 s: 159 rad/s^3), the largest, smoothest move the head
makes. A minimum-jerk move's peak jerk grows as 1 / A^2 at a fixed peak velocity, so
without this ceiling a 10 deg shift would jerk the neck 80 times harder than that 90
deg one; with it, small shifts take T ~ A^(1/3) (10 deg: 0.35 s, 5 deg: 0.28 s), as a
person's small head movements are slow ones.
"""


def move_duration(
    amplitude_rad: float,
    peak_velocity: float,
    max_velocity: float,
    max_acceleration: float = HUMAN_HEAD_PEAK_ACCELERATION,
    max_jerk: float = HUMAN_HEAD_PEAK_JERK,
) -> float:
    """Duration (s) of a minimum-jerk move of one joint over ``amplitude_rad``.

    The longest of four floors:

    - velocity: ``1.875 * A / min(peak_velocity, max_velocity)`` (0.28 s for 30° and
      0.84 s for 90° at 200°/s), so the peak stays within the human-like setting and
      the joint's limit;
    - acceleration: ``sqrt(5.77 * A / max_acceleration)``, so peak acceleration stays
      human-like for small moves;
    - jerk: ``cbrt(60 * A / max_jerk)`` (the peak jerk, at the start and the end);
    - one controller cycle, :data:`CONTROL_PERIOD_S` (0.02 s), also for A = 0.
    """
    if not (math.isfinite(amplitude_rad) and amplitude_rad >= 0.0):
        raise ValueError(f"move_duration: amplitude {amplitude_rad!r} must be finite and >= 0")
    for name, value in (
        ("peak_velocity", peak_velocity),
        ("max_velocity", max_velocity),
        ("max_acceleration", max_acceleration),
        ("max_jerk", max_jerk),
    ):
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"move_duration: {name} = {value!r} must be finite and > 0")
    by_velocity = PEAK_VELOCITY_FACTOR * amplitude_rad / min(peak_velocity, max_velocity)
    by_acceleration = math.sqrt(PEAK_ACCELERATION_FACTOR * amplitude_rad / max_acceleration)
    by_jerk = math.pow(PEAK_JERK_FACTOR * amplitude_rad / max_jerk, 1.0 / 3.0)
    return max(by_velocity, by_acceleration, by_jerk, CONTROL_PERIOD_S)


def _frozen(name: str, value: object, shape: tuple[int, ...]) -> FloatArray:
    arr = np.array(value, dtype=np.float64)  # a private copy
    if arr.shape != shape:
        raise ValueError(f"HeadTrajectory: {name} has shape {arr.shape}, expected {shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"HeadTrajectory: {name} holds non-finite values")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False, kw_only=True)
class HeadTrajectory:
    """A timed head move: samples after ``start``, arrays in ``joint_names`` order.

    ``times`` (N,) seconds from the start, strictly increasing, all > 0, the last one
    is the duration. ``positions`` (rad), ``velocities`` (rad/s), ``accelerations``
    (rad/s^2) are (N, 2). ``start`` is where the head is at t = 0, moving at
    ``start_velocity`` with ``start_acceleration`` ((2,), zero for a move from rest).
    ``start_time`` is the clock time t = 0 stands for (the tick that planned it), so a
    controller that gets it a few milliseconds later skips what is already past instead
    of running the whole move late; None: t = 0 is whenever the controller gets it.
    Arrays are copied and made read-only; construction refuses bad shapes and
    non-finite values.
    """

    joint_names: tuple[str, str] = JOINT_NAMES
    start: HeadAngles
    times: FloatArray
    positions: FloatArray
    velocities: FloatArray
    accelerations: FloatArray
    start_velocity: FloatArray = field(default_factory=lambda: np.zeros(2))
    start_acceleration: FloatArray = field(default_factory=lambda: np.zeros(2))
    start_time: float | None = None

    def __post_init__(self) -> None:
        if self.start_time is not None and not math.isfinite(self.start_time):
            raise ValueError(f"HeadTrajectory: start_time {self.start_time!r} is not finite")
        if sorted(self.joint_names) != ["HeadPitch", "HeadYaw"]:
            raise ValueError(f"HeadTrajectory: joint_names {self.joint_names!r}")
        if not self.start.is_finite:
            raise ValueError(f"HeadTrajectory: start {self.start!r} is not finite")
        n = int(np.shape(self.times)[0]) if np.ndim(self.times) == 1 else -1
        if n < 1:
            raise ValueError("HeadTrajectory: times must be a non-empty 1-D array")
        times = _frozen("times", self.times, (n,))
        if times[0] <= 0.0 or np.any(np.diff(times) <= 0.0):
            raise ValueError("HeadTrajectory: times must be > 0 and strictly increasing")
        object.__setattr__(self, "times", times)
        for name in ("positions", "velocities", "accelerations"):
            object.__setattr__(self, name, _frozen(name, getattr(self, name), (n, 2)))
        for name in ("start_velocity", "start_acceleration"):
            object.__setattr__(self, name, _frozen(name, getattr(self, name), (2,)))

    @property
    def _yaw_col(self) -> int:
        return self.joint_names.index("HeadYaw")

    @property
    def _pitch_col(self) -> int:
        return self.joint_names.index("HeadPitch")

    @property
    def duration(self) -> float:
        """Seconds from the start to the last sample."""
        return float(self.times[-1])

    @property
    def target(self) -> HeadAngles:
        """The last sample's position."""
        last = self.positions[-1]
        return HeadAngles(yaw=float(last[self._yaw_col]), pitch=float(last[self._pitch_col]))

    def at(self, t: float) -> HeadAngles:
        """Position at time ``t``, clamped to [0, duration]; linear between samples."""
        if not math.isfinite(t):
            raise ValueError(f"HeadTrajectory.at: t = {t!r} is not finite")
        tc = min(max(t, 0.0), self.duration)
        ts = np.concatenate(([0.0], self.times))
        yaws = np.concatenate(([self.start.yaw], self.positions[:, self._yaw_col]))
        pitches = np.concatenate(([self.start.pitch], self.positions[:, self._pitch_col]))
        return HeadAngles(
            yaw=float(np.interp(tc, ts, yaws)), pitch=float(np.interp(tc, ts, pitches))
        )

    def state_at(self, t: float) -> MotionState:
        """Commanded position, velocity and acceleration at ``t`` (clamped to the
        trajectory; linear between samples, from the start state at t = 0)."""
        if not math.isfinite(t):
            raise ValueError(f"HeadTrajectory.state_at: t = {t!r} is not finite")
        tc = min(max(t, 0.0), self.duration)
        ts = np.concatenate(([0.0], self.times))
        start = np.array([self.start.pitch, self.start.yaw])
        if self.joint_names != JOINT_NAMES:
            start = start[::-1]
        columns = []
        for first, samples in (
            (start, self.positions),
            (self.start_velocity, self.velocities),
            (self.start_acceleration, self.accelerations),
        ):
            full = np.vstack([first, samples])
            columns.append(np.array([np.interp(tc, ts, full[:, j]) for j in range(2)]))
        order = [self.joint_names.index(name) for name in JOINT_NAMES]
        return MotionState(columns[0][order], columns[1][order], columns[2][order])


@dataclass(frozen=True, eq=False)
class MotionState:
    """Where the head is commanded to be and how it is moving: (pitch, yaw) arrays in
    :data:`JOINT_NAMES` order, rad, rad/s, rad/s^2."""

    positions: FloatArray
    velocities: FloatArray
    accelerations: FloatArray

    @classmethod
    def at_rest(cls, angles: HeadAngles) -> MotionState:
        return cls(np.array([angles.pitch, angles.yaw]), np.zeros(2), np.zeros(2))

    @property
    def angles(self) -> HeadAngles:
        return HeadAngles(yaw=float(self.positions[1]), pitch=float(self.positions[0]))


def sample_times(duration: float, rate_hz: float) -> FloatArray:
    """``k / rate_hz`` for every k >= 1 below ``duration``, then ``duration`` itself."""
    if not (math.isfinite(duration) and duration > 0.0):
        raise ValueError(f"sample_times: duration {duration!r} must be finite and > 0")
    if not (math.isfinite(rate_hz) and rate_hz > 0.0):
        raise ValueError(f"sample_times: rate_hz {rate_hz!r} must be finite and > 0")
    k = np.arange(1, math.ceil(duration * rate_hz) + 1, dtype=np.float64)
    grid = k / rate_hz
    grid = grid[grid < duration - 1e-9]
    return np.append(grid, duration)


def quintic_coefficients(
    p0: FloatArray,
    v0: FloatArray,
    a0: FloatArray,
    p1: FloatArray,
    duration: float,
    v1: FloatArray | None = None,
) -> FloatArray:
    """(6, J) coefficients c0..c5 of the quintics from (p0, v0, a0) to (p1, v1, 0) in
    ``duration`` seconds, one column a joint: the minimum-jerk curve for those ends
    (``v1`` None: at rest)."""
    d = p1 - p0
    t = duration
    w = np.zeros_like(d) if v1 is None else v1
    return np.array(
        [
            p0,
            v0,
            a0 / 2.0,
            (20.0 * d - (8.0 * w + 12.0 * v0) * t - 3.0 * a0 * t * t) / (2.0 * t**3),
            (-30.0 * d + (14.0 * w + 16.0 * v0) * t + 3.0 * a0 * t * t) / (2.0 * t**4),
            (12.0 * d - 6.0 * (w + v0) * t - a0 * t * t) / (2.0 * t**5),
        ]
    )


def _derivatives(c: FloatArray, t: FloatArray) -> tuple[FloatArray, ...]:
    """Position, velocity, acceleration and jerk of quintics ``c`` at times ``t``."""
    tt = t[:, None]
    p = c[0] + tt * (c[1] + tt * (c[2] + tt * (c[3] + tt * (c[4] + tt * c[5]))))
    v = c[1] + tt * (2 * c[2] + tt * (3 * c[3] + tt * (4 * c[4] + tt * 5 * c[5])))
    a = 2 * c[2] + tt * (6 * c[3] + tt * (12 * c[4] + tt * 20 * c[5]))
    j = 6 * c[3] + tt * (24 * c[4] + tt * 60 * c[5])
    return p, v, a, j


_PEAK_CHECKS = 64  # points per candidate duration at which the peaks are checked
_STRETCH = 1.08  # how much a too-fast candidate duration is lengthened
_LONGEST_STRETCH = 4.0  # beyond this many times the plain duration, brake first instead
_TOLERANCE = 1e-9


@dataclass(frozen=True)
class _Box:
    """What every commanded sample must stay within: positions, |velocity|, |acceleration|
    per joint ((2,) arrays in :data:`JOINT_NAMES` order)."""

    low: FloatArray
    high: FloatArray
    velocity: FloatArray
    acceleration: FloatArray

    def holds(self, coeffs: FloatArray, duration: float) -> bool:
        probe = np.linspace(0.0, duration, _PEAK_CHECKS)
        p, v, a, _ = _derivatives(coeffs, probe)
        slack = 1 + _TOLERANCE
        return bool(
            np.all(p >= self.low - 1e-9)
            and np.all(p <= self.high + 1e-9)
            and np.all(np.abs(v) <= self.velocity * slack)
            and np.all(np.abs(a) <= self.acceleration * slack)
        )


def _shortest(
    p0: FloatArray,
    v0: FloatArray,
    a0: FloatArray,
    p1: FloatArray,
    n0: int,
    rate_hz: float,
    box: _Box,
) -> int | None:
    """The fewest samples (at least ``n0``) of a quintic from the state to rest at ``p1``
    within ``box``, or None if none up to a few times ``n0`` does."""
    n = n0
    while n <= max(n0 * _LONGEST_STRETCH, n0 + rate_hz):
        if box.holds(quintic_coefficients(p0, v0, a0, p1, n / rate_hz), n / rate_hz):
            return n
        n = max(n + 1, math.ceil(n * _STRETCH))
    return None


def _braking(
    p0: FloatArray, v0: FloatArray, a0: FloatArray, rate_hz: float, box: _Box
) -> tuple[FloatArray, int]:
    """Where, and in how many samples, the head comes to rest from the state along its
    way (no reversal): the quintic to rest at p0 + v0 T / 2 + a0 T^2 / 12 with the
    shortest T that stays within ``box`` (its position held inside the range)."""
    n = max(1, math.ceil(rate_hz * 1.5 * float(np.max(np.abs(v0) / box.acceleration))))
    while True:
        duration = n / rate_hz
        stop = np.clip(p0 + v0 * duration / 2.0 + a0 * duration**2 / 12.0, box.low, box.high)
        if (
            box.holds(quintic_coefficients(p0, v0, a0, stop, duration), duration)
            or n > 10 * rate_hz
        ):
            return stop, n
        n = max(n + 1, math.ceil(n * _STRETCH))


def _sampled(
    p0: FloatArray, v0: FloatArray, a0: FloatArray, p1: FloatArray, n: int, rate_hz: float
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Times k / rate_hz (k = 1..n) and the quintic's positions, velocities and
    accelerations there."""
    times = np.arange(1, n + 1, dtype=np.float64) / rate_hz
    p, v, a, _ = _derivatives(quintic_coefficients(p0, v0, a0, p1, n / rate_hz), times)
    return times, p, v, a


def retarget(
    state: MotionState,
    target: HeadAngles,
    peak_velocity: float,
    limits: JointLimits = PEPPER_HEAD,
    rate_hz: float = 50.0,
    *,
    max_acceleration: float = HUMAN_HEAD_PEAK_ACCELERATION,
    max_jerk: float = HUMAN_HEAD_PEAK_JERK,
) -> HeadTrajectory:
    """The move from the head's commanded ``state`` to rest on ``target``.

    A quintic per joint with the state's position, velocity and acceleration at the
    start and the clamped target at rest at the end; both joints share the shortest
    duration (a whole number of samples) of at least :func:`move_duration` for the
    distance (so the jerk ceiling shapes every move) whose peak velocity stays within
    ``peak_velocity`` and the joint's limit and peak acceleration within
    ``max_acceleration``: from rest that is :func:`move_duration` itself, from a moving
    state it is searched for, starting there. (Jerk is not searched for: from a state
    already accelerating hard, keeping the jerk under the ceiling would take seconds of
    coasting past the target; acceleration stays continuous, so jerk stays finite.)
    Every sample stays within the joint ranges too. When no single such curve exists
    (reversing from speed toward a far target), the head brakes to rest along its way,
    then makes the minimum-jerk move from there.
    """
    values = (state.positions, state.velocities, state.accelerations)
    if not all(np.all(np.isfinite(v)) for v in values):
        raise ValueError(f"retarget: start state {state} is not finite")
    if not (math.isfinite(rate_hz) and rate_hz > 0.0):
        raise ValueError(f"retarget: rate_hz {rate_hz!r} must be finite and > 0")
    goal = clamp_head(target, limits)
    origin = clamp_head(state.angles, limits)
    p0 = np.array([origin.pitch, origin.yaw])
    v0, a0 = np.array(state.velocities, float), np.array(state.accelerations, float)
    p1 = np.array([goal.pitch, goal.yaw])
    vmax = np.array(
        [min(peak_velocity, limits.pitch_velocity), min(peak_velocity, limits.yaw_velocity)]
    )
    duration = max(
        move_duration(
            abs(p1[0] - p0[0]), peak_velocity, limits.pitch_velocity, max_acceleration, max_jerk
        ),
        move_duration(
            abs(p1[1] - p0[1]), peak_velocity, limits.yaw_velocity, max_acceleration, max_jerk
        ),
    )
    n0 = max(1, math.ceil(duration * rate_hz - 1e-9))
    low = np.array([limits.pitch_min, limits.yaw_min])
    high = np.array([limits.pitch_max, limits.yaw_max])
    # a state already beyond a ceiling (it should not be) may keep what it has
    box = _Box(low, high, np.maximum(vmax, np.abs(v0)), np.maximum(max_acceleration, np.abs(a0)))
    moving = bool(np.any(v0 != 0.0) or np.any(a0 != 0.0))
    n = _shortest(p0, v0, a0, p1, n0, rate_hz, box) if moving else n0
    if n is not None:
        times, positions, velocities, accelerations = _sampled(p0, v0, a0, p1, n, rate_hz)
    else:  # no single curve gets there within the limits: brake to rest, then move
        stop, m = _braking(p0, v0, a0, rate_hz, box)
        t1, q1, v1, a1 = _sampled(p0, v0, a0, stop, m, rate_hz)
        rest = max(
            move_duration(abs(p1[k] - stop[k]), peak_velocity, vmax[k], max_acceleration, max_jerk)
            for k in range(2)
        )
        k2 = max(1, math.ceil(rest * rate_hz - 1e-9))
        t2, q2, v2, a2 = _sampled(stop, np.zeros(2), np.zeros(2), p1, k2, rate_hz)
        times = np.concatenate([t1, t1[-1] + t2])
        positions = np.vstack([q1, q2])
        velocities = np.vstack([v1, v2])
        accelerations = np.vstack([a1, a2])
    positions = np.clip(positions, low, high)  # round-off only: every curve fits the box
    positions[-1] = p1
    velocities[-1] = 0.0
    accelerations[-1] = 0.0
    return HeadTrajectory(
        joint_names=JOINT_NAMES,
        start=origin,
        times=times,
        positions=positions,
        velocities=velocities,
        accelerations=accelerations,
        start_velocity=v0,
        start_acceleration=a0,
    )


def minimum_jerk(
    start: HeadAngles,
    target: HeadAngles,
    peak_velocity: float,
    limits: JointLimits = PEPPER_HEAD,
    rate_hz: float = 50.0,
    *,
    max_acceleration: float = HUMAN_HEAD_PEAK_ACCELERATION,
    max_jerk: float = HUMAN_HEAD_PEAK_JERK,
) -> HeadTrajectory:
    """A minimum-jerk head move from ``start`` (at rest) to ``target``, at ``rate_hz``.

    ``target`` is clamped to ``limits`` (ValueError if non-finite); ``start`` must be
    finite (ValueError) and is clamped too, so that a reading a hair outside the range
    (sensor noise) cannot put a sample outside it. Both joints share the longer of
    their :func:`move_duration` (each within its own velocity limit and
    ``peak_velocity``), rounded up to whole samples. The last sample is exactly the
    clamped target with zero velocity and acceleration. A zero-amplitude move is one
    sample at one control period (0.02 s). :func:`retarget` from rest.
    """
    if not start.is_finite:
        raise ValueError(
            f"minimum_jerk: start yaw={start.yaw!r}, pitch={start.pitch!r} is not finite"
        )
    return retarget(
        MotionState.at_rest(clamp_head(start, limits)),
        target,
        peak_velocity,
        limits,
        rate_hz,
        max_acceleration=max_acceleration,
        max_jerk=max_jerk,
    )
