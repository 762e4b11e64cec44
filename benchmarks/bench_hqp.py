"""Cost of one ``hqp`` control step on the paper robot, by part, beside the kernel it replaced.

A step is ``controller.step(measurements)`` of the preset ``hqp`` (a task stack solved by the
generic ``HierarchicalQP``): the task values from the measured features and obstacles (the
visual task ``C (s - s*)`` and ``C L J_arm`` with Pinocchio's camera Jacobian, the ``q5`` task,
one damper row per obstacle in range), the bounds, the cascade of QPs and the command; then the
same with the field of view's 16 hard rows (20 px margin); and, as a floor, the step's arithmetic
with no layers (:func:`arithmetic_step`). The active set the step logs (which hard bound or row
binds) is timed apart, on each step's own result. The measurements (image features,
laser obstacles) are recorded once along a closed-loop run of the three-obstacle scene, so the
sensors' simulation is not counted. The steps run one after the other, as in a control loop,
each path in its own block, the blocks in alternation over several rounds; the stack and the
cascade are then timed apart. Prints the median and the 10th-90th percentiles in microseconds,
over every recorded step and round, and the two ratios the project's targets are stated in.

The reference is ``PaperHQPKernel``, the hand-specialised copy of this cascade that ``hqp`` ran
until the generic one replaced it: its module is read from git at ``--kernel-at`` (the last
revision that had it) into this process, and stepped as its controller stepped it (the kernel's
solve, then the command).

With ``--against REV`` (a git revision of this repository), the generic path's step (tasks,
bounds and cascade: ``HierarchicalQP.solve``) is also timed with ``qp/hierarchy.py`` as it was
at ``REV``, loaded the same way and built as that revision's controller built it, in
alternation with today's on the same steps; the largest difference of their commands is
printed beside.

Run: ``.venv/bin/python benchmarks/bench_hqp.py [--rounds R] [--solver NAME] [--against REV]``.
"""

from __future__ import annotations

import argparse
import importlib.util
import inspect
import math
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
from scipy.linalg import lapack

from servoqp.config.loader import load_scenario
from servoqp.constraints import FieldOfView
from servoqp.controllers.base import Command
from servoqp.controllers.hqp import hqp
from servoqp.qp.hierarchy import HierarchicalQP
from servoqp.qp.least_squares import SingularValues
from servoqp.sensors.laser import ObstacleMeasurement
from servoqp.sim.scenario import build_scenario
from servoqp.tasks import ControlContext

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "configs" / "hqp_three_obstacles.yaml"
KERNEL_REVISION = "db17756"
"""The last revision with ``controllers/hqp_kernel.py``."""

MOVED = {
    "from servoqp.qp.types import": "from servoqp.terms import",
    # the paper robot's class is now a RobotModel read by its PaperShape (configuration
    # [x, y, cos theta, sin theta, q1, q5]): the kernel is given the shape
    "from servoqp.robot import MobileManipulator": (
        "from servoqp.robot import PaperShape as MobileManipulator"
    ),
    "limits = robot.position_limits()": "limits = robot.robot.position_limits()",
    "_, _, _, q1, q5 = m.q.tolist()": "_, _, _, _, q1, q5 = m.q.tolist()",
}
"""What an earlier module named that has changed since, and its name today."""


def module_at(revision: str, path: str, name: str) -> ModuleType:
    """The module at ``path`` as it was at ``revision`` (it imports today's other modules)."""
    source = subprocess.run(
        ["git", "show", f"{revision}:{path}"], cwd=ROOT, check=True, capture_output=True,
        text=True,
    ).stdout  # fmt: skip
    for then, now in MOVED.items():  # what has moved since, imported from where it is
        source = source.replace(then, now)
    file = Path(tempfile.mkdtemp()) / f"{name}.py"
    file.write_text(source)
    spec = importlib.util.spec_from_file_location(name, file)
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def kernel_step(kernel: Any, d_influence: float) -> Callable[[Any], Command]:
    """A step as the kernel's controller took it: the kernel's cascade, then the command."""

    def step(m: Any) -> Command:
        fast = kernel.solve(m)
        obstacle = m.obstacle
        near = isinstance(obstacle, ObstacleMeasurement) and obstacle.d < d_influence
        phase = "stopped" if not fast.ok else ("avoidance" if near else "visual")
        failure = "" if fast.ok else f"failed: {fast.reason}"
        diagnostics = {"visual_residual": fast.visual_residual}
        return Command(fast.qdot, phase, diagnostics, failure)

    return step


def arithmetic_step(scenario: Any, params: Any, bounds: Any) -> Callable[[Any], Command]:
    """The arithmetic of the ``hqp`` step alone, with no layers, as a floor (not a controller).

    The camera Jacobian, ``C L J`` and ``lambda C (s - s*)``, the bounds, one ``dgesdd``, the
    least-norm point and the ``q5`` level along the null vector, as the cascade computes them
    where no row binds; no damper rows, no check, no QP: what the layers cost is the difference.
    """
    robot, shape, interaction = scenario.robot, scenario.shape, scenario.interaction
    CL, C, s_star = interaction.CL_star, interaction.C, interaction.s_star
    limits = robot.position_limits()
    low, high = (
        (limits.lower * params.joint_limit_gain).tolist(),
        (limits.upper * params.joint_limit_gain).tolist(),
    )
    v, w, a1, a5 = (float(b) for b in bounds)
    q5_star = math.radians(params.q5_star_deg)

    def step(m: Any) -> Command:
        J = CL @ shape.camera_jacobian(m.q)
        b = params.lam * (C @ (m.s - s_star))
        q1, q5 = shape.q1(m.q), shape.q5(m.q)
        lb = [-v, -w, max(-a1, low[0] - q1), max(-a5, low[1] - q5)]
        ub = [v, w, min(a1, high[0] - q1), min(a5, high[1] - q5)]
        u, sigma, vt, _ = lapack.dgesdd(J, compute_uv=1, full_matrices=1)
        x = (((-1.0 / sigma) * (b @ u)) @ vt[:3]).tolist()
        n = vt[3].tolist()
        y = -(x[3] + params.q5_gain * (q5 - q5_star)) / n[3]
        x = [x_i + y * n_i for x_i, n_i in zip(x, n, strict=True)]
        inside = all(lo <= x_i <= up for x_i, lo, up in zip(x, lb, ub, strict=True))
        return Command(np.array(x), "visual" if inside else "stopped")

    return step


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rounds", type=int, default=5, help="passes over the recorded steps")
    parser.add_argument("--every", type=int, default=10, help="record one step in N")
    parser.add_argument("--solver", default="daqp", help="QP backend")
    parser.add_argument("--kernel-at", default=KERNEL_REVISION, help="the kernel's revision")
    parser.add_argument("--against", metavar="REV", help="also time the cascade as at REV")
    args = parser.parse_args()

    scenario = build_scenario(load_scenario(SCENARIO))
    result = scenario.simulator().run(scenario.q0)
    log = result.log
    states = log.block(scenario.robot.configuration_names)[:: args.every]
    measurements = [
        scenario.sensors.measure(q, float(t), "O0", all_obstacles=True)
        for q, t in zip(states, log["t"][:: args.every], strict=True)
    ]
    params = scenario.config.controller.model_copy(update={"solver": args.solver})
    bounds = scenario.params.bounds.limits
    intrinsics = scenario.sensors.camera.intrinsics
    near = sum(1 for m in measurements if any(o.d < params.d_influence for o in m.obstacles))
    print(
        f"hqp step, {len(measurements)} recorded steps ({near} with a damper row) x {args.rounds}"
        f" rounds, solver {args.solver}"
    )
    kernels = module_at(args.kernel_at, "src/servoqp/controllers/hqp_kernel.py", "kernel_then")
    kernel = kernels.PaperHQPKernel(scenario.shape, scenario.interaction, params, list(bounds))
    plain = hqp(scenario.shape, scenario.interaction, params, bounds)
    viewed = hqp(scenario.shape, scenario.interaction, params, bounds,
                 FieldOfView(intrinsics, 20.0))  # fmt: skip

    def stack(controller: Any) -> Callable[[Any], Any]:
        return lambda m: controller.qp.stack(ControlContext(scenario.robot, m))

    paths: dict[str, Callable[[Any], Any]] = {
        f"kernel step (as at {args.kernel_at})": kernel_step(kernel, params.d_influence),
        "arithmetic alone (a floor, no layers)": arithmetic_step(scenario, params, bounds),
        "hqp step": plain.step,
        "hqp: tasks and bounds": stack(plain),
        "+ field of view: hqp step": viewed.step,
        "+ field of view: tasks and bounds": stack(viewed),
    }
    times: dict[str, list[float]] = {name: [] for name in paths}
    for _ in range(args.rounds):  # each path a control loop over the steps, in alternation
        for name, path in paths.items():
            for m in measurements:
                start = time.perf_counter()
                path(m)
                times[name].append(time.perf_counter() - start)
    gap = 0.0
    for m in measurements:
        gap = max(gap, float(np.max(np.abs(plain.step(m).qdot - kernel.solve(m).qdot))))
    binding = crossed = 0  # steps where a hard row binds at the command; crosses level 1's point
    for m in measurements:
        stacked = plain.qp.stack(ControlContext(scenario.robot, m))
        if not len(stacked.hard.h):
            continue
        x = plain.qp.solve_stacked(stacked).qdot
        first = stacked.levels[0]
        point = SingularValues(first.A).least_norm(first.b)
        binding += bool(np.any(np.abs(stacked.hard.G @ x - stacked.hard.h) < 1e-9))
        crossed += bool(np.any(stacked.hard.G @ point > stacked.hard.h + 1e-12))
    # the active set the controller logs at each step, from the step's own result
    solved = [plain.qp.solve(ControlContext(scenario.robot, m)) for m in measurements]
    times["active set of the command (logged)"] = []
    for _ in range(args.rounds):
        for result in solved:
            start = time.perf_counter()
            result.active()
            times["active set of the command (logged)"].append(time.perf_counter() - start)
    rows = list(times.items())
    if args.against:
        rows += against(args.against, args.solver, plain.qp, scenario, measurements, args.rounds)
    print(f"{'part':<44}{'median us':>11}{'p10':>9}{'p90':>9}")
    medians = {}
    for name, values in rows:
        p10, p50, p90 = np.percentile(np.array(values) * 1e6, [10, 50, 90])
        medians[name] = p50
        print(f"{name:<44}{p50:>11.1f}{p10:>9.1f}{p90:>9.1f}")
    reference = medians[f"kernel step (as at {args.kernel_at})"]
    print(f"hqp step / kernel step: {medians['hqp step'] / reference:.2f} (target <= 1.3)")
    ratio = medians["+ field of view: hqp step"] / medians["hqp step"]
    print(f"with the field of view / without: {ratio:.2f} (target <= 1.3)")
    print(f"hqp and the kernel's commands differ by at most {gap:.1e} (its regularisation)")
    print(
        f"a damper row binds at the command at {binding} steps; it crosses level 1's "
        f"least-squares point (a QP to solve) at {crossed}"
    )


def against(
    revision: str,
    solver: str,
    qp: HierarchicalQP,
    scenario: Any,
    measurements: list[Any],
    rounds: int,
) -> list[tuple[str, list[float]]]:
    """Today's ``HierarchicalQP.solve`` and that of ``revision``, in alternation."""
    then = module_at(revision, "src/servoqp/qp/hierarchy.py", "hierarchy_then")
    options = {"polish": False}  # as the controller built it, where it could polish
    accepted = inspect.signature(then.HierarchicalQP).parameters
    earlier = then.HierarchicalQP(
        qp.levels, bounds=qp.bound_sources, inequalities=qp.hard_sources, solver=solver,
        **{k: v for k, v in options.items() if k in accepted},
    )  # fmt: skip
    now_steps: list[float] = []
    then_steps: list[float] = []
    gap = 0.0
    for _ in range(rounds):
        for m in measurements:
            start = time.perf_counter()
            ours = qp.solve(ControlContext(scenario.robot, m)).qdot
            middle = time.perf_counter()
            theirs = earlier.solve(ControlContext(scenario.robot, m)).qdot
            now_steps.append(middle - start)
            then_steps.append(time.perf_counter() - middle)
            gap = max(gap, float(np.max(np.abs(ours - theirs))))
    print(f"the cascade as at {revision}: commands differ by at most {gap:.1e}")
    return [("generic solve, today", now_steps), (f"generic solve, as at {revision}", then_steps)]


if __name__ == "__main__":
    main()
