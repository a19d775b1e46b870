"""The tree the node ticks (:class:`trees.AttentionTree`) behaves as py_trees'
``BehaviourTree`` does: the same statuses, the same nodes shown to a visitor, the same
handlers, with py_trees' own class as the model to agree with."""

from __future__ import annotations

import py_trees
from py_trees.common import Status

from trees import AttentionTree


class Counter(py_trees.behaviour.Behaviour):
    """SUCCESS every ``every``-th tick, RUNNING otherwise."""

    def __init__(self, name: str, every: int) -> None:
        super().__init__(name)
        self.every = every
        self.ticks = 0

    def update(self) -> Status:
        self.ticks += 1
        return Status.SUCCESS if self.ticks % self.every == 0 else Status.RUNNING


def a_root() -> py_trees.behaviour.Behaviour:
    root = py_trees.composites.Selector("root", memory=False)
    guard = py_trees.composites.Sequence("guarded", memory=False)
    guard.add_children([py_trees.behaviours.Failure("guard"), Counter("never", 1)])
    work = py_trees.composites.Sequence("work", memory=True)
    work.add_children([Counter("a", 2), Counter("b", 3)])
    root.add_children([guard, work, py_trees.behaviours.Success("fallback")])
    return root


class Everything(py_trees.visitors.VisitorBase):
    """A full visitor: shown every node after each tick, visited or not."""

    def __init__(self) -> None:
        super().__init__(full=True)
        self.seen: list[str] = []

    def run(self, behaviour: py_trees.behaviour.Behaviour) -> None:
        self.seen.append(behaviour.name)


def run(tree: py_trees.trees.BehaviourTree, ticks: int) -> list[object]:
    snapshot = py_trees.visitors.SnapshotVisitor()
    tree.add_visitor(snapshot)
    counts: list[int] = []
    tree.add_pre_tick_handler(lambda t: counts.append(t.count))
    record: list[object] = []
    for _ in range(ticks):
        tree.tick(post_tick_handler=lambda t: counts.append(-t.count))
        statuses = {n.name: n.status for n in tree.root.iterate()}
        visited = sorted(n.name for n in tree.root.iterate() if n.id in snapshot.visited)
        record.append((statuses, visited, list(counts)))
    return record


def test_it_ticks_as_py_trees_does() -> None:
    assert run(AttentionTree(a_root()), 12) == run(py_trees.trees.BehaviourTree(a_root()), 12)


def test_a_full_visitor_is_still_shown_every_node() -> None:
    ours, theirs = AttentionTree(a_root()), py_trees.trees.BehaviourTree(a_root())
    seen = []
    for tree in (ours, theirs):
        visitor = Everything()
        tree.add_visitor(visitor)
        for _ in range(4):
            tree.tick()
        seen.append(visitor.seen)
    assert seen[0] == seen[1] and len(seen[0]) == 4 * 8
