"""Attention-quality metrics from recorded traces: pure functions, no ROS.

``benchmarks/quality.py`` records, for each run (a scenario, a mode, a seed), the
simulator's ground truth (10 Hz), ``/joint_states`` (50 Hz), ``/overtAttention/mode``
and the mode requests it made, all on one wall clock, into a :class:`Trace`. Everything
here turns traces into numbers; the definitions are in ``docs/metrics.md`` and each
function's docstring says the same in short. Only numpy and ``attention_bt``'s
forward kinematics (ROS-free) are used, so the tests (``tests/test_quality_metrics.py``)
run on synthetic traces without a master.

Units: seconds, degrees (ground-truth fields end in ``_deg``; joint angles in a trace
are radians, as on ``/joint_states``). Yaw positive LEFT, pitch positive DOWN.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.model.kinematics import aim_error, camera_transform

FloatArray = npt.NDArray[np.float64]

ORIENT_WITHIN_DEG = 10.0
ON_FACE_WITHIN_DEG = 5.0
WARMUP_S = 1.0
FIXATION_SPEED_DEG_S = 3.0
FIXATION_MIN_S = 0.25
DISTINCT_DEG = 10.0
REVISIT_DEG = 5.0
ENGAGEMENT_M = 2.0
DWELL_MIN_S = 0.2
REVISIT_MARGIN_S = 0.1


# ----------------------------------------------------------------------------------
# Traces
# ----------------------------------------------------------------------------------


@dataclass
class Trace:
    """One recorded run. Times are wall-clock seconds (``time.time()``).

    ``truth``: ground-truth records (the simulator's JSON), each with ``wall`` added.
    ``joints``: ``(stamp, head_yaw_rad, head_pitch_rad[, yaw_velocity, pitch_velocity])``
    from ``/joint_states`` (velocities in rad/s when the message has them).
    ``status``: ``(received, state, value)`` from ``/overtAttention/mode``.
    ``requests``: ``(sent, mode, (x, y, z))`` for each ``set_mode`` call.
    ``speech``: the scripted speech intervals per person id, in wall time (optional:
    onsets then come from the ground truth's ``speaking`` flags alone).
    ``appear``: wall time each person id appears (from the script).
    ``roles``: which metrics this run feeds (``orient``, ``social``, ``persons``,
    ``seek_found``, ``seek_none``, ``location``, ``scan``, ``face_appears``).
    ``window``: for ``scan`` runs, the wall-time interval of the empty room.
    ``node_params``: the node's command-line parameters beyond the platform.
    ``tree``: ``(received, snapshot)`` of ``/overtAttention/tree`` (only when asked
    for: to see why the tree decided what it did).
    """

    name: str
    scenario: str
    mode: str
    seed: int
    start: float
    end: float
    roles: tuple[str, ...] = ()
    truth: list[dict[str, Any]] = field(default_factory=list)
    joints: list[tuple[float, ...]] = field(default_factory=list)
    status: list[tuple[float, str, int]] = field(default_factory=list)
    requests: list[tuple[float, str, tuple[float, float, float]]] = field(default_factory=list)
    speech: dict[str, list[tuple[float, float]]] = field(default_factory=dict)
    appear: dict[str, float] = field(default_factory=dict)
    window: tuple[float, float] | None = None
    tree: list[tuple[float, dict[str, Any]]] = field(default_factory=list)
    node_params: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Trace:
        d = dict(data)
        d["roles"] = tuple(d.get("roles", ()))
        d["node_params"] = tuple(d.get("node_params", ()))
        d["joints"] = [tuple(j) for j in d.get("joints", [])]
        d["status"] = [(float(t), str(s), int(v)) for t, s, v in d.get("status", [])]
        d["requests"] = [(float(t), str(m), tuple(p)) for t, m, p in d.get("requests", [])]
        d["speech"] = {k: [tuple(i) for i in v] for k, v in d.get("speech", {}).items()}
        w = d.get("window")
        d["window"] = tuple(w) if w is not None else None
        d["tree"] = [(float(t), dict(snap)) for t, snap in d.get("tree", [])]
        return cls(**d)

    def truth_in(self, start: float, end: float) -> list[dict[str, Any]]:
        return [r for r in self.truth if start <= r["wall"] <= end]


def truth_offset(recv: Sequence[float], sim_t: Sequence[float]) -> float:
    """Wall time minus simulator time, from receive times: the least-delayed samples.

    The 5th percentile of ``recv - t`` (the minimum is the true offset plus the
    smallest delivery delay; a low percentile resists one odd sample).
    """
    if not recv:
        raise ValueError("truth_offset: no samples")
    d = np.asarray(recv, dtype=np.float64) - np.asarray(sim_t, dtype=np.float64)
    return float(np.percentile(d, 5.0))


def off_axis_deg(camera_yaw_deg: float, camera_pitch_deg: float) -> float:
    """Angle (degrees) between the optical axis and a direction given as azimuth and
    elevation relative to it (the ground truth's ``camera_yaw_deg``/``camera_pitch_deg``)."""
    y, p = math.radians(camera_yaw_deg), math.radians(camera_pitch_deg)
    c = max(-1.0, min(1.0, math.cos(y) * math.cos(p)))
    return math.degrees(math.acos(c))


def _person_off_axis(record: Mapping[str, Any]) -> dict[str, float]:
    return {
        str(p["id"]): off_axis_deg(float(p["camera_yaw_deg"]), float(p["camera_pitch_deg"]))
        for p in record.get("people", [])
    }


def aimed_at(record: Mapping[str, Any], within_deg: float) -> str | None:
    """The person whose face is nearest the optical axis, if within ``within_deg``."""
    offs = _person_off_axis(record)
    if not offs:
        return None
    pid = min(offs, key=lambda k: offs[k])
    return pid if offs[pid] <= within_deg else None


# ----------------------------------------------------------------------------------
# Dense (joint-rate) view geometry
# ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Dense:
    """Per ``/joint_states`` sample: time, head angles (rad), camera world yaw and
    pitch (deg), and the off-axis angle (deg) of each person present at that time."""

    t: FloatArray
    yaw: FloatArray
    pitch: FloatArray
    world_yaw_deg: FloatArray
    world_pitch_deg: FloatArray
    off_axis: dict[str, FloatArray]


def _base_at(truth: Sequence[Mapping[str, Any]], t: FloatArray) -> tuple[FloatArray, ...]:
    tt = np.array([r["wall"] for r in truth], dtype=np.float64)
    x = np.array([r["base"]["x"] for r in truth], dtype=np.float64)
    y = np.array([r["base"]["y"] for r in truth], dtype=np.float64)
    th = np.unwrap(np.radians([r["base"]["theta_deg"] for r in truth]))
    return np.interp(t, tt, x), np.interp(t, tt, y), np.interp(t, tt, th)


def dense_view(trace: Trace) -> Dense:
    """The camera's aim and each person's off-axis angle at every joint sample.

    The base pose is interpolated from the ground truth (10 Hz); a person's position
    is their last ground-truth position (a person counts as present from the first
    truth sample that lists them to the last); the optical axis comes from the
    head angles on ``/joint_states`` by :func:`attention_bt.model.kinematics.camera_transform`.
    """
    if not trace.joints or not trace.truth:
        empty = np.zeros(0)
        return Dense(empty, empty, empty, empty, empty, {})
    j = np.array(trace.joints, dtype=np.float64)
    order = np.argsort(j[:, 0], kind="stable")
    j = j[order]
    t, yaw, pitch = j[:, 0], j[:, 1], j[:, 2]
    bx, by, bth = _base_at(trace.truth, t)
    walls = np.array([r["wall"] for r in trace.truth], dtype=np.float64)
    idx = np.clip(np.searchsorted(walls, t, side="right") - 1, 0, len(walls) - 1)
    ids = sorted({str(p["id"]) for r in trace.truth for p in r.get("people", [])})
    off: dict[str, FloatArray] = {pid: np.full(len(t), np.nan) for pid in ids}
    origins = np.zeros((len(t), 3))
    axes = np.zeros((len(t), 3))
    for k in range(len(t)):
        m = camera_transform(
            HeadAngles(float(yaw[k]), float(pitch[k])),
            Pose2D(float(bx[k]), float(by[k]), float(bth[k])),
        )
        origins[k] = m[:3, 3]
        axes[k] = m[:3, 0] / np.linalg.norm(m[:3, 0])
    for k in range(len(t)):
        record = trace.truth[int(idx[k])]
        if t[k] < walls[0] - 0.2 or t[k] > walls[-1] + 0.2:
            continue
        for p in record.get("people", []):
            v = np.array([p["x"], p["y"], p["face_height"]], dtype=np.float64) - origins[k]
            c = float(np.dot(v, axes[k]) / max(np.linalg.norm(v), 1e-9))
            off[str(p["id"])][k] = math.degrees(math.acos(max(-1.0, min(1.0, c))))
    world_yaw = np.degrees(np.angle(np.exp(1j * (bth + yaw))))
    return Dense(t, yaw, pitch, world_yaw, np.degrees(pitch), off)


# ----------------------------------------------------------------------------------
# Social: orienting to a voice, time on faces, shares, dwells
# ----------------------------------------------------------------------------------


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


def _sample_period(records: Sequence[Mapping[str, Any]]) -> float:
    if len(records) < 2:
        return 0.1
    return float(np.median(np.diff([r["wall"] for r in records])))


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
    dt = _sample_period(records)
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
    dt = _sample_period(records)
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
# Seeking and location
# ----------------------------------------------------------------------------------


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


def location_aims(trace: Trace, *, settle_window_s: float = 1.0) -> list[LocationAim]:
    """For each location request: the camera ray's angle from the point
    (:func:`attention_bt.model.kinematics.aim_error`, ground-truth head and base), median
    over the last ``settle_window_s`` before the next request (or the end)."""
    reqs = [(t, p) for t, m, p in trace.requests if m == "location"]
    out: list[LocationAim] = []
    for i, (t0, point) in enumerate(reqs):
        t1 = reqs[i + 1][0] if i + 1 < len(reqs) else trace.end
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


# ----------------------------------------------------------------------------------
# Scanning: fixations, distinct directions, revisits, a face that appears
# ----------------------------------------------------------------------------------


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
) -> list[tuple[Fixation, Fixation]]:
    """Pairs (earlier, later) of fixations within ``radius_deg`` of each other, not
    consecutive, the later one chosen less than ``window_s - margin_s`` after the
    earlier one was: a return to a place its inhibition should still block.

    A fixation counts as chosen when the head leaves the one before (the tree picks the
    next place and sends the head there in the same tick); the first one when it
    starts. ``margin_s`` (one frame of the memory's 10 Hz clock) absorbs the fixation
    filter's timing, so a return just as the window closes is not counted."""

    def chosen(k: int) -> float:
        return fix[k - 1].end if k > 0 else fix[k].start

    out: list[tuple[Fixation, Fixation]] = []
    for i, later in enumerate(fix):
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


# ----------------------------------------------------------------------------------
# Head motion and counters
# ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class HeadMotion:
    peak_velocity_deg_s: float  # max over both joints of |dq/dt|
    peak_jerk_deg_s3: float  # max over both joints of |d3q/dt3|
    p99_jerk_deg_s3: float  # 99th percentile of |d3q/dt3| while moving


def head_motion(joints: Sequence[Sequence[float]], rate_hz: float = 50.0) -> HeadMotion:
    """Velocity and jerk of each joint from ``/joint_states``.

    Samples are ``(stamp, yaw, pitch)`` or ``(stamp, yaw, pitch, yaw_velocity,
    pitch_velocity)`` (radians, rad/s). With the velocities (the simulator publishes
    its model's, each over the model's own time step) the velocity is theirs and the
    jerk is their second difference; without, the velocity is the first difference of
    the positions and the jerk their third. Either is first resampled on a uniform
    ``rate_hz`` grid of the stamps (linear interpolation), so uneven publication does
    not become jerk. Positions over stamps are not enough for the peak velocity: the
    simulator stamps a sample a few milliseconds after computing it, by a varying
    amount under load, which reads as +-10 % at 200 deg/s."""
    if len(joints) < 5:
        return HeadMotion(0.0, 0.0, 0.0)
    j = np.array(sorted(tuple(x) for x in joints), dtype=np.float64)
    t = j[:, 0]
    grid = np.arange(t[0], t[-1], 1.0 / rate_hz)
    if len(grid) < 5:
        return HeadMotion(0.0, 0.0, 0.0)
    h = 1.0 / rate_hz
    have_velocity = j.shape[1] >= 5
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


def counter_delta(trace: Trace, group: str, name: str) -> int:
    """How much a simulator counter (``head_goals`` or ``base_commands``) grew in the run."""
    values = [int(r[group][name]) for r in trace.truth if group in r and name in r[group]]
    return values[-1] - values[0] if values else 0


def run_minutes(trace: Trace) -> float:
    return max(trace.end - trace.start, 1e-9) / 60.0


# ----------------------------------------------------------------------------------
# Targets and the summary
# ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Row:
    """One line of the report: a metric, its measured value, its target, how it fares."""

    key: str
    label: str
    value: float | None
    unit: str
    target: str
    ok: bool | None  # None: no target
    miss: str = ""
    detail: str = ""


def _fmt(value: float | None, unit: str) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a" if value is None else "inf"
    if unit == "%":
        return f"{100.0 * value:.1f} %"
    if unit in ("s", "deg"):
        return f"{value:.2f} {unit}"
    if unit == "":
        return f"{value:g}"
    return f"{value:.1f} {unit}"


def _at_most(value: float | None, limit: float, unit: str) -> tuple[bool, str]:
    if value is None or not math.isfinite(value):
        return False, "not measured / never happened"
    if value <= limit:
        return True, ""
    return False, f"{_fmt(value - limit, unit)} over"


def _at_least(value: float | None, limit: float, unit: str) -> tuple[bool, str]:
    if value is None or not math.isfinite(value):
        return False, "not measured"
    if value >= limit:
        return True, ""
    if unit == "%":
        return False, f"{100.0 * (limit - value):.1f} points short"
    return False, f"{_fmt(limit - value, unit)} short"


def _median(values: Iterable[float]) -> float | None:
    vals = list(values)
    return float(statistics.median(vals)) if vals else None


def _p(values: Sequence[float], q: float) -> float | None:
    """Nearest-rank percentile (infinite values allowed: "never")."""
    if not len(values):
        return None
    ranked = sorted(values)
    k = min(len(ranked) - 1, max(0, math.ceil(q / 100.0 * len(ranked)) - 1))
    return float(ranked[k])


@dataclass
class Summary:
    rows: list[Row]
    json: dict[str, float | int | None]
    details: dict[str, Any]


def summarise(
    traces: Sequence[Trace],
    *,
    inhibition_window_s: float = 10.0,
    half_hfov_deg: float = 34.75,
) -> Summary:
    """Every metric over the runs that feed it, the report rows and the JSON object."""
    rows: list[Row] = []
    details: dict[str, Any] = {}
    dense_cache = {id(tr): dense_view(tr) for tr in traces}

    def by_role(role: str) -> list[Trace]:
        return [tr for tr in traces if role in tr.roles]

    # -- orienting to a voice
    events: list[OrientEvent] = []
    for tr in by_role("orient"):
        events.extend(orient_events(tr, dense_cache[id(tr)], half_hfov_deg=half_hfov_deg))
    lat = [e.latency if e.latency is not None else math.inf for e in events]
    orient = _median(lat) if lat else None
    ok, miss = _at_most(orient, 0.8, "s")
    inview = [x for x, e in zip(lat, events, strict=True) if e.in_view]
    outview = [x for x, e in zip(lat, events, strict=True) if not e.in_view]
    blocked = [x for x, e in zip(lat, events, strict=True) if not e.in_view and e.face_in_view]
    missed = sum(1 for x in lat if not math.isfinite(x))
    react = [e.reaction for e in events if e.in_view and e.reaction is not None]
    travel = [
        e.latency - e.reaction
        for e in events
        if e.in_view and e.reaction is not None and e.latency is not None
    ]
    detail = (
        f"{len(events)} onsets; p90 {_fmt(_p(lat, 90), 's')}; {missed} never oriented; "
        f"in view median {_fmt(_median(inview), 's')} (n={len(inview)}: reaction "
        f"{_fmt(_median(react), 's')} + travel {_fmt(_median(travel), 's')}), "
        f"out of view {_fmt(_median(outview), 's')} (n={len(outview)}, "
        f"{len(blocked)} with another face in view)"
    )
    rows.append(
        Row(
            "orient_voice_s",
            "time to orient to a new voice (median)",
            orient,
            "s",
            "<= 0.8 s",
            ok,
            miss,
            detail,
        )
    )
    details["orient_events"] = [e.__dict__ for e in events]

    # -- time on faces, shares, dwells
    social = by_role("social")
    total = on = off_moving = off_still = present = present_on = 0.0
    per_run: list[str] = []
    for tr in social:
        s = social_shares(tr)
        total += s.social_s
        on += s.on_face_s
        off_moving += s.off_moving_s
        off_still += s.off_still_s
        per_run.append(f"{tr.name} {100 * s.on_face:.0f} %")
        anyone = social_shares(tr, stimulus_only=False)
        present += anyone.social_s
        present_on += anyone.on_face_s
    share = on / total if total > 0 else None
    present_share = present_on / present if present > 0 else None
    ok, miss = _at_least(share, 0.90, "%")
    rows.append(
        Row(
            "social_on_face_share",
            "social time aimed within 5 deg of a face",
            share,
            "%",
            ">= 90 %",
            ok,
            miss,
            f"{total:.0f} s with someone to attend (with anyone present, perceivable "
            f"or not: {present:.0f} s, {_fmt(present_share, '%')} on a face); "
            f"off a face {off_moving:.1f} s turning, "
            f"{off_still:.1f} s at rest; " + ", ".join(per_run),
        )
    )

    persons = by_role("persons")
    pooled: dict[str, float] = {}
    ptotal = 0.0
    for tr in persons:
        s = social_shares(tr)
        ptotal += s.social_s
        for pid, sec in s.per_person_s.items():
            pooled[pid] = pooled.get(pid, 0.0) + sec
    per = {pid: sec / ptotal for pid, sec in sorted(pooled.items())} if ptotal > 0 else {}
    min_share = min(per.values()) if per else None
    ok, miss = _at_least(min_share, 0.15, "%")
    rows.append(
        Row(
            "min_person_share",
            "least-attended of three people (share of social time)",
            min_share,
            "%",
            ">= 15 % each",
            ok,
            miss,
            ", ".join(f"person {k}: {100 * v:.0f} %" for k, v in per.items()),
        )
    )
    details["person_shares"] = per
    all_dwells = [d for tr in persons for d in dwells(tr)]
    secs = [d.seconds for d in all_dwells]
    med = _median(secs)
    ok = med is not None and 1.0 <= med <= 4.0
    miss = ""
    if med is not None and med < 1.0:
        miss = f"{1.0 - med:.2f} s under"
    elif med is not None and med > 4.0:
        miss = f"{med - 4.0:.2f} s over"
    elif med is None:
        miss = "no complete dwell"
    rows.append(
        Row(
            "median_dwell_s",
            "median dwell on a face (three people)",
            med,
            "s",
            "1-4 s",
            ok,
            miss,
            f"{len(secs)} dwells; p10 {_fmt(_p(secs, 10), 's')}, p90 {_fmt(_p(secs, 90), 's')}",
        )
    )
    details["dwells"] = [d.__dict__ for d in all_dwells]

    # -- seeking
    found = [seek_result(tr) for tr in by_role("seek_found")]
    good = [r for r in found if r.outcome == 2 and r.confirmed]
    rate = len(good) / len(found) if found else None
    ok = rate is not None and rate >= 1.0
    gaze_s = [r.seconds for r in good if r.seconds is not None]
    rows.append(
        Row(
            "seek_success_rate",
            "seek success, someone looking at the robot",
            rate,
            "%",
            "100 %",
            ok,
            "" if ok else f"{len(found) - len(good)} of {len(found)} failed",
            f"time to mutual gaze median {_fmt(_median(gaze_s), 's')}, "
            f"max {_fmt(max(gaze_s) if gaze_s else None, 's')}",
        )
    )
    details["seek_found"] = [r.__dict__ for r in found]
    none = [seek_result(tr) for tr in by_role("seek_none")]
    fail_times = [
        r.seconds if (r.outcome == 3 and r.seconds is not None) else math.inf for r in none
    ]
    worst = max(fail_times) if fail_times else None
    ok, miss = _at_most(worst, 90.0, "s")
    rows.append(
        Row(
            "seek_fail_report_s",
            "time to report failure, nobody there (worst)",
            worst,
            "s",
            "<= 90 s",
            ok,
            miss,
            f"{len(none)} runs; false 'found': {sum(1 for r in none if r.outcome == 2)}",
        )
    )
    details["seek_none"] = [r.__dict__ for r in none]

    # -- location
    aims = [a for tr in by_role("location") for a in location_aims(tr)]
    errs = [a.error_deg for a in aims if math.isfinite(a.error_deg)]
    worst_err = max(errs) if errs else None
    ok, miss = _at_most(worst_err, 1.0, "deg")
    rows.append(
        Row(
            "location_error_deg",
            "location aim error, settled (worst point)",
            worst_err,
            "deg",
            "<= 1 deg",
            ok,
            miss,
            f"{len(aims)} points; median {_fmt(_median(errs), 'deg')}; settle median "
            f"{_fmt(_median(a.settle_s for a in aims if a.settle_s is not None), 's')}",
        )
    )
    details["location"] = [a.__dict__ for a in aims]

    # -- scanning
    rates: list[float] = []
    n_rev = 0
    n_fix = 0
    fix_s: list[float] = []
    for tr in by_role("scan"):
        d = dense_cache[id(tr)]
        lo, hi = tr.window or (tr.start + WARMUP_S, tr.end)
        lo = max(lo, tr.start + WARMUP_S)
        sel = (d.t >= lo) & (d.t <= hi)
        fx = fixations(d.t[sel], d.world_yaw_deg[sel], d.world_pitch_deg[sel])
        n_fix += len(fx)
        fix_s.extend(f.seconds for f in fx)
        rates.append(distinct_directions(fx) / max((hi - lo) / 60.0, 1e-9))
        n_rev += len(revisits(fx, window_s=inhibition_window_s))
    scan_rate = _median(rates)
    ok, miss = _at_least(scan_rate, 8.0, "/min")
    rows.append(
        Row(
            "scan_directions_per_min",
            "scanning: distinct directions a minute",
            scan_rate,
            "/min",
            ">= 8 /min",
            ok,
            miss,
            f"{n_fix} fixations, median {_fmt(_median(fix_s), 's')}",
        )
    )
    ok = n_rev == 0 if rates else False
    rows.append(
        Row(
            "scan_revisits",
            f"scanning: revisits inside {inhibition_window_s:g} s",
            float(n_rev) if rates else None,
            "",
            "0",
            ok,
            "" if ok else f"{n_rev} revisits",
        )
    )
    appear: list[float] = []
    never = 0
    for tr in by_role("face_appears"):
        d = dense_cache[id(tr)]
        lo, hi = tr.window or (tr.start, tr.end)
        sel = d.t >= hi - 0.5
        fx = fixations(d.t[sel], d.world_yaw_deg[sel], d.world_pitch_deg[sel])
        for pid, when in tr.appear.items():
            if when < hi - 0.5:
                continue
            got = first_fixation_on(d, fx, pid, when)
            if got is None:
                never += 1
            else:
                appear.append(got)
    rows.append(
        Row(
            "scan_first_face_s",
            "scanning: time to first fixate a face that appears",
            _median(appear),
            "s",
            "(none)",
            None,
            "",
            f"{len(appear)} faces; max {_fmt(max(appear) if appear else None, 's')}; "
            f"{never} never fixated",
        )
    )

    # -- head motion, violations, base
    motions = [head_motion(tr.joints) for tr in traces]
    peak_v = max((m.peak_velocity_deg_s for m in motions), default=None)
    peak_j = max((m.peak_jerk_deg_s3 for m in motions), default=None)
    p99_j = _median(m.p99_jerk_deg_s3 for m in motions)
    rows.append(
        Row(
            "head_peak_velocity_deg_s",
            "head peak velocity (any joint, any run)",
            peak_v,
            "deg/s",
            "(none; setting 200, joint limit 420)",
            None,
        )
    )
    rows.append(
        Row(
            "head_peak_jerk_deg_s3",
            "head peak jerk (any joint, any run)",
            peak_j,
            "deg/s^3",
            "(none)",
            None,
            "",
            f"p99 while moving, median over runs {_fmt(p99_j, 'deg/s^3')}",
        )
    )
    lim = sum(counter_delta(tr, "head_goals", "limit_violations") for tr in traces)
    vel = sum(counter_delta(tr, "head_goals", "velocity_violations") for tr in traces)
    goals = sum(counter_delta(tr, "head_goals", "goals") for tr in traces)
    rows.append(
        Row(
            "limit_violations",
            "joint-limit + velocity-limit violations (all runs)",
            float(lim + vel),
            "",
            "0",
            lim + vel == 0,
            "" if lim + vel == 0 else f"{lim + vel} violations",
            f"joint-limit {lim}, velocity-limit {vel}, of {goals} head goals",
        )
    )
    base_rates: dict[str, list[float]] = {}
    for tr in traces:
        n = counter_delta(tr, "base_commands", "commands")
        base_rates.setdefault(tr.mode, []).append(n / run_minutes(tr))
    social_base = _median(base_rates.get("social", []))
    rows.append(
        Row(
            "base_rotations_per_min",
            "base rotations a minute (social)",
            social_base,
            "/min",
            "(none)",
            None,
            "",
            ", ".join(f"{m} {_fmt(_median(v), '/min')}" for m, v in sorted(base_rates.items())),
        )
    )

    json_keys = (
        "orient_voice_s",
        "social_on_face_share",
        "min_person_share",
        "median_dwell_s",
        "seek_success_rate",
        "seek_fail_report_s",
        "location_error_deg",
        "scan_directions_per_min",
        "scan_revisits",
        "limit_violations",
    )
    values = {r.key: r.value for r in rows}
    out: dict[str, float | int | None] = {}
    for k in json_keys:
        v = values.get(k)
        if v is None or not math.isfinite(v):
            out[k] = None
        elif k in ("scan_revisits", "limit_violations"):
            out[k] = int(v)
        else:
            out[k] = round(float(v), 4)
    return Summary(rows, out, details)


def format_table(rows: Sequence[Row]) -> str:
    """The report as an aligned text (and Markdown) table."""
    head = ("metric", "measured", "target", "verdict")
    lines = [head]
    for r in rows:
        verdict = "-" if r.ok is None else ("ok" if r.ok else f"MISS ({r.miss})")
        lines.append((r.label, _fmt(r.value, r.unit), r.target, verdict))
    widths = [max(len(x[i]) for x in lines) for i in range(4)]
    out = [
        "| " + " | ".join(c.ljust(w) for c, w in zip(line, widths, strict=True)) + " |"
        for line in lines
    ]
    out.insert(1, "|" + "|".join("-" * (w + 2) for w in widths) + "|")
    return "\n".join(out)
