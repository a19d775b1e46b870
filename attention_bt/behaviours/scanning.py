"""Scanning (D5.3 sections 3.8 and 4.3): look around at what is salient, faces first.

Each new camera frame becomes a spectral-residual saliency map, with faces raised,
and is compared with the frame about 0.1 s before it for motion
(:mod:`attention_bt.model.movement`: frame differencing compensated for the head's
and the base's own turn). When a fixation ends, habituation and inhibition of return
(stored in base-frame angles, projected into the current image) are applied, moving
places are raised by ``motionSaliencyBoost`` (after the memory: something that moves
draws the eye even where the robot has just looked), everything outside the scanning
range is masked out, and winner-take-all picks the next place to look. The memory's
frame counter counts camera frames processed, as in the specification.

Motion does not wait for the fixation under way to end: when fresh motion appears in
the scanning range more than :data:`MOTION_REFIXATE` from where the robot fixates,
:class:`UpdateSaliency` fails for one tick, which invalidates the fixation (its head
move is cancelled), and the next tick selects again, as a person turns to what moves.
A moving place stays on the map for
:data:`~attention_bt.model.motion_watch.MOTION_HOLD_S` after it was seen (unless
newer motion replaces it), and a moving winner is led (by at most
:data:`MOTION_LEAD_MAX`): the head aims where the thing will be when the head gets there
(the velocity of its track, :mod:`attention_bt.model.pursuit`). The frames, the moving
places and the track are kept by :class:`~attention_bt.model.motion_watch.MotionWatch`,
which social mode uses too.

Stimulus control (read every tick, so a switch takes effect on the next one):

- ``saliencyStimulus false``: no spectral residual is computed; the map scanning
  chooses from is empty but for the faces raised on it (while ``faceStimulus``) and
  the moving places (while ``motionStimulus``). When none of them is in view, scanning
  looks round its range as it does when nothing in view is salient (the least
  remembered of its two edges and its centre, held ``scanningFixationTime`` each), as
  a person looking for someone with nothing catching their eye looks round: what is
  still switched on can only be found where the camera points. With faces and motion
  switched off too nothing could ever be found, and the head stays where it is
  (:class:`SelectScanTarget` says so and fails, as it does while waiting).
- ``motionStimulus false``: no frame differencing (no frame is kept for it), no
  moving place raised on the map, no interrupt, and ``motion`` stays None.

A map made before a ``saliencyStimulus`` switch is not chosen from: the selection waits
for the next frame (a tick or two).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from py_trees.common import Status

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.behaviours.begin import BeginMode
from attention_bt.blackboard import DEFAULT_NAMESPACE, AttentionStatus, Diagnostics, GazeGoal
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import (
    CameraSpec,
    HeadAngles,
    WorldAngles,
    captured_in_world,
    from_world,
    head_to_base,
    known_heading,
    pixel_to_head_array,
    rebase,
    to_world,
    wrap_angle,
)
from attention_bt.model.limits import PEPPER_HEAD
from attention_bt.model.memory import AttentionMemory
from attention_bt.model.motion import move_duration
from attention_bt.model.motion_watch import MOTION_TRACK_GATE, apart, grey_frame
from attention_bt.model.movement import MotionBlob, raise_motion
from attention_bt.model.percepts import CameraFrame, FaceFrame, engaged_face
from attention_bt.model.pursuit import LEAD_S
from attention_bt.model.saliency import (
    SpectralResidual,
    raise_faces,
    scale_to_image,
    to_small_grey,
    winner_take_all,
)
from attention_bt.model.scan_state import ScanFixation, ScanMap, ScanState

EDGE_CELLS = 2  # small-map cells at each border that never win (DFT wrap-around)
DISCOVERY_HOLD_S = 1.0  # scanning/2 stays up this long after the person is last seen
MOTION_LEAD_MAX = math.radians(5.0)
"""A moving winner is led by at most this much: blob centroids jitter by a few degrees
(so does the velocity fitted to them), and a thing may stop before the head arrives."""
MOTION_REFIXATE = math.radians(8.0)
"""Fresh motion further than this from the fixation under way interrupts it (nearer,
the robot already looks at it: the camera's centre is within the 8 deg a person's
gaze is taken to be on a thing)."""
FACE_CORE = 0.25
"""With ``saliencyStimulus`` off, what is left of the map below this fraction of
``faceSaliencyBoost`` (after the memory) counts as nothing: it is the edge of a face's
bump, not a face (the edge of one just looked at, outside the habituation radius,
would otherwise win with nothing under it and send the head a few degrees beside it).
The same quarter makes a winner "motion" (:func:`~attention_bt.model.movement.raise_motion`)."""


class BeginScanning(BeginMode):
    """Starts scanning from a clean state: no map, no memory, no goal, no motion (and
    nothing another mode wrote: :class:`BeginMode`). Always SUCCESS."""

    def __init__(
        self,
        config: AttentionConfig,
        name: str = "Begin scanning",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self.config = config

    def begin(self) -> str:
        self.set("scan_state", ScanState(self.config))
        return "scanning: no map, nothing remembered"


def _scan_state(behaviour: AttentionBehaviour) -> ScanState | None:
    state = behaviour.get("scan_state")
    return state if isinstance(state, ScanState) else None


class UpdateSaliency(AttentionBehaviour):
    """Turns each new camera frame into a saliency map with faces raised, and finds what
    moved since the frame about 0.1 s before it
    (:class:`~attention_bt.model.motion_watch.MotionWatch`, ``motionThreshold``; pairs
    further apart than :data:`~attention_bt.model.movement.MAX_PAIR_GAP_S` give none).
    With ``saliencyStimulus`` off the map holds the faces alone (no spectral residual);
    with ``motionStimulus`` off nothing is compared and no frame is kept for it.

    Writes the map to ``scan_state`` and the strongest fresh motion to ``motion``
    (None when the newest frame shows none, no frame is fresh, or motion is off).
    SUCCESS, or FAILURE for one tick when fresh motion in the scanning range is more than
    :data:`MOTION_REFIXATE` from the fixation under way (unless that fixation was chosen
    after such an interrupt and the winner was not motion): the fixation is invalidated
    and the next tick selects again. Scanning goes on with the last map, or waits for
    the first image in :class:`SelectScanTarget`.
    """

    READS = ("image", "faces", "pose", "scan_state", "tick")
    WRITES = ("scan_state", "motion", "handover")

    def __init__(
        self,
        config: AttentionConfig,
        name: str = "Update saliency",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self.config = config
        self.camera = config.camera_spec()
        self.saliency = SpectralResidual()  # reusable buffers, not state

    def update(self) -> Status:
        state = _scan_state(self)
        if state is None:
            return self.says(Status.FAILURE, "scanning has not begun: no scan_state")
        self.set("handover", None)  # raised only for the tick that interrupts
        c = self.config
        if not c.motion_stimulus:
            state.watch.forget()  # no frame kept: switched on again, it starts afresh
            self.set("motion", None)
        image: CameraFrame | None = self.get("image")
        if image is None:
            self.set("motion", None)
            return self.says(Status.SUCCESS, "no fresh camera frame")
        latest = state.latest
        if latest is not None and latest.seq == image.seq:
            return self.says(Status.SUCCESS, f"frame {image.seq} already mapped")
        head = image.head
        if head is None:
            self.set("motion", None)
            return self.says(
                Status.SUCCESS, f"frame {image.seq}: head pose at its capture unknown: skipped"
            )
        try:
            grey = to_small_grey(image.pixels, self.saliency.width)
        except ValueError as err:
            self.set("motion", None)
            return self.says(Status.SUCCESS, f"frame {image.seq} refused: {err}")
        current = grey_frame(image, self.camera, grey)
        camera = current.camera
        salient = c.saliency_stimulus
        small = self.saliency.of_small_grey(grey) if salient else np.zeros_like(grey)
        h, w = image.pixels.shape[:2]
        faces: FaceFrame | None = self.get("faces")
        n_faces = 0
        if faces is not None and faces.faces:
            xy = np.array([(f.x, f.y) for f in faces.faces], dtype=np.float64)
            small = raise_faces(small, xy, (h, w), c.face_saliency_boost)
            n_faces = len(faces.faces)
        seen = state.watch.see(current, c) if c.motion_stimulus else None
        state.frames += 1
        state.latest = ScanMap(
            small,
            camera,
            head,
            image.heading,
            state.frames,
            image.seq,
            image.stamp,
            None if seen is None else seen.motion,
            () if seen is None else seen.moving,
            salient,
        )
        without = "" if salient else " without saliency (switched off)"
        mapped = f"frame {image.seq} mapped{without}, {n_faces} faces raised"
        if seen is None:
            return self.says(Status.SUCCESS, f"{mapped}; motion switched off")
        found = seen.strongest
        self.set("motion", found)
        if found is None:
            return self.says(Status.SUCCESS, mapped)
        where = f"motion at pixel ({found.x:.0f}, {found.y:.0f}), strength {found.strength:.2f}"
        away = self._interrupts(state, found, camera, small.shape)
        if away is None:
            return self.says(Status.SUCCESS, f"{mapped}, {where}")
        state.interrupted = True
        # the head's move runs on: the next goal retargets it (this tick's only: a
        # mode that starts next tick must not inherit the flag)
        self.set("handover", self.get("tick"))
        return self.says(
            Status.FAILURE,
            f"frame {image.seq}: {where}, {math.degrees(away):.0f} deg from the fixation: "
            "a new fixation",
        )

    def _interrupts(
        self,
        state: ScanState,
        found: MotionBlob,
        camera: CameraSpec,
        shape: tuple[int, ...],
    ) -> float | None:
        """How far (rad) ``found`` is from the fixation under way, if it interrupts it:
        only motion that :class:`SelectScanTarget` could choose does."""
        fixation = state.fixation
        if fixation is None or state.interrupted:
            return None  # nothing under way, or a new fixation is being chosen anyway
        if fixation.after_interrupt and not fixation.on_motion:
            return None  # motion lost to something more salient: let that fixation be
        h, w = shape[0], shape[1]
        col, row = int(found.x * w / camera.width), int(found.y * h / camera.height)
        if not (EDGE_CELLS <= col < w - EDGE_CELLS and EDGE_CELLS <= row < h - EDGE_CELLS):
            return None  # on the map's edge, where nothing is ever chosen
        c = self.config
        d = found.direction
        if abs(d.yaw) > c.scan_yaw_limit or not c.scan_pitch_min <= d.pitch <= c.scan_pitch_max:
            return None  # outside the scanning range: scanning will not look there
        away = fixation.off(captured_in_world(d, found.heading, self.heading()))
        return away if away > MOTION_REFIXATE else None


class SelectScanTarget(AttentionBehaviour):
    """Picks the most salient place within the scanning range that memory allows, moving
    places raised by ``motionSaliencyBoost`` after the memory (while ``motionStimulus``).

    Writes the goal and remembers the winner (and the fixation, in ``scan_state``); the
    feedback starts "motion at pixel ..." when the winner is a moving place. Nothing
    selectable in view: the least remembered of the range's edges and centre. FAILURE
    before the first camera frame (the original aborted there), when everything in
    range is inhibited, for a map made before ``saliencyStimulus`` was switched (until
    the next frame), and while saliency, faces and motion are all switched off (the goal
    is None: nothing could be found, the head stays where it is).
    """

    READS = ("pose", "scan_state")
    WRITES = ("goal", "diagnostics", "scan_state")

    def __init__(
        self,
        config: AttentionConfig,
        name: str = "Select scan target",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self.config = config
        self._state: ScanState | None = None
        self._range_cache: dict[tuple[int, int, float, float, int, int], npt.NDArray[np.bool_]] = {}

    def _out_of_range(self, scan: ScanMap) -> npt.NDArray[np.bool_]:
        """Cells whose absolute direction is outside the scanning range (True = masked)."""
        h, w = scan.saliency.shape
        key = (
            h,
            w,
            round(scan.head.yaw, 3),
            round(scan.head.pitch, 3),
            scan.camera.width,
            scan.camera.height,
        )
        cached = self._range_cache.get(key)
        if cached is not None:
            return cached
        dyaw, dpitch = scan.camera.cell_directions(
            (h, w), self.config.x_offset_to_head_yaw, self.config.y_offset_to_head_pitch
        )
        yaw = scan.head.yaw + dyaw
        pitch = scan.head.pitch + dpitch
        yaw_bad = np.abs(yaw) > self.config.scan_yaw_limit
        pitch_bad = (pitch < self.config.scan_pitch_min) | (pitch > self.config.scan_pitch_max)
        mask = pitch_bad[:, None] | yaw_bad[None, :]
        # The DFT treats the image as wrapping round at its edges, so the map's outer
        # cells light up with edge artefacts: they are never a place to look.
        m = EDGE_CELLS
        mask[:m, :] = mask[-m:, :] = mask[:, :m] = mask[:, -m:] = True
        if len(self._range_cache) > 64:
            self._range_cache.clear()
        self._range_cache[key] = mask
        return mask

    @property
    def state(self) -> ScanState:
        assert self._state is not None, "update() sets the state before using it"
        return self._state

    def update(self) -> Status:
        self._state = _scan_state(self)
        if self._state is None:
            return self.says(Status.FAILURE, "scanning has not begun: no scan_state")
        self._state.memory.retune(AttentionMemory.for_scanning(self.config))  # tuned live
        c = self.config
        if not (c.saliency_stimulus or c.face_stimulus or c.motion_stimulus):
            self.state.interrupted = False
            self.set("goal", None)
            return self.says(
                Status.FAILURE,
                "saliency, faces and motion all switched off: nothing to look for, "
                "the head stays where it is",
            )
        scan = self.state.latest
        waiting = self._waiting(scan)
        if scan is None or waiting is not None:
            return self.says(Status.FAILURE, waiting or "waiting for the first camera frame")
        weighted, moving = self._weighted(scan)
        mask = self._out_of_range(scan)
        winner = winner_take_all(weighted, mask)
        after_interrupt, self.state.interrupted = self.state.interrupted, False
        if winner is None:
            return self._fallback(scan, after_interrupt)
        on_motion = moving is not None and bool(moving[int(winner.y), int(winner.x)])
        px = scale_to_image(winner, scan.saliency.shape, (scan.camera.height, scan.camera.width))
        target, leading = self._fixate(scan, (px.x, px.y), on_motion, after_interrupt)
        self._show(scan, weighted, mask, (px.x, px.y))
        why = self._why(winner.value, (px.x, px.y), on_motion, leading)
        self.set("goal", GazeGoal(target, why))
        return self.says(Status.SUCCESS, why)

    def _waiting(self, scan: ScanMap | None) -> str | None:
        """Why no map can be chosen from now (none yet, too old, mapped with saliency
        switched the other way), or None."""
        if scan is None:
            return "waiting for the first camera frame"
        age = self.now() - scan.stamp
        if age > self.config.staleness_s:
            return f"the newest saliency map is {age:.1f} s old: waiting for a frame"
        if scan.salient != self.config.saliency_stimulus:
            switched = "off" if scan.salient else "on"
            return (
                f"saliency switched {switched} since frame {scan.seq} was mapped: "
                "waiting for the next frame"
            )
        return None

    def _weighted(
        self, scan: ScanMap
    ) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.bool_] | None]:
        """The map as memory weighs it (habituation, inhibition of return), with moving
        places raised after it; and where those moving places are (None: none)."""
        c = self.config
        weighted = self.state.memory.apply_to_map(
            scan.saliency,
            scan.camera,
            scan.gaze,
            scan.frame,
            yaw_offset=c.x_offset_to_head_yaw,
            pitch_offset=c.y_offset_to_head_pitch,
        )
        if not c.saliency_stimulus:  # faces alone: their bumps' edges are no place
            core = np.float32(FACE_CORE * c.face_saliency_boost)
            weighted = np.where(weighted >= core, weighted, np.float32(0.0))
        blobs = scan.moving if c.motion_stimulus else ()
        if blobs and c.motion_saliency_boost > 0.0:
            full = (scan.camera.height, scan.camera.width)
            return raise_motion(weighted, blobs, full, c.motion_saliency_boost)
        return weighted, None

    def _fixate(
        self, scan: ScanMap, px: tuple[float, float], on_motion: bool, after_interrupt: bool
    ) -> tuple[HeadAngles, HeadAngles | None]:
        """Fixate the winner at image pixel ``px``: remember it (in the room's frame),
        start the fixation; the goal (base frame of now), and where a moving winner is
        led to (None: not led)."""
        c = self.config
        dyaw, dpitch = pixel_to_head_array(
            np.array([px[0]]),
            np.array([px[1]]),
            scan.camera,
            c.x_offset_to_head_yaw,
            c.y_offset_to_head_pitch,
        )
        then = self._in_range(head_to_base(float(dyaw[0]), float(dpitch[0]), scan.head))
        now_heading = self.heading()
        seen = captured_in_world(then, scan.heading, now_heading)
        leading = self._lead(scan, then) if on_motion else None
        if leading is not None:
            then = self._in_range(leading)
        there = captured_in_world(then, scan.heading, now_heading)
        self.state.memory.remember(there, scan.frame)
        self.state.fixation = ScanFixation(
            there, on_motion, after_interrupt, self.now(), seen if leading is not None else None
        )
        self.state.motion_fixations += int(on_motion)
        self.state.last_winner = px
        return rebase(then, scan.heading, now_heading), leading

    def _show(
        self,
        scan: ScanMap,
        weighted: npt.NDArray[np.float32],
        out_of_range: npt.NDArray[np.bool_],
        px: tuple[float, float],
    ) -> None:
        """The verbose images' data: the weighted map, and a mask that is 1 where memory
        acts and 0.5 outside the scanning range."""
        remembered = self.state.memory.mask_for_map(
            scan.saliency.shape,
            scan.camera,
            scan.gaze,
            scan.frame,
            yaw_offset=self.config.x_offset_to_head_yaw,
            pitch_offset=self.config.y_offset_to_head_pitch,
        )
        shown = np.where(remembered, 1.0, np.where(out_of_range, 0.5, 0.0)).astype(np.float32)
        self.set("diagnostics", Diagnostics(weighted, shown, px))

    def _why(
        self, salience: float, px: tuple[float, float], on_motion: bool, leading: object
    ) -> str:
        remembered = f"{len(self.state.memory)} places remembered"
        at = f"pixel ({px[0]:.0f}, {px[1]:.0f})"
        if on_motion:
            lead = ", leading it" if leading is not None else ""
            return f"motion at {at}, salience {salience:.2f}{lead}; {remembered}"
        if self.config.saliency_stimulus:
            return f"salience {salience:.2f} at {at}; {remembered}"
        return (
            f"faces and motion only (saliency switched off): salience {salience:.2f} "
            f"at {at}; {remembered}"
        )

    def _lead(self, scan: ScanMap, then: HeadAngles) -> HeadAngles | None:
        """Where the moving thing at ``then`` (base frame of ``scan``) will be when the
        head gets there, from its track (:mod:`attention_bt.model.pursuit`); None when
        the winner is not the tracked thing, it did not move in the newest frame, or it
        has no velocity yet."""
        track = self.state.watch.track
        if not track.sightings:
            return None
        stamp, yaw, pitch, _ = track.sightings[-1]
        if stamp < scan.stamp:
            return None  # not seen moving in the newest frame: it may have stopped
        now_heading = self.heading()
        there = captured_in_world(then, scan.heading, now_heading)
        if apart(there, WorldAngles(yaw, pitch)) > MOTION_TRACK_GATE:
            return None
        if track.velocity() is None:
            return None
        amplitude = apart(then, scan.head)
        c = self.config
        lead = move_duration(amplitude, c.peak_head_velocity, PEPPER_HEAD.yaw_velocity) + LEAD_S
        ahead = track.predict(self.now(), lead)
        if ahead is None or ahead == WorldAngles(yaw, pitch):
            return None  # standing still
        step = apart(ahead, there)
        if step > MOTION_LEAD_MAX:  # a noisy velocity, or a thing about to stop
            f = MOTION_LEAD_MAX / step
            ahead = WorldAngles(
                wrap_angle(there.yaw + f * wrap_angle(ahead.yaw - there.yaw)),
                there.pitch + f * (ahead.pitch - there.pitch),
            )
        return from_world(ahead, known_heading(scan.heading, now_heading))

    def _in_range(self, angles: HeadAngles) -> HeadAngles:
        c = self.config
        yaw = min(max(angles.yaw, -c.scan_yaw_limit), c.scan_yaw_limit)
        pitch = min(max(angles.pitch, c.scan_pitch_min), c.scan_pitch_max)
        return HeadAngles(yaw, pitch)

    def _fallback(self, scan: ScanMap, after_interrupt: bool) -> Status:
        """Nothing selectable in view: look at the least-remembered edge of the range."""
        c = self.config
        options = [
            HeadAngles(y, (c.scan_pitch_min + c.scan_pitch_max) / 2)
            for y in (-c.scan_yaw_limit, 0.0, c.scan_yaw_limit)
        ]
        heading = self.heading()
        scores = [self.state.memory.factor_at(to_world(o, heading), scan.frame) for o in options]
        best = max(
            range(len(options)), key=lambda i: (scores[i], abs(options[i].yaw - scan.head.yaw))
        )
        if scores[best] <= 0.0:
            return self.says(Status.FAILURE, "everything in range is inhibited: waiting")
        target = options[best]
        self.state.memory.remember(to_world(target, heading), scan.frame)
        self.state.fixation = ScanFixation(
            to_world(target, heading), False, after_interrupt, self.now()
        )
        turning = f"turning to yaw {math.degrees(target.yaw):+.0f} deg"
        why = f"nothing salient in view: {turning}"
        if not c.saliency_stimulus:
            left = " or ".join(
                kind
                for kind, on in (("face", c.face_stimulus), ("motion", c.motion_stimulus))
                if on
            )
            why = f"saliency switched off and no {left} in view: looking round the range, {turning}"
        self.set("goal", GazeGoal(target, why))
        return self.says(Status.SUCCESS, why)


class ReportDiscovery(AttentionBehaviour):
    """Status scanning/2 while a person with mutual gaze is seen (and a moment after).

    behaviorController's ``IsVisitorDiscovered`` waits for ``scanning/2``. Always
    SUCCESS.
    """

    READS = ("faces", "scan_state")
    WRITES = ("status", "scan_state")

    def __init__(
        self,
        config: AttentionConfig,
        name: str = "Report discovery",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self.config = config

    def update(self) -> Status:
        now = self.now()
        state = _scan_state(self)
        seen_at = state.seen_at if state is not None else None
        within, unknown = self.config.engagement_distance_m, self.config.unknown_depth_m
        found = engaged_face(self.get("faces"), within, unknown, mutual_gaze=True)
        if found is not None:
            if state is not None:
                state.seen_at = now
            face, distance = found
            self.set("status", AttentionStatus("scanning", 2))
            return self.says(
                Status.SUCCESS,
                f"scanning/2: mutual gaze with face {face.index} at {distance:.1f} m",
            )
        if seen_at is not None and now - seen_at <= DISCOVERY_HOLD_S:
            self.set("status", AttentionStatus("scanning", 2))
            return self.says(Status.SUCCESS, "scanning/2: a person was just seen")
        self.set("status", AttentionStatus("scanning", 1))
        return self.says(Status.SUCCESS, "scanning/1: nobody with mutual gaze in view")
