"""Start a ROS master and node processes, and never leave one behind.

The demo, the benchmarks and the ROS tests all run a master and nodes as separate
processes. Each node runs in a process group of its own (``start_new_session``), so a
Ctrl-C in the terminal reaches only the program that started it, which then stops the
nodes in order: SIGINT to each group (rospy's own shutdown, and the attention node
centres the head), SIGKILL if it does not exit, the master last. The catch is that a
group of its own also hides the nodes from a ``timeout``'s SIGTERM or a closed
terminal's SIGHUP, which is how a killed benchmark once left a ``rosmaster``, an
``attention-node`` and an ``attention-sim`` running for 20 minutes. So a
:class:`Launcher` used as a context manager turns SIGTERM, SIGINT and SIGHUP into a
:class:`Stopped` exception in the main thread, and stops everything it started on the
way out, whether the block ends normally, by an exception or by a signal.

The environment of a master of our own (:func:`ros_environment`) is ``127.0.0.1`` only,
a temporary ROS home, and the generated interface types under ``.venv/ros`` appended
(never prepended) to ``PYTHONPATH`` and ``ROS_PACKAGE_PATH``, so a sourced catkin
workspace still wins, as in ``scripts/env.sh``.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import tempfile
import time
import xmlrpc.client
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from types import FrameType, TracebackType
from typing import Any, Self, TypeVar
from urllib.parse import urlsplit

REPO = Path(__file__).resolve().parents[2]
GENERATED = REPO / ".venv" / "ros"
SIGNALS = (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)

T = TypeVar("T")


def wait_for(what: str, probe: Callable[[], T | None], timeout: float = 8.0) -> T:
    """Poll ``probe`` until it returns something truthy, and return that.

    Everything here starts asynchronously (a master, a node, a subscriber), so callers
    wait for an observable sign rather than sleep; the error names ``what`` was awaited.
    """
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = probe()
        if value:
            return value
        time.sleep(0.01)
    raise TimeoutError(f"timed out after {timeout} s waiting for {what}")


def free_port() -> int:
    """A TCP port nobody listens on now, so that our master never meets another's."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def ros_environment(master_uri: str, home: Path) -> dict[str, str]:
    """The environment every process of one run shares: this master, ``home`` as ROS home."""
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
    """Whether a ROS master answers at ``uri`` (a listening port alone is not enough)."""
    try:
        with xmlrpc.client.ServerProxy(uri) as master:
            reply: Any = master.getPid("/launcher")
    except (OSError, xmlrpc.client.Error):
        return False
    return bool(reply[0] == 1)


def stop_process(
    proc: subprocess.Popen[str], sig: int = signal.SIGINT, timeout: float = 8.0
) -> str:
    """Send ``sig`` to the process's group (SIGINT: as Ctrl-C would), then SIGKILL if it
    has not exited within ``timeout``; return what is left in its output pipe."""
    for signum in (sig, signal.SIGKILL):
        if proc.poll() is not None:
            break
        try:
            os.killpg(proc.pid, signum)
        except ProcessLookupError:
            break
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            continue
    out = ""
    if proc.stdout and not proc.stdout.closed:
        out = proc.stdout.read() or ""
        proc.stdout.close()
    return out


def alive(pid: int) -> bool:
    """Whether a process ``pid`` exists (not necessarily a child of ours)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def wait_gone(pid: int, timeout: float) -> bool:
    """Whether ``pid`` has exited within ``timeout`` seconds."""
    deadline = time.monotonic() + timeout
    while alive(pid):
        if time.monotonic() >= deadline:
            return False
        time.sleep(0.05)
    return True


def stop_pid(pid: int) -> None:
    """SIGINT to ``pid`` (a node's clean shutdown), SIGKILL if it is still there: for a
    process that is not our child (:func:`processes_using`; a child: :func:`stop_process`)."""
    for sig, wait in ((signal.SIGINT, 8.0), (signal.SIGKILL, 2.0)):
        try:
            os.kill(pid, sig)
        except ProcessLookupError:
            return
        if wait_gone(pid, wait):
            return


def processes_using(master_uri: str, but: Sequence[int] = ()) -> list[int]:
    """PIDs of processes whose environment points at ``master_uri`` (this one and those
    in ``but`` left out): a run's own processes, when its master's port is its own."""
    skip = {os.getpid(), *but}
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) in skip:
            continue
        try:
            env = (entry / "environ").read_bytes()
        except OSError:
            continue
        if f"ROS_MASTER_URI={master_uri}".encode() in env.split(b"\0"):
            found.append(int(entry.name))
    return found


class Stopped(KeyboardInterrupt):
    """SIGTERM, SIGINT or SIGHUP arrived while a :class:`Launcher` was active.

    A KeyboardInterrupt, so that whatever already handles Ctrl-C (pytest, an ``except
    KeyboardInterrupt``) handles a ``timeout`` or a closed terminal the same way.
    """

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum

    @property
    def exit_code(self) -> int:
        """The shell's convention for death by this signal (143 for SIGTERM)."""
        return 128 + self.signum


class Launcher:
    """A ROS master (ours or one that already answers) and the processes started on it.

    ``env`` is every process's environment (``ROS_MASTER_URI`` names the master);
    ``log_dir`` holds ``<name>.log`` for processes started with a log. As a context
    manager it stops them all at the end, and on SIGTERM, SIGINT and SIGHUP (enter it in
    the main thread: only that one may install signal handlers).
    """

    def __init__(self, env: Mapping[str, str], log_dir: Path) -> None:
        self.env = dict(env)
        self.uri = self.env["ROS_MASTER_URI"]
        self.log_dir = log_dir
        self.master: subprocess.Popen[str] | None = None
        self.procs: list[subprocess.Popen[str]] = []
        self._previous: dict[int, signal._HANDLER] = {}
        self._stopping = False

    @classmethod
    def private(cls, home: Path | None = None) -> Self:
        """For a master of our own on a free port, with ``home`` (default: a new temporary
        folder) as ROS home and log folder, so a run never meets another's nodes."""
        home = home or Path(tempfile.mkdtemp(prefix="attention-ros-"))
        return cls(ros_environment(f"http://127.0.0.1:{free_port()}/", home), home)

    @property
    def home(self) -> Path:
        return Path(self.env["ROS_HOME"])

    @property
    def port(self) -> int:
        return urlsplit(self.uri).port or 11311

    # -- the master ----------------------------------------------------------------

    def start_master(self, timeout: float = 15.0) -> None:
        """``rosmaster --core`` on our URI's port, logged to ``master.log``; wait until it
        answers (a process that runs is not yet a master that answers)."""
        master = self.master = self._popen(["rosmaster", "--core", "-p", str(self.port)], "master")

        def answers() -> bool:
            if master.poll() is not None:
                raise RuntimeError(f"rosmaster exited with {master.returncode} (see master.log)")
            return master_answers(self.uri)

        wait_for(f"rosmaster to answer on {self.uri}", answers, timeout)

    def ensure_master(self) -> bool:
        """Use the master that answers at our URI, or start one; True if we started it."""
        if master_answers(self.uri):
            return False
        self.start_master()
        return True

    # -- processes -----------------------------------------------------------------

    def start(self, cmd: Sequence[str], log: str | None = None) -> subprocess.Popen[str]:
        """Start ``cmd`` in a process group of its own, its output (stdout and stderr) to
        ``<log_dir>/<log>.log``, or with ``log`` None to a pipe the caller must read (an
        undrained pipe fills up and blocks the process: long runs should log)."""
        proc = self._popen(cmd, log)
        self.procs.append(proc)
        return proc

    def stop(self, proc: subprocess.Popen[str]) -> str:
        """Stop one process we started (:func:`stop_process`); return its unread output."""
        out = stop_process(proc)
        self.procs = [p for p in self.procs if p is not proc]
        return out

    def stop_all(self) -> None:
        """Every process in reverse start order, so each can still talk to what it
        depends on while it shuts down; the master last, if it is ours."""
        for proc in reversed(self.procs):
            self.stop(proc)
        if self.master is not None:
            stop_process(self.master, signal.SIGTERM, 5.0)
            self.master = None

    def _popen(self, cmd: Sequence[str], log: str | None) -> subprocess.Popen[str]:
        if log is None:
            return subprocess.Popen(
                list(cmd),
                env=self.env,
                stdin=subprocess.DEVNULL,
                stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT,
                start_new_session=True,
                text=True,
            )
        self.log_dir.mkdir(parents=True, exist_ok=True)
        with open(self.log_dir / f"{log}.log", "a", encoding="utf-8") as out:
            return subprocess.Popen(
                list(cmd),
                env=self.env,
                stdin=subprocess.DEVNULL,
                stdout=out,
                stderr=subprocess.STDOUT,
                start_new_session=True,
                text=True,
            )

    # -- signals -------------------------------------------------------------------

    def __enter__(self) -> Self:
        self._stopping = False
        for sig in SIGNALS:
            self._previous[sig] = signal.signal(sig, self._on_signal)
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self._stopping = True  # a second signal must not cut the clean-up short
        try:
            self.stop_all()
        finally:
            for sig, previous in self._previous.items():
                if previous is not None:  # None: a handler from C, which we cannot restore
                    signal.signal(sig, previous)
            self._previous.clear()

    def _on_signal(self, signum: int, _frame: FrameType | None) -> None:
        if self._stopping:
            return
        self._stopping = True
        raise Stopped(signum)
