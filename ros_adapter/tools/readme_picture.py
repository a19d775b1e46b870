"""The README's picture of the live tree, from a real run: ``scripts/readme-picture.sh``.

It starts a ROS master of its own (a free port, a temporary ROS home), runs this
checkout's demo in its social phase inside a detached tmux session of a fixed size
(110 × 48 by default), waits until the phase is under way (the narration on screen, the
head turned to the visitor who speaks, the whole tree drawn), captures the pane with
its colours (``tmux capture-pane -p -e``) and draws it into ``docs/img/live-tree.png``
(:mod:`ros_adapter.tools.ansi_image`). Then, and also on a failure, Ctrl-C, SIGTERM or
SIGHUP, it stops the demo (as Ctrl-C would: it stops the node and the simulator it
started), the tmux server, anything still using its master, and the master.
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

from trees.screen import visible

from .ansi_image import render
from .launcher import REPO, Launcher, Stopped, processes_using, stop_pid
from .tmux_pane import Pane

OUT = REPO / "docs" / "img" / "live-tree.png"
DEMO = [sys.executable, "-m", "ros_adapter.tools.demo", "--mode", "social"]
SETTLE_S = 1.0
"""How long after the head first turns to the speaker the picture is taken: the tree's
header then names where it is looking."""


def under_way(screen: str) -> bool:
    """The social phase as a newcomer should see it: the narration with what to watch
    for, the head turned to the visitor who speaks, and the live tree drawn whole."""
    lines = screen.split("\n")
    return (
        lines[0].startswith("attention-demo")
        and "--- social:" in screen
        and "watch for" in screen
        and "looking at person 2 (speaking: 2)" in screen
        and any(line.startswith("mode: social") and "social/2" in line for line in lines)
        and "--> Report status" in screen
    )


class PictureRun(Launcher):
    """A master of our own and the demo in a tmux pane; stopping it stops the pane (and
    with it the demo and what the demo started) before the master."""

    pane: Pane | None = None

    def stop_all(self) -> None:
        try:
            if self.pane is not None:
                self.pane.stop()
            master = [self.master.pid] if self.master is not None else []
            for pid in processes_using(self.uri, but=master):  # what the demo left behind
                stop_pid(pid)
        finally:
            super().stop_all()


def photograph(run: PictureRun, width: int, height: int, timeout: float) -> str:
    """The pane's coloured text once the social phase is under way."""
    env = dict(run.env)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), env.get("PYTHONPATH", "")])
    for name in ("COLUMNS", "LINES", "TMUX", "TMUX_PANE"):
        env.pop(name, None)  # the pane's own size must be measured
    run.pane = Pane(env, run.home, width, height)
    run.pane.start(DEMO, REPO)
    first: float | None = None
    shown = ""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if run.pane.dead():
            raise RuntimeError("the demo ended early; it showed:\n" + shown)
        captured = run.pane.capture(colour=True)
        shown = visible(captured)
        if under_way(shown):
            first = time.monotonic() if first is None else first
            if time.monotonic() - first >= SETTLE_S:
                return captured
        time.sleep(0.2)
    raise TimeoutError(f"no social phase under way after {timeout} s; the pane showed:\n{shown}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="readme-picture", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=OUT, help=f"the picture (default {OUT})")
    parser.add_argument("--width", type=int, default=110, help="the pane's columns")
    parser.add_argument("--height", type=int, default=48, help="the pane's lines")
    parser.add_argument("--font-size", type=int, default=14, help="pixels")
    parser.add_argument("--timeout", type=float, default=120.0, help="seconds to wait for it")
    args = parser.parse_args(argv)
    home = Path(tempfile.mkdtemp(prefix="attention-picture-"))
    try:
        with PictureRun.private(home) as run:
            run.start_master()
            captured = photograph(run, args.width, args.height, args.timeout)
    except Stopped as stop:
        print(f"readme-picture: stopped by {stop}; everything it started is stopped")
        return stop.exit_code
    except KeyboardInterrupt:
        return 130
    except (RuntimeError, TimeoutError, FileNotFoundError) as err:
        print(f"readme-picture: {err}\n(logs in {home})", file=sys.stderr)
        return 1
    shutil.rmtree(home, ignore_errors=True)
    image = render(captured, args.width, args.height, font_size=args.font_size)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    image.save(args.out, optimize=True)
    pane = f"{args.width} x {args.height}"
    print(f"{args.out}: {image.width} x {image.height} px, from a {pane} pane")
    return 0


if __name__ == "__main__":
    sys.exit(main())
