"""The live tree fits the terminal it is shown in (issue 23, "What a newcomer sees").

Most tests render a hand-made snapshot of a seeking search of 42 steps, shaped as the
node publishes it (:func:`trees.render.snapshot`), so every expected line and count
is written here, not read from the renderer; one renders the real tree.
"""

from __future__ import annotations

import math
import re
from typing import Any

import pytest
from py_trees.common import Status

from attention_bt.model.config import AttentionConfig
from trees.render import COLOURS, RESET, render, snapshot
from trees.screen import clip, fit, visible

from .rig import Rig

STEPS = 42
RUNNING = 8
"""The search's step under way (1-based): 7 done before it, 34 to come."""


def search_steps() -> list[str]:
    """42 step names as the seeking tree names them: five headings of looks and dwells
    with a base turn between them (cut to 40), then home and the outcome."""
    names: list[str] = []
    for heading in range(1, 6):
        if heading > 1:
            names.append(f"Turn base {heading - 1}")
        for i, yaw in enumerate((-40, 0, 40, 0)):
            names += [f"h{heading} look {yaw:+d}", f"h{heading} dwell {i + 1}"]
    return [*names[: STEPS - 2], "Back to start heading", "Not found"]


def row(depth: int, kind: str, name: str, status: str, feedback: str = "") -> dict[str, Any]:
    return {"depth": depth, "kind": kind, "name": name, "status": status, "feedback": feedback}


def search_rows(running: int, feedback: str) -> list[dict[str, Any]]:
    rows = []
    for i, name in enumerate(search_steps(), start=1):
        if i < running:
            rows.append(row(7, "-->", name, "SUCCESS", f"done: {name}"))
        elif i == running:
            rows.append(row(7, "-->", name, "RUNNING", feedback))
        else:
            rows.append(row(7, "-->", name, "INVALID"))
    return rows


def guard(name: str, status: str) -> list[dict[str, Any]]:
    return [row(2, "-^-", f"{name}?", status), row(3, "[-]", name, "INVALID")]


def seeking_snapshot(
    running: int = RUNNING, feedback: str = "holding, 1.0 s left", **changes: Any
) -> dict[str, Any]:
    """The node's snapshot during a search, its step ``running`` under way and saying
    ``feedback``; ``changes`` replace the snapshot's other keys."""
    tree = [
        row(0, "/_/", "Attention", "RUNNING"),
        row(1, "[-]", "Topics2BB", "SUCCESS"),
        row(2, "-->", "Inputs2BB", "SUCCESS", "no voice; no image"),
        row(2, "-->", "ModeRequests2BB", "SUCCESS", "mode seeking (request #2)"),
        row(2, "-->", "Switch mode", "SUCCESS", "running seeking (request #2)"),
        row(1, "[o]", "Modes", "RUNNING"),
        *guard("Social", "FAILURE"),
        *guard("Scanning", "FAILURE"),
        row(2, "-^-", "Seeking?", "RUNNING"),
        row(3, "[-]", "Seeking", "RUNNING"),
        row(4, "-->", "Begin seeking", "SUCCESS", "seeking: a new search"),
        row(4, "-^-", "Seek", "RUNNING", "Search or hold: running"),
        row(5, "[o]", "Search or hold", "RUNNING"),
        row(6, "[-]", "Over", "FAILURE"),
        row(7, "-->", "Search over?", "FAILURE", "seeking/1: still searching"),
        row(7, "-->", "Hold the outcome", "INVALID"),
        row(6, "[-]", "Gaze now", "FAILURE"),
        row(7, "-->", "Mutual gaze?", "FAILURE", "no mutual gaze"),
        row(7, "-->", "Face the gaze", "INVALID"),
        row(7, "-->", "Meet the eyes", "INVALID"),
        row(7, "-->", "Found: hold", "INVALID"),
        row(6, "[-]", "Search", "RUNNING"),
        *search_rows(running, feedback),
        *guard("Location", "INVALID")[:1],
        *guard("Disabled", "INVALID")[:1],
        row(2, "-->", "No mode", "INVALID"),
        row(1, "-->", "Report status", "SUCCESS", "seeking/1"),
    ]
    snap: dict[str, Any] = {
        "mode_state": "searching",
        "tick": 321,
        "time": 16.05,
        "mode": {"state": "seeking", "seq": 2, "location": None},
        "status": {"state": "seeking", "value": 1},
        "goal": None,
        "input_ages": {"faces": 0.1, "voice": None, "image": None, "joints": 0.0, "pose": 0.0},
        "tree": tree,
    }
    snap.update(changes)
    return snap


HEADER = "mode: seeking (request #2)   status: seeking/1   tick: 321"
STEP_UNDER_WAY = "--> h1 dwell 4 [*] -- holding, 1.0 s left"  # step 8 of search_steps()
DONE = "✓ 7 steps done (h1 look -40 to h1 look +0)"
TO_COME = "… 34 more (Turn base 1 to Not found)"

SIZES = [(100, 30), (160, 50)]


def shown(text: str) -> list[str]:
    """The screen's lines as the terminal shows them, indentation dropped."""
    return [visible(line).strip() for line in text.splitlines()]


# --- a long search -----------------------------------------------------------------


@pytest.mark.parametrize(("width", "height"), SIZES)
def test_a_long_search_shows_its_step_under_way_with_the_rest_folded(
    width: int, height: int
) -> None:
    lines = shown(render(seeking_snapshot(), colour=True, width=width, height=height))
    assert lines[0] == HEADER
    assert lines[1] == "target: h1 dwell 4 (step 8 of 42)"
    assert lines.index(DONE) + 1 == lines.index(STEP_UNDER_WAY) == lines.index(TO_COME) - 1
    assert not any("h1 look -40 [" in line or "Not found [" in line for line in lines)


@pytest.mark.parametrize(("width", "height"), SIZES)
@pytest.mark.parametrize("full", [False, True])
def test_no_line_is_wider_or_more_than_the_terminal(width: int, height: int, full: bool) -> None:
    long_feedback = "turning to the sound heard " + "far " * 60 + "away"
    snap = seeking_snapshot(feedback=long_feedback)
    lines = render(snap, colour=True, full=full, width=width, height=height).splitlines()
    assert len(lines) <= height
    assert max(len(visible(line)) for line in lines) <= width
    if not full:  # with every step, the step under way is below a 30-line screen
        running = next(visible(line) for line in lines if "h1 dwell 4 [*]" in line)
        assert len(running) == width and running.endswith(" far fa…")


def test_a_tall_terminal_shows_finished_subtrees_and_a_short_one_folds_them() -> None:
    tall = shown(render(seeking_snapshot(), width=160, height=50))
    short = shown(render(seeking_snapshot(), width=100, height=30))
    assert "--> Mutual gaze? [✕] -- no mutual gaze" in tall
    assert "--> Mutual gaze? [✕] -- no mutual gaze" not in short
    assert "[-] Gaze now [✕]" in short  # its own line stays
    assert not any(line.endswith("more lines") for line in tall + short)  # nothing cut


def test_full_shows_every_step() -> None:
    lines = shown(render(seeking_snapshot(), full=True))
    for name in search_steps():
        assert any(line.startswith(f"--> {name} [") for line in lines), name
    assert DONE not in lines and TO_COME not in lines


def test_a_search_at_its_first_step_has_nothing_done_to_fold() -> None:
    lines = shown(render(seeking_snapshot(running=1), width=100, height=30))
    assert "--> h1 look -40 [*] -- holding, 1.0 s left" in lines
    assert "… 41 more (h1 dwell 1 to Not found)" in lines
    assert not any("done (" in line for line in lines)


def test_one_step_done_is_said_in_the_singular() -> None:
    lines = shown(render(seeking_snapshot(running=2)))
    assert "✓ 1 step done (h1 look -40)" in lines


def test_what_does_not_fit_is_cut_below_the_header_with_a_count() -> None:
    lines = shown(render(seeking_snapshot(), width=100, height=12))
    assert len(lines) == 12
    assert lines[0] == HEADER
    assert lines[3].startswith("inputs: faces 0.1 s ago")
    assert re.fullmatch(r"… \d+ more lines", lines[-1]), lines[-1]


def test_without_a_size_nothing_is_cut() -> None:
    text = render(seeking_snapshot())
    assert "more lines" not in text
    assert "--> Report status [✓] -- seeking/1" in shown(text)


# --- what the header says each mode aims at ----------------------------------------

STALE_GOAL = {"yaw": math.radians(33.0), "pitch": math.radians(11.0), "reason": "point 1.8 m"}


def test_disabled_shows_no_target_whatever_the_goal_key_holds() -> None:
    snap = seeking_snapshot(mode={"state": "disabled", "seq": 5, "location": None})
    snap["goal"] = STALE_GOAL
    assert shown(render(snap))[1] == "target: none"


def test_social_shows_the_person_and_their_direction() -> None:
    goal = {"yaw": math.radians(15.0), "pitch": 0.0, "reason": "staying with face 1 'ada'"}
    snap = seeking_snapshot(mode={"state": "social", "seq": 1, "location": None}, goal=goal)
    assert shown(render(snap))[1] == "target: yaw +15 pitch +0 deg (staying with face 1 'ada')"


def test_location_shows_the_point_before_its_aim_is_planned() -> None:
    mode = {"state": "location", "seq": 3, "location": [1.5, 1.0, 0.8]}
    snap = seeking_snapshot(mode=mode)
    assert shown(render(snap))[1] == "target: point (1.50, 1.00, 0.80) m, aim not planned yet"
    snap["goal"] = STALE_GOAL | {"reason": "point 1.8 m ahead-left at 0.80 m height"}
    assert shown(render(snap))[1] == (
        "target: yaw +33 pitch +11 deg (point 1.8 m ahead-left at 0.80 m height)"
    )


def test_seeking_shows_the_sweep_position_not_an_old_goal() -> None:
    lines = shown(render(seeking_snapshot(running=3)))
    assert lines[1] == "target: h1 look +0 (step 3 of 42)"


# --- the real tree ----------------------------------------------------------------


def test_the_real_search_at_100_by_30_shows_its_step_under_way() -> None:
    rig = Rig.attention(AttentionConfig())
    rig.request("seeking")
    rig.tick(60)  # into the first heading's sweep
    assert rig.root is not None
    steps = rig.node("Search").children
    under_way = next(s for s in steps if s.status == Status.RUNNING)
    done = sum(1 for s in steps if s.status == Status.SUCCESS)
    lines = shown(render(snapshot(rig.root), colour=True, width=100, height=30))
    assert len(lines) <= 30 and max(map(len, lines)) <= 100
    assert lines[0].startswith("mode: seeking (request #1)")
    assert any(line.startswith(f"--> {under_way.name} [*]") for line in lines)
    assert any(re.match(rf"✓ {done} steps? done \(", line) for line in lines)
    assert any(line.startswith(f"… {len(steps) - done - 1} more (") for line in lines)


# --- fitting lines ----------------------------------------------------------------


def test_fit_keeps_the_first_lines_and_counts_the_rest() -> None:
    lines = [f"line {i}" for i in range(1, 11)]
    assert fit(lines, height=4) == ["line 1", "line 2", "line 3", "… 7 more lines"]
    assert fit(lines, height=10) == lines
    assert fit(lines, height=9)[-1] == "… 2 more lines"


def test_colour_codes_take_no_columns() -> None:
    green = f"{COLOURS['SUCCESS']}{'x' * 10}{RESET}"
    assert clip(green, 10) == green
    assert clip(green, 5) == f"{COLOURS['SUCCESS']}xxxx…{RESET}"
    assert clip("plain text", 6) == "plain…"


def test_a_coloured_and_a_plain_rendering_show_the_same_text() -> None:
    snap = seeking_snapshot(feedback="far " * 60)
    plain = render(snap, width=100, height=30)
    coloured = render(snap, colour=True, width=100, height=30)
    assert "\033[" in coloured
    assert [visible(line) for line in coloured.splitlines()] == plain.splitlines()
