"""A ROS-free picture of the live tree: a snapshot (plain data) and its rendering.

:func:`snapshot` walks the tree after a tick and collects each behaviour's status and
feedback message plus the key blackboard values; it is JSON-serialisable, so the node
can publish it and ``attention-watch`` can render it on another machine.
:func:`render` turns a snapshot into a unicode tree, coloured for a terminal if asked;
subtrees that did not run this tick are folded into one line.
"""

from __future__ import annotations

import math
from typing import Any

import py_trees
from py_trees.common import Status

from attention_bt.behaviours.actions import describe
from attention_bt.blackboard import (
    DEFAULT_NAMESPACE,
    MODE_STATE_KEYS,
    AttentionStatus,
    GazeGoal,
    key,
)
from attention_bt.model.modes import ModeRequest

SYMBOLS = {"SUCCESS": "✓", "FAILURE": "✕", "RUNNING": "*", "INVALID": "-"}
COLOURS = {
    "SUCCESS": "\033[32m",
    "FAILURE": "\033[31m",
    "RUNNING": "\033[33m",
    "INVALID": "\033[90m",
}
RESET = "\033[0m"
KINDS = {
    py_trees.composites.Sequence: "[-]",
    py_trees.composites.Selector: "[o]",
    py_trees.composites.Parallel: "/_/",
    py_trees.decorators.Decorator: "-^-",
}


def _kind(node: py_trees.behaviour.Behaviour) -> str:
    for cls, mark in KINDS.items():
        if isinstance(node, cls):
            return mark
    return "-->"


def _read(name: str, namespace: str) -> Any:
    try:
        return py_trees.blackboard.Blackboard.get(key(namespace, name))
    except KeyError:
        return None


def snapshot(
    root: py_trees.behaviour.Behaviour, namespace: str = DEFAULT_NAMESPACE
) -> dict[str, Any]:
    """The tree's statuses and feedback, and the blackboard's key values, as plain data."""
    nodes: list[dict[str, Any]] = []

    def walk(node: py_trees.behaviour.Behaviour, depth: int) -> None:
        nodes.append(
            {
                "depth": depth,
                "name": node.name,
                "kind": _kind(node),
                "status": node.status.name,
                "feedback": node.feedback_message,
            }
        )
        for child in node.children:
            walk(child, depth + 1)

    walk(root, 0)
    mode: ModeRequest | None = _read("mode", namespace)
    status: AttentionStatus | None = _read("status", namespace)
    goal: GazeGoal | None = _read("goal", namespace)
    ages: dict[str, float | None] = _read("input_ages", namespace) or {}
    return {
        "mode_state": _mode_state(mode, _read("now", namespace), namespace),
        "tick": _read("tick", namespace),
        "time": _read("now", namespace),
        "mode": None
        if mode is None
        else {"state": mode.state, "seq": mode.seq, "location": mode.location},
        "status": None if status is None else {"state": status.state, "value": status.value},
        "goal": None
        if goal is None
        else {"yaw": goal.angles.yaw, "pitch": goal.angles.pitch, "reason": goal.reason},
        "input_ages": {
            k: (None if v is None or not math.isfinite(v) else round(v, 3)) for k, v in ages.items()
        },
        "tree": nodes,
    }


def _mode_state(mode: ModeRequest | None, now: float | None, namespace: str) -> str | None:
    """The running mode's state between ticks, in one line (None: disabled, or none)."""
    name = MODE_STATE_KEYS.get(mode.state) if mode is not None else None
    state = _read(name, namespace) if name is not None else None
    summary = getattr(state, "summary", None)
    return str(summary(now or 0.0)) if callable(summary) else None


def render(snap: dict[str, Any], colour: bool = False) -> str:
    """A snapshot as text: header lines, then the tree with statuses and feedback."""

    def paint(text: str, status: str) -> str:
        return f"{COLOURS[status]}{text}{RESET}" if colour else text

    lines = []
    mode = snap.get("mode")
    status = snap.get("status")
    goal = snap.get("goal")
    head = "mode: " + (f"{mode['state']} (request #{mode['seq']})" if mode else "none")
    if mode and mode.get("location"):
        x, y, z = mode["location"]
        head += f" at ({x:.2f}, {y:.2f}, {z:.2f}) m"
    head += "   status: " + (f"{status['state']}/{status['value']}" if status else "none")
    lines.append(head + f"   tick: {snap.get('tick')}")
    if goal:
        from attention_bt.model.geometry import HeadAngles

        lines.append(
            f"target: {describe(HeadAngles(goal['yaw'], goal['pitch']))} ({goal['reason']})"
        )
    else:
        lines.append("target: none")
    if snap.get("mode_state"):
        lines.append(f"state: {snap['mode_state']}")
    ages = snap.get("input_ages") or {}
    lines.append(
        "inputs: "
        + ", ".join(f"{k} {'never' if v is None else f'{v:.1f} s ago'}" for k, v in ages.items())
    )
    lines.append("")
    hide_below: int | None = None
    for node in snap.get("tree", []):
        depth = node["depth"]
        if hide_below is not None and depth > hide_below:
            continue
        hide_below = None
        st = node["status"]
        text = f"{'    ' * depth}{node['kind']} {node['name']} [{SYMBOLS.get(st, '?')}]"
        if node["feedback"] and st != "INVALID":
            text += f" -- {node['feedback']}"
        lines.append(paint(text, st if st in COLOURS else "INVALID"))
        if st == Status.INVALID.name:
            hide_below = depth
    return "\n".join(lines)
