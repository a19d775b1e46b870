"""The head as a FollowJointTrajectory action client: the ROS side of :class:`HeadPort`.

One ``actionlib.ActionClient`` for the node's lifetime (the original built a client
per move: 243 ms from face to goal; this one gets a goal to the server in ~2 ms).
It is the layer under ``SimpleActionClient``, used directly: the simple client's
state machine logs spurious errors when a status races a new goal or a cancel
("Got a transition callback on a goal handle that we're not tracking", "Received comm
state PREEMPTING when in simple state DONE", actionlib#126), and the goal handle's
status is all a non-blocking port needs. Nothing here blocks the tick:

- :meth:`ActionHeadPort.send` publishes the goal and returns; if the action server
  is not (yet, or no longer) there, the move is recorded as FAILED with a reason, and
  the tree tries again later. A missing server is never a reason to exit.
- A daemon thread watches the server's connection without blocking anyone, and logs
  ``head action server ... available`` / ``... lost`` when that changes.
- :meth:`status` maps the goal's ``GoalStatus`` onto :class:`MoveStatus`;
  :attr:`last_reason` says why, for a behaviour's ``feedback_message``.

Only :meth:`neutral` blocks (up to its timeout): it is for shutdown, when the node
sends the head to its neutral pose and waits for it to get there.
"""

from __future__ import annotations

import threading
import time
from typing import Any

import actionlib
import rospy
from actionlib import CommState
from actionlib_msgs.msg import GoalStatus
from control_msgs.msg import FollowJointTrajectoryAction

from attention_bt.model.motion import HeadTrajectory
from attention_bt.ports import MoveStatus
from ros_adapter.conversions import trajectory_limit_problems, trajectory_to_goal

_STATUS_NAMES = {
    value: name
    for name, value in vars(GoalStatus).items()
    if name.isupper() and isinstance(value, int)
}

_TERMINAL = {
    GoalStatus.SUCCEEDED,
    GoalStatus.PREEMPTED,
    GoalStatus.RECALLED,
    GoalStatus.ABORTED,
    GoalStatus.REJECTED,
    GoalStatus.LOST,
}


def move_status(goal_status: int, cancelled: bool) -> MoveStatus:
    """actionlib ``GoalStatus`` of our goal -> MoveStatus.

    PENDING/ACTIVE (and PREEMPTING/RECALLING) are ACTIVE, or IDLE once we cancelled;
    SUCCEEDED is SUCCEEDED; PREEMPTED/RECALLED are IDLE when we cancelled, else FAILED
    (someone else's goal took the head); ABORTED, REJECTED and LOST are FAILED.
    """
    if goal_status == GoalStatus.SUCCEEDED:
        return MoveStatus.SUCCEEDED
    if goal_status in (GoalStatus.PREEMPTED, GoalStatus.RECALLED):
        return MoveStatus.IDLE if cancelled else MoveStatus.FAILED
    if goal_status in (GoalStatus.ABORTED, GoalStatus.REJECTED, GoalStatus.LOST):
        return MoveStatus.FAILED
    if cancelled:
        return MoveStatus.IDLE
    return MoveStatus.ACTIVE


def server_connected(client: Any) -> bool:
    """Whether the action server is connected, without waiting (actionlib's own test).

    It is the body of ``ActionClient.wait_for_server`` without its loop: a status
    message has arrived from a server that the goal and cancel publishers and the
    result and feedback subscribers are all connected to. (``wait_for_server`` itself
    cannot be used with a short timeout: its timeout runs on ROS time, which stands
    still under ``use_sim_time`` until ``/clock`` ticks.)
    """
    ac = client
    status = ac.last_status_msg
    if not status:
        return False
    server_id = status._connection_header["callerid"]
    if not (
        ac.pub_goal.impl.has_connection(server_id) and ac.pub_cancel.impl.has_connection(server_id)
    ):
        return False
    results = any(c.callerid_pub == server_id for c in ac.result_sub.impl.connections)
    feedback = any(c.callerid_pub == server_id for c in ac.feedback_sub.impl.connections)
    return bool(results and feedback)


class ActionHeadPort:
    """Implements :class:`attention_bt.ports.HeadPort` with one actionlib ActionClient.

    ``__init__`` takes configuration only; :meth:`start` (after ``rospy.init_node``)
    makes the client and the watcher thread; :meth:`shutdown` stops the watcher.
    """

    def __init__(self, action: str, *, watch_period_s: float = 0.1) -> None:
        self.action = action
        self._watch_period = watch_period_s
        self._lock = threading.Lock()
        self._client: Any = None
        self._available = False
        self._ever_available = False
        self._goal: Any = None  # the ClientGoalHandle of the last goal sent
        self._cancelled = False
        self._failed = False  # the last send failed before reaching the server
        self._stop = threading.Event()
        self._watcher: threading.Thread | None = None
        self.last_reason = "no move sent yet"
        self.goals_sent = 0
        self._moves = 0

    # --- lifecycle -----------------------------------------------------------------

    def start(self) -> ActionHeadPort:
        """Create the action client and start watching for its server; returns self."""
        if self._client is not None:
            return self
        self._client = actionlib.ActionClient(self.action, FollowJointTrajectoryAction)
        self._watcher = threading.Thread(
            target=self._watch, name=f"head-server-watch {self.action}", daemon=True
        )
        self._watcher.start()
        rospy.loginfo("waiting for head action server %s (not blocking)", self.action)
        return self

    def shutdown(self) -> None:
        """Stop the watcher thread (the client itself lives as long as the node)."""
        self._stop.set()
        if self._watcher is not None:
            self._watcher.join(timeout=2.0)

    @property
    def server_available(self) -> bool:
        with self._lock:
            return self._available

    def _watch(self) -> None:
        while not self._stop.is_set() and not rospy.is_shutdown():
            try:
                up = server_connected(self._client)
            except (AttributeError, KeyError):  # an actionlib without these internals
                up = bool(self._client.wait_for_server(rospy.Duration(self._watch_period)))
            with self._lock:
                changed = up != self._available
                self._available = up
                again = self._ever_available
                self._ever_available |= up
            if changed and up:
                rospy.loginfo(
                    "head action server %s %savailable", self.action, "again " if again else ""
                )
            elif changed:
                rospy.logwarn("head action server %s lost", self.action)
            self._stop.wait(self._watch_period)

    # --- HeadPort --------------------------------------------------------------------

    def send(self, trajectory: HeadTrajectory) -> int:
        """Send ``trajectory`` as a goal, preempting one under way. Never blocks.

        Returns the move's number, for :meth:`cancel`."""
        problems = trajectory_limit_problems(trajectory)
        if problems:
            rospy.logwarn(
                "head trajectory outside the limits (clamped): %s", "; ".join(problems[:3])
            )
        with self._lock:
            self._moves += 1
            move = self._moves
            if self._client is None:
                self._fail("head port not started")
                return move
            if not self._available:
                self._fail(f"head action server {self.action} not available")
                return move
        goal = trajectory_to_goal(trajectory)
        try:
            # No transition callback: status() reads the handle. The goal under way,
            # if any, is preempted by the server when this one arrives.
            handle = self._client.send_goal(goal)
        except (rospy.ROSException, OSError) as err:
            with self._lock:
                self._fail(f"sending the head goal failed: {err}")
            return move
        target = trajectory.target
        with self._lock:
            self._goal, self._cancelled, self._failed = handle, False, False
            self.goals_sent += 1
            self.last_reason = (
                f"goal sent: yaw {target.yaw:+.3f}, pitch {target.pitch:+.3f} rad "
                f"in {trajectory.duration:.2f} s ({len(trajectory.times)} points)"
            )
        return move

    def _fail(self, reason: str) -> None:
        """Record a move that never reached the server; call with the lock held."""
        self._failed = True
        self.last_reason = reason
        self._goal = None  # an older goal is not ours to track any more

    def cancel(self, move: int | None = None) -> bool:
        """Cancel the goal under way, if any (publishes the cancel; never blocks); with
        ``move``, only if that move is still the latest one sent."""
        with self._lock:
            if move is not None and move != self._moves:
                return False
            if self._goal is None:
                self._failed = False
                return True
            if self._cancelled or self._goal_done():
                # Never cancel twice or cancel a finished goal: Python actionlib then
                # moves DONE -> WAITING_FOR_CANCEL_ACK and logs errors (actionlib#126).
                return True
            try:
                self._goal.cancel()
            except (rospy.ROSException, OSError) as err:
                self.last_reason = f"cancelling the head goal failed: {err}"
                return True
            self._cancelled = True
            self.last_reason = "move cancelled"
            return True

    def _goal_done(self) -> bool:
        """The tracked goal has finished (result or terminal status); lock held."""
        gh = self._goal
        return bool(gh.get_comm_state() == CommState.DONE or gh.get_goal_status() in _TERMINAL)

    def status(self) -> MoveStatus:
        """The state of the last move sent (non-blocking)."""
        with self._lock:
            if self._failed:
                return MoveStatus.FAILED
            if self._goal is None:
                return MoveStatus.IDLE
            state = int(self._goal.get_goal_status())
            result = move_status(state, self._cancelled)
            if result is MoveStatus.ACTIVE and not self._available:
                self.last_reason = f"head action server {self.action} lost during the move"
                return MoveStatus.FAILED
            if state in _TERMINAL and result is not MoveStatus.IDLE:
                text = self._goal.get_goal_status_text() or ""
                name = _STATUS_NAMES.get(state, str(state))
                self.last_reason = f"head goal {name}" + (f": {text}" if text else "")
            return result

    # --- shutdown --------------------------------------------------------------------

    def neutral(self, trajectory: HeadTrajectory, timeout_s: float = 3.0) -> MoveStatus:
        """Send the head to neutral and wait (wall time) up to ``timeout_s`` for it.

        Blocking, for shutdown only (e.g. from ``rospy.on_shutdown``, whose hooks run
        before rospy stops publishing). Waits for the server as long as the timeout
        allows; returns the final (or last seen) status.
        """
        deadline = time.monotonic() + timeout_s
        while not self.server_available and time.monotonic() < deadline:
            time.sleep(0.02)
        self.send(trajectory)
        status = self.status()
        while status is MoveStatus.ACTIVE and time.monotonic() < deadline:
            time.sleep(0.02)
            status = self.status()
        return status
