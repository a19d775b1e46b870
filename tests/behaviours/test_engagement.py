"""Engagement modes (as NAOqi's ALBasicAwareness has them) and voices from outside the
view: who the robot stays with, glances at, or turns to."""

from __future__ import annotations

import dataclasses
import math

from attention_bt.model.config import AttentionConfig

from .rig import Rig, deg

BASE = AttentionConfig()


def on(rig: Rig, yaw_deg: float, within: float = 5.0) -> bool:
    return abs(deg(rig.head().yaw) - yaw_deg) < within


def engaged_social(mode: str, **more: object) -> Rig:
    config = dataclasses.replace(BASE, engagement_mode=mode, **more)  # type: ignore[arg-type]
    rig = Rig.attention(config)
    rig.world.add_person(0.0, depth=1.2, label="ana")  # near: engaged with first
    rig.request("social")
    rig.tick(20)
    assert on(rig, 0.0)
    return rig


def test_fully_engaged_stays_with_the_engaged_person_while_others_talk() -> None:
    rig = engaged_social("full")
    rig.world.add_person(25.0, depth=2.5, label="ben")
    rig.world.add_person(-25.0, depth=2.5, label="cai")
    samples = []
    for k in range(200):  # ten seconds, the two others talking in turn
        rig.world.speak_from(25.0 if (k // 40) % 2 == 0 else -25.0)
        rig.tick()
        samples.append(on(rig, 0.0))
    assert sum(samples) / len(samples) >= 0.95
    assert rig.read("social_state").engaged.label == "ana"


def test_fully_engaged_keeps_the_person_when_the_face_tracker_relabels_them() -> None:
    # the tracker loses ana for a moment and finds her again as a new track ("ana-2"),
    # at the same place, while ben talks: the engagement moves to the new label
    rig = engaged_social("full", engagement_lost_s=1.0)
    ana = rig.world.people[0]
    rig.world.add_person(25.0, depth=2.5, label="ben")
    rig.world.speak_from(25.0)
    ana.visible = False
    rig.tick(4)
    ana.visible, ana.label = True, "ana-2"
    samples = []
    for _ in range(80):  # four seconds: longer than she may be lost
        rig.world.speak_from(25.0)
        rig.tick()
        samples.append(on(rig, 0.0))
    assert all(samples), "stays with her under her new label"
    assert rig.read("social_state").engaged.label == "ana-2"


def test_fully_engaged_lets_go_once_the_person_is_lost() -> None:
    rig = engaged_social("full", engagement_lost_s=1.0)
    ana = rig.world.people[0]
    rig.world.add_person(25.0, depth=1.5, label="ben")
    ana.visible = False
    rig.tick(10)
    assert on(rig, 0.0), "it waits where she was"
    rig.tick(40)  # lost after 1 s: ben is attended
    assert on(rig, 25.0)
    assert rig.read("social_state").engaged.label == "ben"


def test_semi_engaged_glances_at_each_new_voice_and_comes_back_within_2_s() -> None:
    rig = engaged_social("semi")
    rig.world.add_person(30.0, depth=2.5, label="ben")
    returns = []
    for start in (0, 100):  # two voices, five seconds apart
        rig.tick(start and 60)
        rig.world.speak_from(30.0)
        glanced = back = None
        for k in range(60):
            rig.tick()
            if k >= 10:
                rig.world.speak_from(None)  # a short call
            if glanced is None and on(rig, 30.0):
                glanced = k
            if glanced is not None and back is None and on(rig, 0.0, within=3.0):
                back = k
        assert glanced is not None, "no glance at the new voice"
        assert back is not None, "never came back"
        returns.append(back * 0.05)
    assert max(returns) <= 2.0


def test_a_glance_begun_at_a_stray_reading_moves_to_the_speakers_face() -> None:
    # ben speaks at +25 deg; the first reading puts him at +45 (a localiser's 2 sigma),
    # 20 deg off: no face there, the glance starts toward the voice; the next readings
    # are on him, and the glance ends on his face
    rig = engaged_social("semi", glance_s=1.0)
    rig.world.add_person(25.0, depth=2.5, label="ben")
    rig.tick(10)
    rig.world.speak_from(45.0)
    rig.tick(2)
    rig.world.speak_from(25.0)
    furthest = 0.0
    for _ in range(16):  # the rest of the glance
        rig.tick()
        furthest = max(furthest, deg(rig.head().yaw))
    assert furthest < 35.0, "the glance went on to where the stray reading was"
    assert on(rig, 25.0, within=4.0), "the glance did not end on his face"


def test_unengaged_follows_the_specification() -> None:
    rig = engaged_social("unengaged")
    assert rig.read("social_state").engaged is None


def orienting(policy: str) -> Rig:
    config = dataclasses.replace(BASE, voice_outside_view=policy)
    rig = Rig.attention(config)
    rig.world.add_person(0.0, depth=1.5, label="ana")
    rig.request("social")
    rig.tick(20)
    return rig


def test_the_orient_policy_turns_to_a_voice_from_outside_the_view_within_a_second() -> None:
    rig = orienting("orient")
    rig.world.add_person(100.0, depth=1.5, label="dan")  # behind the camera's view
    rig.world.speak_from(100.0)
    turned = rig.tick_until(lambda: on(rig, 100.0, within=10.0), limit=40, what="a turn")
    assert turned * 0.05 <= 1.0 + 0.2  # the voice arrives 0.1 s late; the move is 100 deg


def test_the_spec_policy_ignores_a_voice_from_outside_the_view_while_faces_are_seen() -> None:
    rig = orienting("spec")
    rig.world.add_person(100.0, depth=1.5, label="dan")
    rig.world.speak_from(100.0)
    rig.tick(60)
    assert on(rig, 0.0)


def test_a_single_reading_does_not_make_a_voice_for_the_orient_policy() -> None:
    rig = orienting("orient")
    rig.world.speak_from(100.0)
    rig.tick()  # one reading, then silence: a door slamming
    rig.world.speak_from(None)
    rig.tick(40)
    assert on(rig, 0.0)
    assert math.isfinite(rig.head().yaw)


def test_semi_engaged_glances_at_a_second_voice_that_starts_within_a_second() -> None:
    """ben calls from +30 deg; half a second later, before a second of silence could
    have ended his voice, cai answers from -30: each is a new voice, each gets a glance
    (one onset for all directions used to swallow cai's)."""
    rig = engaged_social("semi")
    rig.world.add_person(30.0, depth=2.5, label="ben")
    rig.world.add_person(-30.0, depth=2.5, label="cai")
    rig.tick(20)
    at_ben = at_cai = False
    for k in range(80):  # ben 0.5 s, then cai 1.5 s, then silence
        rig.world.speak_from(30.0 if k < 10 else -30.0 if k < 40 else None)
        rig.tick()
        at_ben = at_ben or on(rig, 30.0)
        at_cai = at_cai or on(rig, -30.0)
    assert at_ben, "no glance at ben's voice"
    assert at_cai, "no glance at cai's voice, begun 0.5 s after ben's"
    assert on(rig, 0.0, within=3.0), "not back with ana"
