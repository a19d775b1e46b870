"""The snapshot's tree as an outline: one line per behaviour, folded to what matters.

A snapshot lists the tree's behaviours depth-first with their depths
(:func:`trees.render.snapshot`); :class:`Outline` nests them again and writes them out:

- a subtree that did not run this tick is its top line only;
- a sequence of more than :data:`MANY_STEPS` children (seeking's search has 42) shows
  the step under way, the steps done before it in one line ("7 steps done") and those
  to come in one line ("… 33 more"), unless ``full``;
- :meth:`Outline.lines` with ``budget`` lines at most also folds subtrees that finished
  this tick (✓ or ✕, nothing under them running) to their top line, the largest first,
  until the outline fits or none is left (what still does not fit is the screen's to cut).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

SYMBOLS = {"SUCCESS": "✓", "FAILURE": "✕", "RUNNING": "*", "INVALID": "-"}
SEQUENCE = "[-]"
INDENT = "    "

MANY_STEPS = 8
"""A sequence with more children than this is folded around its current step."""


@dataclass
class Node:
    """One behaviour of the snapshot, and its children."""

    row: dict[str, Any]
    children: list[Node] = field(default_factory=list)

    @property
    def name(self) -> str:
        return str(self.row["name"])

    @property
    def status(self) -> str:
        return str(self.row["status"])

    @property
    def depth(self) -> int:
        return int(self.row["depth"])

    def walk(self) -> Iterator[Node]:
        """This node and everything under it, depth-first."""
        yield self
        for child in self.children:
            yield from child.walk()

    def running(self) -> bool:
        return any(n.status == "RUNNING" for n in self.walk())

    def text(self) -> str:
        """The node's line: indentation, kind, name, status and feedback."""
        st = self.status
        line = f"{INDENT * self.depth}{self.row['kind']} {self.name} [{SYMBOLS.get(st, '?')}]"
        if self.row.get("feedback") and st != "INVALID":
            line += f" -- {self.row['feedback']}"
        return line


@dataclass(frozen=True)
class Step:
    """The deepest behaviour running, and where it stands among its siblings."""

    name: str
    index: int
    """1-based position among its siblings."""
    of: int
    """How many siblings (itself included)."""


Line = tuple[str, str]
"""A line of text and the status it is coloured by."""


def _steps(n: int) -> str:
    return f"{n} step{'s' if n != 1 else ''}"


def _span(nodes: list[Node]) -> str:
    return nodes[0].name if len(nodes) == 1 else f"{nodes[0].name} to {nodes[-1].name}"


class Outline:
    """The nested tree of a snapshot's ``tree`` rows."""

    def __init__(self, rows: list[dict[str, Any]]) -> None:
        self.roots: list[Node] = []
        stack: list[Node] = []
        for row in rows:
            node = Node(row)
            while stack and stack[-1].depth >= node.depth:
                stack.pop()
            (stack[-1].children if stack else self.roots).append(node)
            stack.append(node)

    def nodes(self) -> Iterator[Node]:
        for root in self.roots:
            yield from root.walk()

    def running_step(self) -> Step | None:
        """The deepest running leaf (the first of the deepest, if several run)."""
        best: tuple[Node, Node | None] | None = None
        for parent, node in self._with_parents():
            leaf = node.status == "RUNNING" and not node.children
            if leaf and (best is None or node.depth > best[0].depth):
                best = (node, parent)
        if best is None:
            return None
        node, parent = best
        siblings = parent.children if parent is not None else self.roots
        return Step(node.name, siblings.index(node) + 1, len(siblings))

    def lines(self, full: bool = False, budget: int | None = None) -> list[Line]:
        """The outline's lines (see the module's doc); ``budget``: at most this many if
        folding finished subtrees gets there (None: no limit)."""
        folded: set[int] = set()
        out = self._lines(full, folded)
        if full or budget is None or len(out) <= budget:
            return out
        finished = [
            n
            for n in self.nodes()
            if n.children and n.status in ("SUCCESS", "FAILURE") and not n.running()
        ]
        # the most lines saved first; stable, so among equals in tree order
        finished.sort(key=lambda n: -len(self._node_lines(n, full, set(), [])))
        for node in finished:
            folded.add(id(node))
            out = self._lines(full, folded)
            if len(out) <= budget:
                break
        return out

    def _with_parents(self) -> Iterator[tuple[Node | None, Node]]:
        def under(parent: Node | None, nodes: list[Node]) -> Iterator[tuple[Node | None, Node]]:
            for node in nodes:
                yield parent, node
                yield from under(node, node.children)

        yield from under(None, self.roots)

    def _lines(self, full: bool, folded: set[int]) -> list[Line]:
        out: list[Line] = []
        for root in self.roots:
            self._node_lines(root, full, folded, out)
        return out

    def _node_lines(self, node: Node, full: bool, folded: set[int], out: list[Line]) -> list[Line]:
        """``out`` with ``node``'s lines appended."""
        out.append((node.text(), node.status))
        if node.status == "INVALID" or id(node) in folded:
            return out
        kids = node.children
        ran = [i for i, kid in enumerate(kids) if kid.status != "INVALID"]
        if full or node.row["kind"] != SEQUENCE or len(kids) <= MANY_STEPS or not ran:
            for kid in kids:
                self._node_lines(kid, full, folded, out)
            return out
        current = ran[-1]
        indent = INDENT * (node.depth + 1)
        done, to_come = kids[:current], kids[current + 1 :]
        if done:
            line = f"{indent}{SYMBOLS['SUCCESS']} {_steps(len(done))} done ({_span(done)})"
            out.append((line, "SUCCESS"))
        self._node_lines(kids[current], full, folded, out)
        if to_come:
            out.append((f"{indent}… {len(to_come)} more ({_span(to_come)})", "INVALID"))
        return out
