"""Whom social mode stays with (D5.3 section 4.5), as plain functions on
:class:`~attention_bt.model.social_state.SocialState` (no py_trees): a new choice
(saliency's winner-take-all or random), committing to it (remembered, fixated for
``socialFixationTime``, followed by its pursuit track), and what keeps or ends a
fixation (the same person seen again, a moment's dropout, a voice calling away, a face
not yet confirmed).
"""

from __future__ import annotations

import math
from dataclasses import replace

from attention_bt.model.geometry import HeadAngles, WorldAngles, wrap_angle
from attention_bt.model.pursuit import DATING_ERROR_S, STILL_SPEED, Track
from attention_bt.model.saliency import Candidate, select_candidate
from attention_bt.model.social_state import (
    FACE_FRAMES_TO_CHOOSE,
    Engaged,
    Fixation,
    Shift,
    SocialState,
    Target,
)
from attention_bt.model.social_targets import Look, Moment, same_place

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

FACE_DROPOUT_S = 0.5
"""A fixation on a face outlives the face's absence from the face messages for this
long after the capture of the last image that showed it: a detector misses a face in
one message of ten, and none is seen in images taken mid-turn, so 0.15 s of latency
plus two or three messages at 10 Hz. Without it one such message ended the fixation
(the voice-only case, or another face, took over) and the head turned back halfway
through a shift."""


def face_lost_for_a_moment(state: SocialState, now: float) -> bool:
    """The fixation is on a face whose last image is no more than
    :data:`FACE_DROPOUT_S` old: its absence from the face messages is a moment's."""
    fixation = state.fixation
    return (
        fixation is not None
        and now < fixation.until
        and fixation.target.kind == "face"
        and now - fixation.target.stamp <= FACE_DROPOUT_S
    )


def coasting(state: SocialState, m: Moment) -> Look | None:
    """While the pursued walker is missing from the face messages for a moment
    (:func:`face_lost_for_a_moment`), where their walk puts them now, and its rate:
    the head keeps moving with them, as people's pursuit outlasts a target's brief
    disappearance. None when the fixation is not a walker's being pursued. Without it
    the head stopped at the end of its plan's ride when the detector missed four or five
    messages in a row (the simulator's bursts), and fell behind the walker."""
    fixation = state.fixation
    if fixation is None or not face_lost_for_a_moment(state, m.now):
        return None
    rate = pursuit_rate(state, fixation.target)
    predicted = state.track.predict(m.now)
    if rate is None or predicted is None:
        return None
    who = fixation.target.label or "the face fixated"
    why = f"pursuing {who}, not in the face messages for a moment: where their walk puts them"
    return Look(m.base(predicted), why, rate=rate)


def face_dropped(state: SocialState, m: Moment) -> Target | None:
    """The fixated face, where it was, if the face messages have lost it for no longer
    than :data:`FACE_DROPOUT_S` since its last image; else None."""
    fixation = state.fixation
    if fixation is None or not face_lost_for_a_moment(state, m.now):
        return None
    return replace(fixation.target, angles=m.base(fixation.world))


def same_voice(state: SocialState, voice: Target, m: Moment) -> bool:
    """The voice is the one the robot is turned to (a fixation on a voice, not over,
    within ``voiceFaceMatch`` of it): a new reading of it keeps that fixation."""
    fixation = state.fixation
    return (
        fixation is not None
        and fixation.target.kind == "voice"
        and m.now < fixation.until
        and same_place(m.world(voice.angles), fixation.world, m.config.voice_face_match)
    )


def called_away(state: SocialState, stamp: float, off: float) -> bool:
    """Whether the voice reading of ``stamp``, ``off`` times ``voiceFaceMatch`` from the
    fixated person, and the ones before call away from them: one beyond twice the
    match, or :data:`VOICE_READINGS_TO_LEAVE` in a row beyond it."""
    if stamp != state.voice_seen:  # a new reading (the same one may last several ticks)
        state.voice_seen = stamp
        state.voices_away = state.voices_away + 1 if off > 1.0 else 0
    return off > 2.0 or state.voices_away >= VOICE_READINGS_TO_LEAVE


def still_fixated(
    state: SocialState, targets: list[Target], voice: Target | None, m: Moment
) -> Target | None:
    """The target the fixation under way stays with (the same person among the
    targets, or a face lost for a moment), or None: no fixation, it is over, or a voice
    ends it."""
    fixation = state.fixation
    c = m.config
    if fixation is None or m.now >= fixation.until:
        return None
    if c.social_attention_mode == "random":
        # random turns to the voice on voice ticks only, so only they end a fixation
        if voice is not None and m.tick % c.random_voice_every == 0:
            return None
    elif voice is not None and any(t.kind == "voice" for t in targets):
        # saliency: only a voice on the map (in view) competes; one outside is ignored
        off = abs(wrap_angle(fixation.world.yaw - m.world(voice.angles).yaw))
        if called_away(state, voice.stamp, off / c.voice_face_match):
            return None  # a voice calls from elsewhere: choose again now
    match = c.habituation_radius * 2.0
    for target in targets:
        if target.kind != fixation.target.kind:
            continue
        if target.kind == "face" and fixation.target.label and target.label:
            if target.label == fixation.target.label:
                return target
            continue
        if same_place(m.world(target.angles), fixation.world, match):
            return target
    return relabelled(state, targets, m) or face_dropped(state, m)


def relabelled(state: SocialState, targets: list[Target], m: Moment) -> Target | None:
    """The fixated face under a new label: its label is in none of the targets, and a
    face with another label is where the pursuit track puts the person at that face's
    capture time (within twice the habituation radius). A tracker that loses a face
    and finds it again labels it anew (the simulator's every 20 s on average); the
    person, and their track, are the same."""
    fixation = state.fixation
    if fixation is None or fixation.target.kind != "face" or not fixation.target.label:
        return None
    faces = [t for t in targets if t.kind == "face"]
    if any(t.label == fixation.target.label for t in faces):
        return None
    found = [t for t in faces if t.label and where_tracked(state, t, m)]
    return found[0] if len(found) == 1 else None


def tracked_a_moment_ago(state: SocialState, face: Target, m: Moment) -> bool:
    """The face is where the pursuit track puts its person, whose last sighting is no
    more than :data:`FACE_DROPOUT_S` older than the face's image: the person the track
    followed, though their fixation ended while the detector missed them."""
    sightings = state.track.sightings
    if not sightings or face.stamp - sightings[-1].stamp > FACE_DROPOUT_S:
        return False
    return where_tracked(state, face, m)


def where_tracked(state: SocialState, face: Target, m: Moment) -> bool:
    """The face is where the pursuit track puts its person at the face's capture time."""
    expected = state.track.at(face.stamp)
    match = m.config.habituation_radius * 2.0
    return expected is not None and same_place(m.world(face.angles), expected, match)


def confirmed(
    state: SocialState, targets: list[Target], faces: list[Target], m: Moment
) -> tuple[list[Target], list[Target], int]:
    """The targets and faces without the faces not yet seen in
    :data:`FACE_FRAMES_TO_CHOOSE` consecutive messages (the fixated person always
    counts as seen: where they were, or under their track's label wherever they
    moved; with nothing fixated, where the track puts its person a moment after its
    last sighting), and how many were left out. Records this face message's faces."""
    match = m.config.habituation_radius * 2.0
    worlds = {id(f): m.world(f.angles) for f in faces}
    stamp = faces[0].stamp
    if not state.frames or state.frames[-1][0] != stamp:
        state.frames.append((stamp, list(worlds.values())))
    fixation = state.fixation
    fixed = fixation.world if fixation is not None else None
    followed = fixation.target.label if fixation and fixation.target.kind == "face" else ""

    def seen_before(face: Target) -> bool:
        here = worlds[id(face)]
        if fixed is not None and same_place(here, fixed, match):
            return True
        if followed and face.label == followed:
            return True
        if fixation is None and tracked_a_moment_ago(state, face, m):
            return True
        if len(state.frames) < FACE_FRAMES_TO_CHOOSE:
            return False
        judged = state.confirmations.verdict(face, stamp, match)
        if judged is not None:  # this message's face, judged in the tick before
            return judged
        earlier = all(
            any(same_place(here, seen, match) for seen in frame)
            for _, frame in list(state.frames)[:-1]
        )
        return state.confirmations.judge(face, stamp, match, earlier)

    kept = [f for f in faces if seen_before(f)]
    dropped = {id(f) for f in faces} - {id(f) for f in kept}
    return [t for t in targets if id(t) not in dropped], kept, len(dropped)


def random_choice(
    state: SocialState, faces: list[Target], voice: Target | None, m: Moment
) -> tuple[Target, str]:
    """``socialAttentionMode random``: the voice on every ``randomVoiceEvery``-th tick,
    else a face drawn with the state's rng."""
    if voice is not None and m.tick % m.config.random_voice_every == 0:
        return voice, f"tick {m.tick} is a voice tick: {voice.why}"
    face = state.rng.choice(faces)
    return face, f"{len(faces)} faces; face {face.index} picked at random"


def salient_choice(
    state: SocialState, targets: list[Target], n_faces: int, m: Moment
) -> tuple[Target, str]:
    """``socialAttentionMode saliency``: winner-take-all over the targets' weights, each
    lowered by the social memory's habituation at its place in the room."""
    frame = state.selections
    factors = [state.memory.factor_at(m.world(t.angles), frame) for t in targets]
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


def pursuing(state: SocialState) -> bool:
    """The person stayed with is walking (their track's velocity is significant)."""
    rate = state.track.velocity()
    return rate is not None and math.hypot(rate.yaw, rate.pitch) >= STILL_SPEED


def pursuit_rate(state: SocialState, face: Target) -> HeadAngles | None:
    """How fast the head moves with the person the track follows (rad/s; the room's
    rates are the base's, which stands), or None: their walk is not steady, or
    ``face``'s image is dated by the configured latency, not a measured one (see
    :func:`commit`)."""
    return state.track.pursuit_rate() if face.dated else None


def same_person(state: SocialState, target: Target, world: WorldAngles, m: Moment) -> bool:
    """The new choice is the person already followed (same label, or where they were;
    with no face fixated, where their track puts them a moment after its last
    sighting)."""
    old = state.fixation
    if target.kind == "face" and (old is None or old.target.kind != "face"):
        return tracked_a_moment_ago(state, target, m)  # its fixation ended unseen
    if old is None or old.target.kind != "face" or target.kind != "face":
        return False
    if old.target.label and target.label and old.target.label == target.label:
        return True
    if old.target.label and target.label:
        return where_tracked(state, target, m)  # relabelled by the detector's tracker
    return same_place(world, old.world, m.config.habituation_radius * 2.0)


def commit(
    state: SocialState,
    target: Target,
    why: str,
    m: Moment,
    keep: bool = False,
    follow: bool = True,
    salience: float | None = None,
) -> Look:
    """Look at ``target``: a new choice (remembered, a new fixation, the gaze shift of
    ``salience``, its weight unless given) or ``keep`` the fixation on it; ``follow`` a
    face by its track (not for a glance elsewhere).

    A face that walks steadily is *pursued* (the look carries their rate, and the head
    moves with them: :mod:`~attention_bt.model.smooth_pursuit`) once its images are
    dated by a measured latency (``target.dated``); until then it is led (the aim is
    where the track puts them a moment ahead) and the head steps after them. A face
    dated 0.15 s off is misplaced by that times the head's speed, so a head moving with
    the walker changes that error as it speeds up and feeds it back into the walk it
    follows: pursued from the first sighting with the detector 0.3 s late, the walker
    was followed within 11.2 deg (median, six seeds) against 8.9 deg when led."""
    world = m.world(target.angles)
    c = m.config
    if not keep:
        if not same_person(state, target, world, m):
            state.track = Track()
        weight = target.weight if salience is None else salience
        state.shift = Shift(world, weight)
        state.memory.remember(world, state.selections)
        state.selections += 1
        state.fixation = Fixation(target, m.now + c.social_fixation_s, world)
        state.voices_away = 0
    elif state.fixation is not None:
        fixation = state.fixation
        scatter = c.voice_face_match * VOICE_AIM_SCATTER
        if (
            target.kind == "voice"
            and fixation.target.kind == "voice"
            and same_place(world, fixation.world, scatter)
        ):  # the same voice, within the scatter of its smoothed direction: no re-aim
            return Look(m.base(fixation.world), why, "voice within its scatter: aim kept")
        error = target.head_speed * DATING_ERROR_S
        if (
            target.kind == "face"
            and fixation.target.kind == "face"
            and same_place(world, fixation.world, error)
            and not pursuing(state)
        ):  # within what the image's own dating error could place it
            state.track.add(target.stamp, world, error, target.latency)  # the fit weighs it
            if target.stamp > fixation.target.stamp:  # seen again: when, for dropouts
                fixation.target = replace(fixation.target, stamp=target.stamp)
            return Look(m.base(fixation.world), why, "image taken mid-turn: aim kept")
        if fixation.target.kind != target.kind:  # a voice's speaker: a new track
            state.track = Track()
        fixation.target = target
        fixation.world = world
    if (
        c.engagement_mode != "unengaged"
        and state.engaged is None
        and target.kind == "face"
        and target.distance <= c.social_engaged_distance_m
    ):
        state.engaged = Engaged(target.label, world, m.now)
    aim = target.angles
    rate = None
    if target.kind == "face" and follow:  # follow a person who moves: where they are now
        state.track.add(target.stamp, world, target.head_speed * DATING_ERROR_S, target.latency)
        predicted = state.track.predict(m.now)
        if predicted is not None and predicted != world:
            aim = m.base(predicted)  # ahead of a walker; a still face's recent mean
            if pursuing(state):
                rate = pursuit_rate(state, target)
                why = f"{why}, moving: {'leading' if rate is None else 'pursuing'} them"
    return Look(aim, why, rate=rate)
