"""Actions: behaviours that take time. RUNNING while under way, and they clean up in
``terminate()`` when preempted (a cancelled head goal, a stopped base).

Nothing here sleeps: each ``update()`` looks at the clock and the ports and returns.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import ClassVar

from py_trees.common import Status

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.blackboard import DEFAULT_NAMESPACE, AttentionStatus, GazeGoal
from attention_bt.commanded import Measured
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, Pose2D, wrap_angle
from attention_bt.model.limits import PEPPER_HEAD, clamp_head
from attention_bt.model.motion import HeadTrajectory
from attention_bt.model.realignment import plan_realignment
from attention_bt.model.smooth_pursuit import pursue
from attention_bt.ports import MoveStatus


def _deg(angle: float) -> str:
    """Whole degrees with a sign, never "-0"."""
    return f"{round(math.degrees(angle)) + 0:+d}"


def describe(angles: HeadAngles) -> str:
    return f"yaw {_deg(angles.yaw)} pitch {_deg(angles.pitch)} deg"


REPLAN_BEFORE_S = 0.2
"""A pursuit is planned anew this long before its plan ends (the ride along the
walker's line, then a stop of about 0.1 s), in case no new face message has replanned
it by then."""

LINE_CHECK_S = 0.5
"""Two pursuit lines that part by more than ``retargetDeadBand`` within this time are
different lines: the pursuit is replanned."""


@dataclass(frozen=True)
class _Line:
    """What a pursuit goal was planned for: at ``stamp``, the aim and its rate (rad/s)."""

    stamp: float
    aim: HeadAngles
    rate: HeadAngles
    smooth: bool = True  # pursued; False: a plain move to the aim (no pursuit fitted)

    def at(self, t: float) -> HeadAngles:
        dt = t - self.stamp
        return HeadAngles(self.aim.yaw + self.rate.yaw * dt, self.aim.pitch + self.rate.pitch * dt)


def _apart(a: HeadAngles, b: HeadAngles) -> float:
    return max(abs(wrap_angle(a.yaw - b.yaw)), abs(a.pitch - b.pitch))


class LookAt(AttentionBehaviour):
    """Moves the head to a target with a minimum-jerk (biological) trajectory.

    The target is fixed (``target``) or read from the ``goal`` key each tick; when it
    moves by more than ``retargetDeadBand`` from the one the head is moving to, a new
    trajectory preempts the old one (at most one a tick, none while it is steady).
    A goal with a ``rate`` (a walker) is pursued instead: the head is planned onto
    the goal's moving line at its speed (:func:`~attention_bt.model.smooth_pursuit.pursue`),
    RUNNING all the while, and replanned when the line changes by more than
    ``retargetDeadBand`` or its ride is about to end.
    RUNNING while the head moves, SUCCESS on arrival (joints within tolerance, or the
    controller reports success), FAILURE if the move fails or times out. With
    ``realign``, an arrival beyond the realignment threshold turns the base while the
    head counter-rotates, and SUCCESS comes when that is done too. Cancels the move in
    ``terminate()`` when preempted, unless ``handover`` names this tick (scanning's
    motion interrupt ends a fixation only for a new target at once): then the move
    runs on, and the next goal retargets it rather than stopping the head dead.

    Every move starts from the head's commanded plan, which one object owns for the
    whole tree (``ports.command``, :class:`~attention_bt.commanded.CommandedHead`): a
    new target adds a minimum-jerk move over the difference to the plan under way
    (:class:`~attention_bt.model.superposition.GazePlan`, the way people correct a
    reach), whichever behaviour sent that plan, so a retarget or a mode switch steps
    neither velocity nor acceleration. After a move that did not succeed, or with the
    head measured off its plan, the move starts from the joint states (position and
    velocity) instead.
    Without fresh joint states (``joints`` None: /joint_states paused or stopped)
    nothing is planned from a position that may be stale: the move under way is
    cancelled and the head holds, RUNNING and saying so, until they return.
    """

    READS = ("goal", "joints", "joint_velocity", "input_ages", "handover", "tick")
    WRITES = ("head_busy",)

    def __init__(
        self,
        config: AttentionConfig,
        name: str = "Look at goal",
        namespace: str = DEFAULT_NAMESPACE,
        target: HeadAngles | None = None,
        realign: bool = True,
    ) -> None:
        super().__init__(name, namespace)
        self.config = config
        self.fixed = target
        self.realign = realign
        self._sent: HeadAngles | None = None
        self._move: int | None = None  # the number the head port gave our last move
        self._trajectory: HeadTrajectory | None = None
        self._sent_at = 0.0
        self._deadline = 0.0
        self._realign_until: float | None = None
        self._realign_text = ""
        self._line: _Line | None = None  # the pursuit under way, if any
        self._plan_end = 0.0

    def initialise(self) -> None:
        self._sent = None
        self._trajectory = None
        self._realign_until = None
        self._line = None

    def _measured(self, joints: HeadAngles) -> Measured:
        """The joint states as the commanded plan is checked against them."""
        now = self.now()
        ages = self.get("input_ages") or {}
        age = ages.get("joints")
        stamp = now - age if isinstance(age, float) and age >= 0.0 else now
        return Measured(joints, stamp, self.get("joint_velocity"))

    def _still_commanded(self) -> bool:
        """The trajectory under way has not reached its end yet (by its own clock)."""
        if self._trajectory is None or self._sent is None:
            return False
        return self.now() - self._sent_at < self._trajectory.duration

    def _hold_without_joints(self) -> Status:
        if self._sent is not None or self._realign_until is not None:
            ours = self.ports.command.cancel(self._move)
            if self._realign_until is not None:
                self.ports.base.stop()
            self._sent = None
            self._trajectory = None
            self._realign_until = None
            if ours:
                self.set("head_busy", False)
            return self.says(
                Status.RUNNING,
                "no fresh /joint_states: move cancelled, the head holds until they return",
            )
        return self.says(
            Status.RUNNING, "no fresh /joint_states: holding (nothing is planned from a stale pose)"
        )

    def _goal(self) -> GazeGoal | None:
        if self.fixed is not None:
            return GazeGoal(self.fixed, self.name)
        goal: GazeGoal | None = self.get("goal")
        return goal

    def update(self) -> Status:
        joints: HeadAngles | None = self.get("joints")
        if joints is None:
            return self._hold_without_joints()
        if self._realign_until is not None:
            return self._realigning()
        goal = self._goal()
        head = self.ports.command
        if goal is None:
            if self._sent is not None and head.status() is MoveStatus.ACTIVE:
                return self.says(Status.RUNNING, "no target now: finishing the last move")
            self._finish()
            return self.says(Status.SUCCESS, "no target: head holds still")
        try:
            target = clamp_head(goal.angles)
        except ValueError:
            return self.says(Status.FAILURE, f"refused a non-finite target from {goal.reason}")
        if goal.rate is not None:
            return self._pursue(goal, target, goal.rate, joints)
        pursued, self._line = self._line is not None, None
        tolerance = self.config.arrival_tolerance
        if (
            self._sent is None
            or pursued
            or _apart(target, self._sent) > self.config.retarget_dead_band
        ):
            if self._sent is None and _apart(joints, target) <= tolerance:
                return self._arrived(joints, f"already at {describe(target)} ({goal.reason})")
            now = self.now()
            start = head.plan(now, self._measured(joints))
            plan = start.retarget(now, target, self.config.peak_head_velocity)
            trajectory = plan.trajectory(now)
            self._move = head.send(plan, trajectory)
            self._sent = target
            self._trajectory = trajectory
            self._sent_at = self.now()
            self._deadline = self._sent_at + trajectory.duration + self.config.head_move_timeout_s
            self.set("head_busy", True)
            fault = f" ({head.why})" if head.rebuilt else ""
            return self.says(
                Status.RUNNING,
                f"moving to {describe(target)} in {trajectory.duration:.2f} s{fault}: "
                f"{goal.reason}",
            )
        state = head.status()
        if state is MoveStatus.FAILED:
            self._finish()
            return self.says(Status.FAILURE, f"head move to {describe(target)} failed")
        if state is MoveStatus.SUCCEEDED or _apart(joints, target) <= tolerance:
            if self.realign and self._still_commanded():
                # realignment plans the counter-rotation from rest: let the move end
                return self.says(Status.RUNNING, f"arriving at {describe(target)}: {goal.reason}")
            return self._arrived(joints, f"arrived at {describe(target)}: {goal.reason}")
        if self.now() > self._deadline:
            head.cancel(self._move)  # ours or not: this move is over either way
            self._finish()
            return self.says(Status.FAILURE, f"head did not reach {describe(target)} in time")
        return self.says(Status.RUNNING, f"moving to {describe(target)}: {goal.reason}")

    def _pursue(
        self, goal: GazeGoal, target: HeadAngles, rate: HeadAngles, joints: HeadAngles
    ) -> Status:
        """Move with a walker: onto their line, at their speed (see the class text)."""
        now = self.now()
        head = self.ports.command
        line = _Line(now, target, rate)
        speed = f"{math.degrees(math.hypot(rate.yaw, rate.pitch)):.0f} deg/s"
        band = self.config.retarget_dead_band
        old = self._line
        if self._sent is not None and old is not None and head.status() is MoveStatus.ACTIVE:
            if old.smooth and now < self._plan_end - REPLAN_BEFORE_S:
                parted = max(_apart(old.at(t), line.at(t)) for t in (now, now + LINE_CHECK_S))
                if parted <= band:
                    return self.says(Status.RUNNING, f"pursuing at {speed}: {goal.reason}")
            elif not old.smooth and _apart(target, self._sent) <= band:
                return self.says(Status.RUNNING, f"moving to them: {goal.reason}")
        start = head.plan(now, self._measured(joints))
        smooth = pursue(start, now, target, rate, self.config.peak_head_velocity)
        # not reachable smoothly (out of range, or too fast to catch): a plain move
        plan = smooth or start.retarget(now, target, self.config.peak_head_velocity)
        self._line = replace(line, smooth=smooth is not None)
        trajectory = plan.trajectory(now)
        self._move = head.send(plan, trajectory)
        self._sent = target
        self._trajectory = trajectory
        self._sent_at = now
        self._plan_end = plan.end
        self._deadline = now + trajectory.duration + self.config.head_move_timeout_s
        self.set("head_busy", True)
        fault = f" ({head.why})" if head.rebuilt else ""
        how = "pursuing" if self._line.smooth else "moving to them"
        return self.says(
            Status.RUNNING,
            f"{how} at {speed} from {describe(target)}{fault}: {goal.reason}",
        )

    def _arrived(self, joints: HeadAngles, message: str) -> Status:
        if self.realign:
            at = self._trajectory.target if self._trajectory is not None else joints
            plan = plan_realignment(
                at,
                self.config.realignment_threshold,
                self.config.base_angular_velocity,
                base_angular_acceleration=self.config.base_angular_acceleration,
                limits=PEPPER_HEAD,
            )
            if plan is not None:
                self.ports.base.rotate(plan.base_rotation)
                self._move = self.ports.command.send_unplanned(plan.head_trajectory)
                self._realign_until = self.now() + plan.duration
                self._realign_text = (
                    f"realigning: base turns {_deg(plan.base_rotation)} deg, head counter-rotates"
                )
                self.set("head_busy", True)
                return self.says(Status.RUNNING, self._realign_text)
        self._finish()
        return self.says(Status.SUCCESS, message)

    def _realigning(self) -> Status:
        assert self._realign_until is not None
        if self.now() < self._realign_until or self.ports.command.status() is MoveStatus.ACTIVE:
            return self.says(Status.RUNNING, self._realign_text)
        self._realign_until = None
        self._finish()
        return self.says(Status.SUCCESS, "realigned head and base")

    def _finish(self) -> None:
        self._sent = None
        self._trajectory = None
        self.set("head_busy", False)

    def terminate(self, new_status: Status) -> None:
        handover = self.get("handover")
        if (
            new_status == Status.INVALID
            and self._sent is not None
            and self._realign_until is None
            and handover is not None
            and handover == self.get("tick")
        ):
            # ended only for a new target at once (raised this tick, never a stale
            # flag of a mode that no longer runs): stopping the head dead and starting
            # again from rest would jolt it; the next goal retargets the move instead
            self.feedback_message = "preempted for a new target: the move runs on"
            return
        if new_status == Status.INVALID and (self._sent is not None or self._realign_until):
            # a newer move (another behaviour's, sent this tick) keeps the head busy
            ours = self.ports.command.cancel(self._move)
            if self._realign_until is not None:
                self.ports.base.stop()
            self._sent = None
            self._realign_until = None
            if ours:
                self.set("head_busy", False)
            self.feedback_message = "preempted: head move cancelled"


class RotateBase(AttentionBehaviour):
    """Turns the base by a relative angle (radians, counter-clockwise positive).

    SUCCESS when the pose shows the turn done and the base at rest (within
    ``TOLERANCE`` of the target and turning less than ``STILL`` over ``STILL_S``, or
    within ``TOLERANCE`` for ``SETTLE_S`` whatever the pose does), or, without a pose,
    after the time the turn takes at the configured rate; FAILURE if the pose does not
    follow in time. Waiting for rest matters to whoever plans from the pose next
    (location aims the head from it): a base still braking 3 degrees short would leave
    that aim off by as much.
    The angle is ``angle``, or what :meth:`turn` returns at ``initialise()`` (a
    subclass overrides it to turn by a planned angle). Stops the base in
    ``terminate()`` when preempted.
    """

    READS: ClassVar[tuple[str, ...]] = ("pose",)

    TOLERANCE = math.radians(3.0)
    STILL = math.radians(0.1)  # turning less than this over STILL_S: at rest
    STILL_S = 0.1  # longer than one pose period at 20 Hz, so a repeated pose is not rest
    SETTLE_S = 1.0  # within TOLERANCE this long: done, even if odometry jitters

    def __init__(
        self,
        config: AttentionConfig,
        angle: float | None = None,
        name: str = "Rotate base",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self.config = config
        self.angle = angle
        self._target = 0.0
        self._start: Pose2D | None = None
        self._started = 0.0
        self._expected = 0.0
        self._active = False
        self._rest: tuple[float, float] | None = None  # (since, turned) while not moving
        self._near_since: float | None = None

    def turn(self) -> float:
        """The relative turn (rad) to make, read when the behaviour starts."""
        return float(self.angle or 0.0)

    def initialise(self) -> None:
        self._target = self.turn()
        self._start = self.get("pose")
        self._started = self.now()
        self._expected = abs(self._target) / self.config.base_angular_velocity
        self._active = False
        self._rest = None
        self._near_since = None
        if abs(self._target) > 1e-6:
            self.ports.base.rotate(self._target)
            self._active = True

    def update(self) -> Status:
        want = f"{math.degrees(self._target):+.0f} deg"
        if not self._active:
            return self.says(Status.SUCCESS, "no base turn needed")
        elapsed = self.now() - self._started
        pose: Pose2D | None = self.get("pose")
        if self._start is not None and pose is not None:
            turned = wrap_angle(pose.theta - self._start.theta)
            now = self.now()
            if self._rest is None or abs(wrap_angle(turned - self._rest[1])) > self.STILL:
                self._rest = (now, turned)
            if abs(wrap_angle(self._target - turned)) <= self.TOLERANCE:
                if self._near_since is None:
                    self._near_since = now
                if now - self._rest[0] >= self.STILL_S or now - self._near_since >= self.SETTLE_S:
                    self._active = False
                    return self.says(Status.SUCCESS, f"base turned {want}")
                return self.says(
                    Status.RUNNING, f"base turned {math.degrees(turned):+.0f} deg, coming to rest"
                )
            if elapsed > 2.0 * self._expected + 2.0:
                self.ports.base.stop()
                self._active = False
                return self.says(
                    Status.FAILURE, f"base turned {math.degrees(turned):+.0f} of {want} in time"
                )
            return self.says(
                Status.RUNNING, f"turning base {want} ({math.degrees(turned):+.0f} so far)"
            )
        if elapsed >= self._expected + 0.5:
            self._active = False
            return self.says(Status.SUCCESS, f"base turn {want} assumed done (no pose)")
        return self.says(Status.RUNNING, f"turning base {want} (no pose: timing it)")

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and self._active:
            self.ports.base.stop()
            self._active = False
            self.feedback_message = "preempted: base stopped"


class Dwell(AttentionBehaviour):
    """Holds for ``seconds`` (RUNNING), then SUCCESS: a fixation, a pause.

    ``seconds`` is a number or a function giving one (a configuration value, read each
    time the dwell starts, so it can be tuned live).
    """

    def __init__(
        self,
        seconds: float | Callable[[], float],
        name: str = "Dwell",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self.seconds = seconds
        self._length = 0.0
        self._until = 0.0

    def initialise(self) -> None:
        self._length = float(self.seconds() if callable(self.seconds) else self.seconds)
        self._until = self.now() + self._length

    def update(self) -> Status:
        left = self._until - self.now()
        if left <= 0.0:
            return self.says(Status.SUCCESS, f"held {self._length:.1f} s")
        return self.says(Status.RUNNING, f"holding, {left:.1f} s left")


class HoldStill(AttentionBehaviour):
    """Issues no command. RUNNING forever (or SUCCESS with ``succeed``), saying why."""

    def __init__(
        self,
        why: str,
        name: str = "Hold still",
        namespace: str = DEFAULT_NAMESPACE,
        succeed: bool = False,
    ) -> None:
        super().__init__(name, namespace)
        self.why = why
        self.result = Status.SUCCESS if succeed else Status.RUNNING

    def update(self) -> Status:
        return self.says(self.result, self.why)


class SetStatus(AttentionBehaviour):
    """Writes the status ``/overtAttention/mode`` will publish. Always SUCCESS."""

    WRITES = ("status",)

    def __init__(
        self, state: str, value: int, name: str | None = None, namespace: str = DEFAULT_NAMESPACE
    ) -> None:
        super().__init__(name or f"Status {state}/{value}", namespace)
        self.status_value = AttentionStatus(state, value)

    def update(self) -> Status:
        self.set("status", self.status_value)
        return self.says(
            Status.SUCCESS, f"status {self.status_value.state}/{self.status_value.value}"
        )


class ClearGoal(AttentionBehaviour):
    """Removes the gaze goal so the head stays where it is. Always SUCCESS."""

    WRITES = ("goal",)

    def __init__(
        self, why: str, name: str = "Clear goal", namespace: str = DEFAULT_NAMESPACE
    ) -> None:
        super().__init__(name, namespace)
        self.why = why

    def update(self) -> Status:
        self.set("goal", None)
        return self.says(Status.SUCCESS, self.why)
