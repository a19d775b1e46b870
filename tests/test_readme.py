"""The README's first screen and its links (no ROS): the two set-up commands exist and
CI runs the test one, the picture is there, and every link reaches a file (and a
heading, when it names one)."""

from __future__ import annotations

import os
import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
README = (REPO / "README.md").read_text(encoding="utf-8")
LINK = re.compile(r"\]\(([^)\s]+)\)")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def slug(heading: str) -> str:
    """A heading's anchor as GitHub makes it: lower case, punctuation dropped, spaces to
    hyphens."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def anchors(path: Path) -> set[str]:
    lines = path.read_text(encoding="utf-8").splitlines()
    return {slug(line.lstrip("#")) for line in lines if line.startswith("#")}


def test_the_first_screen_is_a_sentence_a_picture_and_the_two_commands() -> None:
    lines = [line for line in README.splitlines() if line.strip()]
    assert lines[0] == "# attention-bt"
    picture = next(i for i, line in enumerate(lines) if line.startswith("!["))
    demo = lines.index("    ./scripts/demo.sh        # the main job: the simulated demo")
    test = lines.index(
        "    ./scripts/test.sh        # the whole test suite (ruff, mypy, pytest on both cores)"
    )
    assert picture < demo < test < 12, lines[:12]
    assert "docs/img/live-tree.png" in lines[picture]


def test_the_commands_exist_and_ci_runs_the_test_command() -> None:
    for script in ("scripts/demo.sh", "scripts/test.sh", "scripts/readme-picture.sh"):
        assert os.access(REPO / script, os.X_OK), script
        assert script in README, script
    ci = (REPO / ".ci" / "run").read_text(encoding="utf-8").strip().splitlines()
    assert ci[-1] == "exec ./scripts/test.sh"


def test_the_picture_is_a_png_of_a_terminal() -> None:
    data = (REPO / "docs" / "img" / "live-tree.png").read_bytes()
    assert data.startswith(PNG_SIGNATURE)
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert 600 <= width <= 1600 and 400 <= height <= 1200, (width, height)


def test_every_link_reaches_a_file_and_its_heading() -> None:
    links = [link for link in LINK.findall(README) if "://" not in link]
    assert len(links) >= 10, links
    for link in links:
        target, _, anchor = link.partition("#")
        path = REPO / target
        assert path.is_file(), link
        if anchor:
            assert anchor in anchors(path), f"{link}: no heading {anchor!r} in {target}"


def test_the_measured_section_is_a_line_for_each_report() -> None:
    measured = README.split("## Measured", 1)[1].split("\n## ", 1)[0]
    items = [line for line in measured.splitlines() if line.startswith("- ")]
    assert len(items) == 2
    assert "docs/performance.md" in measured and "docs/quality.md" in measured
    assert "|" not in measured  # no table: the long figures live in the reports
