"""Checks answer at once, SUCCESS or FAILURE, say why, and never command anything."""

from __future__ import annotations

import dataclasses

from py_trees.common import Status

from attention_bt.behaviours.checks import (
    CheckFacesVisible,
    CheckModeIs,
    CheckMutualGaze,
    CheckVoiceHeard,
)
from attention_bt.model.config import AttentionConfig
from attention_bt.model.modes import ModeRequest

from .rig import Rig, status_of

CONFIG = AttentionConfig()


def test_faces_visible_succeeds_with_the_face_count() -> None:
    rig = Rig()
    rig.world.add_person(10.0)
    rig.world.add_person(-10.0)
    check = rig.single(CheckFacesVisible())
    rig.tick_perceived()
    assert check.status == Status.SUCCESS
    assert check.feedback_message == "2 faces in view"
    assert rig.log == []


def test_faces_visible_fails_on_an_empty_detector_message() -> None:
    rig = Rig()
    check = rig.single(CheckFacesVisible())
    rig.tick_perceived()
    assert check.status == Status.FAILURE
    assert check.feedback_message == "no faces in view"


def test_faces_visible_fails_when_the_detector_is_silent() -> None:
    rig = Rig()
    rig.world.add_person(0.0)
    rig.world.detector_on = False
    check = rig.single(CheckFacesVisible())
    rig.tick_perceived()
    assert check.status == Status.FAILURE
    assert check.feedback_message == "no fresh face message"


def test_faces_visible_fails_once_the_last_message_is_stale() -> None:
    rig = Rig()
    rig.world.add_person(0.0)
    check = rig.single(CheckFacesVisible())
    rig.tick_perceived()
    assert check.status == Status.SUCCESS
    rig.scripted = True  # the detector stops publishing; its last message ages
    rig.tick(int(CONFIG.staleness_s / 0.05) + 2)
    assert status_of(check) == Status.FAILURE
    assert check.feedback_message == "no fresh face message"


def test_voice_heard_gives_its_direction() -> None:
    rig = Rig()
    rig.world.speak_from(-30.0)
    check = rig.single(CheckVoiceHeard())
    rig.tick_perceived()
    assert check.status == Status.SUCCESS
    assert check.feedback_message == "voice at -30 deg"


def test_voice_heard_fails_in_silence() -> None:
    rig = Rig()
    check = rig.single(CheckVoiceHeard())
    rig.tick_perceived()
    assert check.status == Status.FAILURE
    assert check.feedback_message == "no voice heard recently"


def test_voice_in_view_accepts_a_voice_inside_the_field_of_view() -> None:
    rig = Rig()
    hfov = CONFIG.camera_spec().hfov
    rig.world.speak_from(20.0)
    check = rig.single(CheckVoiceHeard(in_view_of=hfov))
    rig.tick_perceived()
    assert check.status == Status.SUCCESS
    assert check.feedback_message == "voice at +20 deg"


def test_voice_in_view_refuses_a_voice_from_behind() -> None:
    rig = Rig()
    hfov = CONFIG.camera_spec().hfov
    rig.world.speak_from(120.0)
    check = rig.single(CheckVoiceHeard(in_view_of=hfov))
    rig.tick_perceived()
    assert check.status == Status.FAILURE
    assert check.feedback_message == "voice at +120 deg is outside the view"


def test_mutual_gaze_within_the_engagement_distance() -> None:
    rig = Rig()
    rig.world.add_person(5.0, depth=3.0, mutual_gaze=True)  # too far
    rig.world.add_person(-5.0, depth=1.2, mutual_gaze=True)
    check = rig.single(CheckMutualGaze(CONFIG))
    rig.tick_perceived()
    assert check.status == Status.SUCCESS
    assert check.feedback_message == "mutual gaze with face 2 at 1.2 m"


def test_mutual_gaze_beyond_the_engagement_distance_does_not_count() -> None:
    rig = Rig()
    rig.world.add_person(0.0, depth=2.5, mutual_gaze=True)
    check = rig.single(CheckMutualGaze(CONFIG))
    rig.tick_perceived()
    assert check.status == Status.FAILURE
    assert check.feedback_message == "mutual gaze only beyond 2.0 m"


def test_mutual_gaze_needs_a_face_looking_back() -> None:
    rig = Rig()
    rig.world.add_person(0.0, depth=1.0, mutual_gaze=False)
    check = rig.single(CheckMutualGaze(CONFIG))
    rig.tick_perceived()
    assert check.status == Status.FAILURE
    assert check.feedback_message == "no mutual gaze"


def test_mutual_gaze_of_unknown_depth_counts_at_the_assumed_depth() -> None:
    rig = Rig()
    rig.world.add_person(0.0, depth=0.0, mutual_gaze=True)
    assumed = dataclasses.replace(CONFIG, engagement_distance_m=2.0, unknown_depth_m=2.0)
    at_limit = CheckMutualGaze(assumed, name="assumed 2 m")
    rig.single(at_limit)
    rig.tick_perceived()
    assert at_limit.status == Status.SUCCESS
    assert at_limit.feedback_message == "mutual gaze with face 1 at 2.0 m"


def test_mutual_gaze_of_unknown_depth_assumed_too_far_does_not_count() -> None:
    config = dataclasses.replace(CONFIG, unknown_depth_m=3.0)
    rig = Rig(config)
    rig.world.add_person(0.0, depth=0.0, mutual_gaze=True)
    check = rig.single(CheckMutualGaze(config))
    rig.tick_perceived()
    assert check.status == Status.FAILURE
    assert check.feedback_message == "mutual gaze only beyond 2.0 m"


def test_mode_is_matches_the_active_mode() -> None:
    rig = Rig()
    check = rig.single(CheckModeIs("seeking"), inputs=False)
    rig.write("mode", ModeRequest("seeking", 3))
    rig.tick_perceived()
    assert check.status == Status.SUCCESS
    assert check.feedback_message == "mode is seeking"


def test_mode_is_names_the_other_mode() -> None:
    rig = Rig()
    check = rig.single(CheckModeIs("seeking"), inputs=False)
    rig.write("mode", ModeRequest("social", 1))
    rig.tick_perceived()
    assert check.status == Status.FAILURE
    assert check.feedback_message == "mode is social"


def test_mode_is_fails_before_any_mode() -> None:
    rig = Rig()
    check = rig.single(CheckModeIs("social"), inputs=False)
    rig.tick_perceived()
    assert check.status == Status.FAILURE
    assert check.feedback_message == "no mode set yet"
