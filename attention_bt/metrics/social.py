"""Social mode: orienting to a voice, time on faces, each person's share, dwells, and
the head's gaze shifts onto faces (reversals on the way, aim once settled).

Onsets come from the script (or the ground truth's ``speaking`` flags); orienting,
gaze shifts and settled aims are timed at joint rate on the
:class:`~attention_bt.metrics.trace.Dense` view; shares and dwells count ground-truth
samples aimed at a face.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from attention_bt.metrics.scanning import Fixation, fixations
from attention_bt.metrics.trace import (
    ON_FACE_WITHIN_DEG,
    WARMUP_S,
    Dense,
    FloatArray,
    Trace,
    aimed_at,
    dense_view,
    truth_period,
)

ORIENT_WITHIN_DEG = 10.0  # the optical axis this close to a speaker: oriented
DWELL_MIN_S = 0.2  # a shorter run on a face is a sweep across it, not a dwell


@dataclass(frozen=True)
class Onset:
    time: float
    person: str
    end: float  # end of that speech interval (wall time)


def speech_onsets(trace: Trace) -> list[Onset]:
    """Each start of a person's speech: from the script when the trace has it, else
    the first ground-truth sample whose ``speaking`` list names them."""
    onsets: list[Onset] = []
    if trace.speech:
        for pid, intervals in trace.speech.items():
            onsets.extend(Onset(s, pid, e) for s, e in intervals)
        return sorted(onsets, key=lambda o: o.time)
    prev: set[str] = set()
    started: dict[str, float] = {}
    for r in trace.truth:
        now = {str(p) for p in r.get("speaking", [])}
        for pid in now - prev:
            started[pid] = r["wall"]
        for pid in prev - now:
            onsets.append(Onset(started.pop(pid), pid, r["wall"]))
        prev = now
    for pid, s in started.items():
        onsets.append(Onset(s, pid, trace.end))
    return sorted(onsets, key=lambda o: o.time)


@dataclass(frozen=True)
class OrientEvent:
    """A voice onset and how long the camera took to come within 10 deg of the speaker.

    ``latency`` is None if it did not before the speech ended (plus ``grace``).
    ``in_view``: the speaker's face was inside the camera's horizontal view at onset.
    ``face_in_view``: another person's face was in view at onset (the spec ignores an
    out-of-view voice then). ``reaction``: onset to the first joint sample from which
    the off-axis angle to the speaker only falls, by 2 deg or more, until the
    camera is within 10 deg (the move that got there started): what is left of
    ``latency`` is the head's travel.
    """

    onset: float
    person: str
    latency: float | None
    start_off_deg: float
    in_view: bool
    face_in_view: bool
    reaction: float | None = None  # onset -> the head starts closing on the speaker


def orient_events(
    trace: Trace,
    dense: Dense | None = None,
    *,
    within_deg: float = ORIENT_WITHIN_DEG,
    warmup_s: float = WARMUP_S,
    half_hfov_deg: float = 34.75,
    grace_s: float = 1.0,
) -> list[OrientEvent]:
    """Time from each voice onset to the optical axis within ``within_deg`` of the
    speaker's face, at joint rate. Onsets in the first ``warmup_s`` of the run, and
    those where the camera is already within ``within_deg``, are left out."""
    dense = dense or dense_view(trace)
    events: list[OrientEvent] = []
    if len(dense.t) == 0:
        return events
    for onset in speech_onsets(trace):
        if onset.time < trace.start + warmup_s or onset.time >= trace.end:
            continue
        off = dense.off_axis.get(onset.person)
        if off is None:
            continue
        k0 = int(np.searchsorted(dense.t, onset.time))
        if k0 >= len(dense.t) or not np.isfinite(off[k0]):
            continue
        start_off = float(off[k0])
        if start_off <= within_deg:
            continue
        rec = _truth_at(trace, onset.time)
        in_view = False
        others = False
        for p in rec.get("people", []) if rec else []:
            inside = abs(float(p["camera_yaw_deg"])) <= half_hfov_deg and bool(p.get("visible"))
            if str(p["id"]) == onset.person:
                in_view = inside
            elif inside:
                others = True
        deadline = min(onset.end + grace_s, trace.end)
        latency: float | None = None
        for k in range(k0, len(dense.t)):
            if dense.t[k] > deadline:
                break
            if np.isfinite(off[k]) and off[k] <= within_deg:
                latency = float(dense.t[k] - onset.time)
                break
        if latency is None and onset.end + grace_s > trace.end:
            continue  # the recording ended first: not known
        reaction = None
        if latency is not None:
            k1 = int(np.searchsorted(dense.t, onset.time + latency))
            j = k1
            while j > k0 and off[j - 1] > off[j] + 1e-6:
                j -= 1  # back along the final approach to where it began
            if off[j] - off[k1] >= 2.0:
                reaction = float(dense.t[j] - onset.time)
        events.append(
            OrientEvent(onset.time, onset.person, latency, start_off, in_view, others, reaction)
        )
    return events


def _truth_at(trace: Trace, t: float) -> dict[str, Any] | None:
    best = None
    for r in trace.truth:
        if r["wall"] <= t + 0.05:
            best = r
        else:
            break
    return best


@dataclass(frozen=True)
class Shares:
    """Social time (s) with someone present, time on some face, and per person."""

    social_s: float
    on_face_s: float
    per_person_s: dict[str, float]
    off_moving_s: float = 0.0  # off every face while the head or base turns
    off_still_s: float = 0.0  # off every face with head and base at rest

    @property
    def on_face(self) -> float:
        return self.on_face_s / self.social_s if self.social_s > 0 else float("nan")

    def share(self, pid: str) -> float:
        return self.per_person_s.get(pid, 0.0) / self.social_s if self.social_s else float("nan")


def social_shares(
    trace: Trace,
    *,
    within_deg: float = ON_FACE_WITHIN_DEG,
    warmup_s: float = WARMUP_S,
    stimulus_only: bool = True,
) -> Shares:
    """Ground-truth samples after the warm-up in which there is someone to attend (a
    face visible to the camera, or someone speaking; with ``stimulus_only=False``:
    anyone present, perceivable or not): the share in which the optical axis is
    within ``within_deg`` of some face, and of each person's face. Each sample stands
    for one truth period. Time off every face is split into moving (the camera's world
    direction changed by more than 0.3 deg, 3 deg/s, since the previous sample) and
    still."""
    records = trace.truth_in(trace.start + warmup_s, trace.end)
    dt = truth_period(records)
    social = on = moving = still = 0.0
    per: dict[str, float] = {}
    prev: Mapping[str, Any] | None = None
    for r in records:
        last, prev = prev, r
        people = r.get("people", [])
        if not people:
            continue
        if stimulus_only and not any(p.get("visible") or p.get("speaking") for p in people):
            continue
        social += dt
        who = aimed_at(r, within_deg)
        if who is not None:
            on += dt
            per[who] = per.get(who, 0.0) + dt
        elif last is not None and _turned_deg(last, r) > 0.3:
            moving += dt
        else:
            still += dt
    for r in records:
        for p in r.get("people", []):
            per.setdefault(str(p["id"]), 0.0)
    return Shares(social, on, per, moving, still)


def _turned_deg(a: Mapping[str, Any], b: Mapping[str, Any]) -> float:
    dyaw = (b["camera"]["world_yaw_deg"] - a["camera"]["world_yaw_deg"] + 180.0) % 360.0 - 180.0
    return math.hypot(dyaw, b["camera"]["pitch_deg"] - a["camera"]["pitch_deg"])


@dataclass(frozen=True)
class Dwell:
    person: str
    start: float
    seconds: float


def dwells(
    trace: Trace,
    *,
    within_deg: float = ON_FACE_WITHIN_DEG,
    warmup_s: float = WARMUP_S,
    min_s: float = DWELL_MIN_S,
) -> list[Dwell]:
    """Maximal runs of ground-truth samples aimed within ``within_deg`` of the same
    person, of at least ``min_s`` (shorter: the head sweeping across a face on its way
    elsewhere). A run cut by the start or the end of the recording is left out (its
    true length is unknown). Duration = samples x truth period."""
    records = trace.truth_in(trace.start + warmup_s, trace.end)
    dt = truth_period(records)
    out: list[Dwell] = []
    current: str | None = None
    first = 0
    for k, r in enumerate(records):
        who = aimed_at(r, within_deg)
        if who != current:
            if current is not None and first > 0 and (k - first) * dt >= min_s - 1e-9:
                out.append(Dwell(current, records[first]["wall"], (k - first) * dt))
            current, first = who, k
    return out


# ----------------------------------------------------------------------------------
# Gaze shifts and fixations on faces (joint rate)
# ----------------------------------------------------------------------------------

FACE_FIXATION_DEG = 8.0  # a fixation with a face this close to the axis is on that face
FACE_FIXATION_MIN_S = 0.3  # the camera at rest at least this long: a fixation
REVERSAL_SPEED_DEG_S = 3.0  # yaw velocity beyond +-this has a sign (hysteresis)
CHOICE_CHANGE_DEG = 6.0
"""A head goal whose end point is this far from the goal before it is a change of
choice: farther than a walker (1 m/s at 2 m) moves between two face messages (3 deg),
nearer than two people stand apart."""
SHIFT_GOAL_LEAD_S = 0.15
"""The goal that begins a gaze shift goes out up to this long before the head moves."""


def _face_fixations(trace: Trace, dense: Dense, warmup_s: float) -> list[Fixation]:
    """Fixations of the camera's world direction (slower than 3 deg/s for at least
    :data:`FACE_FIXATION_MIN_S`) that end after the warm-up."""
    fix = fixations(dense.t, dense.world_yaw_deg, dense.world_pitch_deg, min_s=FACE_FIXATION_MIN_S)
    return [f for f in fix if f.end >= trace.start + warmup_s]


def _nearest_face(dense: Dense, k: int) -> tuple[str, float] | None:
    """The person whose face is nearest the optical axis at dense sample ``k``."""
    best: tuple[str, float] | None = None
    for pid, off in dense.off_axis.items():
        if np.isfinite(off[k]) and (best is None or off[k] < best[1]):
            best = (pid, float(off[k]))
    return best


def _last_index(dense: Dense, t: float) -> int:
    return max(0, int(np.searchsorted(dense.t, t, side="right")) - 1)


@dataclass(frozen=True)
class SettledAim:
    """A fixation on a face: who, when it ended, and the optical axis's angle from
    their face then (deg)."""

    person: str
    start: float
    end: float
    off_deg: float


def settled_aims(
    trace: Trace,
    dense: Dense | None = None,
    *,
    within_deg: float = FACE_FIXATION_DEG,
    warmup_s: float = WARMUP_S,
) -> list[SettledAim]:
    """Each fixation on a face and how well it is aimed once the head has settled.

    A fixation is an interval of at least 0.3 s in which the camera's world direction
    (base heading + head yaw, head pitch, at joint rate: :func:`dense_view`) moves
    slower than 3 deg/s (:func:`~attention_bt.metrics.scanning.fixations`); it is on
    a face if, at its last joint sample, the face nearest the optical axis is within
    ``within_deg`` (8 deg) of it. The figure for it is that off-axis angle (the
    angle between the optical axis and the direction from the camera to the face) at
    that last sample: where the head ended up, after any settling. Fixations that end
    in the first ``warmup_s`` of the run are left out; one cut by the end of the
    recording counts (its aim at the end is known)."""
    dense = dense or dense_view(trace)
    out: list[SettledAim] = []
    if len(dense.t) == 0:
        return out
    for f in _face_fixations(trace, dense, warmup_s):
        near = _nearest_face(dense, _last_index(dense, f.end))
        if near is not None and near[1] <= within_deg:
            out.append(SettledAim(near[0], f.start, f.end, near[1]))
    return out


@dataclass(frozen=True)
class GazeShift:
    """A head move from one fixation to the next, onto a face: from ``start`` (the
    earlier fixation's end) to ``end`` (the next one's start), the person it lands
    on, and how often the head's yaw velocity changed sign on the way."""

    start: float
    end: float
    person: str
    reversals: int
    amplitude_deg: float = 0.0  # camera world yaw, from the first fixation to the second
    overshoot_deg: float = 0.0  # how far the camera went past the second one's yaw
    choice_changes: int | None = None  # goals elsewhere after the first (None: no goals)


def _yaw_velocity_deg_s(trace: Trace) -> tuple[FloatArray, FloatArray]:
    """Head yaw velocity (deg/s) at each ``/joint_states`` sample: the message's
    velocity field when it has one, else the positions' difference over the stamps."""
    if not trace.joints:
        return np.zeros(0), np.zeros(0)
    j = np.array(sorted(tuple(x) for x in trace.joints), dtype=np.float64)
    if j.shape[1] >= 5:
        return j[:, 0], np.degrees(j[:, 3])
    dt = np.maximum(np.diff(j[:, 0]), 1e-6)
    v = np.degrees(np.diff(j[:, 1])) / dt
    return j[:, 0], np.concatenate([[0.0], v])


def sign_changes(velocity: FloatArray, *, dead_band: float = REVERSAL_SPEED_DEG_S) -> int:
    """How often ``velocity`` changes sign, counting only values beyond ``+-dead_band``
    (a velocity that hovers around zero, or a slow start, is not a reversal)."""
    signs = [1 if v > 0 else -1 for v in velocity if abs(v) > dead_band]
    return sum(1 for a, b in zip(signs, signs[1:], strict=False) if a != b)


def choice_changes(goals: Sequence[tuple[float, float, float]], start: float, end: float) -> int:
    """How often the node changed its mind within a gaze shift from ``start`` to
    ``end``: the goals sent from :data:`SHIFT_GOAL_LEAD_S` before ``start`` to ``end``
    whose end point lies more than :data:`CHOICE_CHANGE_DEG` from the previous goal's
    (the first goal of the shift is its choice, not a change)."""
    during = [g for g in goals if start - SHIFT_GOAL_LEAD_S <= g[0] <= end]
    limit = math.radians(CHOICE_CHANGE_DEG)
    return sum(
        1
        for a, b in zip(during, during[1:], strict=False)
        if math.hypot(math.remainder(b[1] - a[1], math.tau), b[2] - a[2]) > limit
    )


REALIGN_TURN_DEG = 1.0
"""The base's heading this far from where it was when a gaze shift began: the node is
realigning head and base (in social mode the base turns for nothing else)."""

REALIGN_GOAL_LEAD_S = 0.5
"""The realignment's head goal (the counter-rotation) goes out with the base's turn,
at most this long before the 10 Hz ground truth shows the heading moved."""


def realignment_start(trace: Trace, start: float, end: float) -> float | None:
    """When the node began to realign head and base between ``start`` and ``end`` (and
    up to :data:`REALIGN_GOAL_LEAD_S` after, the truth's period): the last head goal
    sent before the base's heading first moved :data:`REALIGN_TURN_DEG` from where it
    was at ``start`` (that goal is the counter-rotation), or the ground truth sample
    before that move when no goal was; None when the base stayed. The camera stays on
    the person meanwhile: the head's turn back and that goal are not part of the shift
    (they counted as a reversal and a change of choice once the head arrived within the
    node's arrival tolerance, before the camera was still)."""
    records = [r for r in trace.truth if start - 0.2 <= r["wall"] <= end + REALIGN_GOAL_LEAD_S]
    if len(records) < 2:
        return None
    before = [r for r in records if r["wall"] <= start] or records[:1]
    theta0 = float(before[-1]["base"]["theta_deg"])
    previous = before[-1]["wall"]
    for r in records:
        if r["wall"] <= start:
            continue
        turned = (float(r["base"]["theta_deg"]) - theta0 + 180.0) % 360.0 - 180.0
        if abs(turned) > REALIGN_TURN_DEG:
            sent = [
                g[0] for g in trace.goals if r["wall"] - REALIGN_GOAL_LEAD_S <= g[0] <= r["wall"]
            ]
            return max(start, sent[-1] if sent else float(previous))
        previous = r["wall"]
    return None


def gaze_shifts(
    trace: Trace,
    dense: Dense | None = None,
    *,
    within_deg: float = FACE_FIXATION_DEG,
    warmup_s: float = WARMUP_S,
    dead_band_deg_s: float = REVERSAL_SPEED_DEG_S,
) -> list[GazeShift]:
    """Each gaze shift onto a face, with the reversals of the head's yaw on the way.

    Fixations are those of :func:`settled_aims` (the camera's world direction slower
    than 3 deg/s for at least 0.3 s); a gaze shift is the interval between two
    consecutive ones, after the warm-up, whose second fixation is on a face (the
    nearest face within ``within_deg``, 8 deg, of the axis at its last sample). Its
    reversals: how many times the head's yaw velocity (``/joint_states``' velocity
    field) changes sign between the two fixations, counting only velocities beyond
    ``+-dead_band_deg_s`` (3 deg/s, the fixation filter's threshold), so that an
    overshoot and the return from it count as one. ``amplitude_deg`` is the camera's
    world yaw from the first fixation to the second; ``overshoot_deg`` how far it went
    beyond the second on the way, in the direction of the shift (0 when it never
    passed it): a reversal with an overshoot came back to the face, one without
    turned back short of it. A shift ends early where the node began to realign head
    and base (:func:`realignment_start`): the camera stays on the person from then
    on, the head turning back as the base turns."""
    dense = dense or dense_view(trace)
    out: list[GazeShift] = []
    if len(dense.t) == 0:
        return out
    t, v = _yaw_velocity_deg_s(trace)
    fix = _face_fixations(trace, dense, warmup_s)
    for a, b in zip(fix, fix[1:], strict=False):
        if a.end < trace.start + warmup_s:
            continue
        near = _nearest_face(dense, _last_index(dense, b.end))
        if near is None or near[1] > within_deg:
            continue
        realigned = realignment_start(trace, a.end, b.start)
        end = b.start if realigned is None else min(b.start, realigned)
        sel = (t >= a.end) & (t < end)
        reversals = sign_changes(v[sel], dead_band=dead_band_deg_s)
        amplitude = (b.yaw_deg - a.yaw_deg + 180.0) % 360.0 - 180.0
        on_way = (dense.t >= a.end) & (dense.t <= b.start)
        past = (dense.world_yaw_deg[on_way] - b.yaw_deg + 180.0) % 360.0 - 180.0
        overshoot = float(np.max(np.sign(amplitude) * past, initial=0.0)) if amplitude else 0.0
        goals_end = end if realigned is None else end - 1e-6  # not the realignment's goal
        changes = choice_changes(trace.goals, a.end, goals_end) if trace.goals else None
        out.append(
            GazeShift(a.end, b.start, near[0], reversals, amplitude, max(0.0, overshoot), changes)
        )
    return out
