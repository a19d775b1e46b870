"""Configuration of the attention controller: one frozen dataclass and its parser.

The file format is the original node's: one ``key value`` pair a line, ``#`` starts a
comment. Every key, its unit and its default is documented in
``config/overtAttentionConfiguration.ini``; this module is the single place that turns
text into typed values. A bad file, key or value raises :class:`ConfigError` naming the
file, the key and the value, so start-up stops with a message a person can act on.

Every number is checked against physics when it is parsed (:class:`Range`: a head angle
within the joint's range, a velocity within the joint's or the base's limit, a fraction
in [0, 1], a duration, rate or count positive and bounded), and the refusal names the
allowed range; :func:`validate` makes the checks that involve two keys. So a
configuration that parses is one the tick loop can run with.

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
from attention_bt.model.limits import PEPPER_HEAD
from attention_bt.model.modes import MODES

CAMERA_NAMES = ("FrontCamera", "StereoCamera", "RealSenseCamera")
SOCIAL_STRATEGIES = ("saliency", "random")
ENGAGEMENT_MODES = ("unengaged", "semi", "full")
VOICE_POLICIES = ("spec", "orient")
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
    joint_state_timeout_s: float = 0.2  # an older joint reading does not plan a head move
    face_detection_latency_s: float = 0.15  # image capture -> face message arrival
    sound_localization_latency_s: float = 0.10  # sound -> localisation message arrival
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
    motion_saliency_boost: float = 1.2  # added to the map at moving places, after memory
    motion_threshold: float = 0.15  # frame difference (of the grey range) that is motion
    scan_fixation_s: float = 1.0  # how long scanning holds a fixation before the next
    # social
    social_habituation_frames: int = 3
    social_habituation_factor: float = 0.5  # multiplier for a recent winner's salience
    random_voice_every: int = 20
    unknown_depth_m: float = 2.0  # depth assumed for a face whose depth is 0 (unknown)
    social_engaged_distance_m: float = 3.0  # a face this close counts as engagement
    social_fixation_s: float = 2.0  # how long social mode stays on a person at least
    voice_face_match: float = math.radians(15.0)  # a face this close to a voice is the speaker
    gaze_shift_hysteresis: float = math.radians(10.0)  # a shift under way: nearer is the same
    gaze_shift_salience_margin: float = 0.5  # ...farther must be this much more salient
    engagement_mode: str = "unengaged"  # unengaged (D5.3), semi (glances), full (stays)
    glance_s: float = 1.0  # semi-engaged: how long a glance at a new stimulus lasts
    engagement_lost_s: float = 3.0  # engaged: the person unseen this long is lost
    voice_outside_view: str = "spec"  # spec (D5.3: ignored while faces are seen) or orient
    voice_persist_readings: int = 2  # orient: this many readings of one voice...
    voice_persist_s: float = 0.6  # ...within this window, from within voice_persist_spread
    voice_persist_spread: float = math.radians(25.0)
    # stimuli that can be switched off at run time
    face_stimulus: bool = True
    voice_stimulus: bool = True
    saliency_stimulus: bool = True
    motion_stimulus: bool = True
    # seeking
    seek_head_angles: tuple[float, ...] = tuple(math.radians(a) for a in (-40.0, 0.0, 40.0, 0.0))
    seek_pitch: float = -0.2  # the neutral pitch; see seekingHeadPitch in the .ini
    seek_dwell_s: float = 1.5
    seek_rotations: int = 4
    seek_rotation: float = math.radians(90.0)
    # head motion
    arrival_tolerance: float = math.radians(2.0)
    retarget_dead_band: float = math.radians(1.0)  # a smaller target shift plans no move
    head_move_timeout_s: float = 5.0
    # /overtAttention/look_at
    world_frame: str = "odom"  # the TF frame /robotLocalization/pose is in

    def __post_init__(self) -> None:
        """Every field within its key's range and the cross-key checks
        (:func:`check_fields`, :func:`validate`): a configuration built in code, as an
        embedding controller does, is refused as the .ini loader refuses the same
        values, naming the file key, the value in the file's unit and the range."""
        check_fields(self, "AttentionConfig")
        validate(self, "AttentionConfig")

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

    def update_from(self, other: AttentionConfig) -> list[str]:
        """Take ``other``'s values in place; the names of the fields that changed.

        The one way a running tree's configuration changes (live tuning): the tree's
        behaviours share this instance and read it every tick, so the new values take
        effect on the next tick. Call it on the tick thread, with a configuration that
        was validated (:func:`config_from_pairs`). Otherwise the configuration is a
        value: frozen.
        """
        changed = []
        for spec in dataclasses.fields(self):
            value = getattr(other, spec.name)
            if getattr(self, spec.name) != value:
                object.__setattr__(self, spec.name, value)
                changed.append(spec.name)
        return changed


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


# Physical ranges in the file's units (degrees where the file speaks degrees), rounded
# INWARDS to one decimal so that every value the message allows is really allowed.
_YAW_MIN_DEG = math.ceil(math.degrees(PEPPER_HEAD.yaw_min) * 10.0) / 10.0  # -119.5
_YAW_MAX_DEG = math.floor(math.degrees(PEPPER_HEAD.yaw_max) * 10.0) / 10.0  # +119.5
_PITCH_MIN_DEG = math.ceil(math.degrees(PEPPER_HEAD.pitch_min) * 10.0) / 10.0  # -40.5 (up)
_PITCH_MAX_DEG = math.floor(math.degrees(PEPPER_HEAD.pitch_max) * 10.0) / 10.0  # +36.5 (down)
_HEAD_VELOCITY_DEG = math.floor(
    math.degrees(min(PEPPER_HEAD.yaw_velocity, PEPPER_HEAD.pitch_velocity))
)  # 420 deg/s: HeadYaw's 7.34 rad/s, the slower head joint
BASE_MAX_ANGULAR_VELOCITY = 2.0
"""rad/s: NAOqi's maximum base turn rate (MaxVelTheta), well below HeadYaw's 7.34 rad/s,
so the head can always counter-rotate the base during a realignment."""

_HEAD_YAW = f"HeadYaw's range {PEPPER_HEAD.yaw_min:+.4f} ... {PEPPER_HEAD.yaw_max:+.4f} rad"
_HEAD_PITCH = f"HeadPitch's range {PEPPER_HEAD.pitch_min:+.4f} ... {PEPPER_HEAD.pitch_max:+.4f} rad"


@dataclass(frozen=True)
class Range:
    """The parser of a numeric key: a number in the file's unit, within its range.

    ``low`` and ``high`` are in the file's unit; ``low`` is excluded when ``open_low``.
    ``whole``: a whole number (frames, ticks, rotations). ``degrees``: the file speaks
    degrees and the value is stored in radians. ``why`` says where the range comes from;
    the refusal names the range, the unit and the why. The ranges are data
    (:data:`RANGES`) so that documentation and tests can read them.
    """

    low: float
    high: float
    unit: str
    why: str
    open_low: bool = False
    whole: bool = False
    degrees: bool = False

    @property
    def interval(self) -> str:
        """The range as written in the documentation, e.g. ``(0, 2.0]``."""
        return f"{'(' if self.open_low else '['}{self.low}, {self.high}]"

    @property
    def expected(self) -> str:
        kind = "a whole number" if self.whole else "a number"
        unit = f" {self.unit}" if self.unit else ""
        return f"expected {kind} in {self.interval}{unit} ({self.why})"

    def contains(self, value: float) -> bool:
        """True if ``value`` (file unit) is in the range; False for NaN."""
        above = value > self.low if self.open_low else value >= self.low
        return above and value <= self.high

    def holds(self, stored: object) -> bool:
        """True if ``stored`` (the dataclass's unit: radians where the file speaks
        degrees) is a value this key's parser could have produced."""
        if isinstance(stored, bool) or not isinstance(stored, (int, float)):
            return False
        if self.whole and not isinstance(stored, int):
            return False
        if not math.isfinite(stored):
            return False
        if not self.degrees:
            return self.contains(stored)
        low, high = math.radians(self.low), math.radians(self.high)
        above = stored > low if self.open_low else stored >= low
        return above and stored <= high

    def shown(self, stored: object) -> str:
        """``stored`` as the file would write it (degrees where the file speaks them)."""
        if self.degrees and isinstance(stored, (int, float)) and not isinstance(stored, bool):
            return f"{math.degrees(stored):g}"
        return str(stored)

    def __call__(self, text: str) -> float:
        try:
            value: float = int(text) if self.whole else float(text)
        except ValueError:
            raise ValueError(self.expected) from None
        if not self.contains(value):
            raise ValueError(self.expected)
        if not self.degrees:
            return value
        stored = math.radians(value)
        if self.open_low and stored <= math.radians(self.low):  # 1e-320 deg is 0 rad
            raise ValueError(f"{self.expected}; {text} deg rounds to {self.low} rad")
        return stored


def _in_range(low: float, high: float, unit: str, why: str, *, open_low: bool = False) -> Range:
    """A number in ``[low, high]`` (``(low, high]`` with ``open_low``), stored as is."""
    return Range(low, high, unit, why, open_low=open_low)


def _angle(low: float, high: float, why: str, *, open_low: bool = False) -> Range:
    """An angle in degrees in the file, within ``[low, high]`` degrees; stored in radians."""
    return Range(low, high, "deg", why, open_low=open_low, degrees=True)


def _count(low: int, high: int, unit: str, why: str) -> Range:
    """A whole number in ``[low, high]``."""
    return Range(low, high, unit, why, whole=True)


@dataclass(frozen=True)
class AngleList:
    """The parser of a list of angles (degrees, comma or space separated), each in
    ``item``'s range, at least one and at most ``most`` of them; stored in radians."""

    item: Range
    most: int

    @property
    def expected(self) -> str:
        return (
            f"expected 1 to {self.most} angles, e.g. -40,0,40,0, each in "
            f"{self.item.interval} {self.item.unit} ({self.item.why})"
        )

    def holds(self, stored: object) -> bool:
        """True if ``stored`` is a tuple of 1 to ``most`` angles (radians), each in range."""
        return (
            isinstance(stored, tuple)
            and 1 <= len(stored) <= self.most
            and all(self.item.holds(a) for a in stored)
        )

    def shown(self, stored: object) -> str:
        if isinstance(stored, tuple):
            return ",".join(self.item.shown(a) for a in stored)
        return str(stored)

    def __call__(self, text: str) -> tuple[float, ...]:
        parts = [p for p in text.replace(",", " ").split() if p]
        if not 1 <= len(parts) <= self.most:
            raise ValueError(self.expected)
        try:
            return tuple(self.item(p) for p in parts)
        except ValueError:
            raise ValueError(self.expected) from None


def _one_of(choices: tuple[str, ...]) -> Callable[[str], str]:
    def parse(text: str) -> str:
        if text not in choices:
            raise ValueError(f"expected one of {', '.join(choices)}")
        return text

    return parse


def _filename(text: str) -> str:
    if not text.strip():
        raise ValueError("expected a file name")
    return text.strip()


def _frame_name(text: str) -> str:
    name = text.strip()
    if not name or name.startswith("/") or any(c.isspace() for c in name):
        raise ValueError("expected a TF frame name, e.g. odom (no spaces, no leading /)")
    return name


_FOV = "a real lens: Pepper's cameras see 44 to 70 deg, a wide-angle lens up to 120"
_DISTANCE = "beyond 10 m no face detector finds a face"
_FRAMES = "under a minute at 20 frames/s"
_HOLD = "a longer hold stalls the mode"

# file key -> (dataclass field, parser). The order is the order of the documented file.
KEYS: dict[str, tuple[str, Callable[[str], Any]]] = {
    "camera": ("camera", _one_of(CAMERA_NAMES)),
    "realignmentThreshold": (
        "realignment_threshold",
        _angle(0, _YAW_MAX_DEG, _HEAD_YAW, open_low=True),
    ),
    "xOffsetToHeadYaw": ("x_offset_to_head_yaw", _angle(-30, 30, "a calibration offset")),
    "yOffsetToHeadPitch": ("y_offset_to_head_pitch", _angle(-30, 30, "a calibration offset")),
    "robotTopics": ("robot_topics", _filename),
    "simulatorTopics": ("simulator_topics", _filename),
    "socialAttentionMode": ("social_attention_mode", _one_of(SOCIAL_STRATEGIES)),
    "verboseMode": ("verbose_mode", _parse_bool),
    "platform": ("platform", _one_of(PLATFORMS)),
    "initialMode": ("initial_mode", _one_of(MODES)),
    "tickRate": (
        "tick_rate_hz",
        _in_range(1, 100, "Hz", "slower leaves the head unwatched for a second or more"),
    ),
    "stalenessBudget": (
        "staleness_s",
        _in_range(0, 5.0, "s", "data older than that is history", open_low=True),
    ),
    "jointStateTimeout": (
        "joint_state_timeout_s",
        _in_range(0, 5.0, "s", "and at most stalenessBudget", open_low=True),
    ),
    "faceDetectionLatency": (
        "face_detection_latency_s",
        _in_range(0, 1.0, "s", "a slower detector is stalled"),
    ),
    "soundLocalizationLatency": (
        "sound_localization_latency_s",
        _in_range(0, 1.0, "s", "a slower localiser is stalled"),
    ),
    "engagementDistance": (
        "engagement_distance_m",
        _in_range(0, 10.0, "m", _DISTANCE, open_low=True),
    ),
    "peakHeadVelocity": (
        "peak_head_velocity",
        Range(
            10,
            _HEAD_VELOCITY_DEG,
            "deg/s",
            f"HeadYaw's limit {PEPPER_HEAD.yaw_velocity} rad/s = "
            f"{math.degrees(PEPPER_HEAD.yaw_velocity):.1f} deg/s, the slower head joint; "
            "below 10 a 90 deg gaze shift takes 17 s",
            degrees=True,
        ),
    ),
    "baseTopicSemantics": ("base_topic_semantics", _one_of(BASE_SEMANTICS)),
    "baseAngularVelocity": (
        "base_angular_velocity",
        _in_range(
            0.1,
            BASE_MAX_ANGULAR_VELOCITY,
            "rad/s",
            "NAOqi's maximum base turn rate; below 0.1 a quarter turn takes 16 s",
        ),
    ),
    "baseAngularAcceleration": (
        "base_angular_acceleration",
        _in_range(0.1, 10.0, "rad/s^2", "NAOqi's default is 0.75; below 0.1 a turn crawls"),
    ),
    "imageWidth": (
        "image_width",
        _count(40, 2560, "px", "NAOqi's smallest to largest image, 40x30 to 2560x1920"),
    ),
    "imageHeight": (
        "image_height",
        _count(30, 1920, "px", "NAOqi's smallest to largest image, 40x30 to 2560x1920"),
    ),
    "frontCameraHorizontalFov": ("front_hfov", _angle(10, 120, _FOV)),
    "frontCameraVerticalFov": ("front_vfov", _angle(10, 120, _FOV)),
    "stereoCameraHorizontalFov": ("stereo_hfov", _angle(10, 120, _FOV)),
    "stereoCameraVerticalFov": ("stereo_vfov", _angle(10, 120, _FOV)),
    "realSenseCameraHorizontalFov": ("realsense_hfov", _angle(10, 120, _FOV)),
    "realSenseCameraVerticalFov": ("realsense_vfov", _angle(10, 120, _FOV)),
    "neutralHeadPitch": ("neutral_pitch", _angle(_PITCH_MIN_DEG, _PITCH_MAX_DEG, _HEAD_PITCH)),
    "neutralHeadYaw": ("neutral_yaw", _angle(_YAW_MIN_DEG, _YAW_MAX_DEG, _HEAD_YAW)),
    "scanningYawLimit": ("scan_yaw_limit", _angle(0, _YAW_MAX_DEG, _HEAD_YAW, open_low=True)),
    "scanningPitchMin": ("scan_pitch_min", _angle(_PITCH_MIN_DEG, _PITCH_MAX_DEG, _HEAD_PITCH)),
    "scanningPitchMax": ("scan_pitch_max", _angle(_PITCH_MIN_DEG, _PITCH_MAX_DEG, _HEAD_PITCH)),
    "habituationRate": (
        "habituation_rate",
        _in_range(0, 1.0, "per frame", "of the normalised map"),
    ),
    "habituationFrames": ("habituation_frames", _count(0, 1000, "frames", _FRAMES)),
    "inhibitionFrames": ("ior_frames", _count(0, 1000, "frames", _FRAMES)),
    "habituationRadius": (
        "habituation_radius",
        _angle(0.1, 45, "at least a pixel of a VGA image, at most a place, not the view"),
    ),
    "faceSaliencyBoost": (
        "face_saliency_boost",
        _in_range(0, 1.0, "", "of the normalised map: 1 already makes a face win"),
    ),
    "motionSaliencyBoost": (
        "motion_saliency_boost",
        _in_range(
            0,
            2.0,
            "",
            "of the normalised map: above 1 a moving place beats every still one",
        ),
    ),
    "motionThreshold": (
        "motion_threshold",
        _in_range(
            0.004,
            1.0,
            "",
            "of the grey range, at least one grey level (1/255) of an 8-bit image; "
            "a compensated head turn over a still room leaves up to 0.1",
        ),
    ),
    "scanningFixationTime": (
        "scan_fixation_s",
        _in_range(0, 10.0, "s", _HOLD, open_low=True),
    ),
    "socialHabituationFrames": ("social_habituation_frames", _count(0, 1000, "frames", _FRAMES)),
    "socialHabituationFactor": (
        "social_habituation_factor",
        _in_range(0, 1.0, "", "a multiplier: 1 habituates nothing"),
    ),
    "randomVoiceEvery": (
        "random_voice_every",
        _count(1, 1000, "ticks", "under a minute at 20 Hz"),
    ),
    "unknownFaceDepth": (
        "unknown_depth_m",
        _in_range(0.3, 10.0, "m", "nearer, a face does not fit in the image; " + _DISTANCE),
    ),
    "socialEngagedDistance": (
        "social_engaged_distance_m",
        _in_range(0, 10.0, "m", _DISTANCE, open_low=True),
    ),
    "socialFixationTime": (
        "social_fixation_s",
        _in_range(0, 10.0, "s", _HOLD, open_low=True),
    ),
    "voiceFaceMatch": (
        "voice_face_match",
        _angle(0, 90, "sound localisation is good to about 20 deg", open_low=True),
    ),
    "gazeShiftHysteresis": (
        "gaze_shift_hysteresis",
        _angle(0, 90, "a person's face is about 10 deg across at 1 m"),
    ),
    "gazeShiftSalienceMargin": (
        "gaze_shift_salience_margin",
        _in_range(0, 10.0, "", "a fraction of the salience: 0 commits to nothing"),
    ),
    "engagementMode": ("engagement_mode", _one_of(ENGAGEMENT_MODES)),
    "glanceTime": (
        "glance_s",
        _in_range(0, 5.0, "s", "a longer glance is a change of whom it attends", open_low=True),
    ),
    "engagementLostTime": (
        "engagement_lost_s",
        _in_range(0, 30.0, "s", "longer waits for someone long gone", open_low=True),
    ),
    "voiceOutsideView": ("voice_outside_view", _one_of(VOICE_POLICIES)),
    "voicePersistReadings": (
        "voice_persist_readings",
        _count(1, 20, "readings", "more than 4 s of them at 5 Hz"),
    ),
    "voicePersistTime": (
        "voice_persist_s",
        _in_range(0, 5.0, "s", "a longer window hears old voices", open_low=True),
    ),
    "voicePersistSpread": (
        "voice_persist_spread",
        _angle(0, 90, "sound localisation is good to about 20 deg", open_low=True),
    ),
    "faceStimulus": ("face_stimulus", _parse_bool),
    "voiceStimulus": ("voice_stimulus", _parse_bool),
    "saliencyStimulus": ("saliency_stimulus", _parse_bool),
    "motionStimulus": ("motion_stimulus", _parse_bool),
    "seekingHeadAngles": (
        "seek_head_angles",
        AngleList(_angle(_YAW_MIN_DEG, _YAW_MAX_DEG, _HEAD_YAW), 16),
    ),
    "seekingHeadPitch": ("seek_pitch", _angle(_PITCH_MIN_DEG, _PITCH_MAX_DEG, _HEAD_PITCH)),
    "seekingDwellTime": ("seek_dwell_s", _in_range(0, 10.0, "s", _HOLD, open_low=True)),
    "seekingRotations": (
        "seek_rotations",
        _count(0, 8, "rotations", "and at most 360 deg in all"),
    ),
    "seekingRotationAngle": (
        "seek_rotation",
        _angle(0, 180, "beyond 180 the other way round is shorter", open_low=True),
    ),
    "arrivalTolerance": (
        "arrival_tolerance",
        _angle(0, 10, "a gaze further off is not on its target", open_low=True),
    ),
    "retargetDeadBand": (
        "retarget_dead_band",
        _angle(0, 10, "a wider band lets the gaze drift off a moving face"),
    ),
    "headMoveTimeout": (
        "head_move_timeout_s",
        _in_range(0, 10.0, "s", "longer leaves a stuck head unnoticed", open_low=True),
    ),
    "worldFrame": ("world_frame", _frame_name),
}

RANGES: dict[str, Range] = {
    key: parse for key, (_, parse) in KEYS.items() if isinstance(parse, Range)
}
"""The range of every numeric key (file key -> :class:`Range`), in the file's units."""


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
    try:  # each key was checked above; what is left to refuse involves two keys
        return dataclasses.replace(base or AttentionConfig(), **changes)
    except ConfigError as err:
        raise ConfigError(source, err.key, err.value, err.reason) from None


def _to_text(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return ",".join(str(v) for v in value)
    return str(value)


def check_fields(config: AttentionConfig, source: str) -> None:
    """Every field a value that its file key's parser (:data:`KEYS`, the one table for
    both) could have produced: a number within its :class:`Range`, one of the choices,
    a boolean, a name. Raises :class:`ConfigError` naming the file key."""
    for key, (attr, parse) in KEYS.items():
        value = getattr(config, attr)
        if isinstance(parse, (Range, AngleList)):
            if not parse.holds(value):
                raise ConfigError(source, key, parse.shown(value), parse.expected)
            continue
        if parse is _parse_bool:
            if not isinstance(value, bool):
                raise ConfigError(source, key, value, "expected true or false")
            continue
        try:
            ok = isinstance(value, str) and parse(value) == value
        except ValueError as err:
            raise ConfigError(source, key, value, str(err)) from None
        if not ok:
            raise ConfigError(source, key, value, "expected a string as the file gives it")


def validate(config: AttentionConfig, source: str) -> None:
    """Cross-key checks that no single parser can make (each key's own range is checked
    by its parser)."""
    if config.scan_pitch_min > config.scan_pitch_max:
        raise ConfigError(
            source,
            "scanningPitchMin",
            f"{math.degrees(config.scan_pitch_min):g}",
            f"must not exceed scanningPitchMax ({math.degrees(config.scan_pitch_max):g} deg)",
        )
    if config.joint_state_timeout_s > config.staleness_s:
        raise ConfigError(
            source,
            "jointStateTimeout",
            f"{config.joint_state_timeout_s:g}",
            f"expected a number in (0, stalenessBudget] s, stalenessBudget is "
            f"{config.staleness_s:g} s (a reading the inputs drop as stale cannot be fresh)",
        )
    turned = config.seek_rotations * math.degrees(config.seek_rotation)
    if turned > 360.0 + 1e-6:
        raise ConfigError(
            source,
            "seekingRotationAngle",
            f"{math.degrees(config.seek_rotation):g}",
            f"seekingRotations x seekingRotationAngle = {config.seek_rotations} x "
            f"{math.degrees(config.seek_rotation):g} = {turned:g} deg: expected at most "
            "360 deg (one full turn; more only looks where the search has looked)",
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
