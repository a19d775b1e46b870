"""Location (D5.3 sections 3.7 and 4.4): look at a point in the world.

The point (metres, world frame of ``/robotLocalization/pose``) comes with the mode
request. Inverse kinematics gives the head angles that put the camera's optical axis
through it; if the head cannot reach them, the base turns first, then the head. The
head then holds the point, re-aiming if the robot moves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from py_trees.common import Status

from attention_bt.behaviours.actions import RotateBase
from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.behaviours.begin import BeginMode
from attention_bt.blackboard import DEFAULT_NAMESPACE, AttentionStatus, GazeGoal
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.model.kinematics import AimSolution, aim_at_point, aim_error
from attention_bt.model.modes import ModeRequest


@dataclass
class LocationState:
    """What location mode keeps (``location_state``): the current aim, if any."""

    solution: AimSolution | None = None

    def summary(self, now: float) -> str:
        return "no aim yet" if self.solution is None else self.solution.reason


def _location_state(behaviour: AttentionBehaviour) -> LocationState | None:
    state = behaviour.get("location_state")
    return state if isinstance(state, LocationState) else None


class BeginLocation(BeginMode):
    """Starts location mode from a clean state: no aim, no goal (and nothing another
    mode wrote: :class:`BeginMode`). Always SUCCESS."""

    def __init__(self, name: str = "Begin location", namespace: str = DEFAULT_NAMESPACE) -> None:
        super().__init__(name, namespace)

    def begin(self) -> str:
        self.set("location_state", LocationState())
        return "location: no aim yet"


class Unaimable(str):
    """Why no head pose can look at the point at all (it is inside the camera's own
    sweep about the head pivot): location/3, not a wait."""


def _aim(mode: ModeRequest | None, pose: Pose2D | None) -> AimSolution | str:
    if mode is None or mode.location is None:
        return "no location in the mode request"
    if pose is None:
        return "waiting for /robotLocalization/pose"
    x, y, z = mode.location
    try:
        return aim_at_point(x, y, z, pose)
    except ValueError as err:
        return Unaimable(f"location/3: cannot aim at ({x:.2f}, {y:.2f}, {z:.2f}): {err}")


def residual_error(solution: AimSolution, pose: Pose2D, point: tuple[float, float, float]) -> float:
    """How far (rad) the point stays from the optical axis with the head at the
    solution's angles: 0 for a reachable point, the clamp's cost for one too low or
    too high (forward kinematics, independent of the inverse that planned it)."""
    return aim_error(HeadAngles(solution.yaw, solution.pitch), pose, point)


class PlanLocationAim(AttentionBehaviour):
    """Computes the head angles (and base turn) for the requested point.

    Status location/1 (location/3 for a point no head pose can look at). FAILURE when
    there is no pose yet or the point cannot be aimed at.
    """

    READS = ("mode", "pose", "location_state")
    WRITES = ("goal", "status", "location_state")

    def __init__(self, name: str = "Plan aim", namespace: str = DEFAULT_NAMESPACE) -> None:
        super().__init__(name, namespace)

    def update(self) -> Status:
        state = _location_state(self)
        if state is None:
            return self.says(Status.FAILURE, "location has not begun: no location_state")
        self.set("status", AttentionStatus("location", 1))
        solution = _aim(self.get("mode"), self.get("pose"))
        if isinstance(solution, str):
            state.solution = None
            self.set("goal", None)
            if isinstance(solution, Unaimable):
                self.set("status", AttentionStatus("location", 3))
            return self.says(Status.FAILURE, solution)
        state.solution = solution
        self.set("goal", GazeGoal(HeadAngles(solution.yaw, solution.pitch), solution.reason))
        return self.says(Status.SUCCESS, solution.reason)


class HoldLocation(AttentionBehaviour):
    """Keeps looking at the point: RUNNING while the aim holds; SUCCESS when the robot
    has moved enough that the aim must be planned again.

    Status location/2 when the head's pose puts the point within the arrival
    tolerance of the optical axis; location/3 when the best pose the joints allow
    leaves it further off (a point on the floor just ahead: pitch clamped), said with
    how far, and logged once per request by the node.
    """

    READS = ("mode", "pose", "location_state")
    WRITES = ("status",)

    def __init__(
        self,
        config: AttentionConfig,
        name: str = "Hold the point",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self.tolerance = config.arrival_tolerance

    def update(self) -> Status:
        state = _location_state(self)
        held = state.solution if state is not None else None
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
        mode: ModeRequest = self.get("mode")
        pose: Pose2D = self.get("pose")
        assert mode.location is not None  # _aim answered a solution
        off = residual_error(held, pose, mode.location)
        if off > self.tolerance:
            self.set("status", AttentionStatus("location", 3))
            return self.says(
                Status.RUNNING,
                f"location/3: out of reach, the best pose leaves the point "
                f"{math.degrees(off):.1f} deg off ({held.reason})",
            )
        self.set("status", AttentionStatus("location", 2))
        return self.says(Status.RUNNING, f"location/2: holding the point ({held.reason})")


class TurnBaseForAim(RotateBase):
    """Turns the base by what the planned aim needs (0: no turn) before the head moves."""

    READS = ("pose", "location_state")

    def __init__(
        self,
        config: AttentionConfig,
        name: str = "Turn base first",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(config, name=name, namespace=namespace)

    def turn(self) -> float:
        state = _location_state(self)
        solution = state.solution if state is not None else None
        return solution.base_rotation if solution is not None else 0.0
