"""attention-watch in a real terminal: tmux panes of 100x30 and 160x50 during a search.

A master of this module's own, the simulator (an empty room, so the search runs its
whole course) and the node run as separate processes; seeking is asked for through
``/overtAttention/set_mode``, and the watcher runs inside a detached tmux session of
the size under test. What the terminal shows (``tmux capture-pane -p``) must keep the
header on its first line and the search's step under way on screen, with the steps
done and to come folded. Each tmux server has a socket of its own (``-S``, in the
test's temporary folder), so no other tmux is touched; it is killed, and the watcher
with it, however the test ends (the launcher turns SIGTERM, SIGINT and SIGHUP into an
exception, so ``finally`` runs). Every process here runs this checkout's code
(``REPO`` first on the Python path). Without tmux the terminal tests are skipped.
"""

from __future__ import annotations

import os
import re
import shutil
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from ros_adapter.tools.tmux_pane import Pane

from .harness import REPO, WAIT_S, RosMaster, wait_for

TMUX = shutil.which("tmux")

SERVICE = "/overtAttention/set_mode"
WATCH = [sys.executable, "-m", "ros_adapter.tools.watch"]
STEP = re.compile(r"--> (h\d+ (?:look [+-]\d+|dwell \d+)) \[\*\]")
"""A sweep step under way, as the tree shows it."""


def checkout_env(ros: RosMaster) -> dict[str, str]:
    """The master's environment, with this checkout first on the Python path and no
    terminal size or tmux of the caller's (the pane's own size must be measured)."""
    env = dict(ros.env)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), env.get("PYTHONPATH", "")])
    for name in ("COLUMNS", "LINES", "TMUX", "TMUX_PANE"):
        env.pop(name, None)
    return env


def set_mode(ros: RosMaster, state: str) -> None:
    done = ros.run(["rosservice", "call", "--wait", SERVICE, state, "0", "0", "0"], 2 * WAIT_S)
    assert re.search(r"mode_set_success:\s*1", done.stdout), done.stdout + done.stderr


@pytest.fixture(scope="module")
def ros() -> Iterator[RosMaster]:
    """The simulator and the node on a master of our own; all stopped at the end."""
    with RosMaster.private() as ros:
        ros.env = checkout_env(ros)
        ros.start_master()
        scenario = str(REPO / "scenarios" / "nobody.yaml")
        ros.start([sys.executable, "-m", "ros_adapter.sim.main", "--scenario", scenario], "sim")
        node = [sys.executable, "-m", "ros_adapter.node.main"]
        ros.start([*node, "_platform:=simulator", "_initialMode:=disabled"], "node")
        yield ros


def searching(screen: list[str]) -> bool:
    """The header on the first line, the step under way with the steps done before it
    and those to come folded, and the header's target naming that step."""
    text = "\n".join(screen)
    step = STEP.search(text)
    return (
        screen[0].startswith("mode: seeking")
        and step is not None
        and screen[1].startswith(f"target: {step.group(1)} (step ")
        and re.search(r"✓ \d+ steps? done \(", text) is not None
        and re.search(r"… \d+ more \(", text) is not None
    )


@pytest.mark.skipif(TMUX is None, reason="tmux is not installed (scripts/setup.sh installs it)")
@pytest.mark.parametrize(("width", "height"), [(100, 30), (160, 50)])
def test_the_watcher_fits_a_terminal_during_a_search(
    ros: RosMaster, tmp_path: Path, width: int, height: int
) -> None:
    set_mode(ros, "seeking")  # a fresh search for each size
    pane = Pane(ros.env, tmp_path, width, height)
    seen: list[str] = []

    def shown() -> list[str] | None:
        seen[:] = pane.capture().rstrip("\n").split("\n")  # trailing blank lines dropped
        return seen if searching(seen) else None

    try:
        pane.start(WATCH, REPO)  # raises unless tmux made the pane exactly that size
        try:
            screen = wait_for("the watcher showing the search", shown, 2 * WAIT_S)
        except TimeoutError as err:
            raise AssertionError("the pane showed:\n" + "\n".join(seen)) from err
        assert len(screen) <= height
        assert "status: seeking/1" in screen[0]
        assert screen[2] == "state: searching"
    finally:
        pane.stop()


def test_once_into_a_pipe_prints_everything_unless_given_a_size(ros: RosMaster) -> None:
    set_mode(ros, "seeking")

    def printed() -> str | None:
        out = ros.run([*WATCH, "--once", "--no-colour"]).stdout
        return out if STEP.search(out) else None

    everything = wait_for("a snapshot of the search", printed)
    assert "more lines" not in everything
    assert "--> Report status [✓]" in everything
    cut = ros.run([*WATCH, "--once", "--no-colour", "--width", "60", "--height", "12"]).stdout
    lines = cut.rstrip("\n").split("\n")
    assert len(lines) == 12
    assert lines[0].startswith("mode: seeking")
    assert re.fullmatch(r"… \d+ more lines", lines[-1]), lines[-1]
    assert max(map(len, lines)) <= 60
