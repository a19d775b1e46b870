"""Decorators the mode subtrees need beyond py_trees' own."""

from __future__ import annotations

import py_trees
from py_trees.common import Status


class KeepRunning(py_trees.decorators.Decorator):
    """RUNNING whatever the child answers: a mode's work never finishes by itself.

    A mode subtree is ``Begin <mode>`` (a clean state, once) followed by its work under
    this decorator, in a sequence with memory: the work is ticked again every tick,
    restarting when it succeeds or fails, and the clean state is made again only when
    the guard restarts the whole subtree (a new request). The child's own status and
    feedback stay visible in the tree.
    """

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour) -> None:
        super().__init__(name=name, child=child)

    def update(self) -> Status:
        child = self.decorated
        self.feedback_message = f"{child.name}: {child.status.name.lower()}"
        return Status.RUNNING
