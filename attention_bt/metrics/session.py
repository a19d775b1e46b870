"""A session recorded on the robot, judged without ground truth.

One concept: what can be measured from what the robot itself records — its joint
states, the face detector's and the sound localiser's messages, and the attention
node's status — in a real room, where nobody knows where the people really are.
``ros_adapter.tools.record`` reads a rosbag into a :class:`Session`; these functions turn it
into figures:

- :func:`face_centred_share`: of the time the detector reports faces, the share with
  one within :data:`CENTRED_DEG` of the image centre (the camera looking at someone);
- :func:`dwells`: how long the head rests between moves (:data:`REST_SPEED_DEG_S`);
- :func:`orient_times`: after a voice starts (after :data:`SILENCE_S` of silence), how
  long until the head points within :data:`ORIENTED_DEG` of where it was heard (the
  direction made absolute with the head pose when it was heard);
- :func:`head_limits`: joint readings outside the head's range;
- head velocity and jerk: :func:`attention_bt.metrics.motion.head_motion` (on the
  published joint velocities when every joint state has them);
- :func:`status_timeline`: the mode and status changes.

Times are the bag's (the recording machine's clock, seconds); angles degrees unless a
name says otherwise.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from attention_bt.model.geometry import CameraSpec
from attention_bt.model.limits import PEPPER_HEAD, JointLimits
from attention_bt.model.percepts import Face

CENTRED_DEG = 5.0
"""A face this close to the image centre (its angle from the optical axis): looked at."""

FACE_FRESH_S = 0.5
"""A face message counts for this long after it arrived (the node's staleness budget)."""

REST_SPEED_DEG_S = 10.0
"""The head turning slower than this is at rest (a fixation, not a move)."""

REST_MIN_S = 0.2
"""A rest this long at least is a dwell."""

SILENCE_S = 1.0
"""A sound direction after this much silence is a new voice."""

ORIENTED_DEG = 10.0
"""The head this close to where a voice was heard: oriented to it."""

ORIENT_GIVE_UP_S = 5.0
"""A voice not turned to within this long is not answered."""


@dataclass
class Session:
    """What a recording holds, as plain data.

    ``joints``: ``(t, yaw, pitch)`` radians, ``t`` the message's own stamp where it has
    one. ``joint_velocities``: ``(yaw, pitch)`` rad/s as each joint state published
    them, one per ``joints`` entry, or empty when a message had none. ``faces``:
    ``(t, faces)`` per detector message (pixels, depth). ``voices``: ``(t, degrees)``
    head-relative, left positive.
    ``status``: ``(t, state, value)``. ``camera``: the camera the faces' pixels are in.
    ``sound_latency_s``: how long after it was heard a sound direction arrives.
    """

    camera: CameraSpec
    joints: list[tuple[float, float, float]] = field(default_factory=list)
    joint_velocities: list[tuple[float, float]] = field(default_factory=list)
    faces: list[tuple[float, tuple[Face, ...]]] = field(default_factory=list)
    voices: list[tuple[float, float]] = field(default_factory=list)
    status: list[tuple[float, str, int]] = field(default_factory=list)
    sound_latency_s: float = 0.1

    @property
    def start(self) -> float:
        stamps = [j[0] for j in self.joints] + [f[0] for f in self.faces]
        return min(stamps) if stamps else 0.0

    @property
    def end(self) -> float:
        stamps = [j[0] for j in self.joints] + [f[0] for f in self.faces]
        return max(stamps) if stamps else 0.0


def _off_centre_deg(face: Face, camera: CameraSpec) -> float:
    dyaw = camera.yaw_of(face.x)
    dpitch = camera.pitch_of(face.y)
    return math.degrees(math.hypot(dyaw, dpitch))


@dataclass(frozen=True)
class CentredShare:
    share: float | None  # None: no faces were reported at all
    with_faces_s: float
    centred_s: float


def face_centred_share(session: Session, step_s: float = 0.05) -> CentredShare:
    """Of the time a fresh face message reports faces, the share in which one of them
    is within :data:`CENTRED_DEG` of the image centre; sampled every ``step_s``."""
    if not session.faces:
        return CentredShare(None, 0.0, 0.0)
    stamps = np.array([f[0] for f in session.faces])
    with_faces = centred = 0.0
    for t in np.arange(session.start, session.end, step_s):
        k = int(np.searchsorted(stamps, t, side="right")) - 1
        if k < 0 or t - stamps[k] > FACE_FRESH_S or not session.faces[k][1]:
            continue
        with_faces += step_s
        if min(_off_centre_deg(f, session.camera) for f in session.faces[k][1]) <= CENTRED_DEG:
            centred += step_s
    share = centred / with_faces if with_faces > 0 else None
    return CentredShare(share, with_faces, centred)


def _speeds_deg_s(joints: Sequence[tuple[float, float, float]]) -> tuple[np.ndarray, np.ndarray]:
    j = np.array(sorted(joints))
    dt = np.diff(j[:, 0])
    dt[dt <= 0] = np.nan
    speed = np.degrees(np.hypot(np.diff(j[:, 1]), np.diff(j[:, 2]))) / dt
    return j[1:, 0], np.nan_to_num(speed, nan=0.0)


def dwells(session: Session) -> list[float]:
    """How long (s) each rest of the head lasted: speed below :data:`REST_SPEED_DEG_S`
    for at least :data:`REST_MIN_S`; the first and last (cut by the recording) left out."""
    if len(session.joints) < 3:
        return []
    t, speed = _speeds_deg_s(session.joints)
    out: list[float] = []
    begun: float | None = None
    for ti, si in zip(t, speed, strict=True):
        if si < REST_SPEED_DEG_S:
            begun = ti if begun is None else begun
        else:
            if begun is not None and ti - begun >= REST_MIN_S:
                out.append(float(ti - begun))
            begun = None
    return out[1:] if len(out) > 1 else []


def _head_yaw_at(joints: np.ndarray, t: float) -> float | None:
    if t < joints[0, 0] or t > joints[-1, 0]:
        return None
    return float(np.interp(t, joints[:, 0], joints[:, 1]))


def orient_times(session: Session) -> list[float | None]:
    """For each new voice, seconds from its arrival until the head pointed within
    :data:`ORIENTED_DEG` of where it was heard (None: not within
    :data:`ORIENT_GIVE_UP_S`). Where it was heard: the head's yaw when it was heard
    (arrival minus ``sound_latency_s``) plus the direction it came from."""
    if not session.joints or not session.voices:
        return []
    joints = np.array(sorted(session.joints))
    out: list[float | None] = []
    last = -math.inf
    for t, degrees in sorted(session.voices):
        new = t - last >= SILENCE_S
        last = t
        if not new:
            continue
        heard = _head_yaw_at(joints, t - session.sound_latency_s)
        if heard is None:
            continue
        where = math.degrees(heard) + degrees
        later = joints[(joints[:, 0] >= t) & (joints[:, 0] <= t + ORIENT_GIVE_UP_S)]
        off = np.abs((np.degrees(later[:, 1]) - where + 180.0) % 360.0 - 180.0)
        hit = np.nonzero(off <= ORIENTED_DEG)[0]
        out.append(float(later[hit[0], 0] - t) if hit.size else None)
    return out


def head_limits(session: Session, limits: JointLimits = PEPPER_HEAD) -> int:
    """Joint readings outside the head's range (a hair of round-off allowed)."""
    tol = 1e-4
    return sum(
        1
        for _, yaw, pitch in session.joints
        if not (
            limits.yaw_min - tol <= yaw <= limits.yaw_max + tol
            and limits.pitch_min - tol <= pitch <= limits.pitch_max + tol
        )
    )


def status_timeline(session: Session) -> list[tuple[float, str, int]]:
    """Each change of the published (state, value), with when it was first seen."""
    out: list[tuple[float, str, int]] = []
    for t, state, value in sorted(session.status):
        if not out or out[-1][1:] != (state, value):
            out.append((t, state, value))
    return out
