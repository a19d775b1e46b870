"""The folders show the layers, and imports respect them: read from the source itself."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def imports_of(path: Path) -> set[str]:
    """Every module a file imports (absolute names; relative ones resolved).

    ``from package import name`` counts as importing ``package`` and ``package.name``
    (``name`` may be a submodule: ``from ros_adapter import conversions``).
    """
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    package = ".".join(path.relative_to(REPO).with_suffix("").parts[:-1])
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                base = f"{base}.{node.module}" if node.module else base
            elif node.module:
                base = node.module
            else:
                continue
            found.add(base)
            found |= {f"{base}.{alias.name}" for alias in node.names if alias.name != "*"}
    return found


ROS_PARTS = ("node", "sim", "tools", "codegen")
"""ros_adapter's subpackages."""
ROS_SHARED = ("__init__", "clients", "conversions", "lifecycle")
"""The modules at ros_adapter's top level, shared by (or beside) its subpackages."""
PARTS = tuple(f"ros_adapter.{name}" for name in ROS_PARTS if name != "codegen")
SHARED = tuple(f"ros_adapter.{name}" for name in ROS_SHARED if name != "__init__")


def files(folder: str) -> list[Path]:
    return sorted((REPO / folder).rglob("*.py"))


def offending(folder: str, forbidden: tuple[str, ...]) -> list[str]:
    prefixes = tuple(f"{name}." for name in forbidden)
    bad = []
    for path in files(folder):
        for name in imports_of(path):
            if name in forbidden or name.startswith(prefixes):
                bad.append(f"{path.relative_to(REPO)} imports {name}")
    return bad


@pytest.mark.parametrize(
    ("folder", "forbidden"),
    [
        ("attention_bt", ("rospy", "actionlib", "genpy", "ros_adapter", "trees")),
        ("trees", ("rospy", "actionlib", "genpy", "ros_adapter")),
        ("attention_bt/model", ("py_trees", "attention_bt.behaviours", "attention_bt.blackboard")),
        ("attention_bt/model", ("attention_bt.ports", "attention_bt.sim", "attention_bt.metrics")),
        ("attention_bt/sim", ("py_trees", "attention_bt.behaviours", "attention_bt.blackboard")),
        ("attention_bt/metrics", ("py_trees", "attention_bt.behaviours", "attention_bt.sim")),
        ("benchmarks", ("tests",)),
        # ros_adapter's parts meet over ROS, not through imports; the generators run
        # at set-up, before the interface types they generate exist.
        ("ros_adapter/node", ("ros_adapter.tools", "ros_adapter.sim", "ros_adapter.codegen")),
        ("ros_adapter/sim", ("ros_adapter.node", "ros_adapter.tools", "ros_adapter.codegen")),
        ("ros_adapter/tools", ("ros_adapter.node", "ros_adapter.sim", "ros_adapter.codegen")),
        ("ros_adapter/codegen", ("rospy", "actionlib", "attention_bt", "trees", *SHARED, *PARTS)),
    ],
)
def test_a_layer_does_not_import_the_layers_above_it(
    folder: str, forbidden: tuple[str, ...]
) -> None:
    assert offending(folder, forbidden) == []


def test_tests_do_not_import_benchmarks() -> None:
    assert offending("tests", ("benchmarks", "quality_metrics")) == []


def test_small_inversions_are_gone() -> None:
    geometry = imports_of(REPO / "attention_bt/model/geometry.py")
    blackboard = imports_of(REPO / "attention_bt/blackboard.py")
    assert "attention_bt.model.config" not in geometry
    assert "attention_bt.model.saliency" not in blackboard


def test_no_code_edits_the_import_path() -> None:
    for folder in ("attention_bt", "trees", "ros_adapter", "benchmarks", "tests"):
        for path in files(folder):
            if path.name == "test_layers.py":
                continue
            assert "sys.path.insert" not in path.read_text(encoding="utf-8"), path


def test_ros_adapter_keeps_only_its_shared_modules_at_the_top() -> None:
    top = REPO / "ros_adapter"
    assert sorted(path.stem for path in top.glob("*.py")) == sorted(ROS_SHARED)
    packages = {path.parent.name for path in top.glob("*/__init__.py")}
    assert packages == set(ROS_PARTS)


def test_ros_adapter_shared_modules_import_no_subpackage() -> None:
    forbidden = tuple(f"ros_adapter.{name}" for name in ROS_PARTS)
    prefixes = tuple(f"{name}." for name in forbidden)
    bad = [
        f"{path.relative_to(REPO)} imports {name}"
        for path in sorted((REPO / "ros_adapter").glob("*.py"))
        for name in imports_of(path)
        if name in forbidden or name.startswith(prefixes)
    ]
    assert bad == []
