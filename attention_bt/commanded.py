"""What the head is commanded to do: one owner for the gaze plan of every mode.

One concept, as ros_control's trajectory controller has it: one object owns the
commanded trajectory, every new target is spliced onto it, and on a fault it is
rebuilt from the measured state. :class:`CommandedHead` wraps the head port and keeps
the :class:`~attention_bt.model.superposition.GazePlan` of the last move it sent, for
whichever behaviour sends the next one: a ``LookAt`` of another mode, or the same
mode's next ``LookAt`` instance, retargets the move under way instead of starting from
rest (seeking's "Meet the eyes" used to start its move at 0 deg/s while the sweep
turned the head at 89 deg/s).

The plan is trusted only while the head carries it out. It is rebuilt from the
measured joint state (position and velocity, :meth:`GazePlan.measured`) when

- the last move did not succeed: rejected, aborted, lost, preempted by another client,
  a server that restarted (the port says FAILED), or cancelled (the head stopped where
  it was, not where the plan says);
- the measured head is more than :data:`TRACKING_TOLERANCE` from where the plan had it
  at the joint state's time and turns at less than half the plan's speed (a head that
  ignores its goal). A head that follows, late, keeps its plan: its controller's
  desired state is the plan, and a move planned from the joints would step it back by
  the lag (11 rad/s in one 20 ms step, seen in the simulator with a 40 ms lag).

Owned by :class:`~attention_bt.ports.Ports` (``ports.command``), created with it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from attention_bt.model.geometry import FloatArray, HeadAngles, wrap_angle
from attention_bt.model.motion import HeadTrajectory
from attention_bt.model.superposition import GazePlan
from attention_bt.ports import HeadPort, MoveStatus

TRACKING_TOLERANCE = math.radians(12.0)
"""The measured head this far (either joint) from where the commanded plan had it at
the joint state's time: the plan no longer describes the head. A position-controlled
joint trails its trajectory by its lag times its speed: the simulator's 40 ms lag
trails 8 deg at 200 deg/s (``tests/core/test_commanded.py``), which must not count;
a head that ignores its goal is caught once its plan is 12 deg on (0.25 s into a
100 deg move, 0.1 s before its peak speed)."""


@dataclass(frozen=True)
class Measured:
    """The head as its joint states show it: angles (rad) at ``stamp`` (s), and how
    fast it turns (rad/s; None when not known)."""

    angles: HeadAngles
    stamp: float
    velocity: HeadAngles | None = None


class CommandedHead:
    """The head port plus the plan of the move it sent last (see the module text)."""

    def __init__(self, port: HeadPort) -> None:
        self.port = port
        self._plan: GazePlan | None = None
        self.rebuilt = False  # the last plan() was rebuilt from the joint states (a fault)
        self.why = "nothing sent yet"

    def plan(self, now: float, head: Measured) -> GazePlan:
        """The motion to retarget from at ``now``: the plan under way while the head
        carries it out, else the head as measured (and :attr:`why` says which)."""
        plan, state = self._plan, self.port.status()
        self.rebuilt = False
        if plan is None or not plan.moving_at(now):
            # the last move is over (a lagging head may still be settling on its end):
            # a new one starts at rest where the joints are
            self._drop("the head at rest where it is")
            return GazePlan.at(head.angles)
        if state is not MoveStatus.ACTIVE:
            return self._rebuilt(now, head, f"the last move is {state.value}")
        commanded = plan.state(min(head.stamp, now))
        expected = commanded.angles
        off = max(
            abs(wrap_angle(expected.yaw - head.angles.yaw)),
            abs(expected.pitch - head.angles.pitch),
        )
        if off > TRACKING_TOLERANCE and not _following(head, commanded.velocities):
            return self._rebuilt(
                now, head, f"the head is {math.degrees(off):.0f} deg from its plan"
            )
        self.why = "retargeting the move under way"
        return plan

    def send(self, plan: GazePlan, trajectory: HeadTrajectory) -> int:
        """Send ``trajectory`` (sampled from ``plan``); the plan is the commanded one from
        now on. Returns the port's number of the move."""
        self._plan = plan
        return self.port.send(trajectory)

    def send_unplanned(self, trajectory: HeadTrajectory) -> int:
        """Send a trajectory that no plan describes (a realignment's counter-rotation):
        the next move starts from the measured state."""
        self._plan = None
        return self.port.send(trajectory)

    def cancel(self, move: int | None = None) -> bool:
        """Cancel ``move`` (or whatever is under way) unless a newer one was sent; the
        head stops where it is, so the plan is dropped."""
        ours = self.port.cancel(move)
        if ours:
            self._drop("cancelled: the head stopped where it was")
        return ours

    def status(self) -> MoveStatus:
        return self.port.status()

    def _rebuilt(self, now: float, head: Measured, fault: str) -> GazePlan:
        """The plan dropped for ``fault``; the head as measured, moving as it moves."""
        self._drop(f"{fault}: planned from the joint states")
        self.rebuilt = True
        return GazePlan.measured(now, head.angles, head.velocity)

    def _drop(self, why: str) -> None:
        self._plan = None
        self.why = why


def _following(head: Measured, planned: FloatArray) -> bool:
    """The head turns at half the plan's speed or more: it carries the plan out, late
    (a controller that lags, whose own desired state is the plan: a move from where the
    joints are would step that desired state back by the lag). Unknown: not following."""
    if head.velocity is None:
        return False
    measured = max(abs(head.velocity.yaw), abs(head.velocity.pitch))
    return measured >= 0.5 * float(np.max(np.abs(planned)))
