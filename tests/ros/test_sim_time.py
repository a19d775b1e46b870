"""Simulated time, as under Gazebo: ``/use_sim_time`` true and ``/clock`` published.

A master of its own (``/use_sim_time`` is global: it would change every other test's
nodes), a test node publishing ``/clock`` (:mod:`tests.ros.nodes.clock_publisher`), the
simulator, the attention node and a recorder of its statuses stamped with the
simulated time they arrived at. Every mode is asked for through the real service and
must reach its status; the statuses come at the tick rate of the simulated clock; and
when the clock jumps back (a simulator reset) the node keeps running and the mode
works again.
"""

from __future__ import annotations

import json
import signal
import statistics
import subprocess
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from .harness import REPO, RosMaster, wait_for

VENV_BIN = REPO / ".venv" / "bin"
NODES = Path(__file__).resolve().parent / "nodes"
TICK_RATE_HZ = 20.0  # the configured tick rate (config/overtAttentionConfiguration.ini)


class Recorded:
    """The status recorder's lines, read from its log file."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def lines(self) -> list[dict[str, Any]]:
        if not self.path.exists():
            return []
        out = []
        for raw in self.path.read_text(encoding="utf-8").splitlines():
            try:
                line = json.loads(raw)
            except json.JSONDecodeError:
                continue
            if isinstance(line, dict) and "state" in line:
                out.append(line)
        return out

    def mark(self) -> int:
        """How many statuses have arrived so far (to look only at later ones)."""
        return len(self.lines())

    def first(self, state: str, value: int, since: int) -> dict[str, Any] | None:
        for line in self.lines()[since:]:
            if line["state"] == state and line["value"] == value:
                return line
        return None

    def latest_time(self) -> float:
        lines = self.lines()
        return float(lines[-1]["t"]) if lines else 0.0


Fixture = tuple[RosMaster, Recorded, subprocess.Popen[str], subprocess.Popen[str]]
"""The master, the status recording, the clock publisher and the attention node."""


@pytest.fixture(scope="module")
def sim_time() -> Iterator[Fixture]:
    with RosMaster.private() as ros:
        ros.start_master()
        assert ros.run(["rosparam", "set", "/use_sim_time", "true"]).returncode == 0
        clock = ros.start([str(VENV_BIN / "python"), str(NODES / "clock_publisher.py")], "clock")
        log = ros.log_dir
        wait_for("the clock", lambda: "ready" in _read(log / "clock.log"), 20)
        ros.start(
            [
                str(VENV_BIN / "attention-sim"),
                "--scenario",
                str(REPO / "scenarios" / "one_person.yaml"),
                "--seed",
                "1",
            ],
            "sim",
        )
        wait_for("the simulator", lambda: "attention-sim ready" in _read(log / "sim.log"), 30)
        node = ros.start([str(VENV_BIN / "attention-node"), "_platform:=simulator"], "node")
        ros.start([str(VENV_BIN / "python"), str(NODES / "status_recorder.py")], "status")
        recorded = Recorded(log / "status.log")
        wait_for("statuses", lambda: len(recorded.lines()) > 10, 40)
        yield ros, recorded, clock, node


def _read(path: Path) -> str:
    return path.read_text(encoding="utf-8", errors="replace") if path.exists() else ""


def set_mode(ros: RosMaster, state: str, *xyz: float) -> None:
    args = [str(v) for v in (xyz or (0.0, 0.0, 0.0))]
    # "--": a negative coordinate is not an option
    reply = ros.run(["rosservice", "call", "/overtAttention/set_mode", "--", state, *args], 30)
    assert "mode_set_success: 1" in reply.stdout, reply.stdout + reply.stderr


def reach(recorded: Recorded, state: str, value: int, since: int, timeout: float) -> None:
    wait_for(f"{state}/{value}", lambda: recorded.first(state, value, since), timeout)


@pytest.mark.parametrize(
    ("state", "xyz", "value", "timeout"),
    [
        ("location", (1.5, 1.0, 0.8), 2, 20.0),  # a point on the left at table height
        ("social", (), 2, 20.0),  # the person 1.5 m ahead: engaged
        ("scanning", (), 2, 30.0),  # ...and met while scanning (they look at the robot)
        ("seeking", (), 2, 40.0),  # ...and found by the search
        ("disabled", (), 2, 20.0),  # head centred
    ],
)
def test_every_mode_works_on_simulated_time(
    sim_time: Fixture, state: str, xyz: tuple[float, ...], value: int, timeout: float
) -> None:
    ros, recorded, _, node = sim_time
    since = recorded.mark()
    set_mode(ros, state, *xyz)
    reach(recorded, state, value, since, timeout)
    assert node.poll() is None


CLOCK_STEP_S = 1.0 / 200.0
"""/clock's step (tests.ros.nodes.clock_publisher at 200 Hz): the recorder's simulated
time of an arrival is that much coarse."""


def test_status_comes_at_the_tick_rate_of_the_simulated_clock(
    sim_time: Fixture, record_property: Any
) -> None:
    _, recorded, _, _ = sim_time
    start = recorded.latest_time()
    wait_for("5 s of simulated time", lambda: recorded.latest_time() > start + 5.0, 60)
    stamps = [line["t"] for line in recorded.lines() if start < line["t"] <= start + 5.0]
    # Never faster than the tick rate in simulated seconds (rospy.Rate sleeps on /clock
    # and never wakes early; 10 %: a status or two at the window's ends) ...
    assert len(stamps) / 5.0 <= 1.1 * TICK_RATE_HZ, len(stamps)
    # ... and at it: most statuses a tick apart. Not a count over the window, which a
    # loaded machine lowers (a node woken more than two ticks late skips a tick, and
    # /clock runs at wall speed); each interval is blurred by the clock's step at both
    # ends and by the delivery to the recorder
    intervals = [b - a for a, b in zip(stamps, stamps[1:], strict=False)]
    typical = statistics.median(intervals)
    record_property("status_hz", {"count": len(stamps) / 5.0, "typical": 1.0 / typical})
    assert typical == pytest.approx(1.0 / TICK_RATE_HZ, abs=2 * CLOCK_STEP_S), intervals


def test_the_node_keeps_running_when_the_clock_jumps_back(sim_time: Fixture) -> None:
    ros, recorded, clock, node = sim_time
    since = recorded.mark()
    set_mode(ros, "location", 2.0, -0.6, 1.6)
    reach(recorded, "location", 2, since, 20)
    before = recorded.latest_time()
    clock.send_signal(signal.SIGUSR1)  # the clock goes back 5 s
    wait_for("the jump", lambda: "jumped" in _read(ros.log_dir / "clock.log"), 10)
    wait_for("statuses after the jump", lambda: recorded.latest_time() < before - 1.0, 20)
    after_jump = recorded.latest_time()
    wait_for("2 s of statuses", lambda: recorded.latest_time() > after_jump + 2.0, 30)
    assert node.poll() is None, "the node exited after the clock jumped back"
    assert "the clock jumped back" in _read(ros.log_dir / "node.log")
    since = recorded.mark()
    set_mode(ros, "location", 1.5, 1.0, 0.8)  # and a mode still works from there
    reach(recorded, "location", 2, since, 20)
    assert node.poll() is None
