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
"""

from __future__ import annotations

import math
import random
from dataclasses import replace

from py_trees.common import Status

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.behaviours.begin import BeginMode
from attention_bt.blackboard import DEFAULT_NAMESPACE, AttentionStatus, GazeGoal
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import (
    HeadAngles,
    Pose2D,
    from_world,
    rebase,
    to_world,
    wrap_angle,
)
from attention_bt.model.kinematics import aim_at_seen
from attention_bt.model.memory import AttentionMemory
from attention_bt.model.motion_watch import apart, grey_frame
from attention_bt.model.movement import MotionBlob
from attention_bt.model.percepts import (
    CameraFrame,
    FaceFrame,
    VoiceReading,
    engaged_face,
    face_distance,
)
from attention_bt.model.pursuit import STILL_SPEED, Track
from attention_bt.model.saliency import Candidate, select_candidate, social_candidates
from attention_bt.model.social_state import (
    FACE_FRAMES_TO_CHOOSE,
    Engaged,
    Fixation,
    Glance,
    MotionGaze,
    SocialState,
    Target,
)

CASES = ("faces and voice", "faces only", "voice only")

VOICE_AIM_SCATTER = 1.0 / 3.0
"""A voice the robot is turned to is re-aimed only when its smoothed direction moves by
more than this fraction of ``voiceFaceMatch`` (5° at the default 15°). The mean of the
two or three readings of ``voicePersistTime`` scatters by about that (±10° over the
square root of three: 6°); re-aiming at each new mean turned the head back and forth
by a few degrees on its way to a speaker, whose face then gives the exact aim anyway."""

VOICE_READINGS_TO_LEAVE = 2
"""Consecutive voice readings between one and two ``voiceFaceMatch`` from the fixated
person that end the fixation early (one reading farther away does it alone). With
exact readings one would do; with the ±10° (1 sigma) of a real localiser, 13 % of the
fixated speaker's own readings fall beyond 15°, one every 1.5 s at 5 Hz, and each sent
the head to a neighbour and back. Two in a row: 1.8 %; one beyond 30° (3 sigma):
0.3 %. Someone else speaking 30° away is answered at once half the time, one reading
(0.2 s) later otherwise; 60° away, at once."""

DATING_ERROR_S = 0.06
"""How far off a face message's capture time can be: three times the 30 ms (1 sigma)
of a detector's delivery jitter (the simulator's; 0.3 % of messages are further off).
A face message is dated by its arrival less ``faceDetectionLatency``, so an image
taken while the head turned at ``w`` places the face up to ``w`` times this off:
100°/s, 9°. A re-aim of the fixation by less than that is within the error of the
image itself and is not made (re-aiming from such images turned the head back and
forth by as much after every shift; at twice the jitter, one image in 20 still did,
5° off at the end of a turn, and the head turned back); a larger one, as when
catching up with someone walking, is. The next image, taken with the head at rest,
places the face exactly."""

FACE_DROPOUT_S = 0.5
"""A fixation on a face outlives the face's absence from the face messages for this
long after the capture of the last image that showed it: a detector misses a face in
one message of ten, and none is seen in images taken mid-turn, so 0.15 s of latency
plus two or three messages at 10 Hz. Without it one such message ended the fixation
(the voice-only case, or another face, took over) and the head turned back halfway
through a shift."""

MOTION_GAZE_S = 1.0
"""Seconds social mode keeps looking where something moved after it was last seen
moving (nobody else to attend): frames give no motion while the head turns fast (a
saccade), so the look outlasts the turn; a thing that keeps moving renews it with each
frame, one that stops is looked at for this long, then the head stays where it is."""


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


def _face_lost_for_a_moment(state: SocialState, now: float) -> bool:
    """The fixation is on a face whose last image is no more than
    :data:`FACE_DROPOUT_S` old: its absence from the face messages is a moment's."""
    fixation = state.fixation
    return (
        fixation is not None
        and now < fixation.until
        and fixation.target.kind == "face"
        and now - fixation.target.stamp <= FACE_DROPOUT_S
    )


def _same_place(a: HeadAngles, b: HeadAngles, within: float) -> bool:
    return abs(wrap_angle(a.yaw - b.yaw)) <= within and abs(a.pitch - b.pitch) <= within


class ChooseSocialTarget(AttentionBehaviour):
    """Chooses the person (or voice) to look at for one of the social cases.

    ``case`` is one of :data:`CASES`. SUCCESS with the choice and its reason in the
    feedback ("3 faces; face 2 at 1.4 m wins"); FAILURE only if the inputs it needs
    are gone.
    """

    READS = ("faces", "voice", "joints", "pose", "tick", "social_state")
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
        self._state: SocialState | None = None

    @property
    def state(self) -> SocialState:
        assert self._state is not None, "update() sets the state before using it"
        return self._state

    # -- candidates -----------------------------------------------------------------

    def _targets(self) -> tuple[list[Target], Target | None]:
        """Face targets (and in case 1 an in-view voice among them); the voice target.

        Every direction comes from the head (and base) pose of its own capture: the
        faces from their image's, the voice from the moment it was heard, and is
        given in the base frame of now (the base may have turned since).
        """
        frame: FaceFrame | None = self.get("faces")
        voice: VoiceReading | None = self.get("voice")
        joints: HeadAngles | None = self.get("joints")
        pose: Pose2D | None = self.get("pose")
        now_heading = pose.theta if pose is not None else None
        pitch = (joints or HeadAngles(self.config.neutral_yaw, self.config.neutral_pitch)).pitch
        heard: HeadAngles | None = None  # the voice's direction, base frame of now
        if voice is not None and voice.head is not None:
            then = HeadAngles(wrap_angle(voice.head.yaw + voice.yaw), pitch)
            heard = self._smoothed(rebase(then, voice.heading, now_heading), voice.stamp)
        faces: list[Target] = []
        if self.case != "voice only" and frame is not None and frame.head is not None:
            voice_in_map = None  # the voice as the image saw it: relative to its head
            if self.case == "faces and voice" and heard is not None:
                at_image = rebase(heard, now_heading, frame.heading)
                voice_in_map = wrap_angle(at_image.yaw - frame.head.yaw)
            seen = {f.index: f for f in frame.faces}
            for cand in social_candidates(
                frame.faces,
                voice_in_map,
                self.camera,
                self.config.unknown_depth_m,
                self.config.x_offset_to_head_yaw,
                self.config.y_offset_to_head_pitch,
            ):
                if cand.kind == "voice":
                    if heard is not None and voice is not None:
                        target = Target("voice", 0, "", heard, cand.why, cand.weight, voice.stamp)
                        faces.append(target)
                    continue
                face = seen[cand.index]
                distance, _ = face_distance(face, self.config.unknown_depth_m)
                then = aim_at_seen(frame.head, cand.yaw, cand.pitch, distance)
                angles = rebase(then, frame.heading, now_heading)
                faces.append(
                    Target(
                        "face",
                        cand.index,
                        face.label,
                        angles,
                        cand.why,
                        cand.weight,
                        frame.stamp,
                        distance,
                        frame.head_speed or 0.0,
                    )
                )
        voice_target = None
        if voice is not None and heard is not None and self.case != "faces only":
            why = f"voice at {math.degrees(voice.yaw):+.0f} deg"
            voice_target = Target("voice", 0, "", heard, why, 1.0, voice.stamp)
        return faces, voice_target

    def _heading(self) -> float | None:
        pose: Pose2D | None = self.get("pose")
        return pose.theta if pose is not None else None

    # -- the decision ---------------------------------------------------------------

    def update(self) -> Status:
        self._state = _social_state(self)
        if self._state is None:
            return self.says(Status.FAILURE, "social mode has not begun: no social_state")
        self._state.memory.retune(AttentionMemory.for_social(self.config))  # tuned live
        now = self.now()
        tick = int(self.get("tick", 0))
        targets, voice = self._targets()
        faces = [t for t in targets if t.kind == "face"]
        if self.case != "voice only" and not faces:
            return self.says(
                Status.FAILURE,
                "no usable face (outside the image, not finite, or the head pose of its "
                "image unknown)",
            )
        if self.case != "faces only" and voice is None:
            return self.says(Status.FAILURE, "no usable voice (gone, or its head pose unknown)")
        if faces:
            targets, faces, unconfirmed = self._confirmed(targets, faces)
            if not faces:  # the goal stays what it was: nothing new is chosen yet
                plural = "s" if unconfirmed != 1 else ""
                return self.says(
                    Status.SUCCESS,
                    f"{unconfirmed} face{plural} seen in one message only: waiting for "
                    "the next one to confirm",
                )

        engaged = self._engaged_choice(faces, voice, now)
        if engaged is not None:
            return engaged

        if self.case == "voice only":
            assert voice is not None
            held = self._face_dropped(now)
            if held is not None:
                left = self.state.fixation.until - now if self.state.fixation else 0.0
                why = f"staying with {held.why}, not in this face message ({left:.1f} s more)"
                return self._commit(held, why, now, keep=True)
            why = f"no face in view; turning to the {voice.why}"
            return self._commit(voice, why, now, keep=self._same_voice(voice, now))

        fixation = self.state.fixation
        if fixation is not None and fixation.calling and self.config.voice_outside_view != "orient":
            # the policy was tuned to spec mid-turn: as D5.3, the voice from outside the
            # view is ignored while faces are seen, from this tick on
            self.state.fixation = fixation = None
        if fixation is not None and fixation.calling and now < fixation.until:
            # turning to a voice from outside the view: until its face comes into view
            speaker = self._speaker(faces, fixation.target)
            if speaker is not None:
                return self._commit(
                    speaker, f"{fixation.target.why}; face {speaker.index} speaks", now
                )
            left = fixation.until - now
            why = f"turning to {fixation.target.why} ({left:.1f} s more)"
            return self._commit(fixation.target, why, now, keep=True)
        calling = self._calling_voice(targets, voice, now)
        if calling is not None:
            speaker = self._speaker(faces, calling)
            if speaker is not None:
                return self._commit(speaker, f"{calling.why}; face {speaker.index} speaks", now)
            self._commit(calling, calling.why, now, keep=False)
            if self.state.fixation is not None:
                self.state.fixation.calling = True
            return self.says(Status.SUCCESS, calling.why)

        kept = self._still_fixated(targets, voice, now)
        if kept is not None:
            left = self.state.fixation.until - now if self.state.fixation else 0.0
            speaker = self._speaker(faces, kept) if kept.kind == "voice" else None
            if speaker is not None:  # the voice's face has come into view: look at it
                why = f"staying with {kept.why}: face {speaker.index} speaks ({left:.1f} s more)"
                return self._commit(speaker, why, now, keep=True)
            return self._commit(
                kept, f"staying with {kept.why} ({left:.1f} s more)", now, keep=True
            )

        if self.config.social_attention_mode == "random":
            chosen, why = self._random_choice(faces, voice, tick)
        else:
            chosen, why = self._salient_choice(targets, len(faces))
        if chosen.kind == "voice":
            speaker = self._speaker(faces, chosen)
            if speaker is not None:
                chosen, why = speaker, f"{why}; face {speaker.index} is speaking"
        return self._commit(chosen, why, now, keep=False)

    # -- engagement (semi, full) and voices from outside the view ----------------------

    def _engaged_choice(
        self, faces: list[Target], voice: Target | None, now: float
    ) -> Status | None:
        """Semi or full engagement with a person decides the goal while it lasts;
        None when it does not (unengaged, nobody engaged, or the person lost)."""
        st, c = self.state, self.config
        if c.engagement_mode == "unengaged":
            st.engaged = st.glance = None
            return None
        eng = st.engaged
        if eng is None:
            return None
        heading = self._heading()
        seen = self._engaged_face(eng, faces)
        if seen is not None:
            eng.world, eng.last_seen = to_world(seen.angles, heading), now
        elif now - eng.last_seen > c.engagement_lost_s:
            st.engaged = st.glance = None  # lost: attend as D5.3 says again
            return None
        who = eng.label or "the person"
        unseen = "" if seen is not None else f" (unseen for {now - eng.last_seen:.1f} s)"
        stay = seen or Target(
            "face", 0, eng.label, from_world(eng.world, heading), f"where {who} was", 1.0, now
        )
        if c.engagement_mode == "full":
            return self._commit(
                stay, f"fully engaged with {who}{unseen}: others ignored", now, True
            )
        glance = st.glance
        if glance is not None and now < glance.until:
            glance.target = self._glance_speaker(glance.target, faces, voice, eng)
            left = glance.until - now
            why = f"glancing at {glance.target.why} ({left:.1f} s more), then back to {who}"
            return self._commit(glance.target, why, now, keep=True, follow=False)
        if glance is not None:
            st.glance = None
            return self._commit(stay, f"back to {who} after a glance{unseen}", now, keep=True)
        new = self._new_voice(faces, voice, eng, now)
        if new is not None:
            st.glance = Glance(new, now + c.glance_s)
            why = f"a glance at {new.why} (semi-engaged with {who})"
            return self._commit(new, why, now, keep=True, follow=False)
        return self._commit(stay, f"semi-engaged with {who}{unseen}", now, keep=True)

    def _engaged_face(self, eng: Engaged, faces: list[Target]) -> Target | None:
        """The engaged person among the faces: by label, else the face nearest where
        they were last seen (within twice the habituation radius). A face tracker gives
        a person a new label when it loses them for a moment (a blink, a turn of the
        head): the face found there takes the engagement over, under its label."""
        heading = self._heading()
        if eng.label:
            same = next((f for f in faces if f.label == eng.label), None)
            if same is not None:
                return same
        near = self.config.habituation_radius * 2.0

        def off(face: Target) -> float:
            return apart(to_world(face.angles, heading), eng.world)

        close = [f for f in faces if off(f) <= near]
        if not close:
            return None
        face = min(close, key=off)
        eng.label = face.label or eng.label
        return face

    def _glance_speaker(
        self, target: Target, faces: list[Target], voice: Target | None, eng: Engaged
    ) -> Target:
        """A glance begun at a bare voice (its first reading matched no face: one noisy
        reading may lie 20 deg from the speaker) moves to the speaker's face once the
        voice's smoothed direction matches one, not the engaged person's."""
        if target.kind != "voice" or voice is None:
            return target
        speaker = self._speaker(faces, voice)
        if speaker is None:
            return target
        heading = self._heading()
        if _same_place(to_world(speaker.angles, heading), eng.world, self.config.voice_face_match):
            return target
        return speaker

    def _new_voice(
        self, faces: list[Target], voice: Target | None, eng: Engaged, now: float
    ) -> Target | None:
        """A voice that has just begun, away from the engaged person, not yet glanced at:
        its speaker's face if one is in view there, else the voice."""
        if voice is None:
            return None
        heard = to_world(voice.angles, self._heading())
        # the onset of the voice from where this reading came: another voice that
        # begins while the first still talks is new too
        onset = self.state.voices.onset(now, heard.yaw, self.config.voice_persist_spread)
        if onset is None or onset in self.state.glanced_at:
            return None
        if abs(wrap_angle(heard.yaw - eng.world.yaw)) <= self.config.voice_face_match:
            return None  # the engaged person speaking
        self.state.glanced_at.append(onset)
        return self._speaker(faces, voice) or voice

    def _calling_voice(
        self, targets: list[Target], voice: Target | None, now: float
    ) -> Target | None:
        """Policy ``voiceOutsideView orient``: a voice from outside the view that
        persists, away from where the robot looks, as a target at its smoothed
        direction; None under ``spec`` (D5.3 ignores it while faces are seen)."""
        c = self.config
        if c.voice_outside_view != "orient" or voice is None or self.case != "faces and voice":
            return None
        if any(t.kind == "voice" for t in targets):
            return None  # in view: the saliency map weighs it already
        smoothed = self.state.voices.persisting(
            now, c.voice_persist_readings, c.voice_persist_s, c.voice_persist_spread
        )
        if smoothed is None:
            return None
        fixation = self.state.fixation
        if fixation is not None and abs(wrap_angle(smoothed - fixation.world.yaw)) <= (
            c.voice_face_match
        ):
            return None  # already turned to it
        heading = self._heading()
        angles = from_world(HeadAngles(smoothed, voice.angles.pitch), heading)
        why = f"the voice calling from outside the view at {math.degrees(angles.yaw):+.0f} deg"
        return Target("voice", 0, "", angles, why, 1.0, voice.stamp)

    def _same_voice(self, voice: Target, now: float) -> bool:
        """The voice is the one the robot is turned to (a fixation on a voice, not over,
        within ``voiceFaceMatch`` of it): a new reading of it keeps that fixation."""
        fixation = self.state.fixation
        return (
            fixation is not None
            and fixation.target.kind == "voice"
            and now < fixation.until
            and _same_place(
                to_world(voice.angles, self._heading()),
                fixation.world,
                self.config.voice_face_match,
            )
        )

    def _still_fixated(
        self, targets: list[Target], voice: Target | None, now: float
    ) -> Target | None:
        fixation = self.state.fixation
        if fixation is None or now >= fixation.until:
            return None
        if self.config.social_attention_mode == "random":
            # random turns to the voice on voice ticks only, so only they end a fixation
            tick = int(self.get("tick", 0))
            if voice is not None and tick % self.config.random_voice_every == 0:
                return None
        elif voice is not None and any(t.kind == "voice" for t in targets):
            # saliency: only a voice on the map (in view) competes; one outside is ignored
            heard = to_world(voice.angles, self._heading())
            off = abs(wrap_angle(fixation.world.yaw - heard.yaw))
            if self._called_away(voice.stamp, off / self.config.voice_face_match):
                return None  # a voice calls from elsewhere: choose again now
        match = self.config.habituation_radius * 2.0
        for target in targets:
            if target.kind != fixation.target.kind:
                continue
            if target.kind == "face" and fixation.target.label and target.label:
                if target.label == fixation.target.label:
                    return target
                continue
            if _same_place(to_world(target.angles, self._heading()), fixation.world, match):
                return target
        return self._face_dropped(now)

    def _face_dropped(self, now: float) -> Target | None:
        """The fixated face, where it was, if the face messages have lost it for no
        longer than :data:`FACE_DROPOUT_S` since its last image; else None."""
        fixation = self.state.fixation
        if fixation is None or not _face_lost_for_a_moment(self.state, now):
            return None
        return replace(fixation.target, angles=from_world(fixation.world, self._heading()))

    def _smoothed(self, heard: HeadAngles, stamp: float) -> HeadAngles:
        """A voice just heard from ``heard`` (base frame of now), aimed at the mean of
        its readings over the last ``voicePersistTime`` within ``voiceFaceMatch`` of it
        (a voice farther away is someone else's): each new reading moves the head by
        what it changes in that mean (the localiser's ±10° over the square root of the
        readings), not by the ±10° itself, which turned the head back and forth, and
        put a speaker's voice beyond ``voiceFaceMatch`` of their own face."""
        heading = self._heading()
        world = to_world(heard, heading)
        c = self.config
        voices = self.state.voices
        voices.add(stamp, world.yaw)
        yaw = voices.around(world.yaw, stamp - c.voice_persist_s, c.voice_face_match)
        return from_world(HeadAngles(yaw, world.pitch), heading)

    def _called_away(self, stamp: float, off: float) -> bool:
        """Whether the voice reading of ``stamp``, ``off`` times ``voiceFaceMatch`` from
        the fixated person, and the ones before call away from them: one beyond twice
        the match, or :data:`VOICE_READINGS_TO_LEAVE` in a row beyond it."""
        st = self.state
        if stamp != st.voice_seen:  # a new reading (the same one may last several ticks)
            st.voice_seen = stamp
            st.voices_away = st.voices_away + 1 if off > 1.0 else 0
        return off > 2.0 or st.voices_away >= VOICE_READINGS_TO_LEAVE

    def _confirmed(
        self, targets: list[Target], faces: list[Target]
    ) -> tuple[list[Target], list[Target], int]:
        """The targets and faces without the faces not yet seen in
        :data:`FACE_FRAMES_TO_CHOOSE` consecutive messages (the fixated person always
        counts as seen: where they were, or under their track's label wherever they
        moved), and how many were left out."""
        st, heading = self.state, self._heading()
        match = self.config.habituation_radius * 2.0
        worlds = {id(f): to_world(f.angles, heading) for f in faces}
        stamp = faces[0].stamp
        if not st.frames or st.frames[-1][0] != stamp:
            st.frames.append((stamp, list(worlds.values())))
        fixation = st.fixation
        fixed = fixation.world if fixation is not None else None
        followed = fixation.target.label if fixation and fixation.target.kind == "face" else ""

        def confirmed(face: Target) -> bool:
            here = worlds[id(face)]
            if fixed is not None and _same_place(here, fixed, match):
                return True
            if followed and face.label == followed:
                return True
            if len(st.frames) < FACE_FRAMES_TO_CHOOSE:
                return False
            return all(
                any(_same_place(here, seen, match) for seen in frame)
                for _, frame in list(st.frames)[:-1]
            )

        kept = [f for f in faces if confirmed(f)]
        dropped = {id(f) for f in faces} - {id(f) for f in kept}
        return [t for t in targets if id(t) not in dropped], kept, len(dropped)

    def _random_choice(
        self, faces: list[Target], voice: Target | None, tick: int
    ) -> tuple[Target, str]:
        if voice is not None and tick % self.config.random_voice_every == 0:
            return voice, f"tick {tick} is a voice tick: {voice.why}"
        face = self.state.rng.choice(faces)
        return face, f"{len(faces)} faces; face {face.index} picked at random"

    def _salient_choice(self, targets: list[Target], n_faces: int) -> tuple[Target, str]:
        frame = self.state.selections
        memory = self.state.memory
        heading = self._heading()
        factors = [memory.factor_at(to_world(t.angles, heading), frame) for t in targets]
        cands = [
            Candidate(
                "face" if t.kind == "face" else "voice",
                i,
                t.angles.yaw,
                t.angles.pitch,
                t.weight,
                t.why,
            )
            for i, t in enumerate(targets)
        ]
        winner = select_candidate(cands, factors)
        if winner is None:  # everything habituated to zero: take the strongest anyway
            best = max(targets, key=lambda t: t.weight)
            return best, f"all habituated; {best.why}"
        chosen = targets[winner.index]
        habituated = " (others habituated)" if any(f < 1.0 for f in factors) else ""
        plural = "s" if n_faces != 1 else ""
        return chosen, f"{n_faces} face{plural}; {chosen.why} wins{habituated}"

    def _speaker(self, faces: list[Target], voice: Target) -> Target | None:
        close = [
            f
            for f in faces
            if abs(wrap_angle(f.angles.yaw - voice.angles.yaw)) <= self.config.voice_face_match
        ]
        if not close:
            return None
        return min(close, key=lambda f: abs(wrap_angle(f.angles.yaw - voice.angles.yaw)))

    def _commit(
        self, target: Target, why: str, now: float, keep: bool = False, follow: bool = True
    ) -> Status:
        """Look at ``target``: a new choice (remembered, a new fixation) or ``keep`` the
        fixation on it; ``follow`` a face by its track (not for a glance elsewhere)."""
        heading = self._heading()
        world = to_world(target.angles, heading)
        if not keep:
            if not self._same_person(target, world):
                self.state.track = Track()
            self.state.memory.remember(world, self.state.selections)
            self.state.selections += 1
            self.state.fixation = Fixation(target, now + self.config.social_fixation_s, world)
            self.state.voices_away = 0
        elif self.state.fixation is not None:
            fixation = self.state.fixation
            scatter = self.config.voice_face_match * VOICE_AIM_SCATTER
            if (
                target.kind == "voice"
                and fixation.target.kind == "voice"
                and _same_place(world, fixation.world, scatter)
            ):  # the same voice, within the scatter of its smoothed direction: no re-aim
                self.set("goal", GazeGoal(from_world(fixation.world, heading), why))
                return self.says(Status.SUCCESS, f"{why} (voice within its scatter: aim kept)")
            error = target.head_speed * DATING_ERROR_S
            if (
                target.kind == "face"
                and fixation.target.kind == "face"
                and _same_place(world, fixation.world, error)
                and not self._pursuing()
            ):  # within what the image's own dating error could place it
                self.state.track.add(target.stamp, world)  # the pursuit's fit weighs it
                if target.stamp > fixation.target.stamp:  # seen again: when, for dropouts
                    fixation.target = replace(fixation.target, stamp=target.stamp)
                self.set("goal", GazeGoal(from_world(fixation.world, self._heading()), why))
                return self.says(Status.SUCCESS, f"{why} (image taken mid-turn: aim kept)")
            if fixation.target.kind != target.kind:  # a voice's speaker: a new track
                self.state.track = Track()
            fixation.target = target
            fixation.world = world
        c = self.config
        if (
            c.engagement_mode != "unengaged"
            and self.state.engaged is None
            and target.kind == "face"
            and target.distance <= c.social_engaged_distance_m
        ):
            self.state.engaged = Engaged(target.label, world, now)
        aim = target.angles
        if target.kind == "face" and follow:  # follow a person who moves: where they are now
            self.state.track.add(target.stamp, world)
            predicted = self.state.track.predict(now)
            if predicted is not None and predicted != world:
                aim = from_world(predicted, heading)
                why = f"{why}, moving: leading them"
        self.set("goal", GazeGoal(aim, why))
        return self.says(Status.SUCCESS, why)

    def _pursuing(self) -> bool:
        """The person stayed with is walking (their track's velocity is significant)."""
        rate = self.state.track.velocity()
        return rate is not None and math.hypot(rate.yaw, rate.pitch) >= STILL_SPEED

    def _same_person(self, target: Target, world: HeadAngles) -> bool:
        """The new choice is the person already followed (same label, or where they were)."""
        old = self.state.fixation
        if old is None or old.target.kind != "face" or target.kind != "face":
            return False
        if old.target.label and target.label:
            return old.target.label == target.label
        return _same_place(world, old.world, self.config.habituation_radius * 2.0)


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
        now = self.now()
        tick = int(self.get("tick", 0))
        if state.motion_tick is None or state.motion_tick != tick - 1:
            state.motion_gaze = None  # a face or a voice was attended meanwhile
        state.motion_tick = tick
        if not self.config.motion_stimulus:
            state.watch.forget()
            state.motion_gaze = None
            return self.says(Status.FAILURE, "motion switched off (motionStimulus)")
        engaged = self._engaged(state, now)
        if engaged is not None:
            state.motion_gaze = None
            return self.says(Status.FAILURE, engaged)
        heading = self._heading()
        found, why_not = self._watch(state)
        if found is not None:
            state.fixation = None  # nobody is fixated: the head follows what moves
            why = (
                f"nobody to attend: something moves at pixel ({found.x:.0f}, {found.y:.0f}), "
                f"strength {found.strength:.2f}"
            )
            state.motion_gaze = MotionGaze(
                to_world(found.direction, found.heading), now + MOTION_GAZE_S, why
            )
            self.set("goal", GazeGoal(rebase(found.direction, found.heading, heading), why))
            return self.says(Status.SUCCESS, why)
        gaze = state.motion_gaze
        if gaze is not None and now < gaze.until:
            why = f"{gaze.why} ({gaze.until - now:.1f} s more; {why_not})"
            self.set("goal", GazeGoal(from_world(gaze.world, heading), gaze.why))
            return self.says(Status.SUCCESS, why)
        state.motion_gaze = None
        return self.says(Status.FAILURE, why_not)

    def _watch(self, state: SocialState) -> tuple[MotionBlob | None, str]:
        """The strongest fresh motion in the newest frame (None: none), and why none."""
        image: CameraFrame | None = self.get("image")
        if image is None:
            return None, "no fresh camera frame"
        if image.seq == state.watched:
            return None, f"frame {image.seq} already compared"
        state.watched = image.seq
        try:
            current = grey_frame(image, self.camera)
        except ValueError as err:
            return None, f"frame {image.seq}: {err}: skipped"
        seen = state.watch.see(current, self.config)
        if seen.motion is None:
            return None, f"frame {image.seq}: no frame to compare it with (or a fast head turn)"
        if seen.strongest is None:
            return None, f"frame {image.seq}: nothing moves in view"
        return seen.strongest, ""

    def _engaged(self, state: SocialState, now: float) -> str | None:
        """Why motion is ignored for a person engaged with and not yet lost; None when
        nobody is engaged (and forgets one lost)."""
        c, eng = self.config, state.engaged
        if c.engagement_mode == "unengaged" or eng is None:
            return None
        unseen = now - eng.last_seen
        if unseen > c.engagement_lost_s:
            state.engaged = state.glance = None  # lost: nobody is engaged now
            return None
        who = eng.label or "a person"
        return f"engaged with {who} (unseen for {unseen:.1f} s): motion ignored"

    def _heading(self) -> float | None:
        pose: Pose2D | None = self.get("pose")
        return pose.theta if pose is not None else None


class NothingToAttend(AttentionBehaviour):
    """Case 4: no face, no voice, and nothing moving that draws the gaze (or motion
    switched off). The head stays where it is (the goal is None)."""

    READS = ("social_state",)
    WRITES = ("goal", "social_state")

    def __init__(
        self,
        name: str = "Nothing: stay still",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)

    def update(self) -> Status:
        state = _social_state(self)
        self.set("goal", None)
        if state is not None and _face_lost_for_a_moment(state, self.now()):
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
