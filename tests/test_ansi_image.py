"""A terminal's coloured text as a picture (ros_adapter/tools/ansi_image.py), no ROS:
the picture has the pane's size, and each colour the tree uses lands in its cell.

Positions are measured on the pictures themselves (a column's width is what one more
column adds), and colours are judged by their channels, not by the palette's values.
"""

from __future__ import annotations

from PIL import Image

from ros_adapter.tools.ansi_image import render

BLOCK = "\u2588"  # a full block: its cell's middle is ink
FONT = 14


def cell_size() -> tuple[float, float, int]:
    """A cell's width and height and the padding, from pictures of two pane sizes."""
    small, large = render("", 10, 4, FONT).size, render("", 30, 8, FONT).size
    width, height = (large[0] - small[0]) / 20, (large[1] - small[1]) / 4
    return width, height, round((small[0] - 10 * width) / 2)


def middle_of(image: Image.Image, column: int, line: int) -> tuple[int, int, int]:
    width, height, pad = cell_size()
    x, y = pad + (column + 0.5) * width, pad + (line + 0.5) * height
    pixel = image.getpixel((round(x), round(y)))
    assert isinstance(pixel, tuple)
    return (int(pixel[0]), int(pixel[1]), int(pixel[2]))


def test_the_picture_follows_the_pane_size_not_the_text() -> None:
    width, height, pad = cell_size()
    assert 0.5 * FONT <= width <= 0.7 * FONT  # a monospaced font's advance
    assert 1.0 * FONT <= height <= 1.5 * FONT
    assert render("", 20, 6, FONT).size == render("x" * 50 + "\n" * 20, 20, 6, FONT).size
    assert render("", 20, 6, FONT).size == (20 * width + 2 * pad, 6 * height + 2 * pad)


def test_each_colour_of_the_tree_lands_in_its_cell() -> None:
    text = (
        f"ab\033[32m{BLOCK}\033[39m {BLOCK}\n"  # green (SUCCESS) at column 2, plain at 4
        f"\033[31m{BLOCK}\033[33m{BLOCK}\033[90m{BLOCK}\033[0m{BLOCK}"  # red, yellow, grey
    )
    image = render(text, 12, 3, FONT)
    red, green, blue = middle_of(image, 2, 0)
    assert green > 120 and green > red + 60 and green > blue + 40, (red, green, blue)
    r, g, b = middle_of(image, 0, 1)
    assert r > 150 and r > g + 80 and r > b + 80, (r, g, b)
    r, g, b = middle_of(image, 1, 1)
    assert r > 150 and g > 150 and b < 100, (r, g, b)
    grey = middle_of(image, 2, 1)
    plain = middle_of(image, 3, 1)
    assert max(grey) - min(grey) < 20 and 80 < grey[0] < 160, grey
    assert max(plain) - min(plain) < 20 and plain[0] > grey[0] + 40, (plain, grey)
    assert middle_of(image, 4, 0) == plain  # back to plain after 39 too


def test_background_stays_where_nothing_is_written_and_dark() -> None:
    image = render(f"\033[32m{BLOCK}  \033[0m", 6, 2, FONT)
    background = middle_of(image, 1, 0)
    assert background == middle_of(image, 5, 1)
    assert max(background) < 60


def test_a_colour_lasts_across_lines_and_other_escapes_take_no_cell() -> None:
    image = render(f"\033[31m\033[H\033[2J{BLOCK}\n{BLOCK}\033[0m", 4, 2, FONT)
    for line in (0, 1):
        r, g, b = middle_of(image, 0, line)
        assert r > 150 and r > g + 80, (line, r, g, b)
