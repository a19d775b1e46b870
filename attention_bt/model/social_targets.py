"""Where social mode's candidates are (D5.3 section 4.5), as plain functions (no
py_trees): the faces of the newest face message and the voice, each in the base frame
of now, computed with the head and base pose of its own capture.

:class:`Moment` is what one decision is made with (configuration, clock, tick, the base
heading now); :class:`Look` is a decision: where the head goes and why; :class:`Wait`
leaves the goal as it was.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import (
    CameraSpec,
    Direction,
    HeadAngles,
    Heading,
    WorldAngles,
    from_world,
    rebase,
    to_world,
    wrap_angle,
)
from attention_bt.model.kinematics import aim_at_seen
from attention_bt.model.percepts import FaceFrame, VoiceReading, face_distance
from attention_bt.model.saliency import social_candidates
from attention_bt.model.social_state import Target
from attention_bt.model.voices import VoiceTrack

CASES = ("faces and voice", "faces only", "voice only")
"""The social cases with something to attend (D5.3 section 4.5); the fourth is nothing."""


@dataclass(frozen=True)
class Moment:
    """What one social decision is made with: the configuration (tuned live), the
    injected clock's time, the tree's tick, the base's world heading now, and whether
    the head is moving."""

    config: AttentionConfig
    now: float
    tick: int
    heading: Heading
    head_busy: bool = False  # a head move is under way (the last tick's LookAt says)

    def world(self, angles: HeadAngles) -> WorldAngles:
        """A base-frame direction of now in the room's frame."""
        return to_world(angles, self.heading)

    def base(self, world: WorldAngles) -> HeadAngles:
        """A room direction in the base frame of now."""
        return from_world(world, self.heading)


@dataclass(frozen=True)
class Look:
    """A decision: where the head goes (base frame of now; None: it stays where it is),
    the goal's reason, what the live tree's feedback adds to it, and how fast the aim
    moves when it follows someone walking."""

    aim: HeadAngles | None
    why: str
    note: str = ""
    rate: HeadAngles | None = None  # rad/s: the aim moves so (a walker pursued), or None

    @property
    def feedback(self) -> str:
        return f"{self.why} ({self.note})" if self.note else self.why


@dataclass(frozen=True)
class Wait:
    """No decision yet: the goal stays what it was (a face seen in one message only
    waits for the next to confirm it), and why."""

    why: str


def same_place(a: Direction, b: Direction, within: float) -> bool:
    """Two directions of one frame within ``within`` (rad) of each other, in yaw and in
    pitch."""
    return abs(wrap_angle(a.yaw - b.yaw)) <= within and abs(a.pitch - b.pitch) <= within


def speaker(faces: list[Target], voice: Target, match: float) -> Target | None:
    """The face nearest the voice in yaw, if one is within ``match`` (``voiceFaceMatch``):
    the person speaking."""
    close = [f for f in faces if abs(wrap_angle(f.angles.yaw - voice.angles.yaw)) <= match]
    if not close:
        return None
    return min(close, key=lambda f: abs(wrap_angle(f.angles.yaw - voice.angles.yaw)))


def smoothed_voice(heard: HeadAngles, stamp: float, voices: VoiceTrack, m: Moment) -> HeadAngles:
    """A voice just heard from ``heard`` (base frame of now), aimed at the mean of its
    readings over the last ``voicePersistTime`` within ``voiceFaceMatch`` of it (a voice
    farther away is someone else's): each new reading moves the head by what it changes
    in that mean (the localiser's ±10° over the square root of the readings), not by the
    ±10° itself, which turned the head back and forth, and put a speaker's voice beyond
    ``voiceFaceMatch`` of their own face. Adds the reading to ``voices``."""
    world = m.world(heard)
    c = m.config
    voices.add(stamp, world.yaw)
    yaw = voices.around(world.yaw, stamp - c.voice_persist_s, c.voice_face_match)
    return m.base(WorldAngles(yaw, world.pitch))


def find_targets(
    case: str,
    frame: FaceFrame | None,
    voice: VoiceReading | None,
    joints: HeadAngles | None,
    camera: CameraSpec,
    voices: VoiceTrack,
    m: Moment,
) -> tuple[list[Target], Target | None]:
    """Face targets (and in case 1 an in-view voice among them); the voice target.

    Every direction comes from the head (and base) pose of its own capture: the faces
    from their image's, the voice from the moment it was heard, and is given in the
    base frame of now (the base may have turned since).
    """
    c = m.config
    pitch = (joints or HeadAngles(c.neutral_yaw, c.neutral_pitch)).pitch
    heard: HeadAngles | None = None  # the voice's direction, base frame of now
    if voice is not None and voice.head is not None:
        then = HeadAngles(wrap_angle(voice.head.yaw + voice.yaw), pitch)
        heard = smoothed_voice(rebase(then, voice.heading, m.heading), voice.stamp, voices, m)
    faces: list[Target] = []
    if case != "voice only" and frame is not None and frame.head is not None:
        voice_in_map = None  # the voice as the image saw it: relative to its head
        if case == "faces and voice" and heard is not None:
            at_image = rebase(heard, m.heading, frame.heading)
            voice_in_map = wrap_angle(at_image.yaw - frame.head.yaw)
        seen = {f.index: f for f in frame.faces}
        for cand in social_candidates(
            frame.faces,
            voice_in_map,
            camera,
            c.unknown_depth_m,
            c.x_offset_to_head_yaw,
            c.y_offset_to_head_pitch,
        ):
            if cand.kind == "voice":
                if heard is not None and voice is not None:
                    faces.append(Target("voice", 0, "", heard, cand.why, cand.weight, voice.stamp))
                continue
            face = seen[cand.index]
            distance, _ = face_distance(face, c.unknown_depth_m)
            then = aim_at_seen(frame.head, cand.yaw, cand.pitch, distance)
            faces.append(
                Target(
                    "face",
                    cand.index,
                    face.label,
                    rebase(then, frame.heading, m.heading),
                    cand.why,
                    cand.weight,
                    frame.stamp,
                    distance,
                    frame.head_speed or 0.0,
                    frame.dated,
                    frame.latency,
                )
            )
    voice_target = None
    if voice is not None and heard is not None and case != "faces only":
        why = f"voice at {math.degrees(voice.yaw):+.0f} deg"
        voice_target = Target("voice", 0, "", heard, why, 1.0, voice.stamp)
    return faces, voice_target


class TargetsMemo:
    """:func:`find_targets` once per new input, not once per tick.

    Faces arrive at the detector's rate (10 Hz), voices slower, and the tree ticks at
    20 Hz: in every other tick the inputs are those of the tick before, and so are the
    targets. The memo is exact: the same case, face message and voice reading (the same
    objects: the sensor cache makes one per message), voice track, head pitch where a
    voice needs it, base heading and values of the keys it reads give the same targets
    (a voice reading already added to the track adds nothing). Anything else computes
    them anew. One slot: each social case's behaviour keeps its own memo.
    """

    def __init__(self) -> None:
        self._key: tuple[object, ...] = ()
        self._targets: tuple[list[Target], Target | None] = ([], None)
        self.hits = 0  # ticks answered from the memo (the live tree and tests read it)

    def targets(
        self,
        case: str,
        frame: FaceFrame | None,
        voice: VoiceReading | None,
        joints: HeadAngles | None,
        camera: CameraSpec,
        voices: VoiceTrack,
        m: Moment,
    ) -> tuple[list[Target], Target | None]:
        c = m.config
        pitch = None if voice is None or joints is None else joints.pitch
        same = (frame, voice, voices)  # compared by identity
        values = (
            case,
            camera,
            pitch,
            m.heading,
            c.unknown_depth_m,
            c.x_offset_to_head_yaw,
            c.y_offset_to_head_pitch,
            c.voice_persist_s,
            c.voice_face_match,
            c.neutral_pitch,
        )
        key = self._key
        if key and all(a is b for a, b in zip(key[:3], same, strict=True)) and key[3:] == values:
            self.hits += 1
            faces, voice_target = self._targets
            return list(faces), voice_target
        faces, voice_target = find_targets(case, frame, voice, joints, camera, voices, m)
        self._key = (*same, *values)
        self._targets = (list(faces), voice_target)
        return faces, voice_target
