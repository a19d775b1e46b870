"""Moves across mode switches and behaviour instances: one owner of the commanded
plan (``ports.command``), so a new move starts at the speed the head has, and a flag
of a mode that no longer runs changes nothing."""

from __future__ import annotations

import math

from py_trees.common import Status

from attention_bt.behaviours.actions import LookAt
from attention_bt.blackboard import GazeGoal
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles

from .rig import Rig, deg, rad, status_of
from .test_scanning import scanning, spots, still_disc_away_from_the_gaze


def test_a_motion_interrupts_flag_does_not_outlive_scanning() -> None:
    """Scanning ends a fixation for a moving disc (its move runs on, the flag raised);
    the next tick the robot is told to be social, and later to look at a point it
    cannot aim at. The social move under way must be cancelled then, as any preempted
    move is (the stale flag used to skip that cancel: the social move finished in
    location mode and the head stayed "busy")."""
    rig = scanning(spots())
    oid = still_disc_away_from_the_gaze(rig)
    away = -30.0 if rig.world.looking().yaw > 0.0 else 30.0
    rig.world.move_object(oid, away, -9.0, 2.0)
    update = rig.node("Update saliency")
    rig.tick_until(
        lambda: update.status == Status.FAILURE and rig.read("handover") is not None,
        limit=60,
        what="the motion interrupt",
    )
    rig.world.add_person(-40.0 if deg(rig.head().yaw) > 0.0 else 40.0, depth=1.5)
    rig.request("social")
    rig.tick_until(lambda: rig.read("head_busy") is True, limit=40, what="a social move")
    cancels = len(rig.commands("cancel"))
    rig.request("location", 0.0, 0.0, 1.1)  # above the head's pivot: location/3
    rig.tick(3)
    assert rig.status_pair() == ("location", 3)
    assert len(rig.commands("cancel")) == cancels + 1, "the social move was not cancelled"
    assert rig.read("head_busy") is False


def test_a_move_begun_by_another_behaviour_is_retargeted_at_the_speed_it_has() -> None:
    """Seeking sweeps the head (one LookAt per head angle); "Meet the eyes" (another
    LookAt) interrupts when a face looks back: its move starts where the sweep's plan
    is and as fast (it used to start from rest: -89 deg/s commanded, 0 sent)."""
    config = AttentionConfig(seek_head_angles=(rad(-60.0), rad(60.0)), seek_dwell_s=0.5)
    rig = Rig.attention(config)
    rig.request("seeking")
    rig.tick(3)  # the sweep's first move, to -60 deg, is under way
    sends = rig.commands("send")
    assert sends and sends[-1].trajectory is not None
    rig.tick_until(lambda: abs(deg(rig.head().yaw)) > 20.0, limit=40, what="the head turning fast")
    sweep = rig.commands("send")[-1].trajectory
    assert sweep is not None
    now = rig.robot.clock.now()
    commanded = sweep.state_at(now - (sweep.start_time or 0.0))
    assert abs(math.degrees(commanded.velocities[1])) > 50.0
    rig.world.add_person(deg(rig.head().yaw) - 10.0, depth=1.0, mutual_gaze=True)
    before = len(rig.commands("send"))
    rig.tick_until(
        lambda: (
            rig.node("Meet the eyes").status == Status.RUNNING
            and len(rig.commands("send")) > before
        ),
        limit=40,
        what="Meet the eyes",
    )
    meet = rig.commands("send")[-1]
    assert meet.trajectory is not None
    start = meet.trajectory.state_at(0.0)
    # the sweep's plan at that instant: still turning toward -60 deg
    plan_then = sweep.state_at(meet.time - (sweep.start_time or 0.0))
    assert abs(math.degrees(start.velocities[1] - plan_then.velocities[1])) < 5.0, (
        math.degrees(start.velocities[1]),
        math.degrees(plan_then.velocities[1]),
    )


def look_at_rig() -> tuple[Rig, LookAt]:
    rig = Rig()
    look = rig.single(LookAt(AttentionConfig(), realign=False))
    assert isinstance(look, LookAt)
    return rig, look


def first_point_yaw_deg(rig: Rig) -> float:
    trajectory = rig.commands("send")[-1].trajectory
    assert trajectory is not None
    return math.degrees(trajectory.state_at(0.0).positions[1])


def test_a_head_that_ignores_its_goal_gets_the_next_move_from_where_it_is() -> None:
    """The controller accepts the move and does nothing (the world's head stays at 0):
    the plan says 30 deg by now, the joint states 0. The next move starts from the
    joint states, never from the plan the head did not carry out."""
    rig, look = look_at_rig()
    rig.robot.head.frozen = True
    rig.write("goal", GazeGoal(HeadAngles(rad(40.0), 0.0), "a face"))
    rig.tick(6)  # 0.3 s: the plan is well on its way to 40 deg
    assert abs(deg(rig.head().yaw)) < 0.5  # the truth: the head has not moved
    rig.write("goal", GazeGoal(HeadAngles(rad(20.0), 0.0), "another face"))
    rig.tick()
    assert len(rig.commands("send")) == 2
    assert abs(first_point_yaw_deg(rig)) < 2.0, "planned from the plan, not the head"
    # and the live tree says why
    assert "from its plan: planned from the joint states" in look.feedback_message


def test_after_a_rejected_goal_the_next_move_starts_from_the_joint_states() -> None:
    rig, look = look_at_rig()
    rig.write("goal", GazeGoal(HeadAngles(rad(30.0), 0.0), "a face"))
    rig.tick(4)  # under way: about 10 deg out
    reached = deg(rig.head().yaw)
    assert reached > 3.0
    rig.robot.head.fail_next = True  # the next goal is rejected: the head stops there
    rig.write("goal", GazeGoal(HeadAngles(rad(-30.0), 0.0), "a voice"))
    rig.tick(2)  # sent, then refused
    assert status_of(look) == Status.FAILURE
    held = deg(rig.head().yaw)
    assert abs(held - reached) < 5.0  # it stopped about where it was
    rig.write("goal", GazeGoal(HeadAngles(rad(-20.0), 0.0), "the voice again"))
    rig.tick()
    assert len(rig.commands("send")) == 3
    assert abs(first_point_yaw_deg(rig) - held) < 2.0
