"""Simulated camera frames: cut from a panorama of real photographs, faces drawn in."""

from __future__ import annotations

import math

import numpy as np
import pytest

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.sim.camera import Panorama, SimCamera, skin_tone
from attention_bt.sim.world import Person, Waypoint, observe

CAMERA = AttentionConfig().camera_spec("RealSenseCamera")
HOME = Pose2D(0.0, 0.0, 0.0)


@pytest.fixture(scope="module")
def panorama() -> Panorama:
    return Panorama()


@pytest.fixture(scope="module")
def camera(panorama: Panorama) -> SimCamera:
    return SimCamera(CAMERA, panorama)


def test_panorama_is_360_degrees_at_ten_pixels_a_degree(panorama: Panorama) -> None:
    assert panorama.image.shape == (1300, 3600, 3)
    assert panorama.image.dtype == np.uint8
    assert panorama.padded.shape[1] == 3600 + panorama.pad
    np.testing.assert_array_equal(panorama.padded[:, 3600:], panorama.image[:, : panorama.pad])
    # real photographs, not a flat fill
    assert panorama.image.std() > 30


def test_columns_grow_to_the_right_as_yaw_decreases(panorama: Panorama) -> None:
    assert panorama.column(math.pi) == pytest.approx(0.0)
    assert panorama.column(0.0) == pytest.approx(1800.0)
    assert panorama.column(math.radians(-10.0)) == pytest.approx(1900.0)
    assert panorama.row(0.0) == pytest.approx(650.0)
    assert panorama.row(math.radians(10.0)) == pytest.approx(750.0)


def test_frame_is_640_by_480_rgb8(camera: SimCamera) -> None:
    frame = camera.render(0.0, -0.2)
    assert frame.shape == (480, 640, 3)
    assert frame.dtype == np.uint8
    assert frame.flags["C_CONTIGUOUS"]
    assert len(frame.tobytes()) == 640 * 480 * 3


def test_view_changes_with_yaw_and_repeats_after_a_full_turn(camera: SimCamera) -> None:
    a = camera.render(0.0, 0.0).astype(np.int16)
    b = camera.render(math.radians(30.0), 0.0).astype(np.int16)
    c = camera.render(2 * math.pi, 0.0).astype(np.int16)
    assert np.abs(a - b).mean() > 20
    np.testing.assert_array_equal(a, c)


def test_a_small_yaw_shifts_the_view_sideways(camera: SimCamera) -> None:
    # Turning left by 5 degrees moves the scene to the right by 5 * 640 / 69.5 pixels.
    a = camera.render(0.0, 0.0).astype(np.float64)
    b = camera.render(math.radians(5.0), 0.0).astype(np.float64)
    shift = round(5.0 / math.degrees(CAMERA.hfov) * CAMERA.width)
    aligned = np.abs(b[:, shift:] - a[:, :-shift]).mean()
    unaligned = np.abs(b - a).mean()
    assert aligned < 0.5 * unaligned


def test_view_changes_with_pitch_and_wraps_across_the_seam(camera: SimCamera) -> None:
    up = camera.render(0.0, -0.5).astype(np.int16)
    down = camera.render(0.0, 0.5).astype(np.int16)
    assert np.abs(up - down).mean() > 20
    seam = camera.render(math.pi, 0.0)  # straight behind: the panorama's column 0
    assert seam.shape == (480, 640, 3)


def test_looking_beyond_the_pitch_extent_clamps_to_the_edge(camera: SimCamera) -> None:
    a = camera.render(0.0, math.radians(80.0))
    b = camera.render(0.0, math.radians(89.0))
    np.testing.assert_array_equal(a, b)


def test_a_face_is_drawn_where_it_projects(camera: SimCamera) -> None:
    p = Person(id="1", path=(Waypoint(0.0, 1.5, 0.3),), face_height=1.5)
    head = HeadAngles(0.0, 0.0)
    views = observe([p], 0.0, head, HOME, CAMERA)
    plain = camera.render(0.0, 0.0)
    drawn = camera.render(0.0, 0.0, views)
    v = views[0]
    x, y = round(v.x_px), round(v.y_px)
    changed = np.any(plain != drawn, axis=2)
    ys, xs = np.nonzero(changed)
    assert abs(xs.mean() - x) < 3 and abs(ys.mean() - y) < 6
    # the cheek, off the eyes and mouth, is the person's skin tone
    cheek = drawn[y, x + round(v.width_px * 0.35)]
    assert tuple(int(c) for c in cheek) == skin_tone("1")


def test_nearer_faces_are_drawn_bigger(camera: SimCamera) -> None:
    near = Person(id="n", path=(Waypoint(0.0, 1.0, 0.0),))
    far = Person(id="f", path=(Waypoint(0.0, 4.0, 0.0),))
    plain = camera.render(0.0, -0.2)
    sizes = []
    for p in (near, far):
        views = observe([p], 0.0, HeadAngles(0.0, -0.2), HOME, CAMERA)
        sizes.append(int(np.any(camera.render(0.0, -0.2, views) != plain, axis=2).sum()))
    assert sizes[0] > 4 * sizes[1] > 0


def test_other_cameras_render_the_same_size() -> None:
    spec = AttentionConfig().camera_spec("FrontCamera")
    frame = SimCamera(spec, Panorama(image=np.zeros((1300, 3600, 3), np.uint8))).render(0.0, 0.0)
    assert frame.shape == (480, 640, 3)


def test_panorama_refuses_a_wrong_image_size() -> None:
    with pytest.raises(ValueError, match="shape"):
        Panorama(image=np.zeros((10, 10, 3), np.uint8))
