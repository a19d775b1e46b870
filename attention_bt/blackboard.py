"""The blackboard schema: every key the attention tree uses, its type, unit, writers
and readers.

All keys live under one namespace (default ``/attention``), so a behaviour controller
that embeds the tree can share its blackboard without clashes. Behaviours declare the
keys they use as class attributes (``READS``, ``WRITES``, ``EXCLUSIVE`` for
single-owner keys such as ``mode``) and register exactly those
(:class:`~attention_bt.behaviours.base.AttentionBehaviour`). The state a mode keeps
between ticks lives here too (``social_state``, ...), so the live tree and an
embedding controller can see it; each mode's ``Begin`` step makes it fresh.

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
    """Where the head should look: absolute (base-frame) head angles, and why; and,
    for a person walking, how fast that place moves (``rate``, base-frame rad/s), so
    the head can move with them (:mod:`~attention_bt.model.smooth_pursuit`)."""

    angles: HeadAngles
    reason: str
    rate: HeadAngles | None = None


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
    """One schema entry: the key, its type and unit, who writes and reads it, and why.

    ``writers`` and ``readers`` name the behaviour classes that declare the key in
    their ``WRITES``/``EXCLUSIVE`` and ``READS`` (a test keeps them in step); outside
    the tree, the node, the snapshot and the verbose images read some keys too.
    """

    name: str
    type: str
    unit: str
    writers: tuple[str, ...]
    readers: tuple[str, ...]
    doc: str


_INPUTS = ("Inputs2BB",)
_BEGIN = (
    "BeginMode",
    "BeginDisabled",
    "BeginLocation",
    "BeginScanning",
    "BeginSeeking",
    "BeginSocial",
)
"""Every mode's Begin step: each clears every mode's keys (MODE_WORK_KEYS)."""

KEYS: tuple[Key, ...] = (
    Key(
        "tick",
        "int",
        "ticks",
        _INPUTS,
        ("ChooseMotionTarget", "ChooseSocialTarget", "LookAt", "NothingToAttend", "UpdateSaliency"),
        "ticks since start",
    ),
    Key("now", "float", "s", _INPUTS, (), "clock time of this tick"),
    Key(
        "faces",
        "FaceFrame | None",
        "px, m",
        _INPUTS,
        (
            "CheckFacesVisible",
            "CheckMutualGaze",
            "ChooseSocialTarget",
            "FaceTheGaze",
            "ReportDiscovery",
            "ReportEngagement",
            "UpdateSaliency",
        ),
        "fresh faces, else None",
    ),
    Key(
        "voice",
        "VoiceReading | None",
        "rad",
        _INPUTS,
        ("CheckVoiceHeard", "ChooseSocialTarget"),
        "fresh voice direction, else None",
    ),
    Key(
        "joints",
        "HeadAngles | None",
        "rad",
        _INPUTS,
        ("ChooseSocialTarget", "LatchSeekOutcome", "LookAt"),
        "head joint angles no older than jointStateTimeout, else None",
    ),
    Key(
        "joint_velocity",
        "HeadAngles | None",
        "rad/s",
        _INPUTS,
        ("LookAt",),
        "how fast the head joints turn as measured (the newest joint states), with joints",
    ),
    Key(
        "pose",
        "Pose2D | None",
        "m, rad",
        _INPUTS,
        (
            "ChooseMotionTarget",
            "ChooseSocialTarget",
            "FaceTheGaze",
            "HoldLocation",
            "NothingToAttend",
            "PlanLocationAim",
            "RotateBase",
            "SelectScanTarget",
            "TurnBaseForAim",
            "UpdateSaliency",
        ),
        "the newest robot pose in the world (kept whatever its age)",
    ),
    Key(
        "image",
        "CameraFrame | None",
        "px",
        _INPUTS,
        ("ChooseMotionTarget", "UpdateSaliency"),
        "fresh camera frame",
    ),
    Key(
        "input_ages",
        "dict[str, float | None]",
        "s",
        _INPUTS,
        ("LookAt",),
        "age of each input's newest reading (the live tree shows it; LookAt dates the "
        "joints by it)",
    ),
    Key(
        "mode",
        "ModeRequest",
        "-",
        ("ModeRequests2BB", "SetMode"),
        (
            "CheckModeIs",
            "HoldLocation",
            "NoModeRan",
            "PlanLocationAim",
            "ReportStatus",
            "SetMode",
            "SwitchMode",
        ),
        "the newest mode request (ModeRequests2BB owns it when the tree takes requests)",
    ),
    Key(
        "running",
        "ModeRequest | None",
        "-",
        ("SwitchMode",),
        ("NoModeRan", "SwitchMode"),
        "the request the mode subtrees run (their guards read it); None for the one "
        "tick in which a repeated request restarts its mode",
    ),
    Key(
        "status",
        "AttentionStatus",
        "-",
        (
            "HoldLocation",
            "LatchSeekOutcome",
            "PlanLocationAim",
            "ReportDiscovery",
            "ReportEngagement",
            "ReportStatus",
            "SetMode",
            "SetStatus",
            "SwitchMode",
        ),
        ("ReportStatus",),
        "what /overtAttention/mode publishes",
    ),
    Key(
        "goal",
        "GazeGoal | None",
        "rad",
        (
            *_BEGIN,
            "ChooseMotionTarget",
            "ChooseSocialTarget",
            "ClearGoal",
            "FaceTheGaze",
            "NothingToAttend",
            "PlanLocationAim",
            "SelectScanTarget",
        ),
        ("LookAt",),
        "where the head should look",
    ),
    Key(
        "head_busy",
        "bool",
        "-",
        ("LookAt",),
        ("ChooseSocialTarget",),
        "a head move (or realignment) is under way (social: a gaze shift commits)",
    ),
    Key(
        "handover",
        "int | None",
        "tick",
        (*_BEGIN, "UpdateSaliency"),
        ("LookAt",),
        "the tick on which the fixation under way was ended only for a new target at "
        "once (motion interrupted it): that tick its head move runs on, and the next "
        "goal retargets from it; any later tick it means nothing",
    ),
    Key(
        "diagnostics",
        "Diagnostics | None",
        "-",
        (*_BEGIN, "SelectScanTarget"),
        (),
        "saliency map, mask and winner for the verbose images",
    ),
    Key(
        "motion",
        "MotionBlob | None",
        "rad, s",
        (*_BEGIN, "UpdateSaliency"),
        (),
        "the strongest fresh motion in view while scanning (base-frame direction at its "
        "capture, strength 0..1, capture stamp; attention_bt.model.movement), else None",
    ),
    Key(
        "social_state",
        "SocialState | None",
        "-",
        (*_BEGIN, "ChooseMotionTarget", "ChooseSocialTarget", "NothingToAttend"),
        ("ChooseMotionTarget", "ChooseSocialTarget", "NothingToAttend"),
        "social mode between ticks: fixation, habituation memory, frames watched for "
        "motion while nobody is there",
    ),
    Key(
        "scan_state",
        "ScanState | None",
        "-",
        (*_BEGIN, "ReportDiscovery", "SelectScanTarget", "UpdateSaliency"),
        ("ReportDiscovery", "SelectScanTarget", "UpdateSaliency"),
        "scanning between ticks: newest map, memory, when someone was last seen",
    ),
    Key(
        "seek_state",
        "SeekState | None",
        "-",
        (*_BEGIN, "LatchSeekOutcome"),
        ("CheckSearchOver", "HoldSearchOutcome", "LatchSeekOutcome"),
        "seeking between ticks: the search's outcome",
    ),
    Key(
        "location_state",
        "LocationState | None",
        "-",
        (*_BEGIN, "PlanLocationAim"),
        ("HoldLocation", "PlanLocationAim", "TurnBaseForAim"),
        "location between ticks: the planned aim",
    ),
)

MODE_STATE_KEYS = {
    "social": "social_state",
    "scanning": "scan_state",
    "seeking": "seek_state",
    "location": "location_state",
}
"""The key under which each mode keeps its state between ticks (disabled keeps none)."""

MODE_WORK_KEYS = (
    "goal",
    "social_state",
    "scan_state",
    "seek_state",
    "location_state",
    "motion",
    "handover",
    "diagnostics",
)
"""The keys a mode's work writes: every mode's ``Begin`` step clears them all (the one
reset point, :class:`attention_bt.behaviours.begin.BeginMode`), so none is seen by the
next mode."""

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
