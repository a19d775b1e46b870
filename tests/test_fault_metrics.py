"""The fault figures from a hand-made ground truth: a fault window from 2 s to 4 s, the
person 20 deg off the optical axis until 5.3 s, then 1 deg: back 1.3 s after the window
closed; the simulator's count of goals planned from a stale pose read at the end."""

from __future__ import annotations

import pytest

from attention_bt.metrics.faults import fault_recovery
from attention_bt.metrics.trace import Trace


def record(t: float, off_deg: float, active: bool, stale: int = 0) -> dict[str, object]:
    return {
        "wall": 100.0 + t,
        "people": [{"id": "1", "camera_yaw_deg": off_deg, "camera_pitch_deg": 0.0}],
        "head_fault": {"mode": "abort", "active": active},
        "head_goals": {"stale_start_goals": stale},
    }


def trace(records: list[dict[str, object]]) -> Trace:
    return Trace(
        "fault_abort/seed1",
        "fault_person_moves.yaml",
        "social",
        1,
        100.0,
        107.0,
        ("fault",),
        truth=records,
    )


def test_recovery_counts_from_the_window_closing_to_the_face_within_4_degrees() -> None:
    records = [
        record(k / 10, 20.0 if k < 53 else 1.0, 20 <= k < 40, stale=2 if k > 45 else 0)
        for k in range(70)
    ]
    got = fault_recovery(trace(records))
    assert got.ended == pytest.approx(104.0)
    assert got.recovery_s == pytest.approx(1.3)
    assert got.stale_goals == 2


def test_a_gaze_that_never_comes_back_has_no_recovery_time() -> None:
    records = [record(k / 10, 20.0, 20 <= k < 40) for k in range(70)]
    assert fault_recovery(trace(records)).recovery_s is None


def test_a_run_without_a_fault_window_has_nothing_to_recover_from() -> None:
    records = [record(k / 10, 1.0, False) for k in range(70)]
    got = fault_recovery(trace(records))
    assert got.ended is None and got.recovery_s is None
