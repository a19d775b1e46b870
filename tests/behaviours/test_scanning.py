"""Scanning on real VGA frames: a panorama with bright spots at fixed world angles is
cut to the camera's view at every tick, so the saliency map moves as the head does;
discs that move over it are motion, the head's own turns are not."""

from __future__ import annotations

import itertools
import math

import pytest
from py_trees.common import Status

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, wrap_angle
from attention_bt.sim.camera import Panorama as PhotoPanorama
from attention_bt.sim.lens import Lens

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


def picks(rig: Rig, ticks: int) -> list[tuple[int, HeadAngles, str]]:
    """Tick; each winner the selector picks, with the frame count it was picked at and
    the reason it gave."""
    select = rig.node("Select scan target")
    picked: list[tuple[int, HeadAngles, str]] = []
    for _ in range(ticks):
        rig.tick()
        if rig.history[-1].visited.get(select.name) == Status.SUCCESS:
            goal = rig.goal_angles()
            assert goal is not None
            frames = select.state.frames  # type: ignore[attr-defined]
            picked.append((frames, goal, select.feedback_message))
    return picked


def selections(rig: Rig, ticks: int) -> list[tuple[int, HeadAngles]]:
    """Tick; each winner the selector picks, with the frame count it was picked at."""
    return [(frames, goal) for frames, goal, _ in picks(rig, ticks)]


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


# --- motion ----------------------------------------------------------------------------


def motion_selections(rig: Rig, ticks: int) -> tuple[int, list[str]]:
    """Tick; how many fixations were chosen, and the feedback of those whose winner
    was motion."""
    select = rig.node("Select scan target")
    chosen, on_motion = 0, []
    for _ in range(ticks):
        rig.tick()
        if rig.history[-1].visited.get(select.name) == Status.SUCCESS:
            chosen += 1
            if select.feedback_message.startswith("motion at pixel"):
                on_motion.append(select.feedback_message)
    return chosen, on_motion


def off_axis(rig: Rig, oid: str) -> float:
    """Angle (rad) between the camera's optical axis and object ``oid`` now."""
    view = next(v for v in rig.world.object_views(rig.head()) if v.object.id == oid)
    return math.hypot(view.dyaw, view.dpitch)


@pytest.mark.parametrize("photographs", [False, True], ids=["lamps", "photographs"])
def test_the_heads_own_scanning_moves_over_a_still_room_draw_no_motion_fixation(
    photographs: bool,
) -> None:
    rig = Rig.attention(CONFIG)
    rig.world.show(PhotoPanorama() if photographs else spots())
    rig.request("scanning")
    update = rig.node("Update saliency")
    chosen, on_motion = 0, list[str]()
    for _ in range(30):  # 30 s of scanning, checked every second
        n, moved = motion_selections(rig, 20)
        chosen, on_motion = chosen + n, on_motion + moved
        assert update.status == Status.SUCCESS, update.feedback_message  # no interrupt
        assert rig.read("motion") is None, update.feedback_message
    assert chosen >= 15  # it did scan: the head turned between the lamps
    assert on_motion == []
    state = rig.read("scan_state")
    assert state.motion_fixations == 0 and "on motion" not in state.summary(0.0)


@pytest.mark.parametrize(
    ("fov_scale", "k1", "stamp_error_s"),
    [(0.9, 0.0, 0.0), (1.1, 0.0, 0.0), (1.0, 0.1, 0.0), (1.0, -0.1, 0.0), (1.0, 0.0, 0.06)],
    ids=["fov-10", "fov+10", "k1+0.1", "k1-0.1", "stamped-60ms-late"],
)
def test_a_camera_that_is_not_the_model_still_draws_no_motion_fixation(
    fov_scale: float, k1: float, stamp_error_s: float
) -> None:
    """The world's camera sees 10 % wider or narrower than the node's model, or with
    radial distortion, or stamps its frames 60 ms after their capture (the head's pose
    of a later moment compensates each): the compensation of the head's own turn
    leaves residual image motion, which must not be taken for something moving (with
    the late stamps, scanning took the start of its own saccade for motion and turned
    back to where it had just been)."""
    rig = Rig.attention(CONFIG)
    rig.world.lens = Lens.of(CONFIG.camera_spec(), fov_scale, k1)
    rig.world.frame_stamp_error_s = stamp_error_s
    rig.world.show(PhotoPanorama())
    rig.request("scanning")
    chosen, on_motion = 0, list[str]()
    for _ in range(30):  # 30 s of scanning over photographs, checked every second
        n, moved = motion_selections(rig, 20)
        chosen, on_motion = chosen + n, on_motion + moved
    assert chosen >= 15
    assert on_motion == []
    assert rig.read("scan_state").motion_fixations == 0


def still_disc_away_from_the_gaze(rig: Rig) -> str:
    """A still disc among the lamps (its id); ticks until scanning fixates more than
    15 deg from it with it in view."""
    oid = rig.world.add_object(0.0, -9.0)  # still, a lamp among the lamps
    rig.tick(60)
    fixating = rig.node("Fixate")

    def far_from_the_gaze_and_in_view() -> bool:
        (v,) = rig.world.object_views(rig.head())
        in_view = 60 < v.x_px < 580 and 60 < v.y_px < 420
        return fixating.status == Status.RUNNING and off_axis(rig, oid) > rad(15.0) and in_view

    rig.tick_until(far_from_the_gaze_and_in_view, limit=600, what="the gaze away from the disc")
    return oid


def test_an_object_that_starts_moving_draws_a_fixation_within_a_second() -> None:
    rig = scanning(spots())
    oid = still_disc_away_from_the_gaze(rig)
    start = rig.robot.clock.now()
    away = -30.0 if rig.world.looking().yaw > 0.0 else 30.0
    rig.world.move_object(oid, away, -9.0, 2.0)  # 15 deg/s, away from the gaze
    select = rig.node("Select scan target")
    chosen_at = on_it_at = None
    while rig.robot.clock.now() < start + 2.0:
        rig.tick()
        now = rig.history[-1].time
        visited = rig.history[-1].visited.get(select.name)
        if chosen_at is None and visited == Status.SUCCESS:
            assert select.feedback_message.startswith("motion at pixel"), select.feedback_message
            chosen_at = now
            motion = rig.read("motion")
            assert motion is not None and motion.stamp >= start
        if on_it_at is None and off_axis(rig, oid) < rad(8.0):
            on_it_at = now
    assert chosen_at is not None and chosen_at - start <= 1.0
    assert on_it_at is not None and on_it_at - start <= 1.0
    assert rig.read("scan_state").motion_fixations >= 1


def test_motion_outside_the_scanning_range_draws_no_fixation() -> None:
    rig = scanning(spots())
    oid = rig.world.add_object(-25.0, 15.0)  # below the range (pitch down to 0 only)
    rig.tick(40)
    rig.world.move_object(oid, 0.0, 15.0, 2.0)
    chosen, on_motion = motion_selections(rig, 60)
    assert chosen >= 1 and on_motion == []
