"""Head and base motion: the head's peak velocity and jerk from ``/joint_states``, how
that jerk compares with a single smooth move's, steps in the head's velocity, and the
simulator's counters of head goals, limit violations and base commands.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from attention_bt.metrics.scanning import FIXATION_SPEED_DEG_S, Fixation, fixations
from attention_bt.metrics.trace import FloatArray, Trace
from attention_bt.model.geometry import HeadAngles
from attention_bt.model.motion import HUMAN_HEAD_PEAK_ACCELERATION, minimum_jerk

STEP_PERIOD_S = 0.02  # one /joint_states period at 50 Hz
STEP_TOLERANCE = 0.10  # a velocity change this much beyond the acceleration ceiling: a step


@dataclass(frozen=True)
class HeadMotion:
    peak_velocity_deg_s: float  # max over both joints of |dq/dt|
    peak_jerk_deg_s3: float  # max over both joints of |d3q/dt3|
    p99_jerk_deg_s3: float  # 99th percentile of |d3q/dt3| while moving


def head_motion(joints: Sequence[Sequence[float]], rate_hz: float = 50.0) -> HeadMotion:
    """Velocity and jerk of each joint from ``/joint_states``.

    Samples are ``(stamp, yaw, pitch)`` or ``(stamp, yaw, pitch, yaw_velocity,
    pitch_velocity)`` (radians, rad/s). With the velocities (the simulator publishes
    its model's: the distance its joint moved in its last step over that step's
    length) the velocity is theirs and the jerk is their second difference; without,
    the velocity is the first difference of the positions and the jerk their third.
    Either is first resampled on a uniform ``rate_hz`` grid (linear interpolation),
    so uneven publication does not become jerk. A published velocity is the mean over
    the step that ends at its stamp, so it is placed in the middle of that step, half
    way between its stamp and the one before (the first sample, whose step is not
    known, is dropped): placed at its stamp, a late step (34 ms, then 6 ms, on a
    loaded machine) would shift it by 7 ms, and in a move accelerating at 1000 deg/s^2
    read as a jerk of about 17 000 deg/s^3, more than a smooth move's peak. Positions
    over stamps are not enough for the peak velocity: the simulator stamps a sample a
    few milliseconds after computing it, by a varying amount under load, which reads
    as +-10 % at 200 deg/s."""
    if len(joints) < 5:
        return HeadMotion(0.0, 0.0, 0.0)
    j = np.array(sorted(tuple(x) for x in joints), dtype=np.float64)
    have_velocity = j.shape[1] >= 5
    if have_velocity:
        t = (j[1:, 0] + j[:-1, 0]) / 2.0  # the middle of each sample's step
        j = j[1:]
    else:
        t = j[:, 0]
    grid = np.arange(t[0], t[-1], 1.0 / rate_hz)
    if len(grid) < 5:
        return HeadMotion(0.0, 0.0, 0.0)
    h = 1.0 / rate_hz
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


def _sorted_joints(joints: Sequence[Sequence[float]]) -> FloatArray:
    return np.array(sorted(tuple(x) for x in joints), dtype=np.float64)


def head_fixations(joints: Sequence[Sequence[float]]) -> list[Fixation]:
    """The head's rest positions: intervals of at least 0.25 s in which the head joints
    (yaw, pitch in degrees, over the ``/joint_states`` stamps) move slower than 3 deg/s
    (:func:`~attention_bt.metrics.scanning.fixations` on the joints rather than on the
    camera's world direction, so a base turn does not move them). ``yaw_deg`` and
    ``pitch_deg`` of each are the joints' mean over it."""
    if len(joints) < 2:
        return []
    j = _sorted_joints(joints)
    return fixations(j[:, 0], np.degrees(j[:, 1]), np.degrees(j[:, 2]))


@dataclass(frozen=True)
class LargestMove:
    """The largest head move between two consecutive rest positions: from ``start``
    (the fixation it left) to ``yaw_deg``/``pitch_deg``, the point furthest from it
    before the next fixation (that fixation's position, or further out when the head
    overshot or went out and came back), and how far (deg): the larger of the two
    joints' travel, ``max(|dyaw|, |dpitch|)``, which sets a minimum-jerk move's
    duration and so its peak jerk."""

    start: Fixation
    yaw_deg: float
    pitch_deg: float
    amplitude_deg: float


def largest_move(joints: Sequence[Sequence[float]]) -> LargestMove | None:
    """The largest distance the head travels from one rest position
    (:func:`head_fixations`) before it comes to the next: the distance between the
    two, or the furthest the head got from the first on the way when that is more (a
    realignment turns the head out and back under a base turn without resting
    between: 60 deg out and back to 0 is a 60 deg move, not none). None with fewer
    than two rest positions."""
    fix = head_fixations(joints)
    if len(fix) < 2:
        return None
    j = _sorted_joints(joints)
    t, yaw, pitch = j[:, 0], np.degrees(j[:, 1]), np.degrees(j[:, 2])
    best: LargestMove | None = None
    for a, b in zip(fix, fix[1:], strict=False):
        sel = (t >= a.end) & (t <= b.start)
        points = [(b.yaw_deg, b.pitch_deg)] + list(zip(yaw[sel], pitch[sel], strict=True))
        for y, q in points:
            amp = max(abs(y - a.yaw_deg), abs(q - a.pitch_deg))
            if best is None or amp > best.amplitude_deg:
                best = LargestMove(a, float(y), float(q), float(amp))
    return best


def smooth_move_samples(
    start: HeadAngles, target: HeadAngles, peak_velocity: float, rate_hz: float = 50.0
) -> list[tuple[float, float, float, float, float]]:
    """A single smooth move from ``start`` to ``target`` as ``/joint_states`` would show
    it: the controller's minimum-jerk move from rest
    (:func:`attention_bt.model.motion.minimum_jerk` at ``peak_velocity``, rad/s),
    its samples at ``rate_hz`` as ``(t, yaw, pitch, yaw_velocity, pitch_velocity)``
    with 0.1 s at rest before and after."""
    traj = minimum_jerk(start, target, peak_velocity, rate_hz=rate_hz)
    iy, ip = traj.joint_names.index("HeadYaw"), traj.joint_names.index("HeadPitch")
    lead = round(0.1 * rate_hz)
    rows = [(k / rate_hz, start.yaw, start.pitch, 0.0, 0.0) for k in range(lead + 1)]
    t0 = lead / rate_hz
    for t, q, v in zip(traj.times, traj.positions, traj.velocities, strict=True):
        rows.append((t0 + float(t), float(q[iy]), float(q[ip]), float(v[iy]), float(v[ip])))
    end = rows[-1][0]
    goal = traj.target
    rows.extend((end + k / rate_hz, goal.yaw, goal.pitch, 0.0, 0.0) for k in range(1, lead + 1))
    return rows


def smooth_move_peak_jerk(
    start: HeadAngles, target: HeadAngles, peak_velocity: float, rate_hz: float = 50.0
) -> float:
    """Peak jerk (deg/s^3) of a single smooth move from ``start`` to ``target``
    (:func:`smooth_move_samples`), measured by :func:`head_motion` as a run's is."""
    return head_motion(smooth_move_samples(start, target, peak_velocity, rate_hz)).peak_jerk_deg_s3


REFERENCE_STEP_DEG = 1.0
"""Amplitudes tried for the jerkiest smooth move up to a run's largest: 1 deg apart."""


@dataclass(frozen=True)
class JerkRatio:
    """A run's peak jerk over that of the jerkiest single smooth move of an amplitude
    up to the run's largest (``reference_deg_s3``, at ``reference_amplitude_deg``),
    and over that of the move of the largest amplitude itself (``largest_deg_s3``)."""

    peak_jerk_deg_s3: float
    reference_deg_s3: float
    amplitude_deg: float
    reference_amplitude_deg: float
    largest_deg_s3: float

    @property
    def ratio(self) -> float:
        return self.peak_jerk_deg_s3 / self.reference_deg_s3

    @property
    def ratio_at_largest(self) -> float:
        """Over the smooth move of the largest amplitude only (issue 12's first
        definition, which takes the largest move to be the jerkiest)."""
        return self.peak_jerk_deg_s3 / self.largest_deg_s3


def peak_jerk_ratio(joints: Sequence[Sequence[float]], peak_velocity: float) -> JerkRatio | None:
    """The run's peak jerk (:func:`head_motion`) over the peak jerk of the jerkiest
    single smooth move the run could have made: a move of any amplitude up to the
    run's largest.

    The run's largest amplitude is the largest distance between consecutive rest
    positions of the head, or further when the head went out further on the way
    (:func:`largest_move`). A single smooth move is the minimum-jerk move from rest
    that the controller's motion law makes (at ``peak_velocity``, rad/s, the node's
    configured peak, 200 deg/s by default), sampled at 50 Hz and measured by the same
    :func:`head_motion` (:func:`smooth_move_peak_jerk`), so both sides are read alike;
    the moves tried go from the largest move's rest position along its direction,
    every :data:`REFERENCE_STEP_DEG` up to its amplitude.

    Why not the largest move alone: at a fixed peak velocity a minimum-jerk move's
    peak jerk falls as ``1 / A^2`` once the velocity sets its duration (above about
    60 deg at 200 deg/s), while below that the jerk ceiling holds it about level. A
    106 deg turn jerks 5 600 deg/s^3, an ordinary 45 deg shift 10 800: a run with both
    read 1.9 with no retarget at all. The ratio over the largest move alone is kept
    as :attr:`JerkRatio.ratio_at_largest`. None when the head never rested twice."""
    move = largest_move(joints)
    if move is None:
        return None
    start = HeadAngles(math.radians(move.start.yaw_deg), math.radians(move.start.pitch_deg))
    end = HeadAngles(math.radians(move.yaw_deg), math.radians(move.pitch_deg))
    largest = smooth_move_peak_jerk(start, end, peak_velocity)
    if largest <= 0.0:
        return None
    reference, at = largest, move.amplitude_deg
    steps = int(move.amplitude_deg // REFERENCE_STEP_DEG)
    for k in range(1, steps + 1):
        f = k * REFERENCE_STEP_DEG / move.amplitude_deg
        part = HeadAngles(
            start.yaw + f * (end.yaw - start.yaw), start.pitch + f * (end.pitch - start.pitch)
        )
        jerk = smooth_move_peak_jerk(start, part, peak_velocity)
        if jerk > reference:
            reference, at = jerk, k * REFERENCE_STEP_DEG
    return JerkRatio(
        head_motion(joints).peak_jerk_deg_s3, reference, move.amplitude_deg, at, largest
    )


@dataclass(frozen=True)
class VelocityStep:
    """Two consecutive ``/joint_states`` velocities of one joint further apart than the
    acceleration ceiling allows: at ``t`` (the later sample), ``joint`` ("yaw" or
    "pitch"), from ``before`` to ``after`` (deg/s) within ``dt`` seconds."""

    t: float
    joint: str
    before: float
    after: float
    dt: float


def velocity_steps(
    joints: Sequence[Sequence[float]],
    *,
    max_acceleration: float = HUMAN_HEAD_PEAK_ACCELERATION,
    tolerance: float = STEP_TOLERANCE,
    period_s: float = STEP_PERIOD_S,
) -> list[VelocityStep]:
    """Steps in the head's velocity: consecutive ``/joint_states`` samples (50 Hz,
    sorted by stamp) whose velocity field (the simulator's model velocity) differs, on
    either joint, by more than ``(1 + tolerance) * max_acceleration * max(period_s,
    dt)``, ``dt`` being the two stamps' separation: more than the acceleration ceiling
    (:data:`attention_bt.model.motion.HUMAN_HEAD_PEAK_ACCELERATION`, 3000 deg/s^2)
    allows in one 20 ms sample, or in the longer gap when a sample is late or missing,
    plus 10 % for round-off and the model's uneven steps. With the defaults the
    threshold is 66 deg/s between two samples 20 ms apart. Samples without
    velocities (4 fields or fewer) give no steps."""
    if len(joints) < 2 or any(len(x) < 5 for x in joints):
        return []
    j = _sorted_joints(joints)
    dt = np.diff(j[:, 0])
    allowed = (1.0 + tolerance) * max_acceleration * np.maximum(period_s, dt)
    out: list[VelocityStep] = []
    for col, name in ((3, "yaw"), (4, "pitch")):
        dv = np.abs(np.diff(j[:, col]))
        for k in np.flatnonzero(dv > allowed):
            out.append(
                VelocityStep(
                    float(j[k + 1, 0]),
                    name,
                    math.degrees(float(j[k, col])),
                    math.degrees(float(j[k + 1, col])),
                    float(dt[k]),
                )
            )
    return sorted(out, key=lambda s: s.t)


def counter_delta(trace: Trace, group: str, name: str) -> int:
    """How much a simulator counter (``head_goals`` or ``base_commands``) grew in the run."""
    values = [int(r[group][name]) for r in trace.truth if group in r and name in r[group]]
    return values[-1] - values[0] if values else 0


def run_minutes(trace: Trace) -> float:
    return max(trace.end - trace.start, 1e-9) / 60.0
