"""Simulated camera frames: a 360° panorama of real photographs, cut for the gaze.

ROS-free. The panorama is built once at start from scikit-image's bundled photographs
(they load offline): a band of photographs at eye level, a band above (ceiling) and a
band below (floor), tiled around 360° of yaw. A frame is the window of the panorama the
camera sees at its world yaw and pitch, resized to the image size, with the scenario's
objects (discs far away: :class:`attention_bt.sim.world.MovingObject`) and each visible
person's face drawn in. The panorama's scale is linear in angle, like the controller's
pixel model (:func:`attention_bt.model.geometry.head_to_pixel`), so the background and the
faces agree with the face detections.

Panorama layout: ``px_per_degree`` pixels a degree both ways; column 0 is world yaw
+180° and columns grow to the RIGHT (clockwise, decreasing yaw); row 0 is pitch
``-pitch_extent_deg`` (up) and rows grow DOWN (positive pitch). The array is padded on
the right with its own first columns so that every window is one slice.

Cost: one slice, one ``cv2.resize`` and a few ``cv2.ellipse`` calls: about 1–2 ms a
640×480 frame.

A camera with lens distortion (:class:`attention_bt.sim.lens.Lens` with ``k1 != 0``)
samples the panorama through a ``cv2.remap`` map instead of the resize: the map (where
each pixel looks in the undistorted window) is computed once per lens and window size
(:func:`attention_bt.sim.lens.source_map`), and each frame only shifts it to the
window's place: about 3–5 ms a 640×480 frame. Faces and objects are drawn after it at
the lens's pixels, the same as the face detections carry.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Callable, Sequence

import cv2
import numpy as np
import numpy.typing as npt

from attention_bt.model.geometry import CameraSpec
from attention_bt.sim.lens import Lens, source_map
from attention_bt.sim.views import ObjectView, PersonView

Image = npt.NDArray[np.uint8]

EYE_LEVEL_PHOTOS = (
    "astronaut",
    "coffee",
    "chelsea",
    "rocket",
    "stereo_motorcycle",
    "immunohistochemistry",
    "camera",
    "coins",
)
CEILING_PHOTOS = ("hubble_deep_field", "colorwheel")
FLOOR_TEXTURES = ("gravel", "brick", "grass")

SKIN_TONES: tuple[tuple[int, int, int], ...] = (
    (241, 194, 125),
    (224, 172, 105),
    (198, 134, 66),
    (141, 85, 36),
    (255, 219, 172),
)
"""RGB skin colours; a person keeps the one its id hashes to."""


def _load(name: str) -> Image:
    import skimage.data

    loader: Callable[[], object] = getattr(skimage.data, name)
    raw = loader()
    if isinstance(raw, tuple):  # stereo_motorcycle: (left, right, disparity)
        raw = raw[0]
    img = np.asarray(raw)
    if img.ndim == 2:
        img = np.repeat(img[:, :, None], 3, axis=2)
    if img.shape[2] == 4:
        img = img[:, :, :3]
    return np.ascontiguousarray(img, dtype=np.uint8)


def _u8(array: object) -> Image:
    """An OpenCV result as a typed uint8 array (no copy when it already is one)."""
    return np.asarray(array, dtype=np.uint8)


def _safe_load(name: str) -> Image | None:
    try:
        return _load(name)
    except Exception:  # a photograph that needs a download: skip it
        return None


def _band(names: Sequence[str], width: int, height: int, tint: float = 1.0) -> Image:
    """A strip ``height`` x ``width`` of the named images side by side, repeated."""
    tiles: list[Image] = []
    for name in names:
        img = _safe_load(name)
        if img is None:
            continue
        scale = height / img.shape[0]
        w = max(1, round(img.shape[1] * scale))
        tiles.append(_u8(cv2.resize(img, (w, height), interpolation=cv2.INTER_AREA)))
    if not tiles:  # no photographs at all: a grey gradient still gives structure
        ramp = np.linspace(40, 200, width, dtype=np.float64)
        strip = np.repeat(ramp[None, :], height, axis=0).astype(np.uint8)
        return np.repeat(strip[:, :, None], 3, axis=2)
    row: list[Image] = []
    total = 0
    i = 0
    while total < width:
        tile = tiles[i % len(tiles)]
        row.append(tile)
        total += tile.shape[1]
        i += 1
    strip = np.concatenate(row, axis=1)
    strip = _u8(cv2.resize(strip, (width, height), interpolation=cv2.INTER_AREA))
    if tint != 1.0:
        strip = np.clip(strip.astype(np.float32) * tint, 0, 255).astype(np.uint8)
    return strip


class Panorama:
    """A 360° x ``2 * pitch_extent_deg`` image of the world, linear in angle.

    ``image`` is the panorama itself (rows x columns x 3, RGB); ``padded`` has the
    first columns appended on the right so that any window up to ``pad`` columns wide
    is a single slice.
    """

    def __init__(
        self,
        px_per_degree: float = 10.0,
        pitch_extent_deg: float = 65.0,
        *,
        image: Image | None = None,
        pad_degrees: float = 240.0,
    ) -> None:
        if not (px_per_degree > 0.0 and 0.0 < pitch_extent_deg <= 90.0):
            raise ValueError("Panorama: px_per_degree > 0 and 0 < pitch_extent_deg <= 90")
        self.px_per_degree = px_per_degree
        self.pitch_extent_deg = pitch_extent_deg
        width = round(360.0 * px_per_degree)
        height = round(2.0 * pitch_extent_deg * px_per_degree)
        if image is None:
            image = build_panorama(width, height)
        if image.shape[:2] != (height, width) or image.ndim != 3 or image.shape[2] != 3:
            raise ValueError(f"Panorama: image shape {image.shape} != ({height}, {width}, 3)")
        self.image: Image = np.ascontiguousarray(image, dtype=np.uint8)
        self.pad = min(width, round(pad_degrees * px_per_degree))
        self.padded: Image = np.ascontiguousarray(
            np.concatenate([self.image, self.image[:, : self.pad]], axis=1)
        )

    @property
    def width(self) -> int:
        return int(self.image.shape[1])

    @property
    def height(self) -> int:
        return int(self.image.shape[0])

    def column(self, world_yaw: float) -> float:
        """Panorama column (may be fractional) of a world yaw (radians)."""
        deg = math.degrees(world_yaw)
        return ((180.0 - deg) * self.px_per_degree) % self.width

    def row(self, pitch: float) -> float:
        """Panorama row of a pitch (radians, positive down), unclamped."""
        return (math.degrees(pitch) + self.pitch_extent_deg) * self.px_per_degree

    def window(self, world_yaw: float, pitch: float, hfov: float, vfov: float) -> Image:
        """The view (a slice, not a copy) centred on ``world_yaw``, ``pitch`` (radians).

        The vertical window is clamped to the panorama: looking beyond its pitch
        extent shows its top or bottom edge.
        """
        left, top, w, h = self.window_box(world_yaw, pitch, hfov, vfov)
        return self.padded[top : top + h, left : left + w]

    def window_box(
        self, world_yaw: float, pitch: float, hfov: float, vfov: float
    ) -> tuple[int, int, int, int]:
        """``(left, top, width, height)`` in panorama pixels of :meth:`window`'s view."""
        w = min(self.pad, max(1, round(math.degrees(hfov) * self.px_per_degree)))
        h = min(self.height, max(1, round(math.degrees(vfov) * self.px_per_degree)))
        left = round(self.column(world_yaw) - w / 2.0) % self.width
        top = round(self.row(pitch) - h / 2.0)
        top = min(max(top, 0), self.height - h)
        return left, top, w, h

    def remap(
        self,
        world_yaw: float,
        pitch: float,
        lens: Lens,
    ) -> Image:
        """The view of a distorting ``lens`` aimed at ``world_yaw``, ``pitch`` (radians):
        each pixel samples the panorama where :func:`source_map` says, in the window
        :meth:`window` would cut (so k1 -> 0 gives the resized window). Pixels that see
        no ray are black; rows beyond the panorama repeat its edge, as the window does."""
        spec = lens.spec
        left, top, w, h = self.window_box(world_yaw, pitch, spec.hfov, spec.vfov)
        where = source_map(lens, w, h)
        shift = left if left + where.col_min >= 0.0 else left + self.width
        if shift + where.col_max < self.padded.shape[1] - 1:  # one slice of the padding
            x = where.cols + np.float32(shift)
        else:  # wider than the padding: wrap each column
            x = np.mod(where.cols + np.float32(left), np.float32(self.width))
        y = where.rows + np.float32(top)
        frame = _u8(
            cv2.remap(
                self.padded,
                x,
                y,
                interpolation=cv2.INTER_LINEAR,
                borderMode=cv2.BORDER_REPLICATE,
            )
        )
        if where.blind.size:
            frame.reshape(-1, 3)[where.blind] = 0
        return frame


def build_panorama(width: int, height: int) -> Image:
    """Ceiling, two rows of eye-level photographs and floor: ``height`` x ``width`` RGB."""
    ceiling_h = round(height * 0.3)
    floor_h = round(height * 0.3)
    middle_h = height - ceiling_h - floor_h
    ceiling = _band(CEILING_PHOTOS, width, ceiling_h, tint=0.8)
    upper_h = middle_h // 2
    shifted = EYE_LEVEL_PHOTOS[3:] + EYE_LEVEL_PHOTOS[:3]
    middle = np.concatenate(
        [_band(EYE_LEVEL_PHOTOS, width, upper_h), _band(shifted, width, middle_h - upper_h)],
        axis=0,
    )
    floor = _band(FLOOR_TEXTURES, width, floor_h, tint=0.7)
    return np.ascontiguousarray(np.concatenate([ceiling, middle, floor], axis=0))


def skin_tone(person_id: str) -> tuple[int, int, int]:
    """The RGB skin colour of a person: stable for an id across runs."""
    return SKIN_TONES[zlib.crc32(person_id.encode()) % len(SKIN_TONES)]


def draw_face(frame: Image, view: PersonView) -> None:
    """Draw a face (skin ellipse, eyes, mouth) at ``view``'s pixel position, in place.

    The pupils look at the camera when the person looks at the robot, aside otherwise.
    """
    cx, cy = view.x_px, view.y_px
    ax = max(2.0, view.width_px / 2.0)
    ay = max(2.0, view.height_px / 2.0 * 1.25)
    centre = (round(cx), round(cy))
    cv2.ellipse(
        frame,
        centre,
        (round(ax), round(ay)),
        0.0,
        0.0,
        360.0,
        skin_tone(view.person.id),
        thickness=-1,
        lineType=cv2.LINE_AA,
    )
    eye_dx, eye_dy = 0.38 * ax, 0.2 * ay
    eye_r = max(1, round(0.18 * ax))
    pupil_r = max(1, round(0.09 * ax))
    shift = 0.0 if view.looking else 0.08 * ax
    for side in (-1.0, 1.0):
        ex, ey = cx + side * eye_dx, cy - eye_dy
        cv2.circle(frame, (round(ex), round(ey)), eye_r, (250, 250, 250), -1, cv2.LINE_AA)
        cv2.circle(frame, (round(ex + shift), round(ey)), pupil_r, (30, 20, 10), -1, cv2.LINE_AA)
    mouth = (round(cx), round(cy + 0.45 * ay))
    axes = (max(1, round(0.3 * ax)), max(1, round(0.1 * ay)))
    open_deg = 360.0 if view.speaking else 180.0
    cv2.ellipse(frame, mouth, axes, 0.0, 0.0, open_deg, (150, 40, 40), -1, cv2.LINE_AA)


OBJECT_RIM = 0.3
"""The dark rim of a drawn object, as a fraction of its radius."""

_RIM_COLOUR = (20, 20, 20)


def draw_object(frame: Image, view: ObjectView) -> None:
    """Draw an object at ``view``'s pixel position, in place: a disc of its colour
    inside a dark rim, so that it stands out (and its motion shows) on any background."""
    centre = (round(view.x_px), round(view.y_px))
    rx, ry = max(1.0, view.rx_px), max(1.0, view.ry_px)
    inner = 1.0 - OBJECT_RIM
    cv2.ellipse(
        frame, centre, (round(rx), round(ry)), 0.0, 0.0, 360.0, _RIM_COLOUR, -1, cv2.LINE_AA
    )
    cv2.ellipse(
        frame,
        centre,
        (max(1, round(inner * rx)), max(1, round(inner * ry))),
        0.0,
        0.0,
        360.0,
        view.object.colour,
        -1,
        cv2.LINE_AA,
    )


class SimCamera:
    """Renders frames of one camera from a :class:`Panorama` and the people in view.

    ``lens``: the camera as it really is (true fields of view, distortion); by default
    ``spec`` itself, undistorted. The views given to :meth:`render` must have been
    projected with the same lens (:class:`attention_bt.sim.world.World` does so).
    """

    def __init__(
        self, spec: CameraSpec, panorama: Panorama | None = None, lens: Lens | None = None
    ) -> None:
        self.lens = lens if lens is not None else Lens(spec)
        self.spec = self.lens.spec
        self.panorama = panorama if panorama is not None else Panorama()

    def render(
        self,
        world_yaw: float,
        pitch: float,
        views: Sequence[PersonView] = (),
        objects: Sequence[ObjectView] = (),
    ) -> Image:
        """An RGB frame (H x W x 3, uint8, C-contiguous) for the camera's world yaw, pitch.

        ``objects`` (far away) are drawn first, then ``views`` farthest first so nearer
        faces cover farther ones; only those that touch the image are drawn.
        """
        spec = self.spec
        if self.lens.distorts:
            frame = self.panorama.remap(world_yaw, pitch, self.lens)
        else:
            window = self.panorama.window(world_yaw, pitch, spec.hfov, spec.vfov)
            frame = _u8(
                cv2.resize(window, (spec.width, spec.height), interpolation=cv2.INTER_LINEAR)
            )
        for obj in objects:
            if abs(obj.dyaw) >= math.pi / 2.0:
                continue
            if -obj.rx_px < obj.x_px < spec.width + obj.rx_px and (
                -obj.ry_px < obj.y_px < spec.height + obj.ry_px
            ):
                draw_object(frame, obj)
        for view in sorted(views, key=lambda v: -v.distance):
            if abs(view.dyaw) >= math.pi / 2.0:
                continue
            if not (
                -view.width_px < view.x_px < spec.width + view.width_px
                and -view.height_px < view.y_px < spec.height + view.height_px
            ):
                continue
            draw_face(frame, view)
        return frame
