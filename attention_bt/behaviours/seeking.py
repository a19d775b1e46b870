"""Seeking (D5.3 sections 3.9 and 4.6): look for someone's eyes all around the robot.

The search visits the head angles (default -40, 0, 40, 0 degrees) at each base
heading, turning the base 90 degrees between headings, at most four times. Mutual gaze
with a face within the engagement distance, at any moment (not only at the end of a
dwell), ends the search: the head holds that pose and the status is seeking/2. A whole
circle without it ends at the start heading with seeking/3. Both outcomes are latched
until a new mode request arrives; while searching the status is seeking/1.
"""

from __future__ import annotations

import math

from py_trees.common import Status

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.blackboard import DEFAULT_NAMESPACE, FAILURE, SEARCHING, SUCCESS, AttentionStatus
from attention_bt.model.geometry import HeadAngles
from attention_bt.model.modes import ModeRequest


class SeekState:
    """The outcome of the current seeking request (None while searching)."""

    def __init__(self) -> None:
        self.outcome: int | None = None
        self.seq: int | None = None
        self.where: HeadAngles | None = None


class SeekOutcome(AttentionBehaviour):
    """SUCCESS if this request's search has ended (found or not), else FAILURE.

    Starts afresh when a new request arrives. Reads ``mode``, ``joints``; writes
    ``status`` (seeking/1 while searching, the latched 2 or 3 after).
    """

    def __init__(
        self, state: SeekState, name: str = "Search over?", namespace: str = DEFAULT_NAMESPACE
    ) -> None:
        super().__init__(name, namespace)
        self.state = state
        self.reads("mode")
        self.writes("status")

    def update(self) -> Status:
        mode: ModeRequest | None = self.get("mode")
        seq = mode.seq if mode is not None else None
        if seq != self.state.seq:
            self.state.outcome, self.state.seq, self.state.where = None, seq, None
        outcome = self.state.outcome
        if outcome is None:
            self.set("status", AttentionStatus("seeking", SEARCHING))
            return self.says(Status.FAILURE, "seeking/1: still searching")
        self.set("status", AttentionStatus("seeking", outcome))
        if outcome == SUCCESS:
            where = self.state.where
            at = f" at yaw {math.degrees(where.yaw):+.0f} deg" if where else ""
            return self.says(Status.SUCCESS, f"seeking/2: mutual gaze found{at}; holding still")
        return self.says(Status.SUCCESS, "seeking/3: whole circle without mutual gaze; holding")


class LatchSeekOutcome(AttentionBehaviour):
    """Records the search's outcome (2 found, 3 not found). Reads ``joints``. SUCCESS."""

    def __init__(
        self,
        state: SeekState,
        outcome: int,
        name: str | None = None,
        namespace: str = DEFAULT_NAMESPACE,
    ) -> None:
        if outcome not in (SUCCESS, FAILURE):
            raise ValueError(f"LatchSeekOutcome: outcome {outcome} is not 2 or 3")
        super().__init__(name or ("Found: hold" if outcome == SUCCESS else "Not found"), namespace)
        self.state = state
        self.outcome = outcome
        self.reads("joints")
        self.writes("status")

    def update(self) -> Status:
        self.state.outcome = self.outcome
        self.state.where = self.get("joints")
        self.set("status", AttentionStatus("seeking", self.outcome))
        word = "mutual gaze found" if self.outcome == SUCCESS else "nobody found"
        return self.says(Status.SUCCESS, f"seeking/{self.outcome}: {word}")
