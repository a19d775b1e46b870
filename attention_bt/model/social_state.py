"""What social mode keeps between ticks, as plain data (no py_trees): the targets it
weighs, the fixation it holds, the person it is engaged with, a glance, a look at what
moved, and :class:`SocialState`, which holds them with the memory, the voice track,
the pursuit track and the frames watched for motion. ``BeginSocial`` makes one fresh
each time social mode starts; the leaves in ``attention_bt.behaviours.social`` read
and update it; ``attention_bt.events`` reads who is engaged from it.

Angles in radians: ``angles`` (:class:`~attention_bt.model.geometry.HeadAngles`) in the
base frame of when they were chosen, ``world``
(:class:`~attention_bt.model.geometry.WorldAngles`) in the room's (odometry) frame; times
in seconds of the injected clock.
"""

from __future__ import annotations

import math
import random
from collections import deque
from dataclasses import dataclass

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, WorldAngles
from attention_bt.model.memory import AttentionMemory
from attention_bt.model.motion_watch import MotionWatch
from attention_bt.model.pursuit import Track
from attention_bt.model.voices import VoiceTrack

FACE_FRAMES_TO_CHOOSE = 2
"""A face is chosen only once this many consecutive face messages have shown it (or
it is the person already fixated). A detector's false positive, seen once, then no
more, cannot turn the robot away (one did for a whole run at a 2 % false-positive
rate); a real face waits one message, 0.1 s at 10 Hz."""


@dataclass(frozen=True)
class Target:
    """A candidate in absolute angles: what the head would look at, and why."""

    kind: str  # "face" or "voice"
    index: int
    label: str
    angles: HeadAngles
    why: str
    weight: float = 1.0
    stamp: float = 0.0  # when its percept was captured
    distance: float = math.inf  # metres to a face (unknown depth: the assumed one)
    head_speed: float = 0.0  # rad/s the head turned when its image was taken
    dated: bool = True  # its image's time from a measured latency, not the configured one
    latency: float = 0.0  # s: the latency its image was dated with


@dataclass
class Engaged:
    """The person the robot is engaged with (semi or full engagement): their label,
    where in the room they were last seen, and when."""

    label: str
    world: WorldAngles
    last_seen: float


@dataclass
class Glance:
    """Semi-engagement's look at something new, until ``until``, then back."""

    target: Target
    until: float


@dataclass
class Fixation:
    """Whom the robot stays with, until when, and where they are in the world (odometry
    frame: base turns made meanwhile, by any mode, do not move them)."""

    target: Target
    until: float
    world: WorldAngles
    calling: bool = False  # a voice from outside the view (policy orient) turned to


@dataclass(frozen=True)
class Shift:
    """The last new choice, the gaze shift it began: where to (room frame) and how
    salient the choice was (its weight before habituation; a speaker's face, its
    voice's)."""

    world: WorldAngles
    salience: float


@dataclass(frozen=True)
class MotionGaze:
    """A look at what moved (nobody to attend): where in the room (odometry frame),
    until when, and why."""

    world: WorldAngles
    until: float
    why: str


class Confirmations:
    """Whether each face of the newest face message was also in the messages before it
    (the confirmation against false positives), judged once per message: the ticks
    between two messages see the same faces (the same :class:`Target` objects, from
    :class:`~attention_bt.model.social_targets.TargetsMemo`) against the same earlier
    messages. A new message, or a tuned match radius, forgets the verdicts."""

    def __init__(self) -> None:
        self._of: tuple[float, float] | None = None  # (message stamp, match radius)
        self._verdicts: dict[int, tuple[Target, bool]] = {}

    def verdict(self, face: Target, stamp: float, radius: float) -> bool | None:
        """The verdict on ``face`` (this object) in this message, None if not judged."""
        if self._of != (stamp, radius):
            return None
        kept = self._verdicts.get(id(face))
        return kept[1] if kept is not None and kept[0] is face else None

    def judge(self, face: Target, stamp: float, radius: float, seen: bool) -> bool:
        if self._of != (stamp, radius):
            self._of = (stamp, radius)
            self._verdicts.clear()
        self._verdicts[id(face)] = (face, seen)
        return seen


class SocialState:
    """What social mode keeps between ticks (``social_state``): fixation, memory, rng;
    and, for when nobody is there, the frames watched for motion and the look at it.

    Made fresh by :class:`BeginSocial` each time the mode starts.
    """

    def __init__(self, config: AttentionConfig, rng: random.Random | None = None) -> None:
        self.memory = AttentionMemory.for_social(config)
        self.selections = 0  # the social memory's frame counter: one per choice
        self.fixation: Fixation | None = None
        self.shift: Shift | None = None  # the gaze shift of the last new choice
        self.track = Track()  # where the person stayed with has been seen: pursuit
        self.voices = VoiceTrack()  # what was heard lately, in the room's frame
        self.engaged: Engaged | None = None  # semi/full engagement: with whom
        self.glance: Glance | None = None  # semi: a look at something new, then back
        self.glanced_at: deque[float] = deque(maxlen=16)  # onsets of the voices glanced at
        self.rng = rng or random.Random(0)
        self.voice_seen: float | None = None  # the stamp of the last voice reading judged
        self.voices_away = 0  # consecutive readings away from the fixated person
        self.frames: deque[tuple[float, list[WorldAngles]]] = deque(
            maxlen=FACE_FRAMES_TO_CHOOSE
        )  # the last face messages (capture stamp, faces in the room's frame)
        self.confirmations = Confirmations()  # this message's faces, seen before or not
        self.watch = MotionWatch()  # nobody to attend: the frames compared for motion
        self.watched: int | None = None  # the sequence number of the last frame compared
        self.motion_gaze: MotionGaze | None = None  # looking where something moved
        self.motion_tick: int | None = None  # the tick ChooseMotionTarget last ran

    def summary(self, now: float) -> str:
        """One line for the live tree: the fixation and what memory holds."""
        n = len(self.memory)
        remembered = f"{n} recent choice{'' if n == 1 else 's'} habituated"
        fix = self.fixation
        if self.engaged is not None:
            remembered += f"; engaged with {self.engaged.label or 'a person'}"
        gaze = self.motion_gaze
        if fix is None and gaze is not None and now < gaze.until:
            return f"nobody to attend: looking where something moved; {remembered}"
        if fix is None or now >= fix.until:
            return f"no fixation; {remembered}"
        who = fix.target.label or f"{fix.target.kind} {fix.target.index}"
        return f"fixating {who} for {fix.until - now:.1f} s more; {remembered}"
