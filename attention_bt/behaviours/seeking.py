"""Seeking (D5.3 sections 3.9 and 4.6): look for someone's eyes all around the robot.

The search visits the head angles (default -40, 0, 40, 0 degrees) at each base
heading, turning the base 90 degrees between headings, at most four times. Mutual gaze
with a face within the engagement distance, at any moment (not only at the end of a
dwell), ends the search: the head turns back to those eyes (where the image that showed
them saw them: the head has moved on since it was taken) and holds there, and the status
is seeking/2 once it is there, when the robot really meets them. A whole
circle without it ends at the start heading with seeking/3. Both outcomes hold until a
new mode request arrives (which starts a new search); while searching the status is
seeking/1.
"""

from __future__ import annotations

from py_trees.common import Status

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.behaviours.begin import BeginMode
from attention_bt.blackboard import (
    DEFAULT_NAMESPACE,
    FAILURE,
    SUCCESS,
    AttentionStatus,
    GazeGoal,
)
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import Pose2D, pixel_to_head, rebase
from attention_bt.model.kinematics import aim_at_seen
from attention_bt.model.percepts import FaceFrame, engaged_face
from attention_bt.model.seek_state import SeekState


def _seek_state(behaviour: AttentionBehaviour) -> SeekState | None:
    state = behaviour.get("seek_state")
    return state if isinstance(state, SeekState) else None


class BeginSeeking(BeginMode):
    """Starts a new search: no outcome yet, no goal (and nothing another mode wrote:
    :class:`BeginMode`). Always SUCCESS."""

    def __init__(self, name: str = "Begin seeking", namespace: str = DEFAULT_NAMESPACE) -> None:
        super().__init__(name, namespace)

    def begin(self) -> str:
        self.set("seek_state", SeekState())
        return "seeking: a new search"


class CheckSearchOver(AttentionBehaviour):
    """SUCCESS if this request's search has ended (found or not), else FAILURE."""

    READS = ("seek_state",)

    def __init__(self, name: str = "Search over?", namespace: str = DEFAULT_NAMESPACE) -> None:
        super().__init__(name, namespace)

    def update(self) -> Status:
        state = _seek_state(self)
        if state is None or state.outcome is None:
            return self.says(Status.FAILURE, "seeking/1: still searching")
        return self.says(Status.SUCCESS, f"search over: {state.summary(self.now())}")


class HoldSearchOutcome(AttentionBehaviour):
    """Issues no command once the search is over: RUNNING, saying where it ended."""

    READS = ("seek_state",)

    def __init__(self, name: str = "Hold the outcome", namespace: str = DEFAULT_NAMESPACE) -> None:
        super().__init__(name, namespace)

    def update(self) -> Status:
        state = _seek_state(self)
        if state is None or state.outcome is None:
            return self.says(Status.FAILURE, "no outcome to hold")
        return self.says(
            Status.RUNNING, f"seeking/{state.outcome}: {state.summary(self.now())}; holding still"
        )


class FaceTheGaze(AttentionBehaviour):
    """Turns the goal to the eyes that met the robot's: the nearest face with mutual
    gaze within the engagement distance, where its image saw it (the head has moved on
    since that image was taken). FAILURE if there is none now."""

    READS = ("faces", "pose")
    WRITES = ("goal",)

    def __init__(
        self,
        config: AttentionConfig,
        name: str = "Face the gaze",
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        super().__init__(name, namespace)
        self.config = config
        self.camera = config.camera_spec()

    def update(self) -> Status:
        c = self.config
        frame: FaceFrame | None = self.get("faces")
        found = engaged_face(frame, c.engagement_distance_m, c.unknown_depth_m, mutual_gaze=True)
        if frame is None or found is None or frame.head is None:
            return self.says(Status.FAILURE, "no mutual gaze to turn to")
        face, distance = found
        dyaw, dpitch = pixel_to_head(
            face.x, face.y, self.camera, c.x_offset_to_head_yaw, c.y_offset_to_head_pitch
        )
        pose: Pose2D | None = self.get("pose")
        now_heading = pose.theta if pose is not None else None
        where = rebase(aim_at_seen(frame.head, dyaw, dpitch, distance), frame.heading, now_heading)
        why = f"face {face.index} met the robot's eyes at {distance:.1f} m"
        self.set("goal", GazeGoal(where, why))
        return self.says(Status.SUCCESS, f"turning to {why}")


class LatchSeekOutcome(AttentionBehaviour):
    """Records the search's outcome (2 found, 3 not found) and its status. SUCCESS."""

    READS = ("joints", "seek_state")
    WRITES = ("seek_state", "status")

    def __init__(
        self,
        outcome: int,
        name: str | None = None,
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        if outcome not in (SUCCESS, FAILURE):
            raise ValueError(f"LatchSeekOutcome: outcome {outcome} is not 2 or 3")
        super().__init__(name or ("Found: hold" if outcome == SUCCESS else "Not found"), namespace)
        self.outcome = outcome

    def update(self) -> Status:
        state = _seek_state(self)
        if state is None:
            return self.says(Status.FAILURE, "seeking has not begun: no seek_state")
        state.outcome = self.outcome
        state.where = self.get("joints")
        self.set("status", AttentionStatus("seeking", self.outcome))
        word = "mutual gaze found" if self.outcome == SUCCESS else "nobody found"
        return self.says(Status.SUCCESS, f"seeking/{self.outcome}: {word}")
