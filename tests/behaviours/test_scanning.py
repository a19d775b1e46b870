"""Scanning on real VGA frames: a panorama with bright spots at fixed world angles is
cut to the camera's view at every tick, so the saliency map moves as the head does."""

from __future__ import annotations

import itertools
import math

import pytest
from py_trees.common import Status

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, wrap_angle

from .rig import Panorama, Rig, deg, rad, sent_targets

CONFIG = AttentionConfig()


def spots() -> Panorama:
    """Fourteen lamps of different sizes across the scanning range."""
    panorama = Panorama(CONFIG.camera_spec())
    sizes = itertools.cycle((6.0, 9.0, 12.0, 15.0))
    for yaw in (-30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0):
        for pitch in (-14.0, -4.0):
            panorama.add_blob(rad(yaw), rad(pitch), radius_px=next(sizes))
    return panorama


def scanning(panorama: Panorama | None = None) -> Rig:
    rig = Rig.attention(CONFIG)
    if panorama is not None:
        rig.world.show(panorama)
    rig.request("scanning")
    return rig


def selections(rig: Rig, ticks: int) -> list[tuple[int, HeadAngles]]:
    """Tick; each winner the selector picks, with the frame count it was picked at."""
    select = rig.node("Select scan target")
    picked: list[tuple[int, HeadAngles]] = []
    for _ in range(ticks):
        rig.tick()
        if rig.history[-1].visited.get(select.name) == Status.SUCCESS:
            picked.append((select.state.frames, rig.goal_angles()))  # type: ignore[attr-defined]
    return picked


def apart(a: HeadAngles, b: HeadAngles) -> float:
    return math.hypot(wrap_angle(a.yaw - b.yaw), a.pitch - b.pitch)


def test_scanning_never_reselects_an_inhibited_location_inside_its_window() -> None:
    rig = scanning(spots())
    picked = selections(rig, 1200)  # a minute of scanning
    assert len(picked) >= 30
    window = CONFIG.habituation_frames + CONFIG.ior_frames
    for (frame_a, a), (frame_b, b) in itertools.combinations(picked, 2):
        if frame_b - frame_a < window:
            assert apart(a, b) > CONFIG.habituation_radius, (
                f"frame {frame_b} re-selected yaw {deg(b.yaw):+.1f} pitch {deg(b.pitch):+.1f}, "
                f"won {frame_b - frame_a} frames earlier"
            )
    # it does come back once the window is over: the lamps are all there is to see
    revisits = [
        (fa, fb)
        for (fa, a), (fb, b) in itertools.combinations(picked, 2)
        if apart(a, b) <= CONFIG.habituation_radius
    ]
    assert revisits and all(fb - fa >= window for fa, fb in revisits)


def test_scanning_looks_at_the_lamps() -> None:
    rig = scanning(spots())
    picked = selections(rig, 300)
    lamps = [HeadAngles(rad(y), rad(p)) for y in range(-30, 31, 10) for p in (-14, -4)]
    for _, goal in picked:
        assert min(apart(goal, lamp) for lamp in lamps) < rad(2.5), goal


def test_scanning_stays_within_its_yaw_and_pitch_range() -> None:
    panorama = spots()
    # bright things outside the range, more salient than anything inside it
    for yaw, pitch in ((-55.0, -8.0), (55.0, -8.0), (0.0, -30.0), (15.0, 12.0)):
        panorama.add_blob(rad(yaw), rad(pitch), radius_px=20.0)
    rig = scanning(panorama)
    picked = selections(rig, 800)
    assert len(picked) >= 20
    eps = 1e-9
    for _, goal in picked:
        assert abs(goal.yaw) <= CONFIG.scan_yaw_limit + eps
        assert CONFIG.scan_pitch_min - eps <= goal.pitch <= CONFIG.scan_pitch_max + eps
    for target in sent_targets(rig):
        assert abs(target.yaw) <= CONFIG.scan_yaw_limit + eps
        assert CONFIG.scan_pitch_min - eps <= target.pitch <= CONFIG.scan_pitch_max + eps
    assert rig.commands("rotate") == []


def test_scanning_looks_at_a_face_on_a_plain_wall() -> None:
    rig = scanning(Panorama(CONFIG.camera_spec()))  # nothing salient at all
    rig.world.add_person(20.0, pitch_deg=-8.0, depth=3.0)
    rig.tick()
    assert rig.node("Update saliency").feedback_message == "frame 1 mapped, 1 faces raised"
    goal = rig.goal_angles()
    assert goal is not None
    assert apart(goal, HeadAngles(rad(20.0), rad(-8.0))) < rad(1.5)


def test_scanning_status_is_2_when_a_mutual_gaze_face_is_seen() -> None:
    rig = scanning(spots())
    rig.tick(10)
    assert rig.status_pair() == ("scanning", 1)
    assert rig.node("Report discovery").feedback_message == (
        "scanning/1: nobody with mutual gaze in view"
    )
    fixating = rig.node("Fixate")
    rig.tick_until(lambda: fixating.status == Status.RUNNING, limit=100, what="a fixation")
    camera = rig.world.looking()  # someone right where the camera rests looks back
    person = rig.world.add_person(deg(camera.yaw), deg(camera.pitch), 1.5, mutual_gaze=True)
    rig.tick_perceived()
    assert rig.status_pair() == ("scanning", 2)
    assert rig.node("Report discovery").feedback_message == (
        "scanning/2: mutual gaze with face 1 at 1.5 m"
    )
    person.visible = False  # gone: the discovery holds a moment, then status 1
    rig.tick()
    assert rig.status_pair() == ("scanning", 2)
    rig.tick(25)
    assert rig.status_pair() == ("scanning", 1)


def test_scanning_status_ignores_mutual_gaze_beyond_the_engagement_distance() -> None:
    rig = scanning(spots())
    rig.world.add_person(0.0, depth=CONFIG.engagement_distance_m + 1.0, mutual_gaze=True)
    rig.tick(5)
    assert rig.status_pair() == ("scanning", 1)


def test_scanning_before_the_first_image_fails_with_a_reason_and_no_command() -> None:
    rig = scanning()  # the camera has not published yet
    rig.tick(20)
    select = rig.node("Select scan target")
    assert select.status == Status.FAILURE
    assert select.feedback_message == "waiting for the first camera frame"
    assert rig.node("Update saliency").feedback_message == "no fresh camera frame"
    assert rig.log == []
    assert rig.status_pair() == ("scanning", 1)
    # scanning keeps running (it waits, it does not give up): no other mode takes over
    assert rig.node("Scan").status == Status.RUNNING
    assert rig.node("Scan").feedback_message == "Scan once: failure"
    assert rig.node("No mode").status == Status.INVALID
    rig.world.show(spots())  # the camera starts: scanning starts with its first frame
    rig.tick_perceived()
    assert select.feedback_message.startswith("salience ")
    assert len(rig.commands("send")) == 1


def test_scanning_goal_is_where_the_winner_is_in_the_world() -> None:
    panorama = Panorama(CONFIG.camera_spec())
    panorama.add_blob(rad(-18.0), rad(-9.0), radius_px=14.0)  # a single lamp
    rig = scanning(panorama)
    rig.tick()
    goal = rig.goal_angles()
    assert goal is not None
    assert deg(goal.yaw) == pytest.approx(-18.0, abs=1.5)
    assert deg(goal.pitch) == pytest.approx(-9.0, abs=1.5)
