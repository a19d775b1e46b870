"""Configuration: the shipped file documents every key, and bad input is named."""

import math
import re
from pathlib import Path
from typing import Any

import pytest

from attention_bt.model.config import (
    KEYS,
    RANGES,
    AttentionConfig,
    ConfigError,
    load_config,
    load_topics,
)
from attention_bt.model.limits import PEPPER_HEAD

CONFIG = Path(__file__).resolve().parents[1] / "config"
INI = CONFIG / "overtAttentionConfiguration.ini"


def test_the_shipped_file_names_every_key_once() -> None:
    text = INI.read_text()
    keys = [m.group(1) for m in re.finditer(r"^(\w+)\s", text, re.MULTILINE)]
    assert sorted(keys) == sorted(KEYS)


def documentation(text: str) -> dict[str, str]:
    """Each key of the .ini -> the comment block above it (shared by a group of keys)."""
    docs: dict[str, str] = {}
    block: list[str] = []
    after_key = False
    for line in text.splitlines():
        if line.startswith("#"):
            if after_key:
                block, after_key = [], False
            block.append(line)
        elif line.strip():
            docs[line.split()[0]] = "\n".join(block)
            after_key = True
    return docs


def test_the_shipped_file_documents_every_key_with_default_and_range() -> None:
    docs = documentation(INI.read_text())
    for key in KEYS:
        assert "Default" in docs[key], f"{key}: no default documented"
    for key, allowed in RANGES.items():
        assert allowed.interval in docs[key], f"{key}: range {allowed.interval} not documented"


def test_the_shipped_file_gives_the_documented_defaults() -> None:
    loaded = load_config(INI)
    defaults = AttentionConfig()
    for field in defaults.__dataclass_fields__:
        want, got = getattr(defaults, field), getattr(loaded, field)
        if isinstance(want, (float, tuple)):
            assert got == pytest.approx(want, abs=1e-4), field
        else:
            assert got == want, field


def test_degrees_in_the_file_become_radians() -> None:
    loaded = load_config(INI, {"realignmentThreshold": 30})
    assert loaded.realignment_threshold == pytest.approx(math.radians(30))


@pytest.mark.parametrize(
    ("line", "key"),
    [
        ("camera FishEye", "camera"),
        ("tickRate -5", "tickRate"),
        ("tickRate nan", "tickRate"),
        ("socialAttentionMode loud", "socialAttentionMode"),
        ("verboseMode maybe", "verboseMode"),
        ("bogusKey 1", "bogusKey"),
        ("habituationRate 3", "habituationRate"),
    ],
)
def test_a_bad_value_names_file_key_and_value(tmp_path: Path, line: str, key: str) -> None:
    path = tmp_path / "bad.ini"
    path.write_text(line + "\n")
    with pytest.raises(ConfigError) as err:
        load_config(path)
    message = str(err.value)
    assert str(path) in message
    assert key in message
    assert line.split()[1] in message


def test_a_missing_file_is_named(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cannot read"):
        load_config(tmp_path / "nope.ini")


def test_a_key_without_value_is_rejected(tmp_path: Path) -> None:
    path = tmp_path / "bad.ini"
    path.write_text("camera\n")
    with pytest.raises(ConfigError, match="needs a value"):
        load_config(path)


def test_topic_files_carry_the_original_keys() -> None:
    for name in ("pepperTopics.dat", "simulatorTopics.dat"):
        topics = load_topics(CONFIG / name)
        assert topics.get("Head") == "/pepper_dcm/Head_controller/follow_joint_trajectory"
        assert topics.get("FaceDetection") == "/faceDetection/data"


def test_a_relative_topic_name_is_rejected(tmp_path: Path) -> None:
    path = tmp_path / "t.dat"
    path.write_text("Head pepper/head\n")
    with pytest.raises(ConfigError, match="absolute"):
        load_topics(path)


# ----------------------------------------------------------------------------------
# Ranges: physics, checked when the file is parsed
# ----------------------------------------------------------------------------------

NOT_NUMBERS = {
    "camera",
    "robotTopics",
    "simulatorTopics",
    "socialAttentionMode",
    "verboseMode",
    "platform",
    "initialMode",
    "baseTopicSemantics",
    "seekingHeadAngles",  # a list: each angle within HeadYaw's range (tested below)
    "engagementMode",
    "voiceOutsideView",
    "faceStimulus",
    "voiceStimulus",
    "saliencyStimulus",
    "motionStimulus",
    "worldFrame",
}


def test_every_numeric_key_has_a_range() -> None:
    assert set(KEYS) - set(RANGES) == NOT_NUMBERS


def test_the_ranges_stay_inside_the_joint_and_base_limits() -> None:
    """Independent of how the parser writes them: the figures of figures.md."""
    head = PEPPER_HEAD
    for key in ("realignmentThreshold", "scanningYawLimit", "neutralHeadYaw"):
        assert math.radians(RANGES[key].high) <= head.yaw_max, key
    assert math.radians(RANGES["neutralHeadYaw"].low) >= head.yaw_min
    for key in ("neutralHeadPitch", "scanningPitchMin", "scanningPitchMax", "seekingHeadPitch"):
        assert math.radians(RANGES[key].low) >= head.pitch_min, key
        assert math.radians(RANGES[key].high) <= head.pitch_max, key
    assert math.radians(RANGES["peakHeadVelocity"].high) <= min(
        head.yaw_velocity, head.pitch_velocity
    )
    assert RANGES["baseAngularVelocity"].high <= 2.0  # NAOqi's maximum, rad/s
    assert RANGES["baseAngularVelocity"].high < head.yaw_velocity  # counter-rotation
    assert RANGES["tickRate"].high <= 100.0


# (key, a value just inside, one just outside, the range the refusal names, field, stored)
EDGES = [
    # velocities
    ("baseAngularVelocity", "2.0", "2.01", "[0.1, 2.0] rad/s", "base_angular_velocity", 2.0),
    ("baseAngularVelocity", "0.1", "0.09", "[0.1, 2.0] rad/s", "base_angular_velocity", 0.1),
    ("peakHeadVelocity", "420", "421", "[10, 420] deg/s", "peak_head_velocity", math.radians(420)),
    (
        "baseAngularAcceleration",
        "10",
        "10.1",
        "[0.1, 10.0] rad/s^2",
        "base_angular_acceleration",
        10,
    ),
    # fractions
    ("habituationRate", "1.0", "1.01", "[0, 1.0]", "habituation_rate", 1.0),
    ("socialHabituationFactor", "0", "-0.01", "[0, 1.0]", "social_habituation_factor", 0.0),
    ("faceSaliencyBoost", "1", "1.5", "[0, 1.0]", "face_saliency_boost", 1.0),
    # durations
    ("headMoveTimeout", "10", "10.5", "(0, 10.0] s", "head_move_timeout_s", 10.0),
    ("seekingDwellTime", "0.01", "0", "(0, 10.0] s", "seek_dwell_s", 0.01),
    ("faceDetectionLatency", "1.0", "1.1", "[0, 1.0] s", "face_detection_latency_s", 1.0),
    ("soundLocalizationLatency", "0", "-0.1", "[0, 1.0] s", "sound_localization_latency_s", 0.0),
    ("jointStateTimeout", "0.001", "0", "(0, 5.0] s", "joint_state_timeout_s", 0.001),
    ("stalenessBudget", "5", "5.5", "(0, 5.0] s", "staleness_s", 5.0),
    # angles (degrees in the file, radians inside)
    (
        "realignmentThreshold",
        "119.5",
        "119.6",
        "(0, 119.5] deg",
        "realignment_threshold",
        math.radians(119.5),
    ),
    (
        "realignmentThreshold",
        "0.5",
        "0",
        "(0, 119.5] deg",
        "realignment_threshold",
        math.radians(0.5),
    ),
    (
        "neutralHeadPitch",
        "-40.5",
        "-40.6",
        "[-40.5, 36.5] deg",
        "neutral_pitch",
        math.radians(-40.5),
    ),
    ("seekingHeadPitch", "36.5", "36.6", "[-40.5, 36.5] deg", "seek_pitch", math.radians(36.5)),
    (
        "neutralHeadYaw",
        "-119.5",
        "-120",
        "[-119.5, 119.5] deg",
        "neutral_yaw",
        math.radians(-119.5),
    ),
    ("scanningYawLimit", "119.5", "120", "(0, 119.5] deg", "scan_yaw_limit", math.radians(119.5)),
    ("arrivalTolerance", "10", "10.5", "(0, 10] deg", "arrival_tolerance", math.radians(10)),
    ("frontCameraHorizontalFov", "120", "121", "[10, 120] deg", "front_hfov", math.radians(120)),
    (
        "seekingHeadAngles",
        "-119.5,119.5",
        "-40,120",
        "[-119.5, 119.5] deg",
        "seek_head_angles",
        (math.radians(-119.5), math.radians(119.5)),
    ),
    # rates
    ("tickRate", "100", "101", "[1, 100] Hz", "tick_rate_hz", 100.0),
    ("tickRate", "1", "0.5", "[1, 100] Hz", "tick_rate_hz", 1.0),
    # counts
    ("habituationFrames", "1000", "1001", "[0, 1000] frames", "habituation_frames", 1000),
    ("inhibitionFrames", "0", "-1", "[0, 1000] frames", "ior_frames", 0),
    ("randomVoiceEvery", "1", "0", "[1, 1000] ticks", "random_voice_every", 1),
    ("seekingRotations", "0", "9", "[0, 8] rotations", "seek_rotations", 0),
    ("imageWidth", "2560", "2561", "[40, 2560] px", "image_width", 2560),
    ("imageHeight", "30", "29", "[30, 1920] px", "image_height", 30),
    # distances
    ("unknownFaceDepth", "0.3", "0.29", "[0.3, 10.0] m", "unknown_depth_m", 0.3),
    ("engagementDistance", "10", "10.1", "(0, 10.0] m", "engagement_distance_m", 10.0),
]


@pytest.mark.parametrize(("key", "inside", "outside", "allowed", "field", "stored"), EDGES)
def test_a_value_just_inside_the_range_is_accepted(
    tmp_path: Path, key: str, inside: str, outside: str, allowed: str, field: str, stored: object
) -> None:
    path = tmp_path / "edge.ini"
    path.write_text(f"{key} {inside}\n")
    assert getattr(load_config(path), field) == pytest.approx(stored)


@pytest.mark.parametrize(("key", "inside", "outside", "allowed", "field", "stored"), EDGES)
def test_a_value_just_outside_the_range_is_refused_naming_the_range(
    tmp_path: Path, key: str, inside: str, outside: str, allowed: str, field: str, stored: object
) -> None:
    path = tmp_path / "edge.ini"
    path.write_text(f"{key} {outside}\n")
    with pytest.raises(ConfigError) as err:
        load_config(path)
    assert str(err.value).startswith(f"{path}: key '{key}' = '{outside}': expected ")
    assert allowed in str(err.value)
    assert (err.value.source, err.value.key, err.value.value) == (str(path), key, outside)


def test_a_base_turning_faster_than_naoqi_allows_is_refused(tmp_path: Path) -> None:
    """8 rad/s used to pass and kill the tick loop at the first realignment."""
    path = tmp_path / "x.ini"
    path.write_text("baseAngularVelocity 8\n")
    with pytest.raises(ConfigError) as err:
        load_config(path)
    assert str(err.value) == (
        f"{path}: key 'baseAngularVelocity' = '8': expected a number in [0.1, 2.0] rad/s "
        "(NAOqi's maximum base turn rate; below 0.1 a quarter turn takes 16 s)"
    )


@pytest.mark.parametrize(
    ("key", "value", "allowed"),
    [
        ("baseAngularVelocity", 8, "[0.1, 2.0] rad/s"),
        ("baseAngularVelocity", 2.5, "[0.1, 2.0] rad/s"),
        ("peakHeadVelocity", 500, "[10, 420] deg/s"),
        ("habituationRate", -0.5, "[0, 1.0]"),
        ("seekingRotations", 3.5, "[0, 8] rotations"),
        ("tickRate", 1000, "[1, 100] Hz"),
    ],
)
def test_a_ros_parameter_out_of_range_is_refused_naming_the_range(
    key: str, value: object, allowed: str
) -> None:
    with pytest.raises(ConfigError) as err:
        load_config(INI, {key: value})
    message = str(err.value)
    assert message.startswith(f"ROS parameter: key '{key}' = '{value}': expected ")
    assert allowed in message


def test_a_ros_parameter_in_range_overrides_the_file() -> None:
    loaded = load_config(INI, {"baseAngularVelocity": 2, "jointStateTimeout": 0.3})
    assert loaded.base_angular_velocity == 2.0
    assert loaded.joint_state_timeout_s == pytest.approx(0.3)


@pytest.mark.parametrize(
    ("text", "key", "value", "says"),
    [
        ("jointStateTimeout 0.6\n", "jointStateTimeout", "0.6", "stalenessBudget is 0.5 s"),
        (
            "stalenessBudget 0.1\n",  # the default jointStateTimeout 0.2 no longer fits
            "jointStateTimeout",
            "0.2",
            "stalenessBudget is 0.1 s",
        ),
        ("seekingRotations 5\n", "seekingRotationAngle", "90", "5 x 90 = 450 deg"),
        (
            "seekingRotations 8\nseekingRotationAngle 50\n",
            "seekingRotationAngle",
            "50",
            "at most 360 deg",
        ),
        ("scanningPitchMin 10\n", "scanningPitchMin", "10", "scanningPitchMax (0 deg)"),
    ],
)
def test_cross_key_checks_name_both_keys(
    tmp_path: Path, text: str, key: str, value: str, says: str
) -> None:
    path = tmp_path / "cross.ini"
    path.write_text(text)
    with pytest.raises(ConfigError) as err:
        load_config(path)
    assert str(err.value).startswith(f"{path}: key '{key}' = '{value}': ")
    assert says in str(err.value)


def test_cross_key_checks_accept_the_edges(tmp_path: Path) -> None:
    path = tmp_path / "cross.ini"
    path.write_text(
        "stalenessBudget 0.1\njointStateTimeout 0.1\n"
        "seekingRotations 8\nseekingRotationAngle 45\n"
        "scanningPitchMin 5\nscanningPitchMax 5\n"
    )
    loaded = load_config(path)
    assert loaded.joint_state_timeout_s == loaded.staleness_s == pytest.approx(0.1)
    assert loaded.seek_rotations * loaded.seek_rotation == pytest.approx(2 * math.pi)


# --- a configuration built in code is checked as the file is ----------------------


def stored_value(key: str, text: str) -> object:
    """What the dataclass would hold for ``text`` in the file's unit, converted here
    (not by the parser under test): degrees to radians, whole numbers as int."""
    rng = RANGES[key]
    if rng.whole:
        return int(text)
    return math.radians(float(text)) if rng.degrees else float(text)


@pytest.mark.parametrize(("key", "inside", "outside", "allowed", "field", "stored"), EDGES)
def test_a_config_built_in_code_accepts_the_edge_and_refuses_beyond_it(
    key: str, inside: str, outside: str, allowed: str, field: str, stored: object
) -> None:
    if key not in RANGES:  # a list of angles: its own test below
        return
    edge: dict[str, Any] = {field: stored}
    beyond: dict[str, Any] = {field: stored_value(key, outside)}
    assert getattr(AttentionConfig(**edge), field) == stored
    with pytest.raises(ConfigError) as err:
        AttentionConfig(**beyond)
    assert (err.value.source, err.value.key) == ("AttentionConfig", key)
    assert allowed in str(err.value)


def test_the_documented_embedding_refuses_a_base_faster_than_naoqi_at_construction() -> None:
    """``AttentionConfig(base_angular_velocity=8.0)`` used to build a tree whose 13th
    tick raised ValueError in plan_realignment; now it is refused where it is written."""
    with pytest.raises(ConfigError) as err:
        AttentionConfig(base_angular_velocity=8.0)
    assert str(err.value) == (
        "AttentionConfig: key 'baseAngularVelocity' = '8.0': expected a number in "
        "[0.1, 2.0] rad/s (NAOqi's maximum base turn rate; below 0.1 a quarter turn takes 16 s)"
    )


@pytest.mark.parametrize(
    ("change", "key"),
    [
        ({"peak_head_velocity": math.nan}, "peakHeadVelocity"),
        ({"tick_rate_hz": math.inf}, "tickRate"),
        ({"image_width": 640.0}, "imageWidth"),  # a count must be a whole number
        ({"habituation_frames": True}, "habituationFrames"),  # a bool is not a count
        ({"camera": "Kinect"}, "camera"),
        ({"verbose_mode": "yes"}, "verboseMode"),
        ({"world_frame": "/odom"}, "worldFrame"),
        ({"seek_head_angles": ()}, "seekingHeadAngles"),
        ({"seek_head_angles": (math.radians(150.0),)}, "seekingHeadAngles"),
        ({"scan_pitch_min": 0.1, "scan_pitch_max": 0.0}, "scanningPitchMin"),
        ({"seek_rotations": 5}, "seekingRotationAngle"),  # 5 x 90 deg
    ],
)
def test_a_config_built_in_code_refuses_what_the_file_would(
    change: dict[str, Any], key: str
) -> None:
    with pytest.raises(ConfigError) as err:
        AttentionConfig(**change)
    assert err.value.key == key


def test_the_defaults_and_the_shipped_file_are_valid_configurations() -> None:
    # each would raise ConfigError, naming the key, if a default left its range
    assert AttentionConfig().base_angular_velocity == 1.0
    assert load_config(INI).base_angular_velocity == 1.0
