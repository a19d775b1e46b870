"""Social attention (D5.3 sections 3.6 and 4.5): choose whom to look at.

Four cases, one behaviour each (the social subtree is a selector over them): faces
and voice, faces only, voice only, nothing. When nobody is there to attend (no face,
no voice, nobody engaged), what moves in the camera image draws the gaze before the
head stays still (:class:`ChooseMotionTarget`, while ``motionStimulus``): a person
alone looks at what moves. Two strategies (``socialAttentionMode``):

- ``saliency``: faces weighted by distance (closer is more salient; unknown depth is
  assumed ``unknownFaceDepth``), a voice inside the camera's horizontal view at the
  maximum weight, habituation of recent winners, winner-take-all.
- ``random``: a random face; in case 1 the voice on every ``randomVoiceEvery``-th tick.

Like a person, the robot stays with whom it looks at for ``socialFixationTime``
seconds before choosing again, unless a voice calls from somewhere else. A voice that
comes from the direction of a visible face makes the robot look at that face: the
speaker. Targets are absolute (base-frame) head angles, computed with the joint
angles at the time the image was taken.

The leaves here are thin: they read the blackboard, and the decisions are the model's
plain functions (:mod:`attention_bt.model.social_choice` and the modules it calls:
fixation, engagement, voice calling; :mod:`attention_bt.model.motion_gaze`), on the
mode's state (:class:`~attention_bt.model.social_state.SocialState`).
"""

from __future__ import annotations

import random

from py_trees.common import Status

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.behaviours.begin import BeginMode
from attention_bt.blackboard import DEFAULT_NAMESPACE, AttentionStatus, GazeGoal
from attention_bt.model.config import AttentionConfig
from attention_bt.model.fixation import coasting, face_lost_for_a_moment
from attention_bt.model.memory import AttentionMemory
from attention_bt.model.motion_gaze import motion_look
from attention_bt.model.percepts import engaged_face
from attention_bt.model.social_choice import choose
from attention_bt.model.social_state import SocialState
from attention_bt.model.social_targets import CASES, Look, Moment, TargetsMemo, Wait


class BeginSocial(BeginMode):
    """Starts social mode from a clean state: no fixation, nothing habituated, no goal
    (and nothing another mode wrote: :class:`BeginMode`).

    ``rng`` (for the random strategy) is shared across restarts. Always SUCCESS.
    """

    def __init__(
        self,
        config: AttentionConfig,
        rng: random.Random | None = None,
        name: str = "Begin social",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self.config = config
        self.rng = rng or random.Random(0)

    def begin(self) -> str:
        self.set("social_state", SocialState(self.config, self.rng))
        return "social: no fixation, nothing habituated"


def _social_state(behaviour: AttentionBehaviour) -> SocialState | None:
    state = behaviour.get("social_state")
    return state if isinstance(state, SocialState) else None


def _moment(behaviour: AttentionBehaviour, config: AttentionConfig, busy: bool = False) -> Moment:
    return Moment(config, behaviour.now(), int(behaviour.get("tick", 0)), behaviour.heading(), busy)


class ChooseSocialTarget(AttentionBehaviour):
    """Chooses the person (or voice) to look at for one of the social cases.

    ``case`` is one of :data:`~attention_bt.model.social_targets.CASES`. SUCCESS with
    the choice and its reason in the feedback ("3 faces; face 2 at 1.4 m wins");
    FAILURE only if the inputs it needs are gone.
    """

    READS = ("faces", "voice", "joints", "pose", "tick", "social_state", "head_busy")
    WRITES = ("goal", "social_state")

    def __init__(
        self,
        config: AttentionConfig,
        case: str,
        name: str | None = None,
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        if case not in CASES:
            raise ValueError(f"ChooseSocialTarget: case '{case}' is not one of {CASES}")
        super().__init__(name or f"Choose: {case}", namespace)
        self.config = config
        self.camera = config.camera_spec()
        self.case = case
        self.memo = TargetsMemo()  # the targets of one face message are computed once

    def update(self) -> Status:
        state = _social_state(self)
        if state is None:
            return self.says(Status.FAILURE, "social mode has not begun: no social_state")
        state.memory.retune(AttentionMemory.for_social(self.config))  # tuned live
        m = _moment(self, self.config, bool(self.get("head_busy", False)))
        targets, voice = self.memo.targets(
            self.case,
            self.get("faces"),
            self.get("voice"),
            self.get("joints"),
            self.camera,
            state.voices,
            m,
        )
        if self.case != "voice only" and not any(t.kind == "face" for t in targets):
            return self.says(
                Status.FAILURE,
                "no usable face (outside the image, not finite, or the head pose of its "
                "image unknown)",
            )
        if self.case != "faces only" and voice is None:
            return self.says(Status.FAILURE, "no usable voice (gone, or its head pose unknown)")
        look = choose(state, self.case, targets, voice, m)
        if isinstance(look, Wait):
            return self.says(Status.SUCCESS, look.why)
        return self._look(look)

    def _look(self, look: Look) -> Status:
        self.set("goal", None if look.aim is None else GazeGoal(look.aim, look.why, look.rate))
        return self.says(Status.SUCCESS, look.feedback)


class ChooseMotionTarget(AttentionBehaviour):
    """Nobody to attend (no face, no voice: the cases before it failed): look at what
    moves in the camera image, as a person alone turns to what moves.

    Each new camera frame is compared with the one about 0.1 s before it
    (:class:`~attention_bt.model.motion_watch.MotionWatch`, as scanning does:
    compensated for the head's and the base's own turn, ``motionThreshold``); the
    strongest moving thing is the goal (its direction at capture, brought into the base
    frame of now), renewed with each frame that shows it moving, and kept for
    :data:`MOTION_GAZE_S` after the last. SUCCESS while it is; FAILURE otherwise, and the
    next case holds the head still: nothing moves, no fresh frame, ``motionStimulus``
    off (no frame is kept then), or a person social mode is engaged with (semi or full
    engagement) is out of sight but not yet lost (``engagementLostTime``: others,
    motion too, are ignored until then).

    It runs only in the ticks in which no face or voice case did: after a tick in which
    one did, the look at motion is over (a face or a voice wins over motion).
    """

    READS = ("image", "pose", "tick", "social_state")
    WRITES = ("goal", "social_state")

    def __init__(
        self,
        config: AttentionConfig,
        name: str = "Choose: motion",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self.config = config
        self.camera = config.camera_spec()

    def update(self) -> Status:
        state = _social_state(self)
        if state is None:
            return self.says(Status.FAILURE, "social mode has not begun: no social_state")
        look, why_not = motion_look(
            state, self.get("image"), self.camera, _moment(self, self.config)
        )
        if look is None:
            return self.says(Status.FAILURE, why_not)
        self.set("goal", GazeGoal(look.aim, look.why) if look.aim is not None else None)
        return self.says(Status.SUCCESS, look.feedback)


class NothingToAttend(AttentionBehaviour):
    """Case 4: no face, no voice, and nothing moving that draws the gaze (or motion
    switched off). The head stays where it is (the goal is None); but a walker being
    pursued who is missing for a moment is pursued on where their walk puts them
    (:func:`~attention_bt.model.fixation.coasting`)."""

    READS = ("social_state", "pose", "tick")
    WRITES = ("goal", "social_state")

    def __init__(
        self,
        config: AttentionConfig | None = None,
        name: str = "Nothing: stay still",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self.config = config if config is not None else AttentionConfig()

    def update(self) -> Status:
        state = _social_state(self)
        self.set("goal", None)
        look = None if state is None else coasting(state, _moment(self, self.config))
        if look is not None:
            aim = look.aim
            self.set("goal", None if aim is None else GazeGoal(aim, look.why, look.rate))
            return self.says(Status.SUCCESS, look.feedback)
        if state is not None and face_lost_for_a_moment(state, self.now()):
            assert state.fixation is not None
            who = state.fixation.target.label or "the face fixated"
            return self.says(
                Status.SUCCESS,
                f"no faces and no voice: the head stays still, still fixating {who} "
                "(not in the face messages for a moment)",
            )
        if state is not None:
            state.fixation = None
        return self.says(Status.SUCCESS, "no faces and no voice: the head stays still")


class ReportEngagement(AttentionBehaviour):
    """Status social/2 while a person's face is within the engaged distance, else 1.

    behaviorController's ``IsVisitorPresent`` waits for ``social/2``. Always SUCCESS.
    """

    READS = ("faces",)
    WRITES = ("status",)

    def __init__(
        self,
        config: AttentionConfig,
        name: str = "Report engagement",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self.config = config

    def update(self) -> Status:
        within = self.config.social_engaged_distance_m
        found = engaged_face(self.get("faces"), within, self.config.unknown_depth_m, False)
        if found is None:
            self.set("status", AttentionStatus("social", 1))
            return self.says(Status.SUCCESS, f"social/1: nobody within {within:.1f} m")
        face, distance = found
        self.set("status", AttentionStatus("social", 2))
        return self.says(
            Status.SUCCESS, f"social/2: engaged with face {face.index} at {distance:.1f} m"
        )
