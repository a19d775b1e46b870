"""Pursuit: how far behind (or ahead of) a walking person the camera points.

From the ground truth alone: each record gives every person's position and their
direction from the optical axis (``camera_yaw_deg``, ``camera_pitch_deg``, computed by
the simulator with the head and base of that instant), so the lag needs no
interpolation between the 10 Hz records and the 50 Hz joint states.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from attention_bt.metrics.trace import WARMUP_S, FloatArray, Trace, off_axis_deg

PURSUIT_MIN_SPEED_DEG_S = 10.0  # slower than this, seen from the robot: not walking steadily
TURN_MARGIN_S = 0.6  # this close to a turn round: not steady either


@dataclass(frozen=True)
class PursuitSample:
    """One ground-truth record of a person moving steadily: when, who, their angular
    speed seen from the robot (deg/s, signed: positive to the left), the angle between
    the optical axis and their face (deg), and its horizontal part signed so that
    positive is behind them (the camera lags) and negative ahead (it leads)."""

    t: float
    person: str
    speed_deg_s: float
    off_deg: float
    behind_deg: float


def _bearings(trace: Trace, pid: str) -> tuple[FloatArray, FloatArray, list[dict[str, float]]]:
    """Times, unwrapped world bearings (deg) from the base to the person, and the
    person's entries, over the records that list them."""
    ts: list[float] = []
    bs: list[float] = []
    entries: list[dict[str, float]] = []
    for r in trace.truth:
        for p in r.get("people", []):
            if str(p["id"]) == pid:
                ts.append(float(r["wall"]))
                bs.append(math.atan2(p["y"] - r["base"]["y"], p["x"] - r["base"]["x"]))
                entries.append(p)
    return np.array(ts), np.degrees(np.unwrap(np.array(bs))), entries


def turn_times(t: FloatArray, bearing_deg: FloatArray) -> list[float]:
    """Times at which a bearing series reverses: the sample between two consecutive
    differences of opposite signs (differences of exactly zero are skipped over)."""
    d = np.diff(bearing_deg)
    out: list[float] = []
    last_sign = 0
    for k, step in enumerate(d):
        sign = int(np.sign(step))
        if sign == 0:
            continue
        if last_sign and sign != last_sign:
            out.append(float(t[k]))
        last_sign = sign
    return out


def pursuit_samples(
    trace: Trace,
    *,
    min_speed_deg_s: float = PURSUIT_MIN_SPEED_DEG_S,
    turn_margin_s: float = TURN_MARGIN_S,
    warmup_s: float = WARMUP_S,
) -> list[PursuitSample]:
    """The ground-truth records, after the warm-up, in which a person moves steadily,
    with the camera's angle from their face.

    For each person, their world bearing from the robot's base, ``atan2(y - y_base,
    x - x_base)`` over the records (unwrapped), gives their angular speed seen from
    the robot (central differences over the record times, ``numpy.gradient``) and
    their turns round (:func:`turn_times`: where the bearing's direction of change
    reverses). A record counts if that speed is above ``min_speed_deg_s`` (10 deg/s)
    and it is more than ``turn_margin_s`` (0.6 s) from every turn. The angle is the
    off-axis angle of the face in that record,
    :func:`~attention_bt.metrics.trace.off_axis_deg` of its ``camera_yaw_deg`` and
    ``camera_pitch_deg``."""
    ids = sorted({str(p["id"]) for r in trace.truth for p in r.get("people", [])})
    out: list[PursuitSample] = []
    for pid in ids:
        t, bearing, entries = _bearings(trace, pid)
        if len(t) < 3:
            continue
        speed = np.gradient(bearing, t)
        turns = turn_times(t, bearing)
        for k in range(len(t)):
            if t[k] < trace.start + warmup_s or abs(speed[k]) <= min_speed_deg_s:
                continue
            if any(abs(t[k] - tt) < turn_margin_s for tt in turns):
                continue
            p = entries[k]
            yaw, pitch = float(p["camera_yaw_deg"]), float(p["camera_pitch_deg"])
            behind = yaw if speed[k] > 0 else -yaw
            out.append(
                PursuitSample(float(t[k]), pid, float(speed[k]), off_axis_deg(yaw, pitch), behind)
            )
    return out


STALL_FRACTION = 0.1
"""The head counts as stopped while it turns slower than this fraction of the walker."""


@dataclass(frozen=True)
class Stall:
    """The head stopped while a person walked steadily in view: when it began, who
    walked, how long it lasted (s, over consecutive ground-truth records)."""

    t: float
    person: str
    duration_s: float


def pursuit_stalls(
    trace: Trace,
    *,
    fraction: float = STALL_FRACTION,
    min_speed_deg_s: float = PURSUIT_MIN_SPEED_DEG_S,
    turn_margin_s: float = TURN_MARGIN_S,
    warmup_s: float = WARMUP_S,
) -> list[Stall]:
    """Stop-and-go in a pursuit: each time the camera's world yaw speed (central
    differences over the records' ``camera.world_yaw_deg``) falls below ``fraction``
    of the speed of a person who walks steadily (as :func:`pursuit_samples` counts
    them) and is visible. Consecutive such records are one stall."""
    records = trace.truth
    if len(records) < 3:
        return []
    rt = np.array([float(r["wall"]) for r in records])
    camera = np.degrees(np.unwrap(np.radians([r["camera"]["world_yaw_deg"] for r in records])))
    camera_speed = dict(zip(rt.tolist(), np.gradient(camera, rt).tolist(), strict=True))
    ids = sorted({str(p["id"]) for r in records for p in r.get("people", [])})
    out: list[Stall] = []
    for pid in ids:
        t, bearing, entries = _bearings(trace, pid)
        if len(t) < 3:
            continue
        speed = np.gradient(bearing, t)
        turns = turn_times(t, bearing)
        since: float | None = None
        for k in range(len(t)):
            steady = (
                t[k] >= trace.start + warmup_s
                and abs(speed[k]) > min_speed_deg_s
                and not any(abs(t[k] - tt) < turn_margin_s for tt in turns)
                and bool(entries[k].get("visible", False))
            )
            stopped = steady and abs(camera_speed[float(t[k])]) < fraction * abs(speed[k])
            if stopped and since is None:
                since = float(t[k])
            elif not stopped and since is not None:
                out.append(Stall(since, pid, float(t[k]) - since))
                since = None
        if since is not None:
            out.append(Stall(since, pid, float(t[-1]) - since))
    return out
