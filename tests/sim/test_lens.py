"""The world's camera differs from the node's model: a true field of view and radial
lens distortion move faces in the detections and the background in the frames. The
expected pixels are worked out here from the definition (normalised coordinates
X/Z, Y/Z of the point in the camera frame, scaled by 1 + k1 r², then the linear
angle-to-pixel model with the TRUE field of view), not taken from the code."""

from __future__ import annotations

import math

import numpy as np
import pytest

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.model.kinematics import camera_transform
from attention_bt.sim.camera import Panorama, SimCamera
from attention_bt.sim.lens import Lens
from attention_bt.sim.world import Person, PersonView, Waypoint, observe

CONFIGURED = AttentionConfig().camera_spec("RealSenseCamera")  # what the node believes
HOME = Pose2D(0.0, 0.0, 0.0)
HEAD = HeadAngles(0.1, -0.05)
W, H = CONFIGURED.width, CONFIGURED.height


def expected_pixel(
    point: tuple[float, float, float], fov_scale: float, k1: float
) -> tuple[float, float]:
    """Pixel of a world point, by hand: camera frame, normalised pinhole coordinates,
    radial distortion, then the linear angle model with the true fields of view."""
    t = camera_transform(HEAD, HOME)
    forward, left, up = (np.asarray(point) - t[:3, 3]) @ t[:3, :3]
    x, y = -left / forward, -up / forward  # X right, Y down, over Z forward
    scale = 1.0 + k1 * (x * x + y * y)
    xd, yd = x * scale, y * scale
    yaw = -math.atan(xd)  # the direction of the distorted ray, left positive
    pitch = math.atan2(yd, math.hypot(1.0, xd))  # down positive
    hfov, vfov = CONFIGURED.hfov * fov_scale, CONFIGURED.vfov * fov_scale
    return W / 2.0 - yaw / hfov * W, H / 2.0 + pitch / vfov * H


FACE = (2.0, 0.9, 1.35)  # a face left of and below the optical axis


def one_view(lens: Lens | None) -> PersonView:
    person = Person(id="p", path=(Waypoint(0.0, FACE[0], FACE[1]),), face_height=FACE[2])
    (view,) = observe([person], 0.0, HEAD, HOME, CONFIGURED, lens=lens)
    return view


@pytest.mark.parametrize(
    ("fov_scale", "k1"), [(1.0, 0.0), (1.3, 0.0), (0.8, 0.0), (1.0, 0.2), (1.2, -0.25)]
)
def test_a_face_lands_where_the_true_field_of_view_and_k1_put_it(
    fov_scale: float, k1: float
) -> None:
    view = one_view(Lens.of(CONFIGURED, fov_scale, k1))
    want_x, want_y = expected_pixel(FACE, fov_scale, k1)
    assert view.x_px == pytest.approx(want_x, abs=1e-6)
    assert view.y_px == pytest.approx(want_y, abs=1e-6)
    assert view.visible


def test_a_wider_true_field_of_view_brings_faces_nearer_the_centre_and_smaller() -> None:
    node = one_view(None)
    wide = one_view(Lens.of(CONFIGURED, 1.5))
    assert wide.x_px - W / 2 == pytest.approx((node.x_px - W / 2) / 1.5)
    assert wide.y_px - H / 2 == pytest.approx((node.y_px - H / 2) / 1.5)
    assert wide.width_px == pytest.approx(node.width_px / 1.5)
    assert wide.dyaw == node.dyaw  # the direction is the world's; only its pixel moves


def test_a_matched_lens_changes_nothing() -> None:
    assert one_view(Lens.of(CONFIGURED, 1.0, 0.0)) == one_view(None)


def test_barrel_distortion_pulls_an_off_axis_face_in_and_pincushion_pushes_it_out() -> None:
    plain = one_view(None)
    barrel = one_view(Lens.of(CONFIGURED, 1.0, -0.2))
    pincushion = one_view(Lens.of(CONFIGURED, 1.0, 0.2))
    off = plain.x_px - W / 2
    assert abs(barrel.x_px - W / 2) < abs(off) < abs(pincushion.x_px - W / 2)


def test_rays_beyond_the_turning_point_of_a_barrel_lens_are_not_imaged() -> None:
    lens = Lens.of(CONFIGURED, 1.0, -0.3)  # turns back at r = 1/sqrt(0.9) = 1.054 (46.5 deg)
    yaw, _ = lens.distort([math.radians(40.0), math.radians(50.0)], [0.0, 0.0])
    assert math.isfinite(yaw[0]) and math.isnan(yaw[1])


def test_undistorting_a_distorted_ray_gives_it_back() -> None:
    lens = Lens.of(CONFIGURED, 1.4, 0.25)
    yaws = np.radians(np.linspace(-40.0, 40.0, 9))
    pitches = np.radians(np.linspace(-25.0, 25.0, 9))
    seen = lens.distort(yaws, pitches)
    back_yaw, back_pitch = lens.undistort(*seen)
    np.testing.assert_allclose(back_yaw, yaws, atol=1e-9)
    np.testing.assert_allclose(back_pitch, pitches, atol=1e-9)


# --- the rendered frame ------------------------------------------------------------------

EDGE_YAW = math.radians(10.0)


@pytest.fixture(scope="module")
def edge_panorama() -> Panorama:
    """Dark where the world yaw is above 10 degrees (left), bright below: one vertical
    edge (columns: (180 - yaw in degrees) * 10)."""
    image = np.zeros((1300, 3600, 3), np.uint8)
    image[:, round((180.0 - math.degrees(EDGE_YAW)) * 10.0) :] = 255
    return Panorama(image=image)


def edge_column(frame: np.ndarray, row: int) -> float:
    """Where the row crosses from dark to bright, to a tenth of a pixel (linear)."""
    values = frame[row, :, 0].astype(np.float64)
    k = int(np.argmax(values >= 127.5))
    before, after = values[k - 1], values[k]
    return float((k - 1) + (127.5 - before) / (after - before) + 0.5)  # centres at +0.5


def edge_expected(row: int, fov_scale: float, k1: float) -> float:
    """Column of the edge in image row ``row``, by hand: the pixel row's seen pitch,
    then the edge's ray (yaw 10 deg) and the distortion along that row.

    The seen direction of the edge's ray at pitch p is found by bisection on the
    distorted column (the edge is where the ray of yaw 10 deg lands for the ray
    whose seen row is ``row``)."""
    hfov, vfov = CONFIGURED.hfov * fov_scale, CONFIGURED.vfov * fov_scale
    seen_pitch = ((row + 0.5) - H / 2.0) / H * vfov

    def seen(pitch: float) -> tuple[float, float]:
        x = -math.tan(EDGE_YAW)
        y = math.tan(pitch) / math.cos(EDGE_YAW)
        s = 1.0 + k1 * (x * x + y * y)
        xd, yd = x * s, y * s
        return -math.atan(xd), math.atan2(yd, math.hypot(1.0, xd))

    low, high = -1.0, 1.0  # the ray's true pitch, so that it is seen on this row
    for _ in range(80):
        mid = (low + high) / 2.0
        if seen(mid)[1] < seen_pitch:
            low = mid
        else:
            high = mid
    yaw, _ = seen(low)
    return W / 2.0 - yaw / hfov * W


@pytest.mark.parametrize(("fov_scale", "k1"), [(1.0, 0.0), (1.3, 0.0), (1.0, 0.25), (1.2, -0.2)])
@pytest.mark.parametrize("row", [240, 60])
def test_a_vertical_edge_in_the_frame_lands_where_the_lens_puts_it(
    edge_panorama: Panorama, fov_scale: float, k1: float, row: int
) -> None:
    camera = SimCamera(CONFIGURED, edge_panorama, Lens.of(CONFIGURED, fov_scale, k1))
    frame = camera.render(0.0, 0.0)
    assert edge_column(frame, row) == pytest.approx(edge_expected(row, fov_scale, k1), abs=1.0)


def test_distortion_bends_the_edge_so_that_rows_disagree(edge_panorama: Panorama) -> None:
    aim = math.radians(-20.0)  # the edge 30 degrees left of the optical axis
    straight = SimCamera(CONFIGURED, edge_panorama).render(aim, 0.0)
    bent = SimCamera(CONFIGURED, edge_panorama, Lens.of(CONFIGURED, 1.0, 0.25)).render(aim, 0.0)
    assert abs(edge_column(straight, 240) - edge_column(straight, 10)) < 0.5
    assert abs(edge_column(bent, 240) - edge_column(bent, 10)) > 3.0


def test_a_matched_lens_renders_the_frame_it_always_did() -> None:
    panorama = Panorama()
    plain = SimCamera(CONFIGURED, panorama).render(0.3, -0.1)
    matched = SimCamera(CONFIGURED, panorama, Lens.of(CONFIGURED)).render(0.3, -0.1)
    np.testing.assert_array_equal(plain, matched)
