"""The strict hierarchy against an independent lexicographic solver, per backend.

Draws random hierarchies (``tests/lexicographic.py``: 4 to 30 variables, 2 to 5 levels, 1 to n
rows a level, equalities and inequalities mixed, feasible and infeasible levels, active and
inactive bounds, rank-deficient levels, duplicated rows), solves each with the cascade and with
the reference (Clarabel, level by level over the full space), and prints per backend: problems
compared, false failures (a status other than optimal with a feasible hard set), levels worse
than the reference beyond 1e-6 and 1e-3 (relative to ``1 + optimum``, at the first level that
differs), the worst excess, and hard bounds or rows crossed by more than 1e-9.

Run: ``.venv/bin/python scripts/hierarchy_accuracy.py [--problems N] [--decades D]``.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

import numpy as np
import qpsolvers

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from lexicographic import (
    bound_excess,
    excess,
    level_objective,
    lexicographic_reference,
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
    print(
        f"{'backend':<10}{'compared':>9}{'failed':>8}{'>1e-6':>7}{'>1e-3':>7}{'worst':>10}{'crossed':>9}"
    )
    for solver in solvers:
        rng = np.random.default_rng(args.seed)
        qp = HierarchicalQP([], solver=solver)
        compared = failed = worse6 = worse3 = crossed = 0
        worst = 0.0
        for _ in range(args.problems):
            n, depth = int(rng.integers(4, 31)), int(rng.integers(2, 6))
            problem = random_hierarchy(rng, n, depth, args.decades)
            try:
                reference = lexicographic_reference(problem)
            except RuntimeError:
                continue
            compared += 1
            result = qp.solve_stacked(problem)
            if not result.ok:
                failed += 1
                continue
            crossed += bound_excess(problem, result.qdot) > 1e-9
            gap = 0.0
            for level, optimum in zip(problem.levels, reference.objectives, strict=True):
                objective = level_objective(level, result.qdot)
                if objective < optimum - 1e-9 * (1.0 + optimum):
                    break
                gap = max(gap, excess(objective, optimum))
            worse6 += gap > 1e-6
            worse3 += gap > 1e-3
            worst = max(worst, gap)
        print(
            f"{solver:<10}{compared:>9}{failed:>8}{worse6:>7}{worse3:>7}{worst:>10.1e}{crossed:>9}"
        )


if __name__ == "__main__":
    main()
