"""The size a live view (attention-watch, attention-demo) fits at each redraw."""

from __future__ import annotations

import os

from ros_adapter.tools.terminal import view_size


class Terminal:
    """A terminal whose size can change between redraws; counts how often it is asked."""

    def __init__(self, columns: int, lines: int) -> None:
        self.size = os.terminal_size((columns, lines))
        self.asked = 0

    def measure(self) -> os.terminal_size:
        self.asked += 1
        return self.size


def test_a_terminal_is_measured_at_every_redraw_so_a_resize_is_followed() -> None:
    term = Terminal(100, 30)
    assert view_size(None, None, True, term.measure) == (100, 30)
    term.size = os.terminal_size((160, 50))
    assert view_size(None, None, True, term.measure) == (160, 50)
    assert term.asked == 2


def test_a_size_given_wins_over_the_terminals() -> None:
    term = Terminal(100, 30)
    assert view_size(80, None, True, term.measure) == (80, 30)
    assert view_size(None, 12, True, term.measure) == (100, 12)
    assert view_size(80, 12, True, term.measure) == (80, 12)


def test_output_that_is_not_a_terminal_has_no_limit_unless_given() -> None:
    term = Terminal(100, 30)
    assert view_size(None, None, False, term.measure) == (None, None)
    assert view_size(None, 12, False, term.measure) == (None, 12)
    assert term.asked == 0
