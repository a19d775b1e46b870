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

from attention_bt.metrics.motion import (
    counter_delta,
    head_motion,
    largest_move,
    peak_jerk_ratio,
    smooth_move_peak_jerk,
    velocity_steps,
)
from attention_bt.metrics.pursuit import pursuit_samples, pursuit_stalls, turn_times
from attention_bt.metrics.scanning import distinct_directions, fixations, revisits
from attention_bt.metrics.search import SeekResult, location_aims, seek_result
from attention_bt.metrics.social import (
    choice_changes,
    dwells,
    gaze_shifts,
    orient_events,
    realignment_start,
    settled_aims,
    sign_changes,
    social_shares,
    speech_onsets,
)
from attention_bt.metrics.summary import format_table, summarise
from attention_bt.metrics.trace import WARMUP_S, Trace, off_axis_deg, truth_offset
from attention_bt.model.geometry import HeadAngles, Pose2D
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


def test_a_return_counts_from_when_the_place_was_chosen_not_from_the_window_start() -> None:
    # a fixation every 1.12 s (0.92 s held, 0.2 s moves): 20 deg is chosen at 1.1 s, as
    # the head leaves 0 deg, and chosen again 10.1 s later, after nine other places: no
    # return inside 10 s. Seen from a window that opens at 1.6 s, inside the fixation
    # on 20 deg, the same return looked 9.6 s after a choice at the window's start
    dirs = [(0.0, 0.0), (20.0, 0.0), (-20.0, 0.0), (40.0, 0.0), (-40.0, 0.0), (60.0, 0.0)]
    dirs += [(-60.0, 0.0), (80.0, 0.0), (-80.0, 0.0), (100.0, 0.0), (20.0, 0.0)]
    t, yaw, pitch = steps(dirs, hold_s=0.92, move_s=0.2)
    run = fixations(t, yaw, pitch)
    window = t >= 1.6
    late = fixations(t[window], yaw[window], pitch[window])
    assert len(revisits(late, window_s=10.0)) == 1  # the window's start taken as its choice
    assert revisits(run, window_s=10.0, since=1.6) == []
    assert len(revisits(run, window_s=10.5, since=1.6)) == 1  # inside 10.5 s, it is one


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


def test_head_motion_places_a_velocity_in_the_middle_of_its_step() -> None:
    # a constant acceleration of 1000 deg/s^2 (no jerk at all), published as the
    # simulator does: each sample's velocity is the mean over the step that ends at
    # its stamp, a (t_prev + t) / 2; one step comes 14 ms late and the next 14 ms early
    stamps = [0.02 * k for k in range(40)]
    stamps[20] += 0.014
    joints = []
    for k in range(1, 40):
        t0, t1 = stamps[k - 1], stamps[k]
        v = 1000.0 * (t0 + t1) / 2.0
        q = 500.0 * t1 * t1
        joints.append((T0 + t1, math.radians(q), 0.0, math.radians(v), 0.0))
    motion = head_motion(joints)
    assert motion.peak_jerk_deg_s3 < 1.0  # a straight line, resampled exactly
    # placed at their stamps, the late one reads 7 ms early: 7 deg/s off a straight
    # line, a second difference of about 7 / 0.02^2 = 17 500 deg/s^3
    at_stamps = np.array([j[3] for j in joints])
    grid = np.arange(joints[0][0], joints[-1][0], 0.02)
    v = np.degrees(np.interp(grid, [j[0] for j in joints], at_stamps))
    assert np.max(np.abs(np.diff(v, n=2))) / 0.02**2 > 10_000.0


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


# -- smoothness: jerk against a single smooth move, velocity steps --------------------

PEAK = math.radians(200.0)  # the node's default peak head velocity


def quintic_velocity(amplitude: float, duration: float, t: float) -> float:
    """Velocity of the minimum-jerk move x = A (10 s^3 - 15 s^4 + 6 s^5), s = t / T:
    A / T * 30 s^2 (1 - s)^2, zero outside the move."""
    s = min(max(t / duration, 0.0), 1.0)
    return amplitude / duration * 30.0 * s * s * (1.0 - s) ** 2


def quintic_position(amplitude: float, duration: float, t: float) -> float:
    s = min(max(t / duration, 0.0), 1.0)
    return amplitude * (10 * s**3 - 15 * s**4 + 6 * s**5)


def thirty_degree_move(rest_s: float = 0.5) -> tuple[list[tuple[float, ...]], float]:
    """A 30 deg yaw move as the controller's law makes it, written out by hand: the
    jerk ceiling (240 rad/s^3) sets its duration, cbrt(60 A / 240) = 0.508 s for A =
    30 deg (the velocity floor, 1.875 A / 200 deg/s = 0.281 s, and the acceleration
    floor, 0.240 s, are shorter), rounded up to whole 20 ms samples: 0.52 s. Samples
    at 50 Hz (stamp, yaw, pitch, yaw velocity, pitch velocity), ``rest_s`` at rest
    before and after. Returns the samples and the hand-computed peak jerk (deg/s^3)
    their velocities' second difference shows."""
    amplitude = 30.0
    duration = math.ceil(50.0 * (60.0 * math.radians(amplitude) / 240.0) ** (1 / 3)) / 50.0
    assert duration == pytest.approx(0.52)
    n_rest = round(rest_s * 50)
    n_move = round(duration * 50)
    rows: list[tuple[float, ...]] = []
    velocities: list[float] = []
    for k in range(2 * n_rest + n_move + 1):
        t = (k - n_rest) / 50.0  # the move runs from t = 0 to t = duration
        q = quintic_position(amplitude, duration, t)
        v = quintic_velocity(amplitude, duration, t)
        rows.append((T0 + k / 50.0, math.radians(q), -0.2, math.radians(v), 0.0))
        velocities.append(v)
    jerk = max(
        abs(velocities[k + 1] - 2 * velocities[k] + velocities[k - 1]) * 50.0**2
        for k in range(1, len(velocities) - 1)
    )
    return rows, jerk


def test_a_single_smooth_move_is_measured_like_a_run() -> None:
    rows, hand_jerk = thirty_degree_move()
    # near 60 A / T^3 = 12 800 deg/s^3, read lower at 50 Hz (about 10 000)
    assert 0.7 * 60 * 30.0 / 0.52**3 < hand_jerk < 60 * 30.0 / 0.52**3
    start, end = HeadAngles(0.0, -0.2), HeadAngles(math.radians(30.0), -0.2)
    assert smooth_move_peak_jerk(start, end, PEAK) == pytest.approx(hand_jerk, rel=1e-6)
    assert head_motion(rows).peak_jerk_deg_s3 == pytest.approx(hand_jerk, rel=1e-6)


def test_peak_jerk_ratio_is_one_for_the_smooth_move_and_counts_a_velocity_jump() -> None:
    rows, hand_jerk = thirty_degree_move()
    move = largest_move(rows)
    # a rest position is the fixation's mean, which takes in the first slow samples
    # of the move (under 3 deg/s): 0.0006 deg
    assert move is not None and move.amplitude_deg == pytest.approx(30.0, abs=0.001)
    ratio = peak_jerk_ratio(rows, PEAK)
    assert ratio is not None and ratio.ratio_at_largest == pytest.approx(1.0, rel=1e-4)
    assert ratio.ratio <= 1.0 + 1e-6  # a smooth move is no jerkier than the jerkiest one
    # then 10 deg back at once: -100 deg/s for 0.1 s, from and to rest. Its second
    # difference is 100 deg/s / (0.02 s)^2 = 250 000 deg/s^3, against the 30 deg
    # move's (the run's largest) smooth jerk
    q, t = 30.0, rows[-1][0]
    for k in range(1, 51):
        v = -100.0 if 1 <= k <= 5 else 0.0
        q += v / 50.0
        rows.append((t + k / 50.0, math.radians(q), -0.2, math.radians(v), 0.0))
    ratio = peak_jerk_ratio(rows, PEAK)
    assert ratio is not None
    assert ratio.amplitude_deg == pytest.approx(30.0, abs=0.001)
    assert ratio.peak_jerk_deg_s3 == pytest.approx(250_000.0, rel=1e-6)
    assert ratio.ratio_at_largest == pytest.approx(250_000.0 / hand_jerk, rel=1e-4)
    assert ratio.ratio > 20.0  # no smooth move up to 30 deg jerks a tenth as much


def test_a_long_turn_does_not_make_an_ordinary_smooth_shift_read_as_a_jerk() -> None:
    """The 30 deg move, then from there a 120 deg turn back, both as the law makes
    them. At 200 deg/s the velocity floor sets the turn's duration, 1.875 * 120 / 200
    = 1.125 s, rounded up to 1.14 s (the jerk floor, cbrt(60 A / 240) = 0.81 s, is
    shorter), so it jerks far less than the 30 deg move. Over the largest move alone
    the run reads as jerky; over the jerkiest smooth move up to 120 deg (which is at
    least the 30 deg move itself, one of them) it cannot exceed 1."""
    rows, hand_jerk = thirty_degree_move()
    duration = math.ceil(50.0 * 1.875 * 120.0 / 200.0) / 50.0
    assert duration == pytest.approx(1.14)
    t, velocities = rows[-1][0], []
    for k in range(1, round(duration * 50) + 26):
        q = 30.0 - quintic_position(120.0, duration, k / 50.0)
        v = -quintic_velocity(120.0, duration, k / 50.0)
        rows.append((t + k / 50.0, math.radians(q), -0.2, math.radians(v), 0.0))
        velocities.append(v)
    turn_jerk = max(
        abs(velocities[k + 1] - 2 * velocities[k] + velocities[k - 1]) * 50.0**2
        for k in range(1, len(velocities) - 1)
    )
    assert turn_jerk < hand_jerk / 1.5
    ratio = peak_jerk_ratio(rows, PEAK)
    assert ratio is not None
    assert ratio.amplitude_deg == pytest.approx(120.0, abs=0.01)
    assert ratio.peak_jerk_deg_s3 == pytest.approx(hand_jerk, rel=1e-6)
    assert ratio.ratio_at_largest == pytest.approx(hand_jerk / turn_jerk, rel=1e-3)
    assert ratio.reference_deg_s3 >= hand_jerk * (1 - 1e-6)
    assert ratio.ratio <= 1.0 + 1e-6


def test_largest_move_counts_a_head_that_goes_out_and_back_without_resting() -> None:
    # at rest at 0, out to 60 deg and straight back at 100 deg/s (as a turn to a voice
    # followed at once by the realignment's counter-rotation), at rest at 0 again:
    # the two rest positions are the same, the move was 60 deg
    yaws = [0.0] * 25 + [2.0 * k for k in range(1, 31)] + [60.0 - 2.0 * k for k in range(1, 31)]
    yaws += [0.0] * 25
    joints = [(T0 + k / 50.0, math.radians(y), -0.2) for k, y in enumerate(yaws)]
    move = largest_move(joints)
    assert move is not None
    assert move.start.yaw_deg == pytest.approx(0.0, abs=1e-9)
    assert (move.yaw_deg, move.amplitude_deg) == pytest.approx((60.0, 60.0))


def test_velocity_steps_beyond_the_acceleration_ceiling() -> None:
    # 3000 deg/s^2 over 20 ms is 60 deg/s, 66 deg/s with the 10 % tolerance
    yaw_v = [0.0, 30.0, 60.0, 90.0, 0.0, 0.0, 65.0, 0.0, 0.0, 100.0, 100.0]
    pitch_v = [0.0, 0.0, 70.0, 70.0, 70.0, 70.0, 70.0, 70.0, 70.0, 70.0, 70.0]
    stamps = [0.02 * k for k in range(9)] + [0.16 + 0.04, 0.24]  # the 10th is 40 ms late
    joints = [
        (T0 + t, 0.0, 0.0, math.radians(vy), math.radians(vp))
        for t, vy, vp in zip(stamps, yaw_v, pitch_v, strict=True)
    ]
    found = velocity_steps(joints)
    # 90 -> 0 (yaw, 20 ms) and 0 -> 70 (pitch, 20 ms); not 0 -> 65 and 65 -> 0 (under
    # 66), nor 0 -> 100 over 40 ms (132 deg/s allowed)
    assert [(s.joint, round(s.before), round(s.after)) for s in found] == [
        ("pitch", 0, 70),
        ("yaw", 90, 0),
    ]
    assert velocity_steps([j[:3] for j in joints]) == []  # no velocities, no steps


# -- gaze shifts and settled aims ---------------------------------------------------


def shifting_trace() -> Trace:
    """Two faces 1.5 m away, A straight ahead and B 30 deg to the left; the head
    moves at 100 deg/s between 1 s rests (50 Hz joint samples, with velocities):
    rest on A; to B overshooting by 5 deg and back (one reversal); rest on B; to A
    directly (none); rest on A; to B past it by 5 deg, back 8 deg, on again by 3 deg
    (two reversals); rest 1.5 deg of yaw beside B; to -30 deg where nobody is
    (not a shift onto a face); rest there."""
    pose = Pose2D(0.0, 0.0, 0.0)
    ax, ay = 1.5, 0.0
    bx, by = 1.5 * math.cos(math.radians(30)), 1.5 * math.sin(math.radians(30))
    aim_a, aim_b = aim_at_point(ax, ay, 1.6, pose), aim_at_point(bx, by, 1.6, pose)
    ya, yb = math.degrees(aim_a.yaw), math.degrees(aim_b.yaw)

    def pitch(yaw_deg: float) -> float:
        """The pitch that aims at A at A's yaw and at B at B's (the camera sits off the
        pivot, so the two differ by 0.05 deg), linear in between."""
        return aim_a.pitch + (yaw_deg - ya) / (yb - ya) * (aim_b.pitch - aim_a.pitch)

    legs: list[float | tuple[str, float]] = [  # a rest (seconds) or a move (to yaw)
        1.0,
        ("to", yb + 5.0),
        ("to", yb),
        1.0,
        ("to", ya),
        1.0,
        ("to", yb + 5.0),
        ("to", yb - 3.0),
        ("to", yb),
        ("to", yb + 1.5),
        1.0,
        ("to", -30.0),
        1.0,
    ]
    joints: list[tuple[float, ...]] = []
    t, q = T0, ya
    for leg in legs:
        if isinstance(leg, float):
            for _ in range(round(leg * 50)):
                joints.append((t, math.radians(q), pitch(q), 0.0, 0.0))
                t += 0.02
            continue
        target = leg[1]
        step = math.copysign(2.0, target - q)  # 100 deg/s at 50 Hz
        while abs(target - q) > 1e-9:
            q = q + step if abs(target - q) > 2.0 else target
            joints.append(
                (t, math.radians(q), pitch(q), math.radians(100.0 * math.copysign(1, step)), 0.0)
            )
            t += 0.02
    truth = [
        record(T0 + k / 10.0, [person("A", ax, ay), person("B", bx, by, yaw=30.0)])
        for k in range(int((t - T0) * 10) + 2)
    ]
    return trace(joints=joints, truth=truth, start=T0 - WARM, end=t)


def test_gaze_shifts_count_yaw_reversals_onto_faces() -> None:
    shifts = gaze_shifts(shifting_trace())
    assert [(g.person, g.reversals) for g in shifts] == [("B", 1), ("A", 0), ("B", 2)]
    # past B by 5 deg; straight to A; past B + 1.5 (where it ends) by 3.5 deg
    assert [g.overshoot_deg for g in shifts] == pytest.approx([5.0, 0.0, 3.5], abs=1e-6)
    assert [math.copysign(1, g.amplitude_deg) for g in shifts] == [1, -1, 1]


def test_a_change_of_choice_is_a_goal_elsewhere_during_a_shift() -> None:
    d = math.radians
    goals = [
        (T0 - 1.0, d(0.0), 0.0),  # the fixation before: not in the shift
        (T0 - 0.1, d(30.0), 0.0),  # the shift's choice, just before the head moves
        (T0 + 0.1, d(32.0), 0.0),  # the same person, a little farther: a re-aim
        (T0 + 0.2, d(-20.0), 0.0),  # someone else
        (T0 + 0.3, d(32.0), d(1.0)),  # back to the first
        (T0 + 0.6, d(0.0), 0.0),  # after the shift
    ]
    assert choice_changes(goals, T0, T0 + 0.4) == 2
    assert choice_changes(goals[:3], T0, T0 + 0.4) == 0


def test_gaze_shifts_count_the_changes_of_choice_in_each_when_goals_are_recorded() -> None:
    tr = shifting_trace()
    assert [g.choice_changes for g in gaze_shifts(tr)] == [None, None, None]
    shifts = gaze_shifts(tr)
    d = math.radians
    # each shift's goal, sent as the head leaves; in the last, a goal back to A first
    tr.goals = [(g.start - 0.05, d(30.0), 0.0) for g in shifts]
    tr.goals.insert(2, (shifts[2].start - 0.06, d(0.0), 0.0))
    assert [g.choice_changes for g in gaze_shifts(tr)] == [0, 0, 1]


def realigning_trace() -> Trace:
    """Faces A straight ahead and B 40 deg to the left, 1.5 m away. The head rests on
    A, turns to B at 100 deg/s; 2 deg short of B (the node's arrival tolerance) the
    node realigns: the base turns left at 40 deg/s for 1 s and the head turns back as
    fast, while the camera still creeps on to B at 10 deg/s for 0.2 s, then rests on B.
    A goal for B as the head leaves A, and the realignment's goal (the head to 0) as
    the base starts."""
    pose = Pose2D(0.0, 0.0, 0.0)
    bx, by = 1.5 * math.cos(math.radians(40)), 1.5 * math.sin(math.radians(40))
    aim_b = aim_at_point(bx, by, 1.6, pose)
    yb, pb = math.degrees(aim_b.yaw), aim_b.pitch
    joints: list[tuple[float, ...]] = []
    thetas: list[tuple[float, float]] = []
    t, q, theta = T0, 0.0, 0.0

    def sample(velocity: float) -> None:
        nonlocal t
        joints.append((t, math.radians(q), pb, math.radians(velocity), 0.0))
        thetas.append((t, theta))
        t += 0.02

    for _ in range(50):  # rest on A
        sample(0.0)
    leave = t
    while q < yb - 2.0:  # to 2 deg short of B
        q = min(q + 2.0, yb - 2.0)
        sample(100.0)
    realign = t
    for k in range(50):  # the base turns 40 deg in 1 s; the camera creeps on for 0.2 s
        camera = 10.0 if k < 10 else 0.0
        theta += 0.8
        q += (camera - 40.0) * 0.02
        sample(camera - 40.0)
    for _ in range(50):  # rest on B
        sample(0.0)

    def at(time: float) -> float:
        return next((th for tt, th in reversed(thetas) if tt <= time), 0.0)

    truth = [
        record(
            T0 + k / 10.0,
            [person("A", 1.5, 0.0), person("B", bx, by, yaw=0.0)],
            theta=at(T0 + k / 10.0),
        )
        for k in range(int((t - T0) * 10) + 1)
    ]
    goals = [(leave - 0.05, math.radians(yb), pb), (realign, 0.0, pb)]
    return trace(joints=joints, truth=truth, goals=goals, start=T0 - WARM, end=t)


def test_a_shift_ends_where_the_node_realigns_head_and_base() -> None:
    """The head's turn back as the base turns, and the realignment's goal, are not a
    reversal or a change of choice in the shift onto B: the camera stays on B."""
    tr = realigning_trace()
    shifts = gaze_shifts(tr)
    shift = shifts[0]  # (the 10 Hz base pose, interpolated, breaks the rest on B in two)
    assert shift.person == "B"
    assert [(g.reversals, g.choice_changes) for g in shifts] == [(0, 0)] * len(shifts)
    start = realignment_start(tr, shift.start, shift.end)
    assert start == pytest.approx(tr.goals[1][0])
    # without the base turning, the same head motion is a reversal and its goal a
    # change of choice (the camera turns back to A)
    for r in tr.truth:
        r["base"]["theta_deg"] = 0.0
    assert realignment_start(tr, shift.start, shift.end) is None
    assert [(g.person, g.reversals, g.choice_changes) for g in gaze_shifts(tr)] == [("A", 1, 1)]


def test_settled_aim_is_the_angle_from_the_face_at_the_end_of_each_fixation() -> None:
    aims = settled_aims(shifting_trace())
    assert [a.person for a in aims] == ["A", "B", "A", "B"]  # not the rest at -30 deg
    assert [a.off_deg for a in aims[:3]] == pytest.approx([0.0, 0.0, 0.0], abs=1e-3)
    # 1.5 deg of head yaw with the head pitched 16 deg down is 1.5 cos(16 deg) = 1.44
    # deg of arc, a little more as the camera sits in front of the pivot
    assert 1.44 < aims[3].off_deg < 1.6


def test_sign_changes_ignore_a_velocity_that_hovers_around_zero() -> None:
    velocity = np.array([0.0, 5.0, 10.0, -1.0, 2.0, -5.0, -10.0, 2.9, -2.9, 4.0, 8.0])
    assert sign_changes(velocity) == 2  # + -> - -> +, the small values not counting
    assert sign_changes(velocity, dead_band=6.0) == 2
    assert sign_changes(velocity, dead_band=20.0) == 0


# -- pursuit ------------------------------------------------------------------------


def walker_trace() -> Trace:
    """A person on a 2 m circle round the robot: left from -40 to +40 deg at 20 deg/s
    (4 s), back to -40 at 40 deg/s (2 s), then left again at 5 deg/s (2 s). The camera
    is 3 deg behind them on the way out (they are 3 deg to its left) and 1 deg ahead
    on the way back (they are still 1 deg to its left), 10 Hz ground truth."""
    truth = []
    for k in range(81):
        t = k / 10.0
        if t <= 4.0:
            bearing, yaw = -40.0 + 20.0 * t, 3.0
        elif t <= 6.0:
            bearing, yaw = 40.0 - 40.0 * (t - 4.0), 1.0
        else:
            bearing, yaw = -40.0 + 5.0 * (t - 6.0), 1.0
        b = math.radians(bearing)
        truth.append(record(T0 + t, [person("1", 2 * math.cos(b), 2 * math.sin(b), yaw=yaw)]))
    return trace(truth=truth, start=T0 - WARM, end=T0 + 8.0)


def test_turn_times_are_where_the_bearing_reverses() -> None:
    t = np.arange(0.0, 8.05, 0.1)
    bearing = np.interp(t, [0.0, 4.0, 6.0, 8.0], [-40.0, 40.0, -40.0, -30.0])
    assert turn_times(t, bearing) == pytest.approx([4.0, 6.0])


def test_pursuit_lag_counts_steady_walking_away_from_the_turns() -> None:
    samples = pursuit_samples(walker_trace())
    times = [round(s.t - T0, 2) for s in samples]
    # out: 0.0-3.4 s (3.4 < 4 - 0.6); back: 4.6-5.4 s (0.6 s clear of both turns); the
    # slow walk (5 deg/s) never
    assert times == [round(0.1 * k, 2) for k in range(35)] + [
        4.6,
        4.7,
        4.8,
        4.9,
        5.0,
        5.1,
        5.2,
        5.3,
        5.4,
    ]
    out, back = samples[:35], samples[35:]
    assert all(s.speed_deg_s == pytest.approx(20.0, abs=1e-3) for s in out[1:])
    assert all(s.speed_deg_s == pytest.approx(-40.0, abs=1e-3) for s in back)
    assert [s.off_deg for s in out] == pytest.approx([3.0] * 35, abs=1e-3)
    assert [s.behind_deg for s in out] == pytest.approx([3.0] * 35)
    assert [s.behind_deg for s in back] == pytest.approx([-1.0] * 9)  # ahead
    tr = walker_trace()
    tr.roles = ("pursuit",)
    summary = summarise([tr])
    assert summary.json["pursuit_lag_deg"] == pytest.approx(3.0, abs=1e-3)
    # p90 by nearest rank: the 40th of 44 sorted values (9 of 1 deg, 35 of 3 deg)
    assert summary.json["pursuit_lag_p90_deg"] == pytest.approx(3.0, abs=1e-3)


def test_a_head_that_stops_behind_a_walker_is_one_stall() -> None:
    """The walker of :func:`walker_trace`, with the head following 3 deg behind on the
    way out but holding still from 1.5 s to 2.0 s, and following on the way back."""
    truth = []
    for k in range(81):
        t = k / 10.0
        if t <= 4.0:
            bearing = -40.0 + 20.0 * t
            head = (-40.0 + 20.0 * 1.5 if 1.5 <= t < 2.0 else bearing) - 3.0
        elif t <= 6.0:
            bearing = 40.0 - 40.0 * (t - 4.0)
            head = bearing - 1.0
        else:
            bearing = -40.0 + 5.0 * (t - 6.0)
            head = bearing - 1.0
        b = math.radians(bearing)
        them = person("1", 2 * math.cos(b), 2 * math.sin(b), yaw=bearing - head)
        truth.append(record(T0 + t, [them], head=(head, 0.0)))
    tr = trace(truth=truth, start=T0 - WARM, end=T0 + 8.0, roles=("pursuit",))
    # the camera's speed by central differences: 10 deg/s at 1.5 s (half the
    # walker's), 0 at 1.6-1.8 s, the catch-up at 1.9 s
    (stall,) = pursuit_stalls(tr)
    assert stall.t == pytest.approx(T0 + 1.6) and stall.duration_s == pytest.approx(0.3)
    assert pursuit_stalls(walker_trace()) != []  # a head that never moves stalls
    assert summarise([tr]).json["pursuit_stalls"] == 1


def test_summary_reports_peak_jerk_steps_and_the_new_figures() -> None:
    rows, hand_jerk = thirty_degree_move()
    q, t = 30.0, rows[-1][0]
    for k in range(1, 51):
        v = -100.0 if 1 <= k <= 5 else 0.0
        q += v / 50.0
        rows.append((t + k / 50.0, math.radians(q), -0.2, math.radians(v), 0.0))
    tr = trace(joints=rows, end=rows[-1][0])
    summary = summarise([tr], peak_velocity=PEAK)
    assert summary.json["peak_jerk_dps3"] == 250_000
    assert summary.json["peak_jerk_ratio_at_largest"] == pytest.approx(
        250_000.0 / hand_jerk, abs=1e-3
    )
    over_any = summary.json["peak_jerk_ratio"]
    over_largest = summary.json["peak_jerk_ratio_at_largest"]
    assert over_any is not None and over_largest is not None
    assert 20.0 < over_any <= over_largest
    assert summary.json["velocity_steps"] == 2  # 0 -> -100 and -100 -> 0 deg/s
    st = shifting_trace()
    st.roles = ("shifts",)
    summary = summarise([st])
    assert summary.json["reversals_per_shift"] == 2
    assert summary.json["settled_aim_deg"] == pytest.approx(0.0, abs=1e-3)  # 0, 0, 0, 1.5
    assert 1.44 < (summary.json["settled_aim_p90_deg"] or 0.0) < 1.6
    row = next(r for r in summary.rows if r.key == "reversals_per_shift")
    assert row.ok is False and "1 over" in row.miss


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
