"""Social mode's policies as plain functions, without py_trees: engagement, glances,
the voice calling from outside the view, fixation, the look at motion and the rule for
an unknown capture heading. Directions are physical examples worked by hand: a person
at a known bearing, a base turned by a known angle."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from attention_bt.model.config import AttentionConfig
from attention_bt.model.engagement import engaged_look
from attention_bt.model.fixation import FACE_DROPOUT_S, commit, relabelled, still_fixated
from attention_bt.model.geometry import (
    HeadAngles,
    WorldAngles,
    captured_in_world,
    known_heading,
    rebase,
)
from attention_bt.model.pursuit import LEAD_S
from attention_bt.model.social_choice import choose
from attention_bt.model.social_state import SocialState, Target
from attention_bt.model.social_targets import Look, Moment, Wait

D = math.radians


def face(yaw_deg: float, label: str, stamp: float, distance: float = 1.5) -> Target:
    return Target(
        "face", 0, label, HeadAngles(D(yaw_deg), 0.0), f"face {label}", 1.0, stamp, distance
    )


def voice(yaw_deg: float, stamp: float) -> Target:
    return Target(
        "voice", 0, "", HeadAngles(D(yaw_deg), 0.0), f"voice at {yaw_deg:+.0f}", 1.0, stamp
    )


def aim_deg(look: Look | Wait) -> float:
    assert isinstance(look, Look) and look.aim is not None, look
    return math.degrees(look.aim.yaw)


def about(degrees: float, within: float = 0.5) -> object:
    return pytest.approx(degrees, abs=within)


def at(config: AttentionConfig, now: float, tick: int = 1, heading: float | None = 0.0) -> Moment:
    return Moment(config, now, tick, heading)


def test_a_face_seen_in_one_message_only_waits_for_the_next() -> None:
    state = SocialState(AttentionConfig())
    first = choose(state, "faces only", [face(20, "a", 0.0)], None, at(AttentionConfig(), 0.1))
    second = choose(state, "faces only", [face(20, "a", 0.1)], None, at(AttentionConfig(), 0.2))
    assert isinstance(first, Wait)
    assert aim_deg(second) == about(20.0)


def test_full_engagement_ignores_a_second_person() -> None:
    config = AttentionConfig(engagement_mode="full")
    state = SocialState(config)
    for k in range(3):  # Ana at +20 deg, 1.5 m: within the engaged distance
        look = choose(
            state, "faces only", [face(20, "ana", 0.1 * k)], None, at(config, 0.1 * k + 0.05)
        )
    assert state.engaged is not None and state.engaged.label == "ana"
    both = [face(20, "ana", 0.3), face(-40, "ben", 0.3, distance=1.0)]
    for k in range(30):  # 3 s: longer than the fixation, Ben nearer
        t = 0.3 + 0.1 * k
        both = [face(20, "ana", t), face(-40, "ben", t, distance=1.0)]
        look = choose(state, "faces only", both, None, at(config, t + 0.05))
    assert aim_deg(look) == about(20.0)


def test_engagement_ends_once_the_person_is_unseen_for_the_lost_time() -> None:
    config = AttentionConfig(engagement_mode="full", engagement_lost_s=1.0)
    state = SocialState(config)
    for k in range(3):
        choose(state, "faces only", [face(20, "ana", 0.1 * k)], None, at(config, 0.1 * k + 0.05))
    ben = [face(-40, "ben", 0.3)]
    held = engaged_look(state, ben, None, at(config, 0.9))  # Ana gone 0.7 s: still engaged
    assert held is not None and aim_deg(held) == about(20.0)
    assert engaged_look(state, ben, None, at(config, 1.4)) is None  # gone 1.2 s: lost
    assert state.engaged is None


def test_semi_engagement_glances_at_a_new_voice_then_goes_back() -> None:
    config = AttentionConfig(engagement_mode="semi", glance_s=1.0)
    state = SocialState(config)
    for k in range(3):
        choose(state, "faces only", [face(10, "ana", 0.1 * k)], None, at(config, 0.1 * k + 0.05))
    state.voices.add(0.4, D(-60))  # a voice begins 70 deg from Ana
    glance = engaged_look(state, [face(10, "ana", 0.4)], voice(-60, 0.4), at(config, 0.45))
    during = engaged_look(state, [face(10, "ana", 0.9)], None, at(config, 1.0))
    back = engaged_look(state, [face(10, "ana", 1.5)], None, at(config, 1.6))
    assert glance is not None and aim_deg(glance) == about(-60.0)
    assert during is not None and aim_deg(during) == about(-60.0)
    assert back is not None and aim_deg(back) == about(10.0)


def test_two_voices_that_begin_together_each_get_a_glance() -> None:
    config = AttentionConfig(engagement_mode="semi", glance_s=0.5)
    state = SocialState(config)
    for k in range(3):
        choose(state, "faces only", [face(0, "ana", 0.1 * k)], None, at(config, 0.1 * k + 0.05))
    state.voices.add(0.40, D(50))
    first = engaged_look(state, [face(0, "ana", 0.4)], voice(50, 0.40), at(config, 0.42))
    state.voices.add(0.45, D(-50))  # the second begins 50 ms later, 100 deg away
    engaged_look(state, [face(0, "ana", 0.5)], voice(-50, 0.45), at(config, 0.5))
    engaged_look(state, [face(0, "ana", 1.0)], None, at(config, 1.0))  # back to Ana
    second = engaged_look(state, [face(0, "ana", 1.1)], voice(-50, 0.45), at(config, 1.1))
    assert first is not None and aim_deg(first) == about(50.0)
    assert second is not None and aim_deg(second) == about(-50.0)


def orient_until_turning(config: AttentionConfig, state: SocialState) -> Look | Wait:
    """A face at 0 deg fixated, then a voice from 120 deg (outside the view) that
    persists: two readings."""
    for k in range(3):
        choose(
            state,
            "faces and voice",
            [face(0, "ana", 0.1 * k)],
            voice(0, 0.1 * k),
            at(config, 0.1 * k + 0.05),
        )
    look: Look | Wait = Wait("")
    for k, t in enumerate((0.4, 0.6)):
        state.voices.add(t, D(120))
        look = choose(
            state,
            "faces and voice",
            [face(0, "ana", t)],
            voice(120, t),
            at(config, t + 0.05, 5 + k),
        )
    return look


def test_orient_turns_to_a_voice_calling_from_outside_the_view() -> None:
    config = AttentionConfig(voice_outside_view="orient")
    look = orient_until_turning(config, SocialState(config))
    assert aim_deg(look) == about(120.0, 3.0)


def test_tuning_the_policy_to_spec_mid_turn_ends_the_turn_at_once() -> None:
    config = AttentionConfig(voice_outside_view="orient")
    state = SocialState(config)
    orient_until_turning(config, state)
    spec = AttentionConfig(voice_outside_view="spec")
    look = choose(
        state, "faces and voice", [face(0, "ana", 0.7)], voice(120, 0.7), at(spec, 0.75, 8)
    )
    assert aim_deg(look) == about(0.0)


def test_a_fixated_face_missing_for_a_moment_keeps_the_fixation() -> None:
    config = AttentionConfig()
    state = SocialState(config)
    commit(state, face(30, "", 1.0), "face", at(config, 1.05))
    within = still_fixated(state, [], None, at(config, 1.0 + FACE_DROPOUT_S - 0.05))
    beyond = still_fixated(state, [], None, at(config, 1.0 + FACE_DROPOUT_S + 0.05))
    assert within is not None and math.degrees(within.angles.yaw) == about(30.0)
    assert beyond is None


def test_a_fixation_stays_put_in_the_room_while_the_base_turns() -> None:
    config = AttentionConfig()
    state = SocialState(config)
    commit(state, face(30, "", 1.0), "face", at(config, 1.05, heading=0.0))
    # the base turned 20 deg left: the person, 30 deg left of the old heading, is now
    # 10 deg left; the message lost them for a moment, so the fixation's place is used
    kept = still_fixated(state, [], None, at(config, 1.2, heading=D(20)))
    assert kept is not None and math.degrees(kept.angles.yaw) == about(10.0)


def test_an_unknown_capture_heading_is_taken_as_the_heading_of_now() -> None:
    # something seen 40 deg left before any pose arrived; the base now faces 60 deg
    seen = HeadAngles(D(40), 0.0)
    world = captured_in_world(seen, None, D(60))
    assert known_heading(None, D(60)) == D(60)
    assert math.degrees(world.yaw) == about(100.0)
    assert math.degrees(rebase(seen, None, D(60)).yaw) == about(40.0)
    # with both known, the base turned 60 deg left since: the thing is 20 deg right now
    assert math.degrees(rebase(seen, 0.0, D(60)).yaw) == about(-20.0)
    assert captured_in_world(seen, 0.0, D(60)) == WorldAngles(D(40), 0.0)


def test_a_walker_relabelled_by_the_tracker_is_still_followed_and_led() -> None:
    # 29 deg/s from -20 deg, seen at 10 Hz as "ana"; then the detector's tracker loses
    # and finds them again as "107": the same person where their track puts them
    config = AttentionConfig()
    state = SocialState(config)
    looks = []
    for k in range(12):
        t = 0.1 * k
        label = "ana" if k < 8 else "107"
        looks.append(
            choose(state, "faces only", [face(-20 + 29 * t, label, t)], None, at(config, t + 0.05))
        )
    assert state.fixation is not None and state.fixation.target.label == "107"
    assert all(isinstance(look, Look) and "pursuing them" in look.why for look in looks[-4:])
    # led to where they are 0.05 s after the image plus the lead, not where they were
    assert aim_deg(looks[-1]) == about(-20 + 29 * (1.1 + 0.05 + LEAD_S), within=1.0)


def test_someone_else_under_a_new_label_elsewhere_is_not_the_walker() -> None:
    config = AttentionConfig()
    state = SocialState(config)
    for k in range(8):
        t = 0.1 * k
        choose(state, "faces only", [face(-20 + 29 * t, "ana", t)], None, at(config, t + 0.05))
    assert relabelled(state, [face(30.0, "107", 0.8)], at(config, 0.85)) is None
    assert relabelled(state, [face(-20 + 29 * 0.8, "107", 0.8)], at(config, 0.85)) is not None


def person(yaw_deg: float, label: str, stamp: float, weight: float) -> Target:
    """A face with the salience the saliency strategy gives it (0.4 at 1.5 m, 0.2 at 4 m;
    a voice in view weighs 1)."""
    return replace(face(yaw_deg, label, stamp), weight=weight)


def three_and_a_voice(
    state: SocialState, config: AttentionConfig, voice_deg: float, t: float, busy: bool
) -> Look | Wait:
    """Ana at +30, Ben at 0, Cid at -30 deg, 1.5 m away, and a voice heard from
    ``voice_deg`` (in view: on the saliency map), at time ``t``."""
    faces = [person(30, "ana", t, 0.4), person(0, "ben", t, 0.4), person(-30, "cid", t, 0.4)]
    heard = voice(voice_deg, t)
    moment = Moment(config, t + 0.05, 1, 0.0, busy)
    return choose(state, "faces and voice", [*faces, heard], heard, moment)


def test_a_gaze_shift_to_a_speaker_is_not_turned_back_by_a_stray_voice_reading() -> None:
    """Ben speaks and the head sets off to him; a reading 32 deg off his voice (a
    localiser good to +-10 deg) names Ana the speaker. Mid-shift that is not clearly
    better (the same salience: a speaker's face); once the head is still, it is."""
    config = AttentionConfig()
    for busy, expected in ((True, 0.0), (False, 30.0)):
        state = SocialState(config)
        three_and_a_voice(state, config, 0.0, 0.0, False)
        started = three_and_a_voice(state, config, 0.0, 0.1, False)
        assert aim_deg(started) == about(0.0)  # Ben speaks: to him
        stray = three_and_a_voice(state, config, 32.0, 0.2, busy)
        assert aim_deg(stray) == about(expected), f"head moving: {busy}"


def test_a_gaze_shift_gives_way_to_a_choice_clearly_more_salient() -> None:
    """The shift is to Ben, 4 m away (a weak face, nobody speaking); Ana, as far, starts
    to speak: her voice (1) is clearly more salient than his face (0.2), and the head
    turns to her at once, moving or not."""
    config = AttentionConfig()
    state = SocialState(config)
    for t in (0.0, 0.1):
        faces = [person(0, "ben", t, 0.25), person(35, "ana", t, 0.2)]
        started = choose(state, "faces only", faces, None, Moment(config, t + 0.05, 1, 0.0))
    assert aim_deg(started) == about(0.0)  # Ben, the nearer of the two
    faces = [person(0, "ben", 0.2, 0.25), person(35, "ana", 0.2, 0.2)]
    heard = voice(35.0, 0.2)  # beyond twice voiceFaceMatch: it calls
    moment = Moment(config, 0.25, 1, 0.0, True)
    look = choose(state, "faces and voice", [*faces, heard], heard, moment)
    assert aim_deg(look) == about(35.0)


def test_a_lone_walker_is_followed_past_the_fixation_time_not_held_by_the_shift() -> None:
    """Ana walks at 29 deg/s from -30 deg, alone, and the head is on the move all along
    (following her). Her fixation ends after socialFixationTime (2 s) and she is chosen
    again: the same person, walked on 58 deg from where the shift to her began. She is
    followed and led, never "committed to the gaze shift" (on 9793e66 she was: the
    commitment read her as another target than the shift's)."""
    config = AttentionConfig()
    state = SocialState(config)
    looks = []
    for k in range(30):
        t = 0.1 * k
        moment = Moment(config, t + 0.05, k, 0.0, k > 0)
        looks.append(choose(state, "faces only", [face(-30 + 29 * t, "ana", t)], None, moment))
    late = looks[22:]  # after the fixation's 2 s
    assert not any("committed" in look.why for look in late if isinstance(look, Look))
    assert all(isinstance(look, Look) and "pursuing them" in look.why for look in late)
    assert aim_deg(looks[-1]) == about(-30 + 29 * (2.9 + 0.05 + LEAD_S), within=1.0)


def test_a_walker_whose_fixation_ended_unseen_keeps_their_track() -> None:
    # 29 deg/s from -20 deg, seen at 10 Hz; the fixation ends while the detector misses
    # them (nothing fixated), and they are seen again 0.3 s later where their walk has
    # taken them: the same person, whose track still knows their speed
    config = AttentionConfig()
    state = SocialState(config)
    for k in range(8):
        t = 0.1 * k
        choose(state, "faces only", [face(-20 + 29 * t, "ana", t)], None, at(config, t + 0.05))
    assert state.track.pursuit_rate() is not None
    state.fixation = None  # as NothingToAttend leaves it when a fixation is over
    t = 1.0
    look = choose(state, "faces only", [face(-20 + 29 * t, "ana", t)], None, at(config, t + 0.05))
    assert isinstance(look, Look) and look.rate is not None, look
    assert math.degrees(look.rate.yaw) == about(29.0, within=2.0)
    # someone else, far from where the track puts the walker, is not them: a newcomer,
    # whose first message waits for a second to confirm them
    state.fixation = None
    look = choose(state, "faces only", [face(40.0, "ben", 1.1)], None, at(config, 1.15))
    assert isinstance(look, Wait), look
