"""The head controller's fault window: when it opens and closes, what it does with the
goals that arrive, and the ground truth it keeps."""

from __future__ import annotations

import pytest

from attention_bt.sim.head_faults import CLOSED, OPENED, RUN, HeadFault
from attention_bt.sim.realism import Realism, RealismError, realism_from_value


def test_the_window_opens_and_closes_once_each_at_its_own_times() -> None:
    fault = HeadFault("abort", start_s=2.0, duration_s=3.0)
    assert fault.update(1.9) == []
    assert fault.update(2.04) == [OPENED]
    assert fault.update(3.0) == []
    assert fault.update(5.01) == [CLOSED]
    assert fault.update(9.0) == []
    assert (fault.counts.started_at, fault.counts.ended_at) == (2.0, 5.0)


def test_a_tick_that_skips_the_whole_window_still_reports_both_events() -> None:
    fault = HeadFault("reject", start_s=1.0, duration_s=0.01)
    assert fault.update(2.0) == [OPENED, CLOSED]


@pytest.mark.parametrize("mode", ["abort", "reject", "ignore"])
def test_goals_inside_the_window_meet_the_fault_and_are_counted(mode: str) -> None:
    fault = HeadFault(mode, start_s=1.0, duration_s=1.0)
    verdicts = [fault.on_goal(t) for t in (0.5, 1.0, 1.5, 2.0, 2.5)]
    assert verdicts == [RUN, mode, mode, RUN, RUN]  # [start, end): the end is outside
    counts = fault.counts.as_dict()
    assert counts[{"abort": "aborted", "reject": "rejected", "ignore": "ignored"}[mode]] == 2


def test_no_mode_or_no_length_is_no_fault() -> None:
    for fault in (HeadFault("none", 0.0, 10.0), HeadFault("abort", 1.0, 0.0)):
        assert fault.update(5.0) == [] and fault.on_goal(5.0) == RUN


def test_the_ground_truth_record_says_what_the_window_did() -> None:
    fault = HeadFault.from_realism(
        Realism(head_fault="abort", head_fault_start_s=1.0, head_fault_duration_s=2.0)
    )
    fault.update(1.5)
    fault.on_goal(1.6)
    record = fault.record(1.7)
    assert record["mode"] == "abort" and record["active"] is True
    assert record["started_at"] == 1.0 and record["ended_at"] is None
    assert record["aborted"] == 1 and record["rejected"] == 0


@pytest.mark.parametrize(
    ("settings", "field", "words"),
    [
        ({"head_fault": "explode"}, "realism.head_fault", "one of none, abort"),
        ({"head_fault": 3}, "realism.head_fault", "one of"),
        ({"head_fault_start_s": -1.0}, "realism.head_fault_start_s", ">= 0"),
        ({"head_fault_duration_s": "long"}, "realism.head_fault_duration_s", "number"),
        ({"fov_scale": 2.5}, "realism.fov_scale", "0.5 to 2"),
        ({"distortion_k1": -0.31}, "realism.distortion_k1", "-0.3 to 0.3"),
        ({"frame_stamp_error_s": 0.25}, "realism.frame_stamp_error_s", "0 to 0.2"),
    ],
)
def test_bad_fault_and_camera_settings_name_the_field(
    settings: dict[str, object], field: str, words: str
) -> None:
    with pytest.raises(RealismError) as err:
        realism_from_value(settings)
    assert err.value.field == field and words in err.value.reason


def test_a_scenario_can_set_every_new_setting() -> None:
    r = realism_from_value(
        {
            "fov_scale": 1.2,
            "distortion_k1": -0.1,
            "frame_stamp_error_s": 0.05,
            "head_fault": "Vanish",
            "head_fault_start_s": 3,
            "head_fault_duration_s": 2,
        }
    )
    assert (r.fov_scale, r.distortion_k1, r.frame_stamp_error_s) == (1.2, -0.1, 0.05)
    assert r.head_fault == "vanish" and r.head_fault_window == (3.0, 5.0)
    assert "head_fault=vanish" in r.describe()
