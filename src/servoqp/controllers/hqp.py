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
from collections.abc import Sequence

import numpy as np

from servoqp._validation import FloatArray
from servoqp.config.schema import HQPConfig
from servoqp.constraints import FieldOfView, JointPositionLimits, ObstacleDamper, VelocityBounds
from servoqp.controllers.base import Command
from servoqp.controllers.hqp_kernel import PaperHQPKernel
from servoqp.qp.hierarchy import HierarchicalQP, Level
from servoqp.robot import MobileManipulator
from servoqp.sensors.laser import ObstacleMeasurement
from servoqp.sensors.measurements import DistanceReference, Measurements
from servoqp.sensors.visual import InteractionModel
from servoqp.tasks import ControlContext, JointTask, VisualPointsTask


class HQPController:
    """The paper's task under a strict hierarchy (see the module docstring).

    Args:
        robot: The robot.
        interaction: ``s*``, the interaction-matrix choice and ``C``.
        params: Gains, damper, QP backend (the schema's, defined there with their defaults and
            units; default: those defaults).
        bounds: The inputs' velocity bounds ``|v|, |omega|, |q1dot|, |q5dot|`` (the scenario's
            ``bounds``; ``inf`` where none; default: none).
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
        params: HQPConfig | None = None,
        bounds: Sequence[float] | FloatArray = (math.inf, math.inf, math.inf, math.inf),
        field_of_view: FieldOfView | None = None,
    ) -> None:
        params = params if params is not None else HQPConfig()
        solver = params.solver
        self.robot = robot
        self.interaction = interaction
        self.params = params
        self.bounds = np.array(bounds, dtype=np.float64)
        self.envelopes = {"d+": params.d_influence, "d0": params.d_security}
        self.damper = ObstacleDamper(params.d_influence, params.d_security, params.xi)
        self.visual = VisualPointsTask(interaction, gain=params.lam, name="visual")
        q5_star = math.radians(params.q5_star_deg)
        self.posture = JointTask("q5", q5_star, gain=params.q5_gain, name="q5")
        self.qp = HierarchicalQP(
            [Level([self.visual], name="visual"), Level([self.posture], name="q5")],
            bounds=[
                VelocityBounds(self.bounds).bounds,
                JointPositionLimits.from_robot(robot, params.joint_limit_gain).bounds,
            ],
            inequalities=[self.damper.inequality]
            + ([field_of_view.inequality] if field_of_view is not None else []),
            solver=solver,
        )
        self._d_influence = params.d_influence
        self.kernel: PaperHQPKernel | None = None
        if solver == "daqp" and field_of_view is None:
            self.kernel = PaperHQPKernel(robot, interaction, params, self.bounds.tolist())

    def reset(self) -> None:
        """No state between steps."""

    def step(self, measurements: Measurements) -> Command:
        """Solve the cascade of this step (with the kernel where it applies)."""
        fast = self.kernel.solve(measurements) if self.kernel is not None else None
        if fast is not None:
            qdot, solved, residual, reason = fast.qdot, fast.ok, fast.visual_residual, fast.reason
        else:
            result = self.qp.solve(ControlContext(self.robot, measurements))
            qdot = result.qdot
            solved = bool(result.levels) and result.levels[0].status == "optimal"
            residual = result.levels[0].task_residual if result.levels else math.nan
            reason = result.status
        obstacle = measurements.obstacle
        near = isinstance(obstacle, ObstacleMeasurement) and obstacle.d < self._d_influence
        phase = "stopped" if not solved else ("avoidance" if near else "visual")
        failure = "" if solved else f"failed: {reason}"
        return Command(qdot, math.nan, math.nan, phase, {"visual_residual": residual}, failure)
