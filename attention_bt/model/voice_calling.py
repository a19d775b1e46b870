"""A voice that calls from outside the camera's view (``voiceOutsideView``), as plain
functions on :class:`~attention_bt.model.social_state.SocialState` (no py_trees).

D5.3 (``spec``) ignores such a voice while faces are seen. Policy ``orient`` turns to
it once it persists (``voicePersistReadings`` readings within ``voicePersistSpread``
over ``voicePersistTime``), as a person turns to someone calling from behind, and stays
turned to it until its speaker's face comes into view there, or the fixation ends.
"""

from __future__ import annotations

import math

from attention_bt.model.fixation import commit
from attention_bt.model.geometry import WorldAngles, wrap_angle
from attention_bt.model.social_state import SocialState, Target
from attention_bt.model.social_targets import Look, Moment, speaker


def calling_voice(
    state: SocialState, case: str, targets: list[Target], voice: Target | None, m: Moment
) -> Target | None:
    """Policy ``orient``: a voice from outside the view that persists, away from where
    the robot looks, as a target at its smoothed direction; None under ``spec``."""
    c = m.config
    if c.voice_outside_view != "orient" or voice is None or case != "faces and voice":
        return None
    if any(t.kind == "voice" for t in targets):
        return None  # in view: the saliency map weighs it already
    smoothed = state.voices.persisting(
        m.now, c.voice_persist_readings, c.voice_persist_s, c.voice_persist_spread
    )
    if smoothed is None:
        return None
    fixation = state.fixation
    if fixation is not None and abs(wrap_angle(smoothed - fixation.world.yaw)) <= (
        c.voice_face_match
    ):
        return None  # already turned to it
    angles = m.base(WorldAngles(smoothed, voice.angles.pitch))
    why = f"the voice calling from outside the view at {math.degrees(angles.yaw):+.0f} deg"
    return Target("voice", 0, "", angles, why, 1.0, voice.stamp)


def calling_look(
    state: SocialState, case: str, targets: list[Target], voice: Target | None, m: Moment
) -> Look | None:
    """The turn to a voice from outside the view: continued while the fixation on it
    lasts (its speaker's face, once in view, is looked at instead), or begun when one
    calls (:func:`calling_voice`); None when no voice calls. A turn under way ends as
    soon as the policy is tuned to ``spec``: keys take effect from the next tick."""
    faces = [t for t in targets if t.kind == "face"]
    match = m.config.voice_face_match
    fixation = state.fixation
    if fixation is not None and fixation.calling and m.config.voice_outside_view != "orient":
        state.fixation = fixation = None  # as D5.3: ignored while faces are seen
    if fixation is not None and fixation.calling and m.now < fixation.until:
        face = speaker(faces, fixation.target, match)
        if face is not None:
            return commit(state, face, f"{fixation.target.why}; face {face.index} speaks", m)
        left = fixation.until - m.now
        why = f"turning to {fixation.target.why} ({left:.1f} s more)"
        return commit(state, fixation.target, why, m, keep=True)
    calling = calling_voice(state, case, targets, voice, m)
    if calling is None:
        return None
    face = speaker(faces, calling, match)
    if face is not None:
        return commit(state, face, f"{calling.why}; face {face.index} speaks", m)
    look = commit(state, calling, calling.why, m, keep=False)
    if state.fixation is not None:
        state.fixation.calling = True
    return look
