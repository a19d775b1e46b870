"""What seeking keeps between ticks (``seek_state``), as plain data: the outcome of
this request's search. ``BeginSeeking`` makes one fresh for every request."""

from __future__ import annotations

import math
from dataclasses import dataclass

from attention_bt.model.geometry import HeadAngles

FOUND = 2  # seeking/2: mutual gaze found (blackboard.SUCCESS)


@dataclass
class SeekState:
    """What seeking keeps (``seek_state``): the outcome of this request's search.

    ``outcome`` is None while searching, then 2 (found) or 3 (not found); ``where`` the
    head angles when it ended.
    """

    outcome: int | None = None
    where: HeadAngles | None = None

    def summary(self, now: float) -> str:
        if self.outcome is None:
            return "searching"
        if self.outcome == FOUND:
            at = f" at yaw {math.degrees(self.where.yaw):+.0f} deg" if self.where else ""
            return f"mutual gaze found{at}"
        return "whole circle without mutual gaze"
