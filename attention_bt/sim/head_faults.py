"""A head controller that misbehaves for a while: the fault window (ROS-free).

On the robot the head's FollowJointTrajectory server is another process that can fail:
it aborts goals (a fault in the driver: the head stops), rejects them, accepts them and
reports success without moving (a frozen joint), or disappears and comes back (a
crashed and respawned controller). :class:`HeadFault` is the schedule of one such
fault, from the scenario's ``realism:`` (``head_fault``, ``head_fault_start_s``,
``head_fault_duration_s``; :class:`attention_bt.sim.realism.Realism`), and the ground
truth of what it did. The ROS node (:mod:`ros_adapter.sim.node`) asks it what to do with
each goal (:meth:`HeadFault.on_goal`) and when the window opens and closes
(:meth:`HeadFault.update`), and does it.

Modes (:data:`attention_bt.sim.realism.HEAD_FAULTS`), during ``[start, start + duration)``
seconds since the simulator started:

- ``abort``: the running goal is aborted when the window opens and every goal that
  arrives is accepted, then aborted; the head stops (holds where it is);
- ``reject``: every goal that arrives is rejected; a goal running when the window
  opened goes on (joint_trajectory_controller keeps its trajectory on a rejection);
- ``ignore``: every goal that arrives is accepted and reported as succeeded at its end
  time, but the head holds where it is;
- ``vanish``: the action server shuts down when the window opens (the running goal is
  never answered, the head stops) and a new one starts when it closes;
- ``none``: no fault.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

from attention_bt.sim.realism import HEAD_FAULTS, Realism

RUN = "run"
""":meth:`HeadFault.on_goal`'s answer outside the window: execute the goal."""

OPENED = "opened"
CLOSED = "closed"
"""The events :meth:`HeadFault.update` reports."""


@dataclass
class FaultCounts:
    """What the fault did (the ground truth's ``head_fault``): when the window opened
    and closed (s since start, None until then) and the goals it spoiled."""

    started_at: float | None = None
    ended_at: float | None = None
    aborted: int = 0
    rejected: int = 0
    ignored: int = 0
    vanished: int = 0
    """Goals running when the server vanished (never answered)."""

    def as_dict(self) -> dict[str, object]:
        return dict(asdict(self))


@dataclass
class HeadFault:
    """The fault window of ``mode`` from ``start_s`` for ``duration_s`` (s since start).

    Ask with non-decreasing times. Not thread-safe: the node calls it under its lock.
    """

    mode: str = "none"
    start_s: float = 0.0
    duration_s: float = 0.0
    counts: FaultCounts = field(default_factory=FaultCounts)

    def __post_init__(self) -> None:
        if self.mode not in HEAD_FAULTS:
            raise ValueError(f"HeadFault: mode {self.mode!r} not one of {HEAD_FAULTS}")
        if not (
            math.isfinite(self.start_s)
            and self.start_s >= 0.0
            and math.isfinite(self.duration_s)
            and self.duration_s >= 0.0
        ):
            raise ValueError(
                f"HeadFault: start_s {self.start_s!r} and duration_s {self.duration_s!r} "
                "must be finite and >= 0"
            )
        self._opened = False
        self._closed = False

    @classmethod
    def from_realism(cls, realism: Realism) -> HeadFault:
        return cls(realism.head_fault, realism.head_fault_start_s, realism.head_fault_duration_s)

    @property
    def scheduled(self) -> bool:
        """True if there is a window at all (a mode and a length)."""
        return self.mode != "none" and self.duration_s > 0.0

    @property
    def end_s(self) -> float:
        return self.start_s + self.duration_s

    def active(self, t: float) -> bool:
        """True if ``t`` (s since start) lies in the window."""
        return self.scheduled and self.start_s <= t < self.end_s

    def update(self, t: float) -> list[str]:
        """The window's events due by ``t``, in order (:data:`OPENED`, :data:`CLOSED`),
        each reported once; records their times (the window's, not ``t``)."""
        events: list[str] = []
        if not self.scheduled:
            return events
        if not self._opened and t >= self.start_s:
            self._opened = True
            self.counts.started_at = self.start_s
            events.append(OPENED)
        if self._opened and not self._closed and t >= self.end_s:
            self._closed = True
            self.counts.ended_at = self.end_s
            events.append(CLOSED)
        return events

    def on_goal(self, t: float) -> str:
        """What the controller does with a goal arriving at ``t``: :data:`RUN`, or the
        fault's mode (``abort``, ``reject``, ``ignore``, ``vanish``), counted."""
        if not self.active(t):
            return RUN
        if self.mode == "abort":
            self.counts.aborted += 1
        elif self.mode == "reject":
            self.counts.rejected += 1
        elif self.mode == "ignore":
            self.counts.ignored += 1
        return self.mode

    def record(self, t: float) -> dict[str, object]:
        """The ground truth's ``head_fault`` entry at ``t``."""
        return {
            "mode": self.mode,
            "start_s": self.start_s,
            "duration_s": self.duration_s,
            "active": self.active(t),
            **self.counts.as_dict(),
        }
