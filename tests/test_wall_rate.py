"""The tick loop's WallRate keeps rospy.Rate's schedule on the monotonic clock."""

from __future__ import annotations

import time

from ros_adapter.node import WallRate


def test_ticks_keep_their_period_on_average() -> None:
    rate = WallRate(100.0)
    start = time.monotonic()
    for _ in range(20):
        rate.sleep()
    elapsed = time.monotonic() - start
    assert 0.19 <= elapsed < 0.30


def test_a_late_tick_is_caught_up_without_sleeping() -> None:
    t0 = time.monotonic()
    rate = WallRate(10.0)  # 100 ms: the first deadline is t0 + 0.1
    time.sleep(0.15)  # 50 ms late: less than a period behind
    start = time.monotonic()
    rate.sleep()
    assert time.monotonic() - start < 0.02  # no sleep (a sleep would take >= 50 ms)
    assert abs(rate.deadline - (t0 + 0.2)) < 0.01  # the old schedule goes on


def test_more_than_a_period_behind_starts_again_from_now() -> None:
    rate = WallRate(10.0)
    time.sleep(0.25)  # 150 ms past the first deadline
    start = time.monotonic()
    rate.sleep()
    assert time.monotonic() - start < 0.02
    assert abs(rate.deadline - (start + 0.1)) < 0.01  # no burst of catch-up ticks
