"""Wall time of a whole paper scenario: 120 s simulated at 100 Hz, sensors in the loop.

Run: ``.venv/bin/python benchmarks/bench_scenario.py [--repeat N] [--config PATH]``.

Prints, for each run, the wall time of the simulation loop (not the figures) and the share of
CPU time the host took from this virtual machine (``steal``, from /proc/stat), then the median.
A calibration workload (a fixed pure-Python loop) is timed before each run in the same process,
so that a slow machine can be told from slow code.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from servoqp.config.loader import load_scenario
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=5, help="number of runs")
    parser.add_argument("--config", type=Path, default=ROOT / "configs" / "paper_method2.yaml")
    args = parser.parse_args()

    config = load_scenario(args.config)
    scenario = build_scenario(config, args.config.parent, args.config)
    steps = scenario.params.steps
    print(
        f"{config.name}: {scenario.params.duration:g} s at {1 / scenario.params.dt:g} Hz "
        f"= {steps} steps, law {config.controller.law}"
    )
    print(f"{'run':>4}{'wall s':>9}{'us/step':>10}{'calibration s':>15}{'steal %':>9}")
    walls = []
    for k in range(args.repeat):
        reference = calibration()
        total0, steal0 = cpu_counters()
        result = scenario.simulator().run(scenario.q0)
        total1, steal1 = cpu_counters()
        steal = 100.0 * (steal1 - steal0) / max(total1 - total0, 1)
        walls.append(result.wall_time)
        print(f"{k + 1:>4}{result.wall_time:>9.2f}{1e6 * result.wall_time / steps:>10.0f}"
              f"{reference:>15.3f}{steal:>9.1f}")  # fmt: skip
    median = statistics.median(walls)
    print(f"median {median:.2f} s ({1e6 * median / steps:.0f} us/step); best {min(walls):.2f} s")


if __name__ == "__main__":
    main()
