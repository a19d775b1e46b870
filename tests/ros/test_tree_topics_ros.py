"""The node's tree on the topics rqt_py_trees reads (py_trees_ros 0.5.x's), on a real
master: ``/overtAttention/log/tree`` (``py_trees_msgs/BehaviourTree``),
``/overtAttention/ascii/snapshot`` and ``/overtAttention/ascii/tree``.

The node runs alone (no simulator: no head server, no inputs); its tree still ticks, and
what it shows follows the mode asked for through ``/overtAttention/set_mode``.
"""

from __future__ import annotations

import contextlib
import subprocess
import threading
import time
from collections.abc import Iterator
from typing import Any

import pytest

from .harness import REPO, WAIT_S, RosMaster, wait_for

VENV_BIN = REPO / ".venv" / "bin"
LOG_TREE = "/overtAttention/log/tree"
SNAPSHOT = "/overtAttention/ascii/snapshot"
ASCII_TREE = "/overtAttention/ascii/tree"
RUNNING, INVALID = 2, 1


def set_mode(state: str) -> int:
    import rospy
    from cssr_system.srv import setMode

    rospy.wait_for_service("/overtAttention/set_mode", timeout=WAIT_S)
    proxy = rospy.ServiceProxy("/overtAttention/set_mode", setMode)
    return int(proxy(state, 0.0, 0.0, 0.0).mode_set_success)


class Listener:
    """What a viewer receives: every log tree and snapshot, with when it came."""

    def __init__(self) -> None:
        import rospy
        from py_trees_msgs.msg import BehaviourTree
        from std_msgs.msg import String

        self.lock = threading.Lock()
        self.trees: list[tuple[float, Any]] = []
        self.snapshots: list[tuple[float, str]] = []
        self.subs = [
            rospy.Subscriber(LOG_TREE, BehaviourTree, self._tree, queue_size=50),
            rospy.Subscriber(SNAPSHOT, String, self._snapshot, queue_size=50),
        ]

    def _tree(self, msg: Any) -> None:
        with self.lock:
            self.trees.append((time.monotonic(), msg))

    def _snapshot(self, msg: Any) -> None:
        with self.lock:
            self.snapshots.append((time.monotonic(), msg.data))

    def tree_since(self, t0: float, name: str, status: int) -> Any:
        """The first log tree after ``t0`` where ``name`` has ``status``, or None."""
        with self.lock:
            for t, msg in self.trees:
                found = [b for b in msg.behaviours if b.name == name]
                if t >= t0 and found and found[0].status == status:
                    return msg
        return None

    def snapshot_since(self, t0: float, text: str) -> str | None:
        with self.lock:
            return next((s for t, s in self.snapshots if t >= t0 and text in s), None)


@pytest.fixture(scope="module")
def node(ros_node: RosMaster) -> Iterator[subprocess.Popen[str]]:
    proc = ros_node.spawn(
        [str(VENV_BIN / "attention-node"), "_platform:=simulator", "_initialMode:=disabled"],
        python=False,
    )
    import rospy

    rospy.wait_for_service("/overtAttention/set_mode", timeout=WAIT_S)
    yield proc
    RosMaster.stop_process(proc)
    with contextlib.suppress(KeyError):  # private parameters outlive the node
        rospy.delete_param("/overtAttention")


@pytest.fixture(scope="module")
def listener(node: subprocess.Popen[str]) -> Listener:
    return Listener()


def behaviour(msg: Any, name: str) -> Any:
    found = [b for b in msg.behaviours if b.name == name]
    assert len(found) == 1, name
    return found[0]


def test_the_tree_follows_the_mode_asked_for(listener: Listener) -> None:
    t0 = time.monotonic()
    assert set_mode("disabled") == 1
    wait_for("Disabled? running", lambda: listener.tree_since(t0, "Disabled?", RUNNING))
    t1 = time.monotonic()
    assert set_mode("scanning") == 1
    wait_for("Scanning? running", lambda: listener.tree_since(t1, "Scanning?", RUNNING))
    msg = listener.tree_since(t1, "Scanning?", RUNNING)
    assert behaviour(msg, "Scanning?").is_active
    assert behaviour(msg, "Disabled?").status == INVALID
    assert not behaviour(msg, "Disabled?").is_active
    assert behaviour(msg, "Report status").message == "scanning/1"
    roots = [b for b in msg.behaviours if bytes(b.parent_id.uuid) == bytes(16)]
    assert [r.name for r in roots] == ["Attention"]
    own = {bytes(b.own_id.uuid): b for b in msg.behaviours}
    for b in msg.behaviours:
        for child in b.child_ids:
            assert bytes(own[bytes(child.uuid)].parent_id.uuid) == bytes(b.own_id.uuid)
    wait_for(
        "a snapshot with Scanning? running",
        lambda: listener.snapshot_since(t1, "-^- Scanning? [*]"),
    )


def test_the_types_and_a_latched_structure_for_a_late_viewer(
    node: subprocess.Popen[str], listener: Listener
) -> None:
    import rospy
    from std_msgs.msg import String

    published = dict(rospy.get_published_topics("/overtAttention"))
    assert published[LOG_TREE] == "py_trees_msgs/BehaviourTree"
    assert published[SNAPSHOT] == published[ASCII_TREE] == "std_msgs/String"
    structure = rospy.wait_for_message(ASCII_TREE, String, timeout=WAIT_S).data
    assert "-^- Scanning?" in structure and "Report status" in structure
    assert "[*]" not in structure and "✓" not in structure  # no statuses
    # A late subscriber to the log tree gets the latched one at once.
    from py_trees_msgs.msg import BehaviourTree

    late = rospy.wait_for_message(LOG_TREE, BehaviourTree, timeout=WAIT_S)
    assert {b.name for b in late.behaviours} >= {"Attention", "Modes", "Scanning?"}
