"""py-spy on the attention node: the tool itself, and the node's stacks sorted into
activities (the tree's tick by mode, the input callbacks, the publishers, rospy).

py-spy comes from its own small venv (``build/tools-venv``, made on first use from
``scripts/profile-tools.txt``: py-spy at an exact version, with its hashes), never
from the project's. It reads the node's memory with ptrace: as root, or with
``kernel.yama.ptrace_scope`` 0. Used by ``benchmarks/profile_node.py`` (one mode, the
simulator as the world) and ``benchmarks/performance.py --py-spy`` (each phase).
"""

from __future__ import annotations

import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
TOOLS = REPO / "build" / "tools-venv"
TOOLS_LOCK = REPO / "scripts" / "profile-tools.txt"
RATE_HZ = 200
"""Samples a second: py-spy's default is 100."""

ACTIVITIES: tuple[tuple[str, str], ...] = (
    # (activity, a regular expression over the stack's frames), first match wins;
    # frames are py-spy's "function (file:line)", outermost first
    ("publish: /overtAttention/tree (rqt_py_trees)", r"tree_topics\.py"),
    ("publish: /diagnostics", r"diagnostic_updater|node/diagnostics\.py|node/health\.py"),
    (
        "publish: /overtAttention/events",
        r"after_tick \(ros_adapter/node/main|attention_bt/events\.py",
    ),
    ("publish: /overtAttention/mode (status)", r"node/mode_service\.py"),
    ("head: goals to the trajectory controller", r"node/head\.py"),
    ("input: /joint_states", r"joint_state_wire\.py|_on_joint"),
    ("input: face messages", r"_on_faces|put_faces|latency\.py"),
    ("input: camera frames", r"_on_image|put_image|conversions\.py"),
    ("input: voices, pose, other callbacks", r"node/sensors\.py"),
    ("tree: social", r"behaviours/social\.py|model/social_|model/fixation\.py"),
    ("tree: scanning", r"behaviours/scanning\.py|model/saliency\.py|model/motion"),
    ("tree: seeking", r"behaviours/seeking\.py"),
    ("tree: location", r"behaviours/location\.py"),
    ("tree: look at (plans, superposition)", r"behaviours/actions\.py|model/superposition"),
    ("tree: inputs to the blackboard", r"behaviours/inputs\.py"),
    ("tree: py_trees machinery", r"py_trees/"),
    ("tree: other behaviours", r"attention_bt/|trees/"),
    ("rospy: receiving, deserialising", r"rospy/impl/tcpros|genpy|rospy/topics\.py"),
    ("rospy: other", r"rospy/|rosgraph|xmlrpc"),
)


def py_spy() -> Path:
    """py-spy from its own venv, made (once) from the locked scripts/profile-tools.txt."""
    exe = TOOLS / "bin" / "py-spy"
    if exe.exists():
        return exe
    print(f"profile: installing py-spy into {TOOLS} ({TOOLS_LOCK.name})", file=sys.stderr)
    subprocess.run(["/usr/bin/python3", "-m", "venv", str(TOOLS)], check=True)
    subprocess.run(
        [str(TOOLS / "bin" / "python"), "-m", "pip", "install", "--quiet"]
        + ["--disable-pip-version-check", "--require-hashes", "--no-deps"]
        + ["-r", str(TOOLS_LOCK)],
        check=True,
    )
    return exe


def record(pid: int, seconds: float, out: Path) -> subprocess.Popen[bytes]:
    """Start ``py-spy record --gil`` on ``pid`` for ``seconds``, collapsed stacks into
    ``out``; the caller waits for it (``wait()``)."""
    out.parent.mkdir(parents=True, exist_ok=True)
    return subprocess.Popen(
        [str(py_spy()), "record", "--gil", "--rate", str(RATE_HZ), "--format", "raw"]
        + ["--duration", str(max(1, round(seconds))), "--pid", str(pid), "--output", str(out)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )


def activity_of(stack: str) -> str:
    """The first of :data:`ACTIVITIES` whose pattern is in the stack, else "other"."""
    for name, pattern in ACTIVITIES:
        if re.search(pattern, stack):
            return name
    return "other"


def shares(collapsed: str) -> Counter[str]:
    """Samples per activity in py-spy's collapsed output (``frames count`` lines)."""
    out: Counter[str] = Counter()
    for line in collapsed.splitlines():
        stack, _, count = line.rpartition(" ")
        if stack and count.isdigit():
            out[activity_of(stack)] += int(count)
    return out


def table(counts: Counter[str], seconds: float) -> list[str]:
    """Lines: each activity's share of the samples and of one core (samples over
    :data:`RATE_HZ` times ``seconds``)."""
    total = sum(counts.values()) or 1
    lines = [f"{'activity':<46} {'share':>7} {'% core':>7}"]
    for name, n in counts.most_common():
        lines.append(f"{name:<46} {n / total * 100:>6.1f}% {n / (RATE_HZ * seconds) * 100:>6.2f}")
    return lines
