"""When a stimulus was captured, and how the robot was posed at that moment.

One concept: perception describes the past. A face message arrives 100–300 ms after
its image was taken, a sound direction after its audio window, a camera frame carries
its capture time; meanwhile the head may have turned by tens of degrees (200°/s is
10° per 50 ms). Every stimulus is therefore turned into directions with the head and
base pose of its capture instant, looked up in a short history of joint and pose
readings, never with the newest reading.

:class:`PoseHistory` is that history (interpolated, with gaps where readings paused);
:class:`SensorCache` keeps the newest of each input plus the histories, thread-safely,
and stamps each stimulus with its capture time and pose. The ROS subscribers
(``ros_adapter.node.sensors``) and the test fakes (``attention_bt.sim.fakes``) both feed it,
so the same rule holds on the robot and in every test.

Times are seconds of the injected clock; angles radians.
"""

from __future__ import annotations

import bisect
import math
import threading
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from attention_bt.model.geometry import CameraSpec, HeadAngles, Pose2D, wrap_angle
from attention_bt.model.latency import LatencyEstimate, LatencyEstimator
from attention_bt.model.percepts import (
    CameraFrame,
    Face,
    FaceFrame,
    SensorSnapshot,
    Stamped,
    VoiceReading,
)

HISTORY_S = 3.0
"""Readings kept: at least 2 s at 50 Hz (150 joint states), beyond any perception delay."""

MAX_GAP_S = 0.25
"""Two readings further apart than this bracket a pause: the pose in between is unknown."""

MAX_AHEAD_S = 0.1
"""A capture this much after the newest reading still takes that reading (the next one
is on its way); later than that, the pose is unknown."""

VELOCITY_SPAN_S = 0.04
"""The measured head velocity: the joints' turn over this span up to the newest joint
state (two periods at 50 Hz), over the span."""

SPEED_SPAN_S = 0.1
"""How the head was moving at a capture: its turn from half this before to half after
(a face message is dated by its arrival, give or take the detector's jitter, so what
matters is the head's speed over such a span, not at one instant)."""


class PoseHistory:
    """Timed readings of a value that moves continuously (joint angles, base heading).

    ``at(t)`` interpolates linearly between the readings around ``t``. It answers None
    (unknown) before the first reading, across a pause longer than
    :data:`MAX_GAP_S`, and more than :data:`MAX_AHEAD_S` after the newest one; with
    ``hold``, the reading before a pause or the newest one instead (a value that is
    reported only while it changes). The newest reading is kept whatever its age. Not
    thread-safe: :class:`SensorCache` locks around it.
    """

    def __init__(
        self,
        keep_s: float = HISTORY_S,
        *,
        angular: tuple[bool, ...] = (False,),
        hold: bool = False,
    ) -> None:
        self.keep_s = keep_s
        self.angular = angular  # per component: wrap differences into (-pi, pi]
        self.hold = hold
        self._stamps: list[float] = []
        self._values: list[tuple[float, ...]] = []

    def __len__(self) -> int:
        return len(self._stamps)

    def add(self, stamp: float, value: tuple[float, ...]) -> None:
        """Append a reading; one older than the newest (out of order) is ignored."""
        if not math.isfinite(stamp) or (self._stamps and stamp < self._stamps[-1]):
            return
        self._stamps.append(stamp)
        self._values.append(value)
        cut = bisect.bisect_left(self._stamps, stamp - self.keep_s)
        if self.hold:
            cut -= 1  # the reading before the window still says what held at its start
        if cut > 0:
            del self._stamps[:cut]
            del self._values[:cut]

    def newest(self) -> tuple[float, tuple[float, ...]] | None:
        return (self._stamps[-1], self._values[-1]) if self._stamps else None

    def clear(self) -> None:
        self._stamps.clear()
        self._values.clear()

    def at(self, t: float) -> tuple[float, ...] | None:
        stamps = self._stamps
        if not stamps or not math.isfinite(t) or t < stamps[0]:
            return None
        if t >= stamps[-1]:
            return self._values[-1] if self.hold or t - stamps[-1] <= MAX_AHEAD_S else None
        i = bisect.bisect_right(stamps, t)  # stamps[i - 1] <= t < stamps[i]
        t0, t1 = stamps[i - 1], stamps[i]
        if t1 - t0 > MAX_GAP_S:
            return self._values[i - 1] if self.hold else None
        f = (t - t0) / (t1 - t0) if t1 > t0 else 0.0
        out = []
        for k, (a, b) in enumerate(zip(self._values[i - 1], self._values[i], strict=True)):
            d = b - a
            if k < len(self.angular) and self.angular[k]:
                d = wrap_angle(d)
            out.append(a + f * d)
        return tuple(out)

    def first_range(self, t0: float, t1: float) -> float | None:
        """How far the first component ranged from ``t0`` to ``t1``: the largest minus
        the smallest of its readings between them and of :meth:`at` at both ends (so
        no interpolated moment between them lies outside); None with no reading
        there."""
        stamps = self._stamps
        i, j = bisect.bisect_left(stamps, t0), bisect.bisect_right(stamps, t1)
        inside = [v[0] for v in self._values[i:j]]
        for end in (self.at(t0), self.at(t1)):
            if end is not None:
                inside.append(end[0])
        return max(inside) - min(inside) if inside else None

    def first_at(self, times: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """``at(t)[0]`` for many times at once, NaN where :meth:`at` says None: for the
        latency's search, which asks for the head's yaw at hundreds of moments. For a
        component whose consecutive readings never differ by half a turn (a joint
        angle: its wrapped and plain differences are the same), without ``hold``."""
        if self.hold:
            raise ValueError("PoseHistory.first_at: not for a history that holds")
        times = np.asarray(times, dtype=np.float64)
        if not self._stamps:
            return np.full(times.shape, np.nan)
        stamps = np.asarray(self._stamps)
        values = np.asarray([v[0] for v in self._values])
        out = np.interp(times, stamps, values)
        i = np.clip(np.searchsorted(stamps, times, side="right"), 1, len(stamps) - 1)
        gap = stamps[i] - stamps[i - 1] > MAX_GAP_S if len(stamps) > 1 else False
        ahead = times >= stamps[-1]
        unknown = ~np.isfinite(times) | (times < stamps[0])
        unknown |= ahead & (times - stamps[-1] > MAX_AHEAD_S)
        unknown |= ~ahead & gap
        out[ahead] = values[-1]
        out[unknown] = np.nan
        return np.asarray(out, dtype=np.float64)


@dataclass(frozen=True)
class Capture:
    """The capture instant of a stimulus: when, and the head and base pose then.

    ``head`` and ``heading`` are None when the histories do not cover ``stamp``;
    ``head_speed`` (rad/s, the larger joint's, over :data:`SPEED_SPAN_S` around it)
    None when they do not cover that span.
    """

    stamp: float
    head: HeadAngles | None
    heading: float | None
    head_speed: float | None = None


@dataclass
class SensorCache:
    """The newest of each input, and the pose histories, under one lock.

    Implements :class:`attention_bt.ports.SensorSource` (``snapshot``). Writers give
    each reading its arrival time (``now``); faces and voices are dated back by
    their configured latency, images by their own capture stamp, and each gets the
    head and base pose of that instant.
    """

    face_latency_s: float = 0.0
    sound_latency_s: float = 0.0
    camera: CameraSpec | None = None  # given: the face latency is measured (latency.py)
    yaw_offset: float = 0.0  # xOffsetToHeadYaw, for the measurement
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False)
    _head: PoseHistory = field(default_factory=lambda: PoseHistory(angular=(True, False)))
    # The heading is held between reports: a localiser may publish only while the base
    # moves (inputs keep the pose whatever its age, for the same reason), and a capture
    # heading unknown while the present one is known would mix the base frame with the
    # world's (a motion gaze jumped by the base heading, 60 deg, that way).
    _heading: PoseHistory = field(default_factory=lambda: PoseHistory(angular=(True,), hold=True))
    _faces: FaceFrame | None = None
    _voice: VoiceReading | None = None
    _joints: Stamped | None = None
    _pose: Stamped | None = None
    _image: CameraFrame | None = None
    _image_seq: int = 0
    _latency: LatencyEstimator | None = None

    def __post_init__(self) -> None:
        if self.camera is not None:
            self._latency = LatencyEstimator(self.face_latency_s, self.camera, self.yaw_offset)

    def face_latency(self) -> LatencyEstimate:
        """The face latency faces are dated with: measured from the head's own turns
        once enough of them agree (:mod:`attention_bt.model.latency`), else the
        configured one."""
        with self._lock:
            if self._latency is None:
                return LatencyEstimate(self.face_latency_s, 0)
            return self._latency.estimate

    def _head_yaw_at(self, t: float) -> float | None:
        value = self._head.at(t)
        return None if value is None else value[0]

    # --- the pose of the robot ---------------------------------------------------------

    def put_joints(self, head: HeadAngles, now: float) -> None:
        with self._lock:
            self._joints = Stamped(head, now)
            self._head.add(now, (head.yaw, head.pitch))

    def put_pose(self, pose: Pose2D, now: float) -> None:
        with self._lock:
            self._pose = Stamped(pose, now)
            self._heading.add(now, (pose.theta,))

    def capture(self, stamp: float) -> Capture:
        """When ``stamp`` was, how the head and base were posed (None where unknown)."""
        with self._lock:
            return self._capture(stamp)

    def _capture(self, stamp: float) -> Capture:
        head = self._head.at(stamp)
        heading = self._heading.at(stamp)
        before = self._head.at(stamp - SPEED_SPAN_S / 2)
        after = self._head.at(stamp + SPEED_SPAN_S / 2)
        speed = None
        if before is not None and after is not None:
            turned = max(abs(wrap_angle(after[0] - before[0])), abs(after[1] - before[1]))
            speed = turned / SPEED_SPAN_S
        return Capture(
            stamp,
            None if head is None else HeadAngles(head[0], head[1]),
            None if heading is None else heading[0],
            speed,
        )

    # --- stimuli -----------------------------------------------------------------------

    def put_faces(self, faces: tuple[Face, ...], now: float) -> FaceFrame:
        """A face message that arrived at ``now``: taken a face latency earlier
        (:meth:`face_latency`: measured, or ``face_latency_s`` until it is)."""
        with self._lock:
            latency, dated = self.face_latency_s, True
            if self._latency is not None:
                self._latency.observe(
                    now,
                    [(f.label, f.x) for f in faces],
                    self._head_yaw_at,
                    self._head.first_at,
                    self._head.first_range,
                )
                latency = self._latency.estimate.value
                dated = self._latency.estimate.trusted
            c = self._capture(now - latency)
            frame = FaceFrame(faces, c.stamp, c.head, c.heading, now, c.head_speed, dated, latency)
            self._faces = frame
        return frame

    def put_voice(self, yaw: float, now: float) -> VoiceReading:
        """A sound direction (head-relative, rad) that arrived at ``now``."""
        with self._lock:
            c = self._capture(now - self.sound_latency_s)
            voice = VoiceReading(yaw, c.stamp, c.head, c.heading, now)
            self._voice = voice
        return voice

    def put_image(
        self, pixels: npt.NDArray[np.uint8], now: float, captured: float | None = None
    ) -> CameraFrame:
        """A camera frame that arrived at ``now``, taken at ``captured`` (its header's
        stamp; None or 0 when the driver left it unset: then its arrival)."""
        when = captured if captured is not None and 0.0 < captured <= now else now
        with self._lock:
            c = self._capture(when)
            self._image_seq += 1
            image = CameraFrame(pixels, c.stamp, self._image_seq, c.head, c.heading, now)
            self._image = image
        return image

    def forget(self) -> None:
        """Drop every reading and both histories (the clock jumped: they are not now)."""
        with self._lock:
            self._faces = self._voice = self._image = None
            self._joints = self._pose = None
            self._head.clear()
            self._heading.clear()
            if self._latency is not None:
                self._latency.forget()

    def snapshot(self) -> SensorSnapshot:
        with self._lock:
            return SensorSnapshot(
                self._faces,
                self._voice,
                self._joints,
                self._pose,
                self._image,
                self._head_velocity(),
            )

    def _head_velocity(self) -> HeadAngles | None:
        """How fast the head turns as measured: over :data:`VELOCITY_SPAN_S` up to the
        newest joint state; None without joint states that span it."""
        newest = self._head.newest()
        if newest is None:
            return None
        before = self._head.at(newest[0] - VELOCITY_SPAN_S)
        if before is None:
            return None
        yaw, pitch = newest[1]
        return HeadAngles(
            wrap_angle(yaw - before[0]) / VELOCITY_SPAN_S, (pitch - before[1]) / VELOCITY_SPAN_S
        )
