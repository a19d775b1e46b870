"""Social mode's look at what moves when nobody is there to attend, as a plain function
on :class:`~attention_bt.model.social_state.SocialState` (no py_trees): a person alone
turns to what moves.

Each new camera frame is compared with the one about 0.1 s before it
(:class:`~attention_bt.model.motion_watch.MotionWatch`, as scanning does: compensated
for the head's and the base's own turn, ``motionThreshold``); the strongest moving
thing is looked at (its direction at capture, brought into the base frame of now),
renewed with each frame that shows it moving, and kept for :data:`MOTION_GAZE_S` after
the last.
"""

from __future__ import annotations

from attention_bt.model.engagement import engagement_lost
from attention_bt.model.geometry import CameraSpec, captured_in_world, rebase
from attention_bt.model.motion_watch import grey_frame
from attention_bt.model.movement import MotionBlob
from attention_bt.model.percepts import CameraFrame
from attention_bt.model.social_state import MotionGaze, SocialState
from attention_bt.model.social_targets import Look, Moment

MOTION_GAZE_S = 1.0
"""Seconds social mode keeps looking where something moved after it was last seen
moving (nobody else to attend): frames give no motion while the head turns fast (a
saccade), so the look outlasts the turn; a thing that keeps moving renews it with each
frame, one that stops is looked at for this long, then the head stays where it is."""


def watch_frame(
    state: SocialState, image: CameraFrame | None, camera: CameraSpec, m: Moment
) -> tuple[MotionBlob | None, str]:
    """The strongest fresh motion in the newest frame (None: none), and why none."""
    if image is None:
        return None, "no fresh camera frame"
    if image.seq == state.watched:
        return None, f"frame {image.seq} already compared"
    state.watched = image.seq
    try:
        current = grey_frame(image, camera)
    except ValueError as err:
        return None, f"frame {image.seq}: {err}: skipped"
    seen = state.watch.see(current, m.config)
    if seen.motion is None:
        return None, f"frame {image.seq}: no frame to compare it with (or a fast head turn)"
    if seen.strongest is None:
        return None, f"frame {image.seq}: nothing moves in view"
    return seen.strongest, ""


def motion_look(
    state: SocialState, image: CameraFrame | None, camera: CameraSpec, m: Moment
) -> tuple[Look | None, str]:
    """Where to look for what moves, or None and why not: nothing moves, no fresh
    frame, ``motionStimulus`` off (no frame is kept then), or a person social mode is
    engaged with is out of sight but not yet lost (others, motion too, are ignored
    until ``engagementLostTime``). Call it only on the ticks in which no face or voice
    was attended: after a tick in which one was, the look at motion is over."""
    if state.motion_tick is None or state.motion_tick != m.tick - 1:
        state.motion_gaze = None  # a face or a voice was attended meanwhile
    state.motion_tick = m.tick
    if not m.config.motion_stimulus:
        state.watch.forget()
        state.motion_gaze = None
        return None, "motion switched off (motionStimulus)"
    if not engagement_lost(state, m):
        assert state.engaged is not None
        state.motion_gaze = None
        unseen = m.now - state.engaged.last_seen
        who = state.engaged.label or "a person"
        return None, f"engaged with {who} (unseen for {unseen:.1f} s): motion ignored"
    found, why_not = watch_frame(state, image, camera, m)
    if found is not None:
        state.fixation = None  # nobody is fixated: the head follows what moves
        why = (
            f"nobody to attend: something moves at pixel ({found.x:.0f}, {found.y:.0f}), "
            f"strength {found.strength:.2f}"
        )
        world = captured_in_world(found.direction, found.heading, m.heading)
        state.motion_gaze = MotionGaze(world, m.now + MOTION_GAZE_S, why)
        return Look(rebase(found.direction, found.heading, m.heading), why), ""
    gaze = state.motion_gaze
    if gaze is not None and m.now < gaze.until:
        note = f"{gaze.until - m.now:.1f} s more; {why_not}"
        return Look(m.base(gaze.world), gaze.why, note), ""
    state.motion_gaze = None
    return None, why_not
