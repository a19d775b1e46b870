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
from typing import TypeVar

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
    "free_port",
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
