"""A gaze shift, once begun, commits (issue 21): while the head moves to the person
just chosen, a new choice replaces them only if it is clearly better.

The human anchor: a saccade's target is fixed about 100 ms before the eyes move and is
rarely changed in flight; a head-and-eye gaze shift toward someone who has started to
speak is carried through. Without this, each noisy voice reading (a localiser good to
±10°) could name a neighbour the speaker mid-shift, and the head was sent back and
forth up to six times in one shift (``choice_changes_per_shift``). Clearly better is
both: farther than ``gazeShiftHysteresis`` (10°) from the shift's target (nearer is the
same person, re-aimed), and more salient by ``gazeShiftSalienceMargin`` (0.5: half as
salient again; salience is the candidate's weight before habituation, a speaker's face
counting as its voice). Once the head is still (``head_busy`` false), choices are free
again; so are they when the shift was a turn to a voice outside the view and
``voiceOutsideView`` has since been tuned to ``spec`` (keys take effect at the next
tick). A pure function on :class:`~attention_bt.model.social_state.SocialState`.
"""

from __future__ import annotations

from attention_bt.model.fixation import same_person
from attention_bt.model.social_state import SocialState, Target
from attention_bt.model.social_targets import Moment, same_place


def held_by_shift(
    state: SocialState, targets: list[Target], chosen: Target, salience: float, m: Moment
) -> Target | None:
    """The target of the shift under way if it holds against ``chosen`` (of
    ``salience``): the fixated person as this message shows them (their label, else
    their place within the hysteresis); None when there is no shift under way,
    ``chosen`` is the same person (within the hysteresis of the shift's target, or
    the fixated face by its label or track: a walker is followed, not held where the
    shift began) or clearly better, or the shift's target is no
    candidate now (out of view; a voice off the map, which D5.3 ignores while faces are
    seen)."""
    shift, fixation = state.shift, state.fixation
    c = m.config
    if shift is None or fixation is None or not m.head_busy:
        return None
    if fixation.calling and c.voice_outside_view != "orient":
        return None  # a turn to a voice outside the view, which the policy tuned in ignores
    world = m.world(chosen.angles)
    if same_place(world, shift.world, c.gaze_shift_hysteresis):
        return None  # the same target, re-aimed
    if same_person(state, chosen, world, m):
        return None  # the person the shift goes to, who walked on: followed, not held
    if salience >= shift.salience * (1.0 + c.gaze_shift_salience_margin):
        return None  # clearly better: the shift gives way
    held = fixation.target
    for target in targets:
        if target.kind != held.kind:
            continue
        if held.kind == "face" and held.label and target.label:
            if target.label == held.label:
                return target
            continue
        if same_place(m.world(target.angles), fixation.world, c.gaze_shift_hysteresis):
            return target
    return None  # not a candidate now (out of view, or a voice off the map): nothing holds
