"""The motion-stimulus metrics on hand-made traces: no ROS, no tree.

Each trace holds ground-truth records at 10 Hz with an ``objects`` entry, built so the
answer is known: a camera that turns to a disc 0.6 s after it sets off, a goal chosen
on motion where nothing moved.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pytest

from attention_bt.metrics.stimulus import (
    HORIZON_S,
    MotionStimulus,
    motion_starts,
    motion_stimulus,
)
from attention_bt.metrics.trace import WARMUP_S, Trace
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.sim.world import World, ground_truth, load_scenario

T0 = 1000.0  # wall time of the scanning request
HALF_H, HALF_V = 69.5 / 2.0, 42.5 / 2.0  # the RealSense camera's half fields of view
REPO = Path(__file__).resolve().parents[1]

Obj = tuple[str, float, float, bool]  # id, world yaw, pitch (deg), moving


def record(
    wall: float, camera_yaw: float, objects: list[Obj], *, pitch: float = -6.0, theta: float = 0.0
) -> dict[str, Any]:
    """A ground-truth record: the camera's world direction and the objects."""
    entries = []
    for oid, yaw, opitch, moving in objects:
        dyaw = (yaw - camera_yaw + 180.0) % 360.0 - 180.0
        dpitch = opitch - pitch
        entries.append(
            {
                "id": oid,
                "yaw_deg": yaw,
                "pitch_deg": opitch,
                "radius_deg": 4.0,
                "camera_yaw_deg": dyaw,
                "camera_pitch_deg": dpitch,
                "visible": abs(dyaw) < HALF_H and abs(dpitch) < HALF_V,
                "moving": moving,
            }
        )
    return {
        "wall": wall,
        "t": wall - T0,
        "base": {"x": 0.0, "y": 0.0, "theta_deg": theta},
        "camera": {"world_yaw_deg": camera_yaw, "pitch_deg": pitch},
        "objects": entries,
    }


def slide(
    start: float,
    *,
    from_yaw: float = -15.0,
    speed: float = 12.0,
    turn_at: float | None = None,
    camera_from: float = 10.0,
    until: float = 4.0,
    offset: float = 0.0,
) -> list[dict[str, Any]]:
    """Records every 0.1 s from ``T0 + offset`` for ``until`` s: a disc still at
    ``from_yaw`` that sets off ``start`` s in at ``speed`` deg/s (for 2.5 s); the camera
    at ``camera_from``, jumping onto the disc ``turn_at`` s in and staying on it."""
    records = []
    n = round(until * 10)
    for k in range(n + 1):
        wall = T0 + offset + k / 10.0
        moving_for = wall - (T0 + offset + start)
        moving = 0.0 < moving_for < 2.5
        yaw = from_yaw + speed * min(max(moving_for, 0.0), 2.5)
        camera = camera_from
        if turn_at is not None and wall >= T0 + offset + turn_at - 1e-9:
            camera = yaw
        records.append(record(wall, camera, [("o1", yaw, -6.0, moving)]))
    return records


def trace_of(truth: list[dict[str, Any]], **kw: Any) -> Trace:
    kw.setdefault("requests", [(T0 - WARMUP_S - 1.0, "scanning", (0.0, 0.0, 0.0))])
    return Trace("t", "moving_object", "scanning", 0, T0 - 5.0, T0 + 60.0, truth=truth, **kw)


# --- motion_fixation_s -------------------------------------------------------------------


def test_a_camera_on_the_disc_0_6_s_after_it_sets_off_takes_0_6_s() -> None:
    # the disc sets off at +2.03 s: the first moving record (+2.1 s) has it 0.84 deg on
    truth = slide(2.03, turn_at=2.63)
    (start,) = motion_starts(truth)
    assert start.wall == pytest.approx(T0 + 2.03, abs=1e-6)
    assert start.visible and start.off_axis_deg > 20.0
    result = motion_stimulus(trace_of(truth))
    assert result.starts == 1 and result.missed == 0
    assert result.latencies == pytest.approx((0.67,), abs=1e-6)  # the record at +2.7 s
    assert result.motion_fixation_s == pytest.approx(0.67, abs=1e-6)


def test_the_median_over_starts_and_a_miss_counted_apart() -> None:
    truth = (
        slide(1.0, turn_at=1.5, until=5.0)
        + slide(1.0, turn_at=1.9, until=5.0, offset=10.0)
        + slide(1.0, turn_at=2.2, until=5.0, offset=20.0)
        + slide(1.0, camera_from=-45.0, until=5.0, offset=30.0)  # it slides away, unseen
    )
    result = motion_stimulus(trace_of(truth))
    assert result.starts == 4 and result.missed == 1
    assert result.latencies == pytest.approx((0.5, 0.9, 1.2), abs=1e-6)
    assert result.motion_fixation_s == pytest.approx(0.9, abs=1e-6)


def test_a_start_out_of_view_or_already_looked_at_is_left_out() -> None:
    out_of_view = slide(1.0, from_yaw=-60.0, camera_from=20.0, turn_at=1.5)
    looked_at = slide(1.0, from_yaw=-15.0, camera_from=-13.0, offset=10.0)
    result = motion_stimulus(trace_of(out_of_view + looked_at))
    assert (result.out_of_view, result.already_on, result.starts) == (1, 1, 0)
    assert result.motion_fixation_s is None and result.latencies == ()


def test_only_starts_while_scanning_count() -> None:
    truth = slide(1.0, turn_at=1.5) + slide(1.0, turn_at=1.5, offset=10.0)
    social_first = [
        (T0 - 5.0, "social", (0.0, 0.0, 0.0)),
        (T0 + 8.0, "scanning", (0.0, 0.0, 0.0)),
    ]
    result = motion_stimulus(trace_of(truth, requests=social_first))
    assert result.starts == 1  # the second start, 3 s into scanning
    warming_up = [(T0 + 0.5, "scanning", (0.0, 0.0, 0.0))]  # 0.5 s before the first start
    assert motion_stimulus(trace_of(truth, requests=warming_up)).starts == 1
    windowed = motion_stimulus(trace_of(truth, window=(T0 + 9.0, T0 + 20.0)))
    assert windowed.starts == 1
    assert motion_stimulus(trace_of(truth, requests=[])).starts == 2  # no requests: all


def test_a_start_not_reached_within_the_horizon_is_a_miss() -> None:
    truth = slide(1.0, camera_from=-45.0, turn_at=1.0 + HORIZON_S + 0.3, until=6.0)
    result = motion_stimulus(trace_of(truth))
    assert result.missed == 1 and result.motion_fixation_s is None


def test_a_start_the_records_end_too_soon_after_is_not_judged() -> None:
    # the run stops 0.4 s after the disc sets off, the camera not on it yet: no miss
    early = slide(1.0, turn_at=1.5, until=5.0)
    cut = slide(1.0, camera_from=-45.0, until=1.4, offset=10.0)
    result = motion_stimulus(trace_of(early + cut))
    assert (result.starts, result.missed, result.unfinished) == (1, 0, 1)
    # reached before the records end, it counts however soon they end
    reached = slide(1.0, turn_at=1.3, until=1.4, offset=10.0)
    result = motion_stimulus(trace_of(early + reached))
    assert (result.starts, result.unfinished) == (2, 0)
    assert result.latencies == pytest.approx((0.5, 0.3), abs=1e-6)


def test_the_simulators_own_ground_truth_gives_the_scripted_start() -> None:
    scenario = load_scenario(REPO / "scenarios" / "moving_object.yaml")
    camera = AttentionConfig().camera_spec("RealSenseCamera")
    world = World(scenario, camera)
    head, pose = HeadAngles(math.radians(-45.0), math.radians(-8.0)), Pose2D(0.0, 0.0, 0.0)
    truth = []
    for k in range(120):  # 12 s at 10 Hz, the ground truth's rate, from t = 0.03 s
        t = 0.03 + k / 10.0
        objects = world.observe_objects(t, head, pose)
        rec = ground_truth(t, scenario.scenario_time(t), head, pose, [], objects=objects)
        rec["wall"] = T0 + t
        truth.append(rec)
    starts = motion_starts(truth)
    assert [s.object_id for s in starts] == ["o1"]
    assert starts[0].wall == pytest.approx(T0 + 5.0, abs=0.01)  # scripted: 5 s
    assert starts[0].visible  # -15 deg, the camera at -45: 30 deg off, in the image
    result = motion_stimulus(trace_of(truth, requests=[]))
    assert result.starts == 1 and result.missed == 1  # it slides away from a still camera


# --- self_motion_fixations ------------------------------------------------------------


def snapshot(yaw_deg: float, pitch_deg: float, reason: str) -> dict[str, Any]:
    goal = {"yaw": math.radians(yaw_deg), "pitch": math.radians(pitch_deg), "reason": reason}
    return {"goal": goal, "tree": []}


def test_a_goal_chosen_on_motion_where_nothing_moved_is_a_self_motion_fixation() -> None:
    truth = slide(1.0, turn_at=1.5, until=6.0)
    tree = [
        (T0 + 0.5, snapshot(10.0, -6.0, "salience 0.80 at pixel (300, 200); 3 places")),
        (T0 + 0.6, snapshot(10.0, -6.0, "salience 0.80 at pixel (300, 200); 3 places")),
        # 0.3 s after the disc set off, near where it is: on motion, on the object
        (T0 + 1.3, snapshot(-10.0, -6.0, "motion at pixel (500, 240), salience 1.5")),
        (T0 + 1.4, snapshot(-10.0, -6.0, "motion at pixel (500, 240), salience 1.5")),
        # led: aimed 9 deg ahead of the disc, which passes there within the second
        (T0 + 2.0, snapshot(1.0, -6.0, "motion at pixel (400, 240), salience 1.6, leading")),
        # the disc is at -15..15 deg: nothing moved near +30 deg up
        (T0 + 2.5, snapshot(30.0, -15.0, "motion at pixel (100, 100), salience 1.3")),
        # after it stopped (at +3.5 s) nothing moves: a motion goal then is the robot's
        (T0 + 5.0, snapshot(15.0, -6.0, "motion at pixel (320, 240), salience 1.2")),
        (T0 + 5.5, snapshot(0.0, -6.0, "salience 0.9 at pixel (320, 240)")),
    ]
    result = motion_stimulus(trace_of(truth, tree=tree))
    assert result.motion_fixations == 4
    assert result.self_motion_fixations == 2


def test_the_goal_is_put_in_the_world_with_the_base_heading() -> None:
    truth = slide(1.0, until=3.0)
    for rec in truth:
        rec["base"]["theta_deg"] = 40.0  # the base faces 40 deg left
    # base-frame -50 deg is world -10 deg: where the disc slides at +1.3 s
    on_it = [(T0 + 1.3, snapshot(-50.0, -6.0, "motion at pixel (500, 240)"))]
    assert motion_stimulus(trace_of(truth, tree=on_it)).self_motion_fixations == 0
    off_it = [(T0 + 1.3, snapshot(-10.0, -6.0, "motion at pixel (500, 240)"))]
    assert motion_stimulus(trace_of(truth, tree=off_it)).self_motion_fixations == 1


def test_without_tree_snapshots_the_fixations_on_motion_are_unknown() -> None:
    result = motion_stimulus(trace_of(slide(1.0, turn_at=1.5)))
    assert isinstance(result, MotionStimulus)
    assert result.motion_fixations is None and result.self_motion_fixations is None


def test_a_narrower_view_leaves_out_a_start_near_the_edge_of_the_image() -> None:
    truth = slide(1.0, from_yaw=-15.0, camera_from=15.0, turn_at=1.5)  # 30 deg off: in view
    assert motion_stimulus(trace_of(truth)).starts == 1
    narrow = motion_stimulus(trace_of(truth), view_deg=(28.0, 16.0))
    assert (narrow.starts, narrow.out_of_view) == (0, 1)
