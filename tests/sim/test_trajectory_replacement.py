"""The simulated head replaces a running trajectory as ros_control's
joint_trajectory_controller does (init_joint_trajectory.h; ROS wiki
"joint_trajectory_controller/UnderstandingTrajectoryReplacement"): the new trajectory
starts at its stamp, its points at or before now are dropped, the running one is kept
until the new one starts, and a bridge goes from the desired position and velocity then
to the first kept point. Expected values are the trajectories' own formulas."""

from __future__ import annotations

import pytest

from attention_bt.sim.head import HeadModel, TrajectoryGoal, TrajectoryPoint

DT = 0.01
YAW_ONLY = ("HeadYaw",)


def ramp(speed: float = 1.0, seconds: float = 1.0) -> TrajectoryGoal:
    """HeadYaw from 0 at ``speed`` rad/s for ``seconds`` (points every 0.1 s, no velocities)."""
    n = round(seconds / 0.1)
    points = tuple(TrajectoryPoint(0.1 * k, (speed * 0.1 * k,)) for k in range(1, n + 1))
    return TrajectoryGoal(YAW_ONLY, points)


def to(yaw: float, at: float, velocity: float | None = None) -> TrajectoryGoal:
    velocities = () if velocity is None else (velocity,)
    return TrajectoryGoal(YAW_ONLY, (TrajectoryPoint(at, (yaw,), velocities),))


def advance(head: HeadModel, seconds: float) -> None:
    for _ in range(round(seconds / DT)):
        head.step(DT)


def on_ramp() -> HeadModel:
    """A head 0.3 s into a 1 rad/s ramp of HeadYaw (desired 0.3 rad, 1 rad/s)."""
    head = HeadModel(yaw=0.0, pitch=0.0)
    assert head.start(ramp()).ok
    advance(head, 0.3)
    assert head.desired().yaw == pytest.approx(0.3)
    return head


def test_a_goal_stamped_in_the_future_leaves_the_head_on_the_old_trajectory_until_then() -> None:
    head = on_ramp()
    assert head.start(to(-0.2, 0.5), offset_s=0.4).ok  # takes over at 0.7 s, arrives at 1.2 s
    for k in range(1, 40):  # 0.31 ... 0.69 s: still the ramp, yaw = t
        head.step(DT)
        assert head.desired().yaw == pytest.approx(0.3 + k * DT, abs=1e-9)
    head.step(DT)
    advance(head, 0.25)  # halfway along the (linear) bridge from 0.7 rad to -0.2 rad
    assert head.desired().yaw == pytest.approx((0.7 + -0.2) / 2.0, abs=1e-9)


def test_points_already_past_are_dropped_and_the_head_goes_to_the_first_one_ahead() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0)
    late = TrajectoryGoal(
        YAW_ONLY, tuple(TrajectoryPoint(t, (q,)) for t, q in ((0.1, 0.4), (0.2, 0.5), (0.4, 0.1)))
    )
    assert head.start(late, offset_s=-0.25).ok  # the goal began 0.25 s ago
    assert head.counters.dropped_points == 2
    advance(head, 0.1)  # the bridge: from 0 (where it is) to 0.1 rad at 0.15 s from now
    assert head.desired().yaw == pytest.approx(0.1 * 0.1 / 0.15, abs=1e-9)
    assert max(abs(head.desired().yaw), abs(head.angles.yaw)) < 0.1  # never went to 0.4/0.5


def test_a_point_exactly_now_is_dropped_like_one_in_the_past() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0)
    g = TrajectoryGoal(YAW_ONLY, (TrajectoryPoint(0.0, (0.3,)), TrajectoryPoint(0.5, (0.5,))))
    assert head.start(g).ok
    assert head.counters.dropped_points == 1
    advance(head, 0.25)
    assert head.desired().yaw == pytest.approx(0.25, abs=1e-9)  # 0 -> 0.5 rad, not via 0.3


def test_a_goal_wholly_in_the_past_is_refused_and_the_old_trajectory_goes_on() -> None:
    head = on_ramp()
    check = head.start(to(-0.5, 0.1), offset_s=-0.2)
    assert not check.ok and check.past
    advance(head, 0.2)
    assert head.desired().yaw == pytest.approx(0.5, abs=1e-9)  # the ramp, undisturbed
    assert head.counters.preempted == 0


def test_the_bridge_starts_from_the_desired_velocity_when_the_point_gives_one() -> None:
    head = on_ramp()  # desired: 0.3 rad moving at 1 rad/s
    assert head.start(to(0.5, 0.4, velocity=0.0)).ok
    assert head.desired_velocity().yaw == pytest.approx(1.0)
    advance(head, 0.1)
    s, d = 0.1 / 0.4, 0.4  # cubic Hermite from (0.3, 1 rad/s) to (0.5, 0) over 0.4 s
    want = (
        (2 * s**3 - 3 * s**2 + 1) * 0.3
        + (s**3 - 2 * s**2 + s) * d * 1.0
        + (-2 * s**3 + 3 * s**2) * 0.5
    )
    assert head.desired().yaw == pytest.approx(want, abs=1e-9)
    advance(head, 0.3)
    assert head.desired().yaw == pytest.approx(0.5, abs=1e-9)
    assert head.desired_velocity().yaw == pytest.approx(0.0, abs=1e-9)


def test_without_a_velocity_at_the_point_the_bridge_is_linear() -> None:
    head = on_ramp()
    assert head.start(to(0.5, 0.4)).ok
    advance(head, 0.1)
    assert head.desired().yaw == pytest.approx(0.3 + 0.2 * 0.25, abs=1e-9)


def test_a_joint_the_goal_does_not_name_keeps_its_running_trajectory() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0)
    both = TrajectoryGoal(
        ("HeadYaw", "HeadPitch"), (TrajectoryPoint(1.0, (0.0, 0.4)),)
    )  # pitch 0 -> 0.4 rad over 1 s
    assert head.start(both).ok
    advance(head, 0.5)
    assert head.start(to(0.2, 0.2)).ok
    advance(head, 0.25)
    assert head.desired().pitch == pytest.approx(0.4 * 0.75, abs=1e-9)


# --- goals planned from where the head is not -----------------------------------------------


def test_a_goal_whose_first_point_is_out_of_reach_of_the_measured_head_is_stale() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0)
    head.start(to(0.5, 0.02))  # 0.5 rad in 20 ms needs 25 rad/s: HeadYaw has 7.34
    assert head.counters.stale_start_goals == 1
    head.start(to(0.5, 0.5))  # 1 rad/s: within reach
    head.start(to(0.04, 0.001))  # out of reach in time, but within 0.05 rad
    assert head.counters.stale_start_goals == 1


def test_a_future_goal_is_judged_against_the_head_where_it_is_when_it_takes_effect() -> None:
    head = HeadModel(yaw=0.0, pitch=0.0)
    head.start(ramp())  # reaches 0.5 rad at 0.5 s
    head.start(to(0.5, 0.01), offset_s=0.5)  # 10 ms after it takes over: fine from 0.5 rad
    assert head.counters.stale_start_goals == 0
    advance(head, 0.6)
    assert head.counters.stale_start_goals == 0
    head.start(to(-0.5, 0.01), offset_s=0.2)  # 1 rad away when it takes over
    advance(head, 0.1)
    assert head.counters.stale_start_goals == 0  # not yet in effect
    advance(head, 0.15)
    assert head.counters.stale_start_goals == 1


# --- a controller that ignores its goals ----------------------------------------------------


def test_an_ignored_goal_finishes_on_time_and_the_head_does_not_move() -> None:
    head = HeadModel(yaw=0.1, pitch=0.0)
    head.ignore(to(0.8, 0.3))
    finished = [head.step(DT) for _ in range(40)]
    assert finished.index(True) == pytest.approx(29, abs=1)  # after 0.3 s
    assert head.angles.yaw == 0.1 and head.angles.pitch == 0.0
