"""The tree as py_trees_ros 0.5.x publishes it (``py_trees_msgs/BehaviourTree``), from
the attention tree ticked on the fake robot: no master, only the generated types."""

from __future__ import annotations

import io
import uuid
from collections.abc import Iterator
from typing import Any

import py_trees
import pytest
from py_trees.common import Status

from attention_bt.model.config import AttentionConfig
from attention_bt.sim.fakes import FakeRobot
from ros_adapter.node.tree_topics import (
    ASCII_SNAPSHOT_TOPIC,
    ASCII_TREE_TOPIC,
    LOG_TREE_TOPIC,
    TreePublishers,
    VisitedIds,
    ascii_snapshot,
    ascii_tree,
    tree_to_msg,
)
from trees import create_attention_tree

ZERO = bytes(16)
STATUS = {Status.INVALID: 1, Status.RUNNING: 2, Status.SUCCESS: 3, Status.FAILURE: 4}


@pytest.fixture(autouse=True)
def clean_blackboard() -> Iterator[None]:
    py_trees.blackboard.Blackboard.clear()
    yield
    py_trees.blackboard.Blackboard.clear()


class Ticked:
    """The attention tree on the fake robot, asked for a mode and ticked."""

    def __init__(self, mode: str = "scanning", ticks: int = 3) -> None:
        self.robot = FakeRobot()
        self.root = create_attention_tree(AttentionConfig(), self.robot.ports)
        self.tree = py_trees.trees.BehaviourTree(self.root)
        self.visitor = VisitedIds()
        self.tree.add_visitor(self.visitor)
        self.tree.setup(timeout=5.0)
        self.robot.request(mode)
        self.tick(ticks)

    def tick(self, n: int = 1) -> None:
        for _ in range(n):
            self.robot.clock.advance(0.05)
            self.tree.tick()

    def named(self, name: str) -> py_trees.behaviour.Behaviour:
        found = [b for b in self.root.iterate() if b.name == name]
        assert len(found) == 1, f"{len(found)} behaviours named {name!r}"
        return found[0]

    def msg(self) -> Any:
        return tree_to_msg(self.root, self.visitor.visited, self.robot.clock.now())


def ids(msg: Any) -> bytes:
    return bytes(msg.uuid)


def by_name(tree_msg: Any, name: str) -> Any:
    found = [b for b in tree_msg.behaviours if b.name == name]
    assert len(found) == 1, f"{len(found)} messages named {name!r}"
    return found[0]


def test_the_types_are_py_trees_msgs_0_3() -> None:
    from py_trees_msgs.msg import Behaviour, BehaviourTree
    from uuid_msgs.msg import UniqueID

    assert Behaviour._md5sum == "9424ebed2de13e891d81fc5875b727fc"
    assert BehaviourTree._md5sum == "3e45966d310b941f92c522db8baac203"
    assert UniqueID._md5sum == "fec2a93b6f5367ee8112c9c0b41ff310"
    assert BehaviourTree._type == "py_trees_msgs/BehaviourTree"


def test_one_message_a_behaviour_and_one_root_with_an_all_zero_parent() -> None:
    ticked = Ticked()
    msg = ticked.msg()
    assert [b.name for b in msg.behaviours] == [b.name for b in ticked.root.iterate()]
    roots = [b for b in msg.behaviours if ids(b.parent_id) == ZERO]
    assert [b.name for b in roots] == [ticked.root.name]
    assert ids(roots[0].own_id) == ticked.root.id.bytes
    assert msg.header.stamp.to_sec() == pytest.approx(ticked.robot.clock.now())


def test_parents_and_children_point_at_each_other_in_order() -> None:
    ticked = Ticked()
    msg = ticked.msg()
    own = {ids(b.own_id): b for b in msg.behaviours}
    assert len(own) == len(msg.behaviours), "ids are unique"
    for behaviour in ticked.root.iterate():
        m = own[behaviour.id.bytes]
        assert [ids(c) for c in m.child_ids] == [c.id.bytes for c in behaviour.children]
        for child_id in m.child_ids:
            assert ids(own[ids(child_id)].parent_id) == ids(m.own_id)
        if behaviour.parent is not None:
            assert ids(m.own_id) in [ids(c) for c in own[ids(m.parent_id)].child_ids]


def test_tip_ids_are_py_trees_tips_and_zero_for_a_tip_that_is_itself_or_none() -> None:
    ticked = Ticked()
    msg = ticked.msg()
    own = {ids(b.own_id): b for b in msg.behaviours}
    kinds = set()
    for behaviour in ticked.root.iterate():
        tip = behaviour.tip()
        got = ids(own[behaviour.id.bytes].tip_id)
        if tip is None or tip is behaviour:
            kinds.add("none" if tip is None else "itself")
            assert got == ZERO, behaviour.name
        else:
            kinds.add("other")
            assert got == tip.id.bytes, behaviour.name
    assert kinds == {"none", "itself", "other"}
    root_tip = ticked.root.tip()
    assert root_tip is not None and root_tip is not ticked.root
    assert ids(own[ticked.root.id.bytes].tip_id) == root_tip.id.bytes


def test_statuses_and_feedback_are_the_trees_after_a_tick() -> None:
    ticked = Ticked("scanning")
    msg = ticked.msg()
    own = {ids(b.own_id): b for b in msg.behaviours}
    for behaviour in ticked.root.iterate():
        m = own[behaviour.id.bytes]
        assert m.status == STATUS[behaviour.status], behaviour.name
        assert m.message == behaviour.feedback_message, behaviour.name
    assert by_name(msg, "Scanning?").status == 2  # RUNNING
    assert by_name(msg, "Social?").status == 4  # FAILURE: its guard says no
    assert by_name(msg, "Seeking?").status == 1  # INVALID: never reached
    assert by_name(msg, "Report status").message == "scanning/1"
    assert "scanning" in by_name(msg, "Switch mode").message


def test_a_mode_switch_shows_in_the_next_message() -> None:
    ticked = Ticked("disabled")
    assert by_name(ticked.msg(), "Disabled?").status == 2
    assert by_name(ticked.msg(), "Scanning?").status == 4
    ticked.robot.request("scanning")
    ticked.tick()
    msg = ticked.msg()
    assert by_name(msg, "Scanning?").status == 2
    assert by_name(msg, "Disabled?").status == 1  # invalidated by the switch
    assert by_name(msg, "Report status").message == "scanning/1"


def test_types_blackbox_levels_and_class_names() -> None:
    msg = Ticked().msg()
    expected = {
        "Attention": (4, "py_trees.composites.Parallel"),  # PARALLEL
        "Topics2BB": (2, "py_trees.composites.Sequence"),  # SEQUENCE
        "Modes": (3, "py_trees.composites.Selector"),  # SELECTOR
        "Scanning?": (6, "py_trees.decorators.EternalGuard"),  # DECORATOR
        "Inputs2BB": (1, "attention_bt.behaviours.inputs.Inputs2BB"),  # BEHAVIOUR
    }
    for name, (kind, class_name) in expected.items():
        m = by_name(msg, name)
        assert (m.type, m.class_name) == (kind, class_name)
    assert {b.blackbox_level for b in msg.behaviours} == {4}  # NOT_A_BLACKBOX


def test_active_means_visited_on_the_last_tick() -> None:
    ticked = Ticked("scanning")
    msg = ticked.msg()
    visited = ticked.visitor.visited
    own = {ids(b.own_id): b for b in msg.behaviours}
    for behaviour in ticked.root.iterate():
        assert own[behaviour.id.bytes].is_active == (behaviour.id in visited), behaviour.name
    assert by_name(msg, "Scanning?").is_active
    assert by_name(msg, "Social?").is_active  # ticked, and failed
    assert not by_name(msg, "Seeking?").is_active
    # "Begin scanning" keeps its SUCCESS, but the sequence with memory skips it now.
    begin = by_name(msg, "Begin scanning")
    assert begin.status == 3 and not begin.is_active
    # Without a visitor: active is "not INVALID".
    plain = tree_to_msg(ticked.root)
    assert by_name(plain, "Begin scanning").is_active
    assert not by_name(plain, "Seeking?").is_active


def test_the_message_survives_the_wire_and_the_root_is_found_as_rqt_py_trees_does() -> None:
    from py_trees_msgs.msg import BehaviourTree
    from uuid_msgs.msg import UniqueID

    ticked = Ticked()
    buff = io.BytesIO()
    ticked.msg().serialize(buff)
    received = BehaviourTree().deserialize(buff.getvalue())
    roots = [b for b in received.behaviours if str(b.parent_id) == str(UniqueID())]
    assert [r.name for r in roots] == ["Attention"]
    assert uuid.UUID(bytes=roots[0].own_id.uuid) == ticked.root.id
    assert received.behaviours == ticked.msg().behaviours


def test_ascii_tree_is_the_structure_and_the_snapshot_has_the_statuses() -> None:
    ticked = Ticked("scanning")
    structure = ascii_tree(ticked.root)
    assert structure == py_trees.display.unicode_tree(ticked.root)
    assert "Scanning?" in structure and "[*]" not in structure
    snap = ascii_snapshot(ticked.root)
    assert "-^- Scanning? [*]" in snap
    assert "--> Report status [✓] -- scanning/1" in snap


class FakePublisher:
    def __init__(self, topic: str, kind: type) -> None:
        self.topic, self.kind = topic, kind
        self.sent: list[Any] = []
        self.connections = 1

    def publish(self, msg: Any) -> None:
        assert isinstance(msg, self.kind)
        self.sent.append(msg)

    def get_num_connections(self) -> int:
        return self.connections

    def unregister(self) -> None:
        pass


def test_publishers_send_the_log_tree_only_when_it_changed() -> None:
    ticked = Ticked("disabled")
    pubs: dict[str, FakePublisher] = {}

    def advertise(topic: str, kind: type) -> FakePublisher:
        pubs[topic] = FakePublisher(topic, kind)
        return pubs[topic]

    topics = TreePublishers(ticked.robot.clock.now)
    ticked.tree.add_visitor(topics.visitor)
    topics.start(advertise)
    ticked.tick()
    topics.publish(ticked.root)
    topics.publish(ticked.root)  # nothing ticked in between: no new log tree
    assert len(pubs[LOG_TREE_TOPIC].sent) == 1
    assert len(pubs[ASCII_SNAPSHOT_TOPIC].sent) == 2
    ticked.robot.request("scanning")
    ticked.tick()
    topics.publish(ticked.root)
    assert len(pubs[LOG_TREE_TOPIC].sent) == 2
    assert by_name(pubs[LOG_TREE_TOPIC].sent[-1], "Scanning?").status == 2
    assert len(pubs[ASCII_TREE_TOPIC].sent) == 1  # the structure never changed
    assert pubs[ASCII_TREE_TOPIC].sent[0].data == ascii_tree(ticked.root)
    # Nobody listening: nothing is built (both topics are latched).
    for pub in pubs.values():
        pub.connections = 0
    ticked.robot.request("disabled")
    ticked.tick()
    topics.publish(ticked.root)
    assert len(pubs[LOG_TREE_TOPIC].sent) == 2
    assert len(pubs[ASCII_SNAPSHOT_TOPIC].sent) == 3
