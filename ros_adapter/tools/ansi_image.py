"""A terminal's text with its colours (ANSI SGR escape sequences) as a picture.

For the README's picture of the live tree (``readme_picture``): ``tmux capture-pane
-p -e`` gives a pane's lines with the escape sequences that colour them, and
:func:`render` draws them on a grid of the pane's size, one monospaced cell a
character. The colours are those the tree's render uses (``trees/render.py``: green
SUCCESS, red FAILURE, yellow RUNNING, grey INVALID) and the rest of the 16 a terminal
has, in the bright variant too; ``39`` and ``0`` go back to the default colour. Other
attributes (bold, backgrounds, 256 colours) are read past and drawn plain.

Needs Pillow (a dependency of matplotlib, in the venv's locked test packages) and a
monospaced font: DejaVu Sans Mono from Debian's fonts-dejavu-core, else the copy that
ships with matplotlib.
"""

from __future__ import annotations

import importlib.util
import re
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from PIL import Image, ImageFont

RGB = tuple[int, int, int]

BACKGROUND: RGB = (24, 24, 24)
FOREGROUND: RGB = (208, 208, 208)
PALETTE: dict[int, RGB] = {
    30: (40, 40, 40),
    31: (205, 49, 49),  # FAILURE
    32: (13, 188, 121),  # SUCCESS
    33: (229, 229, 16),  # RUNNING
    34: (36, 114, 200),
    35: (188, 63, 188),
    36: (17, 168, 205),
    37: (229, 229, 229),
    90: (118, 118, 118),  # INVALID (bright black: grey)
    91: (241, 76, 76),
    92: (35, 209, 139),
    93: (245, 245, 67),
    94: (59, 142, 234),
    95: (214, 112, 214),
    96: (41, 184, 219),
    97: (255, 255, 255),
}
"""Foreground colours by SGR code (the VS Code terminal's, readable on a dark page)."""

SGR = re.compile(r"\x1b\[([0-9;]*)m")
OTHER_ESCAPE = re.compile(r"\x1b\[[0-9;?]*[A-Za-ln-z]")
"""Escape sequences that are not colours (cursor moves, clears): dropped."""

FONTS = (
    Path("/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf"),
    Path("mpl-data/fonts/ttf/DejaVuSansMono.ttf"),  # under matplotlib's folder
)


@dataclass(frozen=True)
class Cell:
    char: str
    colour: RGB


def colour_after(codes: str, colour: RGB) -> RGB:
    """The foreground colour after the SGR parameters ``codes`` (``"32"``, ``"0;31"``)."""
    params = [int(p) if p else 0 for p in codes.split(";")] if codes else [0]
    i = 0
    while i < len(params):
        code = params[i]
        if code in (0, 39):
            colour = FOREGROUND
        elif code in PALETTE:
            colour = PALETTE[code]
        elif code in (38, 48) and i + 1 < len(params):
            # 256 colours (5;n) or true colour (2;r;g;b): skipped, the colour kept
            i += 2 if params[i + 1] == 5 else 4
        i += 1
    return colour


def cells(text: str) -> list[list[Cell]]:
    """``text``'s lines as rows of coloured cells; a colour lasts across lines, as in a
    terminal, until another sequence changes it."""
    rows: list[list[Cell]] = []
    colour = FOREGROUND
    for line in OTHER_ESCAPE.sub("", text).split("\n"):
        row: list[Cell] = []
        pos = 0
        for match in SGR.finditer(line):
            row.extend(Cell(ch, colour) for ch in line[pos : match.start()])
            colour = colour_after(match.group(1), colour)
            pos = match.end()
        row.extend(Cell(ch, colour) for ch in line[pos:])
        rows.append(row)
    return rows


def font_path() -> Path:
    """DejaVu Sans Mono: Debian's, else matplotlib's copy; an error says how to get one."""
    if FONTS[0].is_file():
        return FONTS[0]
    spec = importlib.util.find_spec("matplotlib")
    if spec is not None and spec.origin is not None:
        bundled = Path(spec.origin).parent / FONTS[1]
        if bundled.is_file():
            return bundled
    raise FileNotFoundError(
        f"no monospaced font: {FONTS[0]} is missing (apt-get install fonts-dejavu-core)"
    )


def load_font(size: int) -> ImageFont.FreeTypeFont:
    from PIL import ImageFont

    return ImageFont.truetype(str(font_path()), size)


def render(
    text: str, columns: int, lines: int, font_size: int = 14, padding: int = 10
) -> Image.Image:
    """``text`` drawn on a ``columns`` × ``lines`` grid (the pane's size, whatever the
    text holds: what lies outside is cut), ``padding`` pixels round it."""
    from PIL import Image, ImageDraw

    font = load_font(font_size)
    cell_w = round(font.getlength("M"))
    ascent, descent = font.getmetrics()
    cell_h = ascent + descent
    size = (columns * cell_w + 2 * padding, lines * cell_h + 2 * padding)
    image = Image.new("RGB", size, BACKGROUND)
    draw = ImageDraw.Draw(image)
    for y, row in enumerate(cells(text)[:lines]):
        for x, cell in enumerate(row[:columns]):
            if not cell.char.isspace():
                at = (padding + x * cell_w, padding + y * cell_h)
                draw.text(at, cell.char, font=font, fill=cell.colour)
    return image
