"""Head and base motion: the head's peak velocity and jerk from ``/joint_states``, and
the simulator's counters of head goals, limit violations and base commands.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from attention_bt.metrics.scanning import FIXATION_SPEED_DEG_S
from attention_bt.metrics.trace import FloatArray, Trace


@dataclass(frozen=True)
class HeadMotion:
    peak_velocity_deg_s: float  # max over both joints of |dq/dt|
    peak_jerk_deg_s3: float  # max over both joints of |d3q/dt3|
    p99_jerk_deg_s3: float  # 99th percentile of |d3q/dt3| while moving


def head_motion(joints: Sequence[Sequence[float]], rate_hz: float = 50.0) -> HeadMotion:
    """Velocity and jerk of each joint from ``/joint_states``.

    Samples are ``(stamp, yaw, pitch)`` or ``(stamp, yaw, pitch, yaw_velocity,
    pitch_velocity)`` (radians, rad/s). With the velocities (the simulator publishes
    its model's, each over the model's own time step) the velocity is theirs and the
    jerk is their second difference; without, the velocity is the first difference of
    the positions and the jerk their third. Either is first resampled on a uniform
    ``rate_hz`` grid of the stamps (linear interpolation), so uneven publication does
    not become jerk. Positions over stamps are not enough for the peak velocity: the
    simulator stamps a sample a few milliseconds after computing it, by a varying
    amount under load, which reads as +-10 % at 200 deg/s."""
    if len(joints) < 5:
        return HeadMotion(0.0, 0.0, 0.0)
    j = np.array(sorted(tuple(x) for x in joints), dtype=np.float64)
    t = j[:, 0]
    grid = np.arange(t[0], t[-1], 1.0 / rate_hz)
    if len(grid) < 5:
        return HeadMotion(0.0, 0.0, 0.0)
    h = 1.0 / rate_hz
    have_velocity = j.shape[1] >= 5
    peak_v = peak_j = 0.0
    moving_jerks: list[FloatArray] = []
    for col in (1, 2):
        if have_velocity:
            v = np.degrees(np.interp(grid, t, j[:, col + 2]))
            jerk = np.diff(v, n=2) / h**2
            moving = np.abs(v[1:-1]) > FIXATION_SPEED_DEG_S
        else:
            q = np.degrees(np.interp(grid, t, j[:, col]))
            v = np.diff(q) / h
            jerk = np.diff(q, n=3) / h**3
            moving = np.abs(v[1:-1]) > FIXATION_SPEED_DEG_S
        peak_v = max(peak_v, float(np.max(np.abs(v))))
        peak_j = max(peak_j, float(np.max(np.abs(jerk))))
        moving_jerks.append(np.abs(jerk[moving[: len(jerk)]]))
    allj = np.concatenate(moving_jerks)
    p99 = float(np.percentile(allj, 99.0)) if len(allj) else 0.0
    return HeadMotion(peak_v, peak_j, p99)


def counter_delta(trace: Trace, group: str, name: str) -> int:
    """How much a simulator counter (``head_goals`` or ``base_commands``) grew in the run."""
    values = [int(r[group][name]) for r in trace.truth if group in r and name in r[group]]
    return values[-1] - values[0] if values else 0


def run_minutes(trace: Trace) -> float:
    return max(trace.end - trace.start, 1e-9) / 60.0
