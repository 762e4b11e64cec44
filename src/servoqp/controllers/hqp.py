"""``hqp``: the paper's robot under a strict hierarchy with hard constraints.

Hard: the actuator velocity bounds, the URDF joint limits (velocity level), the obstacle
velocity damper on the laser distance from ``O0`` and, if asked, the camera's field of view.
Level 1: the visual task (2). Level 2: the joint-5 regularisation ``q5 -> q5*``. Unlike law
(15), nothing here is inverted: where the visual task and the avoidance conflict (the
singularity of ``J_T``), the damper wins and the visual task is met as well as it can be, with
bounded velocities.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from servoqp.constraints import FieldOfView, JointPositionLimits, ObstacleDamper, VelocityBounds
from servoqp.controllers.base import Command
from servoqp.controllers.hqp_kernel import PaperHQPKernel
from servoqp.exceptions import ConfigError
from servoqp.qp.hierarchy import HierarchicalQP, Level
from servoqp.robot import MobileManipulator
from servoqp.sensors.laser import ObstacleMeasurement
from servoqp.sensors.measurements import DistanceReference, Measurements
from servoqp.sensors.visual import InteractionModel
from servoqp.tasks import ControlContext, JointTask, VisualPointsTask


@dataclass(frozen=True)
class HQPParameters:
    """Parameters of the ``hqp`` mode.

    Attributes:
        lam: Gain of the visual task, 1/s.
        q5_star: Target of the joint-5 regularisation, rad.
        q5_gain: Its gain, 1/s.
        d_influence: Distance below which the damper acts, m.
        d_security: Distance never crossed, m.
        xi: Damper speed, m/s.
        joint_limit_gain: Gain of the velocity-level joint limits, 1/s.
        bounds: ``|v|, |omega|, |q1dot|, |q5dot|`` bounds.
    """

    lam: float = 0.1
    q5_star: float = 0.0
    q5_gain: float = 0.5
    d_influence: float = 0.7
    d_security: float = 0.6
    xi: float = 0.05
    joint_limit_gain: float = 1.0
    bounds: tuple[float, float, float, float] = (0.9, 1.0, 1.4, 2.0)

    def __post_init__(self) -> None:
        if not self.lam > 0.0:
            raise ConfigError(f"hqp: lambda must be > 0 (1/s), got {self.lam}.")


class HQPController:
    """The paper's task under a strict hierarchy (see the module docstring).

    Args:
        robot: The robot.
        interaction: ``s*``, the interaction-matrix choice and ``C``.
        params: Gains, damper, bounds.
        solver: A qpsolvers backend.
        field_of_view: Keep the target in the image, as hard rows (``None``: not constrained).

    With daqp and no field of view, each step runs :class:`PaperHQPKernel`, the same cascade
    with its structure built in; otherwise (and where the kernel does not apply) the generic
    :class:`HierarchicalQP` in :attr:`qp`.
    """

    name = "hqp"
    distance_reference: DistanceReference = "O0"
    logged: tuple[str, ...] = ()
    uses_all_obstacles = True
    """The damper needs a row for every obstacle in view."""

    def __init__(
        self,
        robot: MobileManipulator,
        interaction: InteractionModel,
        params: HQPParameters,
        solver: str = "daqp",
        field_of_view: FieldOfView | None = None,
    ) -> None:
        self.robot = robot
        self.interaction = interaction
        self.params = params
        self.damper = ObstacleDamper(params.d_influence, params.d_security, params.xi)
        self.visual = VisualPointsTask(interaction, gain=params.lam, name="visual")
        self.posture = JointTask("q5", params.q5_star, gain=params.q5_gain, name="q5")
        self.qp = HierarchicalQP(
            [Level([self.visual], name="visual"), Level([self.posture], name="q5")],
            bounds=[
                VelocityBounds(np.array(params.bounds)).bounds,
                JointPositionLimits.from_robot(robot, params.joint_limit_gain).bounds,
            ],
            inequalities=[self.damper.inequality]
            + ([field_of_view.inequality] if field_of_view is not None else []),
            solver=solver,
        )
        self._d_influence = params.d_influence
        self.kernel: PaperHQPKernel | None = None
        if solver == "daqp" and field_of_view is None:
            self.kernel = PaperHQPKernel(robot, interaction, params)

    def reset(self) -> None:
        """No state between steps."""

    def step(self, measurements: Measurements) -> Command:
        """Solve the cascade of this step (with the kernel where it applies)."""
        fast = self.kernel.solve(measurements) if self.kernel is not None else None
        if fast is not None:
            qdot, solved, residual = fast.qdot, fast.ok, fast.visual_residual
        else:
            result = self.qp.solve(ControlContext(self.robot, measurements))
            qdot = result.qdot
            solved = bool(result.levels) and result.levels[0].status == "optimal"
            residual = result.levels[0].task_residual if result.levels else math.nan
        obstacle = measurements.obstacle
        near = isinstance(obstacle, ObstacleMeasurement) and obstacle.d < self._d_influence
        phase = "stopped" if not solved else ("avoidance" if near else "visual")
        return Command(qdot, math.nan, math.nan, phase, {"visual_residual": residual})
