"""``ros_adapter.tools.launcher`` never leaves a process behind: not when its block ends or
fails, and not when SIGTERM (a ``timeout``), SIGINT (Ctrl-C) or SIGHUP (a closed
terminal) stops the program. Real processes throughout; what is left running is read
from /proc, as a person would look with ``pgrep``."""

from __future__ import annotations

import contextlib
import os
import re
import signal
import subprocess
import sys
import threading
from collections.abc import Iterator
from pathlib import Path

import pytest

from ros_adapter.tools.launcher import Launcher, master_answers, wait_for

from .harness import REPO

NODES = Path(__file__).parent / "nodes"
QUALITY_PROCESSES = ("rosmaster", "attention-node", "attention-sim")
URI = re.compile(r"http://127\.0\.0\.1:\d+/")
SIGNALS = (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)


def started_on(uri: str) -> list[tuple[int, str]]:
    """(PID, command line) of every process whose environment points at the master
    ``uri``, or that is ``rosmaster ... -p PORT`` for its port."""
    port = uri.rstrip("/").rsplit(":", 1)[-1]
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            env = (entry / "environ").read_bytes().split(b"\0")
            cmdline = (entry / "cmdline").read_bytes().split(b"\0")
        except OSError:  # gone meanwhile, or not ours to read
            continue
        words = [w.decode(errors="replace") for w in cmdline if w]
        is_master = any(Path(w).name == "rosmaster" for w in words[:2]) and (
            f"-p {port}" in " ".join(words)
        )
        if is_master or f"ROS_MASTER_URI={uri}".encode() in env:
            found.append((int(entry.name), " ".join(words)))
    return found


class Program:
    """A program under test in a session of its own, its output lines collected."""

    def __init__(self, args: list[str]) -> None:
        self.proc = subprocess.Popen(
            [sys.executable, *args],
            cwd=REPO,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            start_new_session=True,
        )
        self.lines: list[str] = []
        threading.Thread(target=self._drain, daemon=True).start()

    def _drain(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            self.lines.append(line)

    def master_uri(self, marker: str, timeout: float) -> str:
        """The master URI the program printed after ``marker``."""

        def printed() -> str | None:
            for line in self.lines:
                if line.startswith(marker) and (match := URI.search(line)):
                    return match.group(0)
            if self.proc.poll() is not None:
                raise AssertionError(f"exited with {self.proc.returncode}:\n{self.output()}")
            return None

        return wait_for(f"{marker} <uri> from the program", printed, timeout)

    def output(self) -> str:
        return "".join(self.lines)[-3000:]


@pytest.fixture
def programs() -> Iterator[list[Program]]:
    """Programs a test starts; whatever a failed test leaves running is killed by PID."""
    started: list[Program] = []
    yield started
    for prog in started:
        if prog.proc.poll() is None:
            os.killpg(prog.proc.pid, signal.SIGKILL)
            prog.proc.wait(10)
        uris = {m.group(0) for line in prog.lines if (m := URI.search(line))}
        for pid, _ in [p for uri in uris for p in started_on(uri)]:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(pid, signal.SIGKILL)


def stopped_by(prog: Program, sig: signal.Signals, uri: str) -> None:
    """Send ``sig`` to the program alone (as ``timeout`` does), then check it exits
    with 128 + ``sig`` and that nothing it started is left running (waited for: a
    process a loaded machine lets exit late is not one left behind)."""
    os.kill(prog.proc.pid, sig)
    assert prog.proc.wait(60) == 128 + sig, prog.output()
    try:
        wait_for("every process it started to end", lambda: not started_on(uri), 30.0)
    except TimeoutError:
        pytest.fail(f"left running after {sig.name}: {started_on(uri)}")
    assert not master_answers(uri)


@pytest.mark.parametrize("sig", SIGNALS, ids=lambda sig: sig.name)
def test_a_signal_stops_every_process_the_launcher_started(
    programs: list[Program], sig: signal.Signals
) -> None:
    prog = Program([str(NODES / "launcher_user.py")])
    programs.append(prog)
    uri = prog.master_uri("ready", 30.0)
    running = started_on(uri)
    assert any("rosmaster" in cmd for _, cmd in running), running
    assert any("status_publisher.py" in cmd for _, cmd in running), running
    stopped_by(prog, sig, uri)


def test_sigterm_stops_the_quality_benchmark_and_everything_it_started(
    programs: list[Program], tmp_path: Path
) -> None:
    """What a ``timeout`` does to the benchmark, once its master, node and simulator run.
    ``--no-lock``: waiting for another benchmark's lock would only delay the node."""
    prog = Program(
        [str(REPO / "benchmarks" / "quality.py"), "--quick", "--no-lock", "--out", str(tmp_path)]
    )
    programs.append(prog)
    uri = prog.master_uri("# ROS master at", 60.0)

    def all_up() -> bool:
        if prog.proc.poll() is not None:
            raise AssertionError(f"exited with {prog.proc.returncode}:\n{prog.output()}")
        cmds = [cmd for _, cmd in started_on(uri)]
        return all(any(name in cmd for cmd in cmds) for name in QUALITY_PROCESSES)

    wait_for("the master, the attention node and the simulator", all_up, 90.0)
    stopped_by(prog, signal.SIGTERM, uri)


def test_the_block_stops_everything_on_an_exception_and_restores_the_handlers() -> None:
    before = {sig: signal.getsignal(sig) for sig in SIGNALS}
    with pytest.raises(RuntimeError, match="boom"), Launcher.private() as launcher:
        launcher.start_master()
        child = launcher.start([sys.executable, str(NODES / "status_publisher.py")])
        assert signal.getsignal(signal.SIGTERM) != before[signal.SIGTERM]
        raise RuntimeError("boom")
    assert child.poll() is not None
    assert not master_answers(launcher.uri)
    assert started_on(launcher.uri) == []
    assert {sig: signal.getsignal(sig) for sig in before} == before
