"""The size a live view fits: what the user gave, else the terminal's at this redraw.

``attention-watch`` and ``attention-demo`` redraw the whole screen on every snapshot,
so a header that scrolled off would be gone; they measure the terminal each time
(``shutil.get_terminal_size``), so a resized window is fitted at the next redraw.
Output that is not a terminal (a pipe, a file) has no size: it gets everything, unless
a width or height is given.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable

Size = tuple[int | None, int | None]
"""Columns and lines; None: no limit."""


def view_size(
    width: int | None,
    height: int | None,
    tty: bool,
    measure: Callable[[], os.terminal_size] = shutil.get_terminal_size,
) -> Size:
    """``width`` and ``height`` where given; the rest measured if ``tty``, else no limit."""
    if not tty or (width is not None and height is not None):
        return width, height
    size = measure()
    return (size.columns if width is None else width, size.lines if height is None else height)
