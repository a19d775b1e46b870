"""Configuration: the shipped file documents every key, and bad input is named."""

import math
import re
from pathlib import Path

import pytest

from attention_bt.model.config import KEYS, AttentionConfig, ConfigError, load_config, load_topics

CONFIG = Path(__file__).resolve().parents[1] / "config"


def test_the_shipped_file_names_every_key_once() -> None:
    text = (CONFIG / "overtAttentionConfiguration.ini").read_text()
    keys = [m.group(1) for m in re.finditer(r"^(\w+)\s", text, re.MULTILINE)]
    assert sorted(keys) == sorted(KEYS)


def test_the_shipped_file_gives_the_documented_defaults() -> None:
    loaded = load_config(CONFIG / "overtAttentionConfiguration.ini")
    defaults = AttentionConfig()
    for field in defaults.__dataclass_fields__:
        want, got = getattr(defaults, field), getattr(loaded, field)
        if isinstance(want, (float, tuple)):
            assert got == pytest.approx(want, abs=1e-4), field
        else:
            assert got == want, field


def test_degrees_in_the_file_become_radians() -> None:
    loaded = load_config(CONFIG / "overtAttentionConfiguration.ini", {"realignmentThreshold": 30})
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
