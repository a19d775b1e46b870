"""Checks: behaviours that answer at once, SUCCESS or FAILURE, and never move anything.

Each reads fresh inputs that :class:`~attention_bt.behaviours.inputs.Inputs2BB` put on the
blackboard; stale data is already ``None`` there.
"""

from __future__ import annotations

import math

from py_trees.common import Status

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.blackboard import DEFAULT_NAMESPACE
from attention_bt.model.config import AttentionConfig
from attention_bt.model.modes import ModeRequest
from attention_bt.model.percepts import FaceFrame, VoiceReading, engaged_face


class CheckFacesVisible(AttentionBehaviour):
    """SUCCESS if the face detector reports at least one fresh face."""

    READS = ("faces",)

    def __init__(self, name: str = "Faces visible?", namespace: str = DEFAULT_NAMESPACE) -> None:
        super().__init__(name, namespace)

    def update(self) -> Status:
        frame: FaceFrame | None = self.get("faces")
        if frame is None:
            return self.says(Status.FAILURE, "no fresh face message")
        if not frame.faces:
            return self.says(Status.FAILURE, "no faces in view")
        n = len(frame.faces)
        return self.says(Status.SUCCESS, f"{n} face{'s' if n > 1 else ''} in view")


class CheckVoiceHeard(AttentionBehaviour):
    """SUCCESS if a voice direction arrived within the staleness budget.

    With ``in_view_of`` (a horizontal field of view, radians) it also requires the
    voice to come from inside the camera's view.
    """

    READS = ("voice",)

    def __init__(
        self,
        name: str = "Voice heard?",
        namespace: str = DEFAULT_NAMESPACE,
        in_view_of: float | None = None,
    ) -> None:
        super().__init__(name, namespace)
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
    """SUCCESS if a fresh face with mutual gaze is within ``engagementDistance``.

    A face of unknown depth counts as ``unknownFaceDepth`` away (both read from the
    configuration every tick: they can be tuned live).
    """

    READS = ("faces",)

    def __init__(
        self,
        config: AttentionConfig,
        name: str = "Mutual gaze?",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self.config = config

    def update(self) -> Status:
        within, unknown = self.config.engagement_distance_m, self.config.unknown_depth_m
        frame: FaceFrame | None = self.get("faces")
        found = engaged_face(frame, within, unknown, mutual_gaze=True)
        if found is None:
            if frame is not None and any(f.mutual_gaze for f in frame.faces):
                return self.says(Status.FAILURE, f"mutual gaze only beyond {within:.1f} m")
            return self.says(Status.FAILURE, "no mutual gaze")
        face, distance = found
        return self.says(Status.SUCCESS, f"mutual gaze with face {face.index} at {distance:.1f} m")


class CheckModeIs(AttentionBehaviour):
    """SUCCESS if the active mode is ``state``."""

    READS = ("mode",)

    def __init__(
        self, state: str, name: str | None = None, namespace: str = DEFAULT_NAMESPACE
    ) -> None:
        super().__init__(name or f"Mode is {state}?", namespace)
        self.state = state

    def update(self) -> Status:
        mode: ModeRequest | None = self.get("mode")
        if mode is None:
            return self.says(Status.FAILURE, "no mode set yet")
        if mode.state != self.state:
            return self.says(Status.FAILURE, f"mode is {mode.state}")
        return self.says(Status.SUCCESS, f"mode is {self.state}")
