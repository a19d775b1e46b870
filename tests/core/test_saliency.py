"""Saliency: spectral residual, faces raised, winner-take-all, social candidates."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import pixel_to_head
from attention_bt.model.percepts import Face
from attention_bt.model.saliency import (
    Candidate,
    SpectralResidual,
    Winner,
    face_weight,
    image_to_map,
    raise_faces,
    scale_to_image,
    select_candidate,
    small_shape_for,
    social_candidates,
    spectral_residual,
    to_small_grey,
    winner_take_all,
)

CONFIG = AttentionConfig()
CAMERA = CONFIG.camera_spec("FrontCamera")  # 640 x 480, 55.2 x 44.3 deg
FULL = (480, 640)
SMALL = (48, 64)


def photo() -> np.ndarray:
    """A real 640x480 rgb8 photograph (scikit-image's astronaut, resized)."""
    skimage_data = pytest.importorskip("skimage.data")
    return np.ascontiguousarray(cv2.resize(skimage_data.astronaut(), (640, 480)))


def blob_image(x: int, y: int, size: int = 24) -> np.ndarray:
    """Uniform grey 640x480 with one bright square centred on (x, y)."""
    img = np.full(FULL, 90, np.uint8)
    half = size // 2
    img[y - half : y + half, x - half : x + half] = 250
    return img


# --- spectral residual ------------------------------------------------------------


def test_map_of_a_vga_frame_is_small_float32_between_0_and_1() -> None:
    sal = spectral_residual(photo())
    assert sal.shape == SMALL
    assert sal.dtype == np.float32
    assert float(sal.min()) == pytest.approx(0.0, abs=1e-6)
    assert float(sal.max()) == pytest.approx(1.0, abs=1e-6)


def test_small_grey_keeps_the_aspect_ratio_and_accepts_common_formats() -> None:
    rgb = photo()
    assert to_small_grey(rgb).shape == SMALL
    assert to_small_grey(rgb, width=32).shape == (24, 32)
    assert to_small_grey(rgb[:, :, 0]).shape == SMALL  # grey uint8
    assert to_small_grey(rgb[:, :, :1]).shape == SMALL  # HxWx1
    assert to_small_grey(rgb.astype(np.float64) / 255.0).dtype == np.float32
    assert to_small_grey(rgb[::4, ::4]).shape == SMALL  # smaller than twice the target
    assert small_shape_for((720, 1280)) == (36, 64)


def test_bgr_and_rgb_of_the_same_scene_give_nearly_the_same_map() -> None:
    rgb = photo()
    a = spectral_residual(rgb)
    b = spectral_residual(np.ascontiguousarray(rgb[:, :, ::-1]), bgr=True)
    assert np.allclose(a, b, atol=1e-5)


@pytest.mark.parametrize(
    "bad",
    [
        np.zeros((0, 640, 3), np.uint8),
        np.zeros((480, 640, 2), np.uint8),
        np.zeros((480, 640, 3, 1), np.uint8),
        np.zeros((640,), np.uint8),
    ],
    ids=["empty", "two-channel", "4-d", "1-d"],
)
def test_empty_or_wrongly_shaped_images_are_refused(bad: np.ndarray) -> None:
    with pytest.raises(ValueError):
        to_small_grey(bad)


@pytest.mark.parametrize("where", [(450, 120), (100, 400), (320, 240)])
def test_a_bright_blob_on_a_uniform_background_wins(where: tuple[int, int]) -> None:
    x, y = where
    sal = spectral_residual(blob_image(x, y))
    winner = winner_take_all(sal)
    assert winner is not None
    full = scale_to_image(winner, sal.shape, FULL)
    assert math.hypot(full.x - x, full.y - y) <= 20.0  # two small-map pixels


def test_a_uniform_image_has_no_salience_and_no_winner() -> None:
    sal = spectral_residual(np.full(FULL, 128, np.uint8))
    assert not sal.any()
    assert winner_take_all(sal) is None


def test_the_class_reuses_its_buffers_and_returns_fresh_maps() -> None:
    sr = SpectralResidual()
    a = sr.small(blob_image(450, 120))
    b = sr.small(blob_image(100, 400))
    assert a is not b
    assert not np.allclose(a, b)
    assert np.allclose(a, spectral_residual(blob_image(450, 120)))


def test_the_recombined_spectrum_equals_the_textbook_polar_form() -> None:
    """F * exp(-mean(log A)) is exp(log A - mean(log A)) * e^{i phase}."""
    grey = to_small_grey(photo())
    spec = cv2.dft(grey.astype(np.float64), flags=cv2.DFT_COMPLEX_OUTPUT)
    amplitude, phase = cv2.cartToPolar(spec[:, :, 0], spec[:, :, 1])
    log_a = np.log(amplitude + 1e-15)
    re, im = cv2.polarToCart(np.exp(log_a - cv2.blur(log_a, (3, 3))), phase)
    back = cv2.idft(np.dstack([re, im]), flags=cv2.DFT_COMPLEX_OUTPUT)
    power = back[:, :, 0] ** 2 + back[:, :, 1] ** 2
    sigma = SpectralResidual().blur_sigma
    kernel = cv2.getGaussianKernel(2 * math.ceil(2 * sigma) + 1, sigma)
    blurred = cv2.sepFilter2D(power, -1, kernel, kernel)
    expected = (blurred - blurred.min()) / (blurred.max() - blurred.min())
    assert np.allclose(SpectralResidual().of_small_grey(grey), expected, atol=1e-4)


# --- winner-take-all --------------------------------------------------------------

maps = hnp.arrays(
    np.float32,
    st.tuples(st.integers(1, 12), st.integers(1, 12)),
    elements=st.floats(0.0, 1.0, width=32),
)


@given(maps)
@settings(max_examples=150, deadline=None)
def test_winner_take_all_returns_the_maximum(sal: np.ndarray) -> None:
    winner = winner_take_all(sal)
    if sal.max() <= 0.0:
        assert winner is None
        return
    assert winner is not None
    assert winner.value == pytest.approx(float(sal.max()))
    row, col = int(winner.y), int(winner.x)
    assert (winner.x, winner.y) == (col + 0.5, row + 0.5)  # the pixel's centre
    assert sal[row, col] == sal.max()
    first = np.flatnonzero(sal == sal.max())[0]  # ties: first in row-major order
    assert row * sal.shape[1] + col == first


@given(maps)
@settings(max_examples=100, deadline=None)
def test_a_masked_maximum_is_not_selected(sal: np.ndarray) -> None:
    mask = sal == sal.max()
    winner = winner_take_all(sal, mask)
    rest = sal[~mask]
    if rest.size == 0 or rest.max() <= 0.0:
        assert winner is None
        return
    assert winner is not None
    assert not mask[int(winner.y), int(winner.x)]
    assert winner.value == pytest.approx(float(rest.max()))


def test_non_finite_cells_never_win() -> None:
    sal = np.zeros((4, 5), np.float32)
    sal[1, 1] = np.nan
    sal[2, 2] = np.inf
    sal[3, 4] = 0.5
    assert winner_take_all(sal) == Winner(4.5, 3.5, 0.5)


def test_the_mask_must_match_the_map() -> None:
    with pytest.raises(ValueError):
        winner_take_all(np.ones((4, 5), np.float32), np.zeros((5, 4), bool))


def test_scaling_keeps_pixel_centres_on_pixel_centres() -> None:
    first = scale_to_image(Winner(0.5, 0.5, 1.0), SMALL, FULL)
    last = scale_to_image(Winner(63.5, 47.5, 1.0), SMALL, FULL)
    assert (first.x, first.y) == (5.0, 5.0)  # centre of the 10x10 block at the corner
    assert (last.x, last.y) == (635.0, 475.0)
    mid = scale_to_image(Winner(32.0, 24.0, 0.3), SMALL, FULL)
    assert (mid.x, mid.y, mid.value) == (320.0, 240.0, 0.3)  # image centre: no turn
    x, y = image_to_map(last.x, last.y, SMALL, FULL)
    assert (float(x), float(y)) == (63.5, 47.5)


# --- faces on the map --------------------------------------------------------------


def test_a_face_raises_salience_at_its_location() -> None:
    sal = spectral_residual(photo())
    face = np.array([[500.0, 100.0]])
    raised = raise_faces(sal, face, FULL, boost=0.5)
    row, col = 10, 50  # (500, 100) / 10
    assert raised[row, col] == pytest.approx(sal[row, col] + 0.5)
    assert np.all(raised >= sal)
    far = raised[40:, :20]  # far from the face nothing changes (much)
    assert np.allclose(far, sal[40:, :20], atol=1e-6)
    assert raised is not sal and not np.shares_memory(raised, sal)


def test_a_face_on_a_flat_map_becomes_the_winner() -> None:
    raised = raise_faces(np.full(SMALL, 0.2, np.float32), [[123.0, 321.0]], FULL, boost=0.5)
    winner = winner_take_all(raised)
    assert winner is not None
    full = scale_to_image(winner, SMALL, FULL)
    assert abs(full.x - 123.0) <= 5.0 and abs(full.y - 321.0) <= 5.0


def test_overlapping_faces_raise_by_at_most_the_boost() -> None:
    raised = raise_faces(np.zeros(SMALL, np.float32), [[320, 240], [322, 241]], FULL, boost=0.5)
    assert float(raised.max()) == pytest.approx(0.5)


def test_faces_outside_the_image_or_not_finite_are_ignored() -> None:
    sal = spectral_residual(photo())
    faces = [[-1.0, 10.0], [640.0, 10.0], [10.0, 480.0], [np.nan, 5.0], [5.0, np.inf]]
    assert np.array_equal(raise_faces(sal, faces, FULL, boost=0.5), sal)
    assert np.array_equal(raise_faces(sal, np.empty((0, 2)), FULL, boost=0.5), sal)


# --- social candidates -------------------------------------------------------------


def face(index: int, x: float, y: float, depth: float, label: str = "") -> Face:
    return Face(index, x, y, depth, mutual_gaze=False, label=label)


def test_a_closer_face_outweighs_a_farther_one() -> None:
    near, far = face(0, 100, 240, 0.8), face(1, 540, 240, 2.5)
    candidates = social_candidates([far, near], None, CAMERA, CONFIG.unknown_depth_m)
    assert [c.index for c in candidates] == [1, 0]
    assert candidates[1].weight > candidates[0].weight
    chosen = select_candidate(candidates, [1.0, 1.0])
    assert chosen is not None and chosen.index == 0
    assert "0.80 m" in chosen.why


def test_face_weights_fall_with_distance_and_stay_at_most_one() -> None:
    weights = [face_weight(d) for d in (0.0, 0.5, 1.0, 2.0, 5.0)]
    assert weights == sorted(weights, reverse=True)
    assert weights[0] == 1.0 and weights[2] == 0.5


def test_a_face_is_turned_to_by_the_geometry_sign_convention() -> None:
    left = social_candidates([face(3, 100, 400, 1.0)], None, CAMERA, 2.0)[0]
    assert (left.yaw, left.pitch) == pytest.approx(pixel_to_head(100, 400, CAMERA))
    assert left.yaw > 0.0 and left.pitch > 0.0  # left of centre: yaw left; below: down
    shifted = social_candidates(
        [face(3, 100, 400, 1.0)], None, CAMERA, 2.0, yaw_offset=0.1, pitch_offset=-0.05
    )[0]
    assert shifted.yaw == pytest.approx(left.yaw + 0.1)
    assert shifted.pitch == pytest.approx(left.pitch - 0.05)


@pytest.mark.parametrize("depth", [0.0, -1.0, float("nan"), float("inf")])
def test_unknown_depth_uses_the_configured_default_and_says_so(depth: float) -> None:
    (candidate,) = social_candidates([face(2, 320, 240, depth, "Ama")], None, CAMERA, 2.0)
    assert candidate.weight == pytest.approx(face_weight(2.0))
    assert "unknown" in candidate.why and "2.00 m" in candidate.why
    assert "face 2 'Ama'" in candidate.why


def test_a_voice_in_view_has_weight_one() -> None:
    candidates = social_candidates([face(0, 320, 240, 0.5)], 0.2, CAMERA, 2.0)
    voice = candidates[-1]
    assert voice.kind == "voice" and voice.weight == 1.0 and voice.yaw == 0.2
    assert voice.pitch == 0.0  # sound moves the yaw only
    chosen = select_candidate(candidates, [1.0, 1.0])
    assert chosen is not None and chosen.kind == "voice"


@pytest.mark.parametrize("yaw", [CAMERA.hfov / 2 + 0.01, -CAMERA.hfov / 2 - 0.01, 2.5, math.nan])
def test_a_voice_outside_the_view_is_not_a_candidate(yaw: float) -> None:
    candidates = social_candidates([face(0, 320, 240, 1.0)], yaw, CAMERA, 2.0)
    assert [c.kind for c in candidates] == ["face"]


def test_a_voice_on_the_edge_of_the_view_counts() -> None:
    candidates = social_candidates([], -CAMERA.hfov / 2, CAMERA, 2.0)
    assert [c.kind for c in candidates] == ["voice"]


@pytest.mark.parametrize(
    "x, y", [(math.nan, 240), (320, math.inf), (-1, 240), (640, 240), (320, 480)]
)
def test_faces_not_finite_or_outside_the_image_are_skipped(x: float, y: float) -> None:
    good = face(0, 320, 240, 1.0)
    candidates = social_candidates([face(9, x, y, 1.0), good], None, CAMERA, 2.0)
    assert [c.index for c in candidates] == [0]


def test_select_candidate_multiplies_by_the_memory_factors() -> None:
    a = Candidate("face", 0, 0.0, 0.0, 0.5, "a")
    b = Candidate("face", 1, 0.1, 0.0, 0.4, "b")
    assert select_candidate([a, b], [1.0, 1.0]) is a
    assert select_candidate([a, b], [0.5, 1.0]) is b  # a habituated
    assert select_candidate([a, b], [0.0, 0.0]) is None  # both blocked
    assert select_candidate([], []) is None


def test_select_candidate_breaks_ties_by_list_order() -> None:
    a = Candidate("face", 4, 0.0, 0.0, 0.5, "a")
    b = Candidate("face", 2, 0.1, 0.0, 0.5, "b")
    assert select_candidate([a, b], [1.0, 1.0]) is a
    assert select_candidate([b, a], [1.0, 1.0]) is b


def test_select_candidate_needs_one_factor_per_candidate() -> None:
    a = Candidate("voice", 0, 0.0, 0.0, 1.0, "v")
    with pytest.raises(ValueError):
        select_candidate([a], [])
