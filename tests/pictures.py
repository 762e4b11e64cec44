"""What the tests read off a figure's image."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot
import numpy as np

PADDING_ROWS = 2 * 11 + 4
"""The blank rows a figure saved tight keeps above and below its drawing: 0.1 in at 110 dpi
each side, and a few rows of antialiasing."""


def blank_rows(png: Path) -> int:
    """How many of the image's rows are blank (white) above and below what is drawn."""
    image = matplotlib.pyplot.imread(png)[..., :3]
    blank = np.all(image > 0.99, axis=(1, 2))
    drawn = np.flatnonzero(~blank)
    return int(len(blank) - (drawn[-1] - drawn[0] + 1))
