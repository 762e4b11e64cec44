"""Interaction matrices of image points, and the ``C`` matrix of task (2).

For a point of normalised coordinates ``(X, Y)`` and depth ``Z``, and a camera twist
``(v, w)`` expressed in the camera frame (linear first), ``(Xdot, Ydot) = L (v, w)`` with

    L_X = [-1/Z,    0, X/Z,   X Y, -(1 + X^2),  Y]
    L_Y = [   0, -1/Z, Y/Z, 1 + Y^2,     -X Y, -X].

The camera of the paper moves in the horizontal plane, so only ``V_xc, V_zc, Omega_yc``
(columns 0, 2, 4) are kept: ``L_red`` is ``2n x 3`` and ``sdot = L_red T_red`` (sec. 3).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from servoqp._validation import FloatArray
from servoqp.exceptions import SensorConfigError

REDUCED_COLUMNS = (0, 2, 4)
"""Columns ``vx, vz, wy`` of the 6-column interaction matrix kept in ``L_red``."""


def _points(s: FloatArray, depths: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``X``, ``Y`` and ``1 / Z`` of ``n`` points, checked."""
    xy = np.asarray(s, dtype=np.float64).reshape(-1, 2)
    Z = np.asarray(depths, dtype=np.float64)
    if Z.shape != (xy.shape[0],):
        raise SensorConfigError(
            f"depths must hold one value per point ({xy.shape[0]}), got shape {Z.shape}."
        )
    return xy[:, 0], xy[:, 1], 1.0 / Z


def interaction_matrix(s: FloatArray, depths: FloatArray) -> FloatArray:
    """Interaction matrix ``L`` (2n x 6) of ``n`` image points.

    Args:
        s: Normalised coordinates ``(X1, Y1, ..., Xn, Yn)``.
        depths: Depths ``Z_i`` (n,), m.
    """
    X, Y, inv_z = _points(s, depths)
    L = np.zeros((2 * len(X), 6))
    L[0::2, 0] = -inv_z
    L[0::2, 2] = X * inv_z
    L[0::2, 3] = X * Y
    L[0::2, 4] = -(1.0 + X * X)
    L[0::2, 5] = Y
    L[1::2, 1] = -inv_z
    L[1::2, 2] = Y * inv_z
    L[1::2, 3] = 1.0 + Y * Y
    L[1::2, 4] = -X * Y
    L[1::2, 5] = -X
    return L


def reduced_interaction_matrix(s: FloatArray, depths: FloatArray) -> FloatArray:
    """``L_red`` (2n x 3): columns ``V_xc, V_zc, Omega_yc`` of :func:`interaction_matrix`.

    ``[-1/Z, X/Z, -(1 + X^2)]`` for ``X`` and ``[0, Y/Z, -X Y]`` for ``Y``, built directly.
    """
    X, Y, inv_z = _points(s, depths)
    L = np.empty((2 * len(X), 3))
    L[0::2, 0] = -inv_z
    L[0::2, 1] = X * inv_z
    L[0::2, 2] = -1.0 - X * X
    L[1::2, 0] = 0.0
    L[1::2, 1] = Y * inv_z
    L[1::2, 2] = -X * Y
    return L


class InteractionMode(str, Enum):
    """Which interaction matrix the control laws use.

    ``DESIRED``: constant ``L_red(s*, Z*)`` (the paper, sec. 3; the default).
    ``CURRENT``: ``L_red(s, Z)`` at the current features and depths (ViSP's
    ``vpServo::CURRENT``).
    ``MEAN``: ``(L_red(s, Z) + L_red(s*, Z*)) / 2``.

    The paper's task ``e = C (s - s*)`` keeps its own ``C = pinv(L_red(s*))`` in every mode, so
    its CURRENT law is ``-lambda (C L_red(s, Z) J)^-1 C (s - s*)``, not ViSP's ``pinv(L(s))``;
    ``camera_points`` regulates ``s - s*`` itself (docs/conventions.md).
    """

    DESIRED = "desired"
    CURRENT = "current"
    MEAN = "mean"


@dataclass(frozen=True)
class InteractionModel:
    """The desired features, the chosen interaction matrix and the ``C`` matrix of task (2).

    Attributes:
        s_star: Desired features ``s*`` (2n,).
        Z_star: Depths of the points at the desired pose (n,), m.
        mode: Which ``L_red`` :meth:`L_red` returns.
        L_star: ``L_red(s*, Z*)`` (2n x 3).
        C: ``pinv(L_red(s*, Z*))`` (3 x 2n), so that ``C L_star = I3``.
        CL_star: ``C L_star`` (3 x 3), the identity up to rounding.
    """

    s_star: FloatArray
    Z_star: FloatArray
    mode: InteractionMode = InteractionMode.DESIRED
    L_star: FloatArray = field(init=False, repr=False)
    C: FloatArray = field(init=False, repr=False)
    CL_star: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        s_star = np.asarray(self.s_star, dtype=np.float64).ravel()
        Z_star = np.asarray(self.Z_star, dtype=np.float64).ravel()
        if s_star.size != 2 * Z_star.size or Z_star.size < 2:
            raise SensorConfigError(
                f"s_star must hold 2 coordinates per point and Z_star one depth per point; got "
                f"{s_star.size} coordinates and {Z_star.size} depths."
            )
        if not (np.all(np.isfinite(s_star)) and np.all(Z_star > 0.0)):
            raise SensorConfigError("s_star must be finite and Z_star positive (m).")
        object.__setattr__(self, "s_star", s_star)
        object.__setattr__(self, "Z_star", Z_star)
        object.__setattr__(self, "mode", InteractionMode(self.mode))
        L_star = reduced_interaction_matrix(s_star, Z_star)
        if np.linalg.matrix_rank(L_star) < 3:
            raise SensorConfigError(
                "L_red(s*) has rank < 3: the desired features do not constrain the three planar "
                "degrees of freedom of the camera (use points at different image positions)."
            )
        object.__setattr__(self, "L_star", L_star)
        object.__setattr__(self, "C", np.linalg.pinv(L_star))
        object.__setattr__(self, "CL_star", self.C @ L_star)

    def L_red(self, s: FloatArray | None = None, depths: FloatArray | None = None) -> FloatArray:
        """The reduced interaction matrix of :attr:`mode` (2n x 3).

        Args:
            s: Current features; needed for ``CURRENT`` and ``MEAN``.
            depths: Current depths (m); needed for ``CURRENT`` and ``MEAN``.
        """
        if self.mode is InteractionMode.DESIRED:
            return self.L_star
        if s is None or depths is None:
            raise SensorConfigError(
                f"Interaction mode '{self.mode.value}' needs the current features and depths."
            )
        current = reduced_interaction_matrix(s, depths)
        if self.mode is InteractionMode.CURRENT:
            return current
        return 0.5 * (current + self.L_star)

    def CL(self, s: FloatArray | None = None, depths: FloatArray | None = None) -> FloatArray:
        """``C L_red`` (3x3) for :attr:`mode`; a constant for ``DESIRED``."""
        if self.mode is InteractionMode.DESIRED:
            return self.CL_star
        return self.C_times(self.L_red(s, depths))

    def C_times(self, L_red: FloatArray) -> FloatArray:
        """``C L_red`` of :meth:`L_red`'s matrix (``CL_star`` for ``DESIRED``)."""
        if self.mode is InteractionMode.DESIRED:
            return self.CL_star
        return np.asarray(self.C @ L_red)

    def task_error(self, s: FloatArray) -> FloatArray:
        """``e = C (s - s*)`` of eq. (2) (3,)."""
        return np.asarray(self.C @ (np.asarray(s, dtype=np.float64) - self.s_star))


def pan_selector(n_points: int) -> FloatArray:
    """``l`` of (3): the mean of the horizontal coordinates ``X_i`` of ``n_points`` points."""
    l_vec = np.zeros(2 * n_points)
    l_vec[0::2] = 1.0 / n_points
    return l_vec
