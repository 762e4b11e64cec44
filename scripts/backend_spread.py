"""How far the QP backends' runs of one scene are apart.

Run: ``.venv/bin/python scripts/backend_spread.py [--scenario configs/hqp_three_obstacles.yaml]
[--duration S]``. The scenario runs once per backend (its controller's ``solver``), from the
same start; the table gives, per backend, the run's status, final ``||s - s*||``, least laser
distance, and the largest difference of its commanded inputs and of its configuration from
daqp's run, step by step (a difference grows along a closed loop: the two robots part).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from servoqp.config.loader import load_scenario
from servoqp.sim.scenario import build_scenario

ROOT = Path(__file__).resolve().parents[1]
BACKENDS = ("daqp", "proxqp", "osqp")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument(
        "--scenario", type=Path, default=ROOT / "configs" / "hqp_three_obstacles.yaml"
    )
    parser.add_argument("--duration", type=float, default=None, help="s (default: the file's)")
    args = parser.parse_args()
    config = load_scenario(args.scenario)
    if args.duration is not None:
        config = config.model_copy(
            update={"simulation": config.simulation.model_copy(update={"duration": args.duration})}
        )
    logs = {}
    for backend in BACKENDS:
        controller = config.controller.model_copy(update={"solver": backend})
        scenario = build_scenario(
            config.model_copy(update={"controller": controller}), args.scenario.parent
        )
        result = scenario.simulator().run(scenario.q0)
        logs[backend] = (result, scenario)
    reference, scenario = logs["daqp"]
    inputs = [f"{name}_cmd" for name in scenario.robot.input_names]
    states = list(scenario.robot.configuration_names)
    print(f"{args.scenario.name}: {len(reference.log)} steps")
    print(
        "| backend | status | final ||s - s*|| | min d, m | max |command - daqp's| | max |q - daqp's| |"
    )
    print("|---|---|---|---|---|---|")
    for backend, (result, _) in logs.items():
        log = result.log
        n = min(len(log), len(reference.log))
        commands = np.column_stack([log[c][:n] - reference.log[c][:n] for c in inputs])
        configurations = np.column_stack([log[c][:n] - reference.log[c][:n] for c in states])
        print(
            f"| {backend} | {result.status} | {log['feature_error'][-1]:.6e} | "
            f"{np.nanmin(log['d']):.6f} | {np.max(np.abs(commands)):.1e} | "
            f"{np.max(np.abs(configurations)):.1e} |"
        )


if __name__ == "__main__":
    main()
