"""Bounds on the inputs: actuator velocity bounds, and joint position limits at velocity level."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from servoqp._validation import FloatArray, contiguous
from servoqp.constraints import _kernels
from servoqp.exceptions import ConfigError
from servoqp.robot.kinematics import Kinematics, PositionLimits
from servoqp.tasks.base import ControlContext
from servoqp.tasks.registry import CONSTRAINTS
from servoqp.terms import Bounds, Inequality


def combine_bounds(parts: Sequence[Bounds | None]) -> Bounds | None:
    """The intersection of several bounds (``None`` parts ignored; ``None`` if none)."""
    combined: Bounds | None = None
    for b in parts:
        if b is None:
            continue
        if combined is None:
            combined = b
        else:
            combined = Bounds(np.maximum(combined.lb, b.lb), np.minimum(combined.ub, b.ub))
    return combined


@CONSTRAINTS.register("velocity_bounds")
class VelocityBounds:
    """``|u_i| <= limit_i`` on every input, m/s or rad/s (``v, omega, q1dot, q5dot`` here).

    Args:
        limits: One bound per input; ``inf`` where an actuator has none.
    """

    def __init__(self, limits: Sequence[float] | FloatArray) -> None:
        values = np.asarray(limits, dtype=np.float64).ravel()
        if values.size == 0 or np.any(np.isnan(values)) or np.any(values <= 0.0):
            raise ConfigError(f"velocity bounds must be > 0 (or inf), got {values.tolist()}.")
        self.limits = values
        self._bounds = Bounds(-values, values.copy())

    @classmethod
    def from_robot(cls, robot: Kinematics, scale: float = 1.0) -> VelocityBounds:
        """The URDF's velocity limits, times ``scale`` (``0 < scale``)."""
        if not scale > 0.0:
            raise ConfigError(f"velocity bounds: scale must be > 0, got {scale}.")
        return cls(scale * robot.velocity_limits())

    def bounds(self, context: ControlContext) -> Bounds:
        """``-limits <= u <= limits`` (the same object at every step: never write to it).

        Raises:
            ConfigError: if the robot has another number of inputs.
        """
        if len(self.limits) != context.nu:
            raise ConfigError(
                f"velocity bounds: {len(self.limits)} limits for a robot with {context.nu} inputs."
            )
        return self._bounds


@CONSTRAINTS.register("joint_limits")
class JointPositionLimits:
    """``gain (q_min - q) <= qdot_j <= gain (q_max - q)`` for every joint with limits.

    At velocity level: with the gain in 1/s, a joint slows down exponentially as it nears a
    limit and never crosses it (for ``gain dt <= 1``).

    Args:
        limits: The joints, their indices and their limits (``robot.position_limits()``).
        gain: 1/s, > 0.
    """

    def __init__(self, limits: PositionLimits, gain: float = 1.0) -> None:
        if not gain > 0.0:
            raise ConfigError(f"joint limits: gain must be > 0 (1/s), got {gain}.")
        below = np.flatnonzero(limits.lower >= limits.upper)
        if below.size:
            names = [limits.names[i] if i < len(limits.names) else str(i) for i in below]
            raise ConfigError(
                f"joint limits: the lower limit must be below the upper one (rad or m), not so "
                f"for {', '.join(names)}."
            )
        self.limits = limits
        self.gain = float(gain)
        self._gain_lower = self.gain * limits.lower
        self._gain_upper = self.gain * limits.upper
        self._inputs = np.ascontiguousarray(limits.input_indices, dtype=np.int64)
        self._coordinates = np.ascontiguousarray(limits.configuration_indices, dtype=np.int64)
        """Each limited joint's input and configuration index."""
        self._sizes = (-1, -1)
        """The ``(nu, nq)`` its indices were last checked against."""

    @classmethod
    def from_robot(cls, robot: Kinematics, gain: float = 1.0) -> JointPositionLimits:
        """The URDF's position limits of ``robot``."""
        return cls(robot.position_limits(), gain)

    def bounds(self, context: ControlContext) -> Bounds:
        """Bounds on the limited joints' velocities; every other input is free.

        ``gain q_min - gain q`` and ``gain q_max - gain q``, joint by joint in one compiled loop
        (:func:`servoqp.constraints._kernels.joint_bounds`).
        """
        # lb < ub always (q_min < q_max); outside a limit both point back inside.
        nu, q = context.nu, contiguous(context.q)
        if (nu, len(q)) != self._sizes:  # the compiled loop reads these indices unchecked
            self._check_sizes(nu, len(q))
        lb, ub = np.empty(nu), np.empty(nu)
        _kernels.joint_bounds(
            q, self._inputs, self._coordinates, self.gain, self._gain_lower, self._gain_upper, lb,
            ub,
        )  # fmt: skip
        return Bounds(lb, ub)

    def _check_sizes(self, nu: int, nq: int) -> None:
        """Refuse a robot whose inputs or configuration the limits' joints do not index.

        Raises:
            ConfigError: naming the first joint out of range and the robot's sizes.
        """
        for i, (u, j) in enumerate(zip(self._inputs.tolist(), self._coordinates.tolist(),
                                       strict=True)):  # fmt: skip
            if not (0 <= u < nu and 0 <= j < nq):
                names = self.limits.names
                name = names[i] if i < len(names) else f"joint {i}"
                raise ConfigError(
                    f"joint limits: {name} is input {u}, coordinate {j}; this robot has {nu} "
                    f"inputs and {nq} coordinates (limits read from another robot?)."
                )
        self._sizes = (nu, nq)


@CONSTRAINTS.register("acceleration_bounds")
class AccelerationBounds:
    """``|u_i - u_i^prev| <= a_i dt``: each input changes by at most ``a_i dt`` per period.

    The constraint keeps the last command it was told of (:meth:`record`); before the first, it
    bounds nothing. As simple bounds it intersects the others, and a hard intersection can be
    empty (a joint limit closing faster than the deceleration allows): put it in a level of a
    hierarchy as rows (:meth:`inequality`) to have it met as well as possible instead.

    Args:
        limits: One acceleration bound per input (m/s^2, rad/s^2; ``inf`` where none), > 0.
        dt: The control period, s (> 0).
    """

    def __init__(self, limits: Sequence[float] | FloatArray, dt: float) -> None:
        values = np.asarray(limits, dtype=np.float64).ravel()
        if values.size == 0 or np.any(np.isnan(values)) or np.any(values <= 0.0):
            raise ConfigError(
                "acceleration bounds must be > 0 (or inf), m/s^2 or rad/s^2, got "
                f"{values.tolist()}."
            )
        if not dt > 0.0:
            raise ConfigError(f"acceleration bounds: dt must be > 0 (s), got {dt}.")
        self.step = values * float(dt)
        self.previous: FloatArray | None = None

    def record(self, command: FloatArray) -> None:
        """The command just sent: the next bounds are centred on it."""
        self.previous = np.array(command, dtype=np.float64)

    def reset(self) -> None:
        """Forget the last command (no bound until the next :meth:`record`)."""
        self.previous = None

    def bounds(self, context: ControlContext) -> Bounds | None:
        """``previous - a dt <= u <= previous + a dt``, or ``None`` before the first command.

        Raises:
            ConfigError: if the robot has another number of inputs.
        """
        if self.previous is None:
            return None
        if len(self.step) != context.nu:
            raise ConfigError(
                f"acceleration bounds: {len(self.step)} limits for a robot with {context.nu} "
                "inputs."
            )
        return Bounds(self.previous - self.step, self.previous + self.step)

    def inequality(self, context: ControlContext) -> Inequality | None:
        """The same bounds as rows ``[I; -I] u <= [previous + a dt; a dt - previous]``.

        For a soft level of a hierarchy, where they are met as well as possible.
        """
        band = self.bounds(context)
        if band is None:
            return None
        finite = np.isfinite(self.step)
        eye = np.eye(context.nu)[finite]
        return Inequality(
            np.concatenate((eye, -eye)), np.concatenate((band.ub[finite], -band.lb[finite]))
        )
