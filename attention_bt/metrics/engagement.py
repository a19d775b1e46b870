"""Social mode's engagement modes: staying with the engaged person, and glancing at a
new voice and coming back.

Both count ground-truth records aimed at a face by the social metrics' criterion
(:func:`~attention_bt.metrics.trace.aimed_at`: the face nearest the optical axis, if
within :data:`~attention_bt.metrics.trace.ON_FACE_WITHIN_DEG`, 5 deg), after the
warm-up (:data:`~attention_bt.metrics.trace.WARMUP_S`); voices are the script's
onsets (:func:`~attention_bt.metrics.social.speech_onsets`).

The engaged person is given, or else the one nearest the robot
(:func:`engaged_person`): the scenario for these figures
(``scenarios/engaged_two_talking.yaml``) puts one person close ahead, the only one
within the engaged distance, and two farther off who talk.

``fully_engaged_share``
    Of the ground-truth time after the warm-up with the engaged person present, the
    share in which the camera is aimed at their face (:func:`engaged_share`). Each
    record stands for one truth period (0.1 s).

``glance_return_s`` and ``glances_missed``
    For each onset of a voice other than the engaged person's after the warm-up
    (:func:`glances`): the glance is the first record from the onset, before the
    speech ends plus :data:`GLANCE_GRACE_S` and before the next such voice begins, aimed
    at the speaker's face; the return is the first record after the glance aimed at
    the engaged person's face, before the next voice begins. ``glance_return_s`` is the
    time from the onset to the return (a glance that is not back before the next voice
    counts as infinite in a median); a voice with no glance is *missed*. A voice whose
    outcome the end of the recording cuts off is left out.

Times in the trace's wall-clock seconds.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from attention_bt.metrics.social import Onset, speech_onsets
from attention_bt.metrics.trace import (
    ON_FACE_WITHIN_DEG,
    WARMUP_S,
    Trace,
    aimed_at,
    truth_period,
)

GLANCE_GRACE_S = 1.0
"""A glance may begin up to this long after the voice ends (s), as orienting's grace."""


def _distances(record: Mapping[str, Any]) -> dict[str, float]:
    return {str(p["id"]): float(p["distance_m"]) for p in record.get("people", [])}


def engaged_person(trace: Trace, *, warmup_s: float = WARMUP_S) -> str | None:
    """The person nearest the robot: the smallest median ``distance_m`` over the
    ground-truth records after the warm-up (None if nobody is there)."""
    seen: dict[str, list[float]] = {}
    for r in trace.truth_in(trace.start + warmup_s, trace.end):
        for pid, d in _distances(r).items():
            seen.setdefault(pid, []).append(d)
    if not seen:
        return None
    return min(sorted(seen), key=lambda pid: statistics.median(seen[pid]))


@dataclass(frozen=True)
class EngagedShare:
    """Time (s) after the warm-up with ``person`` present, the part of it aimed at
    their face, and the part aimed at another face."""

    person: str | None
    present_s: float
    on_s: float
    others_s: float

    @property
    def share(self) -> float:
        return self.on_s / self.present_s if self.present_s > 0 else math.nan


def engaged_share(
    trace: Trace,
    person: str | None = None,
    *,
    within_deg: float = ON_FACE_WITHIN_DEG,
    warmup_s: float = WARMUP_S,
) -> EngagedShare:
    """The share of the run the camera stays on ``person``'s face (module docstring);
    ``person`` None: :func:`engaged_person`."""
    who = person if person is not None else engaged_person(trace, warmup_s=warmup_s)
    records = trace.truth_in(trace.start + warmup_s, trace.end)
    dt = truth_period(records)
    present = on = others = 0.0
    for r in records:
        if who is None or who not in _distances(r):
            continue
        present += dt
        aimed = aimed_at(r, within_deg)
        if aimed == who:
            on += dt
        elif aimed is not None:
            others += dt
    return EngagedShare(who, present, on, others)


@dataclass(frozen=True)
class Glance:
    """A new voice and what the gaze did: seconds from its onset to the first record
    on the speaker's face (``glanced``, None: no glance) and to the first record back
    on the engaged person's face after it (``returned``, None: not back before the
    next voice, or no glance)."""

    onset: float
    speaker: str
    glanced: float | None
    returned: float | None


def _first_aimed(
    records: Sequence[Mapping[str, Any]], who: str, after: float, before: float, within: float
) -> float | None:
    for r in records:
        wall = float(r["wall"])
        if wall < after:
            continue
        if wall >= before:
            return None
        if aimed_at(r, within) == who:
            return wall
    return None


def glances(
    trace: Trace,
    engaged: str | None = None,
    *,
    within_deg: float = ON_FACE_WITHIN_DEG,
    warmup_s: float = WARMUP_S,
    grace_s: float = GLANCE_GRACE_S,
) -> list[Glance]:
    """Each new voice after the warm-up and whether the gaze glanced at the speaker
    and came back to ``engaged`` (module docstring; None: :func:`engaged_person`)."""
    who = engaged if engaged is not None else engaged_person(trace, warmup_s=warmup_s)
    voices: list[Onset] = [o for o in speech_onsets(trace) if o.person != who]
    records = trace.truth
    out: list[Glance] = []
    for k, onset in enumerate(voices):
        if onset.time < trace.start + warmup_s or onset.time >= trace.end or who is None:
            continue
        next_voice = next((o.time for o in voices[k + 1 :] if o.time > onset.time), math.inf)
        glance_by = min(onset.end + grace_s, next_voice)
        at = _first_aimed(records, onset.person, onset.time, glance_by, within_deg)
        if at is None:
            if glance_by > trace.end:
                continue  # the recording ended first: not known
            out.append(Glance(onset.time, onset.person, None, None))
            continue
        back = _first_aimed(records, who, at, next_voice, within_deg)
        if back is None and next_voice > trace.end:
            continue  # the recording ended before the return or the next voice
        returned = None if back is None else back - onset.time
        out.append(Glance(onset.time, onset.person, at - onset.time, returned))
    return out
