"""A progress display that suits where it writes.

On a terminal, a tqdm bar (from one second on). Under a pipe, in a log file or in CI
(``CI`` set, or stderr not a terminal): one plain line each time another :data:`STEP_PERCENT`
of the work is done, and none of the carriage returns a bar redraws with.
"""

from __future__ import annotations

import os
import sys
import time
from typing import Any, TextIO

STEP_PERCENT = 25
"""Under a pipe, a line each time this much more of the work is done, %."""


def on_terminal(stream: TextIO | None = None) -> bool:
    """Whether ``stream`` (default stderr) is a terminal and not a CI log."""
    stream = sys.stderr if stream is None else stream
    isatty = getattr(stream, "isatty", None)
    return bool(isatty and isatty()) and not os.environ.get("CI")


class LineProgress:
    """The progress as plain lines: ``name: 50 % (6000/12000 steps, 2.1 s) ...``.

    Args:
        total: The work's size.
        desc: What is done (its name starts each line).
        unit: The work's unit (``step``, ``run``).
        stream: Where the lines go (default: stderr).
        step_percent: A line each time this much more is done, %.
    """

    def __init__(
        self,
        total: int,
        desc: str,
        unit: str,
        stream: TextIO | None = None,
        step_percent: int = STEP_PERCENT,
    ) -> None:
        self.total = max(int(total), 0)
        self.desc = desc
        self.unit = unit
        self.n = 0
        self._stream = stream
        self._step = step_percent
        self._next = step_percent
        self._postfix = ""
        self._start = time.perf_counter()

    def update(self, n: int = 1) -> None:
        """``n`` more done; a line when another step of the work is."""
        self.n += n
        if not self.total:
            return
        percent = 100 * self.n // self.total
        if percent >= self._next:
            self._next = (percent // self._step + 1) * self._step
            elapsed = time.perf_counter() - self._start
            postfix = f" {self._postfix}" if self._postfix else ""
            stream = sys.stderr if self._stream is None else self._stream
            stream.write(
                f"{self.desc}: {percent} % ({self.n}/{self.total} {self.unit}s, "
                f"{elapsed:.1f} s){postfix}\n"
            )
            stream.flush()

    def set_postfix_str(self, text: str, refresh: bool = True) -> None:
        """What the next line ends with (the success rates of a campaign)."""
        del refresh
        self._postfix = text

    def close(self) -> None:
        """Nothing to clear: lines stay."""

    def __enter__(self) -> LineProgress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def progress_bar(total: int, desc: str, unit: str, *, enabled: bool = True) -> Any:
    """A tqdm bar on a terminal, :class:`LineProgress` elsewhere, or one that shows nothing.

    Either has ``update``, ``set_postfix_str``, ``close`` and ``n``, and is a context manager.
    """
    if not enabled or not total:
        return LineProgress(0, desc, unit)
    if on_terminal():
        from tqdm import tqdm

        return tqdm(
            total=total, desc=desc, unit=unit, delay=1.0, dynamic_ncols=True, mininterval=0.5
        )
    return LineProgress(total, desc, unit)
