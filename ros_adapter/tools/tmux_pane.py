"""A detached tmux session of a fixed size, on a tmux server of its own.

``readme_picture`` runs the demo in one to photograph the live tree at a known
terminal size. The server's socket (``-S``) is in a folder of the caller's, so no other
tmux is touched; :meth:`Pane.stop` ends the program in the pane as Ctrl-C would, then
the server, then the program itself if it is still there.
"""

from __future__ import annotations

import contextlib
import os
import shlex
import shutil
import signal
import subprocess
import time
from collections.abc import Mapping, Sequence
from pathlib import Path

from .launcher import wait_gone


class Pane:
    """One tmux session, ``width`` × ``height``, running one command in ``folder``'s
    server (``folder/tmux.socket``), with ``env`` as its environment."""

    NAME = "pane"

    def __init__(self, env: Mapping[str, str], folder: Path, width: int, height: int) -> None:
        tmux = shutil.which("tmux")
        if tmux is None:
            raise FileNotFoundError("tmux is not installed (scripts/setup.sh installs it)")
        conf = folder / "tmux.conf"
        # no status line: the pane is the whole terminal; a program that ends stays readable
        conf.write_text("set -g status off\nset -g remain-on-exit on\n", encoding="utf-8")
        self.socket = folder / "tmux.socket"
        self.base = [tmux, "-S", str(self.socket), "-f", str(conf)]
        self.env = dict(env)
        self.width, self.height = width, height
        self.pid: int | None = None

    def start(self, cmd: Sequence[str], cwd: Path) -> None:
        """The session, running ``cmd`` in ``cwd``; its process id kept for :meth:`stop`."""
        size = ["-x", str(self.width), "-y", str(self.height)]
        self.tmux("new-session", "-d", "-s", self.NAME, *size, "-c", str(cwd), shlex.join(cmd))
        self.pid = int(self.tmux("display-message", "-p", "-t", self.NAME, "#{pane_pid}"))
        shown = self.tmux("display-message", "-p", "-t", self.NAME, "#{pane_width}x#{pane_height}")
        if shown.strip() != f"{self.width}x{self.height}":
            raise RuntimeError(f"tmux made a {shown.strip()} pane, not {self.width}x{self.height}")

    def tmux(self, *args: str) -> str:
        done = subprocess.run(
            [*self.base, *args], env=self.env, capture_output=True, text=True, timeout=10
        )
        if done.returncode != 0:
            raise RuntimeError(f"tmux {' '.join(args)}: {done.stderr.strip()}")
        return done.stdout

    def capture(self, colour: bool = False) -> str:
        """What the pane shows now, with its colours' escape sequences if ``colour``."""
        return self.tmux("capture-pane", "-p", *(["-e"] if colour else []), "-t", self.NAME)

    def dead(self) -> bool:
        """Whether the pane's program has ended (the pane stays: remain-on-exit)."""
        return self.tmux("display-message", "-p", "-t", self.NAME, "#{pane_dead}").strip() == "1"

    def stop(self, timeout: float = 20.0) -> None:
        """Ctrl-C to the pane's program and up to ``timeout`` for it to end (it stops what
        it started), then the server and its socket, then SIGKILL if it is still there."""
        if self.pid is not None and self.socket.exists():
            try:
                self.tmux("send-keys", "-t", self.NAME, "C-c")
                deadline = time.monotonic() + timeout
                while not self.dead() and time.monotonic() < deadline:
                    time.sleep(0.1)
            except (RuntimeError, subprocess.TimeoutExpired):
                pass  # the server is gone already: the program got its hang-up
        subprocess.run([*self.base, "kill-server"], env=self.env, capture_output=True, timeout=10)
        self.socket.unlink(missing_ok=True)
        if self.pid is not None and not wait_gone(self.pid, 5.0):
            with contextlib.suppress(ProcessLookupError):
                os.kill(self.pid, signal.SIGKILL)
        self.pid = None
