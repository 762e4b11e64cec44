"""Peak memory of a run against its length: 120 s and 30 min of the method-2 scene.

Run: ``.venv/bin/python benchmarks/bench_memory.py [--durations 120 1800] [--config PATH]``.

Each run is its own process (so that one's peak is not the other's): the scenario with its
duration changed, simulated, summarised and its log written as CSV, as ``servoqp run`` does
without figures. Prints each process's peak resident memory (``ru_maxrss``), the log's size
(rows x columns x 8 bytes) and the wall time. The log holds one block of rows in memory and
spills the others to a file as the run goes, so the two peaks should be close whatever the
durations (docs/architecture.md, "Memory of a run").
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

CHILD = """
import json, resource, sys, tempfile, time
from pathlib import Path
from servoqp.config.loader import load_scenario
from servoqp.runs.runner import write_log
from servoqp.sim.scenario import build_scenario
from servoqp.sim.summary import summarise
config = load_scenario(Path(sys.argv[1]))
simulation = config.simulation.model_copy(update={"duration": float(sys.argv[2])})
config = config.model_copy(update={"simulation": simulation})
scenario = build_scenario(config, Path(sys.argv[1]).parent)
start = time.perf_counter()
result = scenario.simulator().run(scenario.q0)
summarise(scenario, result)
with tempfile.TemporaryDirectory() as out:
    write_log(result, Path(out) / "log.csv")
wall = time.perf_counter() - start
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
size = len(result.log) * len(result.log.columns) * 8 / 2**20
print(json.dumps({"peak_mib": peak, "log_mib": size,
                  "rows": len(result.log), "wall_s": wall}))
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--durations", type=float, nargs="+", default=[120.0, 1800.0])
    parser.add_argument("--config", type=Path, default=ROOT / "configs" / "paper_method2.yaml")
    args = parser.parse_args()
    print(f"{'duration s':>10}{'rows':>10}{'log MiB':>10}{'peak RSS MiB':>14}{'wall s':>9}")
    for duration in args.durations:
        output = subprocess.run(
            [sys.executable, "-c", CHILD, str(args.config), str(duration)],
            capture_output=True, text=True, check=True,
        ).stdout  # fmt: skip
        found = json.loads(output.strip().splitlines()[-1])
        print(
            f"{duration:>10.0f}{found['rows']:>10}{found['log_mib']:>10.1f}"
            f"{found['peak_mib']:>14.1f}{found['wall_s']:>9.1f}"
        )


if __name__ == "__main__":
    main()
