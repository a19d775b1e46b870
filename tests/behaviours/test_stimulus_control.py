"""Stimulus control in scanning: ``saliencyStimulus`` and ``motionStimulus`` switched off
(and on again) at run time, judged from what scanning chooses and says."""

from __future__ import annotations

import math

from py_trees.common import Status

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles

from .rig import Panorama, Rig, rad
from .test_live_tuning import tuned
from .test_scanning import apart, off_axis, picks, spots, still_disc_away_from_the_gaze

LAMPS = [HeadAngles(rad(y), rad(p)) for y in range(-30, 31, 10) for p in (-14, -4)]
FACE = HeadAngles(rad(15.0), rad(-9.0))  # between the lamps


def fallback_options(config: AttentionConfig) -> list[HeadAngles]:
    """Where scanning looks round its range: both edges and the centre, mid-pitch."""
    pitch = (config.scan_pitch_min + config.scan_pitch_max) / 2
    return [HeadAngles(y, pitch) for y in (-config.scan_yaw_limit, 0.0, config.scan_yaw_limit)]


def choices(rig: Rig, ticks: int) -> list[tuple[HeadAngles, str]]:
    """Tick; each goal the selector chooses and its reason."""
    return [(goal, why) for _, goal, why in picks(rig, ticks)]


def scanning(config: AttentionConfig, panorama: Panorama) -> Rig:
    rig = Rig.attention(config)
    rig.world.show(panorama)
    rig.request("scanning")
    return rig


# --- saliencyStimulus ------------------------------------------------------------------


def test_without_saliency_scanning_looks_at_the_face_and_never_at_a_lamp() -> None:
    config = AttentionConfig(saliency_stimulus=False)
    rig = scanning(config, spots())
    rig.world.add_person(math.degrees(FACE.yaw), math.degrees(FACE.pitch), depth=2.0)
    picked = choices(rig, 200)
    update = rig.node("Update saliency")
    assert "mapped without saliency (switched off), 1 faces raised" in update.feedback_message
    goal, why = picked[0]
    assert apart(goal, FACE) < rad(2.0), why
    assert why.startswith("faces and motion only (saliency switched off): salience 0.50")
    looked_round = fallback_options(config)
    for goal, why in picked:
        on_face = apart(goal, FACE) < rad(2.5)
        round_the_range = min(apart(goal, o) for o in looked_round) < 1e-6
        assert on_face or round_the_range, why
        if round_the_range:  # the face habituated: nothing else may draw the eye
            assert why.startswith(
                "saliency switched off and no face or motion in view: looking round the range"
            ), why
        assert min(apart(goal, lamp) for lamp in LAMPS) > rad(3.0) or on_face, why


def test_without_saliency_and_nothing_else_in_view_scanning_looks_round_its_range() -> None:
    config = AttentionConfig(saliency_stimulus=False)
    rig = scanning(config, spots())
    picked = choices(rig, 160)  # 8 s
    assert len(picked) >= 3
    looked_round = fallback_options(config)
    for goal, why in picked:
        assert min(apart(goal, o) for o in looked_round) < 1e-6, why
        assert why.startswith(
            "saliency switched off and no face or motion in view: looking round the range, "
            "turning to yaw "
        ), why
    # it does look round: both edges of the range, not one place
    assert {round(math.degrees(g.yaw)) for g, _ in picked} >= {-33, 33}


def test_saliency_switched_off_and_on_while_scanning_takes_effect_at_once() -> None:
    config = AttentionConfig()
    rig = scanning(config, spots())
    before = choices(rig, 60)
    assert before and all(why.startswith("salience ") for _, why in before)
    tuned(config, saliencyStimulus=False)
    rig.tick()
    update = rig.node("Update saliency")
    assert "mapped without saliency (switched off)" in update.feedback_message
    off = choices(rig, 100)
    assert off, "scanning went on"
    for goal, why in off:
        assert why.startswith("saliency switched off and no face or motion in view"), why
        assert min(apart(goal, lamp) for lamp in LAMPS) > rad(3.0), why
    tuned(config, saliencyStimulus=True)
    rig.tick()
    assert update.feedback_message.startswith("frame ")
    assert "without saliency" not in update.feedback_message
    on = choices(rig, 100)
    assert on and all(why.startswith("salience ") for _, why in on)
    assert all(min(apart(goal, lamp) for lamp in LAMPS) < rad(2.5) for goal, _ in on)


def test_with_saliency_faces_and_motion_all_off_the_head_stays_where_it_is() -> None:
    config = AttentionConfig(saliency_stimulus=False, face_stimulus=False, motion_stimulus=False)
    rig = scanning(config, spots())
    rig.world.add_person(math.degrees(FACE.yaw), math.degrees(FACE.pitch), depth=2.0)
    rig.tick(40)
    select = rig.node("Select scan target")
    assert select.status == Status.FAILURE
    assert select.feedback_message == (
        "saliency, faces and motion all switched off: nothing to look for, "
        "the head stays where it is"
    )
    assert rig.read("goal") is None
    assert rig.commands("send") == []
    assert rig.node("Scan").status == Status.RUNNING  # scanning waits; it does not end
    tuned(config, faceStimulus=True)  # faces on again: the next tick looks at the face
    rig.tick_perceived()
    goal = rig.goal_angles()
    assert goal is not None and apart(goal, FACE) < rad(2.0), select.feedback_message


# --- motionStimulus --------------------------------------------------------------------


def test_without_saliency_a_moving_thing_is_what_scanning_looks_at() -> None:
    rig = scanning(
        AttentionConfig(saliency_stimulus=False), Panorama(AttentionConfig().camera_spec())
    )
    oid = rig.world.add_object(-20.0, -9.0)
    rig.tick(20)
    rig.world.move_object(oid, 10.0, -9.0, 2.0)
    start = rig.robot.clock.now()
    picked = choices(rig, 20)  # a second
    moving = [why for _, why in picked if why.startswith("motion at pixel")]
    assert moving, picked
    assert rig.robot.clock.now() - start <= 1.0 + 1e-9
    rig.tick_until(lambda: off_axis(rig, oid) < rad(8.0), limit=20, what="the gaze on the disc")


def moving_disc_run(
    config: AttentionConfig, switch_on: bool = False
) -> tuple[Rig, list[str], list[str]]:
    """Scanning the lamps while a disc sets off, away from the gaze (motion switched on
    the tick before, with ``switch_on``): the reasons of the choices made in the 2 s of
    its move, and what Update saliency said meanwhile."""
    rig = scanning(config, spots())
    oid = still_disc_away_from_the_gaze(rig)
    away = -30.0 if rig.world.looking().yaw > 0.0 else 30.0
    if switch_on:
        tuned(config, motionStimulus=True)
    rig.world.move_object(oid, away, -9.0, 2.0)
    update = rig.node("Update saliency")
    said: list[str] = []
    reasons: list[str] = []
    for _ in range(40):
        reasons += [why for _, why in choices(rig, 1)]
        assert update.status == Status.SUCCESS or config.motion_stimulus, update.feedback_message
        said.append(update.feedback_message)
    return rig, reasons, said


def test_with_motion_off_a_moving_thing_neither_interrupts_nor_draws_a_fixation() -> None:
    rig, reasons, said = moving_disc_run(AttentionConfig(motion_stimulus=False))
    assert reasons, "scanning went on"
    assert not any(why.startswith("motion at pixel") for why in reasons), reasons
    mapped = [s for s in said if "mapped" in s]
    assert mapped and all(s.endswith("; motion switched off") for s in mapped), mapped
    assert rig.read("motion") is None


def test_motion_switched_on_while_scanning_draws_a_fixation_again() -> None:
    _, reasons, said = moving_disc_run(AttentionConfig(motion_stimulus=False), switch_on=True)
    assert not any(s.endswith("; motion switched off") for s in said), said
    assert any(why.startswith("motion at pixel") for why in reasons), reasons
