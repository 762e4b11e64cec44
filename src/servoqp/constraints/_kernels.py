"""The bounds' per-joint arithmetic, compiled (numba).

:mod:`servoqp.constraints.limits` states what each computes and calls it; these are its loops
on plain floats, in the same order of operations as the Python they replace (bitwise the same).
They take arrays and scalars only and check nothing. Each is compiled for its one signature
when this module is first imported, and cached beside this file (``cache=True``): an
installation compiles them once.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit("void(f8[::1], i8[::1], i8[::1], f8, f8[::1], f8[::1], f8[::1], f8[::1])", cache=True)
def joint_bounds(
    q: np.ndarray,
    inputs: np.ndarray,
    coordinates: np.ndarray,
    gain: float,
    gain_lower: np.ndarray,
    gain_upper: np.ndarray,
    lb: np.ndarray,
    ub: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Write the joint limits' bounds into ``lb`` and ``ub`` (one entry per input).

    ``gain q_min - gain q`` and ``gain q_max - gain q`` on each limited joint's input
    (``inputs[i]``, its coordinate ``coordinates[i]``), unbounded on the others.

    (The arrays are the caller's: a compiled function that returns a new array pays more for
    handing it to Python than this loop costs.)
    """
    for i in range(lb.shape[0]):
        lb[i] = -np.inf
        ub[i] = np.inf
    for i in range(inputs.shape[0]):
        gain_q = gain * q[coordinates[i]]
        lb[inputs[i]] = gain_lower[i] - gain_q
        ub[inputs[i]] = gain_upper[i] - gain_q
