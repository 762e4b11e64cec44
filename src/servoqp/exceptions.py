"""Exceptions and warnings raised by servoqp.

Every error a user can cause derives from :class:`ServoqpError`. Messages say what was wrong,
where (file, key, joint or frame), what is allowed and, where it helps, how to fix it.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class ServoqpError(Exception):
    """Base class of every servoqp error."""


class RobotDescriptionError(ServoqpError):
    """A URDF or robot-description file is missing, malformed or lacks a required element."""


class PlanarConfigError(ServoqpError):
    """The locked "planar configuration" of the arm is invalid (docs/conventions.md)."""


class StateError(ServoqpError, ValueError):
    """A state or input vector has the wrong size, or holds NaN or infinite values."""


class SensorConfigError(ServoqpError, ValueError):
    """A sensor, target or obstacle parameter is out of its allowed range."""


class ConfigError(ServoqpError, ValueError):
    """A scenario, controller or simulation parameter is invalid."""

    def __init__(self, message: str, *, errors: list[str] | None = None) -> None:
        super().__init__(message)
        self.errors = errors if errors is not None else [message]


class ControlError(ServoqpError):
    """A controller could not compute a finite command (a singular task Jacobian, ...)."""


class ServoqpWarning(UserWarning):
    """Base class of the warnings servoqp gives its users."""


def did_you_mean(name: str, candidates: Iterable[str]) -> str:
    """Return a " Did you mean 'x'?" hint for ``name`` among ``candidates``, or ``""``."""
    close = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return f" Did you mean '{close[0]}'?" if close else ""
