"""A ROS-free picture of the live tree: a snapshot (plain data) and its rendering.

:func:`snapshot` walks the tree after a tick and collects each behaviour's status and
feedback message plus the key blackboard values; it is JSON-serialisable, so the node
can publish it and ``attention-watch`` can render it on another machine.
:func:`render` turns a snapshot into a header (mode, what the mode aims at, its state,
input ages) and a unicode tree, coloured for a terminal if asked, folded as
:mod:`trees.outline` says and fitted to a terminal's size by :mod:`trees.screen`.
"""

from __future__ import annotations

import math
from typing import Any

import py_trees

from attention_bt.behaviours.actions import describe
from attention_bt.blackboard import (
    DEFAULT_NAMESPACE,
    MODE_STATE_KEYS,
    AttentionStatus,
    GazeGoal,
    key,
)
from attention_bt.model.geometry import HeadAngles
from attention_bt.model.modes import ModeRequest

from .outline import MANY_STEPS, SYMBOLS, Outline
from .screen import RESET, fit

__all__ = ["COLOURS", "RESET", "SYMBOLS", "render", "snapshot"]

COLOURS = {
    "SUCCESS": "\033[32m",
    "FAILURE": "\033[31m",
    "RUNNING": "\033[33m",
    "INVALID": "\033[90m",
}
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


def render(
    snap: dict[str, Any],
    colour: bool = False,
    full: bool = False,
    width: int | None = None,
    height: int | None = None,
) -> str:
    """A snapshot as text: header lines, then the tree with statuses and feedback.

    Long sequences are folded around their current step unless ``full``. With a
    ``height``, finished subtrees fold too until the tree fits below the header, and
    what still does not fit is cut with a last line saying how many more there were;
    lines are cut to ``width`` visible columns (None: no limit).
    """

    def paint(text: str, status: str) -> str:
        return f"{COLOURS[status]}{text}{RESET}" if colour else text

    outline = Outline(snap.get("tree", []))
    header = _header(snap, outline)
    budget = None if height is None else height - len(header)
    tree = [
        paint(text, st if st in COLOURS else "INVALID") for text, st in outline.lines(full, budget)
    ]
    return "\n".join(fit(header + tree, width, height))


def _header(snap: dict[str, Any], outline: Outline) -> list[str]:
    """The lines above the tree: mode, status and tick; target; the mode's state;
    input ages; a blank line."""
    mode = snap.get("mode")
    status = snap.get("status")
    head = "mode: " + (f"{mode['state']} (request #{mode['seq']})" if mode else "none")
    if mode and mode.get("location"):
        x, y, z = mode["location"]
        head += f" at ({x:.2f}, {y:.2f}, {z:.2f}) m"
    head += "   status: " + (f"{status['state']}/{status['value']}" if status else "none")
    lines = [head + f"   tick: {snap.get('tick')}", f"target: {_target(snap, outline)}"]
    if snap.get("mode_state"):
        lines.append(f"state: {snap['mode_state']}")
    ages = snap.get("input_ages") or {}
    lines.append(
        "inputs: "
        + ", ".join(f"{k} {'never' if v is None else f'{v:.1f} s ago'}" for k, v in ages.items())
    )
    lines.append("")
    return lines


def _target(snap: dict[str, Any], outline: Outline) -> str:
    """What the requested mode aims at, whatever else the goal key holds: disabled
    nothing; seeking the search's step under way (a sweep's look or dwell), with the
    goal once it meets someone's eyes; location the goal, which describes the point,
    or the point asked for while the aim is planned; social (the person, their
    direction) and scanning the goal."""
    mode = snap.get("mode")
    state = mode["state"] if mode else None
    goal = snap.get("goal")
    aim = None
    if goal:
        aim = f"{describe(HeadAngles(goal['yaw'], goal['pitch']))} ({goal['reason']})"
    if state in (None, "disabled"):
        return "none"
    if state == "seeking":
        step = outline.running_step()
        if step is None:
            return aim or "none"
        where = step.name + (f" (step {step.index} of {step.of})" if step.of > MANY_STEPS else "")
        return f"{where}; {aim}" if aim else where
    if state == "location" and aim is None and mode and mode.get("location"):
        x, y, z = mode["location"]
        return f"point ({x:.2f}, {y:.2f}, {z:.2f}) m, aim not planned yet"
    return aim or "none"
