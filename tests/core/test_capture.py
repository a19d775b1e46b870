"""Stimuli are dated back to their capture and given the pose of that instant."""

from __future__ import annotations

import math

import numpy as np
import pytest

from attention_bt.model.capture import MAX_AHEAD_S, MAX_GAP_S, PoseHistory, SensorCache
from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.model.percepts import Face

DEG = math.radians(1.0)


def head_sweeping(cache: SensorCache, speed: float, until: float, period: float = 0.02) -> None:
    """Joint states of a head turning at ``speed`` rad/s from yaw 0, every ``period``."""
    t = 0.0
    while t <= until + 1e-9:
        cache.put_joints(HeadAngles(speed * t, -0.2), t)
        t += period


def test_the_history_interpolates_between_readings() -> None:
    history = PoseHistory()
    history.add(1.0, (0.0,))
    history.add(1.02, (0.1,))
    assert history.at(1.005) == pytest.approx((0.025,))
    assert history.at(1.0) == (0.0,)


def test_the_history_knows_nothing_before_its_first_reading_or_across_a_pause() -> None:
    history = PoseHistory()
    history.add(1.0, (0.0,))
    history.add(1.0 + MAX_GAP_S + 0.01, (1.0,))  # joint states paused in between
    assert history.at(0.99) is None
    assert history.at(1.1) is None


def test_a_capture_just_after_the_newest_reading_takes_it_a_later_one_is_unknown() -> None:
    history = PoseHistory()
    history.add(1.0, (0.3,))
    assert history.at(1.0 + MAX_AHEAD_S - 0.01) == (0.3,)
    assert history.at(1.0 + MAX_AHEAD_S + 0.01) is None


def test_angles_interpolate_the_short_way_round() -> None:
    history = PoseHistory(angular=(True,))
    history.add(0.0, (math.pi - 0.1,))
    history.add(0.02, (-math.pi + 0.1,))  # turned 0.2 rad through +-pi
    (mid,) = history.at(0.01) or (0.0,)
    assert abs(abs(mid) - math.pi) < 1e-9


def test_old_readings_are_dropped_after_the_history_length() -> None:
    history = PoseHistory(keep_s=2.0)
    for k in range(300):  # 6 s at 50 Hz
        history.add(k * 0.02, (float(k),))
    assert history.at(2.0) is None
    assert history.at(5.0) == pytest.approx((250.0,))
    assert len(history) <= 101


def test_out_of_order_readings_are_ignored() -> None:
    history = PoseHistory()
    history.add(1.0, (1.0,))
    history.add(0.5, (9.0,))
    assert history.newest() == (1.0, (1.0,))


def test_a_face_message_is_posed_with_the_head_a_detection_latency_before_it_arrived() -> None:
    """At 200 deg/s, 150 ms of latency is 30 degrees: the newest joint reading would
    put the face 30 degrees from where it was."""
    speed = math.radians(200.0)
    cache = SensorCache(face_latency_s=0.15)
    head_sweeping(cache, speed, until=1.0)
    frame = cache.put_faces((Face(1, 320.0, 240.0, 1.0, False, "a"),), now=1.0)
    assert frame.stamp == pytest.approx(0.85)
    assert frame.received == 1.0
    assert frame.head is not None
    assert frame.head.yaw == pytest.approx(speed * 0.85, abs=0.01 * DEG)
    assert abs(frame.head.yaw - speed * 1.0) > math.radians(29.0)


def test_a_face_message_knows_how_fast_the_head_turned_when_its_image_was_taken() -> None:
    speed = math.radians(200.0)
    cache = SensorCache(face_latency_s=0.15)
    head_sweeping(cache, speed, until=1.0)
    frame = cache.put_faces((Face(1, 320.0, 240.0, 1.0, False, "a"),), now=1.0)
    assert frame.head_speed == pytest.approx(speed, rel=1e-6)
    still = SensorCache(face_latency_s=0.15)
    for k in range(60):
        still.put_joints(HeadAngles(0.3, 0.1), now=k * 0.02)
    assert still.put_faces((), now=1.0).head_speed == pytest.approx(0.0)


def test_a_voice_is_posed_with_the_head_when_it_was_heard() -> None:
    cache = SensorCache(sound_latency_s=0.1)
    head_sweeping(cache, 1.0, until=2.0)
    voice = cache.put_voice(math.radians(10.0), now=2.0)
    assert voice.head is not None
    assert voice.head.yaw == pytest.approx(1.9, abs=1e-9)


def test_an_image_is_posed_by_its_header_stamp_and_else_by_its_arrival() -> None:
    import numpy as np

    cache = SensorCache()
    head_sweeping(cache, 1.0, until=1.0)
    pixels = np.zeros((4, 4, 3), np.uint8)
    stamped = cache.put_image(pixels, now=1.0, captured=0.96)
    assert stamped.stamp == pytest.approx(0.96)
    assert stamped.head is not None and stamped.head.yaw == pytest.approx(0.96)
    unset = cache.put_image(pixels, now=1.0, captured=None)
    assert unset.stamp == 1.0
    assert unset.seq == stamped.seq + 1


def test_every_stimulus_gets_the_base_heading_of_its_capture() -> None:
    cache = SensorCache(face_latency_s=0.2)
    for k in range(40):  # the base turning at 1 rad/s, pose at 20 Hz
        cache.put_pose(Pose2D(0.0, 0.0, 0.05 * k), 0.05 * k)
        cache.put_joints(HeadAngles(0.0, 0.0), 0.05 * k)
    frame = cache.put_faces((), now=1.95)
    assert frame.heading == pytest.approx(1.75)


def test_without_joint_states_the_capture_pose_is_unknown() -> None:
    cache = SensorCache(face_latency_s=0.15)
    frame = cache.put_faces((), now=3.0)
    assert frame.head is None and frame.heading is None


def test_forgetting_clears_readings_and_histories() -> None:
    cache = SensorCache()
    head_sweeping(cache, 1.0, until=1.0)
    cache.put_voice(0.1, now=1.0)
    cache.forget()
    snap = cache.snapshot()
    assert (snap.faces, snap.voice, snap.joints, snap.pose, snap.image) == (None,) * 5
    assert cache.capture(0.5).head is None


def test_a_held_history_keeps_the_last_report_across_a_pause_and_after_the_newest() -> None:
    """A localiser that publishes only while the base moves: the heading stays where it
    was last reported, where the joint history would say "unknown"."""
    held = PoseHistory(angular=(True,), hold=True)
    held.add(1.0, (1.0,))
    held.add(1.0 + MAX_GAP_S + 5.0, (1.2,))  # silent for 5 s, then moving again
    assert held.at(0.5) is None  # before anything was reported: still unknown
    assert held.at(3.0) == (1.0,)
    assert held.at(60.0) == (1.2,)


def test_a_capture_long_after_the_last_pose_has_that_pose_s_heading() -> None:
    cache = SensorCache(face_latency_s=0.15)
    cache.put_pose(Pose2D(0.0, 0.0, math.radians(60.0)), 0.0)
    head_sweeping(cache, 0.0, until=5.0)
    frame = cache.put_faces((), now=5.0)
    assert frame.heading == pytest.approx(math.radians(60.0))
    assert frame.head is not None  # the joints, reported at 50 Hz, are known as before


def test_many_moments_at_once_are_what_each_alone_is() -> None:
    """A head that turns at 1 rad/s, reported at 50 Hz, pauses (longer than
    ``MAX_GAP_S``) and goes on: asked before, within, at the pause's start, across it,
    and after the newest reading."""
    history = PoseHistory(angular=(True, False))
    for k in range(20):
        history.add(0.02 * k, (0.02 * k, -0.1))
    for k in range(10):
        history.add(1.0 + 0.02 * k, (0.5 + 0.02 * k, -0.1))
    times = np.array([-0.1, 0.0, 0.111, 0.38, 0.5, 1.05, 1.18, 1.18 + MAX_AHEAD_S / 2, 1.4])
    one_by_one = [history.at(float(t)) for t in times]
    expected = [math.nan if v is None else v[0] for v in one_by_one]
    assert history.first_at(times) == pytest.approx(expected, nan_ok=True)
    unknown = [v is None for v in one_by_one]
    assert unknown == [True, False, False, True, True, False, False, False, True]
    assert history.first_at(np.array([0.111, math.nan]))[0] == pytest.approx(0.111)  # 1 rad/s
    assert math.isnan(history.first_at(np.array([math.nan]))[0])


def test_how_far_the_head_turned_over_a_span_counts_its_interpolated_ends() -> None:
    history = PoseHistory(angular=(True, False))
    for k in range(20):  # 1 rad/s for 0.38 s, then still at 0.38 rad for 0.4 s
        history.add(0.02 * k, (0.02 * k, -0.1))
    for k in range(1, 21):
        history.add(0.38 + 0.02 * k, (0.38, -0.1))
    assert history.first_range(0.105, 0.255) == pytest.approx(0.15)
    assert history.first_range(0.3, 0.7) == pytest.approx(0.08)
    assert history.first_range(0.5, 0.7) == pytest.approx(0.0)
    assert history.first_range(5.0, 6.0) is None
