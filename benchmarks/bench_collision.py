"""The whole body's distances per control step: servoqp's beside Pink's SelfCollisionBarrier.

On panda (fingers locked, 17 collision objects, the SRDF's 44 self-collision pairs) and TIAGo
(64 objects, 1,823 pairs of non-adjacent links), along a random walk of configurations:

    servoqp: geometry.proximities(q, reach): the broad phase, each pair's distance and row
             (and the rows of a face's corners), at reach d_i = 0.1 m and at every pair
    Pink:    configuration.update(q) (kinematics and every pair's distance, coal's) and the
             barrier's value and Jacobian (SelfCollisionBarrier with every pair)

Both run on the same geometry (meshes as convex hulls) and configurations, in alternation.
Prints the median and the 10th-90th percentiles in microseconds, the pairs each computed, and
the rows servoqp's damper would hand the QP.

Then the paper's robot (12 objects) among the solids of the first scene of
``configs/campaigns/clutter_tall.yaml`` (tall cylinders and shelves), along its first 30 s
under the campaign's clutter controller: the damper's pass at ``d_i = 0.1 m``, and the
simulator's judge of every link (``geometry.contact(q)``: coal's collision test on every pair).

Run: ``.venv/bin/python benchmarks/bench_collision.py [--steps N] [--rounds R]`` (Pink: the
``bench`` extra, which ``make install`` includes).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
import pinocchio as pin

from servoqp.robot import RobotModel
from servoqp.robot.collision import GJK_TOLERANCE, CollisionGeometry

try:
    import pink
    from pink.barriers import SelfCollisionBarrier
except ImportError as exc:  # pragma: no cover - a benchmark-only dependency
    raise SystemExit(
        "Pink is not installed: make install, or pip install -e '.[bench]' from the repository"
    ) from exc

REACH = 0.1
"""``d_i``, m: the pairs whose bounding boxes come this near are computed."""


def walk(robot: RobotModel, steps: int, rng: np.random.Generator) -> list[np.ndarray]:
    """A random walk of configurations within the joint limits (0.02 rad a step)."""
    model = robot.model
    low = np.maximum(model.lowerPositionLimit, -3.0)
    high = np.minimum(model.upperPositionLimit, 3.0)
    q = pin.neutral(model)
    path = []
    for _ in range(steps):
        q = pin.integrate(model, q, 0.02 * rng.normal(size=model.nv))
        q = np.clip(q, low, high) if robot.base == "fixed" else q
        path.append(robot.check_configuration(q))
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=200, help="configurations per round")
    parser.add_argument("--rounds", type=int, default=5, help="alternating rounds")
    args = parser.parse_args()
    if not (1 <= args.steps <= 10_000 and 1 <= args.rounds <= 100):
        raise SystemExit("--steps must be 1-10000 and --rounds 1-100")
    robots = {
        "panda": RobotModel.from_example_robot_data(
            "panda", locked_joints={"panda_finger_joint1": 0.02, "panda_finger_joint2": 0.02}
        ),
        "tiago": RobotModel.from_example_robot_data("tiago"),
    }
    print(f"{'robot / path':<44}{'median us':>11}{'p10':>9}{'p90':>9}   pairs / rows")
    for name, robot in robots.items():
        geometry = CollisionGeometry.from_robot(robot)
        pairs = len(geometry.pairs)
        data = pin.GeometryData(geometry.model)
        for request in data.distanceRequests:
            request.gjk_tolerance = GJK_TOLERANCE
        path = walk(robot, args.steps, np.random.default_rng(0))
        configuration = pink.Configuration(
            robot.model, robot.model.createData(), path[0], collision_model=geometry.model,
            collision_data=data,
        )  # fmt: skip
        barrier = SelfCollisionBarrier(n_collision_pairs=pairs, d_min=0.0)
        times: dict[str, list[float]] = {"near": [], "all": [], "pink": []}
        computed = {"near": [], "all": []}
        rows = []
        for _ in range(args.rounds):
            for q in path:
                start = time.perf_counter()
                found = geometry.proximities(q, REACH)
                middle = time.perf_counter()
                everything = geometry.proximities(q, math.inf)
                end = time.perf_counter()
                configuration.update(q)
                barrier.compute_barrier(configuration)
                barrier.compute_jacobian(configuration)
                times["near"].append(middle - start)
                times["all"].append(end - middle)
                times["pink"].append(time.perf_counter() - end)
                computed["near"].append(int(found.witness.sum()))
                computed["all"].append(int(everything.witness.sum()))
                rows.append(int(((found.distances > 0) & (found.distances < REACH)).sum()))
        labels = {
            "near": f"{name}: servoqp, pairs within {REACH} m",
            "all": f"{name}: servoqp, every pair",
            "pink": f"{name}: Pink, every pair",
        }
        for key, label in labels.items():
            p10, p50, p90 = np.percentile(np.array(times[key]) * 1e6, [10, 50, 90])
            counted = (
                f"{np.median(computed[key]):.0f} of {pairs}" if key in computed else f"{pairs}"
            )
            if key == "near":
                counted += f"; {np.median(rows):.0f} damper rows"
            print(f"{label:<44}{p50:>11.1f}{p10:>9.1f}{p90:>9.1f}   {counted}")
    paper_robot(args.steps, args.rounds)


def paper_robot(steps: int, rounds: int) -> None:
    """The paper's robot among a tall-clutter scene's solids (the module docstring)."""
    from servoqp.campaigns.campaign import plan
    from servoqp.campaigns.spec import load_campaign
    from servoqp.config.loader import scenario_from_mapping
    from servoqp.sim.scenario import build_scenario

    spec, base = load_campaign("clutter_tall")
    job = plan(spec, base, scenes=1).jobs[0]
    mapping = dict(job.mapping, controller=spec.controllers["clutter_links"])
    mapping["simulation"] = dict(mapping["simulation"], duration=30.0)
    scenario = build_scenario(scenario_from_mapping(mapping, "clutter_tall"), base)
    states = scenario.simulator().run(scenario.q0).states
    path = states[:: max(1, len(states) // steps)][:steps]
    geometry = CollisionGeometry.from_robot(scenario.robot).with_obstacles(
        scenario.scene.solids(), self_collision=False
    )
    judge = scenario.links
    assert judge is not None  # (the scene has solids: every link judged)
    times: dict[str, list[float]] = {"near": [], "judge": []}
    rows = []
    for _ in range(rounds):
        for q in path:
            start = time.perf_counter()
            found = geometry.proximities(q, REACH)
            middle = time.perf_counter()
            judge.contact(q)
            times["near"].append(middle - start)
            times["judge"].append(time.perf_counter() - middle)
            rows.append(int(((found.distances > 0) & (found.distances < REACH)).sum()))
    pairs = len(geometry.pairs)
    labels = {
        "near": f"paper robot: servoqp, pairs within {REACH} m",
        "judge": "paper robot: servoqp, every link judged",
    }
    for key, label in labels.items():
        p10, p50, p90 = np.percentile(np.array(times[key]) * 1e6, [10, 50, 90])
        counted = f"{pairs}" + (f"; {np.median(rows):.0f} damper rows" if key == "near" else "")
        print(f"{label:<44}{p50:>11.1f}{p10:>9.1f}{p90:>9.1f}   {counted}")


if __name__ == "__main__":
    main()
