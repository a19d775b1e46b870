"""``/overtAttention/look_at`` on a real master: a point in any frame, looked at.

A master of its own (as ``test_faults``), the simulator (which publishes ``odom`` ->
``base_link`` on ``/tf`` from its base pose) in an empty room, the attention node, and
``rostopic echo`` recorders of ``/overtAttention/look_at/status`` and
``/overtAttention/mode``. Points are sent with ``rostopic pub``. Whether the robot
looks at a point is judged from the simulator's ground truth (its ``--log`` JSON
lines: head angles and base pose), as the camera ray's aim error against the point in
``odom`` (:func:`attention_bt.model.kinematics.aim_error`), never from what the node
says about itself; the node's log is read only for why it refused a point.

The module's tests share one rig and run in file order: the point in ``base_link`` is
sent after a location request behind the robot has turned the base, so that the two
frames differ.
"""

from __future__ import annotations

import json
import math
import statistics
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.model.kinematics import aim_error

from .harness import REPO, RosMaster, wait_for

VENV_BIN = REPO / ".venv" / "bin"
LOOK_AT = "/overtAttention/look_at"
LOOK_AT_STATUS = "/overtAttention/look_at/status"
MODE = "/overtAttention/mode"
AIM_TOLERANCE_DEG = 1.0
SETTLE_S = 1.0  # after status 2: the head model's lag dies out
Point3 = tuple[float, float, float]


def _read(path: Path) -> str:
    return path.read_text(encoding="utf-8", errors="replace") if path.exists() else ""


def statuses(path: Path) -> list[tuple[str, int]]:
    """``rostopic echo -p`` lines of a cssr_system/Status topic: (state, value) each."""
    out = []
    for line in _read(path).splitlines():
        parts = line.split(",")
        if len(parts) == 3 and parts[0].isdigit() and parts[2].strip().isdigit():
            out.append((parts[1], int(parts[2])))
    return out


def head(record: dict[str, Any]) -> HeadAngles:
    h = record["head"]
    return HeadAngles(math.radians(h["yaw_deg"]), math.radians(h["pitch_deg"]))


def pose(record: dict[str, Any]) -> Pose2D:
    b = record["base"]
    return Pose2D.from_wire(b["x"], b["y"], b["theta_deg"])


def in_odom(p: Point3, base: Pose2D) -> Point3:
    """A point given in ``base_link`` in ``odom``, the base at ``base``."""
    c, s = math.cos(base.theta), math.sin(base.theta)
    return (base.x + c * p[0] - s * p[1], base.y + s * p[0] + c * p[1], p[2])


def error_deg(record: dict[str, Any], point: Point3) -> float:
    return math.degrees(aim_error(head(record), pose(record), point))


@dataclass
class Rig:
    ros: RosMaster
    truth_log: Path
    node_log: Path
    look_at_log: Path
    mode_log: Path

    def truth(self) -> list[dict[str, Any]]:
        out = []
        for raw in _read(self.truth_log).splitlines():
            try:
                out.append(json.loads(raw))
            except json.JSONDecodeError:
                continue  # a line being written
        return out

    def look_at_statuses(self) -> list[tuple[str, int]]:
        return statuses(self.look_at_log)

    def modes(self) -> list[tuple[str, int]]:
        return statuses(self.mode_log)

    def look_at(self, frame: str, p: Point3) -> None:
        """Publish one PointStamped (stamp 0: the newest transform)."""
        msg = f"{{header: {{frame_id: '{frame}'}}, point: {{x: {p[0]}, y: {p[1]}, z: {p[2]}}}}}"
        reply = self.ros.run(
            ["rostopic", "pub", "-1", LOOK_AT, "geometry_msgs/PointStamped", msg], 30
        )
        assert reply.returncode == 0, reply.stdout + reply.stderr

    def set_mode(self, state: str, *xyz: float) -> None:
        args = [str(v) for v in (xyz or (0.0, 0.0, 0.0))]
        reply = self.ros.run(["rosservice", "call", "/overtAttention/set_mode", "--", state, *args])
        assert "mode_set_success: 1" in reply.stdout, reply.stdout + reply.stderr

    def reached(self, status: tuple[str, int], since: int) -> bool:
        """``status`` on /overtAttention/mode after a 1 (the new request's) since ``since``."""
        seen = self.modes()[since:]
        start = next((i for i, s in enumerate(seen) if s == (status[0], 1)), None)
        return start is not None and status in seen[start:]

    def wait_for_look_at(self, value: int, since: int, timeout: float = 20.0) -> None:
        wait_for(
            f"look_at/{value}",
            lambda: ("look_at", value) in self.look_at_statuses()[since:],
            timeout,
        )

    def settled_errors(self, point: Point3, samples: int = 5) -> list[float]:
        """The aim errors (degrees) of the ``samples`` truth records (0.5 s) up to
        :data:`SETTLE_S` after now, on the simulator's clock (the records' ``t``): the
        head's lag has died out by then, however late a loaded machine lets this
        process see the status or the records."""
        now = self.truth()[-1]["t"]  # the status has come: the simulator is there or later

        def settled() -> list[dict[str, Any]] | None:
            records = self.truth()
            if records[-1]["t"] < now + SETTLE_S:
                return None
            return [r for r in records if r["t"] <= now + SETTLE_S][-samples:]

        records = wait_for(f"{SETTLE_S} s of the simulator's clock", settled)
        assert len(records) == samples
        return [error_deg(r, point) for r in records]


@pytest.fixture(scope="module")
def rig() -> Iterator[Rig]:
    with RosMaster.private() as ros:
        ros.start_master()
        log = ros.log_dir
        truth = log / "truth.jsonl"
        scenario = str(REPO / "scenarios" / "nobody.yaml")
        ros.start(
            [str(VENV_BIN / "attention-sim"), "--scenario", scenario, "--log", str(truth)], "sim"
        )
        ros.start([str(VENV_BIN / "attention-node"), "_platform:=simulator"], "node")
        ros.start(["rostopic", "echo", "-p", LOOK_AT_STATUS], "look_at_status")
        ros.start(["rostopic", "echo", "-p", MODE], "mode")
        rig = Rig(ros, truth, log / "node.log", log / "look_at_status.log", log / "mode.log")
        wait_for("the node's first status", lambda: rig.modes(), 40)
        wait_for("the ground truth", lambda: rig.truth(), 20)
        yield rig


def test_a_point_in_an_unknown_frame_is_refused_and_changes_nothing(
    rig: Rig, record_property: Any
) -> None:
    wait_for("disabled/2 (the initial mode)", lambda: ("disabled", 2) in rig.modes(), 20)
    looked, moded = len(rig.look_at_statuses()), len(rig.modes())
    rig.look_at("no_such_frame", (2.0, 0.0, 1.2))
    wait_for("the refusal in the node's log", lambda: "look_at refused" in _read(rig.node_log))
    said = next(ln for ln in _read(rig.node_log).splitlines() if "look_at refused" in ln)
    assert "no_such_frame" in said and "odom" in said, said
    record_property("refusal", said)
    # a second of the node's ticks after the refusal (it publishes its mode once a
    # tick): counted, not slept, so a slow machine waits as many ticks as a fast one
    after = len(rig.modes())
    wait_for("20 more ticks", lambda: len(rig.modes()) >= after + 20)
    assert rig.look_at_statuses()[looked:] == []  # no look_at status at all, so no 2
    assert set(rig.modes()[moded:]) == {("disabled", 2)}  # the mode did not change


def test_a_point_in_odom_is_looked_at_within_a_degree_and_mode_reports_location(
    rig: Rig, record_property: Any
) -> None:
    point = (2.0, 1.0, 1.2)  # ahead-left, as high as a face
    looked, moded = len(rig.look_at_statuses()), len(rig.modes())
    rig.look_at("odom", point)
    rig.wait_for_look_at(2, looked)
    errors = rig.settled_errors(point)
    record_property("aim_error_deg", max(errors))
    assert max(errors) <= AIM_TOLERANCE_DEG, errors
    seen = rig.look_at_statuses()[looked:]
    assert set(seen) <= {("look_at", 1), ("look_at", 2)}, set(seen)
    # /overtAttention/mode says location, 1 then 2, as for a set_mode location request
    reported = rig.modes()[moded:]
    assert ("location", 2) in reported
    assert set(reported) <= {("disabled", 2), ("location", 1), ("location", 2)}
    first = reported.index(("location", 2))
    assert ("location", 1) in reported[:first]
    assert "cssr_system/Status" in rig.ros.run(["rostopic", "type", MODE]).stdout
    assert "cssr_system/Status" in rig.ros.run(["rostopic", "type", LOOK_AT_STATUS]).stdout


def test_a_point_in_base_link_after_the_base_turned_is_looked_at_within_a_degree(
    rig: Rig, record_property: Any
) -> None:
    # A location request behind the robot: the base turns, so base_link is not odom.
    moded = len(rig.modes())
    rig.set_mode("location", -2.0, -0.6, 1.2)
    wait_for("location/2 behind", lambda: rig.reached(("location", 2), moded), 30)
    looked, ticked = len(rig.look_at_statuses()), len(rig.modes())
    wait_for("10 more ticks", lambda: len(rig.modes()) >= ticked + 10)
    assert rig.look_at_statuses()[looked:] == [], "look_at status for a set_mode request"
    base = pose(rig.truth()[-1])
    assert abs(math.degrees(base.theta)) > 90.0, base  # the base has turned
    given = (2.0, 0.6, 1.0)  # ahead-left of the base as it now stands
    point = in_odom(given, base)
    assert math.dist(point[:2], given[:2]) > 3.0  # the frames differ
    rig.look_at("base_link", given)
    rig.wait_for_look_at(2, looked)
    errors = rig.settled_errors(point)
    record_property("aim_error_deg", max(errors))
    assert max(errors) <= AIM_TOLERANCE_DEG, errors
    still = pose(rig.truth()[-1])
    assert math.dist((still.x, still.y), (base.x, base.y)) < 1e-3
    assert abs(math.degrees(still.theta - base.theta)) < 0.5, "the base turned for a point ahead"
    assert statistics.median(errors) <= AIM_TOLERANCE_DEG
