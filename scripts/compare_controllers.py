"""The controllers of servoqp side by side on the paper's method-2 scenes.

Run: ``.venv/bin/python scripts/compare_controllers.py [--out runs/controllers]``. For each scene
(``paper_method2.yaml``, its mirror ``paper_method2_mirror.yaml``) it runs the same robot, sensors,
start and bounds under each controller, writes ``OUT/<scene>/`` (``servoqp compare``'s outputs)
and prints the Markdown tables the README quotes.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import yaml

from servoqp.config.loader import scenario_from_mapping
from servoqp.runs.compare import compare_scenarios
from servoqp.sim.scenario import Scenario, build_scenario

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = ROOT / "configs"
SCENES = ("paper_method2", "paper_method2_mirror")

CONTROLLERS: dict[str, dict[str, Any]] = {
    "law15": {"law": "law15", "lambda": 0.1, "d0": 0.6, "d_plus": 0.7},
    "paper15-qp": {"law": "paper15-qp", "lambda": 0.1, "d0": 0.6, "d_plus": 0.7},
    "law16": {"law": "law16", "lambda_vs": 0.1, "lambda_av": 1.0, "d0": 0.6, "d_minus": 0.5},
    "paper16-qp": {"law": "paper16-qp", "lambda_vs": 0.1, "lambda_av": 1.0, "d0": 0.6,
                   "d_minus": 0.5},
    "hqp": {"law": "hqp", "lambda": 0.1, "d_influence": 0.7, "d_security": 0.6},
    "hqp + field of view": {"law": "hqp", "lambda": 0.1, "d_influence": 0.7, "d_security": 0.6,
                            "field_of_view_margin_px": 20.0},
    "qp (law 15 as tasks)": {"law": "qp", "mode": "weighted", "damping": 0.0, "tasks": [
        {"type": "blend", "gain": 0.1, "d_start": 0.7, "d_end": 0.6,
         "a": {"type": "stack", "tasks": [{"type": "visual_points"},
                                          {"type": "joint", "joint": "q5", "target_deg": 0.0}]},
         "b": {"type": "stack", "tasks": [{"type": "visual_points"},
                                          {"type": "distance", "d0": 0.6}]}}]},
    "qp (hqp as tasks)": {"law": "qp", "mode": "hierarchy", "tasks": [
        {"type": "visual_points", "priority": 0, "gain": 0.1},
        {"type": "joint", "joint": "q5", "target_deg": 0.0, "priority": 1, "gain": 0.5}],
        "constraints": [{"type": "velocity_bounds"}, {"type": "joint_limits", "gain": 1.0},
                        {"type": "obstacle_damper", "d_influence": 0.7, "d_security": 0.6,
                         "xi": 0.05}]},
}  # fmt: skip
"""Each controller, with the paper's gains and envelopes (section 6) where it has them; the last
two are law (15) and the hqp mode written as task stacks (``law: qp``)."""


def variants(scene: str) -> list[Scenario]:
    """The scene under every controller."""
    base = yaml.safe_load((CONFIGS / f"{scene}.yaml").read_text(encoding="utf-8"))
    built = []
    for label, controller in CONTROLLERS.items():
        data = dict(base, name=label, controller=controller)
        built.append(build_scenario(scenario_from_mapping(data, label), CONFIGS))
    return built


def main() -> None:
    """Run and print."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "runs" / "controllers")
    args = parser.parse_args()
    for scene in SCENES:
        compare_scenarios(variants(scene), args.out / scene, progress=True)
        print(f"\n### {scene}\n")
        print((args.out / scene / "compare.md").read_text(encoding="utf-8"))


if __name__ == "__main__":
    main()
