"""Wall time of a whole paper scenario: 120 s simulated at 100 Hz, sensors in the loop.

Run: ``.venv/bin/python benchmarks/bench_scenario.py [--repeat N] [--config PATH]``.

Prints, for each run, the wall time of the simulation loop (not the figures) and the share of
CPU time the host took from this virtual machine (``steal``, from /proc/stat), then the median.
A calibration workload (a fixed pure-Python loop) is timed before each run in the same process,
so that a slow machine can be told from slow code.

``--floor`` (on ``paper_method2.yaml``, law (15) with a camera and a laser, no noise and no
fault) also times the same 12,000 steps with no layers, each run beside the simulator's in the
same process (:func:`floor_run`): the same Pinocchio calls, the same compiled calls and numpy
products in the same order, no record, no check, the log's row written as one list. It ends
where the simulator ends, to the bit (checked and printed): what the layers cost is the
difference.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from servoqp.config.loader import load_scenario
from servoqp.controllers import _kernels as law_kernels
from servoqp.sensors import _kernels as sensor_kernels
from servoqp.sensors.laser import MISSING_BEAMS, SPIKE_GAP
from servoqp.sim.scenario import build_scenario

ROOT = Path(__file__).resolve().parent.parent


def cpu_counters() -> tuple[int, int]:
    """(total, steal) jiffies of all CPUs, or (0, 0) where /proc/stat is missing."""
    try:
        fields = Path("/proc/stat").read_text().splitlines()[0].split()[1:]
    except OSError:
        return 0, 0
    values = [int(v) for v in fields]
    return sum(values), values[7] if len(values) > 7 else 0


def calibration() -> float:
    """Seconds for a fixed pure-Python loop (about 0.25 s on an unloaded core)."""
    start = time.perf_counter()
    total = 0
    for i in range(1_000_000):
        total += i * i
    return time.perf_counter() - start


def floor_run(scenario: Any) -> tuple[float, Any]:
    """Law (15)'s scenario with no layers: ``(wall s, final q)`` (a floor, not a simulator).

    Each step: ``computeJointJacobians`` and the frames' placements; the laser frame's planar
    pose, the compiled scan and readings; the camera's pose and the compiled projection; the
    camera's LOCAL Jacobian's rows, ``C L J`` and ``C (s - s*)`` (numpy); law (15)'s compiled
    call; the clip; the log's row; the integration.
    """
    sim = scenario.simulator()
    robot, sensors, law = sim.robot, sim.sensors, sim.controller
    laser, camera = sensors.laser, sensors.camera
    if law.name != "law15" or laser is None or camera is None or sim.params.bounds is None:
        raise SystemExit("--floor: law (15), a camera, a laser and bounds (paper_method2.yaml)")
    p, params = sim.params, law.params
    model, data = robot.model, robot.data
    scanner, extractor = laser.scanner, laser.extractor
    laser_frame, camera_frame = robot.frame_id(laser.frame), robot.frame_id(camera.frame)
    point = laser.references[laser.reference_name(law.distance_reference)]
    px, py = point.tolist()
    rx, ry, cos_yaw, sin_yaw = extractor.frames(point)
    circles, floor, *_ = scanner._inputs(0.0, 0.0, 0.0, sensors._seen)
    none, count = np.zeros(0), len(scanner.angles)
    interaction = law.interaction
    CL, C, s_star = interaction.CL_star, interaction.C, interaction.s_star
    take = law.shape.camera_jacobian  # rows 0, 2, 4 of the LOCAL Jacobian over the inputs
    q5, q5_star = law.shape._iq5, math.radians(params.q5_star_deg)
    upper, lower = p.bounds.limits, -p.bounds.limits
    row = np.empty(len(sim.columns))
    q = robot.prepare(np.array(scenario.q0, dtype=np.float64))
    points = len(camera.points)
    rest = (math.nan,) * (len(row) - (1 + len(q) + 2 * 4 + 5 + 3 * points))
    start = time.perf_counter()
    for k in range(p.steps):
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        (c, _, _, x), (s, _, _, y), _, _ = data.oMf[laser_frame].homogeneous.tolist()
        x, y, yaw = laser._scanner_pose(x, y, math.atan2(s, c))
        readings = sensor_kernels.scan_readings(
            count, circles, floor, x, y, yaw, scanner._first, scanner._step, scanner._last,
            scanner.full_circle, scanner._directions, scanner.min_range, scanner.max_range, none,
            none, 0.0, none, 0.0, none, rx, ry, extractor.window, False, extractor.min_echoes,
            SPIKE_GAP, MISSING_BEAMS, cos_yaw, sin_yaw, px, py, math.inf,
        )  # fmt: skip
        features, depths = np.empty(2 * points), np.empty(points)
        sensor_kernels.project(
            data.oMf[camera_frame].homogeneous, camera.points, camera.intrinsics.bounds, 1e-9,
            features, depths, np.empty(points, dtype=np.bool_),
        )  # fmt: skip
        CLJ = CL @ take(q)
        e = C @ (features - s_star)
        J_d, J_mu, J_T, e_prime, qdot = (np.empty(4), np.empty(4), np.empty((4, 4)),
                                         np.empty(4), np.empty(4))  # fmt: skip
        seen = len(readings) > 0
        d, alpha, side = readings[0, [0, 5, 6]].tolist() if seen else (math.inf, 0.0, 0.0)
        det, mu, e_av = law_kernels.law15(
            CLJ, e, q[q5] - q5_star, seen, True, alpha, side, px, py, d, params.d0,
            params.d_plus, params.d0, params.lam, J_d, J_mu, J_T, e_prime, qdot,
        )  # fmt: skip
        applied = np.minimum(np.maximum(qdot, lower), upper)
        row[:] = [k * p.dt, *q.tolist(), *applied.tolist(), *qdot.tolist(), d, alpha, mu, e_av,
                  det, *features.tolist(), *depths.tolist(), *rest]  # fmt: skip
        q = robot.advance(q, applied, p.dt)
    return time.perf_counter() - start, q


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=5, help="number of runs")
    parser.add_argument("--config", type=Path, default=ROOT / "configs" / "paper_method2.yaml")
    parser.add_argument("--floor", action="store_true", help="time the step with no layers too")
    args = parser.parse_args()

    config = load_scenario(args.config)
    scenario = build_scenario(config, args.config.parent, args.config)
    steps = scenario.params.steps
    print(
        f"{config.name}: {scenario.params.duration:g} s at {1 / scenario.params.dt:g} Hz "
        f"= {steps} steps, law {config.controller.law}"
    )
    floor = "floor us/step" if args.floor else ""
    print(f"{'run':>4}{'wall s':>9}{'us/step':>10}{'calibration s':>15}{'steal %':>9}{floor:>15}")
    walls, floors = [], []
    for k in range(args.repeat):
        reference = calibration()
        total0, steal0 = cpu_counters()
        result = scenario.simulator().run(scenario.q0)
        total1, steal1 = cpu_counters()
        steal = 100.0 * (steal1 - steal0) / max(total1 - total0, 1)
        walls.append(result.wall_time)
        beside = ""
        if args.floor:
            wall, final = floor_run(scenario)
            if not np.array_equal(final, result.final_q):
                raise SystemExit(
                    "--floor: the floor's run did not end where the simulator's did (a scenario "
                    "with noise, faults, latency or a filter has steps the floor does not take)"
                )
            floors.append(wall)
            beside = f"{1e6 * wall / steps:>15.0f}"
        print(f"{k + 1:>4}{result.wall_time:>9.2f}{1e6 * result.wall_time / steps:>10.0f}"
              f"{reference:>15.3f}{steal:>9.1f}{beside}")  # fmt: skip
    median = statistics.median(walls)
    print(f"median {median:.2f} s ({1e6 * median / steps:.0f} us/step); best {min(walls):.2f} s")
    if floors:
        at = statistics.median(floors)
        print(
            f"floor (no layers, the same final configuration to the bit): median "
            f"{1e6 * at / steps:.0f} us/step; the step over the floor {median / at:.2f}"
        )


if __name__ == "__main__":
    main()
