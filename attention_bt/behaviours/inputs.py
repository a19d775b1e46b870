"""Topics2BB: copy fresh inputs and mode requests to the blackboard, once a tick.

Only the tick thread writes the blackboard. Faces, voice, image and joints older than
the staleness budget count as absent (``None``); the robot pose is kept whatever its
age, because localisation may publish only when the robot moves.
"""

from __future__ import annotations

import math
from typing import Any

from py_trees.common import Status

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.blackboard import DEFAULT_NAMESPACE, SEARCHING, AttentionStatus
from attention_bt.model.config import AttentionConfig
from attention_bt.model.modes import ModeRejected, ModeRequest, validate


class Inputs2BB(AttentionBehaviour):
    """Copies the newest sensor readings to the blackboard, fresh ones only.

    A face, voice or image older than the staleness budget (by its capture time) is
    None; a face or voice message dated further back than its configured latency (the
    face latency measured from the head's turns) has that much more: the budget is the
    time since capture the configured latency leaves, and a detector 0.3 s late where
    0.15 s was configured would otherwise leave its faces 0.2 s of freshness, less than
    one missed message at 10 Hz (the fixated walker dropped out and was chosen afresh,
    its track lost, every few seconds). Faces or voices switched off (``faceStimulus``,
    ``voiceStimulus``) are None too; so are joint angles older than
    ``jointStateTimeout`` (nothing plans a head move from where the head was). A
    reading stamped in the future came from before a clock jump backwards: not fresh
    either. The pose is kept whatever its age
    (localisation may publish only when the robot moves). Always SUCCESS; the
    feedback lists what is missing or stale.
    """

    EXCLUSIVE = (
        "tick",
        "now",
        "faces",
        "voice",
        "joints",
        "joint_velocity",
        "pose",
        "image",
        "input_ages",
    )

    FUTURE_S = 0.05  # a stamp this far ahead of the clock is from before a jump back

    def __init__(
        self, config: AttentionConfig, name: str = "Inputs2BB", namespace: str = DEFAULT_NAMESPACE
    ) -> None:
        super().__init__(name, namespace)
        self.config = config
        self._tick = 0

    def update(self) -> Status:
        now = self.now()
        snap = self.ports.sensors.snapshot()
        self._tick += 1
        self.set("tick", self._tick)
        self.set("now", now)
        missing: list[str] = []
        stamps = {
            "faces": _stamp(snap.faces),
            "voice": _stamp(snap.voice),
            "image": _stamp(snap.image),
            "joints": _stamp(snap.joints),
            "pose": _stamp(snap.pose),
        }
        self.set("input_ages", {k: None if v is None else now - v for k, v in stamps.items()})

        def fresh(name: str, budget: float, latency: float | None = None) -> bool:
            stamp = stamps[name]
            if stamp is None:
                missing.append(f"no {name}")
                return False
            age = now - stamp
            budget += _later_than(getattr(snap, name), latency)
            if age < -self.FUTURE_S:
                missing.append(f"{name} from {-age:.1f} s in the future (the clock jumped back)")
                return False
            if age > budget:
                missing.append(f"{name} {age:.1f} s old")
                return False
            return True

        budget, joint_budget = self.config.staleness_s, self.config.joint_state_timeout_s
        c = self.config
        faces = snap.faces if fresh("faces", budget, c.face_detection_latency_s) else None
        voice = snap.voice if fresh("voice", budget, c.sound_localization_latency_s) else None
        if not self.config.face_stimulus and faces is not None:
            faces = None
            missing.append("faces switched off")
        if not self.config.voice_stimulus and voice is not None:
            voice = None
            missing.append("voices switched off")
        self.set("faces", faces)
        self.set("voice", voice)
        self.set("image", snap.image if fresh("image", budget) else None)
        joints = snap.joints.value if snap.joints and fresh("joints", joint_budget) else None
        if snap.joints is None and "no joints" not in missing:
            missing.append("no joints")
        self.set("joints", joints)
        self.set("joint_velocity", snap.head_velocity if joints is not None else None)
        self.set("pose", snap.pose.value if snap.pose else None)
        if snap.pose is None:
            missing.append("no pose")
        if not missing:
            return self.says(Status.SUCCESS, "all inputs fresh")
        return self.says(Status.SUCCESS, "; ".join(missing))


def _later_than(reading: object, configured: float | None) -> float:
    """How much further back than ``configured`` (s) a reading was dated from its
    arrival (its ``received`` less its capture ``stamp``); 0 if not, or unknown."""
    received, stamp = getattr(reading, "received", None), getattr(reading, "stamp", None)
    if configured is None or received is None or stamp is None:
        return 0.0
    later = float(received) - float(stamp) - configured
    return later if math.isfinite(later) and later > 0.0 else 0.0


def _stamp(reading: object) -> float | None:
    stamp = getattr(reading, "stamp", None)
    return float(stamp) if stamp is not None else None


class ModeRequests2BB(AttentionBehaviour):
    """Takes the newest validated mode request from the ports and owns the ``mode`` key.

    The first mode is ``initial_mode``. Always SUCCESS.
    """

    EXCLUSIVE = ("mode",)

    def __init__(
        self,
        initial_mode: str = "disabled",
        name: str = "ModeRequests2BB",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self._mode = ModeRequest(initial_mode, 0)

    def update(self) -> Status:
        source = self.ports.modes
        request = source.take() if source is not None else None
        if request is not None:
            self._mode = request
            self.set("mode", request)
            return self.says(Status.SUCCESS, f"new request #{request.seq}: {request.state}")
        self.set("mode", self._mode)
        return self.says(Status.SUCCESS, f"mode {self._mode.state} (request #{self._mode.seq})")


class SetMode(AttentionBehaviour):
    """For a behaviour controller that embeds the tree: asks for an attention mode.

    Writes ``mode`` (the controller owns it when the tree has no mode source), and
    resets ``status`` so the controller never reads an old outcome for the new
    request. Each time it runs it makes a new request, so asking again restarts the
    mode. SUCCESS, or FAILURE with the reason for an unknown state or a non-finite
    location.
    """

    READS = ("mode",)
    WRITES = ("mode", "status")

    def __init__(
        self,
        state: str,
        location: tuple[float, float, float] = (0.0, 0.0, 0.0),
        name: str | None = None,
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name or f"Set mode {state}", namespace)
        self.state = state
        self.location = location

    def setup(self, **kwargs: Any) -> None:
        """Nothing to get: SetMode only writes the blackboard, so a controller's tree
        can call ``setup()`` without handing over the attention ports."""

    def update(self) -> Status:
        try:
            mode, location = validate(self.state, *self.location)
        except ModeRejected as err:
            return self.says(Status.FAILURE, str(err))
        current: ModeRequest | None = self.get("mode")
        seq = (current.seq if current is not None else 0) + 1
        self.set("mode", ModeRequest(mode, seq, location))
        self.set("status", AttentionStatus(mode, SEARCHING))  # no stale outcome
        return self.says(Status.SUCCESS, f"asked for {mode} (request #{seq})")
