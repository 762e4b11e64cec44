"""The paper's equations written out independently of servoqp, for the tests to check against."""

from __future__ import annotations

import numpy as np


def interaction_rows(s, Z):
    """L_red from the optic-flow equations, columns (vx, vz, wy), two rows per point."""
    rows = []
    for X, Y, z in zip(s[0::2], s[1::2], Z, strict=True):
        rows.append([-1 / z, X / z, -(1 + X * X)])
        rows.append([0.0, Y / z, -X * Y])
    return np.array(rows)


def smoothstep(d, d_start, d_end):
    """mu and dmu/dd: 0 beyond d_start, 1 below d_end, 3u^2 - 2u^3 between."""
    u = min(max((d_start - d) / (d_start - d_end), 0.0), 1.0)
    return 3 * u**2 - 2 * u**3, -6 * u * (1 - u) / (d_start - d_end)
