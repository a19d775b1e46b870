"""Biological head motion: minimum-jerk trajectories for HeadPitch and HeadYaw.

One concept: how the head gets from where it is to where it should look, the way a
person's head would (Flash & Hogan 1985; ``figures.md``)::

    x(tau) = x0 + A * (10 tau^3 - 15 tau^4 + 6 tau^5),   tau = t / T

whose peak velocity is 1.875 A/T (at tau = 0.5) and peak acceleration 5.77 A/T^2
(10/sqrt(3), at tau = 0.211). Both joints share one duration, so the head moves along
a straight line in joint space and both arrive together.

Conventions: angles in radians, time in seconds from the start of the move, HeadYaw
positive turns LEFT, HeadPitch positive looks DOWN. Trajectory arrays are in
``joint_names`` order, ``("HeadPitch", "HeadYaw")`` by default, the order the head
controller's FollowJointTrajectory goal uses. Samples are at ``k / rate_hz`` for
k = 1..N (the start, t = 0, is the head's current position and is not a sample), so a
trajectory maps one to one onto trajectory points with ``time_from_start``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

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

HUMAN_HEAD_PEAK_ACCELERATION = math.radians(3000.0)
"""Ceiling on peak head acceleration, rad/s^2 (about 52 rad/s^2).

An assumption, not a figure from ``figures.md``: the order of magnitude reported for
human head movements. It only slows small moves: at 200°/s it binds below about 22°,
so small shifts take T ~ sqrt(A) rather than T ~ A (a 5° shift takes 0.10 s, not
0.05 s) and never jerk the head at the controller's full acceleration.
"""


def move_duration(
    amplitude_rad: float,
    peak_velocity: float,
    max_velocity: float,
    max_acceleration: float = HUMAN_HEAD_PEAK_ACCELERATION,
) -> float:
    """Duration (s) of a minimum-jerk move of one joint over ``amplitude_rad``.

    The longest of three floors:

    - velocity: ``1.875 * A / min(peak_velocity, max_velocity)`` (0.28 s for 30° and
      0.84 s for 90° at 200°/s), so the peak stays within the human-like setting and
      the joint's limit;
    - acceleration: ``sqrt(5.77 * A / max_acceleration)``, so peak acceleration stays
      human-like for small moves;
    - one controller cycle, :data:`CONTROL_PERIOD_S` (0.02 s), also for A = 0.
    """
    if not (math.isfinite(amplitude_rad) and amplitude_rad >= 0.0):
        raise ValueError(f"move_duration: amplitude {amplitude_rad!r} must be finite and >= 0")
    for name, value in (
        ("peak_velocity", peak_velocity),
        ("max_velocity", max_velocity),
        ("max_acceleration", max_acceleration),
    ):
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"move_duration: {name} = {value!r} must be finite and > 0")
    by_velocity = PEAK_VELOCITY_FACTOR * amplitude_rad / min(peak_velocity, max_velocity)
    by_acceleration = math.sqrt(PEAK_ACCELERATION_FACTOR * amplitude_rad / max_acceleration)
    return max(by_velocity, by_acceleration, CONTROL_PERIOD_S)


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
    (rad/s^2) are (N, 2). ``start`` is where the head is at t = 0. Arrays are copied
    and made read-only; construction refuses bad shapes and non-finite values.
    """

    joint_names: tuple[str, str] = JOINT_NAMES
    start: HeadAngles
    times: FloatArray
    positions: FloatArray
    velocities: FloatArray
    accelerations: FloatArray

    def __post_init__(self) -> None:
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


def minimum_jerk(
    start: HeadAngles,
    target: HeadAngles,
    peak_velocity: float,
    limits: JointLimits = PEPPER_HEAD,
    rate_hz: float = 50.0,
    *,
    max_acceleration: float = HUMAN_HEAD_PEAK_ACCELERATION,
) -> HeadTrajectory:
    """A minimum-jerk head move from ``start`` to ``target``, sampled at ``rate_hz``.

    ``target`` is clamped to ``limits`` (ValueError if non-finite); ``start`` must be
    finite (ValueError) and is clamped too, so that a reading a hair outside the range
    (sensor noise) cannot put a sample outside it. Both joints share the longer of
    their :func:`move_duration` (each within its own velocity limit and
    ``peak_velocity``), rounded up to whole samples. The last sample is exactly the
    clamped target with zero velocity and acceleration. A zero-amplitude move is one
    sample at one control period (0.02 s).
    """
    if not start.is_finite:
        raise ValueError(
            f"minimum_jerk: start yaw={start.yaw!r}, pitch={start.pitch!r} is not finite"
        )
    goal = clamp_head(target, limits)
    origin = clamp_head(start, limits)
    if not (math.isfinite(rate_hz) and rate_hz > 0.0):
        raise ValueError(f"minimum_jerk: rate_hz {rate_hz!r} must be finite and > 0")

    names = JOINT_NAMES
    p0 = np.array([origin.pitch, origin.yaw])
    p1 = np.array([goal.pitch, goal.yaw])
    amplitude = p1 - p0
    duration = max(
        move_duration(abs(amplitude[0]), peak_velocity, limits.pitch_velocity, max_acceleration),
        move_duration(abs(amplitude[1]), peak_velocity, limits.yaw_velocity, max_acceleration),
    )
    n = max(1, math.ceil(duration * rate_hz - 1e-9))
    duration = n / rate_hz
    times = np.arange(1, n + 1, dtype=np.float64) / rate_hz
    times[-1] = duration

    tau = (times / duration)[:, None]
    s = tau**3 * (10.0 + tau * (-15.0 + 6.0 * tau))
    ds = tau**2 * (30.0 + tau * (-60.0 + 30.0 * tau)) / duration
    dds = tau * (60.0 + tau * (-180.0 + 120.0 * tau)) / duration**2
    positions = p0 + amplitude * s
    velocities = amplitude * ds
    accelerations = amplitude * dds
    positions[-1] = p1
    velocities[-1] = 0.0
    accelerations[-1] = 0.0
    return HeadTrajectory(
        joint_names=names,
        start=origin,
        times=times,
        positions=positions,
        velocities=velocities,
        accelerations=accelerations,
    )
