"""Movement: frame differencing compensated for the robot's own turn.

Frames are the simulator's (a panorama of photographs, objects drawn as discs), so a
still room seen while the head turns is exactly what the robot would see.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, Pose2D, head_to_base, pixel_to_head
from attention_bt.model.movement import (
    DEFAULT_THRESHOLD,
    MARGIN_CELLS,
    MAX_PAIR_GAP_S,
    MAX_TURN_RATE,
    Blob,
    FrameHistory,
    GreyFrame,
    motion_between,
    motion_blob,
    raise_motion,
    reproject,
    view_shift,
)
from attention_bt.sim.camera import Panorama, SimCamera
from attention_bt.sim.world import Bearing, MovingObject, observe_objects

CAMERA = AttentionConfig().camera_spec("RealSenseCamera")  # 640 x 480, 69.5 x 42.5 deg
SMALL = (48, 64)
FRAME_S = 0.1  # the simulator's camera rate: 10 frames/s


def rad(degrees: float) -> float:
    return math.radians(degrees)


@pytest.fixture(scope="module")
def camera() -> SimCamera:
    return SimCamera(CAMERA, Panorama())


def disc(yaw_deg: float, pitch_deg: float, radius_deg: float = 4.0) -> MovingObject:
    return MovingObject("o1", (Bearing(0.0, rad(yaw_deg), rad(pitch_deg)),), rad(radius_deg))


def seen(
    camera: SimCamera,
    head: HeadAngles,
    stamp: float,
    heading: float = 0.0,
    objects: tuple[MovingObject, ...] = (),
    known_heading: bool = True,
) -> GreyFrame:
    """The frame the simulator's camera takes with the head and base as given."""
    pose = Pose2D(0.0, 0.0, heading)
    views = observe_objects(objects, 0.0, head, pose, CAMERA)
    pixels = camera.render(heading + head.yaw, head.pitch, (), views)
    return GreyFrame.of(pixels, CAMERA, head, heading if known_heading else None, stamp)


def off_by_deg(blob: Blob, frame: GreyFrame, yaw_deg: float, pitch_deg: float) -> float:
    """Angle (deg) between the blob's world direction and (yaw, pitch)."""
    found = motion_blob(blob, frame).direction
    heading = frame.heading or 0.0
    return math.degrees(
        math.hypot(found.yaw + heading - rad(yaw_deg), found.pitch - rad(pitch_deg))
    )


# --- the shift a turn makes ------------------------------------------------------------


def test_a_left_turn_moves_the_world_right_and_a_look_down_moves_it_up(
    camera: SimCamera,
) -> None:
    a = GreyFrame(np.zeros(SMALL, np.float32), CAMERA, HeadAngles(0.0, 0.0), 0.0, 0.0)
    left = GreyFrame(a.grey, CAMERA, HeadAngles(rad(2.0), 0.0), 0.0, 0.1)
    dx, dy = view_shift(a, left)
    assert dx == pytest.approx(rad(2.0) / CAMERA.hfov * 64) and dx > 0.0
    assert dy == pytest.approx(0.0)
    down = GreyFrame(a.grey, CAMERA, HeadAngles(0.0, rad(3.0)), 0.0, 0.1)
    dx, dy = view_shift(a, down)
    assert dy == pytest.approx(-rad(3.0) / CAMERA.vfov * 48) and dx == pytest.approx(0.0)
    # the base turning left moves the view as the head does; unknown heading: ignored
    based = GreyFrame(a.grey, CAMERA, HeadAngles(0.0, 0.0), rad(2.0), 0.1)
    assert view_shift(a, based) == pytest.approx(view_shift(a, left))
    unknown = GreyFrame(a.grey, CAMERA, HeadAngles(0.0, 0.0), None, 0.1)
    assert view_shift(a, unknown) == pytest.approx((0.0, 0.0))


# --- a still room --------------------------------------------------------------------


@pytest.mark.parametrize(
    ("dyaw_deg", "dpitch_deg"),
    [(0.5, 0.0), (2.0, 0.0), (-5.0, 0.0), (0.0, 1.5), (0.0, -3.0), (3.0, -2.0), (-4.0, 2.5)],
)
def test_a_still_room_seen_while_the_head_turns_shows_no_motion(
    camera: SimCamera, dyaw_deg: float, dpitch_deg: float
) -> None:
    for start_yaw, start_pitch in ((0.0, -11.5), (-25.0, -5.0), (30.0, -17.0), (60.0, 0.0)):
        head0 = HeadAngles(rad(start_yaw), rad(start_pitch))
        head1 = HeadAngles(head0.yaw + rad(dyaw_deg), head0.pitch + rad(dpitch_deg))
        a, b = seen(camera, head0, 0.0), seen(camera, head1, FRAME_S)
        motion = motion_between(a, b)
        assert motion is not None
        assert motion.blobs == (), (start_yaw, start_pitch, motion.blobs)
        assert float(motion.map.max()) < DEFAULT_THRESHOLD


def test_without_the_compensation_a_head_turn_would_be_motion(camera: SimCamera) -> None:
    head0 = HeadAngles(rad(-25.0), rad(-5.0))
    head1 = HeadAngles(rad(-22.0), rad(-5.0))
    a, b = seen(camera, head0, 0.0), seen(camera, head1, FRAME_S)
    told_still = GreyFrame(b.grey, CAMERA, head0, 0.0, FRAME_S)
    uncompensated = motion_between(a, told_still)
    assert uncompensated is not None and len(uncompensated.blobs) > 0


def test_a_still_room_with_the_head_pose_a_few_milliseconds_off_shows_no_motion(
    camera: SimCamera,
) -> None:
    # joint states are dated by their arrival: at 50 deg/s, 3 ms is 0.15 deg
    head0 = HeadAngles(rad(-10.0), rad(-8.0))
    head1 = HeadAngles(head0.yaw + rad(5.0), head0.pitch)
    a = seen(camera, head0, 0.0)
    b = seen(camera, head1, FRAME_S)
    believed = GreyFrame(b.grey, CAMERA, HeadAngles(head1.yaw + rad(0.15), head1.pitch), 0.0, 0.1)
    motion = motion_between(a, believed)
    assert motion is not None and motion.blobs == ()


def test_a_base_turn_is_compensated(camera: SimCamera) -> None:
    head = HeadAngles(rad(5.0), rad(-10.0))
    a = seen(camera, head, 0.0, heading=rad(40.0))
    b = seen(camera, head, FRAME_S, heading=rad(43.0))  # the base turned 3 deg left
    motion = motion_between(a, b)
    assert motion is not None and motion.blobs == ()
    assert motion.shift[0] == pytest.approx(rad(3.0) / CAMERA.hfov * 64)
    # not knowing the base turned, the same pair shows the whole room moving
    blind = motion_between(a, seen(camera, head, FRAME_S, rad(43.0), known_heading=False))
    assert blind is not None and len(blind.blobs) > 0


def test_the_head_counter_rotating_a_base_turn_sees_a_still_view(camera: SimCamera) -> None:
    a = seen(camera, HeadAngles(rad(20.0), rad(-8.0)), 0.0, heading=0.0)
    b = seen(camera, HeadAngles(rad(15.0), rad(-8.0)), FRAME_S, heading=rad(5.0))
    motion = motion_between(a, b)
    assert motion is not None and motion.shift == pytest.approx((0.0, 0.0), abs=1e-9)
    assert float(motion.map.max()) == 0.0  # the same view: nothing at all


def test_a_change_of_exposure_is_not_motion() -> None:
    rng = np.random.default_rng(3)
    grey = rng.uniform(40, 200, (480, 640)).astype(np.uint8)
    head = HeadAngles(0.0, 0.0)
    a = GreyFrame.of(grey, CAMERA, head, 0.0, 0.0)
    b = GreyFrame.of(
        np.clip(grey.astype(np.int16) + 30, 0, 255).astype(np.uint8), CAMERA, head, 0.0, 0.1
    )
    motion = motion_between(a, b)
    assert motion is not None and motion.blobs == ()


# --- something that moves ------------------------------------------------------------


@pytest.mark.parametrize(("yaw_deg", "pitch_deg"), [(0.0, -8.0), (-20.0, -3.0), (15.0, -15.0)])
def test_an_object_moving_in_a_still_room_is_motion_at_its_place(
    camera: SimCamera, yaw_deg: float, pitch_deg: float
) -> None:
    head = HeadAngles(0.0, rad(-8.0))
    step = 1.5  # deg a frame: 15 deg/s at 10 frames/s
    a = seen(camera, head, 0.0, objects=(disc(yaw_deg, pitch_deg),))
    b = seen(camera, head, FRAME_S, objects=(disc(yaw_deg + step, pitch_deg),))
    motion = motion_between(a, b)
    assert motion is not None and motion.strongest is not None
    blob = motion.strongest
    assert blob.strength >= 2.0 * DEFAULT_THRESHOLD
    assert off_by_deg(blob, b, yaw_deg + step, pitch_deg) < 2.0
    assert len(motion.blobs) == 1  # nothing else in the room moved


def test_an_object_moving_while_the_head_turns_is_found_where_it_is(camera: SimCamera) -> None:
    head0 = HeadAngles(rad(-5.0), rad(-10.0))
    head1 = HeadAngles(rad(-2.0), rad(-9.0))  # 30 deg/s
    a = seen(camera, head0, 0.0, objects=(disc(12.0, -6.0),))
    b = seen(camera, head1, FRAME_S, objects=(disc(10.0, -6.0),))
    motion = motion_between(a, b)
    assert motion is not None and motion.strongest is not None
    assert off_by_deg(motion.strongest, b, 10.0, -6.0) < 2.0
    assert len(motion.blobs) == 1


def test_an_object_moving_while_the_base_turns_is_found_in_the_world(camera: SimCamera) -> None:
    head = HeadAngles(0.0, rad(-8.0))
    a = seen(camera, head, 0.0, heading=rad(10.0), objects=(disc(20.0, -8.0),))
    b = seen(camera, head, FRAME_S, heading=rad(12.0), objects=(disc(22.0, -8.0),))
    motion = motion_between(a, b)
    assert motion is not None and motion.strongest is not None
    assert off_by_deg(motion.strongest, b, 22.0, -8.0) < 2.0


def test_an_object_that_appears_is_motion(camera: SimCamera) -> None:
    head = HeadAngles(0.0, rad(-8.0))
    a = seen(camera, head, 0.0)
    b = seen(camera, head, FRAME_S, objects=(disc(-10.0, -4.0),))
    motion = motion_between(a, b)
    assert motion is not None and motion.strongest is not None
    assert off_by_deg(motion.strongest, b, -10.0, -4.0) < 2.0


# --- pairs that give none -------------------------------------------------------------


def test_a_stale_pair_gives_no_motion(camera: SimCamera) -> None:
    head = HeadAngles(0.0, rad(-8.0))
    a = seen(camera, head, 0.0, objects=(disc(0.0, -8.0),))
    later = seen(camera, head, MAX_PAIR_GAP_S + 0.05, objects=(disc(3.0, -8.0),))
    assert motion_between(a, later) is None
    just = GreyFrame(later.grey, CAMERA, head, 0.0, MAX_PAIR_GAP_S)
    assert motion_between(a, just) is not None  # ~0.3 s is still a pair
    assert motion_between(later, a) is None  # out of order
    assert motion_between(a, a) is None  # the same frame


def test_a_saccade_gives_no_motion(camera: SimCamera) -> None:
    head0 = HeadAngles(0.0, rad(-8.0))
    fast = HeadAngles(MAX_TURN_RATE * FRAME_S * 1.2, head0.pitch)
    assert motion_between(seen(camera, head0, 0.0), seen(camera, fast, FRAME_S)) is None
    slow = HeadAngles(MAX_TURN_RATE * FRAME_S * 0.8, head0.pitch)
    assert motion_between(seen(camera, head0, 0.0), seen(camera, slow, FRAME_S)) is not None


def test_frames_of_another_size_give_no_motion(camera: SimCamera) -> None:
    head = HeadAngles(0.0, 0.0)
    a = seen(camera, head, 0.0)
    qvga = dataclasses.replace(CAMERA, width=320, height=240)
    small = GreyFrame.of(np.zeros((240, 320), np.uint8), qvga, head, 0.0, FRAME_S)
    assert motion_between(a, small) is None


def test_the_border_the_shift_brought_in_is_not_compared(camera: SimCamera) -> None:
    head0 = HeadAngles(0.0, rad(-8.0))
    head1 = HeadAngles(rad(4.0), rad(-8.0))  # 3.7 cells: the world moves right
    motion = motion_between(seen(camera, head0, 0.0), seen(camera, head1, FRAME_S))
    assert motion is not None
    dx = motion.shift[0]
    first = math.ceil(dx + MARGIN_CELLS)
    cols = np.asarray(motion.compared.any(axis=0))
    assert not cols[:first].any() and cols[first:-MARGIN_CELLS].all()
    assert not cols[-MARGIN_CELLS:].any()
    assert float(motion.map[:, :first].max()) == 0.0
    assert motion.map.dtype == np.float32 and motion.map.shape == SMALL
    assert float(motion.map.min()) >= 0.0 and float(motion.map.max()) <= 1.0


def test_a_still_head_compares_every_cell(camera: SimCamera) -> None:
    head = HeadAngles(0.0, rad(-8.0))
    motion = motion_between(seen(camera, head, 0.0), seen(camera, head, FRAME_S))
    assert motion is not None and bool(motion.compared.all())
    assert float(motion.map.max()) == 0.0


# --- the stimulus ----------------------------------------------------------------------


def test_a_blob_becomes_a_base_frame_direction_and_back() -> None:
    head = HeadAngles(rad(10.0), rad(-5.0))
    frame = GreyFrame(np.zeros(SMALL, np.float32), CAMERA, head, rad(30.0), 2.5)
    blob = Blob(100.0, 300.0, 0.4, 5)
    found = motion_blob(blob, frame)
    dyaw, dpitch = pixel_to_head(100.0, 300.0, CAMERA)
    assert found.direction == head_to_base(dyaw, dpitch, head)
    assert (found.strength, found.stamp, found.heading) == (0.4, 2.5, rad(30.0))
    # seen again with the base turned 5 deg right and the head 5 deg left: the same view
    again = reproject(found, CAMERA, HeadAngles(rad(15.0), rad(-5.0)), rad(25.0))
    assert again is not None
    assert (again.x, again.y) == pytest.approx((100.0, 300.0))
    assert reproject(found, CAMERA, HeadAngles(rad(-80.0), 0.0), rad(30.0)) is None


def test_moving_places_are_raised_on_the_saliency_map() -> None:
    sal = np.full(SMALL, 0.3, np.float32)
    blob = Blob(105.0, 205.0, 0.5, 4)  # cell (20, 10)
    raised, cells = raise_motion(sal, (blob,), (480, 640), 1.2)
    assert raised[20, 10] == pytest.approx(1.5)
    assert int(np.argmax(raised)) == 20 * 64 + 10
    assert cells[20, 10] and cells[20, 12] and not cells[20, 14]
    assert sal[20, 10] == pytest.approx(0.3)  # the input is left alone
    same, none = raise_motion(sal, (), (480, 640), 1.2)
    np.testing.assert_array_equal(same, sal)
    assert not none.any()


def test_the_configured_threshold_is_the_documented_one() -> None:
    assert AttentionConfig().motion_threshold == DEFAULT_THRESHOLD


def test_each_frame_is_paired_with_the_one_about_a_tenth_of_a_second_before() -> None:
    def frame(stamp: float) -> GreyFrame:
        return GreyFrame(np.zeros(SMALL, np.float32), CAMERA, HeadAngles(0.0, 0.0), 0.0, stamp)

    history = FrameHistory()
    first = frame(0.0)
    assert history.partner(first) is None
    history.add(first)
    assert history.partner(frame(0.05)) is first  # none old enough yet: the oldest
    for k in range(1, 8):  # 20 frames/s
        history.add(frame(k * 0.05))
    partner = history.partner(frame(0.40))
    assert partner is not None and partner.stamp == pytest.approx(0.30)  # two frames back
    assert min(f.stamp for f in history.frames) >= 0.35 - MAX_PAIR_GAP_S - 1e-9
    slow = FrameHistory()
    slow.add(frame(0.0))
    partner = slow.partner(frame(0.1))  # 10 frames/s: the frame before
    assert partner is not None and partner.stamp == 0.0
