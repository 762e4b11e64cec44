"""The one controller interface: ``command = controller.step(measurements)``.

Every law, the paper's and the QP modes, reads the same :class:`Measurements` (the robot's joint
angles, the image features, the closest obstacle from the laser) and returns a :class:`Command`,
so they all run in the same simulator and the same plots.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from types import MappingProxyType
from typing import Any, NamedTuple, Protocol

import numpy as np

from servoqp._validation import FloatArray
from servoqp.sensors.measurements import DistanceReference, Measurements

_FLOAT64 = np.dtype(np.float64)
_NO_DIAGNOSTICS: Mapping[str, float] = MappingProxyType({})


class Diagnostics(Mapping[str, float]):
    """A controller's logged scalars as one list, in the order of its :attr:`Controller.logged`.

    The simulator copies :attr:`row` into the log's row in one go where :attr:`names` are the
    columns it logs; read by name, it is any mapping.

    Args:
        names: The names, in order (the controller's ``logged``).
        row: One value per name.
        index: Each name's place (built once by the controller: :meth:`index_of`).
    """

    __slots__ = ("_index", "names", "row")

    def __init__(self, names: tuple[str, ...], row: list[float], index: dict[str, int]) -> None:
        self.names = names
        self.row = row
        self._index = index

    @staticmethod
    def index_of(names: tuple[str, ...]) -> dict[str, int]:
        """Each name's place in ``names``."""
        return {name: i for i, name in enumerate(names)}

    def __getitem__(self, name: str) -> float:
        return self.row[self._index[name]]

    def __iter__(self) -> Iterator[str]:
        return iter(self.names)

    def __len__(self) -> int:
        return len(self.names)


class _CommandFields(NamedTuple):
    qdot: FloatArray
    phase: str = ""
    diagnostics: Mapping[str, float] = MappingProxyType({})
    failure: str = ""
    unevaluable: str = ""


class Command(_CommandFields):
    """A controller's output for one step (an immutable record).

    Attributes:
        qdot: Requested input, one value per input of the robot (the paper's robot: ``[v,
            omega, q1dot, q5dot]``, m/s and rad/s), finite.
        phase: A short label of the law's phase (``"visual"``, ``"avoidance"``, ...).
        diagnostics: Further named scalars; those of :attr:`Controller.logged` are logged.
        failure: Why the controller could not compute this command (a failed solve; ``qdot``
            is then zero), empty when it could.
        unevaluable: Which task could not be evaluated at this step, and why (a camera point
            behind the camera): the run ends with status ``task_unevaluable``; empty when
            every task could.
    """

    __slots__ = ()

    def __new__(
        cls,
        qdot: Any,
        phase: str = "",
        diagnostics: Mapping[str, float] | None = None,
        failure: str = "",
        unevaluable: str = "",
    ) -> Command:
        """Normalise ``qdot`` to a float vector."""
        if not (type(qdot) is np.ndarray and qdot.dtype is _FLOAT64 and qdot.ndim == 1):
            qdot = np.asarray(qdot, dtype=np.float64).reshape(-1)
        return super().__new__(
            cls, qdot, phase,
            _NO_DIAGNOSTICS if diagnostics is None else diagnostics, failure, unevaluable,
        )  # fmt: skip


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
    """The reference point of the laser the distance ``d`` is measured from, by name."""

    logged: tuple[str, ...]
    """The names of :attr:`Command.diagnostics` the simulator logs, a column each."""

    envelopes: dict[str, float]
    """The distances to the obstacles the law acts at, by name (``d+``, ``d0``, ``d-``), m:
    what the figures and the viewer draw round each obstacle."""

    def reset(self) -> None:
        """Forget the state of a previous run (phase, avoidance start, passing side)."""

    def step(self, measurements: Measurements) -> Command:
        """The command for this step."""
        ...
