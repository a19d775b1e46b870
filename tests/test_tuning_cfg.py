"""config/Attention.cfg agrees with the parser, and the tuning callback's contract; no
ROS master (the .cfg is run by ros_adapter.codegen.cfggen, as at set-up, into a temporary folder).

The oracle is the parser's own data: every parameter's min and max are its key's
``RANGES`` entry, its default the ``AttentionConfig`` default in the file's unit, and
every default, fed back through the parser, gives the defaults again.
"""

from __future__ import annotations

import ast
import dataclasses
import importlib.util
import math
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

from attention_bt.model.config import (
    ENGAGEMENT_MODES,
    KEYS,
    RANGES,
    SOCIAL_STRATEGIES,
    VOICE_POLICIES,
    AttentionConfig,
    ConfigError,
    config_from_pairs,
)
from ros_adapter.codegen import cfggen
from ros_adapter.node.tuning import LiveTuning

REQUIRED = [
    "socialFixationTime",
    "scanningFixationTime",
    "seekingDwellTime",
    "habituationFrames",
    "inhibitionFrames",
    "habituationRate",
    "socialHabituationFrames",
    "socialHabituationFactor",
    "peakHeadVelocity",
    "realignmentThreshold",
    "engagementDistance",
    "socialEngagedDistance",
    "socialAttentionMode",
    "engagementMode",
    "glanceTime",
    "engagementLostTime",
    "voiceOutsideView",
    "faceStimulus",
    "voiceStimulus",
    "saliencyStimulus",
    "motionStimulus",
    "retargetDeadBand",
]
ENUMS = {
    "socialAttentionMode": SOCIAL_STRATEGIES,
    "engagementMode": ENGAGEMENT_MODES,
    "voiceOutsideView": VOICE_POLICIES,
}


@pytest.fixture(scope="module")
def generated(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    path = cfggen.generate(tmp_path_factory.mktemp("cfg"))
    spec = importlib.util.spec_from_file_location("generated_attention_config", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def params(module: ModuleType) -> dict[str, dict[str, Any]]:
    from dynamic_reconfigure.encoding import extract_params

    return {p["name"]: p for p in extract_params(module.config_description)}


def file_default(key: str) -> object:
    """The default as the file writes it: degrees where the file speaks degrees."""
    attr, parse = KEYS[key]
    value = getattr(AttentionConfig(), attr)
    return math.degrees(value) if key in RANGES and RANGES[key].degrees else value


def test_every_required_key_and_every_motion_key_is_tunable(generated: ModuleType) -> None:
    names = set(params(generated))
    assert set(REQUIRED) <= names
    assert names <= set(KEYS)
    motion = {k for k in KEYS if k.startswith("motion") and (k in RANGES or k.endswith("Stimulus"))}
    assert motion <= names  # e.g. motionSaliencyBoost, once the parser has it


def test_every_number_has_the_parsers_range_and_default(generated: ModuleType) -> None:
    numbers = {k: p for k, p in params(generated).items() if k in RANGES}
    assert numbers
    for key, p in numbers.items():
        rng = RANGES[key]
        assert p["type"] == ("int" if rng.whole else "double"), key
        assert (p["min"], p["max"]) == (rng.low, rng.high), key
        assert p["default"] == pytest.approx(file_default(key), rel=1e-12, abs=1e-12), key
        assert rng.contains(p["default"]), key
        assert rng.interval in p["description"], key


def test_enums_list_the_parsers_choices_and_switches_are_bools(generated: ModuleType) -> None:
    for key, p in params(generated).items():
        if key in ENUMS:
            assert p["type"] == "str"
            enum = ast.literal_eval(p["edit_method"])["enum"]
            assert tuple(c["value"] for c in enum) == ENUMS[key]
            assert p["default"] == file_default(key)
            for choice in ENUMS[key]:
                config_from_pairs({key: choice}, "test")
        elif key not in RANGES:
            assert p["type"] == "bool", key
            assert p["default"] is file_default(key) is True


def test_the_defaults_parse_back_to_the_defaults(generated: ModuleType) -> None:
    assert config_from_pairs(generated.defaults, "test") == AttentionConfig()


def test_an_open_low_minimum_passes_dynamic_reconfigure_and_the_parser_refuses_it(
    generated: ModuleType,
) -> None:
    open_low = [k for k in params(generated) if k in RANGES and RANGES[k].open_low]
    assert "socialFixationTime" in open_low
    for key in open_low:
        with pytest.raises(ConfigError, match=rf"{key}.*\(0, "):
            config_from_pairs({key: generated.min[key]}, "dynamic_reconfigure")


def test_a_second_generator_run_changes_nothing(tmp_path: Path) -> None:
    assert cfggen.main(["--out", str(tmp_path), "--if-changed"]) == 0
    module = tmp_path / "python" / cfggen.PACKAGE / "cfg" / "AttentionConfig.py"
    stamp = module.stat().st_mtime_ns
    assert cfggen.main(["--out", str(tmp_path), "--if-changed"]) == 0
    assert module.stat().st_mtime_ns == stamp
    assert (tmp_path / "python" / cfggen.PACKAGE / "__init__.py").is_file()


# -- the callback's contract (the ROS tests do the same through a server) ------------


class Log:
    def __init__(self) -> None:
        self.warnings: list[str] = []
        self.infos: list[str] = []


def tuning(generated: ModuleType, config: AttentionConfig) -> tuple[LiveTuning, Log]:
    """A started server's callback: it has had the server's first call, with the
    running values (here the defaults)."""
    log = Log()
    live = LiveTuning(config, generated.type, log.warnings.append, log.infos.append)
    assert live.reconfigure(dict(generated.defaults)) == generated.defaults
    assert live.apply() == [] and not log.warnings
    return live, log


def test_a_first_call_that_differs_means_a_stale_description_and_keeps_the_values(
    generated: ModuleType,
) -> None:
    config = AttentionConfig(peak_head_velocity=math.radians(400.0))
    log = Log()
    live = LiveTuning(config, generated.type, log.warnings.append, log.infos.append)
    clamped = {**generated.defaults, "peakHeadVelocity": 300.0}  # as if its max were 300
    assert live.reconfigure(clamped)["peakHeadVelocity"] == 400.0
    assert "scripts/setup.sh" in log.warnings[0] and "kept peakHeadVelocity 400" in log.warnings[0]
    assert live.apply() == []


def test_an_accepted_value_changes_the_config_only_when_applied(generated: ModuleType) -> None:
    config = AttentionConfig()
    live, log = tuning(generated, config)
    reply = live.reconfigure({**generated.defaults, "peakHeadVelocity": 100.0})
    assert reply["peakHeadVelocity"] == 100.0
    assert config.peak_head_velocity == pytest.approx(math.radians(200.0))  # not yet
    assert live.apply() == ["peakHeadVelocity 200 -> 100"]
    assert config.peak_head_velocity == pytest.approx(math.radians(100.0))
    assert log.infos == ["tuned: peakHeadVelocity 200 -> 100"]


def test_requests_between_ticks_compose_and_the_newest_wins(generated: ModuleType) -> None:
    config = AttentionConfig()
    live, _ = tuning(generated, config)
    first = live.reconfigure({**generated.defaults, "glanceTime": 2.0})
    live.reconfigure({**first, "glanceTime": 3.0, "engagementMode": "semi"})
    assert live.apply() == ["engagementMode unengaged -> semi", "glanceTime 1 -> 3"]
    assert (config.glance_s, config.engagement_mode) == (3.0, "semi")


@pytest.mark.parametrize(
    ("key", "value", "said"),
    [
        ("socialFixationTime", 0.0, "expected a number in (0, 10.0] s"),
        ("engagementMode", "bogus", "expected one of unengaged, semi, full"),
    ],
)
def test_a_refused_value_is_logged_and_the_previous_values_come_back(
    generated: ModuleType, key: str, value: object, said: str
) -> None:
    config = AttentionConfig()
    before = dataclasses.replace(config)
    live, log = tuning(generated, config)
    reply = live.reconfigure({**generated.defaults, "glanceTime": 2.0, key: value})
    assert reply[key] == generated.defaults[key]
    assert reply["glanceTime"] == generated.defaults["glanceTime"]  # the whole request
    assert len(log.warnings) == 1
    assert key in log.warnings[0] and said in log.warnings[0]
    assert live.apply() == [] and config == before


def test_the_configuration_files_header_lists_every_tunable_key(generated: ModuleType) -> None:
    ini = cfggen.REPO / "config" / "overtAttentionConfiguration.ini"
    header = ini.read_text(encoding="utf-8").split("\n\n", 1)[0]
    listed = header.split("Live tuning", 1)[1]
    words = set(listed.replace(",", " ").replace("(", " ").replace(")", " ").split())
    assert set(params(generated)) <= words
