"""``hqp``: the paper's robot under a strict hierarchy with hard constraints, as a task stack.

Hard: the actuator velocity bounds, the URDF joint limits (velocity level), the obstacle
velocity damper on the laser distance from ``O0`` (a row per obstacle within ``d_influence``),
if asked the camera's field of view and, with ``collision``, every link kept from the obstacles
and from the others (:class:`~servoqp.constraints.CollisionDamper`). Level 1: the visual task
(2). Level 2: the joint-5 regularisation ``q5 -> q5*``. With ``detour``, two levels above them:
the detour's path, and the target's centring in the image by the arm (``e1`` of (3)), live only
while the detour goes round. Unlike law (15), nothing here is inverted: where the visual task
and the avoidance conflict (the singularity of ``J_T``), the damper wins and the visual task is
met as well as it can be, with bounded velocities. ``hqp`` is this task stack (:func:`hqp`),
solved by the generic :class:`~servoqp.qp.hierarchy.HierarchicalQP` (exact: no damping).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from servoqp._validation import FloatArray
from servoqp.config.schema import HQPConfig
from servoqp.constraints import (
    CollisionDamper,
    FieldOfView,
    JointPositionLimits,
    ObstacleDamper,
    VelocityBounds,
)
from servoqp.controllers.stack import TaskStackController
from servoqp.robot import PaperShape
from servoqp.sensors.visual import InteractionModel
from servoqp.tasks import DetourTask, JointTask, PanCentringTask, Task, VisualPointsTask


def hqp(
    shape: PaperShape,
    interaction: InteractionModel,
    params: HQPConfig | None = None,
    bounds: Sequence[float] | FloatArray = (math.inf, math.inf, math.inf, math.inf),
    field_of_view: FieldOfView | None = None,
    collision: CollisionDamper | None = None,
) -> TaskStackController:
    """The preset ``hqp`` (see the module docstring).

    Args:
        shape: The robot, of the paper's shape.
        interaction: ``s*``, the interaction-matrix choice and ``C``.
        params: Gains, damper, QP backend (the schema's, defined there with their defaults and
            units; default: those defaults).
        bounds: The inputs' velocity bounds ``|v|, |omega|, |q1dot|, |q5dot|`` (the scenario's
            ``bounds``; ``inf`` where none; default: none).
        field_of_view: Keep the target in the image, as hard rows (``None``: not constrained).
        collision: Keep the links from the obstacles and each other, as hard rows (``None``:
            the base only, by the laser's damper).

    The controller logs each task's ``||e||`` (``e_visual``, ``e_q5``) and reports the
    ``avoidance`` phase while an obstacle is within ``d_influence``.
    """
    p = params if params is not None else HQPConfig()
    shape.require_q5("hqp")
    damper = ObstacleDamper(p.d_influence, p.d_security, p.xi)
    hard = [damper.inequality] + ([field_of_view.inequality] if field_of_view else [])
    if collision is not None:
        hard.append(collision.inequality)
    tasks: list[Task] = []
    if p.detour is not None:
        detour = DetourTask(
            **p.detour.arguments(), name="detour",
            laser_frame=shape.frames.base, camera_frame=shape.frames.camera,
        )  # fmt: skip
        centring = PanCentringTask(
            interaction, frame=shape.frames.camera, gain=p.detour.centring_gain, priority=1,
            name="centring", during=detour,
        )  # fmt: skip
        tasks += [detour, centring]
    top = len(tasks)
    tasks += [
        VisualPointsTask(interaction, gain=p.lam, priority=top, name="visual"),
        JointTask("q5", math.radians(p.q5_star_deg), gain=p.q5_gain, priority=top + 1, name="q5"),
    ]
    robot = shape.robot
    return TaskStackController(
        robot,
        tasks,
        mode="hierarchy",
        solver=p.solver,
        damping=0.0,
        bounds=[
            VelocityBounds(bounds).bounds,
            JointPositionLimits.from_robot(robot, p.joint_limit_gain).bounds,
        ],
        inequalities=hard,
        uses_all_obstacles=True,
        obstacle_reach=p.d_influence,
        envelopes={"d_influence": p.d_influence, "d_security": p.d_security},
        name="hqp",
    )
