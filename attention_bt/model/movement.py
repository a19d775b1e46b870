"""Movement: what moved in the world between two camera frames (motion as a stimulus).

One concept: frame differencing on the small grey maps the saliency code makes
(:func:`attention_bt.model.saliency.to_small_grey`, 64 px wide), compensated for the
robot's own motion, as NAOqi's ALBasicAwareness has it: a person turns to what moves.

Compensation. Each :class:`~attention_bt.model.percepts.CameraFrame` carries the head's
joint angles (``head``) and the base's world heading (``heading``) at its capture. The
camera's world direction is ``heading + head.yaw`` and ``head.pitch``; between two
captures it turns by ``turn`` (yaw, a base turn included) and ``tilt`` (pitch), so a
still thing of the world moves in the image by what the camera's linear pixel model
(:class:`~attention_bt.model.geometry.CameraSpec`) says a ``-turn``, ``-tilt`` offset is:
``column_of(-turn) - column_of(0)`` columns and ``row_of(-tilt) - row_of(0)`` rows
(:func:`view_shift`), scaled to the small map. The previous map is moved by that shift
(sub-pixel, bilinear) and only then compared with the current one, so the head
turning over a still room gives (almost) no difference, while something that moves in
the world does. A heading known in only one of the two frames is not used (the base
is taken as still).

The difference, cell by cell, is ``|current - shifted previous|`` of the two maps
blurred by a Gaussian of :data:`BLUR_SIGMA` cells (grey levels scaled to 0..1), minus
its median over the compared cells (a change of exposure or of the light moves every
cell alike: it is not motion), minus what a registration error of ``u`` cells could
explain where the image has edges (``u`` times the local gradient): ``u`` is
:data:`REGISTRATION_CELLS` (resampling a 64 px map) plus the view's shift in
:data:`POSE_TIMING_S` (a head pose dated a few milliseconds off), and 0 when the view
has not moved. Not compared, and 0 in the map:

- the cells the shift brought in from outside the previous view, and
  :data:`MARGIN_CELLS` more at every border once the view has moved (the blur's
  border handling sees different neighbours there), as scanning never picks its
  ``EDGE_CELLS``;
- everything (:func:`motion_between` answers None) when the two captures are further
  apart than :data:`MAX_PAIR_GAP_S` or not in order (a stale pair shows where things
  were, not that they move now), or when the camera turned faster than
  :data:`MAX_TURN_RATE` between them (a saccade: the view is smeared and the pose of
  each capture least certain; people see no motion during their own saccades either).

Which frames. :class:`FrameHistory` pairs each frame with the newest one at least
:data:`PAIR_BASELINE_S` (0.09 s) before it: the frame before at 10 frames/s, two
before at 20, so a thing moving at a given speed changes the image alike at any rate.

Threshold. A cell counts as moving when its difference reaches ``threshold``
(``motionThreshold``, default :data:`DEFAULT_THRESHOLD` = 0.15 of the grey range).
Measured on the simulator's panorama of photographs (600 random pairs 0.03-0.1 s
apart, the head turning at up to 60 deg/s, its pose dated with 5 ms of timing noise):
a compensated turn leaves at most 0.10 (p99 0.09, median 0.04), the aliasing of the
cheap 64 px map (:func:`~attention_bt.model.saliency.to_small_grey` samples the frame)
on fine photographic texture; without the registration tolerance it would be 0.25.
A ringed 4 deg disc moving 1 deg between the frames gives 0.19 to 0.4 (median 0.27),
2 deg 0.36 to 0.6. 0.15 sits between, with half again the worst residual to spare;
a thing moving half a degree (half a cell) per baseline, 5 deg/s, is mostly not seen
(0.09 to 0.2). Sensor noise
is far below it at this scale (a 64 px map averages 100 VGA pixels per cell: 3 grey
levels of noise become 0.3, 0.001 of the range).

Blobs. Moving cells are grouped (8-connected, after a 3x3 dilation that joins the
leading and the trailing edge of one thing, the two places a uniform object changes
the image); each :class:`Blob` is at the difference-weighted centroid of its cells,
in camera-image pixels (corner-zero, as :mod:`attention_bt.model.geometry`), with the
peak difference as its strength. :func:`raise_motion` raises the saliency map there,
as :func:`~attention_bt.model.saliency.raise_faces` raises faces.

Pure: numpy and OpenCV, no py_trees, no ROS. About 70 us a pair at 64x48 (25 us with
the head still), and 10 us a frame for the blur.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import cv2
import numpy as np
import numpy.typing as npt

from attention_bt.model.geometry import (
    CameraSpec,
    HeadAngles,
    base_to_head,
    head_to_base,
    head_to_pixel,
    in_image,
    pixel_to_head,
    rebase,
    wrap_angle,
)
from attention_bt.model.saliency import (
    DEFAULT_FACE_SPREAD,
    DEFAULT_WIDTH,
    raise_faces,
    to_small_grey,
)

FloatMap = npt.NDArray[np.float32]
BoolMap = npt.NDArray[np.bool_]

MAX_PAIR_GAP_S = 0.3
"""Seconds: two captures further apart than this give no motion (a stale pair)."""

PAIR_BASELINE_S = 0.09
"""Seconds: a frame is compared with the newest earlier one at least this much older
(:class:`FrameHistory`), so that a thing moving at a given speed changes the image as
much at 30 frames/s as at 10 (there, the frame before)."""

DEFAULT_THRESHOLD = 0.15
"""The difference (0..1 of the grey range) a cell needs to count as moving; see the
module docstring for why."""

BLUR_SIGMA = 1.0
"""Small-map cells: both maps are blurred this much before they are compared, so that
sub-pixel resampling and a small registration error leave little difference."""

MARGIN_CELLS = 2
"""Cells at each border not compared once the view has moved (the blur's support)."""

MAX_TURN_RATE = math.radians(60.0)
"""rad/s: a pair across which the camera turned faster than this (on average) gives no
motion: a saccade, during which the view is smeared and the pose of each capture least
certain (people see no motion during their own saccades either)."""

REGISTRATION_CELLS = 0.25
"""Small-map cells of registration error every compensated pair is allowed (the
resampling of a 64 px map, the panorama's pixel steps)..."""

POSE_TIMING_S = 0.01
"""...plus the camera's shift in this many seconds: how far the head pose of a
capture may be off in time (joint states dated by their arrival)."""

_STILL_SHIFT = 1e-3  # small-map cells: a smaller shift is no shift (no margins)
_KSIZE = 2 * math.ceil(2.0 * BLUR_SIGMA) + 1  # +-2 sigma


def _blur(grey: FloatMap) -> FloatMap:
    return np.asarray(cv2.GaussianBlur(grey, (_KSIZE, _KSIZE), BLUR_SIGMA), dtype=np.float32)


def grey_scale(pixels: np.ndarray) -> float:
    """The full scale of an image's grey levels: 255 for uint8, 65535 for uint16, 1 else."""
    if pixels.dtype == np.uint8:
        return 255.0
    if pixels.dtype == np.uint16:
        return 65535.0
    return 1.0


@dataclass(frozen=True)
class GreyFrame:
    """One camera frame as the small grey map movement compares, and its capture.

    ``grey``: float32, the small map (:func:`~attention_bt.model.saliency.to_small_grey`)
    with grey levels scaled to 0..1. ``camera``: the camera at the full image's size.
    ``head``: joint angles at capture; ``heading``: the base's world heading then (rad,
    None: unknown); ``stamp``: capture time (s).
    """

    grey: FloatMap
    camera: CameraSpec
    head: HeadAngles
    heading: float | None
    stamp: float
    smooth: FloatMap | None = field(default=None, repr=False, compare=False)
    """``grey`` blurred by :data:`BLUR_SIGMA` (made by :meth:`from_small`, or on use)."""

    def smoothed(self) -> FloatMap:
        """``grey`` blurred by :data:`BLUR_SIGMA` (reflected borders)."""
        if self.smooth is not None:
            return self.smooth
        return _blur(self.grey)

    @classmethod
    def of(
        cls,
        pixels: np.ndarray,
        camera: CameraSpec,
        head: HeadAngles,
        heading: float | None,
        stamp: float,
        width: int = DEFAULT_WIDTH,
    ) -> GreyFrame:
        """From a full camera image (see :func:`to_small_grey` for what it accepts)."""
        grey = to_small_grey(pixels, width)
        return cls.from_small(grey, grey_scale(pixels), camera, head, heading, stamp)

    @classmethod
    def from_small(
        cls,
        grey: FloatMap,
        scale: float,
        camera: CameraSpec,
        head: HeadAngles,
        heading: float | None,
        stamp: float,
    ) -> GreyFrame:
        """From a small grey map already made (values up to ``scale``, e.g. 255)."""
        scaled = np.asarray(grey, dtype=np.float32) * np.float32(1.0 / scale)
        return cls(scaled, camera, head, heading, stamp, _blur(scaled))

    @property
    def shape(self) -> tuple[int, int]:
        h, w = self.grey.shape
        return int(h), int(w)


@dataclass(frozen=True)
class Blob:
    """A moving thing in one motion map: centre (x, y) in camera-image pixels, its
    strength (peak difference, 0..1) and how many small-map cells it covers."""

    x: float
    y: float
    strength: float
    cells: int


@dataclass(frozen=True)
class Motion:
    """The motion between two frames: the map and what stands out in it.

    ``map``: float32, small-map shape, 0..1 (0 where not compared). ``compared``: the
    cells that were compared. ``shift``: (dx, dy) small-map cells the previous map was
    moved by. ``gap``: seconds between the captures. ``blobs``: the moving things,
    strongest first (empty: nothing reached the threshold).
    """

    map: FloatMap
    compared: BoolMap
    shift: tuple[float, float]
    gap: float
    blobs: tuple[Blob, ...]

    @property
    def strongest(self) -> Blob | None:
        return self.blobs[0] if self.blobs else None


@dataclass(frozen=True)
class MotionBlob:
    """The strongest fresh motion, as the tree carries it (blackboard key ``motion``).

    ``direction``: base-frame head angles that would centre it (rad, yaw positive left,
    pitch positive down), with the joint angles of its capture. ``strength``: 0..1.
    ``stamp``: capture time (s) of the newer frame; ``heading``: the base's world heading
    then (None: unknown; :func:`~attention_bt.model.geometry.rebase` brings the direction
    to a later base frame). ``x``, ``y``: where it was in that image (pixels).
    """

    direction: HeadAngles
    strength: float
    stamp: float
    heading: float | None
    x: float
    y: float


class FrameHistory:
    """The last frames' small grey maps (up to :data:`MAX_PAIR_GAP_S` old), to pair
    each new frame with the one :data:`PAIR_BASELINE_S` before it."""

    def __init__(self, baseline_s: float = PAIR_BASELINE_S) -> None:
        self.baseline_s = baseline_s
        self.frames: list[GreyFrame] = []

    def partner(self, current: GreyFrame) -> GreyFrame | None:
        """The newest frame at least the baseline older than ``current``; before there
        is one, the oldest earlier frame; None when there is no earlier frame."""
        earlier = [f for f in self.frames if f.stamp < current.stamp]
        if not earlier:
            return None
        old_enough = [f for f in earlier if current.stamp - f.stamp >= self.baseline_s - 1e-9]
        return old_enough[-1] if old_enough else earlier[0]

    def add(self, frame: GreyFrame) -> None:
        """Keep ``frame`` (in capture order); forget those too old to pair with it."""
        self.frames = [f for f in self.frames if 0.0 <= frame.stamp - f.stamp <= MAX_PAIR_GAP_S] + [
            frame
        ]
        self.frames.sort(key=lambda f: f.stamp)


def view_shift(
    previous: GreyFrame, current: GreyFrame, small_shape: tuple[int, int] | None = None
) -> tuple[float, float]:
    """Small-map cells (dx, dy) by which a still thing seen in ``previous`` has moved
    in ``current``, from the camera's turn between the captures (head and base).

    The head (or the base) turning left moves the world right in the image (dx > 0);
    the head pitching down moves it up (dy < 0).
    """
    h, w = small_shape or current.shape
    turn, tilt = camera_turn(previous, current)
    cam = current.camera
    dx = (cam.column_of(-turn) - cam.column_of(0.0)) * (w / cam.width)
    dy = (cam.row_of(-tilt) - cam.row_of(0.0)) * (h / cam.height)
    return float(dx), float(dy)


def camera_turn(previous: GreyFrame, current: GreyFrame) -> tuple[float, float]:
    """(yaw, pitch) the camera turned in the world between the captures (rad): the
    head's turn, and the base's when both headings are known."""
    turn = current.head.yaw - previous.head.yaw
    if previous.heading is not None and current.heading is not None:
        turn += current.heading - previous.heading
    return wrap_angle(turn), current.head.pitch - previous.head.pitch


def _compared_span(n: int, shift: float, margin: int) -> tuple[int, int]:
    """The cells ``lo <= c < hi`` of 0..n-1 whose previous place (``c - shift``) was in
    the previous map, with ``margin`` cells to spare at each border of both maps."""
    lo = math.ceil(margin + max(shift, 0.0) - 1e-9)
    hi = math.floor(n - 1 - margin + min(shift, 0.0) + 1e-9) + 1
    return lo, hi


def motion_between(
    previous: GreyFrame,
    current: GreyFrame,
    threshold: float = DEFAULT_THRESHOLD,
    max_gap_s: float = MAX_PAIR_GAP_S,
) -> Motion | None:
    """The motion between two frames, compensated for the camera's own turn.

    None when there is nothing to compare: the captures are not in order or further
    apart than ``max_gap_s``, the camera turned faster than :data:`MAX_TURN_RATE`, the
    maps differ in shape or camera, or the shift leaves no cell seen in both. See the
    module docstring for the method and the threshold.
    """
    gap = current.stamp - previous.stamp
    if not (0.0 < gap <= max_gap_s):
        return None
    if previous.shape != current.shape or previous.camera != current.camera:
        return None
    turn = camera_turn(previous, current)
    if math.hypot(*turn) > MAX_TURN_RATE * gap:
        return None
    h, w = current.shape
    dx, dy = view_shift(previous, current, (h, w))
    moved = abs(dx) > _STILL_SHIFT or abs(dy) > _STILL_SHIFT
    margin = MARGIN_CELLS if moved else 0
    c0, c1 = _compared_span(w, dx, margin)
    r0, r1 = _compared_span(h, dy, margin)
    if c1 <= c0 or r1 <= r0:
        return None
    cur = current.smoothed()
    prev = previous.smoothed()
    if moved:
        m = np.array([[1.0, 0.0, dx], [0.0, 1.0, dy]], dtype=np.float64)
        prev = np.asarray(
            cv2.warpAffine(
                prev, m, (w, h), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE
            ),
            dtype=np.float32,
        )
    diff = cur[r0:r1, c0:c1] - prev[r0:r1, c0:c1]
    flat = diff.ravel()
    k = flat.size // 2
    diff -= np.partition(flat, k)[k]  # the median: what changed everywhere alike
    region = np.abs(diff)
    if moved:
        # what a registration error of u cells could explain where the image has edges
        u = np.float32(REGISTRATION_CELLS + math.hypot(dx, dy) / gap * POSE_TIMING_S)
        p = prev[r0 - 1 if r0 > 0 else 0 : r1 + 1, c0 - 1 if c0 > 0 else 0 : c1 + 1]
        region -= u * _edge(p, r0 > 0, r1 < h, c0 > 0, c1 < w)
        np.maximum(region, 0.0, out=region)
    out = np.zeros((h, w), np.float32)
    out[r0:r1, c0:c1] = np.minimum(region, 1.0)
    compared = np.zeros((h, w), dtype=bool)
    compared[r0:r1, c0:c1] = True
    return Motion(out, compared, (dx, dy), gap, _blobs(out, threshold, current.camera))


def _edge(p: FloatMap, top: bool, bottom: bool, left: bool, right: bool) -> FloatMap:
    """|d/dx| + |d/dy| (central differences, one-sided at the map's own borders) of the
    region inside ``p``, which has one more cell on each side flagged True."""
    gx = np.zeros_like(p)
    gy = np.zeros_like(p)
    gx[:, 1:-1] = 0.5 * (p[:, 2:] - p[:, :-2])
    gx[:, 0], gx[:, -1] = p[:, 1] - p[:, 0], p[:, -1] - p[:, -2]
    gy[1:-1, :] = 0.5 * (p[2:, :] - p[:-2, :])
    gy[0, :], gy[-1, :] = p[1, :] - p[0, :], p[-1, :] - p[-2, :]
    edge = np.abs(gx) + np.abs(gy)
    return edge[int(top) : edge.shape[0] - int(bottom), int(left) : edge.shape[1] - int(right)]


def _blobs(motion: FloatMap, threshold: float, camera: CameraSpec) -> tuple[Blob, ...]:
    """The groups of cells at or above ``threshold``, strongest first."""
    moving = motion >= threshold
    if not threshold > 0.0 or not moving.any():
        return ()
    joined = cv2.dilate(moving.astype(np.uint8), np.ones((3, 3), np.uint8))
    count, labels = cv2.connectedComponents(joined, connectivity=8)
    h, w = motion.shape
    sx, sy = camera.width / w, camera.height / h
    rows, cols = np.nonzero(moving)
    weights = motion[rows, cols].astype(np.float64)
    which = labels[rows, cols]
    blobs: list[Blob] = []
    for label in range(1, count):
        sel = which == label
        if not sel.any():
            continue
        wt = weights[sel]
        total = float(wt.sum())
        cx = float(np.dot(wt, cols[sel] + 0.5)) / total
        cy = float(np.dot(wt, rows[sel] + 0.5)) / total
        blobs.append(Blob(cx * sx, cy * sy, float(wt.max()), int(sel.sum())))
    blobs.sort(key=lambda b: (-b.strength, -b.cells))
    return tuple(blobs)


def motion_blob(
    blob: Blob,
    frame: GreyFrame,
    yaw_offset: float = 0.0,
    pitch_offset: float = 0.0,
) -> MotionBlob:
    """``blob`` (found in ``frame``, the newer of the pair) as a base-frame stimulus.

    The offsets are the calibration constants added to every pixel-derived angle.
    """
    dyaw, dpitch = pixel_to_head(blob.x, blob.y, frame.camera, yaw_offset, pitch_offset)
    direction = head_to_base(dyaw, dpitch, frame.head)
    return MotionBlob(direction, blob.strength, frame.stamp, frame.heading, blob.x, blob.y)


def reproject(
    found: MotionBlob,
    camera: CameraSpec,
    head: HeadAngles,
    heading: float | None,
    yaw_offset: float = 0.0,
    pitch_offset: float = 0.0,
) -> Blob | None:
    """Where ``found`` (seen in an earlier frame) is in an image taken with joint angles
    ``head`` and the base facing ``heading``, as a blob of that image; None outside it.

    The direction is kept in the world (:func:`~attention_bt.model.geometry.rebase`): a
    base turn in between moves it in the base frame.
    """
    direction = rebase(found.direction, found.heading, heading)
    dyaw, dpitch = base_to_head(direction, head)
    x, y = head_to_pixel(dyaw, dpitch, camera, yaw_offset, pitch_offset)
    if not in_image(x, y, camera):
        return None
    return Blob(x, y, found.strength, 0)


def raise_motion(
    saliency_map: FloatMap,
    blobs: tuple[Blob, ...],
    full_shape: tuple[int, int],
    boost: float,
    spread: float = DEFAULT_FACE_SPREAD,
) -> tuple[FloatMap, BoolMap]:
    """A new map raised by up to ``boost`` at each blob, and the cells it raised by at
    least a quarter of that (within 1.7 ``spread`` of a blob: where a winner is
    "motion").

    Each blob adds a Gaussian bump as a face does
    (:func:`~attention_bt.model.saliency.raise_faces`: height ``boost``, standard
    deviation ``spread`` small-map cells, the higher bump where they overlap).
    """
    sal = np.asarray(saliency_map, dtype=np.float32)
    if not blobs or boost <= 0.0:
        return np.array(sal, copy=True), np.zeros(sal.shape, dtype=bool)
    xy = np.array([(b.x, b.y) for b in blobs], dtype=np.float64)
    raised = raise_faces(sal, xy, full_shape, boost, spread)
    cells: BoolMap = (raised - sal) >= np.float32(0.25 * boost)
    return raised, cells
