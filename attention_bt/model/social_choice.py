"""One social decision (D5.3 section 4.5) for one of the cases with something to
attend, as a plain function on :class:`~attention_bt.model.social_state.SocialState`
(no py_trees). In order: an engagement under way decides (:mod:`.engagement`); with
no face, the voice (or a face lost for a moment); a voice calling from outside the
view (:mod:`.voice_calling`); the fixation under way (:mod:`.fixation`); else a new
choice, by saliency or at random, a voice giving way to its speaker's face.
"""

from __future__ import annotations

from attention_bt.model.commitment import held_by_shift
from attention_bt.model.engagement import engaged_look
from attention_bt.model.fixation import (
    commit,
    confirmed,
    face_dropped,
    random_choice,
    salient_choice,
    same_voice,
    still_fixated,
)
from attention_bt.model.social_state import SocialState, Target
from attention_bt.model.social_targets import Look, Moment, Wait, speaker
from attention_bt.model.voice_calling import calling_look


def choose(
    state: SocialState, case: str, targets: list[Target], voice: Target | None, m: Moment
) -> Look | Wait:
    """Where to look, and why, given the case's targets (faces, and in case 1 an in-view
    voice among them) and the voice target; the caller has made sure the case has what
    it needs (a face unless ``voice only``, a voice unless ``faces only``)."""
    faces = [t for t in targets if t.kind == "face"]
    if faces:
        targets, faces, unconfirmed = confirmed(state, targets, faces, m)
        if not faces:  # the goal stays what it was: nothing new is chosen yet
            plural = "s" if unconfirmed != 1 else ""
            return Wait(
                f"{unconfirmed} face{plural} seen in one message only: waiting for the "
                "next one to confirm",
            )
    engaged = engaged_look(state, faces, voice, m)
    if engaged is not None:
        return engaged
    if case == "voice only":
        assert voice is not None
        held = face_dropped(state, m)
        if held is not None:
            left = state.fixation.until - m.now if state.fixation else 0.0
            why = f"staying with {held.why}, not in this face message ({left:.1f} s more)"
            return commit(state, held, why, m, keep=True)
        why = f"no face in view; turning to the {voice.why}"
        return commit(state, voice, why, m, keep=same_voice(state, voice, m))
    calling = calling_look(state, case, targets, voice, m)
    if calling is not None:
        return calling
    match = m.config.voice_face_match
    kept = still_fixated(state, targets, voice, m)
    if kept is not None:
        left = state.fixation.until - m.now if state.fixation else 0.0
        face = speaker(faces, kept, match) if kept.kind == "voice" else None
        if face is not None:  # the voice's face has come into view: look at it
            why = f"staying with {kept.why}: face {face.index} speaks ({left:.1f} s more)"
            return commit(state, face, why, m, keep=True)
        return commit(state, kept, f"staying with {kept.why} ({left:.1f} s more)", m, keep=True)
    if m.config.social_attention_mode == "random":
        chosen, why = random_choice(state, faces, voice, m)
    else:
        chosen, why = salient_choice(state, targets, len(faces), m)
    salience = chosen.weight  # a speaker's face counts as its voice
    if chosen.kind == "voice":
        face = speaker(faces, chosen, match)
        if face is not None:
            chosen, why = face, f"{why}; face {face.index} is speaking"
    held = held_by_shift(state, targets, chosen, salience, m)
    if held is not None:
        why = f"committed to the gaze shift to {held.why}: {why}, not clearly better"
        return commit(state, held, why, m, keep=True)
    return commit(state, chosen, why, m, keep=False, salience=salience)
