"""Kinematic model of Pepper's head executing joint trajectories (ROS-free).

What a FollowJointTrajectory action server does with a goal, without the middleware:
validate it (joint names, finite values, increasing times, position limits), then
replace the running trajectory with it by ros_control's joint_trajectory_controller's
rules (``init_joint_trajectory.h``, ``initJointTrajectory``; the ROS wiki's
"UnderstandingTrajectoryReplacement"):

- the goal's trajectory starts at its ``header.stamp`` (0: now);
- its points whose time (start + ``time_from_start``) is at or before now are dropped;
  if all are, the goal is refused (JTC rejects it) and the running trajectory goes on;
- the running (desired) trajectory is kept up to the new one's start (now, or a stamp
  in the future) and replaced there;
- a bridge segment goes from the desired state then (position AND velocity, sampled
  from the running trajectory; the joints at rest when idle) to the first kept point;
- a segment is a cubic (Hermite) spline when both its ends give velocities, linear
  otherwise (JTC's quintic segments with accelerations are not modelled); the bridge's
  start always has the desired velocity, so it is cubic when the point gives one;
- a joint the goal does not name keeps its running trajectory.

Each joint is rate-limited to its velocity limit
(:data:`attention_bt.model.limits.PEPPER_HEAD`: HeadYaw 7.34, HeadPitch 9.23 rad/s) and
may lag (``time_constant_s``). The model never leaves the joint ranges.

Ground truth the model keeps, for the simulator's log:

- ``limit_violations``: goals refused because a position lies outside the range.
- ``velocity_violations``: accepted goals that ask for more than a joint's velocity
  limit (a segment's ``|dq|/dt``, the jump from the commanded start to the first
  point included, or a declared point velocity). Such a goal still runs, rate-limited.
- ``rate_limited_steps``: steps in which the rate limit held a joint back.
- ``invalid_goals``: every refused goal (limits, joint names, shapes, times, NaN, all
  points in the past).
- ``past_goals``: goals refused because every point was at or before now;
  ``dropped_points``: points of accepted goals dropped for being in the past.
- ``stale_start_goals``: goals whose first kept point, when the goal takes effect, is
  more than :data:`STALE_START_RAD` from the head's MEASURED position on some joint and
  would need more than that joint's velocity limit to reach in the time the goal gives
  (a goal planned from where the head is not; the node's ``fault_plan_from_stale``).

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

STALE_START_RAD = 0.05
"""Radians between a goal's first kept point and the measured joint beyond which the
goal may count as planned from a stale position (``stale_start_goals``)."""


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
    past: bool = False
    """Every point lies at or before now: JTC rejects such a goal and keeps the running
    trajectory (the model does too)."""


@dataclass(frozen=True)
class _Segment:
    """One joint's motion from ``t0`` to ``t1`` (s, plan time): linear from ``q0`` to
    ``q1``, or a cubic Hermite spline with end velocities ``v0``, ``v1`` when both are
    given (JTC's segment order rule)."""

    t0: float
    t1: float
    q0: float
    q1: float
    v0: float | None = None
    v1: float | None = None

    @property
    def cubic(self) -> bool:
        return self.v0 is not None and self.v1 is not None

    def sample(self, t: float) -> tuple[float, float]:
        """Position and velocity at ``t`` (clamped to the segment)."""
        d = self.t1 - self.t0
        if d <= 0.0 or t >= self.t1:
            return self.q1, (self.v1 if self.cubic and self.v1 is not None else 0.0)
        if t <= self.t0:
            return self.q0, (self.v0 if self.cubic and self.v0 is not None else self._slope)
        if self.v0 is None or self.v1 is None:
            return self.q0 + (t - self.t0) * self._slope, self._slope
        s = (t - self.t0) / d
        s2, s3 = s * s, s * s * s
        q = (
            (2 * s3 - 3 * s2 + 1) * self.q0
            + (s3 - 2 * s2 + s) * d * self.v0
            + (-2 * s3 + 3 * s2) * self.q1
            + (s3 - s2) * d * self.v1
        )
        v = (
            (6 * s2 - 6 * s) * (self.q0 - self.q1) / d
            + (3 * s2 - 4 * s + 1) * self.v0
            + (3 * s2 - 2 * s) * self.v1
        )
        return q, v

    @property
    def _slope(self) -> float:
        d = self.t1 - self.t0
        return (self.q1 - self.q0) / d if d > 0.0 else 0.0

    def cut(self, a: float, b: float, shift: float) -> _Segment:
        """The same motion restricted to ``[a, b]``, its times moved by ``-shift``."""
        qa, va = self.sample(a)
        qb, vb = self.sample(b)
        if not self.cubic:
            return _Segment(a - shift, b - shift, qa, qb)
        return _Segment(a - shift, b - shift, qa, qb, va, vb)


@dataclass
class _JointPlan:
    """One joint's trajectory: segments in time order, held at the last end after."""

    segments: list[_Segment]
    hold: float

    @property
    def end_time(self) -> float:
        return self.segments[-1].t1 if self.segments else 0.0

    @property
    def end(self) -> float:
        return self.segments[-1].q1 if self.segments else self.hold

    def sample(self, t: float) -> tuple[float, float]:
        for seg in self.segments:
            if t <= seg.t1:
                return seg.sample(t)
        return self.end, 0.0

    def kept_until(self, now: float, until: float) -> list[_Segment]:
        """The segments between plan times ``now`` and ``until``, cut there and moved
        to start at 0 (JTC keeps the running trajectory up to the new one's start)."""
        kept = [
            seg.cut(max(seg.t0, now), min(seg.t1, until), now)
            for seg in self.segments
            if seg.t1 > now and seg.t0 < until
        ]
        covered = kept[-1].t1 if kept else 0.0
        if covered < until - now:  # the old trajectory ended: it holds its last point
            q = self.sample(until)[0]
            kept.append(_Segment(covered, until - now, q, q))
        return kept


@dataclass(frozen=True)
class _StaleCheck:
    """A goal's first kept point, to compare with the measured joints at ``at``."""

    at: float
    targets: tuple[tuple[str, float], ...]
    arrive: float


@dataclass
class _Plan:
    """The trajectory the head follows: one :class:`_JointPlan` per joint, plan times
    from when it was built (``elapsed`` since)."""

    joints: dict[str, _JointPlan]
    elapsed: float = 0.0
    stale_check: _StaleCheck | None = None

    @property
    def end_time(self) -> float:
        return max(j.end_time for j in self.joints.values())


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
    past_goals: int = 0
    dropped_points: int = 0
    stale_start_goals: int = 0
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
        """Check ``goal`` and, if valid, replace the running trajectory with it by
        joint_trajectory_controller's rules (see the module docstring).

        ``offset_s``: seconds from the model's present (its last step) to the goal's
        t = 0, from its stamp: negative when the goal began before it arrived (its
        points already past are dropped, so a goal delivered late is not run late),
        positive for a stamp in the future (the running trajectory goes on until then).
        A goal with every point at or before now is refused (``past``) and the running
        trajectory goes on. Counts the goal, and any violation, in :attr:`counters`.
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
        kept = tuple(p for p in goal.points if offset_s + p.time_from_start > 0.0)
        if goal.points and not kept:
            c.invalid_goals += 1
            c.past_goals += 1
            ago = -(offset_s + goal.points[-1].time_from_start)
            reason = (
                f"dropping all {len(goal.points)} trajectory point(s), as they occur "
                f"before the current time (the last {ago:.3f} s ago)"
            )
            return GoalCheck(False, reason, past=True)
        if self._plan is not None:
            c.preempted += 1
        if check.velocity_violation:
            c.velocity_violations += 1
            c.last_violation = check.reason
        c.dropped_points += len(goal.points) - len(kept)
        self._plan = self._replaced(goal.joint_names, kept, offset_s)
        self._check_stale(0.0)
        return check

    def ignore(self, goal: TrajectoryGoal, offset_s: float = 0.0) -> None:
        """A controller that takes ``goal`` and does nothing with it: the joints hold
        where they are until the goal's end time, when :meth:`step` reports it finished
        (the controller's "succeeded"). Not counted in :attr:`counters`."""
        if not math.isfinite(offset_s):
            offset_s = 0.0
        last = goal.points[-1].time_from_start if goal.points else 0.0
        end = max(0.0, offset_s + last) if math.isfinite(last) else 0.0
        here = {"HeadYaw": self.yaw, "HeadPitch": self.pitch}
        self._plan = _Plan({n: _JointPlan([_Segment(0.0, end, q, q)], q) for n, q in here.items()})
        self.yaw_velocity = self.pitch_velocity = 0.0

    def _running(self) -> tuple[dict[str, _JointPlan], float]:
        """The running trajectory per joint and the plan time now (a hold at the joints
        when idle, as JTC holds its position)."""
        if self._plan is not None:
            return self._plan.joints, self._plan.elapsed
        here = {"HeadYaw": self.yaw, "HeadPitch": self.pitch}
        return {n: _JointPlan([], q) for n, q in here.items()}, 0.0

    def _replaced(
        self, names: Sequence[str], kept: Sequence[TrajectoryPoint], offset_s: float
    ) -> _Plan:
        """The running trajectory kept up to the new one's start, a bridge from its
        desired state then to the first kept point, then the kept points."""
        running, now = self._running()
        begin = max(offset_s, 0.0)  # plan time (from now) at which the new one takes over
        joints: dict[str, _JointPlan] = {}
        targets: list[tuple[str, float]] = []
        for name in JOINTS:
            old = running[name]
            if name not in names:  # not in the goal: its running trajectory goes on
                rest = [seg.cut(max(seg.t0, now), seg.t1, now) for seg in old.segments]
                joints[name] = _JointPlan([seg for seg in rest if seg.t1 > 0.0], old.end)
                continue
            k = list(names).index(name)
            segments = old.kept_until(now, now + begin) if begin > 0.0 else []
            q_start, v_start = old.sample(now + begin)
            first = kept[0]
            v_first = first.velocities[k] if first.velocities else None
            segments.append(
                _Segment(
                    begin,
                    offset_s + first.time_from_start,
                    q_start,
                    first.positions[k],
                    v_start if v_first is not None else None,
                    v_first,
                )
            )
            for a, b in zip(kept, kept[1:], strict=False):
                va = a.velocities[k] if a.velocities else None
                vb = b.velocities[k] if b.velocities else None
                both = va is not None and vb is not None
                segments.append(
                    _Segment(
                        offset_s + a.time_from_start,
                        offset_s + b.time_from_start,
                        a.positions[k],
                        b.positions[k],
                        va if both else None,
                        vb if both else None,
                    )
                )
            joints[name] = _JointPlan(segments, kept[-1].positions[k])
            targets.append((name, first.positions[k]))
        arrive = offset_s + kept[0].time_from_start
        return _Plan(joints, 0.0, _StaleCheck(begin, tuple(targets), arrive))

    def _check_stale(self, dt: float) -> None:
        """Count the plan's goal in ``stale_start_goals`` if it takes effect within the
        next ``dt`` s and its first point is out of reach of the measured joints."""
        plan = self._plan
        if plan is None or plan.stale_check is None or plan.elapsed + dt < plan.stale_check.at:
            return
        check, plan.stale_check = plan.stale_check, None
        given = check.arrive - check.at
        here = {"HeadYaw": self.yaw, "HeadPitch": self.pitch}
        vmax = {"HeadYaw": self.limits.yaw_velocity, "HeadPitch": self.limits.pitch_velocity}
        for name, target in check.targets:
            gap = abs(target - here[name])
            if gap > STALE_START_RAD and gap > vmax[name] * max(given, 0.0):
                self.counters.stale_start_goals += 1
                return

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
            plan.joints["HeadYaw"].sample(plan.elapsed)[0],
            plan.joints["HeadPitch"].sample(plan.elapsed)[0],
        )

    def desired_velocity(self) -> HeadAngles:
        """The running goal's desired joint velocities now (rad/s; 0 if idle)."""
        plan = self._plan
        if plan is None:
            return HeadAngles(0.0, 0.0)
        return HeadAngles(
            plan.joints["HeadYaw"].sample(plan.elapsed)[1],
            plan.joints["HeadPitch"].sample(plan.elapsed)[1],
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
        self._check_stale(dt)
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
        end_yaw, end_pitch = plan.joints["HeadYaw"].end, plan.joints["HeadPitch"].end
        if (
            plan.elapsed >= plan.end_time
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
        end_yaw, end_pitch = plan.joints["HeadYaw"].end, plan.joints["HeadPitch"].end
        if (
            plan.elapsed >= plan.end_time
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
