"""Run every section-6 scenario and the variants the report compares; write figures and metrics.

Run: ``.venv/bin/python scripts/reproduce_paper.py [--out docs/figures]``. For each run it writes
``OUT/<run>/*.png`` and one line of ``OUT/metrics.json``, and prints a Markdown table of the
metrics that ``docs/reproduction.md`` quotes.
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from servoqp.config.loader import load_scenario
from servoqp.config.schema import CameraConfig
from servoqp.runs.runner import run_scenario
from servoqp.sim.scenario import build_scenario

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = ROOT / "configs"


def _current(file: str) -> dict[str, Any]:
    """The update giving a scenario's camera the current interaction matrix ``L_red(s, Z)``."""
    sensors = load_scenario(CONFIGS / f"{file}.yaml").sensors
    camera = CameraConfig(interaction="current")
    return {"sensors": sensors.model_copy(update={"camera": camera})}


def variants() -> list[tuple[str, str, dict[str, Any]]]:
    """(run name, scenario file, updates of the config)."""
    method1 = load_scenario(CONFIGS / "paper_method1.yaml")
    return [
        ("paper_method1", "paper_method1", {}),
        ("method1_current", "paper_method1", _current("paper_method1")),
        (
            "method1_printed_bars",
            "paper_method1",
            {
                "controller": method1.controller.model_copy(
                    update={"phi_bar": "printed", "alpha_bar": "printed"}
                )
            },
        ),
        ("paper_method2", "paper_method2", {}),
        ("paper_method2_mirror", "paper_method2_mirror", {}),
        ("method2_current", "paper_method2", _current("paper_method2")),
        (
            "method2_current_unbounded",
            "paper_method2",
            {**_current("paper_method2"), "bounds": {}},
        ),
        ("paper_law16", "paper_law16", {}),
    ]


COLUMNS = (
    ("status", "status", "{}"),
    ("min d (m)", "min_distance", "{:.3f}"),
    ("min clearance (m)", "min_clearance", "{:.3f}"),
    ("final ||s-s*||", "final_feature_error", "{:.1e}"),
    ("max |v| cmd", "max_abs_v_cmd", "{:.3f}"),
    ("max |omega| cmd", "max_abs_omega_cmd", "{:.3f}"),
    ("max |q1dot| cmd", "max_abs_q1dot_cmd", "{:.3f}"),
    ("max |q5dot| cmd", "max_abs_q5dot_cmd", "{:.3f}"),
    ("saturated", "saturated_fraction", "{:.1%}"),
    ("max mu", "max_mu", "{:.3f}"),
    ("min |det J_T|", "min_abs_det_JT", "{:.4f}"),
    ("target in view", "target_always_visible", "{}"),
)


def camera_track(scenario: Any, log: Any) -> np.ndarray:
    """Camera positions (world plane) at every logged state."""
    states = log.block(scenario.robot.configuration_names)
    return np.array([scenario.shape.camera_pose(q)[:2, 3] for q in states])


def claims(runs: dict[str, Any]) -> list[str]:
    """Each statement of section 6, with the value measured on the runs."""
    lines = []
    scenario, output = runs["paper_method1"]
    log = output.result.log
    phases = np.array(log.phases())
    d, mu, t = log["d"], log["mu"], log["t"]
    outside = np.isfinite(d) & (d > 3.0)
    lines.append(
        f"M1 mu = 0 while d > d0: max mu there = {np.nanmax(np.where(outside, mu, 0.0)):.3g}"
    )
    before = np.isin(phases, ["visual"]) & (t < t[np.argmax(mu > 0)])
    avoid = np.isin(phases, ["blend", "avoidance"])
    lines.append(
        f"M1 features centred: max |e1| before the obstacle {np.nanmax(np.abs(log['e_pan'][before])):.4f},"
        f" during the avoidance {np.nanmax(np.abs(log['e_pan'][avoid])):.4f} (normalised units)"
    )
    k3 = int(np.argmax(t > 3.0))
    lines.append(
        f"M1 heading at t = 3 s: {math.degrees(log['theta'][k3]):.1f} deg (45 deg at the start)"
    )
    k = int(np.nanargmin(d))
    lines.append(
        f"M1 v on xi_-: min d = {d[k]:.3f} m at t = {t[k]:.2f} s, v there = {log['v'][k]:.4f} m/s"
    )
    near = np.isfinite(d) & (np.abs(d - 2.0) < 0.1)
    lines.append(
        f"M1 follows xi_-: {near.sum() * scenario.params.dt:.1f} s within 0.1 m of d- = 2 m"
    )
    end = int(np.flatnonzero(avoid)[-1])
    lines.append(
        f"M1 avoidance ends at t = {t[end]:.2f} s with q1 = {math.degrees(log['q1'][end]):.2f} deg,"
        f" alpha = {math.degrees(log['alpha'][end]):.1f} deg, d = {d[end]:.2f} m"
    )
    final = int(np.argmax(phases == "final"))
    lines.append(
        f"M1 switch to task (2) at t = {t[final]:.2f} s; final ||s - s*|| = {log['feature_error'][-1]:.2e}"
    )
    lines.append(
        "M1 velocities: max v {:.3f}, max |omega| {:.3f}, max |q1dot| {:.3f} (commanded)".format(
            np.max(log["v_cmd"]),
            np.max(np.abs(log["omega_cmd"])),
            np.max(np.abs(log["q1dot_cmd"])),
        )
    )

    scenario, output = runs["paper_method2"]
    log = output.result.log
    mu, t = log["mu"], log["t"]
    first = int(np.argmax(mu > 0))
    lines.append(
        f"M2 mu = 0 and q5dot = 0 until t = {t[first]:.2f} s: max |q5dot| before = "
        f"{np.max(np.abs(log['q5dot_cmd'][:first])):.1e}, max |q5 - q5*| = {np.max(np.abs(log['q5'][:first])):.1e}"
    )
    lines.append(
        f"M2 mu rises to {np.nanmax(mu):.3f}; min d after entering xi_+ = {np.nanmin(log['d'][first:]):.4f} m"
    )
    lines.append(
        f"M2 det(J_T) in [{np.nanmin(log['det_JT']):.3f}, {np.nanmax(log['det_JT']):.3f}]"
        f" (-Dx = {-scenario.shape.parameters.Dx:.3f} when mu = 0)"
    )
    free_scenario, free_output = runs["method2_no_obstacle"]
    with_obstacle = camera_track(scenario, log)
    without = camera_track(free_scenario, free_output.result.log)
    lines.append(
        f"M2 arm compensates: base leaves y = 7 m by up to {np.max(np.abs(log['y'] - 7.0)):.3f} m; the camera's"
        f" path differs from the obstacle-free run by at most {np.max(np.linalg.norm(with_obstacle - without, axis=1)):.1e} m"
    )
    norm = np.linalg.norm(np.column_stack([log[f"e{i}"] for i in range(3)]), axis=1)
    for seconds in (10.0, 60.0, 110.0):
        j = round(seconds / scenario.params.dt)
        rate = -math.log(norm[j] / norm[j - 500]) / 5.0
        lines.append(
            f"M2 decay rate of ||e|| around t = {seconds - 2.5:.1f} s: {rate:.4f} 1/s (lambda = 0.1)"
        )

    mirror = runs["paper_method2_mirror"][1].summary["metrics"]
    lines.append(
        f"M2 mirror: min |det J_T| {mirror['min_abs_det_JT']:.1e}, commanded |omega| up to"
        f" {mirror['max_abs_omega_cmd']:.1f} rad/s, |q1dot| up to {mirror['max_abs_q1dot_cmd']:.1f} rad/s"
    )

    scenario, output = runs["paper_law16"]
    log = output.result.log
    blend = log["mu"] > 0.05
    start = int(np.argmax(blend))
    approach = (log["t"] > 5.0) & (log["t"] < log["t"][start])
    lines.append(
        f"(16): min d = {np.nanmin(log['d']):.3f} m (d- = 0.5, d0 = 0.6), max mu {np.nanmax(log['mu']):.3f};"
        f" mean v {np.mean(log['v'][approach]):.4f} m/s on the approach, {np.mean(log['v'][blend]):.4f} m/s"
        f" while mu > 0.05 ({blend.sum() * scenario.params.dt:.1f} s), min v there {np.min(log['v'][blend]):.4f} m/s"
    )
    track = camera_track(scenario, log)
    lines.append(
        f"(16): the camera leaves y = 7.04 m by up to {np.max(np.abs(track[:, 1] - 7.04)):.3f} m"
    )
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "figures")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    rows: dict[str, Any] = {}
    runs: dict[str, Any] = {}
    for name, file, updates in variants():
        path = CONFIGS / f"{file}.yaml"
        config = load_scenario(path)
        config = config.model_copy(update={"name": name, **updates})
        scenario = build_scenario(config, path.parent, path)
        with tempfile.TemporaryDirectory() as tmp:
            output = run_scenario(scenario, Path(tmp) / name)
            target = args.out / name
            if target.exists():
                shutil.rmtree(target)
            shutil.copytree(Path(tmp) / name / "figures", target)
        rows[name] = output.summary["metrics"]
        runs[name] = (scenario, output)
        print(f"{name}: {output.summary['metrics']['status']}")
    free = load_scenario(CONFIGS / "paper_method2.yaml")
    free = free.model_copy(
        update={
            "name": "method2_no_obstacle",
            "scene": free.scene.model_copy(update={"obstacles": []}),
        }
    )
    free_scenario = build_scenario(free, CONFIGS, CONFIGS / "paper_method2.yaml")
    runs["method2_no_obstacle"] = (free_scenario, run_scenario(free_scenario))
    (args.out / "metrics.json").write_text(json.dumps(rows, indent=2))
    print()
    print("| run | " + " | ".join(label for label, _, _ in COLUMNS) + " |")
    print("|---" * (len(COLUMNS) + 1) + "|")
    for name, metrics in rows.items():
        cells = []
        for _, key, fmt in COLUMNS:
            value = metrics.get(key)
            cells.append("n/a" if value is None else fmt.format(value))
        print(f"| {name} | " + " | ".join(cells) + " |")
    print()
    for line in claims(runs):
        print(f"- {line}")


if __name__ == "__main__":
    main()
