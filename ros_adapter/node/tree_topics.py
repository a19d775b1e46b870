"""The live tree on the topics py_trees_ros 0.5.x publishes on ROS1, for rqt_py_trees.

Under the node's private namespace (``/overtAttention/...``), as py_trees_ros does,
all latched:

- ``~ascii/tree`` (``std_msgs/String``): the structure without statuses
  (``py_trees.display.unicode_tree``), when the structure changes (once, here);
- ``~ascii/snapshot`` (``std_msgs/String``): the tree with every status and feedback
  message (``unicode_tree(show_status=True)``), each time :meth:`TreePublishers.publish`
  runs (the node: every ``SNAPSHOT_PERIOD_S``) while someone subscribes;
- ``~log/tree`` (``py_trees_msgs/BehaviourTree``): one ``py_trees_msgs/Behaviour`` a
  node, only when it differs from the last one published (what rqt_py_trees draws).

The conversion (:func:`tree_to_msg`, :func:`behaviour_to_msg`) is pure: a tree in,
generated message classes out, no rospy. It is py_trees_ros 0.5's
``conversions.behaviour_to_msg`` for py_trees 2.x: ids are ``uuid.UUID`` and become
``uuid_msgs/UniqueID`` as ``unique_id.toMsg`` makes them (the 16 bytes); the root's
``parent_id`` and a ``tip_id`` whose tip is the behaviour itself or None are all zeros;
``is_active`` says the behaviour was visited on the last tick (a
``py_trees.visitors.SnapshotVisitor`` the tree runs, or ``status != INVALID`` without
one); behaviours come in ``root.iterate()`` order (the root last), as py_trees_ros's
logging visitor sends them.

The rospy side is :class:`TreePublishers`: ``start()`` advertises (after
``rospy.init_node``), ``publish(root)`` is called from the node's tick loop, on the
tick thread, after a tick.
"""

from __future__ import annotations

import functools
import uuid
from collections.abc import Callable, Collection
from typing import Any

import genpy
import py_trees
from py_trees.common import BlackBoxLevel, Status
from py_trees_msgs.msg import Behaviour as BehaviourMsg
from py_trees_msgs.msg import BehaviourTree as BehaviourTreeMsg
from std_msgs.msg import Header, String
from uuid_msgs.msg import UniqueID

ASCII_TREE_TOPIC = "~ascii/tree"
ASCII_SNAPSHOT_TOPIC = "~ascii/snapshot"
LOG_TREE_TOPIC = "~log/tree"

STATUSES: dict[Status, int] = {
    Status.INVALID: BehaviourMsg.INVALID,
    Status.RUNNING: BehaviourMsg.RUNNING,
    Status.SUCCESS: BehaviourMsg.SUCCESS,
    Status.FAILURE: BehaviourMsg.FAILURE,
}
BLACKBOX_LEVELS: dict[BlackBoxLevel, int] = {
    BlackBoxLevel.DETAIL: BehaviourMsg.BLACKBOX_LEVEL_DETAIL,
    BlackBoxLevel.COMPONENT: BehaviourMsg.BLACKBOX_LEVEL_COMPONENT,
    BlackBoxLevel.BIG_PICTURE: BehaviourMsg.BLACKBOX_LEVEL_BIG_PICTURE,
    BlackBoxLevel.NOT_A_BLACKBOX: BehaviourMsg.BLACKBOX_LEVEL_NOT_A_BLACKBOX,
}
# Most specific first: a py_trees 2.x Selector is no Sequence, a Decorator no composite.
TYPES: tuple[tuple[type[py_trees.behaviour.Behaviour], int], ...] = (
    (py_trees.composites.Sequence, BehaviourMsg.SEQUENCE),
    (py_trees.composites.Selector, BehaviourMsg.SELECTOR),
    (py_trees.composites.Parallel, BehaviourMsg.PARALLEL),
    (py_trees.decorators.Decorator, BehaviourMsg.DECORATOR),
    (py_trees.behaviour.Behaviour, BehaviourMsg.BEHAVIOUR),
)

Behaviour = py_trees.behaviour.Behaviour


@functools.lru_cache(maxsize=4096)
def unique_id(id_: uuid.UUID | None) -> Any:
    """``uuid_msgs/UniqueID`` of a py_trees id (``unique_id.toMsg``); None: all zeros.

    One message per id, shared by every tree message built (a tree's ids never change,
    and a third of the cost of a tree message was making them again): never modify it.
    """
    return UniqueID(uuid=id_.bytes) if id_ is not None else UniqueID()


def behaviour_type(behaviour: Behaviour) -> int:
    """The ``py_trees_msgs/Behaviour`` type constant of a behaviour."""
    for cls, constant in TYPES:
        if isinstance(behaviour, cls):
            return constant
    return int(BehaviourMsg.UNKNOWN_TYPE)


FIELDS = (
    "name",
    "class_name",
    "own_id",
    "parent_id",
    "tip_id",
    "child_ids",
    "type",
    "blackbox_level",
    "status",
    "message",
    "is_active",
)
"""``py_trees_msgs/Behaviour``'s fields in their order: messages are built positionally
(half the cost of keyword arguments, which first make every default)."""
if tuple(BehaviourMsg.__slots__) != FIELDS:  # another py_trees_msgs than 0.3.x
    raise ImportError(f"py_trees_msgs/Behaviour has fields {BehaviourMsg.__slots__}, not {FIELDS}")


def behaviour_to_msg(behaviour: Behaviour, active: bool) -> Any:
    """One behaviour as ``py_trees_msgs/Behaviour``; ``active``: visited on the last tick."""
    tip = behaviour.tip()
    parent = behaviour.parent
    return BehaviourMsg(
        behaviour.name,
        f"{type(behaviour).__module__}.{type(behaviour).__name__}",
        unique_id(behaviour.id),
        unique_id(parent.id if parent is not None else None),
        # "If the tip is the behaviour itself or None, this is empty" (Behaviour.msg).
        unique_id(tip.id if tip is not None and tip is not behaviour else None),
        [unique_id(child.id) for child in behaviour.children],
        behaviour_type(behaviour),
        BLACKBOX_LEVELS.get(behaviour.blackbox_level, BehaviourMsg.BLACKBOX_LEVEL_NOT_A_BLACKBOX),
        STATUSES[behaviour.status],
        behaviour.feedback_message,
        active,
    )


def tree_to_msg(
    root: Behaviour, visited: Collection[uuid.UUID] | None = None, stamp: float = 0.0
) -> Any:
    """The tree as ``py_trees_msgs/BehaviourTree``, stamped ``stamp`` (s).

    ``visited``: the ids a ``SnapshotVisitor`` saw on the last tick (its ``visited``);
    None: a behaviour counts as active when its status is not INVALID.
    """

    def active(behaviour: Behaviour) -> bool:
        if visited is None:
            return behaviour.status != Status.INVALID
        return behaviour.id in visited

    return BehaviourTreeMsg(
        header=Header(stamp=genpy.Time.from_sec(stamp)),
        behaviours=[behaviour_to_msg(b, active(b)) for b in root.iterate()],
    )


def ascii_tree(root: Behaviour) -> str:
    """The structure as text, no statuses (what ``~ascii/tree`` carries)."""
    return str(py_trees.display.unicode_tree(root))


def ascii_snapshot(root: Behaviour) -> str:
    """The tree with every status and feedback message (what ``~ascii/snapshot`` carries)."""
    return str(py_trees.display.unicode_tree(root, show_status=True))


def structure(root: Behaviour) -> tuple[tuple[uuid.UUID, uuid.UUID | None, str], ...]:
    """What ``~ascii/tree`` shows: each behaviour, its parent and its name."""
    return tuple(
        (b.id, b.parent.id if b.parent is not None else None, b.name) for b in root.iterate()
    )


class VisitedIds(py_trees.visitors.SnapshotVisitor):
    """A ``SnapshotVisitor`` that records only what was visited (``visited``: id ->
    status, ``previously_visited``), not the blackboard keys on the way nor ``changed``:
    the full visitor added up to a fifth to a tick of the attention tree."""

    def run(self, behaviour: Behaviour) -> None:
        self.visited[behaviour.id] = behaviour.status


class TreePublishers:
    """``~ascii/tree``, ``~ascii/snapshot`` and ``~log/tree``, as py_trees_ros 0.5.x.

    ``now`` stamps the log tree's header (the node's clock). :attr:`visitor` is for the
    tree to run (``tree.add_visitor``), so ``is_active`` means "visited on the last
    tick"; a tree that does not run it gets ``status != INVALID`` instead.

    The snapshot and the log tree are built only while someone subscribes to them
    (rqt_py_trees, ``rostopic echo``): both are latched, so a newcomer first gets the
    last one published, then the current one on the next :meth:`publish`.
    """

    def __init__(self, now: Callable[[], float]) -> None:
        self.now = now
        self.visitor = VisitedIds()
        self._pubs: dict[str, Any] = {}
        self._structure: tuple[tuple[uuid.UUID, uuid.UUID | None, str], ...] | None = None
        self._last_behaviours: list[Any] | None = None
        self._snapshot_sent = False
        self.log_trees_published = 0

    def start(self, advertise: Callable[[str, type], Any] | None = None) -> TreePublishers:
        """Advertise the three topics; ``advertise(topic, type)`` makes a publisher
        (``publish``, ``get_num_connections``, ``unregister``): a latched
        ``rospy.Publisher`` unless a test hands in its own."""
        if advertise is None:
            import rospy

            def advertise(topic: str, kind: type) -> Any:
                return rospy.Publisher(topic, kind, queue_size=5, latch=True)

        if not self._pubs:
            self._pubs = {
                topic: advertise(topic, kind)
                for topic, kind in (
                    (ASCII_TREE_TOPIC, String),
                    (ASCII_SNAPSHOT_TOPIC, String),
                    (LOG_TREE_TOPIC, BehaviourTreeMsg),
                )
            }
        return self

    def publish(self, root: Behaviour) -> None:
        """After a tick: the structure if it changed, the snapshot, and the log tree if
        it changed (statuses, feedback messages, tips or visits)."""
        if not self._pubs:
            raise RuntimeError("TreePublishers.publish before start()")
        shape = structure(root)
        if shape != self._structure:
            self._pubs[ASCII_TREE_TOPIC].publish(String(data=ascii_tree(root)))
            self._structure = shape
        snapshot_pub = self._pubs[ASCII_SNAPSHOT_TOPIC]
        if snapshot_pub.get_num_connections() > 0 or not self._snapshot_sent:
            snapshot_pub.publish(String(data=ascii_snapshot(root)))
            self._snapshot_sent = True
        log_pub = self._pubs[LOG_TREE_TOPIC]
        if log_pub.get_num_connections() > 0 or self._last_behaviours is None:
            visited = self.visitor.visited or None  # empty: the tree does not run it
            msg = tree_to_msg(root, visited, self.now())
            if msg.behaviours != self._last_behaviours:
                log_pub.publish(msg)
                self._last_behaviours = msg.behaviours
                self.log_trees_published += 1

    def shutdown(self) -> None:
        pubs, self._pubs = self._pubs, {}
        for pub in pubs.values():
            pub.unregister()
