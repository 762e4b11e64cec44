"""Cost of one ``hqp`` control step on the paper robot, by part, with daqp.

A step is ``controller.step(measurements)``: the task values from the measured features and
obstacles (the visual task ``C (s - s*)`` and ``C L J_arm`` with Pinocchio's camera Jacobian, the
``q5`` task, one damper row per obstacle in range), the bounds, and the cascade of QPs; then the
same with the field of view's 16 hard rows (20 px margin). The
measurements (image features, laser obstacles) are recorded once along a closed-loop run of the
three-obstacle scene, so the sensors' simulation is not counted. The steps run one after the
other, as in a control loop; then the generic cascade's two parts are timed apart. Prints the
median and the 10th-90th percentiles in microseconds, over every recorded step and several
rounds. With daqp and no field of view the step runs the controller's kernel
(``PaperHQPKernel``); otherwise the generic ``HierarchicalQP``.

With ``--against REV`` (a git revision of this repository), the generic path's step (tasks,
bounds and cascade: ``HierarchicalQP.solve``) is also timed with ``qp/hierarchy.py`` as it was
at ``REV``, loaded from git into this process and built as that revision's controller built it,
in alternation with today's on the same steps; the largest difference of their commands is
printed beside.

Run: ``.venv/bin/python benchmarks/bench_hqp.py [--rounds R] [--solver NAME] [--against REV]``.
"""

from __future__ import annotations

import argparse
import importlib.util
import inspect
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from types import ModuleType

import numpy as np

from servoqp.config.loader import load_scenario
from servoqp.constraints import FieldOfView
from servoqp.controllers.hqp import HQPController
from servoqp.sim.scenario import build_scenario
from servoqp.tasks import ControlContext

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "configs" / "hqp_three_obstacles.yaml"


MOVED = {"from servoqp.qp.types import": "from servoqp.terms import"}
"""Imports of an earlier ``qp/hierarchy.py`` and where their names are today."""


def hierarchy_at(revision: str) -> ModuleType:
    """``servoqp.qp.hierarchy`` as it was at ``revision`` (it imports today's other modules)."""
    source = subprocess.run(
        ["git", "show", f"{revision}:src/servoqp/qp/hierarchy.py"],
        cwd=ROOT, check=True, capture_output=True, text=True,
    ).stdout  # fmt: skip
    for then, now in MOVED.items():  # what has moved since, imported from where it is
        source = source.replace(then, now)
    path = Path(tempfile.mkdtemp()) / "hierarchy_then.py"
    path.write_text(source)
    spec = importlib.util.spec_from_file_location("hierarchy_then", path)
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["hierarchy_then"] = module
    spec.loader.exec_module(module)
    return module


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rounds", type=int, default=5, help="passes over the recorded steps")
    parser.add_argument("--every", type=int, default=10, help="record one step in N")
    parser.add_argument("--solver", default="daqp", help="QP backend")
    parser.add_argument("--against", metavar="REV", help="also time the cascade as at REV")
    args = parser.parse_args()
    then = hierarchy_at(args.against) if args.against else None

    scenario = build_scenario(load_scenario(SCENARIO))
    result = scenario.simulator().run(scenario.q0)
    log = result.log
    states = np.column_stack([log[c] for c in ("x", "y", "theta", "q1", "q5")])[:: args.every]
    measurements = [
        scenario.sensors.measure(q, float(t), "O0", all_obstacles=True)
        for q, t in zip(states, log["t"][:: args.every], strict=True)
    ]
    assert isinstance(scenario.controller, HQPController)
    params = scenario.controller.params
    intrinsics = scenario.sensors.camera.intrinsics
    near = sum(1 for m in measurements if any(o.d < params.d_influence for o in m.obstacles))
    print(
        f"hqp step, {len(measurements)} recorded steps ({near} with a damper row) x {args.rounds}"
        f" rounds, solver {args.solver}"
    )
    print(f"{'part':<40}{'median us':>11}{'p10':>9}{'p90':>9}")
    rows: list[tuple[str, list[float]]] = []
    gaps: list[str] = []
    for label, field_of_view in (("", None), ("+ field of view: ", FieldOfView(intrinsics, 20.0))):
        controller = HQPController(
            scenario.robot, scenario.interaction,
            params.model_copy(update={"solver": args.solver}),
            scenario.controller.bounds, field_of_view,
        )  # fmt: skip
        path = "kernel" if controller.kernel is not None else "generic cascade"
        steps: list[float] = []
        for _ in range(args.rounds):  # a control loop: one step after the other
            for m in measurements:
                start = time.perf_counter()
                controller.step(m)
                steps.append(time.perf_counter() - start)
        rows.append((f"{label}step ({path})", steps))
        # The generic path's parts, timed apart.
        qp = controller.qp
        stack: list[float] = []
        cascade: list[float] = []
        for _ in range(args.rounds):
            for m in measurements:
                start = time.perf_counter()
                stacked = qp.stack(ControlContext(scenario.robot, m))
                middle = time.perf_counter()
                qp.solve_stacked(stacked)
                stack.append(middle - start)
                cascade.append(time.perf_counter() - middle)
        rows.append((f"{label}generic: tasks and bounds", stack))
        rows.append((f"{label}generic: cascade", cascade))
        if then is not None:
            options = {"polish": False}  # as the controller built it, where it could polish
            accepted = inspect.signature(then.HierarchicalQP).parameters
            earlier = then.HierarchicalQP(
                qp.levels, bounds=qp.bound_sources, inequalities=qp.hard_sources,
                solver=args.solver, **{k: v for k, v in options.items() if k in accepted},
            )  # fmt: skip
            now_steps: list[float] = []
            then_steps: list[float] = []
            gap = 0.0
            for _ in range(args.rounds):  # in alternation, on the same steps
                for m in measurements:
                    start = time.perf_counter()
                    ours = qp.solve(ControlContext(scenario.robot, m)).qdot
                    middle = time.perf_counter()
                    theirs = earlier.solve(ControlContext(scenario.robot, m)).qdot
                    now_steps.append(middle - start)
                    then_steps.append(time.perf_counter() - middle)
                    gap = max(gap, float(np.max(np.abs(ours - theirs))))
            rows.append((f"{label}generic step, today", now_steps))
            rows.append((f"{label}generic step, {args.against}", then_steps))
            gaps.append(f"{label or 'no field of view: '}commands differ by at most {gap:.1e}")
    for name, times in rows:
        p10, p50, p90 = np.percentile(np.array(times) * 1e6, [10, 50, 90])
        print(f"{name:<40}{p50:>11.1f}{p10:>9.1f}{p90:>9.1f}")
    for line in gaps:
        print(line)


if __name__ == "__main__":
    main()
