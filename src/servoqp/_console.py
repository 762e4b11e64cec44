"""What foreign libraries print to the process's console, caught where servoqp calls them.

Some libraries print where servoqp's user would read it: urdfdom (under Pinocchio) its errors,
on standard error from C++, instead of raising them; OSQP a "Polishing not needed" line on
standard output (through Python's ``sys.stdout``) after a solve, even with ``verbose`` off.
Neither is a servoqp user's to read: servoqp says what failed in its own words, and a run's
output is servoqp's.
"""

from __future__ import annotations

import contextlib
import ctypes
import io
import os
import sys
import tempfile
from collections.abc import Iterator
from typing import IO

_LIBC = ctypes.CDLL(None)

CAPTURED_BYTES = 65536
"""At most this much of what compiled code printed is read back (the rest is dropped)."""

_SINKS: dict[int, IO[bytes]] = {}
"""One file per descriptor that receives what compiled code prints while it is caught."""


@contextlib.contextmanager
def captured(fd: int) -> Iterator[list[str]]:
    """What is printed to standard output (``fd`` 1) or error (2) meanwhile, kept off the console.

    Both what goes through Python's stream (``sys.stdout``, ``sys.stderr``) and what compiled
    code writes to the file descriptor are caught; the lines are gathered into the list once
    the block ends. Python's buffered output is flushed first, so that none of it is caught, and
    the C library's buffers before the console is given back (a ``printf`` to a pipe or a file
    stays in its buffer until then, and would reach the console later).
    """
    name = "stdout" if fd == 1 else "stderr"
    lines: list[str] = []
    stream = getattr(sys, name)
    stream.flush()
    _LIBC.fflush(None)
    sink = _SINKS.pop(fd, None) or tempfile.TemporaryFile(mode="w+b")  # noqa: SIM115 (kept for the next call)
    text = io.StringIO()
    saved = os.dup(fd)
    try:
        os.dup2(sink.fileno(), fd)
        setattr(sys, name, text)
        yield lines
    finally:
        setattr(sys, name, stream)
        _LIBC.fflush(None)
        os.dup2(saved, fd)
        os.close(saved)
        sink.seek(0)
        printed = sink.read(CAPTURED_BYTES).decode("utf-8", "replace")
        sink.seek(0)
        sink.truncate()
        _SINKS[fd] = sink
        lines += (text.getvalue() + printed).splitlines()
