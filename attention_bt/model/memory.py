"""Attention memory: habituation and inhibition of return (D5.3 section 4.3).

One concept: past winners make their location less attractive for a while. They are
stored as world (odometry-frame) directions, head-relative angle plus the joint angles
and the base heading at image time, so a remembered location stays put in the room
while the head and the base move,
and each frame they are brought back into the current image (D5.3 section 4.3): a
map cell is covered by an entry when the direction of the cell's centre, through
:meth:`attention_bt.model.geometry.CameraSpec.cell_directions` and the joint angles of the current
image, lies within ``radius`` of it. That is the paper's projection done from the
pixel side, which keeps the disc round in angles whatever the pixel model.

Time is a frame counter passed in by the caller (never the wall clock), and frames
only move forward: every call that takes a ``frame`` first forgets the entries whose
window has ended. For an entry remembered at frame ``f0`` and the current frame ``f``
(``age = f - f0``):

- ``0 <= age < habituation_frames``: habituated. Scanning lowers the salience by
  ``rate * (age + 1)`` (subtracted, clipped at 0): 0.1, 0.2, ... per frame. The social
  variant multiplies the salience by ``factor`` instead.
- ``habituation_frames <= age < habituation_frames + ior_frames``: blocked (0).
- afterwards: forgotten.

An entry covers the directions within ``radius`` (angular distance in yaw and pitch,
radians) of its own. Where several cover one place, blocking wins, otherwise the
strongest habituation counts (largest subtraction, smallest factor): remembering the
same place every frame does not compound.

The memory holds whatever frame its caller stores directions in; the behaviours
store world (odometry-frame) directions and project them with the head's world
direction at image time (joint angles plus the base heading), so a base turn, made by
any mode, leaves remembered places where they are in the room.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import CameraSpec, WorldAngles, wrap_angle

FloatMap = npt.NDArray[np.float32]
BoolMap = npt.NDArray[np.bool_]
_F64 = npt.NDArray[np.float64]


@dataclass(frozen=True)
class MemoryEntry:
    """A remembered winner: its world (odometry-frame) direction (radians) and the
    frame it won."""

    angles: WorldAngles
    frame: int


_TWO_PI = 2.0 * math.pi
_BLOCKED = 1e30  # the "subtraction" of a blocked entry: whatever the salience, 0 is left


@dataclass(frozen=True)
class _Active:
    """The entries acting at one frame, as arrays (internal).

    ``cut`` unifies both variants: subtractive memory lowers the salience ``s`` to
    ``max(0, s - cut)``, multiplicative memory to ``s * (1 - cut)``; where several
    entries cover a place the largest ``cut`` counts. Blocked entries have the
    largest possible cut (``_BLOCKED``, or 1 for the multiplicative variant).
    """

    yaw: _F64
    pitch: _F64
    cut: _F64


class AttentionMemory:
    """Habituation then inhibition of return around past winners, in world angles.

    ``rate``: salience subtracted per frame of age (scanning: 0.1). ``habituation_frames``
    and ``ior_frames``: lengths of the two windows. ``radius``: angular radius (rad) of
    the place an entry covers. ``factor``: if given, habituation multiplies the
    salience by it instead of subtracting (social mode) and ``rate`` is unused.
    Bad arguments raise ValueError naming the argument and value.
    """

    def __init__(
        self,
        rate: float,
        habituation_frames: int,
        ior_frames: int,
        radius: float,
        *,
        factor: float | None = None,
    ) -> None:
        if not (math.isfinite(rate) and rate >= 0.0):
            raise ValueError(f"AttentionMemory: rate = {rate!r}, expected a number >= 0")
        for name, frames in (
            ("habituation_frames", habituation_frames),
            ("ior_frames", ior_frames),
        ):
            if int(frames) != frames or frames < 0:
                raise ValueError(
                    f"AttentionMemory: {name} = {frames!r}, expected a whole number >= 0"
                )
        if not (math.isfinite(radius) and radius > 0.0):
            raise ValueError(f"AttentionMemory: radius = {radius!r}, expected an angle > 0 (rad)")
        if factor is not None and not (math.isfinite(factor) and 0.0 <= factor <= 1.0):
            raise ValueError(f"AttentionMemory: factor = {factor!r}, expected 0 <= factor <= 1")
        self.rate = float(rate)
        self.habituation_frames = int(habituation_frames)
        self.ior_frames = int(ior_frames)
        self.radius = float(radius)
        self.factor = None if factor is None else float(factor)
        self._yaw: _F64 = np.empty(0)
        self._pitch: _F64 = np.empty(0)
        self._frame: _F64 = np.empty(0)  # float: ages come out float, no casts
        self._basis_key: tuple[int, int, CameraSpec, float, float] | None = None
        self._basis_cache: FloatMap = np.empty((4, 0), np.float32)
        self._d2: FloatMap = np.empty((0, 0), np.float32)
        self._coeffs: FloatMap = np.ones((0, 4), np.float32)

    @classmethod
    def for_scanning(cls, config: AttentionConfig) -> AttentionMemory:
        """Scanning (D5.3 4.3): minus ``habituation_rate`` per frame for
        ``habituation_frames`` frames, then blocked for ``ior_frames`` frames."""
        return cls(
            config.habituation_rate,
            config.habituation_frames,
            config.ior_frames,
            config.habituation_radius,
        )

    @classmethod
    def for_social(cls, config: AttentionConfig) -> AttentionMemory:
        """Social (D5.3 4.5): a winner of the last ``social_habituation_frames`` frames
        has its salience multiplied by ``social_habituation_factor``; nothing is blocked."""
        return cls(
            0.0,
            config.social_habituation_frames,
            0,
            config.habituation_radius,
            factor=config.social_habituation_factor,
        )

    def retune(self, other: AttentionMemory) -> None:
        """Take ``other``'s windows, rate, radius and factor, keeping what is remembered
        (live tuning: the entries' ages and places do not change, what they do does)."""
        self.rate = other.rate
        self.habituation_frames = other.habituation_frames
        self.ior_frames = other.ior_frames
        self.factor = other.factor
        if other.radius != self.radius:
            self.radius = other.radius
            self._basis_key = None  # the cached cell directions are in radii

    # --- the record ------------------------------------------------------------------

    @property
    def window(self) -> int:
        """Frames an entry is remembered: habituation then inhibition of return."""
        return self.habituation_frames + self.ior_frames

    @property
    def entries(self) -> tuple[MemoryEntry, ...]:
        """The remembered winners, oldest first (a copy, for diagnostics and drawing)."""
        return tuple(
            MemoryEntry(WorldAngles(float(y), float(p)), int(f))
            for y, p, f in zip(self._yaw, self._pitch, self._frame, strict=True)
        )

    def __len__(self) -> int:
        return int(self._frame.size)

    def remember(self, world: WorldAngles, frame: int) -> None:
        """Record a winner at world direction ``world`` chosen at ``frame``.

        Non-finite angles raise ValueError: nothing non-finite enters the memory.
        """
        if not world.is_finite:
            raise ValueError(f"AttentionMemory.remember: non-finite direction {world}")
        self.prune(frame)
        self._yaw = np.append(self._yaw, wrap_angle(world.yaw))
        self._pitch = np.append(self._pitch, float(world.pitch))
        self._frame = np.append(self._frame, float(frame))

    def forget_all(self) -> None:
        """Forget every entry (e.g. on a mode change or after the base turned)."""
        self._yaw = np.empty(0)
        self._pitch = np.empty(0)
        self._frame = np.empty(0)

    def prune(self, frame: int) -> None:
        """Forget the entries whose window has ended by ``frame``."""
        if self._frame.size:
            self._prune_ages(frame - self._frame)

    def _prune_ages(self, age: _F64) -> _F64:
        if age.size == 0 or age.max() < self.window:
            return age
        keep = age < self.window
        self._yaw = self._yaw[keep]
        self._pitch = self._pitch[keep]
        self._frame = self._frame[keep]
        return age[keep]

    def _active(self, frame: int) -> _Active:
        """Prune, then the entries acting at ``frame`` and their cuts."""
        age = self._prune_ages(frame - self._frame)
        yaw, pitch = self._yaw, self._pitch
        if age.size and age.min() < 0:  # entries "from the future" do nothing yet
            live = age >= 0
            age, yaw, pitch = age[live], yaw[live], pitch[live]
        if self.factor is None:
            cut = age * self.rate + self.rate  # rate * (age + 1)
            cut[age >= self.habituation_frames] = _BLOCKED
        else:
            cut = np.full(age.shape, 1.0 - self.factor)
            cut[age >= self.habituation_frames] = 1.0
        return _Active(yaw, pitch, cut)

    # --- discrete directions (social candidates) -------------------------------------

    def factor_at(self, world: WorldAngles, frame: int) -> float:
        """How much of its salience a world direction keeps at ``frame``.

        1.0 untouched, 0.0 blocked; the social variant gives ``factor`` while
        habituated. For the subtractive (scanning) variant it is what a salience of 1
        keeps: ``max(0, 1 - rate * (age + 1))``. A non-finite direction gives 0.0.
        """
        if not world.is_finite:
            return 0.0
        act = self._active(frame)
        if act.yaw.size == 0:
            return 1.0
        dyaw = np.remainder(act.yaw - world.yaw + math.pi, 2.0 * math.pi) - math.pi
        dpitch = act.pitch - world.pitch
        near = dyaw * dyaw + dpitch * dpitch <= self.radius * self.radius
        if not near.any():
            return 1.0
        return max(0.0, 1.0 - float(act.cut[near].max()))

    # --- the saliency map ------------------------------------------------------------

    def _cuts(
        self,
        small_shape: tuple[int, int],
        camera: CameraSpec,
        gaze_at_image: WorldAngles,
        frame: int,
        full_shape: tuple[int, int] | None,
        yaw_offset: float,
        pitch_offset: float,
    ) -> FloatMap | None:
        """The cut at every cell of a map of ``small_shape``; None if nothing acts.

        A cell is covered by an entry when the direction at the cell's centre, seen
        from ``gaze_at_image``, is within ``radius`` of the entry. The directions of
        the cell centres come once from
        :meth:`~attention_bt.model.geometry.CameraSpec.cell_directions` (cached, see
        :meth:`_basis`); per frame only the entries move, and the squared angular
        distances of all (entry, cell) pairs are one small matrix product.
        """
        if full_shape is not None and tuple(full_shape) != (camera.height, camera.width):
            raise ValueError(
                f"AttentionMemory: image shape {tuple(full_shape)} does not match camera "
                f"{camera.name} ({camera.height}, {camera.width}): fix the CameraSpec"
            )
        if not gaze_at_image.is_finite:
            raise ValueError(f"AttentionMemory: non-finite gaze {gaze_at_image}")
        act = self._active(frame)
        n = act.yaw.size
        if n == 0:
            return None
        h, w = small_shape
        basis = self._basis(h, w, camera, yaw_offset, pitch_offset)
        if self._d2.shape[0] < n or self._d2.shape[1] != h * w:  # reused: no page faults
            cap = max(n, 16)
            self._d2 = np.empty((cap, h * w), np.float32)
            self._coeffs = np.ones((cap, 4), np.float32)
        d2, coeffs = self._d2[:n], self._coeffs[:n]
        # entries relative to the head at image time, in radii: u (yaw), v (pitch)
        inv_r = 1.0 / self.radius
        u = (np.remainder(act.yaw - (gaze_at_image.yaw - math.pi), _TWO_PI) - math.pi) * inv_r
        v = (act.pitch - gaze_at_image.pitch) * inv_r
        coeffs[:, 1] = -2.0 * u  # |cell - entry|^2 = |cell|^2 - 2 cell.entry + |entry|^2
        coeffs[:, 2] = -2.0 * v
        coeffs[:, 3] = u * u + v * v
        np.matmul(coeffs, basis, out=d2)  # (E, h * w)
        cv2.threshold(d2, 1.0, 1.0, cv2.THRESH_BINARY_INV, dst=d2)  # 1 inside, 0 out
        d2 *= act.cut.astype(np.float32)[:, None]
        cut: FloatMap = d2.max(axis=0).reshape(h, w)
        return cut

    def _basis(
        self, h: int, w: int, camera: CameraSpec, yaw_offset: float, pitch_offset: float
    ) -> FloatMap:
        """(4, h*w) rows [|a|^2, a_yaw, a_pitch, 1], ``a`` the head-relative direction
        of each cell centre of an h x w map in units of ``radius``. Cached per key."""
        key = (h, w, camera, yaw_offset, pitch_offset)
        if self._basis_key != key:
            yaws, pitches = camera.cell_directions((h, w), yaw_offset, pitch_offset)
            gy, gp = np.meshgrid(yaws, pitches)  # directions of the cell centres
            ay, ap = gy.ravel() / self.radius, gp.ravel() / self.radius
            basis = np.stack([ay * ay + ap * ap, ay, ap, np.ones(h * w)])
            self._basis_cache = basis.astype(np.float32)
            self._basis_key = key
        return self._basis_cache

    def apply_to_map(
        self,
        saliency_map: FloatMap,
        camera: CameraSpec,
        gaze_at_image: WorldAngles,
        frame: int,
        full_shape: tuple[int, int] | None = None,
        *,
        yaw_offset: float = 0.0,
        pitch_offset: float = 0.0,
    ) -> FloatMap:
        """A new map with habituation applied and blocked places set to 0.

        ``saliency_map`` is the small map of the image taken with the camera's centre
        at world direction ``gaze_at_image`` (joint angles and base heading then);
        ``full_shape`` (rows, columns) that image's size, which must be the camera's
        (the default). The offsets are the calibration constants used
        when the winners were turned into angles. About 35-55 us for 10 entries on a
        64x48 map (the first call for a new map size or camera builds a cache).
        """
        sal = np.array(saliency_map, dtype=np.float32, copy=True)
        if sal.ndim != 2:
            raise ValueError(f"apply_to_map: expected an HxW map, got shape {sal.shape}")
        h, w = sal.shape
        cut = self._cuts((h, w), camera, gaze_at_image, frame, full_shape, yaw_offset, pitch_offset)
        if cut is None:
            return sal
        if self.factor is None:
            sal -= cut
            np.maximum(sal, np.float32(0.0), out=sal)
        else:
            sal *= np.float32(1.0) - cut
        return sal

    def mask_for_map(
        self,
        small_shape: tuple[int, int],
        camera: CameraSpec,
        gaze_at_image: WorldAngles,
        frame: int,
        full_shape: tuple[int, int] | None = None,
        *,
        blocked_only: bool = False,
        yaw_offset: float = 0.0,
        pitch_offset: float = 0.0,
    ) -> BoolMap:
        """Where on a map of ``small_shape`` the memory acts: True inside any disc.

        For the diagnostic image. ``blocked_only=True`` gives just the blocked places,
        usable as the ``mask`` of :func:`attention_bt.model.saliency.winner_take_all`.
        """
        h, w = small_shape
        cut = self._cuts((h, w), camera, gaze_at_image, frame, full_shape, yaw_offset, pitch_offset)
        if cut is None:
            return np.zeros((h, w), dtype=bool)
        full_cut = _BLOCKED if self.factor is None else 1.0
        mask: BoolMap = cut >= np.float32(full_cut) if blocked_only else cut > 0.0
        return mask
