"""Kinematic models of the head and base, without ROS."""

from __future__ import annotations

import math

import pytest

from attention_bt.model.geometry import HeadAngles
from attention_bt.model.limits import PEPPER_HEAD
from attention_bt.model.motion import minimum_jerk
from attention_bt.sim.base import BaseModel
from attention_bt.sim.head import HeadModel, TrajectoryGoal, TrajectoryPoint

DT = 0.02
NAMES = ("HeadPitch", "HeadYaw")


def goal(*points: tuple[float, float, float], names: tuple[str, ...] = NAMES) -> TrajectoryGoal:
    """Points as (time, pitch, yaw) in NAMES order."""
    return TrajectoryGoal(names, tuple(TrajectoryPoint(t, (p, y)) for t, p, y in points))


def run(head: HeadModel, seconds: float) -> list[HeadAngles]:
    trace = []
    for _ in range(round(seconds / DT)):
        head.step(DT)
        trace.append(head.angles)
    return trace


# --- head ------------------------------------------------------------------------------


def test_head_follows_a_goal_over_its_time_from_start() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0)
    check = head.start(goal((1.0, 0.0, 0.5)))
    assert check.ok and not check.velocity_violation
    trace = run(head, 0.5)
    assert trace[-1].yaw == pytest.approx(0.25, abs=1e-9)  # halfway, linear
    finished = [head.step(DT) for _ in range(40)]
    assert finished.count(True) == 1
    assert head.angles.yaw == pytest.approx(0.5)
    assert not head.busy
    assert head.counters.succeeded == 1


def test_head_interpolates_between_points() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0)
    head.start(goal((0.2, 0.0, 0.2), (0.4, 0.2, 0.2)))
    trace = run(head, 0.4)
    assert trace[4].yaw == pytest.approx(0.1) and trace[9].yaw == pytest.approx(0.2)
    assert trace[9].pitch == pytest.approx(0.0)
    assert trace[14].pitch == pytest.approx(0.1, abs=1e-9)


def test_a_minimum_jerk_trajectory_runs_without_violations() -> None:
    head = HeadModel(yaw=0.0, pitch=-0.2)
    traj = minimum_jerk(HeadAngles(0.0, -0.2), HeadAngles(1.2, 0.3), math.radians(200.0))
    points = tuple(
        TrajectoryPoint(float(t), tuple(float(v) for v in pos))
        for t, pos in zip(traj.times, traj.positions, strict=True)
    )
    assert head.start(TrajectoryGoal(traj.joint_names, points)).ok
    run(head, traj.duration + 0.1)
    assert head.angles.yaw == pytest.approx(1.2) and head.angles.pitch == pytest.approx(0.3)
    assert head.counters.velocity_violations == 0
    assert head.counters.rate_limited_steps == 0


def test_a_too_fast_goal_is_rate_limited_and_counted() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0)
    check = head.start(goal((0.02, 0.0, 1.0)))  # 50 rad/s asked
    assert check.ok and check.velocity_violation
    assert head.counters.velocity_violations == 1
    trace = run(head, 0.5)
    yaws = [0.0] + [a.yaw for a in trace]
    steps = [abs(b - a) / DT for a, b in zip(yaws, yaws[1:], strict=False)]
    assert max(steps) <= PEPPER_HEAD.yaw_velocity + 1e-9
    assert head.angles.yaw == pytest.approx(1.0)
    assert head.counters.rate_limited_steps > 0
    # arriving late still succeeds
    assert head.counters.succeeded == 1


def test_a_declared_velocity_over_the_limit_is_a_violation() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0)
    g = TrajectoryGoal(NAMES, (TrajectoryPoint(1.0, (0.0, 0.1), (0.0, 9.0)),))
    assert head.start(g).velocity_violation
    assert head.counters.velocity_violations == 1


def test_out_of_limit_goals_are_refused_and_counted() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0)
    check = head.start(goal((1.0, 0.0, 2.5)))
    assert not check.ok and check.limit_violation
    assert "HeadYaw" in check.reason
    assert head.counters.limit_violations == 1 and head.counters.invalid_goals == 1
    assert not head.busy
    run(head, 0.5)
    assert head.angles == HeadAngles(0.0, 0.0)


def test_goals_exactly_at_the_limits_are_accepted_and_never_exceeded() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0)
    lim = PEPPER_HEAD
    assert head.start(goal((1.0, lim.pitch_max, lim.yaw_min))).ok
    for a in run(head, 1.5):
        assert lim.yaw_min <= a.yaw <= lim.yaw_max
        assert lim.pitch_min <= a.pitch <= lim.pitch_max


@pytest.mark.parametrize(
    ("g", "words"),
    [
        (goal((1.0, 0.0, 0.1), names=("HeadPitch", "LShoulderRoll")), "unknown joints"),
        (goal((1.0, 0.0, 0.1), names=("HeadYaw", "HeadYaw")), "repeated"),
        (TrajectoryGoal(NAMES, (TrajectoryPoint(1.0, (0.1,)),)), "positions"),
        (goal((1.0, 0.0, math.nan)), "non-finite"),
        (goal((1.0, 0.0, 0.1), (0.5, 0.0, 0.2)), "does not increase"),
    ],
)
def test_malformed_goals_are_refused(g: TrajectoryGoal, words: str) -> None:
    head = HeadModel()
    check = head.start(g)
    assert not check.ok and words in check.reason
    assert head.counters.invalid_goals == 1 and head.counters.limit_violations == 0


def test_a_goal_naming_one_joint_holds_the_other() -> None:
    head = HeadModel(yaw=0.0, pitch=0.1)
    g = TrajectoryGoal(("HeadYaw",), (TrajectoryPoint(0.5, (0.4,)),))
    assert head.start(g).ok
    run(head, 0.6)
    assert head.angles == HeadAngles(pytest.approx(0.4), 0.1)  # type: ignore[arg-type]


def test_a_new_goal_preempts_from_where_the_head_is() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0)
    head.start(goal((1.0, 0.0, 1.0)))
    run(head, 0.5)
    mid = head.angles.yaw
    assert mid == pytest.approx(0.5)
    head.start(goal((0.5, 0.0, -0.5)))
    assert head.counters.preempted == 1
    trace = run(head, 0.3)
    assert trace[-1].yaw == pytest.approx(mid + (-0.5 - mid) * 0.6, abs=1e-9)
    run(head, 0.5)
    assert head.angles.yaw == pytest.approx(-0.5)


def test_stop_holds_the_head_where_it_is() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0)
    head.start(goal((1.0, 0.0, 1.0)))
    run(head, 0.3)
    head.stop()
    here = head.angles
    run(head, 1.0)
    assert head.angles == here and not head.busy
    assert head.yaw_velocity == 0.0


def test_an_initial_pose_outside_the_range_is_clamped() -> None:
    head = HeadModel(yaw=5.0, pitch=-3.0)
    assert head.angles == HeadAngles(PEPPER_HEAD.yaw_max, PEPPER_HEAD.pitch_min)


# --- base ------------------------------------------------------------------------------


def turn(base: BaseModel, seconds: float) -> None:
    for _ in range(round(seconds / DT)):
        base.step(DT)


@pytest.mark.parametrize("angle", [math.pi / 2, -0.3, 0.05, 2.5])
def test_moveto_turns_by_the_displacement(angle: float) -> None:
    base = BaseModel(theta=0.2)
    base.command(angle)
    turn(base, abs(angle) / 1.0 + 1.0 / 0.75 + 0.5)
    assert base.theta == pytest.approx(0.2 + angle, abs=1e-6)
    assert not base.moving


def test_moveto_respects_peak_velocity_and_acceleration() -> None:
    base = BaseModel()
    base.command(math.pi)
    rates = []
    for _ in range(300):
        before = base.theta
        base.step(DT)
        rates.append((base.theta - before) / DT)
    assert max(rates) <= 1.0 + 1e-9
    jumps = [abs(b - a) for a, b in zip(rates, rates[1:], strict=False)]
    assert max(jumps) <= 2 * 0.75 * DT + 1e-9  # one step's worth, at the final stop
    # 90 deg: 1.57 s at 1 rad/s plus 1.33 s of ramps, give or take one step
    base2 = BaseModel()
    base2.command(math.pi / 2)
    t = 0.0
    while base2.moving:
        base2.step(DT)
        t += DT
    assert t == pytest.approx(math.pi / 2 + 1.0 / 0.75, abs=0.1)


def test_a_new_moveto_replaces_the_rest_of_the_old_one() -> None:
    base = BaseModel()
    base.command(1.0)
    turn(base, 1.0)
    here = base.theta
    base.command(0.0)  # stop here: brake, overshoot, come back
    turn(base, 1.0)
    assert base.theta > here
    turn(base, 5.0)
    assert base.theta == pytest.approx(here, abs=1e-6)
    assert not base.moving


def test_moveto_wraps_the_heading() -> None:
    base = BaseModel(theta=3.0)
    base.command(1.0)
    turn(base, 4.0)
    assert base.theta == pytest.approx(4.0 - 2 * math.pi, abs=1e-6)


def test_velocity_mode_turns_at_the_clamped_rate_and_times_out() -> None:
    base = BaseModel(semantics="velocity", acceleration=100.0)
    for _ in range(50):  # 1 s of commands at 10 Hz equivalent
        base.command(5.0)
        base.step(DT)
    assert base.angular_velocity == pytest.approx(2.0)
    turned = base.theta
    turn(base, 0.4)
    assert base.angular_velocity == pytest.approx(2.0)  # still within 0.5 s
    turn(base, 0.2)
    assert base.angular_velocity == 0.0
    assert base.theta > turned


def test_non_finite_commands_are_ignored() -> None:
    base = BaseModel()
    assert not base.command(math.nan)
    assert base.counters.ignored_commands == 1
    turn(base, 1.0)
    assert base.theta == 0.0


def test_unknown_semantics_is_refused() -> None:
    with pytest.raises(ValueError, match="semantics"):
        BaseModel(semantics="teleport")


def test_a_goal_that_arrives_late_skips_what_is_past_instead_of_running_late() -> None:
    """A ramp at 1 rad/s planned for t = 0 reaches the model 15 ms late (its offset
    -0.015 s): from then on the head is where the ramp says at each instant, as ros_control
    does with a goal's stamp; started as if on time, it would trail by 15 ms (15 mrad)."""
    ramp = goal(*[(0.02 * k, 0.0, 0.02 * k) for k in range(1, 26)])
    late = HeadModel(yaw=0.015, pitch=0.0)  # where the ramp was when the goal arrived
    late.start(ramp, offset_s=-0.015)
    naive = HeadModel(yaw=0.015, pitch=0.0)
    naive.start(ramp)
    for k in range(1, 20):
        late.step(DT)
        naive.step(DT)
        now = 0.015 + DT * k
        assert late.angles.yaw == pytest.approx(now, abs=1e-9)
    assert naive.angles.yaw < now - 0.01


def test_a_goal_wholly_past_is_refused_as_joint_trajectory_controller_rejects_it() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0)
    check = head.start(goal((0.1, 0.0, 0.3)), offset_s=-0.5)
    assert not check.ok and check.past and "before the current time" in check.reason
    run(head, 0.2)
    assert head.angles.yaw == 0.0
    assert head.counters.past_goals == 1 and head.counters.invalid_goals == 1
