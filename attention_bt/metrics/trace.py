"""The recorded run: a :class:`Trace` and the views every metric reads it through.

A trace holds one run's ground truth, joint states, statuses and mode requests on one
wall clock (``docs/metrics.md``, "Signals and clock"). Here are its clock offset
(:func:`truth_offset`), a face's off-axis angle in a ground-truth record
(:func:`off_axis_deg`, :func:`aimed_at`) and the joint-rate view of the camera's aim
(:func:`dense_view`), with the two definitions the metrics share: what counts as aimed
at a face and the warm-up left out at the start of a run.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.model.kinematics import camera_transform

FloatArray = npt.NDArray[np.float64]

ON_FACE_WITHIN_DEG = 5.0  # the optical axis this close to a face: aimed at it
WARMUP_S = 1.0  # the first second after the mode request is left out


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
    ``world``: the simulator's realism overrides (``KEY=VALUE``, as ``attention-sim
    --realism`` takes them): how the world differs from the node's model.
    ``tree``: ``(received, snapshot)`` of ``/overtAttention/tree`` (only when asked
    for: to see why the tree decided what it did).
    ``goals``: ``(received, yaw_rad, pitch_rad)`` of every head goal the node sent (the
    trajectory's last point): where the head was told to go, goal by goal.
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
    goals: list[tuple[float, float, float]] = field(default_factory=list)
    node_params: tuple[str, ...] = ()
    world: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Trace:
        d = dict(data)
        d["roles"] = tuple(d.get("roles", ()))
        d["node_params"] = tuple(d.get("node_params", ()))
        d["world"] = tuple(d.get("world", ()))
        d["joints"] = [tuple(j) for j in d.get("joints", [])]
        d["status"] = [(float(t), str(s), int(v)) for t, s, v in d.get("status", [])]
        d["requests"] = [(float(t), str(m), tuple(p)) for t, m, p in d.get("requests", [])]
        d["speech"] = {k: [tuple(i) for i in v] for k, v in d.get("speech", {}).items()}
        w = d.get("window")
        d["window"] = tuple(w) if w is not None else None
        d["tree"] = [(float(t), dict(snap)) for t, snap in d.get("tree", [])]
        d["goals"] = [(float(t), float(y), float(p)) for t, y, p in d.get("goals", [])]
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


def truth_period(records: Sequence[Mapping[str, Any]]) -> float:
    """The ground truth's sample period (s): the median gap between ``records``' wall
    times (0.1 s, the simulator's 10 Hz, for fewer than two). Each record of a share
    or a dwell stands for this long."""
    if len(records) < 2:
        return 0.1
    return float(np.median(np.diff([r["wall"] for r in records])))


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
