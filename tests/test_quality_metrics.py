"""The quality benchmark's metrics on synthetic traces: no ROS, no simulator.

Each test builds a small trace whose answer is known by construction (a head that
turns to a speaker 0.5 s after they start, a camera that rests on one face for 3 s)
and checks the metric of ``attention_bt.metrics`` that measures it.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from attention_bt.metrics.motion import counter_delta, head_motion
from attention_bt.metrics.scanning import distinct_directions, fixations, revisits
from attention_bt.metrics.search import SeekResult, location_aims, seek_result
from attention_bt.metrics.social import dwells, orient_events, social_shares, speech_onsets
from attention_bt.metrics.summary import format_table, summarise
from attention_bt.metrics.trace import WARMUP_S, Trace, off_axis_deg, truth_offset
from attention_bt.model.geometry import Pose2D
from attention_bt.model.kinematics import aim_at_point

T0 = 1000.0  # wall time of the mode request in every synthetic trace
METRICS_MD = Path(__file__).resolve().parents[1] / "docs" / "metrics.md"


def person(
    pid: str,
    x: float,
    y: float,
    *,
    yaw: float = 0.0,
    pitch: float = 0.0,
    face_height: float = 1.6,
    mutual: bool = False,
    distance: float = 1.5,
    speaking: bool = False,
) -> dict[str, Any]:
    return {
        "id": pid,
        "x": x,
        "y": y,
        "face_height": face_height,
        "distance_m": distance,
        "camera_yaw_deg": yaw,
        "camera_pitch_deg": pitch,
        "base_bearing_deg": 0.0,
        "visible": abs(yaw) < 34.0,
        "looking": True,
        "speaking": speaking,
        "mutual_gaze": mutual,
    }


def record(
    t: float,
    people: list[dict[str, Any]],
    *,
    head: tuple[float, float] = (0.0, 0.0),
    theta: float = 0.0,
    counters: dict[str, int] | None = None,
    base_commands: int = 0,
) -> dict[str, Any]:
    c = {"goals": 0, "limit_violations": 0, "velocity_violations": 0, "preempted": 0}
    c.update(counters or {})
    return {
        "t": t - T0,
        "wall": t,
        "base": {"x": 0.0, "y": 0.0, "theta_deg": theta},
        "head": {"yaw_deg": head[0], "pitch_deg": head[1]},
        "camera": {"world_yaw_deg": theta + head[0], "pitch_deg": head[1]},
        "people": people,
        "speaking": [p["id"] for p in people if p["speaking"]],
        "head_goals": c,
        "base_commands": {"commands": base_commands},
    }


def trace(**kw: Any) -> Trace:
    defaults: dict[str, Any] = dict(
        name="t/seed1", scenario="x.yaml", mode="social", seed=1, start=T0, end=T0 + 10.0
    )
    defaults.update(kw)
    return Trace(**defaults)


# -- geometry -----------------------------------------------------------------------


def test_off_axis_angle_combines_azimuth_and_elevation() -> None:
    assert off_axis_deg(0.0, 0.0) == pytest.approx(0.0)
    assert off_axis_deg(10.0, 0.0) == pytest.approx(10.0)
    assert off_axis_deg(0.0, -7.0) == pytest.approx(7.0)
    assert off_axis_deg(3.0, 4.0) == pytest.approx(5.0, abs=0.01)


def test_truth_offset_takes_the_least_delayed_samples() -> None:
    sim = [0.1 * k for k in range(100)]
    recv = [s + 500.0 + (0.002 if k % 10 else 0.050) for k, s in enumerate(sim)]
    assert truth_offset(recv, sim) == pytest.approx(500.002, abs=1e-6)


# -- orienting to a voice -------------------------------------------------------------


def turning_trace(turn_after: float | None) -> Trace:
    """A speaker at +30 deg, 1.5 m, from 2 s to 5 s; the head aims straight ahead at
    face height, then (``turn_after`` s after the onset) straight at the speaker."""
    pose = Pose2D(0.0, 0.0, 0.0)
    sx, sy = 1.5 * math.cos(math.radians(30)), 1.5 * math.sin(math.radians(30))
    ahead = aim_at_point(1.5, 0.0, 1.6, pose)
    at = aim_at_point(sx, sy, 1.6, pose)
    onset = T0 + 2.0
    joints = []
    for k in range(int(8.0 * 50)):
        t = T0 + k / 50.0
        turned = turn_after is not None and t >= onset + turn_after
        aim = at if turned else ahead
        joints.append((t, aim.yaw, aim.pitch))
    truth = []
    for k in range(80):
        t = T0 + k / 10.0
        speaking = onset <= t < onset + 3.0
        truth.append(record(t, [person("1", sx, sy, yaw=30.0, speaking=speaking)]))
    return trace(joints=joints, truth=truth, end=T0 + 8.0, speech={"1": [(onset, onset + 3.0)]})


def test_orient_latency_is_onset_to_the_axis_within_10_deg() -> None:
    [event] = orient_events(turning_trace(0.5))
    assert event.person == "1"
    assert event.latency == pytest.approx(0.5, abs=0.021)  # one joint sample
    assert event.reaction == pytest.approx(event.latency, abs=0.021)  # a jump: no travel
    assert event.start_off_deg == pytest.approx(30.0, abs=2.0)  # seen from the camera
    assert event.in_view is True


def test_orient_never_is_none_and_counts_as_infinite_in_the_median() -> None:
    tr = turning_trace(None)
    [event] = orient_events(tr)
    assert event.latency is None
    tr.roles = ("orient",)
    summary = summarise([tr])
    assert summary.json["orient_voice_s"] is None
    row = next(r for r in summary.rows if r.key == "orient_voice_s")
    assert row.ok is False and "1 never oriented" in row.detail


def test_speech_onsets_from_ground_truth_flags_without_a_script() -> None:
    truth = []
    for k in range(50):
        t = T0 + k / 10.0
        truth.append(
            record(
                t,
                [
                    person("1", 1.0, 0.0, speaking=1.0 <= k / 10 < 2.0),
                    person("2", 1.0, 0.5, speaking=k / 10 >= 3.0),
                ],
            )
        )
    onsets = speech_onsets(trace(truth=truth, end=T0 + 5.0))
    assert [(o.person, round(o.time - T0, 2), round(o.end - T0, 2)) for o in onsets] == [
        ("1", 1.0, 2.0),
        ("2", 3.0, 5.0),
    ]


# -- time on faces, shares, dwells ----------------------------------------------------


def aimed_trace() -> Trace:
    """10 Hz for 10 s: 2 s on A, 0.1 s between (off both), 3 s on B, 0.1 s sweeping
    across A, 0.5 s off everyone, 4.3 s on A to the end."""
    plan = [("A", 20), (None, 1), ("B", 30), ("A", 1), (None, 5), ("A", 43)]
    truth = []
    t = T0
    for who, n in plan:
        for _ in range(n):
            a = 0.0 if who == "A" else 30.0
            b = 0.0 if who == "B" else 30.0
            truth.append(record(t, [person("A", 1, 0, yaw=a), person("B", 1, 1, yaw=b)]))
            t += 0.1
    return trace(truth=truth, start=T0 - WARM, end=t)


WARM = WARMUP_S


def test_social_shares_count_samples_on_some_face_and_per_person() -> None:
    shares = social_shares(aimed_trace())
    assert shares.social_s == pytest.approx(10.0, abs=0.051)
    assert shares.on_face == pytest.approx(9.4 / 10.0, abs=0.006)
    assert shares.share("A") == pytest.approx(6.4 / 10.0, abs=0.006)
    assert shares.share("B") == pytest.approx(3.0 / 10.0, abs=0.006)
    # the synthetic camera never moves: all 0.6 s off a face are "at rest"
    assert shares.off_still_s == pytest.approx(0.6, abs=0.051)
    assert shares.off_moving_s == 0.0


def test_social_time_needs_someone_to_attend_unless_asked_for_anyone_present() -> None:
    # 1 s with a person behind the robot, silent (nobody to see or hear), then 1 s
    # with them speaking: only the second counts as social time
    truth = []
    for k in range(20):
        p = person("A", -1.5, 0.0, yaw=180.0, speaking=k >= 10)
        p["visible"] = False
        truth.append(record(T0 + 0.1 * k, [p]))
    tr = trace(truth=truth, start=T0 - WARM, end=T0 + 1.95)
    assert social_shares(tr).social_s == pytest.approx(1.0, abs=0.051)
    assert social_shares(tr, stimulus_only=False).social_s == pytest.approx(2.0, abs=0.051)
    assert social_shares(tr).on_face_s == 0.0


def test_dwells_leave_out_sweeps_and_runs_cut_by_the_recording() -> None:
    found = dwells(aimed_trace())
    # the first run (cut by the start) and the last (cut by the end) are unknown
    # lengths; the single-sample sweep across A is not a dwell
    assert [(d.person, round(d.seconds, 2)) for d in found] == [("B", 3.0)]


# -- seeking and location -------------------------------------------------------------


def test_seek_result_needs_a_confirmed_mutual_gaze_within_engagement_distance() -> None:
    truth = [
        record(T0 + k / 10, [person("1", 1, 0, mutual=k >= 50, distance=1.5)]) for k in range(80)
    ]
    status = [(T0 + k / 20, "seeking", 1) for k in range(100)] + [(T0 + 5.05, "seeking", 2)]
    tr = trace(
        mode="seeking",
        truth=truth,
        status=sorted(status),
        requests=[(T0, "seeking", (0.0, 0.0, 0.0))],
    )
    got = seek_result(tr)
    assert got.outcome == 2 and got.confirmed
    assert got.seconds == pytest.approx(5.05)
    far = [record(T0 + k / 10, [person("1", 3, 0, mutual=True, distance=2.8)]) for k in range(80)]
    assert seek_result(trace(mode="seeking", truth=far, status=sorted(status))).confirmed is False
    none = trace(mode="seeking", status=[(T0 + 40.0, "seeking", 3)])
    assert seek_result(none) == SeekResult(3, 40.0, False)
    assert seek_result(trace(mode="seeking")) == SeekResult(None, None, False)


def test_location_aim_error_is_zero_on_the_solution_and_the_offset_otherwise() -> None:
    point = (1.5, 1.0, 0.8)
    aim = aim_at_point(*point, Pose2D(0.0, 0.0, 0.0))
    truth = []
    for k in range(60):
        yaw = math.degrees(aim.yaw) + (2.0 if k >= 30 else 0.0)
        truth.append(record(T0 + k / 10, [], head=(yaw, math.degrees(aim.pitch))))
    reqs = [(T0, "location", point), (T0 + 3.0, "location", point)]
    first, second = location_aims(trace(mode="location", truth=truth, requests=reqs, end=T0 + 5.95))
    assert first.error_deg == pytest.approx(0.0, abs=1e-3)
    assert first.settle_s == pytest.approx(0.0)
    # 2 deg of head yaw turns the optical axis by about 2 deg (and moves the camera,
    # which sits in front of the pivot)
    assert 1.8 < second.error_deg < 2.3
    assert second.settle_s is None


# -- scanning -------------------------------------------------------------------------


def steps(
    directions: list[tuple[float, float]], hold_s: float = 1.0, move_s: float = 0.2
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """50 Hz camera directions: hold each for ``hold_s``, move linearly in ``move_s``."""
    t, yaw, pitch = [], [], []
    now = 0.0
    prev = directions[0]
    for d in directions:
        for k in range(int(move_s * 50)):
            f = (k + 1) / (move_s * 50)
            t.append(now)
            yaw.append(prev[0] + f * (d[0] - prev[0]))
            pitch.append(prev[1] + f * (d[1] - prev[1]))
            now += 0.02
        for _ in range(int(hold_s * 50)):
            t.append(now)
            yaw.append(d[0])
            pitch.append(d[1])
            now += 0.02
        prev = d
    return np.array(t), np.array(yaw), np.array(pitch)


def test_fixations_distinct_directions_and_revisits() -> None:
    dirs = [(0.0, 0.0), (20.0, 0.0), (40.0, -10.0), (3.0, 1.0), (-30.0, 0.0), (25.0, 0.0)]
    t, yaw, pitch = steps(dirs)
    fix = fixations(t, yaw, pitch)
    assert [(round(f.yaw_deg), round(f.pitch_deg)) for f in fix] == [
        (0, 0),
        (20, 0),
        (40, -10),
        (3, 1),
        (-30, 0),
        (25, 0),
    ]
    assert all(f.seconds == pytest.approx(1.0, abs=0.05) for f in fix[1:])  # the first: 1.2
    # (3, 1) is within 10 deg of (0, 0), (25, 0) within 10 deg of (20, 0): 4 distinct
    assert distinct_directions(fix) == 4
    # (3, 1) returns within 5 deg of (0, 0) 3.6 s later: a revisit in a 10 s window,
    # not in a 3 s one; (25, 0) is 5 deg from (20, 0): on the radius, a revisit too
    assert [(round(a.yaw_deg), round(b.yaw_deg)) for a, b in revisits(fix, window_s=10.0)] == [
        (0, 3),
        (20, 25),
    ]
    assert revisits(fix, window_s=3.0) == []


def test_consecutive_fixations_on_the_same_place_are_not_a_revisit() -> None:
    t, yaw, pitch = steps([(0.0, 0.0), (1.0, 0.0), (20.0, 0.0)], move_s=0.2)
    fix = fixations(t, yaw, pitch)
    assert revisits(fix, window_s=10.0) == []


# -- head motion and counters ---------------------------------------------------------


def test_head_motion_of_a_minimum_jerk_move() -> None:
    amplitude, duration = 30.0, 0.28  # 200 deg/s peak: 1.875 * 30 / 0.28
    joints = []
    for k in range(100):
        t = k / 50.0
        tau = min(max((t - 0.2) / duration, 0.0), 1.0)
        q = amplitude * (10 * tau**3 - 15 * tau**4 + 6 * tau**5)
        joints.append((T0 + t, math.radians(q), -0.2))
    motion = head_motion(joints)
    assert motion.peak_velocity_deg_s == pytest.approx(1.875 * amplitude / duration, rel=0.03)
    # sampled at 50 Hz the 60 A / T^3 peak jerk at the ends is under-read, not over-read
    assert (
        0.5 * 60 * amplitude / duration**3 < motion.peak_jerk_deg_s3 <= 60 * amplitude / duration**3
    )


def test_head_motion_prefers_published_velocities_over_jittery_stamps() -> None:
    # a 150 deg/s sweep whose stamps are 3 ms late now and then: the positions over
    # the stamps read 13 % fast, the velocities the simulator publishes do not
    joints = []
    for k in range(100):
        t = k / 50.0
        late = 0.003 if k % 7 == 3 else 0.0
        q = math.radians(150.0) * t
        joints.append((T0 + t + late, q, 0.0, math.radians(150.0), 0.0))
    positions_only = head_motion([j[:3] for j in joints])
    assert positions_only.peak_velocity_deg_s > 165.0
    assert head_motion(joints).peak_velocity_deg_s == pytest.approx(150.0, rel=1e-6)


def test_head_motion_sees_a_velocity_jump_as_a_jerk_spike() -> None:
    joints = []
    q = 0.0
    for k in range(100):
        v = 150.0 if 20 <= k < 40 or 41 <= k < 60 else 0.0  # one sample of rest mid-move
        q += v / 50.0
        joints.append((T0 + k / 50.0, math.radians(q), 0.0))
    motion = head_motion(joints)
    assert motion.peak_velocity_deg_s == pytest.approx(150.0, rel=0.01)
    # about 2 x 150 deg/s / (0.02 s)^2: nine times a smooth 30 deg move's (82 000)
    assert motion.peak_jerk_deg_s3 > 5.0e5


def test_counter_delta_and_limit_violations_in_the_summary() -> None:
    truth = [
        record(
            T0 + k / 10,
            [],
            counters={"goals": k, "velocity_violations": k // 30},
            base_commands=k // 20,
        )
        for k in range(61)
    ]
    tr = trace(truth=truth, end=T0 + 6.0)
    assert counter_delta(tr, "head_goals", "goals") == 60
    assert counter_delta(tr, "base_commands", "commands") == 3
    summary = summarise([tr])
    assert summary.json["limit_violations"] == 2
    row = next(r for r in summary.rows if r.key == "limit_violations")
    assert row.ok is False and "velocity-limit 2" in row.detail


# -- the summary ----------------------------------------------------------------------


def documented_figures() -> set[str]:
    """The JSON keys ``docs/metrics.md`` defines: the one after each metric's bold name,
    as in "**Dwell time** (`median_dwell_s`)"."""
    return set(re.findall(r"\*\*[^*]+\*\* \(`(\w+)`\)", METRICS_MD.read_text(encoding="utf-8")))


def test_summary_json_has_every_documented_figure_and_says_misses() -> None:
    tr = aimed_trace()
    tr.roles = ("social", "persons")
    summary = summarise([tr])
    assert set(summary.json) == documented_figures()
    assert summary.json["social_on_face_share"] == pytest.approx(0.94, abs=0.006)
    assert summary.json["min_person_share"] == pytest.approx(0.30, abs=0.006)
    assert summary.json["median_dwell_s"] == pytest.approx(3.0)
    table = format_table(summary.rows)
    assert "| social time aimed within 5 deg of a face" in table
    assert "MISS" in table  # nothing measured for seeking, location, scanning
    json.dumps(summary.json)  # plain JSON


def test_trace_round_trips_through_json() -> None:
    tr = turning_trace(0.5)
    tr.roles = ("orient",)
    tr.window = (T0, T0 + 5.0)
    back = Trace.from_dict(json.loads(json.dumps(tr.to_dict())))
    assert back == tr
