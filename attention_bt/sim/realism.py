"""The robot as it is: the sensor and head imperfections the simulator adds (ROS-free).

On Pepper a face message describes the world as it was 100–300 ms before it arrives,
detections are missed and sometimes false, a tracker's labels change when it loses and
re-acquires a person, sound localisation lags, camera frames carry their capture time,
and the head is a position-controlled joint that lags its trajectory. :class:`Realism`
holds one setting per effect, each with its unit; 0 (or False) switches an effect off,
and :meth:`Realism.ideal` switches them all off (exact, instant sensors and a head that
follows its trajectory exactly, the simulator's behaviour before this module).

The helpers are pure and seeded, so a run is reproducible from the scenario's seed:

- :class:`DelayLine`: a first-in first-out queue of messages with due times (what has
  been captured and is on its way);
- :class:`FaceDetector`: turns the people in view at one capture instant into the
  detections of one face message, with label changes, false positives and misses;
- :class:`JointStatePauses`: an optional schedule of pauses of ``/joint_states``;
- :func:`generator`: independent random streams, one per effect, from one seed.

The head's lag itself lives in :class:`attention_bt.sim.head.HeadModel`
(``time_constant_s``); the ROS node (:mod:`ros_adapter.sim.node`) wires the rest.

Times in seconds, rates as fractions (0 to 1), pixels in the image of the simulated
camera, depths in metres.

The world can also differ from what the node assumes about the robot (issue 20): the
camera's true field of view (``fov_scale``) and lens distortion (``distortion_k1``, see
:mod:`attention_bt.sim.lens`), an error in the frames' stamps (``frame_stamp_error_s``)
and a head controller that misbehaves for a while (``head_fault``, see
:mod:`attention_bt.sim.head_faults`). These are the world's numbers, set in the
scenario (or on ``attention-sim``'s command line), never from the node's configuration:
the node keeps believing its own.
"""

from __future__ import annotations

import math
import zlib
from collections import deque
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, field, fields, replace
from typing import TYPE_CHECKING, Any, Generic, TypeVar

import numpy as np

from attention_bt.model.geometry import CameraSpec

if TYPE_CHECKING:  # the detector only reads the views (scenario imports this module)
    from attention_bt.sim.views import PersonView

T = TypeVar("T")

IDEAL = "ideal"
"""``realism: ideal`` in a scenario file: every effect off."""

ROBOT = "robot"
"""``realism: robot`` in a scenario file: the defaults (the same as no ``realism:``)."""

JOINT_STATE_PAUSE_S = 0.3
"""Length of one pause of ``/joint_states`` when :attr:`Realism.joint_state_pauses` is on."""

JOINT_STATE_PAUSE_EVERY_S = 15.0
"""Mean time from one pause's start to the next (uniform in 0.5–1.5 times this)."""

FIRST_NEW_LABEL = 100
"""New labels (label changes, false positives) are decimal numbers from this one up,
skipping every label used before (the scenario's person ids included)."""

FALSE_POSITIVE_DEPTH_M = (0.5, 5.0)
"""Range (m) of the random depth a false positive carries."""

_FACE_SIZE_M = 0.16  # the face width the world draws (attention_bt.sim.world.FACE_SIZE_M)


class RealismError(ValueError):
    """A realism setting that is not a valid value; ``field`` names it (e.g.
    ``realism.face_miss_rate``). The scenario loader reports it as a
    :class:`~attention_bt.sim.world.ScenarioError` naming the file as well."""

    def __init__(self, field_name: str, reason: str) -> None:
        self.field = field_name
        self.reason = reason
        super().__init__(f"field '{field_name}': {reason}")


_RATES = ("face_miss_rate", "false_positive_rate")
_BOOLS = ("joint_state_pauses",)
_WORDS = ("head_fault",)

HEAD_FAULTS = ("none", "abort", "reject", "ignore", "vanish")
"""The head controller's fault modes (:attr:`Realism.head_fault`)."""

FOV_SCALE_RANGE = (0.5, 2.0)
"""Allowed :attr:`Realism.fov_scale` (the true field of view over the configured one)."""

DISTORTION_K1_RANGE = (-0.3, 0.3)
"""Allowed :attr:`Realism.distortion_k1` (negative: barrel, positive: pincushion)."""

FRAME_STAMP_ERROR_RANGE_S = (0.0, 0.2)
"""Allowed :attr:`Realism.frame_stamp_error_s` (s)."""

_RANGES: dict[str, tuple[float, float]] = {
    "fov_scale": FOV_SCALE_RANGE,
    "distortion_k1": DISTORTION_K1_RANGE,
    "frame_stamp_error_s": FRAME_STAMP_ERROR_RANGE_S,
}
_SIGNED = ("distortion_k1",)


@dataclass(frozen=True)
class Realism:
    """Every imperfection the simulator adds, with its unit; 0 or False is off.

    The defaults are the robot's (:class:`Realism()`); :meth:`ideal` is all off.
    """

    face_latency_s: float = 0.15
    """s, from the camera capture to the face message's publication."""
    face_jitter_s: float = 0.03
    """s, standard deviation of a normal extra delay of each face message; the total
    delay is never negative and messages stay in the order they were captured."""
    face_miss_rate: float = 0.10
    """fraction (0 to < 1) of face MESSAGES dropped entirely (never published)."""
    false_positive_rate: float = 0.02
    """fraction (0 to 1) of published face messages that carry one extra spurious face
    (random position in the image, a label never used before, no mutual gaze, a random
    depth), in that one message only."""
    label_change_s: float = 20.0
    """s, mean time between changes of a tracked person's label to a new one (the
    tracker loses and re-acquires the track; a Poisson process in time, applied when
    the person is next seen); 0 = labels never change."""
    sound_latency_s: float = 0.10
    """s, from the sound's capture (direction relative to the head then) to its
    publication."""
    head_time_constant_s: float = 0.04
    """s, first-order lag of each head joint behind the trajectory's desired position
    (still rate-limited to the joint's velocity limit); 0 = follows it exactly."""
    frame_latency_s: float = 0.03
    """s, from a camera frame's capture (its ``header.stamp``; it is rendered then) to
    its publication; 0 = published at capture."""
    joint_state_pauses: bool = False
    """occasional pauses of ``/joint_states`` (:data:`JOINT_STATE_PAUSE_S` about every
    :data:`JOINT_STATE_PAUSE_EVERY_S`, deterministic from the seed); off by default."""
    fov_scale: float = 1.0
    """the world camera's true horizontal and vertical field of view over the node's
    configured ones (:data:`FOV_SCALE_RANGE`); 1 = as configured. The world projects
    faces and renders frames with the true one."""
    distortion_k1: float = 0.0
    """radial distortion of the world camera (:data:`DISTORTION_K1_RANGE`): a ray at
    normalised coordinates (x, y) = (X/Z, Y/Z) is seen at (x, y)(1 + k1 r²), r² = x² + y²
    (:mod:`attention_bt.sim.lens`); 0 = none."""
    frame_stamp_error_s: float = 0.0
    """s, a constant error of camera frames' ``header.stamp``: the true capture time
    plus this (positive: stamped later than captured) (:data:`FRAME_STAMP_ERROR_RANGE_S`)."""
    head_fault: str = "none"
    """how the head controller misbehaves during the fault window, one of
    :data:`HEAD_FAULTS`: ``abort`` every goal (the head stops), ``reject`` every goal,
    ``ignore`` goals (accepted, reported as succeeded, the head does not move),
    ``vanish`` (the action server is gone, then comes back); ``none`` = never."""
    head_fault_start_s: float = 0.0
    """s of simulator time (since it started) when the fault window opens."""
    head_fault_duration_s: float = 0.0
    """s, the fault window's length; 0 = no window (no fault, whatever the mode)."""

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            where = f"realism.{f.name}"
            if f.name in _BOOLS:
                if not isinstance(value, bool):
                    raise RealismError(where, f"expected true or false, got {value!r}")
                continue
            if f.name in _WORDS:
                if not isinstance(value, str) or value.strip().lower() not in HEAD_FAULTS:
                    raise RealismError(
                        where, f"expected one of {', '.join(HEAD_FAULTS)}, got {value!r}"
                    )
                object.__setattr__(self, f.name, value.strip().lower())
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise RealismError(where, f"expected a number, got {value!r}")
            if not math.isfinite(value):
                raise RealismError(where, f"expected a finite number, got {value!r}")
            if f.name in _RANGES:
                low, high = _RANGES[f.name]
                if not low <= value <= high:
                    raise RealismError(
                        where, f"expected a number from {low:g} to {high:g}, got {value!r}"
                    )
            elif value < 0.0 and f.name not in _SIGNED:
                raise RealismError(where, f"expected a finite number >= 0, got {value!r}")
            if f.name == "face_miss_rate" and value >= 1.0:
                raise RealismError(where, f"expected a fraction 0 <= rate < 1, got {value!r}")
            if f.name in _RATES and value > 1.0:
                raise RealismError(where, f"expected a fraction 0 to 1, got {value!r}")
            object.__setattr__(self, f.name, float(value))

    @classmethod
    def ideal(cls) -> Realism:
        """Everything off: instant, exact sensors and a head that follows exactly."""
        return cls(
            face_latency_s=0.0,
            face_jitter_s=0.0,
            face_miss_rate=0.0,
            false_positive_rate=0.0,
            label_change_s=0.0,
            sound_latency_s=0.0,
            head_time_constant_s=0.0,
            frame_latency_s=0.0,
            joint_state_pauses=False,
            fov_scale=1.0,
            distortion_k1=0.0,
            frame_stamp_error_s=0.0,
            head_fault="none",
            head_fault_start_s=0.0,
            head_fault_duration_s=0.0,
        )

    @classmethod
    def keys(cls) -> tuple[str, ...]:
        """The setting names, as the scenario file's ``realism:`` mapping has them."""
        return tuple(f.name for f in fields(cls))

    @property
    def active(self) -> bool:
        """True if any effect is on."""
        return self != Realism.ideal()

    @property
    def head_fault_window(self) -> tuple[float, float] | None:
        """``(start, end)`` s of the head's fault window, or None when there is none."""
        if self.head_fault == "none" or self.head_fault_duration_s <= 0.0:
            return None
        return self.head_fault_start_s, self.head_fault_start_s + self.head_fault_duration_s

    def as_dict(self) -> dict[str, float | bool | str]:
        """The settings, JSON-ready (the ground truth's ``realism.settings``)."""
        return dict(asdict(self))

    def describe(self) -> str:
        """One line for a log: ``ideal``, ``robot defaults`` or the settings that differ."""
        if not self.active:
            return "ideal (all effects off)"
        if self == Realism():
            return "robot defaults"
        default = Realism()
        changed = [
            f"{f.name}={_word(value)}"
            for f in fields(self)
            if (value := getattr(self, f.name)) != getattr(default, f.name)
        ]
        return "custom: " + ", ".join(changed)

    def face_delay(self, rng: np.random.Generator) -> float:
        """One face message's delay (s): latency plus normal jitter, never negative.

        Draws one normal value from ``rng`` when jitter is on (none otherwise).
        """
        if self.face_jitter_s <= 0.0:
            return self.face_latency_s
        return max(0.0, self.face_latency_s + float(rng.normal(0.0, self.face_jitter_s)))


def _word(value: object) -> str:
    """A setting as the scenario file writes it (``true``, ``0.15``, ``abort``)."""
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def realism_from_value(value: object) -> Realism:
    """Parse a scenario's ``realism:`` entry (see the module docstring of
    :mod:`attention_bt.sim.world`): absent (None) or ``robot`` gives the defaults,
    ``ideal`` all off, a mapping sets the named fields over the defaults.

    Raises :class:`RealismError` naming the field (``realism`` or ``realism.<key>``).
    """
    if value is None:
        return Realism()
    if isinstance(value, str):
        word = value.strip().lower()
        if word == IDEAL:
            return Realism.ideal()
        if word == ROBOT:
            return Realism()
        raise RealismError(
            "realism", f"expected '{IDEAL}', '{ROBOT}' or a mapping of settings, got {value!r}"
        )
    if not isinstance(value, Mapping):
        raise RealismError(
            "realism", f"expected '{IDEAL}', '{ROBOT}' or a mapping, got {type(value).__name__}"
        )
    known = Realism.keys()
    for key in value:
        if key not in known:
            raise RealismError(f"realism.{key}", f"unknown field (known: {', '.join(known)})")
    return Realism(**{str(k): v for k, v in value.items()})


def with_overrides(realism: Realism, overrides: Iterable[str]) -> Realism:
    """``realism`` with ``key=value`` settings applied in order (``attention-sim
    --realism``); a value is read as YAML reads it (``true``, ``0.2``, ``abort``).

    Raises :class:`RealismError` naming the field for a malformed item, an unknown key
    or a bad value.
    """
    import yaml  # the scenario loader's reader, so a value means what it means in a file

    changes: dict[str, Any] = {}  # checked by Realism itself
    known = Realism.keys()
    for item in overrides:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise RealismError("realism", f"expected key=value, got {item!r}")
        if key not in known:
            raise RealismError(f"realism.{key}", f"unknown field (known: {', '.join(known)})")
        try:
            changes[key] = yaml.safe_load(text)
        except yaml.YAMLError as err:
            raise RealismError(f"realism.{key}", f"unreadable value {text!r}: {err}") from err
    return replace(realism, **changes) if changes else realism


def generator(seed: int, stream: str) -> np.random.Generator:
    """An independent, reproducible random stream named ``stream`` for ``seed``.

    One stream per effect, so switching one effect off leaves the others' draws as
    they were.
    """
    return np.random.default_rng([int(seed), zlib.crc32(stream.encode("utf-8"))])


# ----------------------------------------------------------------------------------
# Messages on their way
# ----------------------------------------------------------------------------------


class DelayLine(Generic[T]):
    """Messages captured and on their way: first in, first out, each with a due time.

    :meth:`push` never lets a message overtake an earlier one: a due time before the
    previous message's is moved up to it (a sensor's messages stay in order).
    :meth:`pop_due` hands back, in order, every message due at ``now``.
    """

    def __init__(self) -> None:
        self._queue: deque[tuple[float, T]] = deque()
        self._last_due = -math.inf

    def __len__(self) -> int:
        return len(self._queue)

    @property
    def next_due(self) -> float | None:
        """When the oldest message is due, or None when nothing is on its way."""
        return self._queue[0][0] if self._queue else None

    def push(self, message: T, due: float) -> float:
        """Queue ``message`` for time ``due``; returns the due time actually used."""
        if math.isnan(due):
            raise ValueError("DelayLine.push: due time is NaN")
        due = max(due, self._last_due)
        self._last_due = due
        self._queue.append((due, message))
        return due

    def pop_due(self, now: float) -> list[T]:
        """Every message with a due time <= ``now``, oldest first, removed from the line."""
        out: list[T] = []
        while self._queue and self._queue[0][0] <= now:
            out.append(self._queue.popleft()[1])
        return out

    def clear(self) -> None:
        self._queue.clear()


# ----------------------------------------------------------------------------------
# The face detector
# ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Detection:
    """One face in a face message: what ``face_detection_msg_file`` carries for it.

    ``depth`` (m) is the centroid's ``z``; ``person_id`` is the scenario person it
    shows, None for a false positive.
    """

    label: str
    x_px: float
    y_px: float
    width_px: float
    height_px: float
    depth: float
    mutual_gaze: bool
    person_id: str | None


@dataclass(frozen=True)
class FaceMessage:
    """The detector's output for one capture instant ``capture_t`` (s).

    ``missed``: the message is dropped (never published; ``detections`` is then
    empty). ``false_positive``: the last detection is spurious.
    """

    capture_t: float
    detections: tuple[Detection, ...]
    missed: bool = False
    false_positive: bool = False


@dataclass
class DetectorCounts:
    """What the detector did since start (the ground truth's ``realism`` counters)."""

    messages: int = 0
    missed: int = 0
    false_positives: int = 0
    label_changes: int = 0

    def as_dict(self) -> dict[str, int]:
        return dict(asdict(self))


@dataclass
class _Track:
    label: str
    next_change: float


@dataclass
class FaceDetector:
    """The face detector and tracker as the robot runs them, seeded.

    :meth:`detect` turns the views of one capture instant into one :class:`FaceMessage`.
    A person is labelled with their scenario id when first seen; with
    ``label_change_s`` > 0 the label changes to a new one at exponentially distributed
    intervals of that mean (checked whenever the person is in view, so a long absence
    makes a change likely on return). Every call draws the same number of values from
    ``rng`` for misses and false positives, whatever the outcome, so one outcome does
    not shift the next ones; label changes draw from their own generator, made from
    ``rng`` at construction.

    ``reserved`` are labels new ones must not take (give the scenario's person ids).
    Not thread-safe: one caller (the simulator's loop).
    """

    realism: Realism
    camera: CameraSpec
    rng: np.random.Generator
    reserved: Iterable[str] = ()
    counts: DetectorCounts = field(default_factory=DetectorCounts)

    def __post_init__(self) -> None:
        self._used: set[str] = {str(r) for r in self.reserved}
        self._next_label = FIRST_NEW_LABEL
        self._tracks: dict[str, _Track] = {}
        self._label_rng = np.random.default_rng(self.rng.integers(0, 2**63))

    @property
    def labels(self) -> dict[str, str]:
        """Person id -> the label the tracker gives them now (people seen so far)."""
        return {pid: track.label for pid, track in self._tracks.items()}

    def _new_label(self) -> str:
        while str(self._next_label) in self._used:
            self._next_label += 1
        label = str(self._next_label)
        self._used.add(label)
        self._next_label += 1
        return label

    def _interval(self) -> float:
        mean = self.realism.label_change_s
        return float(self._label_rng.exponential(mean)) if mean > 0.0 else math.inf

    def _label(self, person_id: str, t: float) -> str:
        track = self._tracks.get(person_id)
        if track is None:
            self._used.add(person_id)
            track = _Track(person_id, t + self._interval())
            self._tracks[person_id] = track
        elif t >= track.next_change:
            track.label = self._new_label()
            track.next_change = t + self._interval()
            self.counts.label_changes += 1
        return track.label

    def detect(self, views: Sequence[PersonView], t: float) -> FaceMessage:
        """The face message of the capture at time ``t`` (s) from the people ``views``.

        Only visible views are detected, nearest first (as
        :func:`attention_bt.sim.world.visible_faces`). ``t`` must not decrease between
        calls.
        """
        r = self.realism
        self.counts.messages += 1
        # Fixed draws per call: miss, false positive, its x, y and depth.
        u_miss, u_fp, u_x, u_y, u_depth = (float(u) for u in self.rng.random(5))
        seen = sorted((v for v in views if v.visible), key=lambda v: v.distance)
        detections = [
            Detection(
                label=self._label(v.person.id, t),
                x_px=v.x_px,
                y_px=v.y_px,
                width_px=v.width_px,
                height_px=v.height_px,
                depth=v.distance,
                mutual_gaze=v.mutual_gaze,
                person_id=v.person.id,
            )
            for v in seen
        ]
        if u_miss < r.face_miss_rate:
            self.counts.missed += 1
            return FaceMessage(t, (), missed=True)
        spurious = u_fp < r.false_positive_rate
        if spurious:
            detections.append(self._false_positive(u_x, u_y, u_depth))
            self.counts.false_positives += 1
        return FaceMessage(t, tuple(detections), false_positive=spurious)

    def _false_positive(self, u_x: float, u_y: float, u_depth: float) -> Detection:
        cam = self.camera
        low, high = FALSE_POSITIVE_DEPTH_M
        depth = low + u_depth * (high - low)
        half = math.atan2(_FACE_SIZE_M / 2.0, depth)
        return Detection(
            label=self._new_label(),
            x_px=u_x * (cam.width - 1),
            y_px=u_y * (cam.height - 1),
            width_px=2.0 * half / cam.hfov * cam.width,
            height_px=2.0 * half / cam.vfov * cam.height,
            depth=depth,
            mutual_gaze=False,
            person_id=None,
        )


# ----------------------------------------------------------------------------------
# Pauses of /joint_states
# ----------------------------------------------------------------------------------


class JointStatePauses:
    """When ``/joint_states`` pauses: :data:`JOINT_STATE_PAUSE_S` long, starting at
    intervals uniform in 0.5–1.5 × :data:`JOINT_STATE_PAUSE_EVERY_S` (the first one
    after one such interval), drawn from ``rng``. Ask with non-decreasing times."""

    def __init__(
        self,
        rng: np.random.Generator,
        *,
        pause_s: float = JOINT_STATE_PAUSE_S,
        every_s: float = JOINT_STATE_PAUSE_EVERY_S,
    ) -> None:
        if not (pause_s > 0.0 and every_s > 2.0 * pause_s):
            raise ValueError(f"JointStatePauses: need 0 < 2 * pause_s ({pause_s}) < every_s")
        self.rng = rng
        self.pause_s = pause_s
        self.every_s = every_s
        self.started = 0
        """Pauses begun so far (among the times asked about)."""
        self._start = self._gap()
        self._counted = -math.inf

    def _gap(self) -> float:
        return float(self.rng.uniform(0.5, 1.5)) * self.every_s

    def paused(self, t: float) -> bool:
        """True if ``t`` (s since start) falls in a pause."""
        while t >= self._start + self.pause_s:
            self._start += self._gap()
        inside = self._start <= t
        if inside and self._counted != self._start:
            self.started += 1
            self._counted = self._start
        return inside
