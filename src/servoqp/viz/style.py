"""One look for every figure and the 3-D viewer: the same colour for the same thing everywhere.

The envelopes by role (:data:`servoqp.tasks.base.ENVELOPE_ROLES`: a damper's ``d_influence`` is
a ``d+``, its ``d_security`` a ``d0``): ``d+`` (where an avoidance starts acting) green, ``d0``
(the distance kept, the security distance) red, ``d-`` (where the avoidance law is fully on)
purple, ``d_follow`` (the detour's) brown; each with its own line style in the plots, so that
they read apart in grey too.
"""

from __future__ import annotations

from servoqp.tasks.base import envelope_role

ENVELOPE_COLOURS: dict[str, int] = {
    "d+": 0x55A868,
    "d0": 0xC44E52,
    "d-": 0x8172B3,
    "d_follow": 0x937860,
}
"""Each envelope's colour, as 0xRRGGBB (meshcat takes it so; :func:`hex_colour` for plots)."""

ENVELOPE_STYLES: dict[str, str] = {"d+": "--", "d0": "-", "d-": ":", "d_follow": "-."}
"""Each envelope's line style in the plots."""

OTHER = 0x555555
"""An envelope of another name."""

BASE = 0x4C72B0
"""The base and its path (figures)."""

BASE_TRAIL = 0x1B1B1B
"""The base's path in the 3-D viewer: dark, to read on meshcat's light-blue background."""

CAMERA = 0xDD8452
"""The camera and its path."""

OBSTACLE = 0x55555F
"""Obstacles in the plots."""

TARGET = 0x2CA02C
"""The target and the desired camera pose in the plots."""


DASHES: tuple[str | tuple[int, tuple[int, ...]], ...] = (
    "-", (0, (5, 3)), (0, (1, 2)), (0, (6, 2, 1, 2)),
)  # fmt: skip
"""Line styles taken in turn where curves may coincide (solid, dashed, dotted, dash-dotted): the
image points over time, the runs of a comparison."""


def hex_colour(colour: int) -> str:
    """``0xC44E52`` -> ``"#C44E52"`` (matplotlib's form)."""
    return f"#{colour:06X}"


def envelope_colour(name: str) -> str:
    """The colour of the envelope ``name`` (by its role) for matplotlib."""
    return hex_colour(ENVELOPE_COLOURS.get(envelope_role(name), OTHER))


def envelope_style(name: str) -> str:
    """The line style of the envelope ``name`` (by its role) for matplotlib."""
    return ENVELOPE_STYLES.get(envelope_role(name), "--")
