"""Head/base realignment: turn the base under a gaze that stays where it is.

One concept (D5.3 sections 2.4 and 3.10): when the head is turned further than a
threshold from the body, the base rotates by the head's yaw while the head counter-
rotates to 0, so that the gaze direction in the world does not move::

    base_angle(t) + head_yaw(t) = gaze.yaw          for every t in [0, duration]

Conventions: angles in radians; base rotation counter-clockwise positive (REP 103),
the same sense as HeadYaw (positive turns LEFT), so a head turned left (yaw > 0) is
realigned by turning the base left by the same angle. Pitch is held throughout.

The base profile is constant angular velocity by default, as specified; NAOqi ramps
the base with MaxAccTheta (0.75 rad/s^2 by default), which makes a 50° turn at
1 rad/s last about 2.1 s instead of 0.87 s. Give ``base_angular_acceleration`` to plan
a trapezoidal (or triangular) profile matching the robot's, so that the counter-
rotation follows the base that actually moves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from attention_bt.model.geometry import HeadAngles
from attention_bt.model.limits import PEPPER_HEAD, JointLimits, clamp_head
from attention_bt.model.motion import JOINT_NAMES, HeadTrajectory, sample_times


def _check_profile(velocity: float, acceleration: float | None) -> None:
    if not (math.isfinite(velocity) and velocity > 0.0):
        raise ValueError(f"base angular velocity {velocity!r} must be finite and > 0 rad/s")
    if acceleration is not None and not (math.isfinite(acceleration) and acceleration > 0.0):
        raise ValueError(
            f"base angular acceleration {acceleration!r} must be finite and > 0 rad/s^2"
        )


def base_rotation_time(angle: float, velocity: float, acceleration: float | None = None) -> float:
    """Seconds the base takes to turn by ``angle`` (rad) at ``velocity`` (rad/s).

    With ``acceleration`` (rad/s^2) the profile ramps up and down (trapezoid, or a
    triangle if the turn is too short to reach ``velocity``); without, it is constant.
    """
    _check_profile(velocity, acceleration)
    theta = abs(angle)
    if acceleration is None:
        return theta / velocity
    if theta >= velocity**2 / acceleration:
        return theta / velocity + velocity / acceleration
    return 2.0 * math.sqrt(theta / acceleration)


def base_rotation_profile(
    angle: float, velocity: float, acceleration: float | None, t: float
) -> tuple[float, float, float]:
    """Angle turned (rad), angular velocity and acceleration of the base at time ``t``.

    Signed like ``angle``; ``t`` is clamped to [0, :func:`base_rotation_time`].
    """
    total = base_rotation_time(angle, velocity, acceleration)
    sign = 1.0 if angle >= 0.0 else -1.0
    theta = abs(angle)
    tc = min(max(t, 0.0), total)
    if tc >= total:
        return angle, 0.0, 0.0
    if acceleration is None:
        return sign * velocity * tc, sign * velocity, 0.0
    ramp = min(velocity / acceleration, total / 2.0)
    top = acceleration * ramp  # the peak velocity reached
    if tc < ramp:
        s, v, a = 0.5 * acceleration * tc**2, acceleration * tc, acceleration
    elif tc <= total - ramp:
        s, v, a = 0.5 * acceleration * ramp**2 + top * (tc - ramp), top, 0.0
    else:
        rest = total - tc
        s, v, a = theta - 0.5 * acceleration * rest**2, acceleration * rest, -acceleration
    return sign * s, sign * v, sign * a


@dataclass(frozen=True)
class RealignmentPlan:
    """A base rotation and the head counter-rotation that keeps the gaze still.

    ``base_rotation``: radians, CCW positive, relative to the base's current heading.
    ``head_trajectory``: HeadYaw from the gaze yaw to 0, HeadPitch held, timed with the
    base. ``duration``: seconds, the same for both. ``base_angular_velocity`` (rad/s)
    and ``base_angular_acceleration`` (rad/s^2, None for constant velocity) are the
    base profile the plan assumes; :meth:`base_angle_at` evaluates it.
    """

    base_rotation: float
    head_trajectory: HeadTrajectory
    duration: float
    base_angular_velocity: float
    base_angular_acceleration: float | None = None

    def base_angle_at(self, t: float) -> float:
        """How far (rad, signed) the base has turned at time ``t`` of the plan."""
        angle, _, _ = base_rotation_profile(
            self.base_rotation, self.base_angular_velocity, self.base_angular_acceleration, t
        )
        return angle


def needs_realignment(head_yaw: float, threshold: float) -> bool:
    """True if the head is turned further than ``threshold`` (rad) from the body."""
    if not (math.isfinite(head_yaw) and math.isfinite(threshold)):
        raise ValueError(
            f"needs_realignment: head_yaw={head_yaw!r}, threshold={threshold!r} must be finite"
        )
    return abs(head_yaw) > threshold


def plan_realignment(
    gaze: HeadAngles,
    threshold: float,
    base_angular_velocity: float,
    rate_hz: float = 50.0,
    *,
    base_angular_acceleration: float | None = None,
    limits: JointLimits = PEPPER_HEAD,
) -> RealignmentPlan | None:
    """The realignment for a head at ``gaze`` (joint angles), or None if |yaw| <= threshold.

    The base turns by ``gaze.yaw``; the head yaw goes from ``gaze.yaw`` to 0 following
    the base exactly (samples at ``k / rate_hz`` plus one at the end of the rotation);
    pitch is held. ``gaze`` is clamped to ``limits`` (ValueError if non-finite). A
    base faster than the HeadYaw velocity limit cannot be counter-rotated: ValueError.
    """
    head = clamp_head(gaze, limits)
    if not (math.isfinite(threshold) and threshold >= 0.0):
        raise ValueError(f"plan_realignment: threshold {threshold!r} must be finite and >= 0")
    _check_profile(base_angular_velocity, base_angular_acceleration)
    if base_angular_velocity > limits.yaw_velocity:
        raise ValueError(
            f"plan_realignment: base angular velocity {base_angular_velocity} rad/s exceeds "
            f"the HeadYaw limit {limits.yaw_velocity} rad/s: the head cannot counter-rotate"
        )
    if not needs_realignment(head.yaw, threshold):
        return None

    rotation = head.yaw
    duration = base_rotation_time(rotation, base_angular_velocity, base_angular_acceleration)
    times = sample_times(duration, rate_hz)
    n = times.shape[0]
    positions = np.empty((n, 2))
    velocities = np.empty((n, 2))
    accelerations = np.empty((n, 2))
    pitch_col, yaw_col = JOINT_NAMES.index("HeadPitch"), JOINT_NAMES.index("HeadYaw")
    for i, t in enumerate(times):
        turned, omega, alpha = base_rotation_profile(
            rotation, base_angular_velocity, base_angular_acceleration, float(t)
        )
        positions[i, yaw_col] = rotation - turned
        velocities[i, yaw_col] = -omega
        accelerations[i, yaw_col] = -alpha
    positions[:, pitch_col] = head.pitch
    velocities[:, pitch_col] = 0.0
    accelerations[:, pitch_col] = 0.0
    positions[-1, yaw_col] = 0.0  # ends aligned and at rest, with the base
    velocities[-1, yaw_col] = 0.0
    accelerations[-1, yaw_col] = 0.0
    trajectory = HeadTrajectory(
        joint_names=JOINT_NAMES,
        start=head,
        times=times,
        positions=positions,
        velocities=velocities,
        accelerations=accelerations,
    )
    return RealignmentPlan(
        base_rotation=rotation,
        head_trajectory=trajectory,
        duration=trajectory.duration,
        base_angular_velocity=base_angular_velocity,
        base_angular_acceleration=base_angular_acceleration,
    )
