"""Seeking and location: what a request to find someone or to look at a point came to.

Seeking: the outcome the node reported, how long after the request, and whether the
ground truth confirms a found person. Location: the camera ray's angle from each
requested point once the head has settled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from attention_bt.metrics.trace import Trace
from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.model.kinematics import aim_error

ENGAGEMENT_M = 2.0  # a found person must be this close


@dataclass(frozen=True)
class SeekResult:
    """``outcome``: 2 (found), 3 (not found) or None (no outcome before the end);
    ``seconds``: from the request to the first status with that outcome;
    ``confirmed``: for 2, the ground truth shows mutual gaze with a person within
    ``engagement_m`` within 0.5 s of the report."""

    outcome: int | None
    seconds: float | None
    confirmed: bool


def seek_result(trace: Trace, *, engagement_m: float = ENGAGEMENT_M) -> SeekResult:
    request = next((t for t, m, _ in trace.requests if m == "seeking"), trace.start)
    for t, state, value in trace.status:
        if t < request or state != "seeking" or value not in (2, 3):
            continue
        confirmed = False
        if value == 2:
            for r in trace.truth_in(t - 0.5, t + 0.5):
                for p in r.get("people", []):
                    if p.get("mutual_gaze") and float(p["distance_m"]) <= engagement_m:
                        confirmed = True
        return SeekResult(value, t - request, confirmed)
    return SeekResult(None, None, False)


@dataclass(frozen=True)
class LocationAim:
    point: tuple[float, float, float]
    error_deg: float  # median over the last ``settle_window_s`` of the hold
    settle_s: float | None  # request -> error first <= 1 deg


def location_aims(
    trace: Trace, *, settle_window_s: float = 1.0, mode: str = "location"
) -> list[LocationAim]:
    """For each request of ``mode`` (``location``; ``look_at``: a point published on
    ``/overtAttention/look_at``, recorded in the world frame): the camera ray's angle
    from the point (:func:`attention_bt.model.kinematics.aim_error`, ground-truth head
    and base), median over the last ``settle_window_s`` before the next request of any
    mode (or the end)."""
    times = sorted(t for t, _, _ in trace.requests)
    reqs = [(t, p) for t, m, p in trace.requests if m == mode]
    out: list[LocationAim] = []
    for t0, point in reqs:
        t1 = next((t for t in times if t > t0), trace.end)
        errors: list[tuple[float, float]] = []
        for r in trace.truth_in(t0, t1):
            head = HeadAngles(
                math.radians(r["head"]["yaw_deg"]), math.radians(r["head"]["pitch_deg"])
            )
            base = r["base"]
            pose = Pose2D(base["x"], base["y"], math.radians(base["theta_deg"]))
            errors.append((r["wall"], math.degrees(aim_error(head, pose, np.array(point)))))
        tail = [e for t, e in errors if t >= t1 - settle_window_s]
        settle = next((t - t0 for t, e in errors if e <= 1.0), None)
        where = (float(point[0]), float(point[1]), float(point[2]))
        out.append(LocationAim(where, float(np.median(tail)) if tail else math.nan, settle))
    return out
