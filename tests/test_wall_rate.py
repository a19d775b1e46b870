"""The tick loop's WallRate keeps rospy.Rate's schedule on the monotonic clock.

The schedule is checked on a fake clock (``ros_adapter.node.main.time`` replaced for the
test), so what is asserted is when the rate sleeps and until when, not how long this
machine took to wake up: how punctually the real node ticks under load is a measured
figure, the tick period and jitter of ``benchmarks/performance.py``.
"""

from __future__ import annotations

import time

import pytest

import ros_adapter.node.main
from ros_adapter.node.main import WallRate


class FakeTime:
    """``time.monotonic`` and ``time.sleep`` on a clock that moves only when told."""

    def __init__(self, start: float = 1000.0) -> None:
        self.now = start
        self.sleeps: list[float] = []

    def monotonic(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        assert seconds > 0.0, f"slept {seconds} s"
        self.sleeps.append(seconds)
        self.now += seconds

    def work(self, seconds: float) -> None:
        """The tick itself: time passes without a sleep."""
        self.now += seconds


@pytest.fixture
def clock(monkeypatch: pytest.MonkeyPatch) -> FakeTime:
    fake = FakeTime()
    monkeypatch.setattr(ros_adapter.node.main, "time", fake)
    return fake


def test_ticks_keep_their_period_whatever_each_tick_costs(clock: FakeTime) -> None:
    t0 = clock.now
    rate = WallRate(100.0)  # 10 ms
    work = [0.001, 0.003, 0.0, 0.0085, 0.002] * 4
    woke = []
    for cost in work:
        clock.work(cost)
        rate.sleep()
        woke.append(clock.now)
    # every tick starts on the schedule t0 + k * 10 ms: the work does not accumulate
    assert woke == pytest.approx([t0 + 0.01 * k for k in range(1, 21)], abs=1e-9)
    # each sleep is what the tick left of its period
    assert clock.sleeps == pytest.approx([0.01 - cost for cost in work], abs=1e-9)


def test_a_late_tick_is_caught_up_without_sleeping(clock: FakeTime) -> None:
    t0 = clock.now
    rate = WallRate(10.0)  # 100 ms: the first deadline is t0 + 0.1
    clock.work(0.15)  # 50 ms late: less than a period behind
    rate.sleep()
    assert clock.sleeps == []  # no sleep
    assert rate.deadline == pytest.approx(t0 + 0.2, abs=1e-9)  # the old schedule goes on
    rate.sleep()  # the next tick comes back on it
    assert clock.sleeps == pytest.approx([0.05], abs=1e-9)
    assert clock.now == pytest.approx(t0 + 0.2, abs=1e-9)


def test_more_than_a_period_behind_starts_again_from_now(clock: FakeTime) -> None:
    rate = WallRate(10.0)
    clock.work(0.25)  # 150 ms past the first deadline
    late = clock.now
    rate.sleep()
    assert clock.sleeps == []
    assert rate.deadline == pytest.approx(late + 0.1, abs=1e-9)  # no burst of catch-up ticks
    rate.sleep()
    assert clock.sleeps == pytest.approx([0.1], abs=1e-9)  # a whole period, from now


def test_on_the_real_clock_a_tick_never_starts_before_its_deadline() -> None:
    # Only a lower bound: a loaded machine may wake late, but never early.
    rate = WallRate(200.0)
    for _ in range(5):
        deadline = rate.deadline
        rate.sleep()
        assert time.monotonic() >= deadline - 1e-6  # (float rounding)
