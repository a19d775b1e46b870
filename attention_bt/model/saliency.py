"""Saliency: where in the image, or which person, deserves attention now.

One concept: turning what the robot senses into a single focus of attention.

- General saliency for scanning (D5.3 section 4.3): the spectral residual of Hou & Zhang
  (CVPR 2007) on a small grey image, faces raised "slightly higher", and a
  winner-take-all that picks the maximum and scales it back to the camera image.
- Social saliency (D5.3 sections 3.6 and 4.5): discrete candidates (faces weighted by
  distance, the voice at full weight when it is inside the field of view) and the same
  winner-take-all over their weights times the habituation factors of
  :mod:`attention_bt.model.memory`.

Pixel coordinates follow :mod:`attention_bt.model.geometry`: continuous, (0, 0) is the
top-left corner of the image, so the pixel in row ``r``, column ``c`` has its centre at
``(c + 0.5, r + 0.5)``. A point scales between the small map and the camera image by
the ratio of the sizes alone, which keeps pixel centres on pixel centres.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import cv2
import numpy as np
import numpy.typing as npt

from attention_bt.model.geometry import CameraSpec, in_image, pixel_to_head
from attention_bt.model.percepts import Face

FloatMap = npt.NDArray[np.float32]
BoolMap = npt.NDArray[np.bool_]

DEFAULT_WIDTH = 64  # Hou & Zhang work at 64 px width: the point of the method
DEFAULT_BLUR_SIGMA = 2.5  # small-map pixels; Hou & Zhang's Gaussian (sigma 2.5 at 64 px)
DEFAULT_FACE_SPREAD = 1.5  # small-map pixels: standard deviation of a face's bump

_SUPPORTED_DTYPES = "BHf"  # dtype.char of uint8, uint16, float32: what cv2 resizes as is
_POWER_FLOOR = 1e-6  # relative to the mean non-DC power (an amplitude floor of 0.1 % rms)
_TINY_POWER = 1e-30  # keeps log() finite for an all-zero spectrum
_FLAT = 1e-6  # a map whose range is below this fraction of its peak is uniform


# ----------------------------------------------------------------------------------
# Downsampling
# ----------------------------------------------------------------------------------


def small_shape_for(full_shape: tuple[int, int], width: int = DEFAULT_WIDTH) -> tuple[int, int]:
    """(height, width) of the small map for an image of ``full_shape`` (rows, columns)."""
    rows, cols = full_shape
    if rows <= 0 or cols <= 0:
        raise ValueError(f"small_shape_for: image shape {full_shape} has no pixels")
    if width < 8:
        raise ValueError(f"small_shape_for: width {width} is too small (at least 8)")
    return max(1, round(width * rows / cols)), width


def _check_image(image: np.ndarray) -> None:
    if not isinstance(image, np.ndarray):
        raise ValueError(f"expected a numpy image, got {type(image).__name__}")
    if image.size == 0:
        raise ValueError(f"image of shape {image.shape} is empty")
    if image.ndim == 2 or (image.ndim == 3 and image.shape[2] in (1, 3)):
        return
    raise ValueError(f"expected an HxW or HxWx3 image, got shape {image.shape}")


def to_small_grey(image: np.ndarray, width: int = DEFAULT_WIDTH, bgr: bool = False) -> FloatMap:
    """The image as a small float32 grey map ``width`` pixels wide, aspect ratio kept.

    Accepts HxW or HxWx3 (``rgb8`` by default, ``bgr=True`` for ``bgr8``; HxWx1 is
    grey), uint8, uint16 or float. Values keep their scale (0..255 for uint8): the
    spectral residual does not depend on it. Raises ValueError for an empty or
    wrongly shaped array.

    Cheap by design (``INTER_AREA`` on the full frame costs more than the transform,
    and a ``pyrDown`` of the full rgb8 frame five times the transform): the frame is
    sampled at the centres of a grid twice the target size (``INTER_NEAREST_EXACT``),
    converted to grey there, and halved with ``INTER_LINEAR``, which at exactly half
    size is the mean of each 2x2 block. Every step keeps pixel centres where they
    belong (``pyrDown`` would shift the map by a quarter of a small pixel). On
    photographs its winners are closer to those of ``INTER_AREA`` input than a plain
    ``INTER_LINEAR`` reduction's (see ``benchmarks/saliency.py``). About 20-60 us for a
    VGA rgb8 frame, depending on whether the frame is in the cache.
    """
    _check_image(image)
    rows, cols = image.shape[:2]
    h, w = small_shape_for((rows, cols), width)
    img = image
    if img.dtype.char not in _SUPPORTED_DTYPES:
        img = img.astype(np.float32)
    if img.ndim == 3 and img.shape[2] == 1:
        img = img[:, :, 0]
    if not img.flags.c_contiguous:
        img = np.ascontiguousarray(img)
    if rows >= 2 * h and cols >= 2 * w:
        img = cv2.resize(img, (2 * w, 2 * h), interpolation=cv2.INTER_NEAREST_EXACT)
        if img.ndim == 3:
            img = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY if bgr else cv2.COLOR_RGB2GRAY)
        img = cv2.resize(img, (w, h), interpolation=cv2.INTER_LINEAR)  # 2x2 mean
    else:
        if img.ndim == 3:
            img = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY if bgr else cv2.COLOR_RGB2GRAY)
        img = cv2.resize(img, (w, h), interpolation=cv2.INTER_LINEAR)
    return np.asarray(img, dtype=np.float32)


# ----------------------------------------------------------------------------------
# Spectral residual
# ----------------------------------------------------------------------------------


class SpectralResidual:
    """Spectral-residual saliency at a fixed small width, reusing its buffers.

    For the small grey image ``I`` with spectrum ``F = A e^{i phi}`` and
    ``L = log A``: ``S = G * |IDFT(exp(L - mean3x3(L)) e^{i phi})|^2``, normalised to
    [0, 1]. Because ``exp(L) e^{i phi} = F``, the recombined spectrum is simply
    ``F * exp(-mean3x3(L))``: no phase angle and no polar round trip are computed,
    which is exact and saves most of the time. ``L`` is taken as half the log power,
    with the power floored at 1e-6 of its mean (non-DC) value so that exact zeros of
    synthetic spectra stay harmless. Borders: OpenCV's default (reflect-101) for both
    the 3x3 mean and the Gaussian; the Gaussian has ``blur_sigma`` (small-map pixels,
    Hou & Zhang's 2.5 at 64 px) and a +-2 sigma support.

    About 45-70 us per 64x48 map on the development machine (two DFTs are 30 of
    them). Not thread-safe (the buffers are shared); make one per thread.
    """

    def __init__(self, width: int = DEFAULT_WIDTH, blur_sigma: float = DEFAULT_BLUR_SIGMA) -> None:
        if width < 8:
            raise ValueError(f"SpectralResidual: width {width} is too small (at least 8)")
        if not (math.isfinite(blur_sigma) and blur_sigma > 0.0):
            raise ValueError(f"SpectralResidual: blur_sigma {blur_sigma!r} must be > 0")
        self.width = width
        self.blur_sigma = blur_sigma
        ksize = 2 * math.ceil(2.0 * blur_sigma) + 1  # +-2 sigma: ample at this size
        self._kernel = cv2.getGaussianKernel(ksize, blur_sigma, ktype=cv2.CV_32F)
        self._third = np.full((3, 1), 1.0 / 3.0, np.float32)  # 3x3 mean, separable,
        self._minus_sixth = np.full((3, 1), -0.5 / 3.0, np.float32)  # times -1/2
        self._shape: tuple[int, int] | None = None

    def _buffers(self, shape: tuple[int, int]) -> None:
        if self._shape == shape:
            return
        h, w = shape
        self._shape = shape
        self._spec = np.empty((h, w, 2), np.float32)
        self._squares = np.empty((h, w, 2), np.float32)
        self._power = np.empty((h, w), np.float32)
        self._scale = np.empty((h, w), np.float32)
        self._scale2 = np.empty((h, w, 2), np.float32)

    def small(self, image: np.ndarray, bgr: bool = False) -> FloatMap:
        """Saliency of a full camera frame, at the small size (see :func:`to_small_grey`)."""
        return self.of_small_grey(to_small_grey(image, self.width, bgr))

    def of_small_grey(self, grey: FloatMap) -> FloatMap:
        """Saliency of an already small float32 grey image; a new array in [0, 1].

        All zeros when the image has no structure (uniform).
        """
        if grey.ndim != 2 or grey.size == 0:
            raise ValueError(f"of_small_grey: expected a non-empty HxW map, got {grey.shape}")
        if grey.dtype != np.float32:
            grey = grey.astype(np.float32)
        h, w = grey.shape
        self._buffers((h, w))
        spec, squares, power, scale, scale2 = (
            self._spec, self._squares, self._power, self._scale, self._scale2
        )  # fmt: skip
        cv2.dft(grey, spec, flags=cv2.DFT_COMPLEX_OUTPUT)
        np.square(spec, out=squares)
        np.add(squares[:, :, 0], squares[:, :, 1], out=power)  # |F|^2
        # floor the power at 1e-6 of its mean over the non-DC frequencies: exact zeros
        # of the spectrum (synthetic images) would otherwise get log = -inf and their
        # neighbours an absurd gain; on photographs the floor changes nothing
        ac_mean = (cv2.sumElems(power)[0] - float(power[0, 0])) / max(power.size - 1, 1)
        power += np.float32(_POWER_FLOOR * ac_mean + _TINY_POWER)
        cv2.log(power, power)  # 2 log A
        cv2.sepFilter2D(power, cv2.CV_32F, self._third, self._minus_sixth, scale)
        cv2.exp(scale, scale)  # exp(-mean3x3(log A)), the 3x3 mean of 2 log A times -1/2
        scale2[:, :, 0] = scale
        scale2[:, :, 1] = scale
        spec *= scale2  # = exp(log A - mean3x3(log A)) e^{i phi}
        cv2.idft(spec, squares, flags=cv2.DFT_COMPLEX_OUTPUT)
        np.square(squares, out=squares)
        np.add(squares[:, :, 0], squares[:, :, 1], out=power)  # |IDFT|^2
        out: FloatMap = np.asarray(
            cv2.sepFilter2D(power, cv2.CV_32F, self._kernel, self._kernel), dtype=np.float32
        )
        lo, hi, _, _ = cv2.minMaxLoc(out)
        if not hi - lo > _FLAT * abs(hi):  # a uniform image: nothing stands out
            return np.zeros((h, w), np.float32)
        cv2.normalize(out, out, 0.0, 1.0, cv2.NORM_MINMAX)
        return out


def spectral_residual(image: np.ndarray, width: int = DEFAULT_WIDTH, bgr: bool = False) -> FloatMap:
    """Spectral-residual saliency (Hou & Zhang 2007) of ``image``: float32 in [0, 1].

    The map is at the small size (``width`` wide, see :func:`to_small_grey`); take the
    winner there and scale it up with :func:`scale_to_image`. For a stream of frames
    keep one :class:`SpectralResidual` instead: it reuses its buffers.
    """
    return SpectralResidual(width).small(image, bgr)


# ----------------------------------------------------------------------------------
# Coordinates between the small map and the camera image
# ----------------------------------------------------------------------------------


def image_to_map(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    small_shape: tuple[int, int],
    full_shape: tuple[int, int],
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Camera-image coordinates to small-map coordinates (both continuous, corner 0)."""
    sh, sw = small_shape
    fh, fw = full_shape
    xs = np.asarray(x, dtype=np.float64) * (sw / fw)
    ys = np.asarray(y, dtype=np.float64) * (sh / fh)
    return xs, ys


# ----------------------------------------------------------------------------------
# Faces on the map
# ----------------------------------------------------------------------------------


def raise_faces(
    saliency_map: FloatMap,
    faces_xy_full: npt.ArrayLike,
    full_shape: tuple[int, int],
    boost: float,
    spread: float = DEFAULT_FACE_SPREAD,
) -> FloatMap:
    """A new map with the salience raised by up to ``boost`` at each face (D5.3 4.3).

    ``faces_xy_full`` is (N, 2): face centres (x, y) in camera-image pixels of an
    image of ``full_shape`` (rows, columns). Each face adds a Gaussian bump of height
    ``boost`` and standard deviation ``spread`` small-map pixels, peaking in the cell
    that holds the face; where bumps overlap the higher one counts, so a face is never
    raised by more than ``boost``. Faces outside the image or non-finite are ignored.
    Values may exceed 1 where a face sits on salient structure.
    """
    sal = np.array(saliency_map, dtype=np.float32, copy=True)
    if sal.ndim != 2:
        raise ValueError(f"raise_faces: expected an HxW map, got shape {sal.shape}")
    faces = np.asarray(faces_xy_full, dtype=np.float64).reshape(-1, 2)
    if faces.shape[0] == 0 or boost == 0.0:
        return sal
    fh, fw = full_shape
    fx, fy = faces[:, 0], faces[:, 1]
    keep = np.isfinite(fx) & np.isfinite(fy) & (fx >= 0) & (fx < fw) & (fy >= 0) & (fy < fh)
    if not keep.any():
        return sal
    sh, sw = sal.shape
    mx, my = image_to_map(fx[keep], fy[keep], (sh, sw), full_shape)
    # evaluate the bump at the cell the face is in (peak) and around it
    cx = np.floor(mx) + 0.5
    cy = np.floor(my) + 0.5
    cols = np.arange(sw, dtype=np.float64) + 0.5
    rows = np.arange(sh, dtype=np.float64) + 0.5
    k = -0.5 / (spread * spread)
    gx = np.exp(k * (cols[None, :] - cx[:, None]) ** 2)  # (N, w)
    gy = np.exp(k * (rows[None, :] - cy[:, None]) ** 2)  # (N, h)
    bumps = gy[:, :, None] * gx[:, None, :]  # (N, h, w)
    sal += (np.float32(boost) * bumps.max(axis=0)).astype(np.float32)
    return sal


# ----------------------------------------------------------------------------------
# Winner-take-all
# ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Winner:
    """The focus of attention: (x, y) the centre of the winning pixel, and its salience."""

    x: float
    y: float
    value: float


def winner_take_all(saliency_map: np.ndarray, mask: np.ndarray | None = None) -> Winner | None:
    """The location of the maximum of ``saliency_map`` (centre of the pixel), or None.

    ``mask`` (same shape, bool) marks cells to EXCLUDE (True = masked, as in
    ``numpy.ma``). Non-finite cells never win. None when every selectable cell is
    zero or below, or masked. Ties go to the first cell in row-major order.
    """
    sal = np.asarray(saliency_map)
    if sal.ndim != 2 or sal.size == 0:
        raise ValueError(f"winner_take_all: expected a non-empty HxW map, got {sal.shape}")
    if mask is None and np.isfinite(sal).all():
        scores = sal  # the common case, a map straight from the pipeline: no copy
    else:
        valid = np.isfinite(sal)
        if mask is not None:
            m = np.asarray(mask, dtype=bool)
            if m.shape != sal.shape:
                raise ValueError(f"winner_take_all: mask shape {m.shape} != map {sal.shape}")
            valid &= ~m
        scores = np.where(valid, sal, -np.inf)
    flat = int(np.argmax(scores))
    value = float(scores.flat[flat])
    if not value > 0.0:
        return None
    row, col = divmod(flat, sal.shape[1])
    return Winner(col + 0.5, row + 0.5, value)


def scale_to_image(
    winner: Winner, small_shape: tuple[int, int], full_shape: tuple[int, int]
) -> Winner:
    """``winner`` on a map of ``small_shape`` moved to an image of ``full_shape`` (rows, cols).

    With corner-zero coordinates the scale is the ratio of sizes: the centre of a map
    cell lands on the centre of the block of image pixels it covers.
    """
    sh, sw = small_shape
    fh, fw = full_shape
    return Winner(winner.x * fw / sw, winner.y * fh / sh, winner.value)


# ----------------------------------------------------------------------------------
# Social saliency
# ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Candidate:
    """Something to attend to, head-relative (yaw positive LEFT, pitch positive DOWN, rad).

    ``index`` is the face's :attr:`Face.index`, 0 for the voice. ``weight`` in (0, 1].
    ``why`` says in words where the weight came from.
    """

    kind: Literal["face", "voice"]
    index: int
    yaw: float
    pitch: float
    weight: float
    why: str


def face_weight(depth_m: float) -> float:
    """Salience of a face ``depth_m`` metres away: 1 / (1 + d), closer is more salient.

    1.0 at the camera, 0.5 at 1 m, 0.33 at 2 m; never above the voice's 1.0.
    """
    return 1.0 / (1.0 + max(depth_m, 0.0))


def social_candidates(
    faces: Sequence[Face],
    voice_yaw: float | None,
    camera: CameraSpec,
    unknown_depth_m: float,
    yaw_offset: float = 0.0,
    pitch_offset: float = 0.0,
) -> list[Candidate]:
    """The social saliency "map" (D5.3 sections 3.6, 4.5) as a list of candidates.

    Faces, in the order given, weighted by :func:`face_weight` of their depth; a depth
    that is 0, negative or not finite is unknown and ``unknown_depth_m`` is used (and
    said in ``why``). Faces with non-finite coordinates or outside the image are
    skipped. The voice (head-relative yaw, radians) comes last with weight 1.0, and
    only if ``|voice_yaw| <= hfov / 2``: a voice outside the view is not on the map
    (the tree turns to it only when no face is visible). The voice keeps the current
    pitch (``pitch = 0``); the calibration offsets apply to pixel-derived angles only.
    """
    out: list[Candidate] = []
    for face in faces:
        if not in_image(face.x, face.y, camera):
            continue
        known = math.isfinite(face.depth) and face.depth > 0.0
        depth = face.depth if known else unknown_depth_m
        weight = face_weight(depth)
        dyaw, dpitch = pixel_to_head(face.x, face.y, camera, yaw_offset, pitch_offset)
        name = f"face {face.index}" + (f" '{face.label}'" if face.label else "")
        where = f"at {depth:.2f} m" if known else f"depth unknown, assumed {depth:.2f} m"
        gaze = ", mutual gaze" if face.mutual_gaze else ""
        why = f"{name} {where}{gaze}: weight {weight:.2f}"
        out.append(Candidate("face", face.index, dyaw, dpitch, weight, why))
    in_view = voice_yaw is not None and abs(voice_yaw) <= camera.hfov / 2.0  # NaN: False
    if voice_yaw is not None and in_view:
        deg = math.degrees(voice_yaw)
        why = f"voice at {deg:+.0f} deg, in view: weight 1.00"
        out.append(Candidate("voice", 0, float(voice_yaw), 0.0, 1.0, why))
    return out


def select_candidate(candidates: Sequence[Candidate], factors: Sequence[float]) -> Candidate | None:
    """Winner-take-all over ``weight * factor``; None if nothing scores above 0.

    ``factors`` (one per candidate, 1.0 untouched, 0.0 blocked) come from
    :meth:`attention_bt.model.memory.AttentionMemory.factor_at`. Ties go to the earliest
    candidate in the list (faces in detector order, then the voice): deterministic.
    """
    if len(candidates) != len(factors):
        raise ValueError(
            f"select_candidate: {len(candidates)} candidates but {len(factors)} factors"
        )
    best: Candidate | None = None
    best_score = 0.0
    for candidate, factor in zip(candidates, factors, strict=True):
        score = candidate.weight * factor
        if score > best_score:  # strict: the first of equal scores stays; NaN never wins
            best, best_score = candidate, score
    return best
