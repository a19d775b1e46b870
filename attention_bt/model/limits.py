"""Joint limits of the head and the one gate every commanded head angle passes.

One concept: what the head joints can do. Angles in radians, velocities in rad/s.
HeadYaw positive turns LEFT, HeadPitch positive looks DOWN. Figures from the
pepper_description URDF (see ``figures.md``): HeadYaw +-2.0857 rad, 7.34 rad/s;
HeadPitch -0.7069 (up) ... +0.6371 (down) rad, 9.23 rad/s.

:func:`clamp_head` refuses non-finite input with ValueError: callers reject NaN at the
boundary, and nothing non-finite ever leaves the core.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from attention_bt.model.geometry import HeadAngles


@dataclass(frozen=True)
class JointLimits:
    """Position range (rad) and velocity limit (rad/s) of HeadYaw and HeadPitch."""

    yaw_min: float
    yaw_max: float
    pitch_min: float
    pitch_max: float
    yaw_velocity: float
    pitch_velocity: float

    def __post_init__(self) -> None:
        values = {
            "yaw_min": self.yaw_min,
            "yaw_max": self.yaw_max,
            "pitch_min": self.pitch_min,
            "pitch_max": self.pitch_max,
            "yaw_velocity": self.yaw_velocity,
            "pitch_velocity": self.pitch_velocity,
        }
        for name, value in values.items():
            if not math.isfinite(value):
                raise ValueError(f"JointLimits: {name} = {value!r} is not finite")
        if not self.yaw_min < self.yaw_max:
            raise ValueError(f"JointLimits: yaw_min {self.yaw_min} >= yaw_max {self.yaw_max}")
        if not self.pitch_min < self.pitch_max:
            raise ValueError(
                f"JointLimits: pitch_min {self.pitch_min} >= pitch_max {self.pitch_max}"
            )
        if self.yaw_velocity <= 0.0 or self.pitch_velocity <= 0.0:
            raise ValueError("JointLimits: velocity limits must be > 0")


PEPPER_HEAD = JointLimits(
    yaw_min=-2.0857,
    yaw_max=2.0857,
    pitch_min=-0.7069,
    pitch_max=0.6371,
    yaw_velocity=7.34,
    pitch_velocity=9.23,
)
"""Pepper 1.8 head, from the pepper_description URDF."""


def clamp_head(angles: HeadAngles, limits: JointLimits = PEPPER_HEAD) -> HeadAngles:
    """``angles`` with each joint clamped into its range; ValueError if not finite."""
    if not (math.isfinite(angles.yaw) and math.isfinite(angles.pitch)):
        raise ValueError(
            f"clamp_head: head angles yaw={angles.yaw!r}, pitch={angles.pitch!r} are not finite"
        )
    return HeadAngles(
        yaw=min(max(angles.yaw, limits.yaw_min), limits.yaw_max),
        pitch=min(max(angles.pitch, limits.pitch_min), limits.pitch_max),
    )


def within_limits(
    angles: HeadAngles, limits: JointLimits = PEPPER_HEAD, tolerance: float = 0.0
) -> bool:
    """True if both joints are finite and inside their ranges (widened by ``tolerance``)."""
    if not (math.isfinite(angles.yaw) and math.isfinite(angles.pitch)):
        return False
    return (
        limits.yaw_min - tolerance <= angles.yaw <= limits.yaw_max + tolerance
        and limits.pitch_min - tolerance <= angles.pitch <= limits.pitch_max + tolerance
    )
