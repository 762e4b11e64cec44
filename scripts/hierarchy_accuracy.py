"""The strict hierarchy against an independent lexicographic solver, per backend.

Draws random hierarchies (``tests/lexicographic.py``: 4 to 30 variables, 2 to 5 levels, 1 to n
rows a level, equalities and inequalities mixed, feasible and infeasible levels, active and
inactive bounds, rank-deficient levels, duplicated rows), solves each with the cascade and with
an independent judge (``conditional_optima``: Clarabel over the full space, each level's least
objective with the levels above held where the cascade put them), and prints per backend:
problems, false failures (a status other than optimal: every generated hard set is feasible),
problems the judge could not judge, levels above their least objective by more than 1e-6 and
1e-3 (relative to ``1 + optimum``), the worst excess, and hard bounds or rows crossed by more
than 1e-9; and the median time of a cascade.

Run: ``.venv/bin/python scripts/hierarchy_accuracy.py [--problems N] [--decades D]``.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import qpsolvers

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from lexicographic import (
    bound_excess,
    conditional_optima,
    excess,
    level_objective,
    random_hierarchy,
)
from servoqp.qp.hierarchy import HierarchicalQP


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--problems", type=int, default=300)
    parser.add_argument("--decades", type=float, default=0.5, help="spread of row scales")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    warnings.filterwarnings("ignore")
    solvers = [
        s for s in ("daqp", "proxqp", "osqp", "clarabel") if s in qpsolvers.available_solvers
    ]
    print(f"{args.problems} hierarchies, rows over {args.decades} decades, seed {args.seed}")
    header = ("backend", "failed", "unjudged", ">1e-6", ">1e-3", "worst", "crossed", "median us")
    print("".join(f"{h:>10}" for h in header))
    for solver in solvers:
        rng = np.random.default_rng(args.seed)
        qp = HierarchicalQP([], solver=solver)
        failed = unjudged = worse6 = worse3 = crossed = 0
        worst = 0.0
        times = []
        for _ in range(args.problems):
            n, depth = int(rng.integers(4, 31)), int(rng.integers(2, 6))
            problem = random_hierarchy(rng, n, depth, args.decades)
            start = time.perf_counter()
            result = qp.solve_stacked(problem)
            times.append(time.perf_counter() - start)
            if not result.ok:
                failed += 1
                continue
            crossed += bound_excess(problem, result.qdot) > 1e-9
            try:
                optima = conditional_optima(problem, result.qdot)
            except RuntimeError:
                unjudged += 1
                continue
            gap = max(
                excess(level_objective(level, result.qdot), optimum)
                for level, optimum in zip(problem.levels, optima, strict=True)
            )
            worse6 += gap > 1e-6
            worse3 += gap > 1e-3
            worst = max(worst, gap)
        row = (solver, failed, unjudged, worse6, worse3, f"{worst:.1e}", crossed,
               f"{np.median(times) * 1e6:.0f}")  # fmt: skip
        print("".join(f"{v:>10}" for v in row))


if __name__ == "__main__":
    main()
