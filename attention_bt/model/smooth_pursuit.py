"""Smooth pursuit: the head moves *with* a walker, it does not step after them.

One concept, from how people follow a moving target (Lisberger et al. 1987, Annu Rev
Neurosci 10:97): smooth pursuit matches the eye's and head's *velocity* to the
target's, and a catch-up correction closes what is left of the position error. A
head that follows a walker by a minimum-jerk move to each newly predicted place
(:mod:`~attention_bt.model.superposition`) lags them: a sum of rest-to-rest steps
added at the message rate trails their line by half a step's duration, more once the
steps' jerks, which add up where they overlap, stretch them (4-8 deg behind a walker
at 29 deg/s in the simulator, with the aim itself 0-3 deg ahead), and turning round
after a walker who turned round took the head 0.5 s more than its aim.

:func:`pursue` instead plans from the commanded state at ``now`` (position, velocity,
acceleration) one quintic that ends *on the target's line, at its velocity*: the
shortest (whole control cycles) whose every point stays within the joint ranges and
the velocity, acceleration and jerk ceilings; then it rides the line for
:data:`HORIZON_S` (the head keeps pursuing through a missed message or two, as
people's pursuit outlasts a target's brief disappearance), then comes to rest as
:meth:`~attention_bt.model.superposition.GazePlan.measured` stops a turning head.
A head pursuing at constant speed has no acceleration to undo, so planning anew from
its state at each message steps nothing. The next message replans, well before the
ride ends.

Arrays are (pitch, yaw), :data:`~attention_bt.model.motion.JOINT_NAMES` order, rad;
times are seconds of the injected clock.
"""

from __future__ import annotations

import math

import numpy as np

from attention_bt.model.geometry import FloatArray, HeadAngles
from attention_bt.model.limits import PEPPER_HEAD, JointLimits, clamp_head
from attention_bt.model.motion import (
    CONTROL_PERIOD_S,
    HUMAN_HEAD_PEAK_ACCELERATION,
    HUMAN_HEAD_PEAK_JERK,
)
from attention_bt.model.superposition import Ceilings, GazePlan, Segment

HORIZON_S = 0.3
"""How long a pursuit plan rides the target's line after reaching it: three face
messages at 10 Hz, so one or two missed messages do not stop the head (each new one
replans long before the ride ends)."""

SHORTEST_CATCH_UP_S = 0.3
"""The catch-up onto the line takes at least this long, for the loop's sake. A face
message is posed with the head of its capture time as the *assumed* latency dates it;
a latency ``dL`` off misplaces the face by ``dL`` times the head's speed, and while the
head accelerates that error moves, by ``dL`` times its acceleration: a catch-up over
``T`` seconds feeds back ``dL / T`` of the velocity it corrects. With the latency
0.15 s off (the issue's 0-0.3 s around the configured 0.15), a 0.1 s catch-up fed
back 1.5 times: the head ran away from a walker to 120 deg in 2 s. At 0.3 s the loop
gain is 0.5, and a large catch-up (a walker who turned round) needs that long under
the jerk ceiling anyway."""

LONGEST_CATCH_UP_S = 1.0
"""The longest catch-up onto the line that is tried; a state that reaches it in none
(its acceleration too large to undo under the jerk ceiling, or the line out of range)
is not pursued: :func:`pursue` returns None."""

_AFTER_S = 1e-6  # each piece starts this long after the one before ends (no double count)
_PROBE = 24  # check points per candidate catch-up


def quintic_to_state(
    velocity0: FloatArray,
    acceleration0: FloatArray,
    distance: FloatArray,
    velocity1: FloatArray,
    duration: float,
) -> FloatArray:
    """(6, J) coefficients, in powers of time, of the quintics from (0, ``velocity0``,
    ``acceleration0``) to (``distance``, ``velocity1``, 0) in ``duration`` s: the
    minimum-jerk curve between those two states."""
    d, v0, a0, v1, t = distance, velocity0, acceleration0, velocity1, duration
    return np.array(
        [
            np.zeros_like(d),
            v0,
            a0 / 2.0,
            (20.0 * d - (8.0 * v1 + 12.0 * v0) * t - 3.0 * a0 * t * t) / (2.0 * t**3),
            (-30.0 * d + (14.0 * v1 + 16.0 * v0) * t + 3.0 * a0 * t * t) / (2.0 * t**4),
            (12.0 * d - 6.0 * (v1 + v0) * t - a0 * t * t) / (2.0 * t**5),
        ]
    )


def stop_duration(speed: float, max_acceleration: float, max_jerk: float) -> float:
    """The shortest whole-cycle time in which a minimum-jerk stop from ``speed``
    (rad/s) keeps its peak acceleration (``1.5 v / T``) and jerk (``6 v / T^2``)
    within the ceilings."""
    need = max(1.5 * speed / max_acceleration, math.sqrt(6.0 * speed / max_jerk))
    return max(1, math.ceil(need / CONTROL_PERIOD_S - 1e-9)) * CONTROL_PERIOD_S


def pursue(
    plan: GazePlan,
    now: float,
    target: HeadAngles,
    rate: HeadAngles,
    peak_velocity: float,
    limits: JointLimits = PEPPER_HEAD,
    *,
    max_acceleration: float = HUMAN_HEAD_PEAK_ACCELERATION,
    max_jerk: float = HUMAN_HEAD_PEAK_JERK,
    horizon_s: float = HORIZON_S,
) -> GazePlan | None:
    """The plan that takes the head from ``plan``'s commanded state at ``now`` onto
    the line ``target + rate * (t - now)`` (base-frame angles, rad and rad/s), rides
    it for ``horizon_s`` (less if the joint ranges end sooner) and comes to rest (see
    the module text). None when no catch-up of up to :data:`LONGEST_CATCH_UP_S` fits
    the ceilings, or the line leaves the joint ranges at once: then pursuit is not
    the move (the caller makes a minimum-jerk move to the target instead)."""
    values = (now, target.yaw, target.pitch, rate.yaw, rate.pitch)
    if not all(math.isfinite(v) for v in values):
        raise ValueError(f"pursue: non-finite input {values!r}")
    ceilings = Ceilings.of(limits, peak_velocity, max_acceleration, max_jerk)
    r = np.clip(np.array([rate.pitch, rate.yaw]), -ceilings.velocity, ceilings.velocity)
    q0 = np.array([target.pitch, target.yaw])
    if np.any(q0 < ceilings.low) or np.any(q0 > ceilings.high):
        return None
    state = plan.state(now)
    p0, v0, a0 = state.positions, state.velocities, state.accelerations
    brake = stop_duration(float(np.max(np.abs(r))), max_acceleration, max_jerk)
    shortest = round(SHORTEST_CATCH_UP_S / CONTROL_PERIOD_S)
    for cycles in range(shortest, round(LONGEST_CATCH_UP_S / CONTROL_PERIOD_S) + 1):
        catch_up = cycles * CONTROL_PERIOD_S
        ride = _ride(q0 + r * catch_up, r, brake, horizon_s, ceilings)
        if ride is None:
            return None  # the line leaves the ranges before the head could reach it
        coeffs = quintic_to_state(v0, a0, q0 + r * catch_up - p0, r, catch_up)
        if _fits(coeffs, p0, catch_up, ceilings):
            return _plan(now, p0, coeffs, catch_up, r, ride, brake, limits)
    return None


def _ride(
    start: FloatArray, r: FloatArray, brake: float, horizon: float, ceilings: Ceilings
) -> float | None:
    """How long to ride the line from ``start`` (at velocity ``r``) so that the stop
    after it still ends within the joint ranges: ``horizon`` or less; None if the
    stop alone would leave them."""
    ride = horizon
    for k in range(2):
        if r[k] == 0.0:
            continue
        bound = ceilings.high[k] if r[k] > 0 else ceilings.low[k]
        room = (bound - start[k]) / r[k] - brake / 2.0  # time until the stop must begin
        ride = min(ride, room)
    return ride if ride >= 0.0 else None


def _fits(coeffs: FloatArray, p0: FloatArray, duration: float, ceilings: Ceilings) -> bool:
    t = np.linspace(0.0, duration, _PROBE)[:, None]
    c = coeffs
    p = p0 + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))))
    v = c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])))
    a = 2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5]))
    j = 6 * c[3] + t * (24 * c[4] + t * 60 * c[5])
    slack = 1.0 + 1e-6
    return bool(
        np.all(p >= ceilings.low - 1e-9)
        and np.all(p <= ceilings.high + 1e-9)
        and np.all(np.abs(v) <= ceilings.velocity * slack)
        and np.all(np.abs(a) <= ceilings.acceleration * slack)
        and np.all(np.abs(j) <= ceilings.jerk * slack)
    )


def _plan(
    now: float,
    p0: FloatArray,
    coeffs: FloatArray,
    catch_up: float,
    r: FloatArray,
    ride: float,
    brake: float,
    limits: JointLimits,
) -> GazePlan:
    """The catch-up, the ride and the stop as one :class:`GazePlan` from ``p0``."""
    zero = np.zeros(2)
    pieces = [Segment(now, catch_up, coeffs)]
    t = now + catch_up + _AFTER_S
    if ride > 0.0:
        ramp = np.array([zero, r, zero, zero, zero, zero])
        pieces.append(Segment(t, ride, ramp))
        t += ride + _AFTER_S
    pieces.append(Segment(t, brake, quintic_to_state(r, zero, r * brake / 2.0, zero, brake)))
    rest = p0 + sum((s.offset for s in pieces), np.zeros(2))
    goal = clamp_head(HeadAngles(yaw=float(rest[1]), pitch=float(rest[0])), limits)
    return GazePlan(np.array(p0, dtype=np.float64), tuple(pieces), goal)
