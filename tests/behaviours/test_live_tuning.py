"""Live tuning: a new configuration, validated as at start-up, takes effect on the next
tick of a running tree (the tree's behaviours share the configuration and read it)."""

from __future__ import annotations

import dataclasses
import math

import pytest

from attention_bt.model.config import AttentionConfig, ConfigError, config_from_pairs

from .rig import Rig


def tuned(config: AttentionConfig, **pairs: object) -> AttentionConfig:
    """What the node does with a reconfigure request: validate the file keys against
    the running configuration, then change it in place."""
    new = config_from_pairs(pairs, "dynamic_reconfigure", base=config)
    config.update_from(new)
    return config


def test_a_new_engaged_distance_changes_the_status_on_the_next_tick() -> None:
    config = AttentionConfig()
    rig = Rig.attention(config)
    rig.world.add_person(0.0, depth=2.5)
    rig.request("social")
    rig.tick(3)
    assert rig.status_pair() == ("social", 2)  # within 3 m
    tuned(config, socialEngagedDistance=2.0)
    rig.tick()
    assert rig.status_pair() == ("social", 1)
    assert rig.node("Report engagement").feedback_message == "social/1: nobody within 2.0 m"


def test_a_new_peak_velocity_makes_the_next_move_slower() -> None:
    config = AttentionConfig()
    rig = Rig.attention(config)
    rig.request("location", 1.0, 1.5, 1.2)  # a 56 deg turn of the head
    rig.tick(2)
    fast = rig.commands("send")[0].trajectory
    tuned(config, peakHeadVelocity=60)
    rig.request("location", 1.0, -1.5, 1.2)  # and the same the other way
    rig.tick_until(lambda: len(rig.commands("send")) >= 2, limit=40, what="the next move")
    slow = rig.commands("send")[1].trajectory
    assert fast is not None and slow is not None
    # at 60 deg/s a minimum-jerk move of A takes 1.875 A / V (A >= 56 deg here)
    assert slow.duration >= 1.875 * math.radians(56.0) / math.radians(60.0) - 0.02
    assert slow.duration > 1.5 * fast.duration


def test_a_new_fixation_time_holds_the_next_scanning_fixation_that_long() -> None:
    from .test_scanning import spots

    config = AttentionConfig()
    rig = Rig.attention(config)
    rig.world.show(spots())
    rig.request("scanning")
    tuned(config, scanningFixationTime=3.0)
    fixate = rig.node("Fixate")
    rig.tick_until(lambda: fixate.status.name == "RUNNING", limit=100, what="a fixation")
    assert fixate.feedback_message.startswith("holding, 3.0 s left")


def test_a_value_out_of_range_is_refused_exactly_as_at_start_up() -> None:
    config = AttentionConfig()
    before = dataclasses.replace(config)
    with pytest.raises(ConfigError) as err:
        tuned(config, baseAngularVelocity=8)
    assert "baseAngularVelocity" in str(err.value) and "[0.1, 2.0] rad/s" in str(err.value)
    assert config == before  # nothing changed


def test_the_spec_policy_tuned_in_during_an_orient_turn_ends_the_turn_at_once() -> None:
    """Keys take effect from the next tick, the orient policy's turn to a voice from
    outside the view too: under ``spec`` (D5.3) that voice is ignored while a face is in
    view, so the head goes back to ana instead of turning on to dan at 100 deg."""
    config = dataclasses.replace(AttentionConfig(), voice_outside_view="orient")
    rig = Rig.attention(config)
    rig.world.add_person(0.0, depth=1.5, label="ana")
    rig.request("social")
    rig.tick(20)
    rig.world.add_person(100.0, depth=1.5, label="dan")  # behind the camera's view
    rig.world.speak_from(100.0)
    rig.tick_until(lambda: math.degrees(rig.head().yaw) > 15.0, limit=40, what="the turn")
    tuned(config, voiceOutsideView="spec")
    furthest = 0.0
    for _ in range(60):  # three seconds; dan goes on talking
        rig.tick()
        furthest = max(furthest, math.degrees(rig.head().yaw))
    assert furthest < 60.0, "the turn to dan went on under the spec policy"
    assert abs(math.degrees(rig.head().yaw)) < 5.0, "not back on ana"
