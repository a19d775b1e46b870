"""The world's camera as it really is, which the node may model wrongly (ROS-free).

The node turns pixels into directions with its configured field of view and a model
linear in angle (:class:`attention_bt.model.geometry.CameraSpec`). The simulated
camera uses the same linear model, but with its TRUE field of view (the configured one
times :attr:`~attention_bt.sim.realism.Realism.fov_scale`) and with radial lens
distortion ``k1`` (:attr:`~attention_bt.sim.realism.Realism.distortion_k1`), so a test
can ask how the node copes when its camera model is wrong.

Distortion bends rays before the projection: a ray at normalised image coordinates
``(x, y) = (X/Z, Y/Z)`` (camera frame: X right, Y down, Z forward) is seen along the
ray ``(x, y)(1 + k1 r²)``, ``r² = x² + y²``, and that ray is projected as an
undistorted one would be. In angles (yaw left, pitch down from the optical axis, as
:mod:`attention_bt.sim.views` gives them)::

    x = -tan(yaw)        y = tan(pitch) / cos(yaw)
    yaw' = -atan(x')     pitch' = atan2(y', sqrt(1 + x'²))

With ``k1 = 0`` nothing changes: the projection is exactly the node's. With ``k1 < 0``
(barrel) the mapping ``r -> r (1 + k1 r²)`` turns back at ``r = 1 / sqrt(-3 k1)``; rays
beyond that are not imaged (NaN pixels, which no image contains).

:class:`Lens` projects directions to pixels (face detections, drawn faces and objects)
and :func:`source_map` gives, once per lens and window size, where each pixel of a
distorted frame looks in the undistorted view (a ``cv2.remap`` map for the renderer).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np
import numpy.typing as npt

from attention_bt.model.geometry import CameraSpec

FloatArray = npt.NDArray[np.float64]

_FRONT = math.pi / 2.0 - 1e-6
"""Rays at or beyond this angle from the optical axis (rad) are left as they are (behind
the camera; never in the image)."""

_NEWTON_STEPS = 12
"""Newton iterations when undistorting (quadratic convergence: far more than enough)."""


@dataclass(frozen=True)
class Lens:
    """The world camera: ``spec`` its TRUE size and fields of view, ``k1`` its radial
    distortion (0: none)."""

    spec: CameraSpec
    k1: float = 0.0

    @classmethod
    def of(cls, configured: CameraSpec, fov_scale: float = 1.0, k1: float = 0.0) -> Lens:
        """The world camera whose fields of view are ``fov_scale`` times ``configured``'s.

        ``fov_scale`` 1 keeps ``configured`` itself, so an unscaled world projects
        exactly as the node's model does.
        """
        if not (math.isfinite(fov_scale) and fov_scale > 0.0 and math.isfinite(k1)):
            raise ValueError(f"Lens.of: fov_scale {fov_scale!r} > 0 and a finite k1 {k1!r}")
        spec = configured
        if fov_scale != 1.0:
            spec = replace(
                configured, hfov=configured.hfov * fov_scale, vfov=configured.vfov * fov_scale
            )
        return cls(spec, float(k1))

    @property
    def distorts(self) -> bool:
        return self.k1 != 0.0

    @property
    def max_radius(self) -> float:
        """The largest undistorted normalised radius that is imaged (inf for k1 >= 0)."""
        return math.inf if self.k1 >= 0.0 else 1.0 / math.sqrt(-3.0 * self.k1)

    def distort(self, dyaw: npt.ArrayLike, dpitch: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The directions (yaw left, pitch down, rad) at which rays ``dyaw``, ``dpitch``
        are seen; NaN for rays beyond :attr:`max_radius`."""
        yaw = np.asarray(dyaw, dtype=np.float64)
        pitch = np.asarray(dpitch, dtype=np.float64)
        if not self.distorts:
            return yaw, pitch
        front = (np.abs(yaw) < _FRONT) & (np.abs(pitch) < _FRONT)
        safe_yaw = np.where(front, yaw, 0.0)
        safe_pitch = np.where(front, pitch, 0.0)
        x = -np.tan(safe_yaw)
        y = np.tan(safe_pitch) / np.cos(safe_yaw)
        r2 = x * x + y * y
        scale = 1.0 + self.k1 * r2
        xd, yd = x * scale, y * scale
        out_yaw = np.where(front, -np.arctan(xd), yaw)
        out_pitch = np.where(front, np.arctan2(yd, np.sqrt(1.0 + xd * xd)), pitch)
        folded = front & (r2 > self.max_radius**2)
        return np.where(folded, np.nan, out_yaw), np.where(folded, np.nan, out_pitch)

    def undistort(
        self, dyaw: npt.ArrayLike, dpitch: npt.ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """The inverse of :meth:`distort`: the rays seen at directions ``dyaw``,
        ``dpitch``; NaN where no ray is seen (beyond the barrel's turning point)."""
        yaw = np.asarray(dyaw, dtype=np.float64)
        pitch = np.asarray(dpitch, dtype=np.float64)
        if not self.distorts:
            return yaw, pitch
        xd = -np.tan(yaw)
        yd = np.tan(pitch) * np.sqrt(1.0 + xd * xd)
        rd = np.hypot(xd, yd)
        r = rd.copy()  # solve r (1 + k1 r^2) = rd by Newton's method, from r = rd
        k1 = self.k1
        limit = self.max_radius
        for _ in range(_NEWTON_STEPS):
            f = r * (1.0 + k1 * r * r) - rd
            slope = 1.0 + 3.0 * k1 * r * r
            r = np.where(slope > 1e-9, r - f / np.where(slope > 1e-9, slope, 1.0), r)
            r = np.clip(r, 0.0, limit)
        reached = np.abs(r * (1.0 + k1 * r * r) - rd) <= 1e-9 * np.maximum(1.0, rd)
        ratio = np.where(rd > 0.0, r / np.where(rd > 0.0, rd, 1.0), 1.0)
        x, y = xd * ratio, yd * ratio
        out_yaw = np.where(reached, -np.arctan(x), np.nan)
        out_pitch = np.where(reached, np.arctan2(y, np.sqrt(1.0 + x * x)), np.nan)
        return out_yaw, out_pitch

    def pixels(self, dyaw: npt.ArrayLike, dpitch: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Pixel ``(x, y)`` at which the rays ``dyaw``, ``dpitch`` (rad) appear."""
        yaw, pitch = self.distort(dyaw, dpitch)
        return self.spec.column_of(yaw), self.spec.row_of(pitch)

    def box(
        self,
        dyaw: npt.ArrayLike,
        dpitch: npt.ArrayLike,
        half_yaw: npt.ArrayLike,
        half_pitch: npt.ArrayLike,
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Centre ``(x, y)`` and size ``(width, height)`` in pixels of something seen
        at ``dyaw``, ``dpitch`` with angular half-sizes ``half_yaw``, ``half_pitch``.

        Without distortion the size is the linear model's (``2 half / fov * pixels``);
        with it, the distance between the images of the edges (left and right, top and
        bottom), so a face near the border of a barrel lens comes out smaller.
        """
        yaw = np.asarray(dyaw, dtype=np.float64)
        pitch = np.asarray(dpitch, dtype=np.float64)
        hy = np.asarray(half_yaw, dtype=np.float64)
        hp = np.asarray(half_pitch, dtype=np.float64)
        spec = self.spec
        x, y = self.pixels(yaw, pitch)
        if not self.distorts:
            return x, y, 2.0 * hy / spec.hfov * spec.width, 2.0 * hp / spec.vfov * spec.height
        left, _ = self.pixels(yaw + hy, pitch)
        right, _ = self.pixels(yaw - hy, pitch)
        _, top = self.pixels(yaw, pitch - hp)
        _, bottom = self.pixels(yaw, pitch + hp)
        return x, y, np.abs(right - left), np.abs(bottom - top)


@dataclass(frozen=True)
class SourceMap:
    """Where each pixel of a distorted frame looks in the undistorted window: ``cols``
    and ``rows`` (H x W float32, window pixels, the ``cv2.resize`` pixel-centre
    convention, so k1 -> 0 gives what the resize shows), ``blind`` the flat indices of
    the pixels that see no ray (their map entries are 0), and the range of ``cols``."""

    cols: npt.NDArray[np.float32]
    rows: npt.NDArray[np.float32]
    blind: npt.NDArray[np.intp]
    col_min: float
    col_max: float


@lru_cache(maxsize=8)
def source_map(lens: Lens, window_w: int, window_h: int) -> SourceMap:
    """For each pixel of a distorted frame of ``lens``, where it looks in an undistorted
    ``window_w`` x ``window_h`` view of the true fields of view centred on the optical
    axis (the panorama's window). Computed once per lens and window size (cached)."""
    spec = lens.spec
    u = np.arange(spec.width, dtype=np.float64) + 0.5
    v = np.arange(spec.height, dtype=np.float64) + 0.5
    seen_yaw, seen_pitch = np.meshgrid(spec.yaw_of(u), spec.pitch_of(v))
    yaw, pitch = lens.undistort(seen_yaw, seen_pitch)
    cols = window_w / 2.0 - yaw / spec.hfov * window_w - 0.5
    rows = window_h / 2.0 + pitch / spec.vfov * window_h - 0.5
    seen = np.isfinite(cols) & np.isfinite(rows)
    cols = np.where(seen, cols, 0.0)
    rows = np.where(seen, rows, 0.0)
    return SourceMap(
        cols=np.ascontiguousarray(cols, dtype=np.float32),
        rows=np.ascontiguousarray(rows, dtype=np.float32),
        blind=np.flatnonzero(~seen),
        col_min=float(cols.min()),
        col_max=float(cols.max()),
    )
