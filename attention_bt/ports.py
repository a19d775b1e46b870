"""The ports: how the tree reaches the world, as small protocols.

The ROS adapter implements them with actionlib, Twist publishers and subscriber
caches; tests implement them with recorders and scripted inputs; the tree never knows
which. Every method is non-blocking: it is called from inside a tick.
"""

from __future__ import annotations

import enum
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

from attention_bt.model.modes import ModeRequest
from attention_bt.model.motion import HeadTrajectory
from attention_bt.model.percepts import SensorSnapshot

if TYPE_CHECKING:
    from attention_bt.commanded import CommandedHead


class MoveStatus(enum.Enum):
    IDLE = "idle"  # nothing sent, or the last move was cancelled
    ACTIVE = "active"  # a move is under way (or waiting for the controller)
    SUCCEEDED = "succeeded"
    FAILED = "failed"  # rejected, aborted or lost


class Clock(Protocol):
    def now(self) -> float:
        """Seconds on a monotonic clock (rospy.get_time on the robot)."""
        ...


class HeadPort(Protocol):
    def send(self, trajectory: HeadTrajectory) -> int:
        """Start a head move; a move already under way is preempted. Returns the move's
        number (each send a new one)."""
        ...

    def cancel(self, move: int | None = None) -> bool:
        """Stop the move under way, if any; with ``move``, only if that move is still
        the one under way (a behaviour cancels its own move, never a newer one that
        another behaviour sent in the same tick). False when it was not the caller's
        to cancel (a newer move is under way)."""
        ...

    def status(self) -> MoveStatus:
        """The state of the last move sent."""
        ...


class BasePort(Protocol):
    def rotate(self, angle: float) -> None:
        """Turn the base by ``angle`` radians (counter-clockwise positive), relative."""
        ...

    def stop(self) -> None:
        """Stop any base motion."""
        ...


class SensorSource(Protocol):
    def snapshot(self) -> SensorSnapshot:
        """Copy out the newest inputs (thread-safe; called on the tick thread)."""
        ...


class ModeSource(Protocol):
    def take(self) -> ModeRequest | None:
        """The newest validated mode request not yet taken, or None."""
        ...


class MonotonicClock:
    """Wall time from ``time.monotonic`` (for running without ROS)."""

    def now(self) -> float:
        return time.monotonic()


class ManualClock:
    """A clock that moves only when told to: tests and simulations inject it."""

    def __init__(self, start: float = 0.0) -> None:
        self._now = start

    def now(self) -> float:
        return self._now

    def advance(self, seconds: float) -> None:
        if seconds < 0:
            raise ValueError("a clock does not run backwards")
        self._now += seconds


@dataclass
class Ports:
    """Everything the tree needs from outside, injected at construction; ``command``
    (:class:`attention_bt.commanded.CommandedHead`) is made from ``head`` here: the one
    owner of the head's commanded plan, shared by every behaviour of the tree."""

    head: HeadPort
    base: BasePort
    sensors: SensorSource
    clock: Clock
    modes: ModeSource | None = None  # None: a behaviour controller owns the mode key
    command: CommandedHead = field(init=False)

    def __post_init__(self) -> None:
        from attention_bt.commanded import CommandedHead  # it builds on this module

        self.command = CommandedHead(self.head)
