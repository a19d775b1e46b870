"""Configuration of the attention controller: one frozen dataclass and its parser.

The file format is the original node's: one ``key value`` pair a line, ``#`` starts a
comment. Every key, its unit and its default is documented in
``config/overtAttentionConfiguration.ini``; this module is the single place that turns
text into typed values. A bad file, key or value raises :class:`ConfigError` naming the
file, the key and the value, so start-up stops with a message a person can act on.

Angles are stored in radians inside the program; the file speaks degrees where the
original did (``realignmentThreshold``) and says so for every new key.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from attention_bt.model.geometry import CameraSpec
from attention_bt.model.modes import MODES

CAMERA_NAMES = ("FrontCamera", "StereoCamera", "RealSenseCamera")
SOCIAL_STRATEGIES = ("saliency", "random")
PLATFORMS = ("robot", "simulator")
BASE_SEMANTICS = ("moveto", "velocity")


class ConfigError(ValueError):
    """A configuration file, key or value that the controller cannot run with."""

    def __init__(self, source: str, key: str, value: object, reason: str) -> None:
        self.source = source
        self.key = key
        self.value = value
        self.reason = reason
        super().__init__(f"{source}: key '{key}' = '{value}': {reason}")


@dataclass(frozen=True)
class AttentionConfig:
    """Everything the core, the trees and the node need to know. Angles in radians."""

    # --- original keys -------------------------------------------------------------
    camera: str = "RealSenseCamera"
    realignment_threshold: float = math.radians(50.0)
    x_offset_to_head_yaw: float = 0.0  # radians added to every pixel-derived yaw
    y_offset_to_head_pitch: float = 0.0  # radians added to every pixel-derived pitch
    robot_topics: str = "pepperTopics.dat"
    simulator_topics: str = "simulatorTopics.dat"
    social_attention_mode: str = "saliency"
    verbose_mode: bool = False
    platform: str = "robot"
    # --- new keys ------------------------------------------------------------------
    initial_mode: str = "disabled"
    tick_rate_hz: float = 20.0
    staleness_s: float = 0.5
    engagement_distance_m: float = 2.0
    peak_head_velocity: float = math.radians(200.0)  # rad/s
    base_topic_semantics: str = "moveto"
    base_angular_velocity: float = 1.0  # rad/s, NAOqi MaxVelTheta default
    base_angular_acceleration: float = 0.75  # rad/s^2, NAOqi MaxAccTheta default
    image_width: int = 640
    image_height: int = 480
    front_hfov: float = math.radians(55.2)
    front_vfov: float = math.radians(44.3)
    stereo_hfov: float = math.radians(55.2)
    stereo_vfov: float = math.radians(44.3)
    realsense_hfov: float = math.radians(69.5)
    realsense_vfov: float = math.radians(42.5)
    neutral_pitch: float = -0.2
    neutral_yaw: float = 0.0
    # scanning
    scan_yaw_limit: float = 0.5835
    scan_pitch_min: float = -0.3
    scan_pitch_max: float = 0.0
    habituation_rate: float = 0.1  # salience lost per frame at a past winner
    habituation_frames: int = 50
    ior_frames: int = 50
    habituation_radius: float = math.radians(5.0)  # angular radius of a remembered winner
    face_saliency_boost: float = 0.5  # added to the normalised map at each face
    scan_fixation_s: float = 1.0  # how long scanning holds a fixation before the next
    # social
    social_habituation_frames: int = 3
    social_habituation_factor: float = 0.5  # multiplier for a recent winner's salience
    random_voice_every: int = 20
    unknown_depth_m: float = 2.0  # depth assumed for a face whose depth is 0 (unknown)
    social_engaged_distance_m: float = 3.0  # a face this close counts as engagement
    social_fixation_s: float = 2.0  # how long social mode stays on a person at least
    voice_face_match: float = math.radians(15.0)  # a face this close to a voice is the speaker
    # seeking
    seek_head_angles: tuple[float, ...] = tuple(math.radians(a) for a in (-40.0, 0.0, 40.0, 0.0))
    seek_pitch: float = -0.2  # the neutral pitch; see seekingHeadPitch in the .ini
    seek_dwell_s: float = 1.5
    seek_rotations: int = 4
    seek_rotation: float = math.radians(90.0)
    # head motion
    arrival_tolerance: float = math.radians(2.0)
    head_move_timeout_s: float = 5.0

    def camera_spec(self, name: str | None = None) -> CameraSpec:
        """The size and field of view of the named camera (default: the configured one)."""
        cam = name or self.camera
        fov = {
            "FrontCamera": (self.front_hfov, self.front_vfov),
            "StereoCamera": (self.stereo_hfov, self.stereo_vfov),
            "RealSenseCamera": (self.realsense_hfov, self.realsense_vfov),
        }
        if cam not in fov:
            raise ConfigError("camera_spec", "camera", cam, f"expected one of {CAMERA_NAMES}")
        hfov, vfov = fov[cam]
        return CameraSpec(cam, self.image_width, self.image_height, hfov, vfov)

    @property
    def tick_period_s(self) -> float:
        return 1.0 / self.tick_rate_hz


# ----------------------------------------------------------------------------------
# Parsing
# ----------------------------------------------------------------------------------


def _parse_bool(text: str) -> bool:
    low = text.strip().lower()
    if low in ("true", "1", "yes", "on"):
        return True
    if low in ("false", "0", "no", "off"):
        return False
    raise ValueError("expected true or false")


def _finite_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError("expected a finite number")
    return value


def _positive_float(text: str) -> float:
    value = _finite_float(text)
    if value <= 0.0:
        raise ValueError("expected a number > 0")
    return value


def _non_negative_float(text: str) -> float:
    value = _finite_float(text)
    if value < 0.0:
        raise ValueError("expected a number >= 0")
    return value


def _degrees(parse: Callable[[str], float]) -> Callable[[str], float]:
    return lambda text: math.radians(parse(text))


def _positive_int(text: str) -> int:
    value = int(text)
    if value <= 0:
        raise ValueError("expected a whole number > 0")
    return value


def _non_negative_int(text: str) -> int:
    value = int(text)
    if value < 0:
        raise ValueError("expected a whole number >= 0")
    return value


def _one_of(choices: tuple[str, ...]) -> Callable[[str], str]:
    def parse(text: str) -> str:
        if text not in choices:
            raise ValueError(f"expected one of {', '.join(choices)}")
        return text

    return parse


def _fov(text: str) -> float:
    value = _finite_float(text)
    if not 1.0 <= value <= 179.0:
        raise ValueError("expected a field of view in degrees between 1 and 179")
    return math.radians(value)


def _unit_interval(text: str) -> float:
    value = _finite_float(text)
    if not 0.0 <= value <= 1.0:
        raise ValueError("expected a number between 0 and 1")
    return value


def _degree_list(text: str) -> tuple[float, ...]:
    parts = [p for p in text.replace(",", " ").split() if p]
    if not parts:
        raise ValueError("expected a list of angles in degrees, e.g. -40,0,40,0")
    return tuple(math.radians(_finite_float(p)) for p in parts)


def _filename(text: str) -> str:
    if not text.strip():
        raise ValueError("expected a file name")
    return text.strip()


# file key -> (dataclass field, parser). The order is the order of the documented file.
KEYS: dict[str, tuple[str, Callable[[str], Any]]] = {
    "camera": ("camera", _one_of(CAMERA_NAMES)),
    "realignmentThreshold": ("realignment_threshold", _degrees(_positive_float)),
    "xOffsetToHeadYaw": ("x_offset_to_head_yaw", _degrees(_finite_float)),
    "yOffsetToHeadPitch": ("y_offset_to_head_pitch", _degrees(_finite_float)),
    "robotTopics": ("robot_topics", _filename),
    "simulatorTopics": ("simulator_topics", _filename),
    "socialAttentionMode": ("social_attention_mode", _one_of(SOCIAL_STRATEGIES)),
    "verboseMode": ("verbose_mode", _parse_bool),
    "platform": ("platform", _one_of(PLATFORMS)),
    "initialMode": ("initial_mode", _one_of(MODES)),
    "tickRate": ("tick_rate_hz", _positive_float),
    "stalenessBudget": ("staleness_s", _positive_float),
    "engagementDistance": ("engagement_distance_m", _positive_float),
    "peakHeadVelocity": ("peak_head_velocity", _degrees(_positive_float)),
    "baseTopicSemantics": ("base_topic_semantics", _one_of(BASE_SEMANTICS)),
    "baseAngularVelocity": ("base_angular_velocity", _positive_float),
    "baseAngularAcceleration": ("base_angular_acceleration", _positive_float),
    "imageWidth": ("image_width", _positive_int),
    "imageHeight": ("image_height", _positive_int),
    "frontCameraHorizontalFov": ("front_hfov", _fov),
    "frontCameraVerticalFov": ("front_vfov", _fov),
    "stereoCameraHorizontalFov": ("stereo_hfov", _fov),
    "stereoCameraVerticalFov": ("stereo_vfov", _fov),
    "realSenseCameraHorizontalFov": ("realsense_hfov", _fov),
    "realSenseCameraVerticalFov": ("realsense_vfov", _fov),
    "neutralHeadPitch": ("neutral_pitch", _degrees(_finite_float)),
    "neutralHeadYaw": ("neutral_yaw", _degrees(_finite_float)),
    "scanningYawLimit": ("scan_yaw_limit", _degrees(_positive_float)),
    "scanningPitchMin": ("scan_pitch_min", _degrees(_finite_float)),
    "scanningPitchMax": ("scan_pitch_max", _degrees(_finite_float)),
    "habituationRate": ("habituation_rate", _unit_interval),
    "habituationFrames": ("habituation_frames", _non_negative_int),
    "inhibitionFrames": ("ior_frames", _non_negative_int),
    "habituationRadius": ("habituation_radius", _degrees(_positive_float)),
    "faceSaliencyBoost": ("face_saliency_boost", _non_negative_float),
    "scanningFixationTime": ("scan_fixation_s", _positive_float),
    "socialHabituationFrames": ("social_habituation_frames", _non_negative_int),
    "socialHabituationFactor": ("social_habituation_factor", _unit_interval),
    "randomVoiceEvery": ("random_voice_every", _positive_int),
    "unknownFaceDepth": ("unknown_depth_m", _positive_float),
    "socialEngagedDistance": ("social_engaged_distance_m", _positive_float),
    "socialFixationTime": ("social_fixation_s", _positive_float),
    "voiceFaceMatch": ("voice_face_match", _degrees(_positive_float)),
    "seekingHeadAngles": ("seek_head_angles", _degree_list),
    "seekingHeadPitch": ("seek_pitch", _degrees(_finite_float)),
    "seekingDwellTime": ("seek_dwell_s", _positive_float),
    "seekingRotations": ("seek_rotations", _non_negative_int),
    "seekingRotationAngle": ("seek_rotation", _degrees(_positive_float)),
    "arrivalTolerance": ("arrival_tolerance", _degrees(_positive_float)),
    "headMoveTimeout": ("head_move_timeout_s", _positive_float),
}


def parse_key_values(text: str, source: str) -> dict[str, str]:
    """``key value`` lines to a dict; blank lines and ``#`` comments are skipped."""
    pairs: dict[str, str] = {}
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split(None, 1)
        if len(parts) != 2:
            raise ConfigError(f"{source}:{number}", parts[0], "", "a key needs a value")
        key, value = parts[0], parts[1].strip()
        if key in pairs:
            raise ConfigError(f"{source}:{number}", key, value, "key given twice")
        pairs[key] = value
    return pairs


def config_from_pairs(
    pairs: Mapping[str, object], source: str, base: AttentionConfig | None = None
) -> AttentionConfig:
    """Apply ``file key -> value`` pairs to ``base`` (default: the built-in defaults)."""
    changes: dict[str, Any] = {}
    for key, value in pairs.items():
        if key not in KEYS:
            known = ", ".join(KEYS)
            raise ConfigError(source, key, value, f"unknown key (known keys: {known})")
        attr, parse = KEYS[key]
        text = _to_text(value)
        try:
            changes[attr] = parse(text)
        except ValueError as err:
            raise ConfigError(source, key, value, str(err) or "bad value") from None
    config = dataclasses.replace(base or AttentionConfig(), **changes)
    validate(config, source)
    return config


def _to_text(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return ",".join(str(v) for v in value)
    return str(value)


def validate(config: AttentionConfig, source: str) -> None:
    """Cross-key checks that no single parser can make."""
    if config.scan_pitch_min > config.scan_pitch_max:
        raise ConfigError(
            source,
            "scanningPitchMin",
            math.degrees(config.scan_pitch_min),
            "must not exceed scanningPitchMax",
        )


def load_config(path: str | Path, overrides: Mapping[str, object] | None = None) -> AttentionConfig:
    """Read an ``overtAttentionConfiguration.ini`` file, then apply ``overrides``.

    ``overrides`` uses the file's key names (the node passes ROS private parameters).
    """
    file = Path(path)
    try:
        text = file.read_text(encoding="utf-8")
    except OSError as err:
        raise ConfigError(str(file), "(file)", "", f"cannot read: {err.strerror}") from None
    config = config_from_pairs(parse_key_values(text, str(file)), str(file))
    if overrides:
        config = config_from_pairs(overrides, "ROS parameter", base=config)
    return config


@dataclass(frozen=True)
class TopicMap:
    """The ``key topic`` pairs of a ``pepperTopics.dat`` / ``simulatorTopics.dat`` file."""

    topics: Mapping[str, str] = field(default_factory=dict)
    source: str = "(defaults)"

    def get(self, key: str) -> str:
        if key not in self.topics:
            raise ConfigError(self.source, key, "", "no topic given for this key")
        return self.topics[key]


TOPIC_KEYS = (
    "FrontCamera",
    "StereoCamera",
    "RealSenseCamera",
    "BottomCamera",
    "DepthCamera",
    "Head",
    "Wheels",
    "RobotPose",
    "JointStates",
    "FaceDetection",
    "SoundLocalization",
)


def load_topics(path: str | Path) -> TopicMap:
    """Read a topic file; unknown keys are an error, names must be ROS graph names."""
    file = Path(path)
    try:
        text = file.read_text(encoding="utf-8")
    except OSError as err:
        raise ConfigError(str(file), "(file)", "", f"cannot read: {err.strerror}") from None
    pairs = parse_key_values(text, str(file))
    for key, topic in pairs.items():
        if key not in TOPIC_KEYS:
            raise ConfigError(
                str(file), key, topic, f"unknown key (known: {', '.join(TOPIC_KEYS)})"
            )
        if not topic.startswith("/") or " " in topic:
            raise ConfigError(str(file), key, topic, "expected an absolute topic name")
    return TopicMap(pairs, str(file))
