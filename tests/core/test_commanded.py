"""The commanded plan's owner against a head that lags, one that ignores its goal and
one whose goal fails: the simulator's head model is the truth, the port a recorder."""

from __future__ import annotations

import math

from attention_bt.commanded import TRACKING_TOLERANCE, CommandedHead, Measured
from attention_bt.model.geometry import HeadAngles
from attention_bt.model.motion import HeadTrajectory
from attention_bt.model.superposition import GazePlan
from attention_bt.ports import MoveStatus
from attention_bt.sim.head import HeadModel, goal_from_trajectory

PEAK = math.radians(200.0)
STEP = 0.02  # joint states at 50 Hz


class ModelPort:
    """A head port on the simulator's head model (``time_constant_s`` its lag)."""

    def __init__(self, time_constant_s: float, frozen: bool = False) -> None:
        self.model = HeadModel(yaw=0.0, pitch=-0.2, time_constant_s=time_constant_s)
        self.frozen = frozen
        self.state = MoveStatus.IDLE
        self.moves = 0

    def send(self, trajectory: HeadTrajectory) -> int:
        self.moves += 1
        check = self.model.start(goal_from_trajectory(trajectory))
        self.state = MoveStatus.ACTIVE if check.ok else MoveStatus.FAILED
        return self.moves

    def cancel(self, move: int | None = None) -> bool:
        self.model.stop()
        self.state = MoveStatus.IDLE
        return True

    def status(self) -> MoveStatus:
        return self.state

    def step(self) -> None:
        if not self.frozen and self.model.step(STEP):
            self.state = MoveStatus.SUCCEEDED


def sent(port: ModelPort, yaw_deg: float) -> tuple[CommandedHead, GazePlan]:
    """A move from rest at yaw 0 to ``yaw_deg``, sent at time 0 through the owner."""
    command = CommandedHead(port)
    start = GazePlan.at(HeadAngles(0.0, -0.2))
    plan = start.retarget(0.0, HeadAngles(math.radians(yaw_deg), -0.2), PEAK)
    command.send(plan, plan.trajectory(0.0))
    return command, plan


def measured(port: ModelPort, t: float) -> Measured:
    return Measured(HeadAngles(port.model.yaw, port.model.pitch), t)


def test_a_head_that_lags_40_ms_at_200_deg_s_keeps_its_plan() -> None:
    port = ModelPort(time_constant_s=0.04)
    command, plan = sent(port, 100.0)
    worst = 0.0
    for k in range(1, math.ceil(plan.end / STEP)):  # every joint state before the end
        port.step()
        t = k * STEP
        expected = plan.state(t).angles
        worst = max(worst, abs(expected.yaw - port.model.yaw))
        assert command.plan(t, measured(port, t)) is plan, command.why
    assert math.radians(4.0) < worst < TRACKING_TOLERANCE  # it does trail, within bounds


def test_a_head_that_ignores_its_goal_is_planned_from_where_it_is_once_12_deg_behind() -> None:
    port = ModelPort(time_constant_s=0.0, frozen=True)
    command, plan = sent(port, 100.0)
    t = 0.0
    while command.plan(t, measured(port, t)) is plan:
        t += STEP
        assert t < plan.end
    # the first joint state after the commanded yaw passed 12 deg (the head still at 0)
    assert plan.state(t).angles.yaw > TRACKING_TOLERANCE
    assert plan.state(t - STEP).angles.yaw <= TRACKING_TOLERANCE
    again = command.plan(t, measured(port, t))
    assert abs(again.state(t).angles.yaw) < 1e-9  # from the joints: still at 0


def test_after_a_failed_move_the_plan_is_the_head_as_measured_moving_as_it_moves() -> None:
    port = ModelPort(time_constant_s=0.0)
    command, plan = sent(port, 60.0)
    port.state = MoveStatus.FAILED  # the server aborted it
    head = Measured(HeadAngles(math.radians(20.0), -0.2), 0.1, HeadAngles(math.radians(150.0), 0.0))
    rebuilt = command.plan(0.1, head)
    state = rebuilt.state(0.1)
    assert abs(math.degrees(state.angles.yaw) - 20.0) < 1e-6
    assert abs(math.degrees(state.velocities[1]) - 150.0) < 1e-6  # at the speed it has
    assert command.rebuilt and "failed" in command.why


def test_a_head_that_follows_far_behind_keeps_its_plan() -> None:
    """A 100 ms lag trails 20 deg at 200 deg/s, beyond the tolerance; but the head turns
    as fast as its plan (its controller's desired state is the plan): replanning from
    the joints would step that desired state back by 20 deg."""
    port = ModelPort(time_constant_s=0.1)
    command, plan = sent(port, 100.0)
    worst = 0.0
    for k in range(1, math.ceil(plan.end / STEP)):
        port.step()
        t = k * STEP
        worst = max(worst, abs(plan.state(t).angles.yaw - port.model.yaw))
        moving = HeadAngles(port.model.yaw_velocity, port.model.pitch_velocity)
        head = Measured(HeadAngles(port.model.yaw, port.model.pitch), t, moving)
        assert command.plan(t, head) is plan, command.why
    assert worst > TRACKING_TOLERANCE
