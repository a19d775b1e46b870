"""Lines that fit a terminal: no wider than its width, no more than its height.

Widths are measured on the visible text: ANSI escape sequences (the render's colours)
take no columns, and a line cut inside a coloured stretch ends with a reset, so the
colour never runs into the next line. Every character counts one column (the tree's
symbols and the ellipsis are one column wide in a terminal).
"""

from __future__ import annotations

import re

ANSI = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]")
RESET = "\033[0m"
ELLIPSIS = "…"


def visible(line: str) -> str:
    """``line`` as the terminal shows it: without escape sequences."""
    return ANSI.sub("", line)


def clip(line: str, width: int) -> str:
    """``line`` cut to ``width`` visible columns, the last one an ellipsis when cut."""
    if len(visible(line)) <= width:
        return line
    keep = max(width - 1, 0)
    out: list[str] = []
    shown = 0
    coloured = False
    pos = 0
    while pos < len(line) and shown < keep:
        code = ANSI.match(line, pos)
        if code is not None:
            out.append(code.group())
            coloured = code.group() != RESET
            pos = code.end()
            continue
        out.append(line[pos])
        shown += 1
        pos += 1
    if width > 0:
        out.append(ELLIPSIS)
    if coloured:
        out.append(RESET)
    return "".join(out)


def more_lines(hidden: int) -> str:
    """The marker that ends a cut screen."""
    return f"{ELLIPSIS} {hidden} more line{'s' if hidden != 1 else ''}"


def fit(lines: list[str], width: int | None = None, height: int | None = None) -> list[str]:
    """``lines`` clipped to ``width`` and, when there are more than ``height``, the
    first ``height - 1`` and a last line saying how many more were cut (None: no
    limit). The first lines stay: a header at the top is never cut before the rest."""
    if height is not None and len(lines) > height:
        shown = max(height - 1, 0)
        lines = [*lines[:shown], more_lines(len(lines) - shown)][: max(height, 0)]
    if width is not None:
        lines = [clip(line, width) for line in lines]
    return lines
