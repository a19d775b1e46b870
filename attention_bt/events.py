"""Events a behaviour controller can wait on instead of polling the status.

One concept: what changed in this tick, as discrete events. :class:`EventWatch` is
called once per tick, after the tree ticked; it reads the blackboard and returns the
events that happened in that tick (the node publishes them on
``/overtAttention/events`` as ``attention_msgs/AttentionEvent``). No ROS; it reads
the blackboard only, never writes it.

The kinds (whom; direction):

- ``person_tracked``: a face label appears in the fresh faces (that label; where the
  face was seen, from its pixel and the head pose of its image).
- ``person_lost``: a tracked label has not been seen for ``lost_after_s`` (1 s) since
  the capture of the last image that showed it (that label; where it was last seen).
- ``engaged``: social mode's engaged person (``social_state.engaged``) changes to
  someone; with ``engagementMode`` unengaged (D5.3's default), the status goes to
  social/2, with the nearest face within ``socialEngagedDistance`` (them; where they are).
- ``disengaged``: that engagement ends: another person, nobody, social/2 left, or
  another mode (them; NaN).
- ``gaze_shift_started``: ``head_busy`` rises, a head move (or realignment) begins;
  also when a mode switch cancels a move and starts another in the same tick (""; the
  goal's direction; disabled: the neutral pose it centres to; NaN when the move has no
  goal on the blackboard, as seeking's sweep).
- ``gaze_shift_done``: ``head_busy`` falls, the move ended: arrived, failed or
  cancelled (""; where the head is then, its joint angles: the goal's direction,
  within ``arrivalTolerance``, when it arrived).
- ``seek_found``: the status becomes seeking/2 (the face with mutual gaze; where it
  is, else where the head stopped).
- ``seek_failed``: the status becomes seeking/3 (""; NaN).

Each occurrence gives one event: a retarget during a move is one shift, a person
seen in every frame is tracked once until lost. Direction: ``(yaw, pitch)`` radians,
base frame; NaN when not meaningful. Stamps are clock seconds (``now``; for
``person_tracked`` the capture time of the image).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, TypeVar

import py_trees

from attention_bt.blackboard import (
    DEFAULT_NAMESPACE,
    FAILURE,
    SUCCESS,
    AttentionStatus,
    GazeGoal,
    key,
)
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import (
    HeadAngles,
    Pose2D,
    from_world,
    head_to_base,
    pixel_to_head,
)
from attention_bt.model.percepts import Face, FaceFrame, engaged_face
from attention_bt.model.seek_state import SeekState
from attention_bt.model.social_state import SocialState

PERSON_TRACKED = "person_tracked"
PERSON_LOST = "person_lost"
ENGAGED = "engaged"
DISENGAGED = "disengaged"
GAZE_SHIFT_STARTED = "gaze_shift_started"
GAZE_SHIFT_DONE = "gaze_shift_done"
SEEK_FOUND = "seek_found"
SEEK_FAILED = "seek_failed"

KINDS = (
    PERSON_TRACKED,
    PERSON_LOST,
    ENGAGED,
    DISENGAGED,
    GAZE_SHIFT_STARTED,
    GAZE_SHIFT_DONE,
    SEEK_FOUND,
    SEEK_FAILED,
)
"""Every kind, as ``attention_msgs/AttentionEvent``'s constants spell them."""

NOWHERE = HeadAngles(math.nan, math.nan)

LOST_AFTER_S = 1.0


@dataclass(frozen=True)
class AttentionEvent:
    """One event: its kind, when (clock s), whom (a face label, "" if none) and where
    (base-frame head angles, rad; NaN when not meaningful)."""

    kind: str
    stamp: float
    person: str = ""
    direction: HeadAngles = NOWHERE

    def describe(self) -> str:
        """``person_tracked 1 at yaw -40 deg`` (a feedback message's words)."""
        who = f" {self.person}" if self.person else ""
        if not math.isfinite(self.direction.yaw):
            return f"{self.kind}{who}"
        return f"{self.kind}{who} at yaw {math.degrees(self.direction.yaw):+.0f} deg"


@dataclass(frozen=True)
class TickValues:
    """The blackboard values an :class:`EventWatch` reads after a tick."""

    now: float
    faces: FaceFrame | None = None
    status: AttentionStatus | None = None
    head_busy: bool = False
    social_state: SocialState | None = None  # who is engaged (semi or full engagement)
    seek_state: SeekState | None = None  # the search's outcome and where it ended
    goal: GazeGoal | None = None
    joints: HeadAngles | None = None
    pose: Pose2D | None = None
    running: object = None  # the ModeRequest the modes run (a new one: a mode switch)


@dataclass
class _Tracked:
    last_seen: float  # capture time of the last image that showed the label
    direction: HeadAngles


@dataclass(frozen=True)
class _Engagement:
    person: str
    token: object  # what identifies this engagement (social's Engaged, or the status)
    direction: HeadAngles = NOWHERE  # where the person was when it began


class EventWatch:
    """Turns what the blackboard shows after each tick into the tick's events.

    ``lost_after_s``: a tracked label unseen this long (since the capture of the last
    image that showed it) is ``person_lost``. A clock that jumps back (a simulator
    reset) gives no event: the people tracked count as seen at the new time.
    """

    def __init__(
        self,
        config: AttentionConfig,
        namespace: str = DEFAULT_NAMESPACE,
        lost_after_s: float = LOST_AFTER_S,
    ) -> None:
        self.config = config
        self.namespace = namespace
        self.lost_after_s = lost_after_s
        self.camera = config.camera_spec()
        self.tracked: dict[str, _Tracked] = {}
        self._last_now: float | None = None
        self._busy = False
        self._running: object = None  # the request the modes ran last tick
        self._shift = NOWHERE  # where the move under way goes
        self._status: tuple[str, int] | None = None
        self._engaged: _Engagement | None = None
        self._faces_read: FaceFrame | None = None  # the face message _people last read

    # -- reading the blackboard -------------------------------------------------------

    def _read(self, name: str) -> Any:
        try:
            return py_trees.blackboard.Blackboard.get(key(self.namespace, name))
        except KeyError:
            return None

    def values(self) -> TickValues | None:
        """The blackboard's values now; None before the tree first ticked."""
        now = self._read("now")
        if not isinstance(now, int | float):
            return None
        return TickValues(
            now=float(now),
            faces=self._read("faces"),
            status=self._read("status"),
            head_busy=bool(self._read("head_busy")),
            social_state=_of(SocialState, self._read("social_state")),
            seek_state=_of(SeekState, self._read("seek_state")),
            goal=self._read("goal"),
            joints=self._read("joints"),
            pose=self._read("pose"),
            running=self._read("running"),
        )

    def after_tick(self) -> list[AttentionEvent]:
        """The events of the tick that has just run (call once per tick)."""
        values = self.values()
        return [] if values is None else self.observe(values)

    # -- deciding ---------------------------------------------------------------------

    def observe(self, v: TickValues) -> list[AttentionEvent]:
        """The events that ``v``, this tick's values, show against the last tick's."""
        if self._last_now is not None and v.now < self._last_now - 1e-3:
            for person in self.tracked.values():  # a new timeline: seen "now"
                person.last_seen = v.now
        self._last_now = v.now
        events = self._people(v)
        events += self._engagement(v)
        events += self._gaze(v)
        events += self._seeking(v)
        return events

    def _face_direction(self, face: Face, frame: FaceFrame) -> HeadAngles:
        if frame.head is None or not frame.head.is_finite:
            return NOWHERE
        c = self.config
        try:
            dyaw, dpitch = pixel_to_head(
                face.x, face.y, self.camera, c.x_offset_to_head_yaw, c.y_offset_to_head_pitch
            )
            return head_to_base(dyaw, dpitch, frame.head)
        except ValueError:  # a non-finite pixel: no direction, still an event
            return NOWHERE

    def _people(self, v: TickValues) -> list[AttentionEvent]:
        events: list[AttentionEvent] = []
        frame = v.faces
        # a message read in the tick before (faces come at 10 Hz, ticks at 20) has
        # nothing new: each of its people is tracked, and seen when it says
        if frame is not None and frame is not self._faces_read:
            self._faces_read = frame
            for face in frame.faces:
                if not face.label:
                    continue  # no label, nobody to follow from frame to frame
                direction = self._face_direction(face, frame)
                known = self.tracked.get(face.label)
                if known is None:
                    self.tracked[face.label] = _Tracked(frame.stamp, direction)
                    events.append(
                        AttentionEvent(PERSON_TRACKED, frame.stamp, face.label, direction)
                    )
                elif frame.stamp >= known.last_seen:
                    known.last_seen, known.direction = frame.stamp, direction
        for label, known in list(self.tracked.items()):
            if v.now - known.last_seen >= self.lost_after_s:
                del self.tracked[label]
                events.append(AttentionEvent(PERSON_LOST, v.now, label, known.direction))
        return events

    def _engagement(self, v: TickValues) -> list[AttentionEvent]:
        now: _Engagement | None = None
        social = v.status is not None and v.status.state == "social"
        if self.config.engagement_mode == "unengaged":
            if social and v.status is not None and v.status.value == SUCCESS:
                # one engagement lasts as long as social/2 does, whoever is nearest
                now = self._engaged or self._nearest(v)
        else:
            engaged = v.social_state.engaged if social and v.social_state else None
            if engaged is not None:
                heading = v.pose.theta if v.pose is not None else None
                now = _Engagement(str(engaged.label), engaged, from_world(engaged.world, heading))
        before, self._engaged = self._engaged, now
        if (before is None and now is None) or (
            before is not None and now is not None and before.token is now.token
        ):
            return []
        events = []
        if before is not None:
            events.append(AttentionEvent(DISENGAGED, v.now, before.person))
        if now is not None:
            events.append(AttentionEvent(ENGAGED, v.now, now.person, now.direction))
        return events

    def _nearest(self, v: TickValues) -> _Engagement:
        """Social/2 has begun: with the nearest face within the engaged distance."""
        c = self.config
        frame = v.faces
        found = engaged_face(frame, c.social_engaged_distance_m, c.unknown_depth_m, False)
        if found is None or frame is None:
            return _Engagement("", object(), NOWHERE)
        face = found[0]
        return _Engagement(face.label, object(), self._face_direction(face, frame))

    def _gaze(self, v: TickValues) -> list[AttentionEvent]:
        was, self._busy = self._busy, v.head_busy
        request, self._running = self._running, v.running
        # a mode switch mid-move cancels the move and may start the next one in the
        # same tick: head_busy then stays up, but one shift ended and another began
        switched = was and v.head_busy and request is not v.running
        if was == v.head_busy and not switched:
            return []
        events = []
        if was:
            where = v.joints if v.joints is not None else self._shift
            events.append(AttentionEvent(GAZE_SHIFT_DONE, v.now, "", where))
        if v.head_busy:
            if v.status is not None and v.status.state == "disabled":
                self._shift = HeadAngles(self.config.neutral_yaw, self.config.neutral_pitch)
            else:
                self._shift = v.goal.angles if v.goal is not None else NOWHERE
            events.append(AttentionEvent(GAZE_SHIFT_STARTED, v.now, "", self._shift))
        return events

    def _seeking(self, v: TickValues) -> list[AttentionEvent]:
        pair = None if v.status is None else (v.status.state, v.status.value)
        before, self._status = self._status, pair
        if pair == before or pair not in (("seeking", SUCCESS), ("seeking", FAILURE)):
            return []
        if pair == ("seeking", FAILURE):
            return [AttentionEvent(SEEK_FAILED, v.now)]
        c = self.config
        found = engaged_face(v.faces, c.engagement_distance_m, c.unknown_depth_m, mutual_gaze=True)
        if found is not None and v.faces is not None:
            face = found[0]
            return [
                AttentionEvent(SEEK_FOUND, v.now, face.label, self._face_direction(face, v.faces))
            ]
        where = v.seek_state.where if v.seek_state is not None else None
        direction = where if where is not None else NOWHERE
        return [AttentionEvent(SEEK_FOUND, v.now, "", direction)]


T = TypeVar("T")


def _of(kind: type[T], value: object) -> T | None:
    """``value`` if it is a ``kind`` (a mode's state), else None (not begun, cleared)."""
    return value if isinstance(value, kind) else None
