"""Per-call cost of the foundation: Jacobians, camera projection, laser scan and extraction.

Run: ``.venv/bin/python benchmarks/bench_foundation.py [--repeat N]``. Prints the median and the
10th-90th percentiles of the wall time of each call, in microseconds, over N calls.
"""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Callable

import numpy as np

from servoqp import PaperShape, load_robot
from servoqp.sensors import (
    Camera,
    Circle,
    LaserScanner,
    ObstacleExtractor,
    PointTarget,
    reduced_interaction_matrix,
)


def measure(call: Callable[[], object], repeat: int) -> tuple[float, float, float]:
    for _ in range(min(repeat, 200)):
        call()
    times = np.empty(repeat)
    for i in range(repeat):
        start = time.perf_counter()
        call()
        times[i] = time.perf_counter() - start
    p10, p50, p90 = np.percentile(times * 1e6, [10, 50, 90])
    return float(p50), float(p10), float(p90)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=5000, help="calls per measurement")
    args = parser.parse_args()

    robot = PaperShape(load_robot())
    q = robot.configuration([0.3, -0.2, 0.1, 1.4, 0.2])
    camera = Camera()
    target = PointTarget.square([6.0, 0.0, robot.parameters.camera_height], math.pi, 0.5)
    scanner = LaserScanner(resolution=math.radians(0.5))
    extractor = ObstacleExtractor(laser_mount=robot.parameters.laser_mount)
    obstacles = [Circle([3.0, 1.0], 1.0), Circle([5.0, -3.0], 0.5)]
    scan = scanner.scan(robot.laser_pose(q), obstacles)
    projection = camera.project(robot.camera_pose(q), target.points)

    cases: list[tuple[str, Callable[[], object]]] = [
        ("camera_jacobian (Pinocchio)", lambda: robot.camera_jacobian(q)),
        ("paper_jacobian (eq. (1))", lambda: robot.paper_jacobian(q)),
        ("camera_pose", lambda: robot.camera_pose(q)),
        ("camera.project (4 points)", lambda: camera.project(robot.camera_pose(q), target.points)),
        (
            "reduced_interaction_matrix",
            lambda: reduced_interaction_matrix(projection.s, projection.depths),
        ),
        (
            "laser scan (720 beams, 2 circles)",
            lambda: scanner.scan(robot.laser_pose(q), obstacles),
        ),
        ("obstacle extraction", lambda: extractor.measure(scan, (robot.parameters.Dx, 0.0))),
    ]
    print(f"{'call':<38}{'median us':>12}{'p10 us':>10}{'p90 us':>10}   ({args.repeat} calls)")
    for name, call in cases:
        p50, p10, p90 = measure(call, args.repeat)
        print(f"{name:<38}{p50:>12.1f}{p10:>10.1f}{p90:>10.1f}")


if __name__ == "__main__":
    main()
