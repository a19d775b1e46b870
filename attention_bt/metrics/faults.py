"""A head controller that does not do what it was told: how soon the gaze is back on
the person after the fault, and whether goals were planned from where the head was not.

Both come from the simulator's ground truth: ``head_fault`` (is the fault window open)
and ``head_goals.stale_start_goals`` (goals whose first point, when they took effect,
was more than 0.05 rad from the measured head and out of the joint's reach in the time
given: planned from a commanded plan the head never carried out; see
:mod:`attention_bt.sim.head`).
"""

from __future__ import annotations

from dataclasses import dataclass

from attention_bt.metrics.trace import Trace, aimed_at

RECOVERED_WITHIN_DEG = 4.0
"""The gaze is back once the optical axis is this close to a face."""


@dataclass(frozen=True)
class FaultRecovery:
    """One fault run: when the window closed (wall s), how long until the gaze was on a
    face again (None: never, in the run), and the goals planned from a stale pose."""

    ended: float | None
    recovery_s: float | None
    stale_goals: int


def fault_recovery(trace: Trace, within_deg: float = RECOVERED_WITHIN_DEG) -> FaultRecovery:
    """The fault run's recovery: from the first truth record after the fault window
    closed to the first one with the optical axis within ``within_deg`` of a face."""
    ended = None
    was_active = False
    recovered = None
    for r in trace.truth:
        fault = r.get("head_fault") or {}
        active = bool(fault.get("active"))
        if was_active and not active and ended is None:
            ended = float(r["wall"])
        was_active = was_active or active
        if ended is not None and recovered is None and aimed_at(r, within_deg) is not None:
            recovered = float(r["wall"])
    stale = 0
    if trace.truth:
        stale = int((trace.truth[-1].get("head_goals") or {}).get("stale_start_goals", 0))
    recovery = None if ended is None or recovered is None else recovered - ended
    return FaultRecovery(ended, recovery, stale)
