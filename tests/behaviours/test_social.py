"""Social mode, case by case, under both strategies (saliency and random)."""

from __future__ import annotations

import dataclasses
import math
import random

import py_trees
import pytest

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles

from .rig import Rig, deg, rad

SALIENCY = AttentionConfig(social_attention_mode="saliency")
RANDOM = AttentionConfig(social_attention_mode="random")


def social(config: AttentionConfig = SALIENCY, seed: int = 0) -> Rig:
    rig = Rig.attention(config, rng=random.Random(seed))
    rig.request("social")
    return rig


def choice(rig: Rig) -> str:
    """What the social selector said this tick (whichever case ran)."""
    return str(rig.read("goal").reason) if rig.read("goal", None) else ""


PARALLAX_DEG = 0.5
"""How far the head may settle from the angles that centre a face: the controller
places each face in space through the head's kinematics (the camera sits 0.18 m from
the pivot; adding pixel angles to the head's would leave a face 1 m away and 20 deg
aside 1.7 deg off), so what is left is rounding and the arrival tolerance's approach."""


def looking_at(rig: Rig, yaw_deg: float, pitch_deg: float = 0.0) -> bool:
    head = rig.head()
    return (
        abs(deg(head.yaw) - yaw_deg) < PARALLAX_DEG
        and abs(deg(head.pitch) - pitch_deg) < PARALLAX_DEG
    )


# ----------------------------------------------------------------------------------
# saliency
# ----------------------------------------------------------------------------------


def test_saliency_the_closer_face_wins() -> None:
    rig = social()
    rig.world.add_person(-20.0, depth=2.5)
    rig.world.add_person(15.0, pitch_deg=-5.0, depth=1.0)
    rig.tick_confirmed()
    said = rig.node("Choose: faces only").feedback_message
    assert said.startswith("2 faces; face 2 at 0.9") or said.startswith("2 faces; face 2 at 1.0")
    assert said.endswith(": weight 0.50 wins")  # 1 / (1 + 1 m)
    near = rad(PARALLAX_DEG)
    goal = rig.goal_angles()
    assert goal is not None
    assert goal.yaw == pytest.approx(rad(15.0), abs=near)
    assert goal.pitch == pytest.approx(rad(-5.0), abs=near)
    rig.tick(20)
    assert looking_at(rig, 15.0, -5.0)


def test_saliency_an_in_view_voice_wins_over_faces() -> None:
    rig = social()
    rig.world.add_person(-20.0, depth=1.0)
    rig.world.speak_from(25.0)  # nobody visible there
    rig.tick_confirmed()
    assert choice(rig) == "1 face; voice at +25 deg, in view: weight 1.00 wins"
    rig.tick(20)
    assert looking_at(rig, 25.0)


def test_saliency_an_in_view_voice_looks_at_the_speakers_face() -> None:
    rig = social()
    rig.world.add_person(-20.0, depth=1.0)
    rig.world.add_person(18.0, pitch_deg=-6.0, depth=2.5, label="speaker")
    rig.world.speak_from(25.0)  # 7 deg from the speaker: within voiceFaceMatch (15)
    rig.tick_confirmed()
    assert choice(rig) == (
        "2 faces; voice at +25 deg, in view: weight 1.00 wins; face 2 is speaking"
    )
    rig.tick(20)
    assert looking_at(rig, 18.0, -6.0)


def test_saliency_an_out_of_view_voice_is_ignored_while_faces_are_visible() -> None:
    rig = social()
    rig.world.add_person(10.0, depth=1.5)
    rig.world.speak_from(120.0)
    rig.tick(30)
    assert rig.node("Faces and voice").status.name == "SUCCESS"
    assert looking_at(rig, 10.0)
    assert rig.commands("rotate") == []
    assert all(abs(deg(t.yaw) - 10.0) < 1.0 for t in _targets(rig))


def test_saliency_an_out_of_view_voice_does_not_break_the_fixation() -> None:
    rig = social()
    rig.world.add_person(-15.0, depth=1.5)
    rig.world.add_person(15.0, depth=1.5)  # equally salient: habituation would alternate
    rig.world.speak_from(120.0)
    fixation_ticks = int(SALIENCY.social_fixation_s / 0.05)
    rig.tick(fixation_ticks - 2)
    assert len(rig.commands("send")) == 1, "the head should stay with one person"
    assert "staying with face 1" in choice(rig)


def test_saliency_an_out_of_view_voice_is_attended_when_no_face_is_visible() -> None:
    rig = social()
    rig.world.speak_from(100.0)
    rig.tick()
    assert rig.node("Choose: voice only").feedback_message == (
        "no face in view; turning to the voice at +100 deg"
    )
    goal = rig.goal_angles()
    assert goal is not None
    assert deg(goal.yaw) == pytest.approx(100.0)
    [first] = rig.commands("send")
    assert first.trajectory is not None
    assert deg(first.trajectory.target.yaw) == pytest.approx(100.0)


def test_social_with_nothing_to_attend_issues_no_command() -> None:
    rig = social()
    rig.tick(40)
    assert rig.log == []
    assert rig.node("Nothing: stay still").feedback_message == (
        "no faces and no voice: the head stays still"
    )
    assert rig.read("goal") is None
    assert rig.status_pair() == ("social", 1)


def test_saliency_turns_to_a_voice_from_elsewhere_in_view() -> None:
    rig = social()
    rig.world.add_person(-20.0, depth=1.0)
    rig.tick_until(lambda: looking_at(rig, -20.0), limit=40, what="looking at the face")
    rig.world.speak_from(5.0)  # someone calls from inside the view, no face there
    rig.tick_perceived()
    assert "voice at" in choice(rig)
    rig.tick(20)
    assert looking_at(rig, 5.0)


# ----------------------------------------------------------------------------------
# random
# ----------------------------------------------------------------------------------


def random_picks(seed: int, fixations: int = 10) -> list[float]:
    """The faces (yaw, deg) random mode picks over about ``fixations`` fixations, three
    people in view, its generator seeded with ``seed``: each new choice's goal, read
    against where the people stand (not against the generator's calls)."""
    py_trees.blackboard.Blackboard.clear()  # one tree at a time: each run its own
    rig = social(RANDOM, seed)
    yaws = (-12.0, 0.0, 12.0)  # all three stay in view wherever it looks
    for yaw, depth in zip(yaws, (3.0, 1.0, 2.0), strict=True):
        rig.world.add_person(yaw, depth=depth)
    picked: list[float] = []
    for _ in range(int(fixations * RANDOM.social_fixation_s / 0.05)):
        rig.tick()
        if "picked at random" in choice(rig):  # a new choice, not "staying with"
            goal = rig.goal_angles()
            assert goal is not None
            nearest = min(yaws, key=lambda y: abs(deg(goal.yaw) - y))
            assert deg(goal.yaw) == pytest.approx(nearest, abs=PARALLAX_DEG), "not on a face"
            picked.append(nearest)
    return picked


def test_random_picks_a_random_face_reproducibly_from_the_seeded_generator() -> None:
    picked = random_picks(11)
    assert 9 <= len(picked) <= 11, "one choice per fixation"
    assert random_picks(11) == picked, "the same seed, the same faces"
    others = [random_picks(seed) for seed in (1, 2, 3)]
    assert any(run != picked for run in others), "the seed makes no difference"
    everyone = [yaw for run in [picked, *others] for yaw in run]
    counts = [everyone.count(y) for y in (-12.0, 0.0, 12.0)]
    # ~40 choices among three, uniform: about 13 each; each face picked, none mostly
    assert min(counts) >= 4 and max(counts) <= 0.6 * len(everyone), counts


def test_random_attends_the_voice_on_every_twentieth_tick() -> None:
    every = RANDOM.random_voice_every
    rig = social(RANDOM, seed=3)
    rig.world.add_person(-20.0, depth=1.0)
    rig.world.add_person(-5.0, depth=1.0)
    rig.world.speak_from(25.0)  # in view, 30 deg from the nearest face: nobody's voice
    voice_ticks = []
    for tick in range(1, 3 * every + 1):
        rig.tick()
        assert rig.read("tick") == tick
        if choice(rig).startswith(f"tick {tick} is a voice tick"):
            voice_ticks.append(tick)
        if tick < every:
            assert "voice" not in choice(rig), f"tick {tick}: {choice(rig)}"
    assert voice_ticks == [every, 2 * every, 3 * every]


def test_random_stays_with_its_face_between_voice_ticks() -> None:
    rig = social(RANDOM, seed=5)
    rig.world.add_person(-20.0, depth=1.0)
    rig.world.add_person(0.0, depth=1.0)
    rig.world.add_person(20.0, depth=1.0)
    rig.world.speak_from(-100.0)  # a voice outside the view, never in the face map
    rig.tick(RANDOM.random_voice_every - 1)
    assert len(rig.commands("send")) == 1, "no new random face every tick"


# ----------------------------------------------------------------------------------
# engagement status
# ----------------------------------------------------------------------------------


def test_social_status_is_2_while_a_person_is_within_the_engaged_distance() -> None:
    rig = social()
    person = rig.world.add_person(0.0, depth=SALIENCY.social_engaged_distance_m - 0.5)
    rig.tick()
    assert rig.status_pair() == ("social", 2)
    assert rig.node("Report engagement").feedback_message == (
        "social/2: engaged with face 1 at 2.5 m"
    )
    person.depth = SALIENCY.social_engaged_distance_m + 1.0
    rig.tick_perceived()
    assert rig.status_pair() == ("social", 1)
    assert rig.node("Report engagement").feedback_message == "social/1: nobody within 3.0 m"


def test_social_status_counts_an_unknown_depth_at_the_assumed_depth() -> None:
    far = dataclasses.replace(SALIENCY, unknown_depth_m=5.0)
    rig = social(far)
    rig.world.add_person(0.0, depth=0.0)
    rig.tick()
    assert rig.status_pair() == ("social", 1)


def test_social_status_is_1_when_the_person_leaves() -> None:
    rig = social()
    person = rig.world.add_person(0.0, depth=1.0)
    rig.tick(5)
    assert rig.status_pair() == ("social", 2)
    person.visible = False
    rig.tick_perceived()
    assert rig.status_pair() == ("social", 1)


def _targets(rig: Rig) -> list[HeadAngles]:
    return [c.trajectory.target for c in rig.commands("send") if c.trajectory is not None]


def test_a_voice_heard_while_a_face_is_in_view_is_placed_with_its_own_head_pose() -> None:
    """The voice was heard with the head at yaw 0.5 rad (28.6 deg), the face's image
    taken at 0.3 rad: the voice at +10 deg from the head then is at 38.6 deg, and that
    is where the robot turns (not 10 deg from the face frame's head, 27.2 deg)."""
    from attention_bt.behaviours.social import ChooseSocialTarget
    from attention_bt.model.geometry import Pose2D
    from attention_bt.model.percepts import Face, FaceFrame, VoiceReading
    from attention_bt.model.social_state import SocialState

    rig = Rig(SALIENCY)
    choose = rig.single(ChooseSocialTarget(SALIENCY, "faces and voice"), inputs=False)
    camera = SALIENCY.camera_spec()
    centre = Face(1, camera.width / 2, camera.height / 2, 2.0, False, "")
    rig.write("joints", HeadAngles(0.4, 0.0))
    rig.write("pose", Pose2D(0.0, 0.0, 0.0))
    rig.write("social_state", SocialState(SALIENCY))
    # the face was in the message before too (a face is chosen on its second)
    rig.write("faces", FaceFrame((centre,), -0.1, HeadAngles(0.3, 0.0), 0.0))
    rig.write("voice", VoiceReading(math.radians(10.0), -0.1, HeadAngles(0.5, 0.0), 0.0))
    rig.write("tick", 1)
    rig.tick()
    rig.write("faces", FaceFrame((centre,), 0.0, HeadAngles(0.3, 0.0), 0.0))
    rig.write("voice", VoiceReading(math.radians(10.0), 0.0, HeadAngles(0.5, 0.0), 0.0))
    rig.write("tick", 2)
    rig.tick()
    assert "voice" in choose.feedback_message and "wins" in choose.feedback_message
    goal = rig.goal_angles()
    assert goal is not None
    assert deg(goal.yaw) == pytest.approx(math.degrees(0.5) + 10.0, abs=1e-6)


def test_habituation_stays_with_the_place_in_the_room_when_the_base_turns() -> None:
    """Two people equally salient: after looking at one, habituation sends the robot
    to the other. It must do so even when the base has turned meanwhile: the memory
    is kept in the room (odometry frame), not in the turning body's."""
    rig = social()
    rig.world.add_person(-12.0, depth=1.5)
    rig.world.add_person(12.0, depth=1.5)
    rig.tick_until(lambda: rig.goal_angles() is not None, limit=20, what="a first choice")
    first = rig.world.looking(rig.goal_angles()).yaw  # its direction in the room
    rig.robot.base.model.command(math.radians(20.0))  # somebody turns the base
    fixation = int(SALIENCY.social_fixation_s / 0.05) + 40
    rig.tick(fixation)
    assert rig.world.base_heading() == pytest.approx(math.radians(20.0), abs=1e-3)
    second = rig.world.looking(rig.goal_angles()).yaw
    assert abs(math.degrees(second - first)) > 15.0, "went back to the habituated person"


def walking_past(rig: Rig) -> None:
    """Someone 2 m ahead walks from 1.2 m on the right to 1.2 m on the left at 1 m/s
    (about 29 deg/s as they pass in front), looking at the robot."""
    rig.world.add_walker([(0.0, 2.0, -1.2), (2.4, 2.0, 1.2)])


def test_social_follows_a_person_walking_past_within_5_degrees() -> None:
    rig = social()
    walking_past(rig)
    lags = []
    for _ in range(48):  # 2.4 s: the whole walk
        rig.tick()
        t = rig.robot.clock.now()
        [view] = rig.world.walker_views(rig.head())
        if 0.8 <= t <= 2.2:  # once it has caught up, while they walk on
            lags.append(abs(deg(view.dyaw)))
    assert max(lags) <= 5.0, f"the head lags {max(lags):.1f} deg behind"


def test_social_pursuit_has_no_stop_and_go() -> None:
    rig = social()
    walking_past(rig)
    yaws = []
    for _ in range(48):
        rig.tick()
        if 0.8 <= rig.robot.clock.now() <= 2.2:
            yaws.append(deg(rig.head().yaw))
    speeds = [(b - a) / 0.05 for a, b in zip(yaws, yaws[1:], strict=False)]
    assert min(speeds) > 10.0, f"the head stopped (or turned back) on the way: {speeds}"
