"""Watching for motion over a stream of camera frames: what scanning and social mode
(nobody to attend) both do with each new frame.

One concept: the state that turns frame differencing of one pair
(:mod:`attention_bt.model.movement`) into motion seen over time. :class:`MotionWatch`
takes each new frame (:func:`grey_frame`: the frame's small grey map, its camera at
the frame's size, the head and base pose of its capture) and

- pairs it with the newest frame at least
  :data:`~attention_bt.model.movement.PAIR_BASELINE_S` older
  (:class:`~attention_bt.model.movement.FrameHistory`) and compares the two,
  compensated for the head's and the base's own turn
  (:func:`~attention_bt.model.movement.motion_between`, ``motionThreshold``), unless
  the head's turn rate changed from the pair before, or did within :data:`SETTLE_S`
  (saccadic suppression: :data:`TURN_RATE_CHANGE`);
- gives the strongest moving thing as a stimulus
  (:class:`~attention_bt.model.movement.MotionBlob`: its base-frame direction at the
  capture, to be brought into a later base frame with
  :func:`~attention_bt.model.geometry.rebase`);
- keeps the moving places for :data:`MOTION_HOLD_S` after the pair that found them,
  brought into each later image, while no newer pair finds any (a frame whose pair
  had nothing to compare, a saccade, or a difference just under the threshold does
  not drop them; older places do not compete with newer ones, which would pull the
  gaze behind a moving thing);
- follows the strongest as one moving thing: sightings within
  :data:`MOTION_TRACK_GATE` of the last one, and no more than :data:`MOTION_HOLD_S`
  after it, are one :class:`~attention_bt.model.pursuit.Track`, whose velocity leads
  the head to where the thing will be.

:meth:`MotionWatch.forget` drops all of it (motion switched off: no frame is kept, so
switching it on again starts from the next frame, never from an old one).

Pure: no py_trees, no ROS. The configuration is read at every frame (live tuning).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import (
    CameraSpec,
    Direction,
    WorldAngles,
    to_world,
    wrap_angle,
)
from attention_bt.model.movement import (
    MAX_PAIR_GAP_S,
    Blob,
    FloatMap,
    FrameHistory,
    GreyFrame,
    Motion,
    MotionBlob,
    camera_turn,
    grey_scale,
    motion_between,
    motion_blob,
    reproject,
)
from attention_bt.model.percepts import CameraFrame
from attention_bt.model.pursuit import Track
from attention_bt.model.saliency import to_small_grey

MOTION_HOLD_S = MAX_PAIR_GAP_S
"""Seconds a moving place stays after the pair that found it, while no newer pair finds
any (brought into each later image): 0.3 s, as long as a pair of frames may be apart."""

TURN_RATE_CHANGE = math.radians(10.0)
"""rad/s: a pair whose camera turn rate differs from the pair before's by more than
this is taken while the head accelerates (a saccade's start or end), and no motion is
read from it or from the pairs of :data:`SETTLE_S` after (saccadic suppression). A
frame's stamp off by ``d`` compensates the turn between two captures with the turn
between two other moments: off by ``d`` times the change of the turn rate between
them, nothing while the head turns steadily, but at a saccade's start several degrees
with frames stamped 60 ms late, and scanning took the residual for motion and sent the
head back to where it had just been."""

SETTLE_S = 0.1
"""Seconds after the last accelerating pair in which motion is not read either: the
pair partners of the next frames still straddle the change of rate."""

MOTION_TRACK_GATE = math.radians(10.0)
"""The strongest motion this close to the last sighting is the same moving thing (its
track, whose velocity leads the head to where it will be when the head gets there)."""


def apart(a: Direction, b: Direction) -> float:
    """Angular distance (rad) between two directions of one frame, yaw and pitch."""
    return math.hypot(wrap_angle(a.yaw - b.yaw), a.pitch - b.pitch)


def grey_frame(image: CameraFrame, camera: CameraSpec, grey: FloatMap | None = None) -> GreyFrame:
    """``image`` as movement compares it: its small grey map (``grey`` when it is made
    already, by :func:`~attention_bt.model.saliency.to_small_grey`), ``camera`` at the
    image's size, the head and base pose of its capture.

    Raises ValueError for an image whose head pose at capture is unknown, or one
    :func:`~attention_bt.model.saliency.to_small_grey` refuses (the message says why).
    """
    if image.head is None:
        raise ValueError("head pose at its capture unknown")
    if grey is None:
        grey = to_small_grey(image.pixels)
    h, w = image.pixels.shape[:2]
    sized = dataclasses.replace(camera, width=w, height=h)
    scale = grey_scale(image.pixels)
    return GreyFrame.from_small(grey, scale, sized, image.head, image.heading, image.stamp)


@dataclass(frozen=True)
class Sighting:
    """What one new frame showed: the motion since its partner (None: no pair to
    compare, see :func:`~attention_bt.model.movement.motion_between`), the moving
    places in this image (its pair's, else those held from the last
    :data:`MOTION_HOLD_S`), and the strongest fresh motion as a stimulus (None: none
    in this frame's pair)."""

    motion: Motion | None
    moving: tuple[Blob, ...]
    strongest: MotionBlob | None


class MotionWatch:
    """The last frames, the moving places of the last moments and the track of the
    strongest moving thing (module docstring)."""

    def __init__(self) -> None:
        self.history = FrameHistory()
        self.recent: tuple[MotionBlob, ...] = ()  # moving places of the last moments
        self.track = Track()  # where the strongest motion was seen: to lead it
        self._rate: tuple[float, float] | None = None  # the last pair's turn rate
        self._unsettled_until = -math.inf  # capture stamp: suppressed until then

    def forget(self) -> None:
        """Drop every frame, moving place and sighting."""
        self.history = FrameHistory()
        self.recent = ()
        self.track = Track()
        self._rate = None
        self._unsettled_until = -math.inf

    def _settled(self, previous: GreyFrame, current: GreyFrame) -> bool:
        """Whether the camera turned between the two captures at about the rate of the
        pair before (:data:`TURN_RATE_CHANGE`), and did for :data:`SETTLE_S`."""
        gap = current.stamp - previous.stamp
        if gap <= 0.0:
            return True
        turn = camera_turn(previous, current)
        rate = (turn[0] / gap, turn[1] / gap)
        last, self._rate = self._rate, rate
        if last is not None and math.hypot(rate[0] - last[0], rate[1] - last[1]) > (
            TURN_RATE_CHANGE
        ):
            self._unsettled_until = current.stamp + SETTLE_S
        return current.stamp >= self._unsettled_until

    def see(self, current: GreyFrame, config: AttentionConfig) -> Sighting:
        """Compare ``current`` (the newest frame) with its partner and keep it."""
        previous = self.history.partner(current)
        self.history.add(current)
        motion = None
        if previous is not None and self._settled(previous, current):
            motion = motion_between(previous, current, config.motion_threshold)
        offsets = (config.x_offset_to_head_yaw, config.y_offset_to_head_pitch)
        moving = self._moving(motion, current, offsets)
        blob = None if motion is None else motion.strongest
        if blob is None:
            return Sighting(motion, moving, None)
        found = motion_blob(blob, current, *offsets)
        self._follow(found)
        return Sighting(motion, moving, found)

    def _follow(self, found: MotionBlob) -> None:
        """Adds the strongest motion to the track of the moving thing, or starts a new
        track when it is too far from the last sighting or that one is too old."""
        world = to_world(found.direction, found.heading)
        if self.track.sightings:
            stamp, yaw, pitch, _ = self.track.sightings[-1]
            lost = found.stamp - stamp > MOTION_HOLD_S
            if lost or apart(world, WorldAngles(yaw, pitch)) > MOTION_TRACK_GATE:
                self.track = Track()
        self.track.add(found.stamp, world)

    def _moving(
        self, motion: Motion | None, current: GreyFrame, offsets: tuple[float, float]
    ) -> tuple[Blob, ...]:
        """The moving places of the newest frame: its pair's blobs; when it has none,
        those of the last pair that had some, no older than :data:`MOTION_HOLD_S`,
        brought into this image."""
        if motion is not None and motion.blobs:
            self.recent = tuple(motion_blob(b, current, *offsets) for b in motion.blobs)
            return motion.blobs
        self.recent = tuple(m for m in self.recent if current.stamp - m.stamp <= MOTION_HOLD_S)
        earlier = (
            reproject(m, current.camera, current.head, current.heading, *offsets)
            for m in self.recent
        )
        return tuple(b for b in earlier if b is not None)
