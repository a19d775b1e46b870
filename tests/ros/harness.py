"""A real ROS master for tests, and nodes under test as subprocesses.

``RosMaster`` starts ``rosmaster --core`` on a free port in its own process group, with
``ROS_IP=127.0.0.1`` and a temporary ``ROS_HOME``/``ROS_LOG_DIR``, waits until it
answers, and kills the group at the end. ``RosMaster.spawn`` runs a node under test with
that environment, also in a process group of its own, so a test never leaves a process
behind. Only one ``rospy.init_node`` is allowed per process: the test process holds one
node (see ``conftest.ros_node``), and everything under test runs as a subprocess.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
import xmlrpc.client
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TypeVar

REPO = Path(__file__).resolve().parents[2]
GENERATED = REPO / ".venv" / "ros"


T = TypeVar("T")


def wait_for(what: str, probe: Callable[[], T | None], timeout: float = 8.0) -> T:
    """Poll ``probe`` until it returns something truthy; fail naming ``what``."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = probe()
        if value:
            return value
        time.sleep(0.01)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def ros_environment(master_uri: str, home: Path) -> dict[str, str]:
    """The environment every process of a test run shares."""
    env = dict(os.environ)
    env.update(
        ROS_MASTER_URI=master_uri,
        ROS_IP="127.0.0.1",
        ROS_HOME=str(home),
        ROS_LOG_DIR=str(home / "log"),
        PYTHONUNBUFFERED="1",
    )
    env.pop("ROS_HOSTNAME", None)
    generated = str(GENERATED / "python")
    paths = [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p]
    if generated not in paths:
        paths.append(generated)
    env["PYTHONPATH"] = os.pathsep.join(paths)
    share = [p for p in env.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
    for extra in (str(GENERATED / "share"), "/usr/share"):
        if extra not in share:
            share.append(extra)
    env["ROS_PACKAGE_PATH"] = os.pathsep.join(share)
    return env


def master_answers(uri: str) -> bool:
    try:
        code, _, _ = xmlrpc.client.ServerProxy(uri).getPid("/probe")
    except OSError:
        return False
    return bool(code == 1)


class RosMaster:
    """A ``rosmaster --core`` of our own, and the processes started against it."""

    def __init__(self) -> None:
        self.home = Path(tempfile.mkdtemp(prefix="attention-ros-"))
        self.port = free_port()
        self.uri = f"http://127.0.0.1:{self.port}/"
        self.env = ros_environment(self.uri, self.home)
        self._procs: list[subprocess.Popen[str]] = []
        self._master: subprocess.Popen[str] | None = None

    def start(self, timeout: float = 15.0) -> None:
        self._master = subprocess.Popen(
            ["rosmaster", "--core", "-p", str(self.port)],
            env=self.env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
            text=True,
        )
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if master_answers(self.uri):
                return
            if self._master.poll() is not None:
                raise RuntimeError(f"rosmaster exited with {self._master.returncode}")
            time.sleep(0.05)
        raise RuntimeError(f"rosmaster did not answer on {self.uri} within {timeout} s")

    def spawn(
        self,
        args: Sequence[str],
        *,
        python: bool = True,
        extra_env: dict[str, str] | None = None,
    ) -> subprocess.Popen[str]:
        """Start a node under test; ``python`` runs ``args`` with this interpreter."""
        cmd = [sys.executable, *args] if python else list(args)
        env = dict(self.env, **(extra_env or {}))
        proc = subprocess.Popen(
            cmd,
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            start_new_session=True,
            text=True,
        )
        self._procs.append(proc)
        return proc

    def run(self, args: Sequence[str], timeout: float = 30.0) -> subprocess.CompletedProcess[str]:
        """Run a command to completion (e.g. ``rosservice call``) with the master's env."""
        return subprocess.run(
            list(args), env=self.env, capture_output=True, text=True, timeout=timeout, check=False
        )

    @staticmethod
    def stop_process(proc: subprocess.Popen[str], timeout: float = 5.0) -> str:
        """SIGINT the process group (as Ctrl-C would), then SIGKILL; return its output."""
        if proc.poll() is None:
            for sig, wait in ((signal.SIGINT, timeout), (signal.SIGKILL, timeout)):
                try:
                    os.killpg(proc.pid, sig)
                except ProcessLookupError:
                    break
                try:
                    proc.wait(wait)
                    break
                except subprocess.TimeoutExpired:
                    continue
        out = proc.stdout.read() if proc.stdout and not proc.stdout.closed else ""
        return out or ""

    def stop(self) -> None:
        for proc in self._procs:
            self.stop_process(proc)
        if self._master is not None:
            try:
                os.killpg(self._master.pid, signal.SIGTERM)
                self._master.wait(5)
            except (ProcessLookupError, subprocess.TimeoutExpired):
                os.killpg(self._master.pid, signal.SIGKILL)
