"""The collision geometry's broad phase, compiled (numba).

:meth:`servoqp.robot.collision.CollisionGeometry.proximities` states what it computes and calls
it; this is its loop on plain floats, in the order of operations of the numpy statements it
replaced (the same pairs kept, to the bit). It takes arrays and scalars only and checks
nothing. It is compiled for its one signature when this module is first imported, and cached
beside this file (``cache=True``): an installation compiles it once.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(
    "i8(f8[:, :, ::1], f8[:, ::1], f8[:, ::1], f8[:, ::1], f8[::1], i8[::1], i8[::1], f8, "
    "f8[:, ::1], f8[:, ::1], i8[::1])",
    cache=True,
)
def near_pairs(
    rotations: np.ndarray,
    origins: np.ndarray,
    centres: np.ndarray,
    halves: np.ndarray,
    radii: np.ndarray,
    first: np.ndarray,
    second: np.ndarray,
    reach: float,
    world_centres: np.ndarray,
    world_halves: np.ndarray,
    out: np.ndarray,
) -> int:  # pragma: no cover - compiled
    """Write into ``out`` the pairs whose boxes and spheres both come within ``reach``.

    Each object's bounding box (``centres``, ``halves`` in its frame) is carried to the world's
    axes (``rotations``, ``origins``; into ``world_centres``, ``world_halves``); a pair
    ``(first[k], second[k])`` is kept where the gap between its two world boxes and the gap
    between its two spheres (``radii``) are both below ``reach``. Returns how many were kept,
    in index order.
    """
    for k in range(rotations.shape[0]):
        for i in range(3):
            c = rotations[k, i, 0] * centres[k, 0]
            c += rotations[k, i, 1] * centres[k, 1]
            c += rotations[k, i, 2] * centres[k, 2]
            h = abs(rotations[k, i, 0]) * halves[k, 0]
            h += abs(rotations[k, i, 1]) * halves[k, 1]
            h += abs(rotations[k, i, 2]) * halves[k, 2]
            world_centres[k, i] = c + origins[k, i]
            world_halves[k, i] = h
    kept = 0
    for k in range(first.shape[0]):
        a, b = first[k], second[k]
        boxes = 0.0
        spheres = 0.0
        for i in range(3):
            offset = world_centres[a, i] - world_centres[b, i]
            apart = abs(offset) - world_halves[a, i] - world_halves[b, i]
            apart = max(apart, 0.0)
            boxes += apart * apart
            spheres += offset * offset
        gap = max(math.sqrt(boxes), math.sqrt(spheres) - radii[a] - radii[b])
        if gap < reach:
            out[kept] = k
            kept += 1
    return kept
