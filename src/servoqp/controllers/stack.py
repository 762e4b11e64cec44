"""``qp``: a controller made of the registry's tasks and constraints, from YAML or from Python.

``mode: weighted`` puts every task in one cost (:class:`~servoqp.qp.WeightedQP`); ``mode:
hierarchy`` gives each distinct priority its own level, 0 the highest
(:class:`~servoqp.qp.HierarchicalQP`). Bounds are hard; inequality rows are hard, or rows of a
level when they have a priority, met there as well as possible.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from servoqp._validation import FloatArray, all_finite
from servoqp.blending import Smoothstep
from servoqp.config.stack import BuildEnvironment, LevelConstraintSpecBase, TaskStackConfig
from servoqp.constraints import AccelerationBounds
from servoqp.controllers.base import Command, Diagnostics, blend_phase
from servoqp.exceptions import ConfigError, ServoqpError
from servoqp.qp.hierarchy import HierarchicalQP, Level
from servoqp.qp.sources import MASK_INPUTS, BoundsSource, InequalitySource, unique_labels
from servoqp.qp.weighted import WeightedQP
from servoqp.sensors.laser import ObstacleMeasurement
from servoqp.sensors.measurements import DistanceReference, Measurements
from servoqp.tasks import BlendedTask, ControlContext, Task
from servoqp.tasks.base import envelope_role


def _length(e: FloatArray) -> float:
    """``||e||``, as ``numpy.linalg.norm`` computes it (``sqrt(e . e)``), for less."""
    return math.sqrt(float(e.dot(e)))


class TaskStackController:
    """Tasks and constraints, weighted or strictly prioritised (see the module docstring).

    Args:
        robot: The robot (the paper's or any :class:`~servoqp.robot.RobotModel`).
        tasks: The tasks; their ``priority`` picks the level in ``hierarchy`` mode.
        mode: ``hierarchy`` or ``weighted``.
        solver: A qpsolvers backend.
        damping: ``weighted``: weight of ``||qdot||^2 / 2``; ``hierarchy``: each level's
            regularisation ``eps``.
        refine: ``weighted``: polish the backend's solution (exact active bounds, a
            Gauss-Newton step); default: for the backends that are not active-set ones.
        bounds: Hard bounds on the inputs, as functions of the context.
        inequalities: Hard rows.
        level_inequalities: Rows of a level, by priority.
        acceleration: Acceleration bounds to tell of each command sent.
        distance_reference: The base point of the laser distance (paper robot).
        uses_all_obstacles: Ask the laser for every obstacle in view (the obstacle damper's
            rows), not only the closest.
        obstacle_reach: With ``uses_all_obstacles``: the farthest obstacle the constraints
            read, m (the tasks' own reaches, :attr:`Task.obstacle_reach`, are added).
        envelopes: The constraints' distances to the obstacles, m, by name (``d_influence``,
            ``d_security``: :data:`~servoqp.tasks.base.ENVELOPE_ROLES`); the tasks' own come
            first (:attr:`envelopes`). Without a blended task, the phase is ``avoidance`` while
            the measured obstacle is within the widest envelope of the role ``d+``.
        name: The controller's name (a preset's: ``hqp``, ``paper15-qp``).
    """

    def __init__(
        self,
        robot: Any,
        tasks: Sequence[Task],
        *,
        mode: str = "hierarchy",
        solver: str = "daqp",
        damping: float = 1e-9,
        bounds: Sequence[BoundsSource] = (),
        inequalities: Sequence[InequalitySource] = (),
        level_inequalities: dict[int, list[InequalitySource]] | None = None,
        acceleration: Sequence[AccelerationBounds] = (),
        distance_reference: DistanceReference = "O0",
        uses_all_obstacles: bool = False,
        obstacle_reach: float = math.inf,
        envelopes: dict[str, float] | None = None,
        refine: bool | None = None,
        name: str = "qp",
    ) -> None:
        if not tasks:
            raise ConfigError("qp controller: needs at least one task.")
        for task in tasks:
            _check_gates(task)
        self.name = name
        self.robot = robot
        self.tasks = list(tasks)
        self.mode = mode
        self.distance_reference = distance_reference
        self.uses_all_obstacles = uses_all_obstacles or any(t.all_obstacles for t in tasks)
        reaches = [t.obstacle_reach for t in tasks if t.all_obstacles]
        self.obstacle_reach = max(([obstacle_reach] if uses_all_obstacles else []) + reaches,
                                  default=0.0)  # fmt: skip
        """The farthest obstacle a task or constraint reads, m: the laser gives no record of
        any farther (the closest one always)."""
        self.acceleration = list(acceleration)
        self.blend = next((t for t in self.tasks if isinstance(t, BlendedTask)), None)
        self.labels = unique_labels([task.name for task in self.tasks])
        found = dict(envelopes or {})
        for task in reversed(self.tasks):
            found |= task.envelopes
        self.envelopes = found
        """The distances to the obstacles the controller acts at, by name, m."""
        influence = [d for name, d in found.items() if envelope_role(name) == "d+"]
        self._influence = max(influence, default=-math.inf) if self.blend is None else -math.inf
        self._logged_tasks = list(zip([f"e_{label}" for label in self.labels], self.tasks,
                                      strict=True))  # fmt: skip
        self._residuals: list[str] = []
        """The logged residual of each level, ``r_level<k>`` from 1 at the top (hierarchy)."""
        soft = level_inequalities or {}
        if mode == "weighted":
            self.qp: WeightedQP | HierarchicalQP = WeightedQP(
                self.tasks, inequalities=inequalities, bounds=list(bounds), damping=damping,
                solver=solver, refine=refine,
            )  # fmt: skip
            self.levels: list[int] = [0]
        elif mode == "hierarchy":
            self.levels = sorted({t.priority for t in self.tasks} | set(soft))
            levels = [
                Level(
                    [t for t in self.tasks if t.priority == p],
                    soft.get(p, []),
                    name=f"priority {p}",
                )
                for p in self.levels
            ]
            self.qp = HierarchicalQP(
                levels, bounds=list(bounds), inequalities=inequalities, solver=solver,
                damping=damping,
            )  # fmt: skip
            self._residuals = [f"r_level{k + 1}" for k in range(len(levels))]
        else:
            raise ConfigError(f"qp controller: mode must be hierarchy or weighted, got {mode!r}.")
        bounds_kind = "bounds" if robot.nu <= MASK_INPUTS else "rows"
        self.active_columns = {f"active_{name}": bounds_kind for name in self.qp.bound_names} | {
            f"active_{name}": "rows" for name in self.qp.hard_names
        }
        """The logged active set, a column per hard source (``active_<name>``, named as
        :func:`~servoqp.qp.sources.source_name` names it) and what it holds: ``bounds``, the
        inputs at one of the source's bounds as a bit mask (bit ``i``: input ``i``); ``rows``,
        how many of the source's rows bind (and of a bound source's inputs, on a robot of more
        than :data:`~servoqp.qp.sources.MASK_INPUTS` inputs). NaN where the solve failed."""
        self._active_sources = [(column, column.removeprefix("active_"))
                                for column in self.active_columns]  # fmt: skip
        self._square = len(self.tasks) == 1  # its one task's det J is logged (J_T of (15))
        sources = [*inequalities, *(row for rows in soft.values() for row in rows)]
        owners = [getattr(source, "__self__", None) for source in sources]
        self.reporters: list[Any] = [
            owner for owner in owners if callable(getattr(owner, "logged_values", None))
        ]
        """The constraints that say something of each step (``logged`` names,
        ``logged_values()``), in the order of their columns."""
        own = unique_labels([name for owner in self.reporters for name in owner.logged])
        self.logged = (
            (("mu",) if self.blend is not None else ())
            + tuple(name for name, _ in self._logged_tasks)
            + tuple(self._residuals)
            + tuple(self.active_columns)
            + tuple(own)
            + (("det_JT",) if self._square else ())
        )
        """What the log records of each step: with a blended task, its ``mu``; each task's
        ``||e||`` (``e_<label>``); in a
        hierarchy, each level's residual ``||A_k qdot + b_k||`` (``r_level<k>``, from 1); what
        of the hard set binds (:attr:`active_columns`); a stack of one task, the determinant of
        its Jacobian where it is square (``det_JT``: ``J_T`` of law (15) for ``paper15-qp``);
        before it, what each constraint with ``logged`` names says of the step
        (``logged_values()``: the collision damper's ``d_links``, made unique if several)."""
        self._index = Diagnostics.index_of(self.logged)

    def reset(self) -> None:
        """Forget the last command (acceleration bounds, the QP's start), the tasks' memories."""
        self.qp.reset()
        for constraint in self.acceleration:
            constraint.reset()
        for task in self.tasks:
            task.reset()

    def solve(self, context: ControlContext) -> tuple[FloatArray, str]:
        """The command and the solver's status at this step (zeros when it failed)."""
        result = self.qp.solve(context)
        self._result = result
        qdot = np.asarray(result.qdot, dtype=np.float64)
        ok = result.ok and all_finite(qdot)
        if not ok:
            qdot = np.zeros(context.nu)  # never a NaN as a command
        for constraint in self.acceleration:
            constraint.record(qdot)
        if ok:
            return qdot, "optimal"
        if result.ok:
            reason = "a non-finite solution"
        else:  # a QPResult says why in its message, a HierarchyResult in its status
            reason = getattr(result, "message", "") or result.status
        return qdot, f"failed: {reason}"

    def step(self, measurements: Measurements) -> Command:
        """The command for this step, each task's ``||e||`` (``e_<label>``) in its diagnostics.

        A failed solve commands zero, with the solver's reason as the command's ``failure``.
        """
        context = ControlContext(self.robot, measurements)
        qdot, status = self.solve(context)
        mu = self.blend.mu(context) if self.blend is not None else float("nan")
        if status != "optimal":
            phase = "stopped"
        elif self.blend is not None:
            phase = blend_phase(mu)
        else:
            obstacle = measurements.obstacle
            near = isinstance(obstacle, ObstacleMeasurement) and obstacle.d < self._influence
            phase = "avoidance" if near else "visual"
        values = context.value_of
        logged = [mu] if self.blend is not None else []  # in the order of self.logged
        logged += [_length(values(task).e) for _, task in self._logged_tasks]
        if self._residuals:  # a hierarchy: each level's residual at the command sent
            residuals = self._result.task_residuals() if status == "optimal" else []  # type: ignore[union-attr]
            logged += residuals + [math.nan] * (len(self._residuals) - len(residuals))
        if self._active_sources:
            active = self._result.active() if status == "optimal" else {}
            logged += [active.get(source, math.nan) for _, source in self._active_sources]
        for owner in self.reporters:
            logged += owner.logged_values()
        if self._square:
            logged.append(self._determinant(context))
        failure = "" if status == "optimal" else status
        diagnostics = Diagnostics(self.logged, logged, self._index)
        return Command(qdot, phase, diagnostics, failure, self._lost(context))

    def _lost(self, context: ControlContext) -> str:
        """The tasks that could not be evaluated at this step, and why ("" when none)."""
        return "; ".join(
            f"task '{label}': {value.reason}"
            for label, task in zip(self.labels, self.tasks, strict=True)
            if (value := context.value_of(task)).reason
        )

    def _determinant(self, context: ControlContext) -> float:
        """``det J`` of the single task where it is as square as the inputs, else NaN."""
        value = context.value_of(self.tasks[0])
        if value.J.shape != (context.nu, context.nu):
            return float("nan")
        return float(np.linalg.det(value.J))


class CommandBlend:
    """(9): ``u = (1 - mu(d)) u_a + mu(d) u_b``, two controllers' commands blended by the laser.

    ``mu`` rises from 0 at ``d_start`` to 1 at ``d_end`` (:class:`~servoqp.blending.Smoothstep`);
    ``b`` is asked only where ``mu > 0``. A failure of either is the blend's (zero commanded).

    Args:
        a: The controller far from obstacles.
        b: The controller near them.
        d_start: ``mu = 0`` beyond this distance, m.
        d_end: ``mu = 1`` below it, m.
        envelopes: The envelopes to draw, by name (default ``d_start`` and ``d_end``; a
            preset of the paper passes its own names, ``d0`` and ``d-`` of (16)).
        name: The controller's name (a preset's: ``paper16-qp``).
    """

    logged: tuple[str, ...] = ("mu",)

    def __init__(
        self,
        a: TaskStackController,
        b: TaskStackController,
        d_start: float,
        d_end: float,
        *,
        envelopes: dict[str, float] | None = None,
        name: str = "blend",
    ) -> None:
        self.name = name
        self.a, self.b = a, b
        self.mu_of_d = Smoothstep(d_start, d_end)
        self.distance_reference = a.distance_reference
        self.uses_all_obstacles = a.uses_all_obstacles or b.uses_all_obstacles
        self.obstacle_reach = max(a.obstacle_reach, b.obstacle_reach)
        self.envelopes = (
            envelopes if envelopes is not None else {"d_start": d_start, "d_end": d_end}
        )

    def reset(self) -> None:
        """Reset both controllers."""
        self.a.reset()
        self.b.reset()

    def step(self, measurements: Measurements) -> Command:
        """(9) of the two commands."""
        first = self.a.step(measurements)
        obstacle = measurements.obstacle
        mu = self.mu_of_d(obstacle.d) if isinstance(obstacle, ObstacleMeasurement) else 0.0
        qdot, failure, lost = first.qdot, first.failure, first.unevaluable
        if mu > 0.0:
            second = self.b.step(measurements)
            qdot = (1.0 - mu) * first.qdot + mu * second.qdot
            failure = failure or second.failure
            lost = lost or second.unevaluable
        if failure:
            return Command(qdot=np.zeros(len(qdot)), phase="stopped", diagnostics={"mu": mu},
                           failure=failure, unevaluable=lost)  # fmt: skip
        return Command(qdot=qdot, phase=blend_phase(mu), diagnostics={"mu": mu}, unevaluable=lost)


def _located(where: str, type_name: str, exc: Exception) -> str:
    """An error of a task or constraint with its key path.

    ``where.type = ...`` when it is about the type itself, else ``where (type): ...``.
    """
    text = str(exc)
    return f"{where}.{text}" if text.startswith("type = ") else f"{where} ({type_name}): {text}"


def _check_gates(task: Task) -> None:
    """Refuse a ``during`` chain that comes back to a task of it (each would wait on the other).

    Raises:
        ConfigError: naming the tasks of the cycle.
    """
    chain = [task]
    while (gate := chain[-1].during) is not None:
        if gate in chain:
            names = " -> ".join(f"'{t.name}'" for t in [*chain, gate])
            raise ConfigError(f"during: the tasks wait on each other ({names}); break the cycle.")
        chain.append(gate)


def _gate(config: TaskStackConfig, tasks: list[Task]) -> None:
    """Each task's ``during``: the stack's task of that name, which it is live with.

    Raises:
        ConfigError: a name that no other task of the stack has, or that two have.
    """
    for index, spec in enumerate(config.tasks):
        if spec.during is None:
            continue
        named = [task for task in tasks if task.name == spec.during and task is not tasks[index]]
        if len(named) != 1:
            names = ", ".join(f"'{task.name}'" for task in tasks if task is not tasks[index])
            how = "no other task" if not named else f"{len(named)} tasks"
            raise ConfigError(
                f"controller.tasks[{index}].during: {how} of the stack is named "
                f"'{spec.during}' (the others: {names}; give the one to follow a name of "
                "its own)."
            )
        tasks[index].during = named[0]


def build_stack_controller(config: TaskStackConfig, env: BuildEnvironment) -> TaskStackController:
    """The controller of a ``law: qp`` section.

    Raises:
        ConfigError: naming the key path (``controller.tasks[2]...``) of what cannot be built.
    """
    tasks = []
    for index, spec in enumerate(config.tasks):
        where = f"controller.tasks[{index}]"
        try:
            tasks.append(spec.build(env))
        except ServoqpError as exc:
            raise ConfigError(_located(where, spec.type, exc)) from None
        if config.mode == "weighted" and spec.priority != config.tasks[0].priority:
            raise ConfigError(
                f"{where}.priority: tasks of different priorities need mode: hierarchy "
                "(mode: weighted has one level)."
            )
    _gate(config, tasks)
    bounds: list[BoundsSource] = []
    hard: list[InequalitySource] = []
    soft: dict[int, list[InequalitySource]] = {}
    acceleration: list[AccelerationBounds] = []
    all_obstacles, reach = False, 0.0
    envelopes: dict[str, float] = {}
    for index, constraint in enumerate(config.constraints):
        if (
            isinstance(constraint, LevelConstraintSpecBase)
            and constraint.priority is not None
            and config.mode == "weighted"
        ):
            raise ConfigError(
                f"controller.constraints[{index}].priority: soft rows need mode: hierarchy; "
                "in mode: weighted every constraint is hard (priority: null)."
            )
        try:
            env.check(constraint.needs(), constraint)
            built = constraint.build(env)
        except ServoqpError as exc:
            where = f"controller.constraints[{index}]"
            raise ConfigError(_located(where, constraint.type, exc)) from None
        if built.bounds is not None:
            bounds.append(built.bounds)
        if built.rows is not None:
            if built.priority is None:
                hard.append(built.rows)
            else:
                soft.setdefault(built.priority, []).append(built.rows)
        if built.recorder is not None:
            acceleration.append(built.recorder)
        all_obstacles = all_obstacles or built.all_obstacles
        if built.all_obstacles:
            reach = max(reach, built.obstacle_reach)
        envelopes = dict(built.envelopes) | envelopes
    try:
        return TaskStackController(
            env.robot, tasks, mode=config.mode, solver=config.solver, damping=config.damping,
            bounds=bounds, inequalities=hard, level_inequalities=soft, acceleration=acceleration,
            distance_reference=config.distance_from, uses_all_obstacles=all_obstacles,
            obstacle_reach=reach,
            envelopes=envelopes,
        )  # fmt: skip
    except ServoqpError as exc:
        raise ConfigError(f"controller: {exc}") from None
