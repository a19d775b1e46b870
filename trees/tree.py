"""The tree the node ticks: py_trees' ``BehaviourTree``, less one walk it does not need."""

from __future__ import annotations

from collections.abc import Callable

import py_trees


class AttentionTree(py_trees.trees.BehaviourTree):
    """py_trees' :class:`~py_trees.trees.BehaviourTree`, ticked the same way but for one
    thing: after each tick, py_trees walks the whole tree once more to show every node
    to the "full" visitors (``visitor.full``), and it does so also when none is
    attached. On the attention tree that walk is 108 nodes and about a tenth of a social
    tick, for nothing: the node's own visitor (the tree topics' ``SnapshotVisitor``)
    sees only the nodes the tick visits. Here the walk happens only when a full visitor
    is attached; handlers, visitors and ``count`` are as in py_trees (py_trees 2.6's
    ``tick``, which the lock pins).
    """

    def tick(
        self,
        pre_tick_handler: Callable[[py_trees.trees.BehaviourTree], None] | None = None,
        post_tick_handler: Callable[[py_trees.trees.BehaviourTree], None] | None = None,
    ) -> None:
        if any(visitor.full for visitor in self.visitors):
            super().tick(pre_tick_handler, post_tick_handler)
            return
        if pre_tick_handler is not None:
            pre_tick_handler(self)
        for handler in self.pre_tick_handlers:
            handler(self)
        visitors = list(self.visitors)
        for visitor in visitors:
            visitor.initialise()
        for node in self.root.tick():
            for visitor in visitors:
                node.visit(visitor)
        for visitor in visitors:
            visitor.finalise()
        for handler in self.post_tick_handlers:
            handler(self)
        if post_tick_handler is not None:
            post_tick_handler(self)
        self.count += 1
