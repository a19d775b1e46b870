"""Kinematic model of Pepper's head executing joint trajectories (ROS-free).

What a FollowJointTrajectory action server does with a goal, without the middleware:
validate it (joint names, finite values, increasing times, position limits), then
follow it over its ``time_from_start`` — linear interpolation between points, starting
from where the head is commanded to be when the goal starts (the running goal's
desired position when one preempts another, as ros_control's trajectory controller
splices from its desired state; the joints when idle) — with each joint rate-limited to its
velocity limit (:data:`attention_bt.model.limits.PEPPER_HEAD`: HeadYaw 7.34, HeadPitch 9.23
rad/s). The model never leaves the joint ranges.

Ground truth the model keeps, for the simulator's log:

- ``limit_violations``: goals refused because a position lies outside the range.
- ``velocity_violations``: accepted goals that ask for more than a joint's velocity
  limit (a segment's ``|dq|/dt``, the jump from the commanded start to the first
  point included, or a declared point velocity). Such a goal still runs, rate-limited.
- ``rate_limited_steps``: steps in which the rate limit held a joint back.
- ``invalid_goals``: every refused goal (limits, joint names, shapes, times, NaN).

Angles in radians, time in seconds; HeadYaw positive LEFT, HeadPitch positive DOWN.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from attention_bt.model.geometry import HeadAngles
from attention_bt.model.limits import PEPPER_HEAD, JointLimits
from attention_bt.model.motion import HeadTrajectory

JOINTS: tuple[str, str] = ("HeadYaw", "HeadPitch")
"""The joints the model has, in the order it reports them."""

POSITION_TOLERANCE = 1e-6
"""Radians a goal position may lie beyond a limit (float round-off) and still count."""

VELOCITY_TOLERANCE = 1e-3
"""Relative excess over a velocity limit tolerated before it counts as a violation."""

FINISH_TOLERANCE = 5e-4
"""Radians from a goal's last point at which a lagging joint (τ > 0) counts as there."""

MAX_SUBSTEP_S = 0.005
"""Longest sub-step (s) of the lag's integration inside one :meth:`HeadModel.step`."""


@dataclass(frozen=True)
class TrajectoryPoint:
    """One point of a goal: seconds from the goal's start, positions in goal joint order."""

    time_from_start: float
    positions: tuple[float, ...]
    velocities: tuple[float, ...] = ()


@dataclass(frozen=True)
class TrajectoryGoal:
    """A FollowJointTrajectory goal without the middleware; ``stamp`` its header's
    (clock seconds that its t = 0 stands for; 0: whenever it starts)."""

    joint_names: tuple[str, ...]
    points: tuple[TrajectoryPoint, ...]
    stamp: float = 0.0


@dataclass(frozen=True)
class GoalCheck:
    """Result of :meth:`HeadModel.check`: ``ok`` or why not.

    ``limit_violation``: a position outside the joint range; ``velocity_violation``: the
    goal asks for more speed than a joint has (the goal is still valid).
    """

    ok: bool
    reason: str = ""
    limit_violation: bool = False
    velocity_violation: bool = False


@dataclass
class _Plan:
    """An accepted goal in model form: knots per joint, times from its start."""

    times: list[float]
    yaw: list[float]
    pitch: list[float]
    elapsed: float = 0.0


@dataclass
class HeadCounters:
    """Counts since start (see the module docstring)."""

    goals: int = 0
    succeeded: int = 0
    preempted: int = 0
    invalid_goals: int = 0
    limit_violations: int = 0
    velocity_violations: int = 0
    rate_limited_steps: int = 0
    last_violation: str = ""

    def as_dict(self) -> dict[str, object]:
        return dict(self.__dict__)


@dataclass
class HeadModel:
    """The head's joints, one goal at a time. Not thread-safe: the caller locks.

    ``time_constant_s`` (s): the joints' first-order lag behind the trajectory
    (0: none; see the module docstring).
    """

    limits: JointLimits = PEPPER_HEAD
    yaw: float = 0.0
    pitch: float = -0.2
    yaw_velocity: float = 0.0
    pitch_velocity: float = 0.0
    counters: HeadCounters = field(default_factory=HeadCounters)
    _plan: _Plan | None = None
    time_constant_s: float = 0.0

    def __post_init__(self) -> None:
        tau = self.time_constant_s
        if not (math.isfinite(tau) and tau >= 0.0):
            raise ValueError(f"HeadModel: time_constant_s {tau!r} must be finite and >= 0")
        self.yaw = min(max(self.yaw, self.limits.yaw_min), self.limits.yaw_max)
        self.pitch = min(max(self.pitch, self.limits.pitch_min), self.limits.pitch_max)

    @property
    def angles(self) -> HeadAngles:
        return HeadAngles(self.yaw, self.pitch)

    @property
    def busy(self) -> bool:
        """True while a goal is being executed."""
        return self._plan is not None

    # --- goals ---------------------------------------------------------------------

    def check(self, goal: TrajectoryGoal) -> GoalCheck:
        """Validate ``goal`` against the joints, the ranges and the velocity limits."""
        names = goal.joint_names
        unknown = [n for n in names if n not in JOINTS]
        if unknown or not names:
            return GoalCheck(False, f"unknown joints {unknown} (expected a subset of {JOINTS})")
        if len(set(names)) != len(names):
            return GoalCheck(False, f"joint names repeated: {list(names)}")
        lim = self.limits
        ranges = {
            "HeadYaw": (lim.yaw_min, lim.yaw_max),
            "HeadPitch": (lim.pitch_min, lim.pitch_max),
        }
        vmax = {"HeadYaw": lim.yaw_velocity, "HeadPitch": lim.pitch_velocity}
        start = self.desired()  # where the new goal is spliced on
        current = {"HeadYaw": start.yaw, "HeadPitch": start.pitch}
        previous_t = 0.0
        previous = [current[n] for n in names]
        too_fast: list[str] = []
        for k, point in enumerate(goal.points):
            t = point.time_from_start
            if len(point.positions) != len(names):
                return GoalCheck(
                    False, f"point {k} has {len(point.positions)} positions for {len(names)} joints"
                )
            if point.velocities and len(point.velocities) != len(names):
                return GoalCheck(
                    False,
                    f"point {k} has {len(point.velocities)} velocities for {len(names)} joints",
                )
            values = (t, *point.positions, *point.velocities)
            if not all(math.isfinite(v) for v in values):
                return GoalCheck(False, f"point {k} holds a non-finite value")
            if t < previous_t or (k > 0 and t <= previous_t):
                return GoalCheck(False, f"point {k}: time_from_start {t:g} s does not increase")
            for j, name in enumerate(names):
                q = point.positions[j]
                low, high = ranges[name]
                if not low - POSITION_TOLERANCE <= q <= high + POSITION_TOLERANCE:
                    return GoalCheck(
                        False,
                        f"point {k}: {name} = {q:.4f} rad outside [{low:.4f}, {high:.4f}]",
                        limit_violation=True,
                    )
                limit = vmax[name] * (1.0 + VELOCITY_TOLERANCE)
                dt = t - previous_t
                dq = abs(q - previous[j])
                asked = dq / dt if dt > 0.0 else (math.inf if dq > POSITION_TOLERANCE else 0.0)
                if asked > limit:
                    too_fast.append(f"point {k}: {name} needs {asked:.2f} rad/s > {vmax[name]}")
                if point.velocities and abs(point.velocities[j]) > limit:
                    too_fast.append(
                        f"point {k}: {name} velocity {point.velocities[j]:.2f} rad/s > {vmax[name]}"
                    )
            previous_t = t
            previous = list(point.positions)
        if too_fast:
            return GoalCheck(True, "; ".join(too_fast[:3]), velocity_violation=True)
        return GoalCheck(True)

    def start(self, goal: TrajectoryGoal, offset_s: float = 0.0) -> GoalCheck:
        """Check ``goal`` and, if valid, replace any running goal with it (preemption).

        ``offset_s``: seconds from the model's present (its last step) to the goal's
        t = 0, from its stamp; negative when the goal began before it arrived. As
        ros_control's trajectory controller does, the points already past are skipped
        and the head goes from where it is commanded to be to the first one still
        ahead, so a goal delivered late is not run late. Counts the goal, and any
        limit or velocity violation, in :attr:`counters`.
        """
        if not math.isfinite(offset_s):
            offset_s = 0.0
        check = self.check(goal)
        c = self.counters
        c.goals += 1
        if not check.ok:
            c.invalid_goals += 1
            if check.limit_violation:
                c.limit_violations += 1
                c.last_violation = check.reason
            return check
        if self._plan is not None:
            c.preempted += 1
        if check.velocity_violation:
            c.velocity_violations += 1
            c.last_violation = check.reason
        start = self.desired()
        times = [0.0]
        yaw = [start.yaw]
        pitch = [start.pitch]
        names = goal.joint_names
        for point in goal.points:
            pos = dict(zip(names, point.positions, strict=True))
            at = offset_s + point.time_from_start
            if at <= 0.0 and point is not goal.points[-1]:
                continue  # already past
            times.append(max(at, times[-1] + 1e-3))
            yaw.append(pos.get("HeadYaw", yaw[-1]))
            pitch.append(pos.get("HeadPitch", pitch[-1]))
        self._plan = _Plan(times, yaw, pitch)
        return check

    def stop(self) -> None:
        """Abandon the running goal (cancel or preemption): the head holds where it is."""
        if self._plan is not None:
            self.counters.preempted += 1
        self._plan = None
        self.yaw_velocity = self.pitch_velocity = 0.0

    # --- time ------------------------------------------------------------------------

    def desired(self) -> HeadAngles:
        """Where the running goal wants the joints now (the current angles if idle)."""
        plan = self._plan
        if plan is None:
            return self.angles
        return HeadAngles(
            _interp(plan.elapsed, plan.times, plan.yaw),
            _interp(plan.elapsed, plan.times, plan.pitch),
        )

    def step(self, dt: float) -> bool:
        """Advance ``dt`` seconds; True if the running goal finished during this step.

        A goal finishes when its time is over and both joints are at its last point
        (within :data:`FINISH_TOLERANCE` when the joints lag).
        """
        if not (math.isfinite(dt) and dt >= 0.0):
            raise ValueError(f"HeadModel.step: dt {dt!r} must be finite and >= 0")
        plan = self._plan
        if plan is None:
            self.yaw_velocity = self.pitch_velocity = 0.0
            return False
        if self.time_constant_s > 0.0:
            return self._step_lagged(plan, dt)
        plan.elapsed += dt
        want = self.desired()
        lim = self.limits
        new_yaw, held_yaw = _approach(self.yaw, want.yaw, lim.yaw_velocity * dt)
        new_pitch, held_pitch = _approach(self.pitch, want.pitch, lim.pitch_velocity * dt)
        new_yaw = min(max(new_yaw, lim.yaw_min), lim.yaw_max)
        new_pitch = min(max(new_pitch, lim.pitch_min), lim.pitch_max)
        if held_yaw or held_pitch:
            self.counters.rate_limited_steps += 1
        if dt > 0.0:
            self.yaw_velocity = (new_yaw - self.yaw) / dt
            self.pitch_velocity = (new_pitch - self.pitch) / dt
        self.yaw, self.pitch = new_yaw, new_pitch
        end_yaw, end_pitch = plan.yaw[-1], plan.pitch[-1]
        if (
            plan.elapsed >= plan.times[-1]
            and abs(self.yaw - end_yaw) <= POSITION_TOLERANCE
            and abs(self.pitch - end_pitch) <= POSITION_TOLERANCE
        ):
            return self._finished()
        return False

    def _finished(self) -> bool:
        self._plan = None
        self.counters.succeeded += 1
        self.yaw_velocity = self.pitch_velocity = 0.0
        return True

    def _step_lagged(self, plan: _Plan, dt: float) -> bool:
        """One step of the first-order lag (τ > 0), in sub-steps; see :meth:`step`."""
        lim = self.limits
        tau = self.time_constant_s
        yaw0, pitch0 = self.yaw, self.pitch
        if dt > 0.0:
            n = max(1, math.ceil(dt / MAX_SUBSTEP_S - 1e-9))
            h = dt / n
            decay = math.exp(-h / tau)
            held = False
            before = self.desired()
            for _ in range(n):
                plan.elapsed += h
                after = self.desired()
                yaw, held_yaw = _lagged(
                    self.yaw, before.yaw, after.yaw, h, tau, decay, lim.yaw_velocity * h
                )
                pitch, held_pitch = _lagged(
                    self.pitch, before.pitch, after.pitch, h, tau, decay, lim.pitch_velocity * h
                )
                self.yaw = min(max(yaw, lim.yaw_min), lim.yaw_max)
                self.pitch = min(max(pitch, lim.pitch_min), lim.pitch_max)
                held = held or held_yaw or held_pitch
                before = after
            if held:
                self.counters.rate_limited_steps += 1
        end_yaw, end_pitch = plan.yaw[-1], plan.pitch[-1]
        if (
            plan.elapsed >= plan.times[-1]
            and abs(self.yaw - end_yaw) <= FINISH_TOLERANCE
            and abs(self.pitch - end_pitch) <= FINISH_TOLERANCE
            # the last nudge onto the point must keep within the velocity limits
            and abs(end_yaw - yaw0) <= lim.yaw_velocity * dt
            and abs(end_pitch - pitch0) <= lim.pitch_velocity * dt
        ):
            self.yaw, self.pitch = end_yaw, end_pitch
            return self._finished()
        if dt > 0.0:
            self.yaw_velocity = (self.yaw - yaw0) / dt
            self.pitch_velocity = (self.pitch - pitch0) / dt
        return False


def _interp(t: float, times: Sequence[float], values: Sequence[float]) -> float:
    if t <= times[0]:
        return values[0]
    for k in range(1, len(times)):
        if t <= times[k]:
            t0, t1 = times[k - 1], times[k]
            if t1 <= t0:
                return values[k]
            f = (t - t0) / (t1 - t0)
            return values[k - 1] + f * (values[k] - values[k - 1])
    return values[-1]


def _approach(current: float, target: float, max_step: float) -> tuple[float, bool]:
    """Move toward ``target`` by at most ``max_step``; True if the limit held it back."""
    delta = target - current
    if abs(delta) <= max_step + 1e-12:
        return target, False
    return current + math.copysign(max_step, delta), True


def _lagged(
    q0: float, d0: float, d1: float, h: float, tau: float, decay: float, max_step: float
) -> tuple[float, bool]:
    """A first-order lag (time constant ``tau``) from ``q0`` over ``h`` seconds while the
    desired position moves linearly from ``d0`` to ``d1``, exactly; then at most
    ``max_step`` from ``q0`` (True if that held it back)."""
    v = (d1 - d0) / h
    target = d1 - v * tau + (q0 - d0 + v * tau) * decay
    return _approach(q0, target, max_step)


def goal_from_trajectory(trajectory: HeadTrajectory) -> TrajectoryGoal:
    """What the controller's FollowJointTrajectory goal carries, in model form."""
    points = tuple(
        TrajectoryPoint(
            time_from_start=float(t),
            positions=tuple(float(q) for q in trajectory.positions[k]),
            velocities=tuple(float(v) for v in trajectory.velocities[k]),
        )
        for k, t in enumerate(trajectory.times)
    )
    return TrajectoryGoal(tuple(trajectory.joint_names), points)
