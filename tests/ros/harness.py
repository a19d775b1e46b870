"""A real ROS master for tests, and nodes under test as subprocesses.

Process control is ``ros_adapter.tools.launcher``'s, the same as the demo's and the
benchmarks': a ``rosmaster --core`` of our own on a free port (``127.0.0.1``, a
temporary ROS home), every node in a process group of its own, and everything stopped
at the end of the session, also when pytest is stopped by SIGTERM, SIGINT or SIGHUP, so
a test never leaves a process behind. What is left here is for tests only: nodes start
with this interpreter by default, their output comes back through a pipe, and commands
such as ``rosservice call`` run to completion with the master's environment, and a
wait gives up only after :data:`WAIT_S` unless it says otherwise.

Only one ``rospy.init_node`` is allowed per process: the test process holds one node
(see ``conftest.ros_node``), and everything under test runs as a subprocess.
"""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

from ros_adapter.tools import launcher
from ros_adapter.tools.launcher import (
    GENERATED,
    REPO,
    Launcher,
    free_port,
    master_answers,
    ros_environment,
    stop_process,
)

__all__ = [
    "GENERATED",
    "REPO",
    "WAIT_S",
    "RosMaster",
    "TrajectoryClient",
    "free_port",
    "poll",
    "master_answers",
    "ros_environment",
    "wait_for",
]

T = TypeVar("T")

WAIT_S = 30.0
"""How long a test waits for something that comes (s), by default. A wait returns as
soon as its probe holds, so this costs nothing when all is well; it is long because the
suite runs on two cores, at times beside a benchmark, where a node takes seconds to
start or to answer. A bound on how fast something happens is never a wait's timeout:
it is measured (stamps, simulated time) and asserted."""


def wait_for(what: str, probe: Callable[[], T | None], timeout: float = WAIT_S) -> T:
    """:func:`ros_adapter.tools.launcher.wait_for`, with :data:`WAIT_S` as the default."""
    return launcher.wait_for(what, probe, timeout)


def poll(condition: Callable[[], bool], timeout: float) -> bool:
    """Whether ``condition`` holds within ``timeout`` wall-clock seconds."""
    try:
        launcher.wait_for("a condition", condition, timeout)
    except TimeoutError:
        return False
    return True


class TrajectoryClient:
    """A FollowJointTrajectory client for tests, on ``actionlib.ActionClient``.

    Not ``SimpleActionClient``: its ``send_goal`` assigns the goal handle only after
    the goal is published, so a server that answers at once (a short trajectory)
    can report the goal done before the client tracks it. The client then logs "Got a
    transition callback on a goal handle that we're not tracking", drops the result,
    and ``wait_for_result`` times out (ros/actionlib#206; it failed CI once). The
    plain client registers the goal before publishing it, and this one polls the
    handle's state on the wall clock, so it also works while ``/clock`` stands still.
    The node's own head port (``ros_adapter.node.head``) avoids the simple client for
    the same reason.
    """

    def __init__(self, action: str) -> None:
        import actionlib
        from control_msgs.msg import FollowJointTrajectoryAction

        self.action_client = actionlib.ActionClient(action, FollowJointTrajectoryAction)
        self._goal: Any = None

    def wait_for_server(self, timeout: float = WAIT_S) -> bool:
        """Whether the server connected within ``timeout`` wall-clock seconds."""
        from ros_adapter.node.head import server_connected

        return poll(lambda: server_connected(self.action_client), timeout)

    def send_goal(self, goal: Any) -> None:
        """Send ``goal`` (a ``FollowJointTrajectoryGoal``); it replaces the tracked one."""
        self._goal = self.action_client.send_goal(goal)

    def wait_for_result(self, timeout: float = WAIT_S) -> bool:
        """Whether the tracked goal finished within ``timeout`` wall-clock seconds."""
        from actionlib import CommState

        return poll(lambda: self._goal.get_comm_state() == CommState.DONE, timeout)

    def cancel_goal(self) -> None:
        """Ask the server to cancel the tracked goal."""
        self._goal.cancel()

    def get_state(self) -> int:
        """The tracked goal's ``actionlib_msgs/GoalStatus`` value."""
        return int(self._goal.get_goal_status())

    def get_result(self) -> Any:
        """The tracked goal's ``FollowJointTrajectoryResult``, or None before it."""
        return self._goal.get_result()


class RosMaster(Launcher):
    """A launcher whose nodes talk back through pipes (tests read what they print)."""

    stop_process = staticmethod(stop_process)

    def spawn(self, args: Sequence[str], *, python: bool = True) -> subprocess.Popen[str]:
        """Start a node under test; ``python`` runs ``args`` with this interpreter."""
        return self.start([sys.executable, *args] if python else args)

    def run(self, args: Sequence[str], timeout: float = 30.0) -> subprocess.CompletedProcess[str]:
        """Run a command to completion (e.g. ``rosservice call``) with the master's env."""
        return subprocess.run(
            list(args), env=self.env, capture_output=True, text=True, timeout=timeout, check=False
        )
