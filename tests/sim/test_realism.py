"""The robot as it is, without ROS: settings, delay lines, the face detector model,
joint-state pauses, the head's lag, and ``realism:`` in scenario files."""

from __future__ import annotations

import dataclasses
import math
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.model.limits import PEPPER_HEAD
from attention_bt.sim.head import (
    FINISH_TOLERANCE,
    HeadModel,
    TrajectoryGoal,
    TrajectoryPoint,
)
from attention_bt.sim.realism import (
    FIRST_NEW_LABEL,
    JOINT_STATE_PAUSE_S,
    DelayLine,
    FaceDetector,
    FaceMessage,
    JointStatePauses,
    Realism,
    RealismError,
    generator,
    realism_from_value,
)
from attention_bt.sim.world import (
    Person,
    PersonView,
    ScenarioError,
    Waypoint,
    load_scenario,
    observe,
    scenario_from_dict,
    visible_faces,
)

REPO = Path(__file__).resolve().parents[2]
CAMERA = AttentionConfig().camera_spec("RealSenseCamera")
HOME = Pose2D(0.0, 0.0, 0.0)
LEVEL = HeadAngles(0.0, 0.0)
NAMES = ("HeadPitch", "HeadYaw")


def views_of(*people: Person, t: float = 0.0) -> list[PersonView]:
    return observe(people, t, LEVEL, HOME, CAMERA)


def standing(pid: str, x: float, y: float, **kw: Any) -> Person:
    return Person(id=pid, path=(Waypoint(0.0, x, y),), **kw)


def detector(seed: int = 0, **settings_: Any) -> FaceDetector:
    realism = dataclasses.replace(Realism(), **settings_)
    return FaceDetector(realism, CAMERA, generator(seed, "faces"), reserved=("1", "2", "3"))


def run_detector(det: FaceDetector, views: list[PersonView], n: int) -> list[FaceMessage]:
    return [det.detect(views, k * 0.1) for k in range(n)]


# --- settings ------------------------------------------------------------------------


def test_the_defaults_are_the_robot_and_ideal_switches_every_effect_off() -> None:
    r = Realism()
    assert (r.face_latency_s, r.face_jitter_s, r.face_miss_rate) == (0.15, 0.03, 0.10)
    assert (r.false_positive_rate, r.label_change_s, r.sound_latency_s) == (0.02, 20.0, 0.10)
    assert (r.head_time_constant_s, r.joint_state_pauses) == (0.04, False)
    assert r.active and r.describe() == "robot defaults"
    ideal = Realism.ideal()
    assert not ideal.active and ideal.describe().startswith("ideal")
    matched = {"fov_scale": 1.0, "head_fault": "none"}  # the world as the node models it
    for f in dataclasses.fields(Realism):  # a new effect must be switched off too
        assert getattr(ideal, f.name) == matched.get(f.name, 0), f.name
    assert "face_latency_s=0.3" in Realism(face_latency_s=0.3).describe()
    assert Realism(joint_state_pauses=True).as_dict()["joint_state_pauses"] is True


@pytest.mark.parametrize(
    ("settings_", "field", "words"),
    [
        ({"face_latency_s": -0.1}, "realism.face_latency_s", ">= 0"),
        ({"face_jitter_s": math.nan}, "realism.face_jitter_s", "finite"),
        ({"face_miss_rate": 1.0}, "realism.face_miss_rate", "< 1"),
        ({"false_positive_rate": 1.5}, "realism.false_positive_rate", "0 to 1"),
        ({"label_change_s": "often"}, "realism.label_change_s", "number"),
        ({"head_time_constant_s": True}, "realism.head_time_constant_s", "number"),
        ({"joint_state_pauses": 1}, "realism.joint_state_pauses", "true or false"),
    ],
)
def test_bad_settings_name_the_field(settings_: dict[str, object], field: str, words: str) -> None:
    with pytest.raises(RealismError) as err:
        realism_from_value(settings_)
    assert err.value.field == field and words in err.value.reason


def test_face_delay_is_latency_plus_jitter_and_never_negative() -> None:
    rng = generator(1, "t")
    delays = [Realism().face_delay(rng) for _ in range(5000)]
    assert np.mean(delays) == pytest.approx(0.15, abs=0.003)
    assert np.std(delays) == pytest.approx(0.03, abs=0.003)
    wild = Realism(face_latency_s=0.01, face_jitter_s=0.5)
    assert min(wild.face_delay(rng) for _ in range(1000)) >= 0.0
    assert Realism(face_jitter_s=0.0).face_delay(rng) == 0.15


def test_generators_are_reproducible_and_independent_per_stream() -> None:
    assert generator(3, "faces").random() == generator(3, "faces").random()
    assert generator(3, "faces").random() != generator(3, "sound").random()
    assert generator(3, "faces").random() != generator(4, "faces").random()


# --- the delay line --------------------------------------------------------------------


def test_the_delay_line_delivers_at_the_due_time_and_keeps_order() -> None:
    line: DelayLine[str] = DelayLine()
    assert line.next_due is None and line.pop_due(100.0) == []
    assert line.push("a", 1.0) == 1.0
    assert line.push("b", 0.5) == 1.0  # would overtake "a": held back to its time
    assert line.push("c", 1.2) == 1.2
    assert len(line) == 3 and line.next_due == 1.0
    assert line.pop_due(0.999) == []
    assert line.pop_due(1.0) == ["a", "b"]
    assert line.pop_due(1.1) == []
    assert line.pop_due(5.0) == ["c"]
    assert len(line) == 0


def test_jittered_messages_arrive_in_capture_order_and_never_early() -> None:
    rng = generator(0, "jitter")
    realism = Realism(face_jitter_s=0.08)
    line: DelayLine[tuple[int, float]] = DelayLine()
    for k in range(500):
        capture = k * 0.1
        line.push((k, capture + realism.face_delay(rng)), capture + realism.face_delay(rng))
    delivered: list[int] = []
    now = 0.0
    while len(line):
        now += 0.01
        for k, _ in line.pop_due(now):
            delivered.append(k)
            assert now >= k * 0.1  # never before its capture
    assert delivered == list(range(500))


# --- the face detector -----------------------------------------------------------------


def test_ideal_detector_reports_every_visible_face_as_it_is() -> None:
    people = (standing("1", 2.0, 0.2), standing("2", 1.2, -0.1), standing("3", -2.0, 0.0))
    views = views_of(*people)
    det = FaceDetector(Realism.ideal(), CAMERA, generator(0, "faces"))
    for k in range(200):
        msg = det.detect(views, k * 0.1)
        assert not msg.missed and not msg.false_positive
        expected = visible_faces(views)
        assert [d.label for d in msg.detections] == [v.person.id for v in expected] == ["2", "1"]
        assert [(d.x_px, d.y_px, d.depth, d.mutual_gaze) for d in msg.detections] == [
            (v.x_px, v.y_px, v.distance, v.mutual_gaze) for v in expected
        ]
    assert det.counts.missed == det.counts.false_positives == det.counts.label_changes == 0


@pytest.mark.parametrize("seed", [0, 1, 7])
def test_the_miss_rate_over_2000_messages_is_about_10_percent(seed: int) -> None:
    det = detector(seed)
    messages = run_detector(det, views_of(standing("1", 1.5, 0.0)), 2000)
    missed = sum(m.missed for m in messages)
    assert missed / 2000 == pytest.approx(0.10, abs=0.03)
    assert det.counts.missed == missed and det.counts.messages == 2000
    assert all(m.detections == () for m in messages if m.missed)


def test_a_false_positive_is_in_one_message_only_and_never_has_mutual_gaze() -> None:
    det = detector(5, false_positive_rate=0.2, label_change_s=0.0)
    person = standing("1", 1.5, 0.0)
    messages = [m for m in run_detector(det, views_of(person), 2000) if not m.missed]
    spurious = [m.detections[-1] for m in messages if m.false_positive]
    assert len(spurious) / len(messages) == pytest.approx(0.2, abs=0.03)
    every_label = Counter(d.label for m in messages for d in m.detections)
    for fake in spurious:
        assert fake.person_id is None and not fake.mutual_gaze
        assert every_label[fake.label] == 1  # in that one message, never again
        assert int(fake.label) >= FIRST_NEW_LABEL and fake.label not in ("1", "2", "3")
        assert 0.0 <= fake.x_px < CAMERA.width and 0.0 <= fake.y_px < CAMERA.height
        assert fake.depth > 0.0 and fake.width_px > 0.0
    for m in messages:  # the real face is always there, and is the only real one
        assert [d.person_id for d in m.detections if d.person_id is not None] == ["1"]
    assert every_label["1"] == len(messages)


@pytest.mark.parametrize("mean", [5.0, 20.0])
def test_labels_change_at_about_the_configured_mean(mean: float) -> None:
    det = detector(2, label_change_s=mean, face_miss_rate=0.0, false_positive_rate=0.0)
    views = views_of(standing("1", 1.5, 0.0))
    duration = 200 * mean  # about 200 changes
    labels = [m.detections[0].label for m in run_detector(det, views, round(duration * 10))]
    assert labels[0] == "1"  # first seen: the person's id
    changes = [k for k in range(1, len(labels)) if labels[k] != labels[k - 1]]
    assert len(changes) == det.counts.label_changes
    assert duration / len(changes) == pytest.approx(mean, rel=0.2)
    runs = [labels[k] for k in [0, *changes]]
    assert len(set(runs)) == len(runs)  # every new label is new
    assert det.labels == {"1": labels[-1]}


def test_labels_never_change_when_switched_off() -> None:
    det = detector(2, label_change_s=0.0, false_positive_rate=0.0)
    messages = run_detector(det, views_of(standing("1", 1.5, 0.0), standing("2", 2.5, 0.3)), 3000)
    assert {d.label for m in messages for d in m.detections} == {"1", "2"}


def test_the_detector_is_reproducible_from_its_seed() -> None:
    views = views_of(standing("1", 1.5, 0.0))

    def outcome(seed: int) -> list[object]:
        det = detector(seed, false_positive_rate=0.1, label_change_s=2.0)
        return [(m.missed, m.detections) for m in run_detector(det, views, 500)]

    assert outcome(4) == outcome(4)
    assert outcome(4) != outcome(5)


def test_people_out_of_view_are_not_detected() -> None:
    det = detector(0, face_miss_rate=0.0, false_positive_rate=0.0)
    msg = det.detect(views_of(standing("1", -1.5, 0.0)), 0.0)  # behind the robot
    assert msg.detections == () and not msg.missed


# --- joint-state pauses ------------------------------------------------------------------


def test_joint_state_pauses_are_short_rare_and_reproducible() -> None:
    def trace(seed: int) -> list[bool]:
        pauses = JointStatePauses(generator(seed, "joint_state_pauses"))
        return [pauses.paused(k * 0.02) for k in range(round(1500 / 0.02))]

    paused = trace(1)
    assert paused == trace(1) and paused != trace(2)
    starts = [k for k in range(1, len(paused)) if paused[k] and not paused[k - 1]]
    assert len(starts) == pytest.approx(1500 / 15.0, rel=0.15)
    assert sum(paused) * 0.02 == pytest.approx(len(starts) * JOINT_STATE_PAUSE_S, rel=0.1)
    assert min(b - a for a, b in zip(starts, starts[1:], strict=False)) * 0.02 >= 7.0
    pauses = JointStatePauses(generator(1, "joint_state_pauses"))
    for k in range(round(1500 / 0.02)):
        pauses.paused(k * 0.02)
    assert pauses.started == len(starts)


# --- the head's lag ------------------------------------------------------------------------


def goal(*points: tuple[float, float, float]) -> TrajectoryGoal:
    """Points as (time, pitch, yaw)."""
    return TrajectoryGoal(NAMES, tuple(TrajectoryPoint(t, (p, y)) for t, p, y in points))


def advance(head: HeadModel, seconds: float, dt: float) -> None:
    for _ in range(round(seconds / dt)):
        head.step(dt)


@pytest.mark.parametrize("dt", [0.001, 0.02, 0.05, 0.1])
def test_a_lagging_head_follows_a_ramp_v_tau_behind_with_any_step(dt: float) -> None:
    tau, v = 0.04, 0.5
    head = HeadModel(yaw=0.0, pitch=0.0, time_constant_s=tau)
    head.start(goal((2.0, 0.0, 2.0 * v)))
    advance(head, 1.0, dt)
    assert head.desired().yaw == pytest.approx(0.5)
    assert head.angles.yaw == pytest.approx(0.5 - v * tau, abs=1e-6)
    assert head.yaw_velocity == pytest.approx(v, abs=1e-4)


def test_a_lagging_head_never_exceeds_its_velocity_limit_and_finishes() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0, time_constant_s=0.04)
    check = head.start(goal((0.02, 0.5, -1.5)))  # far too fast: rate-limited
    assert check.velocity_violation and head.counters.velocity_violations == 1
    yaws, pitches = [head.yaw], [head.pitch]
    finished_at = None
    for k in range(100):
        if head.step(0.02):
            finished_at = k
        yaws.append(head.yaw)
        pitches.append(head.pitch)
    for q, limit in ((yaws, PEPPER_HEAD.yaw_velocity), (pitches, PEPPER_HEAD.pitch_velocity)):
        assert max(abs(b - a) / 0.02 for a, b in zip(q, q[1:], strict=False)) <= limit + 1e-9
    assert finished_at is not None and not head.busy
    assert head.angles == HeadAngles(-1.5, 0.5)  # exactly on the last point
    assert head.counters.succeeded == 1 and head.counters.rate_limited_steps > 0


@settings(max_examples=60, deadline=None)
@given(
    yaw=st.floats(PEPPER_HEAD.yaw_min, PEPPER_HEAD.yaw_max),
    pitch=st.floats(PEPPER_HEAD.pitch_min, PEPPER_HEAD.pitch_max),
    duration=st.floats(0.02, 2.0),
    tau=st.floats(0.005, 0.2),
    dt=st.floats(0.003, 0.1),
)
def test_every_goal_finishes_within_limits_whatever_the_lag_and_step(
    yaw: float, pitch: float, duration: float, tau: float, dt: float
) -> None:
    head = HeadModel(yaw=0.3, pitch=-0.2, time_constant_s=tau)
    lazy = HeadModel(yaw=0.3, pitch=-0.2)
    g = goal((duration / 2, pitch / 2, yaw / 2), (duration, pitch, yaw))
    assert head.start(g) == lazy.start(g)  # the counters do not depend on the lag
    assert head.counters == lazy.counters
    lim = PEPPER_HEAD
    t = 0.0
    while head.busy:
        before = head.angles
        head.step(dt)
        t += dt
        assert abs(head.yaw - before.yaw) <= lim.yaw_velocity * dt * (1 + 1e-9) + 1e-12
        assert abs(head.pitch - before.pitch) <= lim.pitch_velocity * dt * (1 + 1e-9) + 1e-12
        assert lim.yaw_min <= head.yaw <= lim.yaw_max
        assert lim.pitch_min <= head.pitch <= lim.pitch_max
        assert t < duration + 4.5 / lim.yaw_velocity + tau * math.log(5.0 / FINISH_TOLERANCE) + 1
    assert head.angles == HeadAngles(yaw, pitch)
    assert head.counters.succeeded == 1


def test_without_a_time_constant_the_head_is_exactly_on_its_trajectory() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0)
    assert head.time_constant_s == 0.0  # the default: other users see no change
    head.start(goal((0.3, 0.1, 0.4), (0.7, -0.2, -0.3), (1.0, 0.0, 0.0)))
    for _ in range(60):
        head.step(0.02)
        if head.busy:
            assert head.angles == head.desired()
    assert head.angles == HeadAngles(0.0, 0.0) and head.counters.succeeded == 1


def test_a_time_constant_must_not_be_negative() -> None:
    with pytest.raises(ValueError, match="time_constant_s"):
        HeadModel(time_constant_s=-0.01)


def test_stop_holds_a_lagging_head_where_it_is() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0, time_constant_s=0.04)
    head.start(goal((1.0, 0.0, 1.0)))
    advance(head, 0.3, 0.02)
    head.stop()
    here = head.angles
    advance(head, 0.5, 0.02)
    assert head.angles == here and head.yaw_velocity == 0.0


# --- realism: in scenario files ---------------------------------------------------------


def test_a_scenario_without_realism_gets_the_robot_defaults() -> None:
    assert scenario_from_dict({}, "m.yaml").realism == Realism()
    assert scenario_from_dict({"realism": None}, "m.yaml").realism == Realism()
    assert scenario_from_dict({"realism": "robot"}, "m.yaml").realism == Realism()
    for path in sorted((REPO / "scenarios").glob("*.yaml")):
        assert load_scenario(path).realism == Realism(), path.name


def test_realism_ideal_switches_everything_off(tmp_path: Path) -> None:
    path = tmp_path / "ideal.yaml"
    path.write_text("realism: ideal\npeople: []\n", encoding="utf-8")
    assert load_scenario(path).realism == Realism.ideal()


def test_realism_settings_override_the_defaults_one_by_one() -> None:
    data = {"realism": {"face_latency_s": 0.3, "label_change_s": 0, "joint_state_pauses": True}}
    r = scenario_from_dict(data, "m.yaml").realism
    assert (r.face_latency_s, r.label_change_s, r.joint_state_pauses) == (0.3, 0.0, True)
    assert r.face_miss_rate == Realism().face_miss_rate


@pytest.mark.parametrize(
    ("realism", "field", "words"),
    [
        ({"colour": 1}, "realism.colour", "unknown field"),
        ({"face_latency_s": -0.2}, "realism.face_latency_s", ">= 0"),
        ({"face_miss_rate": 2}, "realism.face_miss_rate", "< 1"),
        ({"joint_state_pauses": "sometimes"}, "realism.joint_state_pauses", "true or false"),
        ("perfect", "realism", "ideal"),
        ([0.1], "realism", "mapping"),
    ],
)
def test_a_bad_realism_names_the_file_and_the_field(
    realism: object, field: str, words: str
) -> None:
    with pytest.raises(ScenarioError) as err:
        scenario_from_dict({"realism": realism}, "bad.yaml")
    assert err.value.field == field and words in err.value.reason
    assert "bad.yaml" in str(err.value) and field in str(err.value)


def test_command_line_overrides_are_read_as_a_scenario_file_reads_them() -> None:
    from attention_bt.sim.realism import with_overrides

    r = with_overrides(Realism.ideal(), ["fov_scale=1.5", "head_fault=ignore", "fov_scale=0.9"])
    assert r.fov_scale == 0.9 and r.head_fault == "ignore"  # in order: the last one wins
    assert r.face_latency_s == 0.0  # the rest as given
    with pytest.raises(RealismError, match="realism.fov_size"):
        with_overrides(Realism(), ["fov_size=1"])
    with pytest.raises(RealismError, match="key=value"):
        with_overrides(Realism(), ["fov_scale"])
