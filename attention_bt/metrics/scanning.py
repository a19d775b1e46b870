"""Scanning: fixations of the camera's world direction, distinct directions, revisits
inside the inhibition window, and the first fixation on a face that appears.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from attention_bt.metrics.trace import ON_FACE_WITHIN_DEG, Dense, FloatArray

FIXATION_SPEED_DEG_S = 3.0  # slower than this: the camera is still
FIXATION_MIN_S = 0.25  # still at least this long: a fixation
DISTINCT_DEG = 10.0  # further than this from every earlier one: a new direction
REVISIT_DEG = 5.0  # this close to an earlier fixation: a return to it
REVISIT_MARGIN_S = 0.1  # one frame of the memory's 10 Hz clock


@dataclass(frozen=True)
class Fixation:
    start: float
    end: float
    yaw_deg: float  # camera world yaw (base heading + head yaw), mean over the fixation
    pitch_deg: float

    @property
    def seconds(self) -> float:
        return self.end - self.start


def fixations(
    t: FloatArray,
    world_yaw_deg: FloatArray,
    pitch_deg: FloatArray,
    *,
    speed_deg_s: float = FIXATION_SPEED_DEG_S,
    min_s: float = FIXATION_MIN_S,
) -> list[Fixation]:
    """Intervals in which the camera's direction moves slower than ``speed_deg_s``
    for at least ``min_s`` (an I-VT fixation filter on the joint-rate trace)."""
    t = np.asarray(t, dtype=np.float64)
    n = len(t)
    if n < 2:
        return []
    yaw = np.degrees(np.unwrap(np.radians(np.asarray(world_yaw_deg, dtype=np.float64))))
    pitch = np.asarray(pitch_deg, dtype=np.float64)
    dt = np.maximum(np.diff(t), 1e-6)
    speed = np.hypot(np.diff(yaw), np.diff(pitch)) / dt
    still = np.concatenate([[speed[0] < speed_deg_s], speed < speed_deg_s])
    out: list[Fixation] = []
    k = 0
    while k < n:
        if not still[k]:
            k += 1
            continue
        j = k
        while j + 1 < n and still[j + 1]:
            j += 1
        if t[j] - t[k] >= min_s:
            mean_yaw = float(np.degrees(np.angle(np.mean(np.exp(1j * np.radians(yaw[k : j + 1]))))))
            out.append(
                Fixation(float(t[k]), float(t[j]), mean_yaw, float(np.mean(pitch[k : j + 1])))
            )
        k = j + 1
    return out


def _sep(a: Fixation, b: Fixation) -> float:
    dyaw = (a.yaw_deg - b.yaw_deg + 180.0) % 360.0 - 180.0
    return math.hypot(dyaw, a.pitch_deg - b.pitch_deg)


def distinct_directions(fix: Sequence[Fixation], *, separation_deg: float = DISTINCT_DEG) -> int:
    """Directions among ``fix`` more than ``separation_deg`` from every earlier distinct
    one (greedy, in order of time)."""
    kept: list[Fixation] = []
    for f in fix:
        if all(_sep(f, g) > separation_deg for g in kept):
            kept.append(f)
    return len(kept)


def revisits(
    fix: Sequence[Fixation],
    *,
    window_s: float,
    radius_deg: float = REVISIT_DEG,
    margin_s: float = REVISIT_MARGIN_S,
    since: float | None = None,
) -> list[tuple[Fixation, Fixation]]:
    """Pairs (earlier, later) of fixations within ``radius_deg`` of each other, not
    consecutive, the later one chosen less than ``window_s - margin_s`` after the
    earlier one was: a return to a place its inhibition should still block.

    A fixation counts as chosen when the head leaves the one before (the tree picks the
    next place and sends the head there in the same tick); the first one when it
    starts. ``margin_s`` (one frame of the memory's 10 Hz clock) absorbs the fixation
    filter's timing, so a return just as the window closes is not counted.

    With ``since``, only later fixations that start then or after count, the earlier
    ones still serving as what is returned to: give ``fix`` from the start of the run,
    so that the first fixation of a measured window has its true choice time (the end
    of the fixation before it), not the window's start (a return 10.3 s after a choice
    made before the window counted as one after 9.8 s)."""

    def chosen(k: int) -> float:
        return fix[k - 1].end if k > 0 else fix[k].start

    out: list[tuple[Fixation, Fixation]] = []
    for i, later in enumerate(fix):
        if since is not None and later.start < since:
            continue
        for j, earlier in enumerate(fix[: max(0, i - 1)]):
            soon = chosen(i) - chosen(j) < window_s - margin_s
            if soon and _sep(later, earlier) <= radius_deg:
                out.append((earlier, later))
                break
    return out


def first_fixation_on(
    dense: Dense,
    fix: Sequence[Fixation],
    person: str,
    after: float,
    *,
    within_deg: float = ON_FACE_WITHIN_DEG,
) -> float | None:
    """Seconds from ``after`` to the start of the first fixation whose mean off-axis
    angle to ``person`` is within ``within_deg`` (None if none)."""
    off = dense.off_axis.get(person)
    if off is None:
        return None
    for f in fix:
        if f.end < after:
            continue
        sel = (dense.t >= max(f.start, after)) & (dense.t <= f.end) & np.isfinite(off)
        if sel.any() and float(np.mean(off[sel])) <= within_deg:
            return max(f.start, after) - after
    return None
