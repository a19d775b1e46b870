"""Location (D5.3 sections 3.7 and 4.4): look at a point in the world.

The point (metres, world frame of ``/robotLocalization/pose``) comes with the mode
request. Inverse kinematics gives the head angles that put the camera's optical axis
through it; if the head cannot reach them, the base turns first, then the head. The
head then holds the point, re-aiming if the robot moves.
"""

from __future__ import annotations

import math

from py_trees.common import Status

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.blackboard import DEFAULT_NAMESPACE, AttentionStatus, GazeGoal
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.model.kinematics import AimSolution, aim_at_point
from attention_bt.model.modes import ModeRequest


class LocationState:
    """The current aim, shared by the location behaviours."""

    def __init__(self) -> None:
        self.solution: AimSolution | None = None

    def base_rotation(self) -> float:
        return self.solution.base_rotation if self.solution else 0.0


def _aim(mode: ModeRequest | None, pose: Pose2D | None) -> AimSolution | str:
    if mode is None or mode.location is None:
        return "no location in the mode request"
    if pose is None:
        return "waiting for /robotLocalization/pose"
    x, y, z = mode.location
    try:
        return aim_at_point(x, y, z, pose)
    except ValueError as err:
        return f"cannot aim at ({x:.2f}, {y:.2f}, {z:.2f}): {err}"


class PlanLocationAim(AttentionBehaviour):
    """Computes the head angles (and base turn) for the requested point.

    Reads ``mode``, ``pose``; writes ``goal``, ``status`` (location/1). FAILURE when
    there is no pose yet or the point cannot be aimed at.
    """

    def __init__(
        self, state: LocationState, name: str = "Plan aim", namespace: str = DEFAULT_NAMESPACE
    ) -> None:
        super().__init__(name, namespace)
        self.state = state
        self.reads("mode", "pose")
        self.writes("goal", "status")

    def update(self) -> Status:
        self.set("status", AttentionStatus("location", 1))
        solution = _aim(self.get("mode"), self.get("pose"))
        if isinstance(solution, str):
            self.state.solution = None
            self.set("goal", None)
            return self.says(Status.FAILURE, solution)
        self.state.solution = solution
        self.set("goal", GazeGoal(HeadAngles(solution.yaw, solution.pitch), solution.reason))
        return self.says(Status.SUCCESS, solution.reason)


class HoldLocation(AttentionBehaviour):
    """Keeps looking at the point: RUNNING while the aim holds (status location/2);
    SUCCESS when the robot has moved enough that the aim must be planned again.
    Reads ``mode``, ``pose``; writes ``status``.
    """

    def __init__(
        self,
        config: AttentionConfig,
        state: LocationState,
        name: str = "Hold the point",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self.tolerance = config.arrival_tolerance
        self.state = state
        self.reads("mode", "pose")
        self.writes("status")

    def update(self) -> Status:
        held = self.state.solution
        solution = _aim(self.get("mode"), self.get("pose"))
        if held is None or isinstance(solution, str):
            return self.says(Status.SUCCESS, "aim lost: planning again")
        moved = max(abs(solution.yaw - held.yaw), abs(solution.pitch - held.pitch))
        # a clamped pitch is the best the head can do (no base turn fixes it): hold it;
        # re-plan only if the robot moved or the point went out of the head's yaw reach
        if solution.base_rotation != 0.0 or moved > self.tolerance:
            return self.says(
                Status.SUCCESS, f"robot moved: aim off by {math.degrees(moved):.1f} deg"
            )
        self.set("status", AttentionStatus("location", 2))
        return self.says(Status.RUNNING, f"location/2: holding the point ({held.reason})")
