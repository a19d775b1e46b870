"""Checks: behaviours that answer at once, SUCCESS or FAILURE, and never move anything.

Each reads fresh inputs that :class:`~attention_bt.behaviours.inputs.Inputs2BB` put on the
blackboard; stale data is already ``None`` there.
"""

from __future__ import annotations

import math

from py_trees.common import Status

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.blackboard import DEFAULT_NAMESPACE
from attention_bt.model.modes import ModeRequest
from attention_bt.model.percepts import Face, FaceFrame, VoiceReading


def face_distance(face: Face, unknown_depth_m: float) -> tuple[float, bool]:
    """The face's depth in metres, and whether it was measured (0 means unknown)."""
    if math.isfinite(face.depth) and face.depth > 0.0:
        return face.depth, True
    return unknown_depth_m, False


def engaged_face(
    frame: FaceFrame | None, within_m: float, unknown_depth_m: float, mutual_gaze: bool
) -> tuple[Face, float] | None:
    """The nearest face within ``within_m`` (with mutual gaze, if asked), or None."""
    if frame is None:
        return None
    best: tuple[Face, float] | None = None
    for face in frame.faces:
        if mutual_gaze and not face.mutual_gaze:
            continue
        distance, _ = face_distance(face, unknown_depth_m)
        if distance <= within_m and (best is None or distance < best[1]):
            best = (face, distance)
    return best


class CheckFacesVisible(AttentionBehaviour):
    """SUCCESS if the face detector reports at least one fresh face. Reads ``faces``."""

    def __init__(self, name: str = "Faces visible?", namespace: str = DEFAULT_NAMESPACE) -> None:
        super().__init__(name, namespace)
        self.reads("faces")

    def update(self) -> Status:
        frame: FaceFrame | None = self.get("faces")
        if frame is None:
            return self.says(Status.FAILURE, "no fresh face message")
        if not frame.faces:
            return self.says(Status.FAILURE, "no faces in view")
        n = len(frame.faces)
        return self.says(Status.SUCCESS, f"{n} face{'s' if n > 1 else ''} in view")


class CheckVoiceHeard(AttentionBehaviour):
    """SUCCESS if a voice direction arrived within the staleness budget. Reads ``voice``.

    With ``in_view_of`` (a horizontal field of view, radians) it also requires the
    voice to come from inside the camera's view.
    """

    def __init__(
        self,
        name: str = "Voice heard?",
        namespace: str = DEFAULT_NAMESPACE,
        in_view_of: float | None = None,
    ) -> None:
        super().__init__(name, namespace)
        self.reads("voice")
        self.hfov = in_view_of

    def update(self) -> Status:
        voice: VoiceReading | None = self.get("voice")
        if voice is None:
            return self.says(Status.FAILURE, "no voice heard recently")
        deg = math.degrees(voice.yaw)
        if self.hfov is not None and abs(voice.yaw) > self.hfov / 2.0:
            return self.says(Status.FAILURE, f"voice at {deg:+.0f} deg is outside the view")
        return self.says(Status.SUCCESS, f"voice at {deg:+.0f} deg")


class CheckMutualGaze(AttentionBehaviour):
    """SUCCESS if a fresh face with mutual gaze is within the engagement distance.

    A face of unknown depth counts as ``unknown_depth_m`` away. Reads ``faces``.
    """

    def __init__(
        self,
        engagement_distance_m: float,
        unknown_depth_m: float,
        name: str = "Mutual gaze?",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self.reads("faces")
        self.within = engagement_distance_m
        self.unknown = unknown_depth_m

    def update(self) -> Status:
        frame: FaceFrame | None = self.get("faces")
        found = engaged_face(frame, self.within, self.unknown, mutual_gaze=True)
        if found is None:
            if frame is not None and any(f.mutual_gaze for f in frame.faces):
                return self.says(Status.FAILURE, f"mutual gaze only beyond {self.within:.1f} m")
            return self.says(Status.FAILURE, "no mutual gaze")
        face, distance = found
        return self.says(Status.SUCCESS, f"mutual gaze with face {face.index} at {distance:.1f} m")


class CheckModeIs(AttentionBehaviour):
    """SUCCESS if the active mode is ``state``. Reads ``mode``."""

    def __init__(
        self, state: str, name: str | None = None, namespace: str = DEFAULT_NAMESPACE
    ) -> None:
        super().__init__(name or f"Mode is {state}?", namespace)
        self.reads("mode")
        self.state = state

    def update(self) -> Status:
        mode: ModeRequest | None = self.get("mode")
        if mode is None:
            return self.says(Status.FAILURE, "no mode set yet")
        if mode.state != self.state:
            return self.says(Status.FAILURE, f"mode is {mode.state}")
        return self.says(Status.SUCCESS, f"mode is {self.state}")


class ModeIs:
    """The condition of a mode subtree's eternal guard: the mode is ``state``.

    It also returns False once when a *new* request for the same mode arrives, so the
    guard invalidates the subtree (cancelling its head move) and it starts afresh.
    """

    def __init__(self, state: str, mode_key: str) -> None:
        self.state = state
        self.mode_key = mode_key
        self._seq: int | None = None

    def __call__(self, blackboard: object) -> bool:
        try:
            mode = blackboard.get(self.mode_key)  # type: ignore[attr-defined]
        except KeyError:
            return False
        if not isinstance(mode, ModeRequest) or mode.state != self.state:
            self._seq = None
            return False
        if self._seq is not None and mode.seq != self._seq:
            self._seq = mode.seq
            return False  # a fresh request for the running mode: restart it
        self._seq = mode.seq
        return True
