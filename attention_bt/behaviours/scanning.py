"""Scanning (D5.3 sections 3.8 and 4.3): look around at what is salient, faces first.

Each new camera frame becomes a spectral-residual saliency map, with faces raised.
When a fixation ends, habituation and inhibition of return (stored in base-frame
angles, projected into the current image) are applied, everything outside the
scanning range is masked out, and winner-take-all picks the next place to look. The
memory's frame counter counts camera frames processed, as in the specification.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import numpy.typing as npt
from py_trees.common import Status

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.blackboard import DEFAULT_NAMESPACE, AttentionStatus, Diagnostics, GazeGoal
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import (
    CameraSpec,
    HeadAngles,
    Pose2D,
    head_to_base,
    pixel_to_head_array,
    rebase,
    to_world,
)
from attention_bt.model.memory import AttentionMemory
from attention_bt.model.percepts import CameraFrame, FaceFrame, engaged_face
from attention_bt.model.saliency import (
    SpectralResidual,
    raise_faces,
    scale_to_image,
    winner_take_all,
)

EDGE_CELLS = 2  # small-map cells at each border that never win (DFT wrap-around)
DISCOVERY_HOLD_S = 1.0  # scanning/2 stays up this long after the person is last seen


@dataclasses.dataclass
class ScanMap:
    """The newest saliency map and the frame it came from."""

    saliency: npt.NDArray[np.float32]
    camera: CameraSpec  # the configured camera at this frame's image size
    head: HeadAngles  # joint angles when the image was taken
    heading: float | None  # the base's world heading then (None: no localisation)
    frame: int  # frames processed so far (the memory's clock)
    seq: int  # the camera frame's sequence number
    stamp: float  # when the image was taken

    @property
    def gaze(self) -> HeadAngles:
        """The camera's world (odometry-frame) direction when the image was taken: the
        frame in which scanning remembers places."""
        return to_world(self.head, self.heading)


class ScanState:
    """What scanning keeps between ticks (``scan_state``): memory, the newest map, when
    someone was last seen. Made fresh by :class:`BeginScanning` each time the mode
    starts."""

    def __init__(self, config: AttentionConfig) -> None:
        self.memory = AttentionMemory.for_scanning(config)
        self.latest: ScanMap | None = None
        self.frames = 0
        self.last_winner: tuple[float, float] | None = None  # image pixels, diagnostics
        self.seen_at: float | None = None  # clock time of the last mutual gaze

    def summary(self, now: float) -> str:
        """One line for the live tree: frames mapped and places remembered."""
        mapped = "no frame mapped yet" if self.latest is None else f"{self.frames} frames mapped"
        return f"{mapped}; {len(self.memory)} places habituated or inhibited"


class BeginScanning(AttentionBehaviour):
    """Starts scanning from a clean state: no map, no memory, no goal. Always SUCCESS."""

    WRITES = ("scan_state", "goal", "diagnostics")

    def __init__(
        self,
        config: AttentionConfig,
        name: str = "Begin scanning",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self.config = config

    def update(self) -> Status:
        self.set("scan_state", ScanState(self.config))
        self.set("goal", None)
        self.set("diagnostics", None)
        return self.says(Status.SUCCESS, "scanning: no map, nothing remembered")


def _scan_state(behaviour: AttentionBehaviour) -> ScanState | None:
    state = behaviour.get("scan_state")
    return state if isinstance(state, ScanState) else None


class UpdateSaliency(AttentionBehaviour):
    """Turns each new camera frame into a saliency map with faces raised.

    Always SUCCESS (scanning goes on with the last map, or waits for the first image
    in :class:`SelectScanTarget`).
    """

    READS = ("image", "faces", "scan_state")
    WRITES = ("scan_state",)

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
        image: CameraFrame | None = self.get("image")
        if image is None:
            return self.says(Status.SUCCESS, "no fresh camera frame")
        latest = state.latest
        if latest is not None and latest.seq == image.seq:
            return self.says(Status.SUCCESS, f"frame {image.seq} already mapped")
        head = image.head
        if head is None:
            return self.says(
                Status.SUCCESS, f"frame {image.seq}: head pose at its capture unknown: skipped"
            )
        try:
            small = self.saliency.small(image.pixels)
        except ValueError as err:
            return self.says(Status.SUCCESS, f"frame {image.seq} refused: {err}")
        h, w = image.pixels.shape[:2]
        camera = dataclasses.replace(self.camera, width=w, height=h)
        faces: FaceFrame | None = self.get("faces")
        n_faces = 0
        if faces is not None and faces.faces:
            xy = np.array([(f.x, f.y) for f in faces.faces], dtype=np.float64)
            small = raise_faces(small, xy, (h, w), self.config.face_saliency_boost)
            n_faces = len(faces.faces)
        state.frames += 1
        state.latest = ScanMap(
            small, camera, head, image.heading, state.frames, image.seq, image.stamp
        )
        return self.says(Status.SUCCESS, f"frame {image.seq} mapped, {n_faces} faces raised")


class SelectScanTarget(AttentionBehaviour):
    """Picks the most salient place within the scanning range that memory allows.

    Writes the goal and remembers the winner. FAILURE before the first camera frame
    (the original aborted there) or when everything in range is inhibited.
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
        scan = self.state.latest
        if scan is None:
            return self.says(Status.FAILURE, "waiting for the first camera frame")
        age = self.now() - scan.stamp
        if age > self.config.staleness_s:
            return self.says(
                Status.FAILURE, f"the newest saliency map is {age:.1f} s old: waiting for a frame"
            )
        habituated = self.state.memory.apply_to_map(
            scan.saliency,
            scan.camera,
            scan.gaze,
            scan.frame,
            yaw_offset=self.config.x_offset_to_head_yaw,
            pitch_offset=self.config.y_offset_to_head_pitch,
        )
        mask = self._out_of_range(scan)
        winner = winner_take_all(habituated, mask)
        if winner is None:
            return self._fallback(scan)
        h, w = scan.saliency.shape
        px = scale_to_image(winner, (h, w), (scan.camera.height, scan.camera.width))
        dyaw, dpitch = pixel_to_head_array(
            np.array([px.x]),
            np.array([px.y]),
            scan.camera,
            self.config.x_offset_to_head_yaw,
            self.config.y_offset_to_head_pitch,
        )
        then = self._in_range(head_to_base(float(dyaw[0]), float(dpitch[0]), scan.head))
        self.state.memory.remember(to_world(then, scan.heading), scan.frame)
        target = rebase(then, scan.heading, self._heading())
        self.state.last_winner = (px.x, px.y)
        remembered = self.state.memory.mask_for_map(
            (h, w),
            scan.camera,
            scan.gaze,
            scan.frame,
            yaw_offset=self.config.x_offset_to_head_yaw,
            pitch_offset=self.config.y_offset_to_head_pitch,
        )
        # diagnostic mask: 1 where memory acts, 0.5 outside the scanning range
        shown = np.where(remembered, 1.0, np.where(mask, 0.5, 0.0)).astype(np.float32)
        self.set("diagnostics", Diagnostics(habituated, shown, (px.x, px.y)))
        why = (
            f"salience {winner.value:.2f} at pixel ({px.x:.0f}, {px.y:.0f}); "
            f"{len(self.state.memory)} places remembered"
        )
        self.set("goal", GazeGoal(target, why))
        return self.says(Status.SUCCESS, why)

    def _heading(self) -> float | None:
        pose: Pose2D | None = self.get("pose")
        return pose.theta if pose is not None else None

    def _in_range(self, angles: HeadAngles) -> HeadAngles:
        c = self.config
        yaw = min(max(angles.yaw, -c.scan_yaw_limit), c.scan_yaw_limit)
        pitch = min(max(angles.pitch, c.scan_pitch_min), c.scan_pitch_max)
        return HeadAngles(yaw, pitch)

    def _fallback(self, scan: ScanMap) -> Status:
        """Nothing selectable in view: look at the least-remembered edge of the range."""
        c = self.config
        options = [
            HeadAngles(y, (c.scan_pitch_min + c.scan_pitch_max) / 2)
            for y in (-c.scan_yaw_limit, 0.0, c.scan_yaw_limit)
        ]
        heading = self._heading()
        scores = [self.state.memory.factor_at(to_world(o, heading), scan.frame) for o in options]
        best = max(
            range(len(options)), key=lambda i: (scores[i], abs(options[i].yaw - scan.head.yaw))
        )
        if scores[best] <= 0.0:
            return self.says(Status.FAILURE, "everything in range is inhibited: waiting")
        target = options[best]
        self.state.memory.remember(to_world(target, heading), scan.frame)
        why = f"nothing salient in view: turning to yaw {math.degrees(target.yaw):+.0f} deg"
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
