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
from dataclasses import replace

import numpy as np

from attention_bt.model.geometry import FloatArray, HeadAngles
from attention_bt.model.limits import PEPPER_HEAD, JointLimits, clamp_head
from attention_bt.model.motion import (
    CONTROL_PERIOD_S,
    HUMAN_HEAD_PEAK_ACCELERATION,
    HUMAN_HEAD_PEAK_JERK,
    quintic_coefficients,
)
from attention_bt.model.superposition import Ceilings, GazePlan, Segment, stop_segment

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
    stop = stop_segment(0.0, r, max_acceleration, max_jerk)
    zero = np.zeros(2)  # a segment starts at zero: the plan's rest is p0
    shortest = round(SHORTEST_CATCH_UP_S / CONTROL_PERIOD_S)
    for cycles in range(shortest, round(LONGEST_CATCH_UP_S / CONTROL_PERIOD_S) + 1):
        catch_up = cycles * CONTROL_PERIOD_S
        ride = _ride(q0 + r * catch_up, r, stop.duration, horizon_s, ceilings)
        if ride is None:
            return None  # the line leaves the ranges before the head could reach it
        coeffs = quintic_coefficients(zero, v0, a0, q0 + r * catch_up - p0, catch_up, r)
        onto = GazePlan(p0, (Segment(now, catch_up, coeffs),))
        if onto.fits(now, ceilings, ceilings.jerk):
            return _plan(onto, r, ride, stop, limits)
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


def _plan(
    onto: GazePlan, r: FloatArray, ride: float, stop: Segment, limits: JointLimits
) -> GazePlan:
    """The catch-up ``onto`` the line, the ride along it at ``r`` and the ``stop``."""
    catch_up = onto.segments[0]
    pieces = [catch_up]
    t = catch_up.end + _AFTER_S
    if ride > 0.0:
        zero = np.zeros(2)
        pieces.append(Segment(t, ride, np.array([zero, r, zero, zero, zero, zero])))
        t += ride + _AFTER_S
    pieces.append(replace(stop, start=t))
    rest = onto.rest + sum((s.offset for s in pieces), np.zeros(2))
    goal = clamp_head(HeadAngles(yaw=float(rest[1]), pitch=float(rest[0])), limits)
    return GazePlan(onto.rest, tuple(pieces), goal)
