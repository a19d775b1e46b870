"""A clock that jumps back (a simulator reset) starts a new timeline: the arrival
records and the request inbox, without ROS."""

from __future__ import annotations

import pytest

from attention_bt.model.arrivals import ArrivalRecords
from attention_bt.model.modes import ModeInbox, ModeRejected

JOINTS, FACES = "/joint_states", "/faceDetection/data"


def test_an_input_arriving_at_50_hz_has_that_rate_and_its_times() -> None:
    records = ArrivalRecords([JOINTS, FACES])
    records.subscribed(JOINTS, 100.0)
    records.subscribed(FACES, 100.0)
    for k in range(51):
        records.arrived(JOINTS, 500.0 + 0.02 * k)
    assert records.rate(JOINTS, 501.0) == pytest.approx(50.0)
    assert records.first()[JOINTS] == 500.0
    assert records.newest()[JOINTS] == pytest.approx(501.0)
    assert records.silent() == [FACES]


def test_after_a_jump_back_a_subscribed_input_counts_from_the_jump_not_from_before() -> None:
    """The defect it removes: "subscribed -488.0 s ago, no message yet" on /diagnostics
    with joint states arriving at 50 Hz, because the subscription time and the first
    and newest arrivals were of the old timeline."""
    records = ArrivalRecords([JOINTS, FACES])
    records.subscribed(JOINTS, 100.0)
    records.subscribed(FACES, 100.0)
    records.arrived(JOINTS, 600.0)
    assert records.arrived(FACES, 600.0)  # the first face message
    records.restart(112.0)  # the simulator was reset: time is 112 s again
    assert records.since(JOINTS) == 112.0
    assert records.newest() == {JOINTS: None, FACES: None}
    assert records.silent() == [JOINTS, FACES]
    assert records.arrived(JOINTS, 112.02)  # the first of the new timeline
    records.arrived(JOINTS, 112.04)
    assert records.rate(JOINTS, 112.04) == pytest.approx(50.0)


def test_a_jump_back_leaves_an_unsubscribed_input_unsubscribed() -> None:
    records = ArrivalRecords([JOINTS, "/camera"])
    records.subscribed("/camera", 50.0)
    records.unsubscribed("/camera")
    records.restart(10.0)
    assert records.since("/camera") is None
    assert records.rate("/camera", 11.0) == 0.0


def test_a_restart_never_overwrites_a_request_the_service_accepted() -> None:
    """The defect it removes: "accepted seeking #2", then a clock jump queued a restart
    of the running social mode over it, and the next tick took social #3."""
    inbox = ModeInbox()
    inbox.put("social")
    assert inbox.take() is not None  # social runs
    accepted = inbox.put("seeking")  # answered 1, not yet taken by a tick
    assert inbox.restart("social") is None
    assert inbox.take() == accepted


def test_a_restart_queues_the_running_mode_afresh_when_nothing_waits() -> None:
    inbox = ModeInbox()
    first = inbox.put("location", 2.0, 1.0, 1.2)
    assert inbox.take() == first
    restarted = inbox.restart("location", (2.0, 1.0, 1.2))
    assert restarted is not None and restarted.seq > first.seq
    assert inbox.take() == restarted
    assert restarted.location == (2.0, 1.0, 1.2)
    with pytest.raises(ModeRejected):
        inbox.restart("seek")
