"""Kinematic model of Pepper's base turning on the spot (ROS-free).

Two meanings of the Twist's ``angular.z``, as the node's configuration has them:

- ``moveto`` (ALMotion moveTo, ``/pepper_dcm/cmd_moveto`` on the robot): a relative
  rotation in radians. The base turns by it with a trapezoidal profile (peak
  ``max_velocity`` 1.0 rad/s, acceleration ``acceleration`` 0.75 rad/s², NAOqi's
  MaxVelTheta / MaxAccTheta defaults). A new command replaces the rest of the old one,
  measured from where the base is when it arrives.
- ``velocity`` (``/cmd_vel``): a turn rate in rad/s, clamped to ``velocity_limit``
  (2.0 rad/s), reaching it with the same acceleration; it falls to 0 after
  ``timeout`` (0.5 s) without a command.

Linear components are not simulated (the attention controller only turns the base).
Angles in radians, CCW positive; time in seconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from attention_bt.model.geometry import Pose2D, wrap_angle

SEMANTICS = ("moveto", "velocity")

SETTLE_ANGLE = 1e-4
"""Radians from a moveto target at which the base counts as arrived."""


@dataclass
class BaseCounters:
    commands: int = 0
    ignored_commands: int = 0
    turned_rad: float = 0.0

    def as_dict(self) -> dict[str, object]:
        return {
            "commands": self.commands,
            "ignored_commands": self.ignored_commands,
            "turned_deg": round(math.degrees(self.turned_rad), 3),
        }


@dataclass
class BaseModel:
    """The base's pose and turn rate. Not thread-safe: the caller locks."""

    x: float = 0.0
    y: float = 0.0
    theta: float = 0.0
    semantics: str = "moveto"
    max_velocity: float = 1.0
    acceleration: float = 0.75
    velocity_limit: float = 2.0
    timeout: float = 0.5
    angular_velocity: float = 0.0
    counters: BaseCounters = field(default_factory=BaseCounters)
    _remaining: float = 0.0
    _commanded_rate: float = 0.0
    _since_command: float = math.inf

    def __post_init__(self) -> None:
        if self.semantics not in SEMANTICS:
            raise ValueError(f"BaseModel: semantics {self.semantics!r} not in {SEMANTICS}")
        for name in ("max_velocity", "acceleration", "velocity_limit", "timeout"):
            value = getattr(self, name)
            if not value > 0.0:
                raise ValueError(f"BaseModel: {name} = {value!r} must be > 0")
        self.theta = wrap_angle(self.theta)

    @classmethod
    def at(cls, pose: Pose2D, semantics: str = "moveto") -> BaseModel:
        return cls(x=pose.x, y=pose.y, theta=pose.theta, semantics=semantics)

    @property
    def pose(self) -> Pose2D:
        return Pose2D(self.x, self.y, self.theta)

    @property
    def remaining(self) -> float:
        """Radians still to turn for the current moveto (0 in velocity mode)."""
        return self._remaining

    @property
    def moving(self) -> bool:
        return self.angular_velocity != 0.0 or self._remaining != 0.0

    def command(self, angular_z: float) -> bool:
        """A Twist's ``angular.z`` arrived; False (and ignored) if it is not finite."""
        if not math.isfinite(angular_z):
            self.counters.ignored_commands += 1
            return False
        self.counters.commands += 1
        if self.semantics == "moveto":
            self._remaining = angular_z
        else:
            self._commanded_rate = max(-self.velocity_limit, min(self.velocity_limit, angular_z))
            self._since_command = 0.0
        return True

    def step(self, dt: float) -> None:
        """Advance ``dt`` seconds."""
        if not (math.isfinite(dt) and dt >= 0.0):
            raise ValueError(f"BaseModel.step: dt {dt!r} must be finite and >= 0")
        if dt == 0.0:
            return
        step = self._step_moveto if self.semantics == "moveto" else self._step_velocity
        turned = step(dt)
        self.theta = wrap_angle(self.theta + turned)
        self.counters.turned_rad += abs(turned)

    def _step_velocity(self, dt: float) -> float:
        self._since_command += dt
        target = self._commanded_rate if self._since_command <= self.timeout else 0.0
        v0 = self.angular_velocity
        dv = self.acceleration * dt
        v1 = target if abs(target - v0) <= dv else v0 + math.copysign(dv, target - v0)
        self.angular_velocity = v1
        return 0.5 * (v0 + v1) * dt

    def _step_moveto(self, dt: float) -> float:
        rem = self._remaining
        v0 = self.angular_velocity
        if rem == 0.0 and v0 == 0.0:
            return 0.0
        dv = self.acceleration * dt
        sign = 1.0 if rem > 0.0 or (rem == 0.0 and v0 < 0.0) else -1.0
        dist = abs(rem)
        u0 = sign * v0  # speed toward the target (negative: moving away)
        # Fastest u1 this step from which the base still stops within the rest:
        # (u0 + u1) dt / 2 + u1^2 / (2 a) <= dist  (trapezoidal steps brake exactly).
        a_, b_, c_ = 0.5 / self.acceleration, 0.5 * dt, 0.5 * u0 * dt - dist
        disc = b_ * b_ - 4.0 * a_ * c_
        stoppable = (-b_ + math.sqrt(disc)) / (2.0 * a_) if disc >= 0.0 else 0.0
        u1 = min(self.max_velocity, stoppable, u0 + dv)
        u1 = max(u1, u0 - dv)
        turned = 0.5 * (u0 + u1) * dt
        if u1 <= 2.0 * dv and (turned >= dist or dist - turned <= SETTLE_ANGLE):
            turned, u1 = dist, 0.0  # arrived: stop exactly on the target
        # (arriving too fast, after a shorter command replaced a longer one, the base
        # overshoots, brakes and comes back: the sign of the rest flips)
        self._remaining = sign * (dist - turned)
        if abs(self._remaining) <= 1e-12 and u1 == 0.0:
            self._remaining = 0.0
        self.angular_velocity = sign * u1
        return sign * turned
