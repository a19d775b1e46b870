"""A bad configuration stops the node at once, naming file, key and value — before it
needs a ROS master (none runs here: the master URI points at a closed port)."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

NODE = Path(__file__).resolve().parents[1] / ".venv" / "bin" / "attention-node"


def run_node(*args: str) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:9/")
    return subprocess.run(
        [str(NODE), *args], env=env, capture_output=True, text=True, timeout=30, check=False
    )


@pytest.mark.parametrize(
    ("text", "key", "value"),
    [
        ("tickRate fast\n", "tickRate", "fast"),
        ("camera Kinect\n", "camera", "Kinect"),
        ("noSuchKey 3\n", "noSuchKey", "3"),
    ],
)
def test_a_bad_file_stops_start_up_naming_file_key_value(
    tmp_path: Path, text: str, key: str, value: str
) -> None:
    config = tmp_path / "overtAttentionConfiguration.ini"
    config.write_text(text)
    done = run_node("--config", str(config))
    assert done.returncode == 2
    assert str(config) in done.stderr and key in done.stderr and value in done.stderr


def test_a_bad_private_parameter_stops_start_up() -> None:
    done = run_node("_tickRate:=-3")
    assert done.returncode == 2
    assert "tickRate" in done.stderr and "-3" in done.stderr


def test_a_missing_topic_file_is_named(tmp_path: Path) -> None:
    config = tmp_path / "c.ini"
    config.write_text("robotTopics nowhere.dat\n")
    done = run_node("--config", str(config))
    assert done.returncode == 2
    assert "nowhere.dat" in done.stderr


def test_a_private_parameter_out_of_range_stops_start_up_naming_the_range() -> None:
    """A base faster than NAOqi's 2.0 rad/s used to start, then die at a realignment."""
    done = run_node("_baseAngularVelocity:=8")
    assert done.returncode == 2
    assert "ROS parameter: key 'baseAngularVelocity' = '8'" in done.stderr
    assert "[0.1, 2.0] rad/s" in done.stderr


def test_a_file_value_out_of_range_stops_start_up_naming_the_range(tmp_path: Path) -> None:
    config = tmp_path / "overtAttentionConfiguration.ini"
    config.write_text("tickRate 20\npeakHeadVelocity 500\n")
    done = run_node("--config", str(config))
    assert done.returncode == 2
    assert f"{config}: key 'peakHeadVelocity' = '500'" in done.stderr
    assert "[10, 420] deg/s" in done.stderr
