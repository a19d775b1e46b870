"""Semi and full engagement (``engagementMode``), as plain functions on
:class:`~attention_bt.model.social_state.SocialState` (no py_trees): once a person comes
within ``socialEngagedDistance`` the robot stays with them. Fully engaged, it ignores
everyone else; semi-engaged, it gives each new voice a glance (``glanceTime``) and goes
back. The engagement ends when the person has been out of sight for
``engagementLostTime``; then social attends as D5.3 says again.
"""

from __future__ import annotations

from attention_bt.model.fixation import commit
from attention_bt.model.geometry import wrap_angle
from attention_bt.model.motion_watch import apart
from attention_bt.model.social_state import Engaged, Glance, SocialState, Target
from attention_bt.model.social_targets import Look, Moment, same_place, speaker


def engagement_lost(state: SocialState, m: Moment) -> bool:
    """Whether the person engaged with has been unseen for longer than
    ``engagementLostTime`` (or engagement is off): if so, the engagement and any glance
    are forgotten, and True is returned; False while someone is engaged."""
    eng = state.engaged
    if m.config.engagement_mode == "unengaged" or eng is None:
        state.engaged = state.glance = None
        return True
    if m.now - eng.last_seen > m.config.engagement_lost_s:
        state.engaged = state.glance = None
        return True
    return False


def engaged_face(eng: Engaged, faces: list[Target], m: Moment) -> Target | None:
    """The engaged person among the faces: by label, else the face nearest where they
    were last seen (within twice the habituation radius). A face tracker gives a person
    a new label when it loses them for a moment (a blink, a turn of the head): the face
    found there takes the engagement over, under its label."""
    if eng.label:
        same = next((f for f in faces if f.label == eng.label), None)
        if same is not None:
            return same
    near = m.config.habituation_radius * 2.0

    def off(face: Target) -> float:
        return apart(m.world(face.angles), eng.world)

    close = [f for f in faces if off(f) <= near]
    if not close:
        return None
    face = min(close, key=off)
    eng.label = face.label or eng.label
    return face


def glance_speaker(
    target: Target, faces: list[Target], voice: Target | None, eng: Engaged, m: Moment
) -> Target:
    """A glance begun at a bare voice (its first reading matched no face: one noisy
    reading may lie 20 deg from the speaker) moves to the speaker's face once the
    voice's smoothed direction matches one, not the engaged person's."""
    if target.kind != "voice" or voice is None:
        return target
    face = speaker(faces, voice, m.config.voice_face_match)
    if face is None:
        return target
    if same_place(m.world(face.angles), eng.world, m.config.voice_face_match):
        return target
    return face


def new_voice(
    state: SocialState, faces: list[Target], voice: Target | None, eng: Engaged, m: Moment
) -> Target | None:
    """A voice that has just begun, away from the engaged person, not yet glanced at:
    its speaker's face if one is in view there, else the voice. Records its onset as
    glanced at."""
    if voice is None:
        return None
    c = m.config
    heard = m.world(voice.angles)
    # the onset of the voice from where this reading came: another voice that begins
    # while the first still talks is new too
    onset = state.voices.onset(m.now, heard.yaw, c.voice_persist_spread)
    if onset is None or onset in state.glanced_at:
        return None
    if abs(wrap_angle(heard.yaw - eng.world.yaw)) <= c.voice_face_match:
        return None  # the engaged person speaking
    state.glanced_at.append(onset)
    return speaker(faces, voice, c.voice_face_match) or voice


def engaged_look(
    state: SocialState, faces: list[Target], voice: Target | None, m: Moment
) -> Look | None:
    """Semi or full engagement with a person decides the look while it lasts; None
    when it does not (unengaged, nobody engaged, or the person lost)."""
    c = m.config
    if c.engagement_mode == "unengaged":
        state.engaged = state.glance = None
        return None
    eng = state.engaged
    if eng is None:
        return None
    seen = engaged_face(eng, faces, m)
    if seen is not None:
        eng.world, eng.last_seen = m.world(seen.angles), m.now
    elif engagement_lost(state, m):
        return None  # lost: attend as D5.3 says again
    who = eng.label or "the person"
    unseen = "" if seen is not None else f" (unseen for {m.now - eng.last_seen:.1f} s)"
    stay = seen or Target("face", 0, eng.label, m.base(eng.world), f"where {who} was", 1.0, m.now)
    if c.engagement_mode == "full":
        return commit(state, stay, f"fully engaged with {who}{unseen}: others ignored", m, True)
    glance = state.glance
    if glance is not None and m.now < glance.until:
        glance.target = glance_speaker(glance.target, faces, voice, eng, m)
        left = glance.until - m.now
        why = f"glancing at {glance.target.why} ({left:.1f} s more), then back to {who}"
        return commit(state, glance.target, why, m, keep=True, follow=False)
    if glance is not None:
        state.glance = None
        return commit(state, stay, f"back to {who} after a glance{unseen}", m, keep=True)
    new = new_voice(state, faces, voice, eng, m)
    if new is not None:
        state.glance = Glance(new, m.now + c.glance_s)
        why = f"a glance at {new.why} (semi-engaged with {who})"
        return commit(state, new, why, m, keep=True, follow=False)
    return commit(state, stay, f"semi-engaged with {who}{unseen}", m, keep=True)
