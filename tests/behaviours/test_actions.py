"""Actions take time: RUNNING while under way, a result with its reason, clean-up when
preempted. LookAt, RotateBase and Dwell, each on its own on the fake robot."""

from __future__ import annotations

import math

import pytest
from py_trees.common import Status

from attention_bt.behaviours.actions import Dwell, LookAt, RotateBase
from attention_bt.blackboard import GazeGoal
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles
from attention_bt.model.limits import PEPPER_HEAD, within_limits
from attention_bt.model.motion import minimum_jerk
from attention_bt.ports import MoveStatus
from attention_bt.sim.fakes import CENTRE

from .rig import Rig, deg, rad, sent_targets, status_of

CONFIG = AttentionConfig()
TOLERANCE = CONFIG.arrival_tolerance


def goal(yaw_deg: float, pitch_deg: float = 0.0, why: str = "test goal") -> GazeGoal:
    return GazeGoal(HeadAngles(rad(yaw_deg), rad(pitch_deg)), why)


def look_at_rig(realign: bool = False) -> tuple[Rig, LookAt]:
    rig = Rig()
    look = rig.single(LookAt(CONFIG, realign=realign))
    assert isinstance(look, LookAt)
    return rig, look


# ----------------------------------------------------------------------------------
# LookAt
# ----------------------------------------------------------------------------------


def test_look_at_runs_while_the_head_moves_and_succeeds_on_arrival() -> None:
    rig, look = look_at_rig()
    rig.write("goal", goal(30.0, 10.0))
    rig.tick()
    assert look.status == Status.RUNNING
    assert look.feedback_message.startswith("moving to yaw +30 pitch +10 deg in ")
    assert look.feedback_message.endswith(": test goal")
    assert rig.read("head_busy") is True
    ticks = rig.tick_until(lambda: look.status != Status.RUNNING, limit=100)
    assert status_of(look) == Status.SUCCESS
    assert look.feedback_message == "arrived at yaw +30 pitch +10 deg: test goal"
    assert rig.read("head_busy") is False
    duration = rig.commands("send")[0].trajectory.duration  # type: ignore[union-attr]
    assert ticks <= math.ceil(duration / 0.05) + 1
    # arrived: within the tolerance (the last few hundredths of a degree still to go)
    assert rig.head().yaw == pytest.approx(rad(30.0), abs=TOLERANCE)
    assert rig.head().pitch == pytest.approx(rad(10.0), abs=TOLERANCE)
    rig.tick(10)
    assert rig.head().yaw == pytest.approx(rad(30.0))
    assert rig.head().pitch == pytest.approx(rad(10.0))


def test_look_at_sends_a_single_goal_while_the_target_is_steady() -> None:
    rig, look = look_at_rig()
    rig.write("goal", goal(-25.0))
    rig.tick(60)  # three seconds of the same goal: moving, arrived, holding
    assert len(rig.commands("send")) == 1
    assert rig.commands() == rig.commands("send")
    assert look.status == Status.SUCCESS
    assert look.feedback_message == "already at yaw -25 pitch +0 deg (test goal)"


DEAD_BAND = deg(CONFIG.retarget_dead_band)


def test_look_at_ignores_a_goal_that_jitters_within_the_dead_band() -> None:
    rig, look = look_at_rig()
    rig.write("goal", goal(20.0))
    for k in range(12):  # a detector's jitter, every tick, while the head moves
        rig.tick()
        rig.write("goal", goal(20.0 + (0.9 if k % 2 else -0.9) * DEAD_BAND))
    assert len(rig.commands("send")) == 1
    assert look.status in (Status.RUNNING, Status.SUCCESS)


def test_look_at_replans_once_for_a_shift_beyond_the_dead_band() -> None:
    rig, look = look_at_rig()
    rig.write("goal", goal(20.0))
    rig.tick(3)
    rig.write("goal", goal(20.0 + 1.5 * DEAD_BAND))
    rig.tick(10)  # the same shifted target, ten ticks long
    assert len(rig.commands("send")) == 2


def test_look_at_sends_at_most_one_goal_a_tick_for_a_target_moving_every_tick() -> None:
    rig, look = look_at_rig()
    times = []
    for k in range(40):
        rig.write("goal", goal(-20.0 + 1.5 * k))  # 1.5 deg a tick, 30 deg/s
        rig.tick()
    times = [c.time for c in rig.commands("send")]
    assert len(times) == len(set(times)), "two goals in one tick"
    assert len(times) >= 20, "it follows the target"


def test_look_at_retargets_when_the_goal_moves_beyond_the_tolerance() -> None:
    rig, look = look_at_rig()
    rig.write("goal", goal(20.0))
    rig.tick(2)
    rig.write("goal", goal(-20.0, why="the person moved"))
    rig.tick()
    sends = rig.commands("send")
    assert len(sends) == 2
    assert sent_targets(rig)[1].yaw == pytest.approx(rad(-20.0))
    second = sends[1].trajectory
    assert second is not None
    assert second.start.yaw > 0.0  # it starts where the head was, mid-way to +20
    assert look.status == Status.RUNNING
    assert look.feedback_message.endswith("the person moved")
    rig.tick_until(lambda: look.status == Status.SUCCESS, limit=100)
    assert rig.head().yaw == pytest.approx(rad(-20.0), abs=TOLERANCE)


def test_look_at_holds_without_fresh_joint_states_and_plans_nothing() -> None:
    rig, look = look_at_rig()
    rig.robot.sensors.publish_joints = False  # the last reading ages past the timeout
    rig.tick(int(CONFIG.joint_state_timeout_s / 0.05) + 1)
    rig.write("goal", goal(30.0))
    rig.tick()
    assert look.status == Status.RUNNING
    assert look.feedback_message == (
        "no fresh /joint_states: holding (nothing is planned from a stale pose)"
    )
    assert rig.log == []


def test_look_at_cancels_a_move_when_joint_states_stop_and_resumes_when_they_return() -> None:
    rig, look = look_at_rig()
    rig.write("goal", goal(60.0))
    rig.tick(3)  # mid-move
    assert [c.kind for c in rig.log] == ["send"]
    rig.robot.sensors.publish_joints = False
    stopped = rig.robot.clock.now()
    rig.tick_until(lambda: bool(rig.commands("cancel")), limit=20, what="a cancel")
    # cancelled once the last reading is older than the timeout (and within a tick)
    waited = rig.robot.clock.now() - stopped
    assert waited <= CONFIG.joint_state_timeout_s + 0.1
    assert look.feedback_message.startswith("no fresh /joint_states: move cancelled")
    held = rig.head()
    rig.tick(20)
    assert rig.head() == held and len(rig.log) == 2  # nothing more while they are gone
    rig.robot.sensors.publish_joints = True
    back = rig.robot.clock.now()
    rig.tick_until(lambda: len(rig.commands("send")) == 2, limit=20, what="a new move")
    assert rig.robot.clock.now() - back <= 0.5
    [_, resumed] = rig.commands("send")
    assert resumed.trajectory is not None
    assert resumed.trajectory.start == pytest.approx(held)  # from where the head really is


def test_look_at_fails_when_the_head_controller_rejects_the_move() -> None:
    rig, look = look_at_rig()
    rig.robot.head.fail_next = True
    rig.write("goal", goal(30.0))
    rig.tick()
    assert look.status == Status.RUNNING
    rig.tick()
    assert status_of(look) == Status.FAILURE
    assert look.feedback_message == "head move to yaw +30 pitch +0 deg failed"
    assert rig.read("head_busy") is False


def test_look_at_times_out_and_cancels_when_the_head_does_not_move() -> None:
    rig, look = look_at_rig()
    rig.robot.head.frozen = True
    rig.write("goal", goal(30.0))
    rig.tick()
    duration = rig.commands("send")[0].trajectory.duration  # type: ignore[union-attr]
    rig.tick_until(lambda: look.status != Status.RUNNING, limit=400)
    assert look.status == Status.FAILURE
    assert look.feedback_message == "head did not reach yaw +30 pitch +0 deg in time"
    [cancel] = rig.commands("cancel")
    assert cancel.time > duration + CONFIG.head_move_timeout_s
    assert cancel.time <= duration + CONFIG.head_move_timeout_s + 0.05 + 1e-9


def test_look_at_cancels_the_move_when_preempted() -> None:
    rig, look = look_at_rig()
    rig.write("goal", goal(40.0))
    rig.tick(3)
    assert look.status == Status.RUNNING
    now = rig.robot.clock.now()
    look.stop(Status.INVALID)  # what a parent does when another branch takes over
    [cancel] = rig.commands("cancel")
    assert cancel.time == now
    assert look.feedback_message == "preempted: head move cancelled"
    assert rig.read("head_busy") is False
    assert 0.0 < rig.head().yaw < rad(40.0)  # stopped mid-way
    rig.robot.clock.advance(2.0)
    assert 0.0 < rig.head().yaw < rad(40.0)


def test_look_at_does_not_cancel_after_it_has_arrived() -> None:
    rig, look = look_at_rig()
    rig.write("goal", goal(10.0))
    rig.tick_until(lambda: look.status == Status.SUCCESS, limit=100)
    look.stop(Status.INVALID)
    assert rig.commands("cancel") == []


def test_look_at_never_sends_a_target_outside_the_joint_limits() -> None:
    rig, look = look_at_rig(realign=True)
    rig.write("goal", goal(170.0, 80.0, why="beyond every limit"))
    rig.tick_until(lambda: look.status == Status.SUCCESS, limit=400)
    sends = rig.commands("send")
    assert sends, "it should still look as far as it can"
    assert sent_targets(rig)[0] == HeadAngles(PEPPER_HEAD.yaw_max, PEPPER_HEAD.pitch_max)
    for command in sends:
        trajectory = command.trajectory
        assert trajectory is not None
        for pitch, yaw in trajectory.positions:
            assert within_limits(HeadAngles(float(yaw), float(pitch)))


def test_look_at_refuses_a_non_finite_goal() -> None:
    rig, look = look_at_rig()
    rig.write("goal", GazeGoal(HeadAngles(math.nan, 0.0), "a broken selector"))
    rig.tick()
    assert look.status == Status.FAILURE
    assert look.feedback_message == "refused a non-finite target from a broken selector"
    assert rig.log == []


def test_look_at_holds_still_without_a_goal() -> None:
    rig, look = look_at_rig()
    rig.write("goal", None)
    rig.tick(5)
    assert look.status == Status.SUCCESS
    assert look.feedback_message == "no target: head holds still"
    assert rig.log == []


def test_look_at_realigns_base_and_head_when_arriving_beyond_the_threshold() -> None:
    rig, look = look_at_rig(realign=True)
    rig.write("goal", goal(70.0, why="a face far left"))
    rig.tick_until(lambda: rig.commands("rotate") != [], limit=100)
    assert look.status == Status.RUNNING
    assert look.feedback_message == "realigning: base turns +70 deg, head counter-rotates"
    [rotate] = rig.commands("rotate")
    assert rotate.angle == pytest.approx(rad(70.0), abs=TOLERANCE)
    kinds = [c.kind for c in rig.log]
    assert kinds == ["send", "rotate", "send"]  # the move, then base + counter-rotation
    rig.tick_until(lambda: look.status != Status.RUNNING, limit=100)
    assert status_of(look) == Status.SUCCESS
    assert look.feedback_message == "realigned head and base"
    assert rig.head().yaw == pytest.approx(0.0, abs=1e-9)
    assert rig.robot.base.theta() == pytest.approx(rotate.angle)


def test_realignment_keeps_the_camera_within_2_degrees_of_the_target_throughout() -> None:
    """While the base turns 70 deg under it, the head counter-rotates: the camera's
    direction in the room (base heading + head yaw) stays within 2 deg of the target's,
    tick by tick, from the base's first command to the end."""
    rig, look = look_at_rig(realign=True)
    rig.write("goal", goal(70.0, why="a face far left"))
    rig.tick_until(lambda: rig.commands("rotate") != [], limit=100)
    off = []
    while look.status == Status.RUNNING:
        rig.tick()
        off.append(abs(deg(rig.robot.base.theta() + rig.head().yaw) - 70.0))
        assert len(off) < 200, "the realignment did not end"
    turned = deg(rig.robot.base.theta())
    assert turned == pytest.approx(70.0, abs=0.5), "the base did not turn"
    assert max(off) <= 2.0, f"the camera strayed {max(off):.2f} deg off the target"


def test_look_at_does_not_realign_within_the_threshold() -> None:
    rig, look = look_at_rig(realign=True)
    rig.write("goal", goal(40.0))
    rig.tick_until(lambda: look.status == Status.SUCCESS, limit=100)
    assert rig.commands("rotate") == []
    assert look.feedback_message == "arrived at yaw +40 pitch +0 deg: test goal"


# ----------------------------------------------------------------------------------
# RotateBase
# ----------------------------------------------------------------------------------


def test_rotate_base_succeeds_when_the_pose_shows_the_turn() -> None:
    rig = Rig()
    turn = rig.single(RotateBase(CONFIG, rad(90.0)))
    rig.tick()
    assert turn.status == Status.RUNNING
    assert turn.feedback_message == "turning base +90 deg (+0 so far)"
    [rotate] = rig.commands("rotate")
    assert rotate.angle == pytest.approx(rad(90.0))
    ticks = rig.tick_until(lambda: turn.status != Status.RUNNING, limit=200)
    assert status_of(turn) == Status.SUCCESS
    assert turn.feedback_message == "base turned +90 deg"
    # a trapezoid: up to 1 rad/s at 0.75 rad/s^2, cruise, brake (NAOqi's defaults)
    v, a = CONFIG.base_angular_velocity, CONFIG.base_angular_acceleration
    assert ticks * 0.05 == pytest.approx(math.pi / 2 / v + v / a, abs=0.15)
    assert len(rig.commands("rotate")) == 1


def test_rotate_base_waits_for_the_base_to_come_to_rest() -> None:
    # a slow base (0.5 rad/s) spends two ticks within the 3 deg tolerance: the turn
    # is done only once it stops, so a plan made from the pose next is not off by them
    rig = Rig()
    rig.robot.base.model.max_velocity = 0.5
    turn = rig.single(RotateBase(CONFIG, rad(20.0)))
    rig.tick_until(lambda: turn.feedback_message.endswith("coming to rest"), limit=200)
    assert turn.status == Status.RUNNING
    assert deg(rig.robot.base.theta()) == pytest.approx(20.0, abs=3.0)
    assert deg(rig.robot.base.theta()) < 20.0 - 1e-6  # still turning
    rig.tick_until(lambda: turn.status != Status.RUNNING, limit=200)
    assert status_of(turn) == Status.SUCCESS
    assert turn.feedback_message == "base turned +20 deg"
    assert deg(rig.robot.base.theta()) == pytest.approx(20.0, abs=1e-9)


def test_rotate_base_without_a_pose_is_timed() -> None:
    rig = Rig()
    rig.robot.sensors.publish_pose = False
    turn = rig.single(RotateBase(CONFIG, rad(-90.0)))
    rig.tick()
    assert turn.feedback_message == "turning base -90 deg (no pose: timing it)"
    rig.tick_until(lambda: turn.status != Status.RUNNING, limit=200)
    assert turn.status == Status.SUCCESS
    assert turn.feedback_message == "base turn -90 deg assumed done (no pose)"
    expected = math.pi / 2 / CONFIG.base_angular_velocity + 0.5
    assert rig.history[-1].time == pytest.approx(expected, abs=0.05 + 1e-9)


def test_rotate_base_fails_when_the_base_does_not_follow() -> None:
    rig = Rig()
    rig.robot.base.blocked = True  # the wheels do not turn
    turn = rig.single(RotateBase(CONFIG, rad(90.0)))
    rig.tick_until(lambda: turn.status != Status.RUNNING, limit=400)
    assert turn.status == Status.FAILURE
    assert turn.feedback_message == "base turned +0 of +90 deg in time"
    assert [c.kind for c in rig.log] == ["rotate", "stop"]


def test_rotate_base_stops_the_base_when_preempted() -> None:
    rig = Rig()
    turn = rig.single(RotateBase(CONFIG, rad(90.0)))
    rig.tick(5)
    now = rig.robot.clock.now()
    turn.stop(Status.INVALID)
    assert [(c.kind, c.time) for c in rig.log] == [("rotate", 0.0), ("stop", now)]
    assert turn.feedback_message == "preempted: base stopped"
    heading = rig.robot.base.theta()
    rig.robot.clock.advance(3.0)  # it brakes (at most 1 rad/s at 0.75 rad/s^2) and rests
    rested = rig.robot.base.theta()
    assert abs(rested - heading) < 1.0**2 / (2 * 0.75)
    rig.robot.clock.advance(1.0)
    assert rig.robot.base.theta() == rested


def test_rotate_base_by_nothing_succeeds_at_once() -> None:
    rig = Rig()
    turn = rig.single(RotateBase(CONFIG, 0.0))
    rig.tick()
    assert turn.status == Status.SUCCESS
    assert turn.feedback_message == "no base turn needed"
    assert rig.log == []


# ----------------------------------------------------------------------------------
# Dwell
# ----------------------------------------------------------------------------------


def test_dwell_holds_for_its_time_then_succeeds() -> None:
    rig = Rig()
    dwell = rig.single(Dwell(1.0, name="Fixate"), inputs=False)
    rig.tick()
    assert dwell.status == Status.RUNNING
    assert dwell.feedback_message == "holding, 1.0 s left"
    rig.tick_until(lambda: dwell.status != Status.RUNNING, limit=100)
    assert status_of(dwell) == Status.SUCCESS
    assert dwell.feedback_message == "held 1.0 s"
    assert 1.0 - 1e-9 <= rig.history[-1].time <= 1.05 + 1e-9
    assert rig.log == []


def test_look_at_preempted_for_a_new_target_lets_the_move_run_and_retargets_it() -> None:
    # scanning's motion interrupt: the fixation ends only to choose again at once
    rig, look = look_at_rig()
    rig.write("goal", goal(40.0))
    rig.tick(3)
    assert look.status == Status.RUNNING
    rig.write("handover", rig.read("tick"))  # raised on this tick
    look.stop(Status.INVALID)
    assert rig.commands("cancel") == []
    assert look.feedback_message == "preempted for a new target: the move runs on"
    before = rig.head().yaw
    rig.robot.clock.advance(0.05)
    assert rig.head().yaw > before, "the head goes on moving"
    rig.write("handover", None)
    rig.write("goal", goal(20.0))
    rig.tick()
    first, second = rig.commands("send")
    assert second.trajectory is not None
    start = second.trajectory.state_at(0.0)
    assert math.degrees(start.velocities[1]) > 20.0, "retargeted in motion, not from rest"
    rig.tick_until(lambda: look.status != Status.RUNNING, limit=400)
    assert status_of(look) == Status.SUCCESS
    assert abs(math.degrees(rig.head().yaw) - 20.0) < 1.0


def test_a_behaviour_cancels_only_its_own_move() -> None:
    """Two behaviours share the head: one preempted in the same tick that another sends
    a move (a selector switching branches) must not cancel the newer move."""
    rig = Rig()
    head = rig.robot.head
    first = head.send(minimum_jerk(CENTRE, HeadAngles(rad(30.0), 0.0), CONFIG.peak_head_velocity))
    second = head.send(minimum_jerk(CENTRE, HeadAngles(rad(-30.0), 0.0), CONFIG.peak_head_velocity))
    assert second == first + 1
    head.cancel(first)  # too late: not the move under way any more
    assert head.status() is MoveStatus.ACTIVE
    head.cancel(second)
    assert head.status() is MoveStatus.IDLE
