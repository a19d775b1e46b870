"""How long each of the demo's phases runs (no ROS): the default demo's full lengths,
and a short demo that still gives each phase the time it needs to show its outcome."""

from __future__ import annotations

import pytest

from ros_adapter.tools.demo_phases import PHASES, Phase, phase_seconds


def phase(mode: str, seconds: float, least: float) -> Phase:
    return Phase(mode, "nobody.yaml", seconds, least, "story", "watch")


TWO = [phase("a", 10.0, 2.0), phase("b", 30.0, 6.0)]


def test_without_a_duration_each_phase_runs_its_full_length() -> None:
    assert phase_seconds(TWO, None) == [10.0, 30.0]


def test_a_short_duration_shares_what_is_left_after_the_least_times() -> None:
    # 24 s: 8 s of least times, 16 s left over the 32 s the phases lack: half of each
    assert phase_seconds(TWO, 24.0) == pytest.approx([6.0, 18.0])


def test_below_the_least_times_each_phase_gets_its_least() -> None:
    assert phase_seconds(TWO, 5.0) == pytest.approx([2.0, 6.0])


def test_beyond_the_full_lengths_every_phase_is_stretched() -> None:
    assert phase_seconds(TWO, 80.0) == pytest.approx([20.0, 60.0])


def test_a_longer_demo_never_shortens_a_phase() -> None:
    lengths = [phase_seconds(PHASES, d) for d in (10.0, 30.0, 45.0, 60.0, 98.0, 200.0)]
    for shorter, longer in zip(lengths, lengths[1:], strict=False):
        assert all(a <= b + 1e-9 for a, b in zip(shorter, longer, strict=True))


def test_the_30_s_demo_gives_each_mode_time_for_its_outcome() -> None:
    """What each outcome took in the simulator (2026-12-22, the machine shared with a
    benchmark), with a margin: person 2 turned to 4.8 s into social, four scanning
    directions in 4 s, seeking's person met after 12.4 s, location on its point after
    0.5 s, disabled's status within 0.2 s and no goal after it for a while."""
    seconds = dict(zip((p.mode for p in PHASES), phase_seconds(PHASES, 30.0), strict=True))
    assert seconds["social"] >= 8.0
    assert seconds["scanning"] >= 4.0
    assert seconds["seeking"] >= 15.0
    assert seconds["location"] >= 2.5
    assert seconds["disabled"] >= 2.5
    assert sum(seconds.values()) <= 36.0  # about 30 s: seeking ends when it finds


def test_a_phase_that_needs_more_than_its_full_length_is_refused() -> None:
    with pytest.raises(ValueError, match="phase a: least 12.0 s"):
        phase("a", 10.0, 12.0)
