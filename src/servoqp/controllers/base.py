"""The one controller interface: ``command = controller.step(measurements)``.

Every law, the paper's and the QP modes, reads the same :class:`Measurements` (the robot's joint
angles, the image features, the closest obstacle from the laser) and returns a :class:`Command`,
so they all run in the same simulator and the same plots.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, Literal, NamedTuple, Protocol

import numpy as np

from servoqp._validation import FloatArray
from servoqp.sensors.laser import ObstacleMeasurement, ObstacleReading

_FLOAT64 = np.dtype(np.float64)
_NO_DIAGNOSTICS: Mapping[str, float] = MappingProxyType({})

DistanceReference = Literal["M", "O0"]
"""The base point ``d`` is measured from: ``M`` (sec. 4) or ``O0`` (sec. 5)."""


@dataclass(frozen=True)
class Measurements:
    """What a controller knows at one control step.

    Attributes:
        t: Time since the start, s.
        q: State ``[x, y, theta, q1, q5]``. The paper's laws read only ``q1`` and ``q5`` (joint
            encoders); the base pose is there for the QP modes and for logging.
        s: Image features ``(X1, Y1, ..., X4, Y4)``.
        depths: Depths of the target points, m (true depths, for the CURRENT interaction matrix).
        visible: Whether all target points are in the image.
        obstacle: The closest obstacle from the laser, measured from the controller's
            :attr:`Controller.distance_reference`.
        obstacles: Every obstacle the laser sees, closest first, for controllers that set
            ``uses_all_obstacles``; empty otherwise.
    """

    t: float
    q: FloatArray
    s: FloatArray
    depths: FloatArray
    visible: bool
    obstacle: ObstacleReading
    obstacles: tuple[ObstacleMeasurement, ...] = ()


class _CommandFields(NamedTuple):
    qdot: FloatArray
    mu: float = math.nan
    det_JT: float = math.nan
    phase: str = ""
    diagnostics: Mapping[str, float] = MappingProxyType({})


class Command(_CommandFields):
    """A controller's output for one step (an immutable record).

    Attributes:
        qdot: Requested input ``[v, omega, q1dot, q5dot]`` (m/s, rad/s, rad/s, rad/s), finite.
        mu: The blending value used, or NaN where the law has none.
        det_JT: ``det(J_T)`` for law (15), or NaN.
        phase: A short label of the law's phase (``"visual"``, ``"avoidance"``, ...).
        diagnostics: Further named scalars to log.
    """

    __slots__ = ()

    def __new__(
        cls,
        qdot: Any,
        mu: float = math.nan,
        det_JT: float = math.nan,
        phase: str = "",
        diagnostics: Mapping[str, float] | None = None,
    ) -> Command:
        """Normalise ``qdot`` to a float vector of 4."""
        if not (type(qdot) is np.ndarray and qdot.dtype is _FLOAT64 and qdot.shape == (4,)):
            qdot = np.asarray(qdot, dtype=np.float64).reshape(4)
        return super().__new__(
            cls, qdot, mu, det_JT, phase, _NO_DIAGNOSTICS if diagnostics is None else diagnostics
        )


def blend_phase(mu: float) -> str:
    """The phase label of a blended law: ``visual`` (mu = 0), ``blend``, ``avoidance`` (mu = 1)."""
    if mu == 0.0:
        return "visual"
    return "avoidance" if mu == 1.0 else "blend"


class Controller(Protocol):
    """What the simulator needs of a controller."""

    name: str
    """Law name, as in the scenario YAML (``method1``, ``law15``, ...)."""

    distance_reference: DistanceReference
    """The base point the laser distance ``d`` is measured from."""

    def reset(self) -> None:
        """Forget the state of a previous run (phase, avoidance start, passing side)."""

    def step(self, measurements: Measurements) -> Command:
        """The command for this step."""
        ...
