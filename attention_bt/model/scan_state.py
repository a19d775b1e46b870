"""What scanning keeps between ticks, as plain data (no py_trees): the newest saliency
map and the pose of its image, the fixation under way, and :class:`ScanState`, which
holds them with the memory and the frames watched for motion. ``BeginScanning`` makes
one fresh each time scanning starts; the leaves in
:mod:`attention_bt.behaviours.scanning` read and update it.

Places are remembered and fixated as world (odometry-frame) directions
(:class:`~attention_bt.model.geometry.WorldAngles`), so base turns made meanwhile do
not move them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import (
    CameraSpec,
    HeadAngles,
    Heading,
    WorldAngles,
    to_world,
    wrap_angle,
)
from attention_bt.model.memory import AttentionMemory
from attention_bt.model.motion_watch import MotionWatch, apart
from attention_bt.model.movement import Blob, Motion


@dataclass
class ScanMap:
    """The newest saliency map and the frame it came from."""

    saliency: npt.NDArray[np.float32]  # with faces raised; without saliency: faces alone
    camera: CameraSpec  # the configured camera at this frame's image size
    head: HeadAngles  # joint angles when the image was taken
    heading: Heading  # the base's world heading then (None: no pose yet)
    frame: int  # frames processed so far (the memory's clock)
    seq: int  # the camera frame's sequence number
    stamp: float  # when the image was taken
    motion: Motion | None = None  # since the frame paired with it (None: no fresh pair)
    moving: tuple[Blob, ...] = ()  # moving places in this image (the last MOTION_HOLD_S)
    salient: bool = True  # the spectral residual is in the map (saliencyStimulus then)

    @property
    def gaze(self) -> WorldAngles:
        """The camera's world (odometry-frame) direction when the image was taken: the
        frame in which scanning remembers places."""
        return to_world(self.head, self.heading)


@dataclass(frozen=True)
class ScanFixation:
    """The fixation scanning chose last: its world direction, whether the winner was
    motion, whether it was chosen because motion interrupted the one before, when."""

    target: WorldAngles
    on_motion: bool
    after_interrupt: bool
    at: float  # clock time of the choice
    seen: WorldAngles | None = None  # a moving winner led: where it was seen

    def off(self, direction: WorldAngles) -> float:
        """How far (rad) a world direction is from this fixation: from its target, or
        from the way between where a led moving winner was seen and the target."""
        if self.seen is None:
            return apart(direction, self.target)
        return _off_segment(direction, self.seen, self.target)


class ScanState:
    """What scanning keeps between ticks (``scan_state``): memory, the newest map, the
    last frames, moving places and the moving thing's track (``watch``, for motion), the
    fixation under way, when someone was last seen. Made fresh by :class:`BeginScanning`
    each time the mode starts."""

    def __init__(self, config: AttentionConfig) -> None:
        self.memory = AttentionMemory.for_scanning(config)
        self.latest: ScanMap | None = None
        self.watch = MotionWatch()  # the last frames, moving places, the track
        self.frames = 0
        self.last_winner: tuple[float, float] | None = None  # image pixels, diagnostics
        self.seen_at: float | None = None  # clock time of the last mutual gaze
        self.fixation: ScanFixation | None = None
        self.interrupted = False  # motion just interrupted a fixation: the next is chosen
        self.motion_fixations = 0  # fixations whose winner was motion

    def summary(self, now: float) -> str:
        """One line for the live tree: frames mapped and places remembered."""
        mapped = "no frame mapped yet" if self.latest is None else f"{self.frames} frames mapped"
        n = self.motion_fixations
        moved = f"; {n} fixations on motion" if n else ""
        return f"{mapped}; {len(self.memory)} places habituated or inhibited{moved}"


def _off_segment(p: WorldAngles, a: WorldAngles, b: WorldAngles) -> float:
    """Angular distance (rad) of ``p`` from the segment ``a``-``b`` (yaw, pitch plane)."""
    bx, by = wrap_angle(b.yaw - a.yaw), b.pitch - a.pitch
    px, py = wrap_angle(p.yaw - a.yaw), p.pitch - a.pitch
    length2 = bx * bx + by * by
    f = 0.0 if length2 <= 0.0 else min(1.0, max(0.0, (px * bx + py * by) / length2))
    return math.hypot(px - f * bx, py - f * by)
