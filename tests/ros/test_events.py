"""``/overtAttention/events`` on a real master, with the simulator, and a py_trees
controller that waits on them (:class:`ros_adapter.clients.WaitForAttentionEvent`).

One silent person 1.5 m away at 40 deg to the robot's right, looking at it: out of view
of the centred head, so seeking finds her at its first head angle (-40 deg), and social
mode, the head then on her, engages with her. The simulator is as the robot is
(latencies, misses, head lag), but her label never changes and no false face appears.
The node, the simulator and the test process are each a node of the session's master.
"""

from __future__ import annotations

import contextlib
import math
import subprocess
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from .harness import REPO, WAIT_S, RosMaster, wait_for

VENV_BIN = REPO / ".venv" / "bin"
EVENTS = "/overtAttention/events"
HEAD = "/pepper_dcm/Head_controller/follow_joint_trajectory"
RIGHT = (1.5 * math.cos(math.radians(-40.0)), 1.5 * math.sin(math.radians(-40.0)))
SCENARIO = f"""\
name: right
description: one silent person 1.5 m away at 40 deg to the right, looking at the robot
seed: 0
robot: {{x: 0.0, y: 0.0, theta_deg: 0.0}}
people:
  - id: "1"
    position: [{RIGHT[0]:.3f}, {RIGHT[1]:.3f}]
    face_height: 1.6
    looking: true
realism: {{label_change_s: 0, false_positive_rate: 0}}  # her label stays "1"
"""


class Events:
    """Every event the test process receives, with its arrival time."""

    def __init__(self) -> None:
        import rospy
        from attention_msgs.msg import AttentionEvent

        self.lock = threading.Lock()
        self.received: list[tuple[float, Any]] = []
        self.sub = rospy.Subscriber(EVENTS, AttentionEvent, self._event, queue_size=100)

    def _event(self, msg: Any) -> None:
        with self.lock:
            self.received.append((time.monotonic(), msg))

    def summary(self) -> list[str]:
        """One line per event received: for a failing assertion's message."""
        with self.lock:
            return [
                f"{m.header.stamp.to_sec():.2f} {m.kind} {m.person!r} yaw {math.degrees(m.yaw):.1f}"
                for _, m in self.received
            ]

    def of(self, kind: str, since: float = 0.0) -> list[Any]:
        with self.lock:
            return [m for t, m in self.received if t >= since and m.kind == kind]


@pytest.fixture(scope="module")
def node(ros_node: RosMaster, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Events]:
    """The node (disabled), then the simulator with the person on the right."""
    import rospy

    scenario = tmp_path_factory.mktemp("events") / "right.yaml"
    scenario.write_text(SCENARIO, encoding="utf-8")
    procs: list[subprocess.Popen[str]] = []
    try:
        procs.append(
            ros_node.spawn(
                [
                    str(VENV_BIN / "attention-node"),
                    "_platform:=simulator",
                    "_initialMode:=disabled",
                ],
                python=False,
            )
        )
        rospy.wait_for_service("/overtAttention/set_mode", timeout=WAIT_S)
        events = Events()
        procs.append(ros_node.spawn(sim_command(scenario), python=False))
        wait_for("the node's events publisher", lambda: events.sub.get_num_connections() > 0)
        wait_for(
            "the simulated head action server",
            lambda: HEAD in ros_node.run(["rostopic", "list"]).stdout,
        )
        yield events
    finally:
        for proc in reversed(procs):
            RosMaster.stop_process(proc)
        with contextlib.suppress(KeyError):
            rospy.delete_param("/overtAttention")  # leave no private parameter behind


def sim_command(scenario: Path) -> list[str]:
    return [str(VENV_BIN / "attention-sim"), "--scenario", str(scenario), "--seed", "3"]


def tick(tree: Any, until: float) -> None:
    """Tick ``tree`` at 10 Hz until its root is done or the wall clock reaches ``until``."""
    from py_trees.common import Status

    while tree.root.status not in (Status.SUCCESS, Status.FAILURE) and time.monotonic() < until:
        tree.tick()
        time.sleep(0.1)


def deg(radians: float) -> float:
    return math.degrees(radians)


def test_events_arrive_and_a_controller_waits_on_them(node: Events) -> None:
    import py_trees
    import rospy
    from py_trees.common import ParallelPolicy, Status

    from ros_adapter.clients import SetAttentionMode, wait_for_engaged, wait_for_seek_outcome

    assert [EVENTS, "attention_msgs/AttentionEvent"] in rospy.get_published_topics()

    def ask_and_wait(state: str, wait: Any) -> Any:
        """Wait from before the request goes out: nothing can come in between."""
        return py_trees.composites.Parallel(
            f"Ask {state} and wait",
            policy=ParallelPolicy.SuccessOnAll(synchronise=True),
            children=[SetAttentionMode(state, timeout_s=WAIT_S), wait],
        )

    # waits (wall time) that end as soon as the event comes: long, for a loaded machine
    seek, engaged = wait_for_seek_outcome(timeout_s=40.0), wait_for_engaged("1", WAIT_S)
    root = py_trees.composites.Sequence(
        "Controller",
        memory=True,
        children=[ask_and_wait("seeking", seek), ask_and_wait("social", engaged)],
    )
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup(timeout=WAIT_S)
    t0 = time.monotonic()
    tick(tree, t0 + 40.0 + 3 * WAIT_S)  # the waits above, one after another

    assert seek.status == Status.SUCCESS, seek.feedback_message
    assert seek.event is not None and seek.event.kind == "seek_found"
    assert seek.event.person == "1", node.summary()
    # "Meet the eyes" retargets the sweep at the speed it has and counts as there when
    # the head passes within 2 deg of the target, so the face message that says "found"
    # may be one taken while the head still turns: its 30 ms of dating jitter at up to
    # 200 deg/s puts her up to 6 deg off (-34 deg seen once); the head, at rest, is on her
    assert abs(deg(seek.event.direction.yaw) + 40.0) < 8.0, seek.feedback_message
    assert engaged.status == Status.SUCCESS, engaged.feedback_message
    assert engaged.event is not None and engaged.event.person == "1"
    assert root.status == Status.SUCCESS

    [tracked] = [m for m in node.of("person_tracked", t0) if m.person == "1"]  # seen once
    # first seen mid-sweep, near the edge of the image: a face message's jitter (30 ms at
    # up to 200 deg/s) and the linear pixel model there put her up to ~10 deg off
    assert abs(deg(tracked.yaw) + 40.0) < 12.0, node.summary()
    started, done = node.of("gaze_shift_started", t0), node.of("gaze_shift_done", t0)
    assert started and done, "the head turned to her"
    # on her (or on the way, when her eyes, seen mid-sweep, cut the sweep short)
    assert any(abs(deg(m.yaw) + 40.0) < 8.0 for m in done), node.summary()
    [found] = node.of("seek_found", t0)
    assert found.header.stamp.to_sec() > 0.0
    assert [m.person for m in node.of("engaged", t0)] == ["1"]
    assert node.of("seek_failed", t0) == []


def test_waits_count_only_their_person_and_time_out_with_a_reason(node: Events) -> None:
    from py_trees.common import Status

    from ros_adapter.clients import SetAttentionMode, WaitForAttentionEvent, wait_for_person_lost

    with pytest.raises(ValueError, match="unknown kind"):
        WaitForAttentionEvent("person_found")
    # the head centres: she is out of view, lost after 1 s (waited for, WAIT_S at most);
    # nobody else is ever lost: that wait runs out, after 4 s
    ask = SetAttentionMode("disabled", timeout_s=WAIT_S)
    her, someone_else = wait_for_person_lost("1", WAIT_S), wait_for_person_lost("2", 4.0)
    behaviours = (ask, her, someone_else)
    for behaviour in behaviours:
        behaviour.setup(timeout=WAIT_S)
    deadline = time.monotonic() + 2 * WAIT_S
    while time.monotonic() < deadline:
        for behaviour in behaviours:
            if behaviour.status in (Status.INVALID, Status.RUNNING):
                behaviour.tick_once()
        if all(b.status in (Status.SUCCESS, Status.FAILURE) for b in behaviours):
            break
        time.sleep(0.1)
    assert ask.status == Status.SUCCESS, ask.feedback_message
    assert her.status == Status.SUCCESS, her.feedback_message
    assert her.event is not None and her.event.person == "1"
    assert her.feedback_message.startswith("person_lost 1 at yaw "), her.feedback_message
    # last seen near the image's edge as the head turned away (jitter and the pixel
    # model there: up to ~10 deg off, as when first tracked)
    assert abs(deg(her.event.direction.yaw) + 40.0) < 12.0, her.feedback_message
    assert someone_else.status == Status.FAILURE
    assert someone_else.event is None
    said = someone_else.feedback_message
    assert said.startswith("no person_lost of 2 within 4 s ("), said
    assert "person_lost 1" in said or "gaze_shift" in said, said  # what it saw instead
