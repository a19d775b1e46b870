"""The blackboard schema: every key the attention tree uses, its type, unit and owner.

All keys live under one namespace (default ``/attention``), so a behaviour controller
that embeds the tree can share its blackboard without clashes. Behaviours register
exactly the keys they use, with the access they need (``READ``, ``WRITE``, or
``EXCLUSIVE_WRITE`` for single-owner keys such as ``mode``).

Threading contract: only the tick thread writes the blackboard. The ROS adapter's
callbacks cache the newest message in a :class:`~attention_bt.ports.SensorSource`;
:class:`~attention_bt.behaviours.inputs.Inputs2BB` copies them here at the start of each tick,
dropping anything older than the staleness budget (absent is ``None``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from attention_bt.model.geometry import HeadAngles

DEFAULT_NAMESPACE = "/attention"


# ----------------------------------------------------------------------------------
# Values stored on the blackboard (and carried by the ports)
# ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class GazeGoal:
    """Where the head should look: absolute (base-frame) head angles, and why."""

    angles: HeadAngles
    reason: str


@dataclass(frozen=True)
class AttentionStatus:
    """What ``/overtAttention/mode`` carries: the mode and its value (1, 2 or 3)."""

    state: str
    value: int


SEARCHING = 1  # seeking: searching; scanning/social/location: working, nothing found yet
SUCCESS = 2  # seeking/scanning: mutual gaze found; social: engaged; location: on target
FAILURE = 3  # seeking: whole circle without mutual gaze


# ----------------------------------------------------------------------------------
# The keys
# ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Key:
    name: str
    type: str
    unit: str
    owner: str
    doc: str


KEYS: tuple[Key, ...] = (
    Key("tick", "int", "ticks", "Inputs2BB", "ticks since start (a frame counter for memory)"),
    Key("now", "float", "s", "Inputs2BB", "clock time of this tick"),
    Key("faces", "FaceFrame | None", "px, m", "Inputs2BB", "fresh faces, else None"),
    Key("voice", "VoiceReading | None", "rad", "Inputs2BB", "fresh voice direction, else None"),
    Key("joints", "HeadAngles | None", "rad", "Inputs2BB", "fresh head joint angles"),
    Key("pose", "Pose2D | None", "m, rad", "Inputs2BB", "fresh robot pose in the world"),
    Key("image", "CameraFrame | None", "px", "Inputs2BB", "fresh camera frame"),
    Key("input_ages", "dict[str, float | None]", "s", "Inputs2BB", "age of each input's newest"),
    Key("mode", "ModeRequest", "-", "ModeRequests2BB (exclusive)", "the active mode request"),
    Key(
        "status",
        "Status",
        "-",
        "mode subtrees; reset by a new request",
        "what /overtAttention/mode publishes",
    ),
    Key("goal", "GazeGoal | None", "rad", "target selectors", "where the head should look"),
    Key("head_busy", "bool", "-", "LookAt", "a head move (or realignment) is under way"),
    Key("diagnostics", "Diagnostics", "-", "SelectScanTarget", "maps and winner for verbose"),
)

KEY_NAMES = tuple(k.name for k in KEYS)


def key(namespace: str, name: str) -> str:
    """The absolute blackboard name of ``name`` under ``namespace``."""
    if name not in KEY_NAMES:
        raise KeyError(f"'{name}' is not in the attention blackboard schema")
    return f"{namespace.rstrip('/')}/{name}"


@dataclass
class Diagnostics:
    """Working data the verbose mode draws (saliency map, mask, winner, faces)."""

    saliency: npt.NDArray[np.float32] | None = None
    mask: npt.NDArray[np.float32] | None = None
    winner_px: tuple[float, float] | None = None
    faces_px: list[tuple[float, float]] = field(default_factory=list)
