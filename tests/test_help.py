"""Every console script's ``--help`` says what it does in whole sentences (the node's
used to stop at "wire-compatible with the"), and the node's says how to override any
configuration key and where they are listed."""

from __future__ import annotations

import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SCRIPTS = sorted(tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["scripts"])
BIN = Path(sys.executable).parent


def help_text(script: str) -> str:
    done = subprocess.run(
        [str(BIN / script), "--help"], capture_output=True, text=True, timeout=60, check=False
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def description(text: str) -> str:
    """The paragraph after the usage lines, joined into one line."""
    paragraphs = [p for p in re.split(r"\n\s*\n", text) if p.strip()]
    assert len(paragraphs) >= 2, text
    return " ".join(paragraphs[1].split())


@pytest.mark.parametrize("script", SCRIPTS)
def test_the_description_is_whole_sentences(script: str) -> None:
    said = description(help_text(script))
    assert said.endswith("."), said
    assert len(said.split()) >= 8, said


def test_the_node_says_how_to_override_a_key_and_where_they_are_listed() -> None:
    text = " ".join(help_text("attention-node").split())
    assert "_key:=value override any configuration key" in text
    assert "overtAttentionConfiguration.ini" in text
    assert "wire-compatible with the original C++ node" in text
