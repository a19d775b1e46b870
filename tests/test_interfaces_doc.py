"""docs/interfaces.md lists every (state, value) the node publishes with the test that
shows it: every test it names exists, and every mode's values are listed."""

from __future__ import annotations

import ast
import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "interfaces.md"


def status_rows() -> list[tuple[str, int, list[str]]]:
    rows = []
    for line in DOC.read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and cells[1].isdigit():
            state = cells[0].strip("`")
            rows.append((state, int(cells[1]), re.findall(r"`([^`]+::[^`]+)`", cells[3])))
    return rows


def functions_in(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return {n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)}


def test_every_mode_and_value_the_node_publishes_is_documented() -> None:
    listed = {(state, value) for state, value, _ in status_rows()}
    expected = {("social", 1), ("social", 2), ("scanning", 1), ("scanning", 2)}
    expected |= {("seeking", 1), ("seeking", 2), ("seeking", 3)}
    expected |= {("location", 1), ("location", 2), ("location", 3)}
    expected |= {("disabled", 1), ("disabled", 2), ("any", 1)}
    assert listed == expected


def test_every_row_names_tests_that_exist() -> None:
    for state, value, refs in status_rows():
        assert refs, f"{state}/{value} names no test"
        for ref in refs:
            file, name = ref.split("::")
            assert name in functions_in(REPO / file), f"{state}/{value}: {ref} not found"
