"""Motion as a stimulus: how soon the robot looks at a thing that starts to move, and
whether its own motion ever makes it look at nothing.

Both read a :class:`~attention_bt.metrics.trace.Trace` whose ground-truth records carry
the simulator's ``objects`` entry (:func:`attention_bt.sim.world.ground_truth`: each
present object's world ``yaw_deg``/``pitch_deg``, its ``camera_yaw_deg`` /
``camera_pitch_deg`` from the optical axis, ``visible`` and ``moving``), 10 records a
second.

``motion_fixation_s``
    The median, over the starts of motion, of the time from an object starting to move
    to the camera's optical axis pointing within :data:`ON_OBJECT_DEG` (8 deg) of it
    (:func:`~attention_bt.metrics.trace.off_axis_deg` of its camera-relative direction,
    in the ground-truth records). A start is a record in which the object moves and did
    not in the record before (or was not there); its instant is brought back between
    the two records by the object's speed (the distance it had covered at the first
    moving record over its speed between the first two), so the 10 Hz records do not
    make the figure 0.1 s shorter. Counted only while the robot scans (the last mode
    request before the start is scanning, :data:`~attention_bt.metrics.trace.WARMUP_S`
    or more before it; any start when the trace has no request) and inside the trace's
    ``window`` if it has one; left out, and counted apart: starts with the object
    outside the image (``visible`` false: nobody turns to motion they cannot see;
    ``view_deg`` narrows the image to its middle, away from the edges where nothing is
    ever chosen) and starts with the camera already within 8 deg of it. A start the
    camera does not reach within :data:`HORIZON_S` is a miss (in ``missed``, not in the
    median); one not reached yet when the records end sooner than that after it is not
    judged (in ``unfinished``: a run that stops cannot say what came next). None when
    no start was reached.

``self_motion_fixations``
    Fixations chosen on motion (a new goal in the trace's ``tree`` snapshots whose
    reason starts with "motion at pixel", as
    :class:`~attention_bt.behaviours.scanning.SelectScanTarget` gives it) that were
    not on a moving object: no object that moved in the :data:`RECENT_S` before the
    choice was within :data:`NEAR_DEG` of the goal's world direction (the goal's
    base-frame yaw plus the base heading then) at any record from :data:`RECENT_S`
    before the choice to :data:`NEAR_AFTER_S` after it (scanning leads a moving thing:
    it aims where it will be). The robot's own head and base motion must give none:
    0 expected. None when the trace holds no tree snapshots (they are recorded only
    when asked for).

Angles in degrees, times in the trace's wall-clock seconds.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from attention_bt.metrics.trace import WARMUP_S, Trace, off_axis_deg

ON_OBJECT_DEG = 8.0
"""The optical axis this close to an object (deg): the camera points at it."""

HORIZON_S = 3.0
"""A start of motion the camera has not reached within this long is a miss (s)."""

RECENT_S = 1.0
"""An object that moved this long before a choice (s) may be what drew it: the
perception delay (0.1 s and a frame), the moment scanning keeps a moving place (0.3 s),
a fixation's end, and the tree snapshots' period (0.2 s: the choice is seen late)."""

NEAR_AFTER_S = 1.0
"""How long after a choice (s) a moving object may pass near its goal (it was led)."""

NEAR_DEG = 10.0
"""A goal this close (deg) to a recently moving object was on it."""

MOTION_REASON = "motion at pixel"
"""How a goal chosen on motion begins its reason (SelectScanTarget's feedback)."""


@dataclass(frozen=True)
class MotionStart:
    """One start of motion: the object, when (wall s, brought back between records),
    whether it was in the image then, the camera's angle from it and its direction
    from the optical axis (deg)."""

    object_id: str
    wall: float
    visible: bool
    off_axis_deg: float
    camera_yaw_deg: float = 0.0  # its direction from the optical axis then
    camera_pitch_deg: float = 0.0


@dataclass(frozen=True)
class MotionStimulus:
    """The figures of the module docstring, and what they were made of.

    ``latencies``: seconds from each reached start to the camera within 8 deg of it.
    ``starts``: the starts counted (in view, not already looked at, while scanning);
    ``missed``: of those, not reached within :data:`HORIZON_S`; ``out_of_view`` and
    ``already_on``: starts left out; ``unfinished``: starts too near the records' end to
    judge (not reached, with less than the horizon after them). ``motion_fixations``:
    goals chosen on motion (None: no tree snapshots), of which ``self_motion_fixations``
    were on no moving object.
    """

    motion_fixation_s: float | None
    latencies: tuple[float, ...]
    starts: int
    missed: int
    out_of_view: int
    already_on: int
    motion_fixations: int | None
    self_motion_fixations: int | None
    unfinished: int = 0


def _objects(record: Mapping[str, Any]) -> dict[str, Mapping[str, Any]]:
    return {str(o["id"]): o for o in record.get("objects", [])}


def _off_axis(entry: Mapping[str, Any]) -> float:
    return off_axis_deg(float(entry["camera_yaw_deg"]), float(entry["camera_pitch_deg"]))


def _apart_deg(yaw_a: float, pitch_a: float, yaw_b: float, pitch_b: float) -> float:
    dyaw = (yaw_a - yaw_b + 180.0) % 360.0 - 180.0
    return math.hypot(dyaw, pitch_a - pitch_b)


def _direction(entry: Mapping[str, Any]) -> tuple[float, float]:
    return float(entry["yaw_deg"]), float(entry["pitch_deg"])


def motion_starts(truth: Sequence[Mapping[str, Any]]) -> list[MotionStart]:
    """Every start of motion in the ground truth (records in time order, with ``wall``)."""
    starts: list[MotionStart] = []
    for k, record in enumerate(truth):
        before = _objects(truth[k - 1]) if k > 0 else {}
        for oid, entry in _objects(record).items():
            if not entry.get("moving") or before.get(oid, {}).get("moving", False):
                continue
            wall = float(record["wall"])
            if oid in before and k > 0:
                wall = _back_to_the_start(truth, k, oid, before[oid], entry)
            starts.append(
                MotionStart(
                    oid,
                    wall,
                    bool(entry.get("visible")),
                    _off_axis(entry),
                    float(entry["camera_yaw_deg"]),
                    float(entry["camera_pitch_deg"]),
                )
            )
    return starts


def _back_to_the_start(
    truth: Sequence[Mapping[str, Any]],
    k: int,
    oid: str,
    still: Mapping[str, Any],
    first: Mapping[str, Any],
) -> float:
    """When between records ``k - 1`` and ``k`` the object set off: the distance it
    covered by record ``k`` over its speed from record ``k`` to ``k + 1``."""
    t0, t1 = float(truth[k - 1]["wall"]), float(truth[k]["wall"])
    if k + 1 >= len(truth):
        return t1
    after = _objects(truth[k + 1]).get(oid)
    t2 = float(truth[k + 1]["wall"])
    if after is None or not after.get("moving") or t2 <= t1:
        return t1
    speed = _apart_deg(*_direction(after), *_direction(first)) / (t2 - t1)
    if speed <= 0.0:
        return t1
    covered = _apart_deg(*_direction(first), *_direction(still))
    return max(t0, t1 - covered / speed)


def _scanning_at(trace: Trace, wall: float) -> bool:
    if trace.window is not None and not trace.window[0] <= wall <= trace.window[1]:
        return False
    if not trace.requests:
        return True
    before = [(t, mode) for t, mode, _ in trace.requests if t <= wall]
    if not before:
        return False
    t, mode = before[-1]
    return mode == "scanning" and wall - t >= WARMUP_S


def _reached(trace: Trace, start: MotionStart, within_deg: float, horizon_s: float) -> float | None:
    """Seconds from ``start`` to the first record with the camera within ``within_deg``
    of the object; None if none within ``horizon_s``."""
    for record in trace.truth:
        wall = float(record["wall"])
        if wall < start.wall:
            continue
        if wall > start.wall + horizon_s:
            return None
        entry = _objects(record).get(start.object_id)
        if entry is not None and _off_axis(entry) <= within_deg:
            return wall - start.wall
    return None


def motion_choices(trace: Trace) -> list[tuple[float, float, float]]:
    """(wall, goal yaw, goal pitch) in base-frame degrees of each new goal chosen on
    motion in the tree snapshots."""
    out: list[tuple[float, float, float]] = []
    last: tuple[Any, ...] | None = None
    for wall, snap in trace.tree:
        goal = snap.get("goal")
        if not goal:
            last = None
            continue
        key = (goal.get("yaw"), goal.get("pitch"), goal.get("reason"))
        if key == last:
            continue
        last = key
        if str(goal.get("reason", "")).startswith(MOTION_REASON):
            out.append((wall, math.degrees(float(goal["yaw"])), math.degrees(float(goal["pitch"]))))
    return out


def _heading_at(truth: Sequence[Mapping[str, Any]], wall: float) -> float:
    """The base heading (deg) in the truth record nearest ``wall``."""
    nearest = min(truth, key=lambda r: abs(float(r["wall"]) - wall))
    return float(nearest["base"]["theta_deg"])


def on_a_moving_object(trace: Trace, wall: float, yaw: float, pitch: float) -> bool:
    """Whether a goal chosen at ``wall`` (base-frame yaw, pitch, deg) was on an object
    that moved in the :data:`RECENT_S` before (module docstring)."""
    recent = [r for r in trace.truth if wall - RECENT_S <= float(r["wall"]) <= wall]
    moved = {oid for r in recent for oid, e in _objects(r).items() if e.get("moving")}
    if not moved:
        return False
    world_yaw = yaw + _heading_at(trace.truth, wall)
    for record in trace.truth:
        if not wall - RECENT_S <= float(record["wall"]) <= wall + NEAR_AFTER_S:
            continue
        for oid, entry in _objects(record).items():
            if oid in moved and _apart_deg(*_direction(entry), world_yaw, pitch) <= NEAR_DEG:
                return True
    return False


def motion_stimulus(
    trace: Trace,
    *,
    within_deg: float = ON_OBJECT_DEG,
    horizon_s: float = HORIZON_S,
    view_deg: tuple[float, float] | None = None,
) -> MotionStimulus:
    """``motion_fixation_s`` and ``self_motion_fixations`` of one run (module docstring).

    ``view_deg``: (yaw, pitch) half-widths (deg) of the part of the image a start must
    be in to count, e.g. the view less its edges, where nothing is ever chosen (None:
    anywhere in the image, the record's ``visible``).
    """
    latencies: list[float] = []
    starts = missed = out_of_view = already_on = unfinished = 0
    end = float(trace.truth[-1]["wall"]) if trace.truth else 0.0
    for start in motion_starts(trace.truth):
        if not _scanning_at(trace, start.wall):
            continue
        in_view = start.visible
        if view_deg is not None:
            in_view = abs(start.camera_yaw_deg) <= view_deg[0] and (
                abs(start.camera_pitch_deg) <= view_deg[1]
            )
        if not in_view:
            out_of_view += 1
            continue
        if start.off_axis_deg <= within_deg:
            already_on += 1
            continue
        seconds = _reached(trace, start, within_deg, horizon_s)
        if seconds is None and end < start.wall + horizon_s:
            unfinished += 1
            continue
        starts += 1
        if seconds is None:
            missed += 1
        else:
            latencies.append(seconds)
    motion_fixations: int | None = None
    self_motion: int | None = None
    if trace.tree and trace.truth:
        choices = motion_choices(trace)
        motion_fixations = len(choices)
        self_motion = sum(not on_a_moving_object(trace, *c) for c in choices)
    return MotionStimulus(
        motion_fixation_s=statistics.median(latencies) if latencies else None,
        latencies=tuple(latencies),
        starts=starts,
        missed=missed,
        out_of_view=out_of_view,
        already_on=already_on,
        unfinished=unfinished,
        motion_fixations=motion_fixations,
        self_motion_fixations=self_motion,
    )
