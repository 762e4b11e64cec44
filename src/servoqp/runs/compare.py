"""Several scenarios side by side: a table (Markdown and CSV) and overlaid figures.

``servoqp compare A.yaml B.yaml ... --out DIR`` writes, atomically (into a staging directory
renamed at the end, so that a failed comparison leaves nothing that looks complete):

- ``compare.md`` and ``compare.csv``: one row per scenario, the metrics of its ``summary.json``;
- ``figures/``: for the paper's robot the feature error, the distance to the obstacles, the
  commanded ``v`` and ``omega``, and the paths of the base; for any robot each task's error;
  overlaid;
- ``runs/<label>/``: each run's own outputs (``summary.json``, ``log.csv``).

The scenarios compared are all of the paper's robot, or all of any robot.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from servoqp.exceptions import ConfigError
from servoqp.sim.kinematic import KinematicResult, RobotScenario
from servoqp.runs.runner import (
    OUTPUT_MARKER,
    RunOutput,
    _prepare,
    run_robot_scenario,
    run_scenario,
    staged_directory,
)
from servoqp.sim.scenario import Scenario

COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("status", "status", "s"),
    ("min_distance_true", "min d (true), m", ".3f"),
    ("min_clearance", "min clearance, m", ".3f"),
    ("final_feature_error", "final ||s - s*||", ".2e"),
    ("max_abs_v_cmd", "max |v| cmd, m/s", ".3f"),
    ("max_abs_omega_cmd", "max |omega| cmd, rad/s", ".3f"),
    ("saturated_fraction", "saturated, fraction of steps", ".3f"),
    ("min_abs_det_JT", "min |det J_T|", ".3g"),
    ("target_always_visible", "target always in view", "s"),
)
"""Metric key, column title (with unit), format."""

ROBOT_COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("status", "status", "s"),
    ("min_joint_limit_margin", "min joint-limit margin, rad or m", ".3f"),
    ("max_velocity_ratio", "max |qdot| / URDF limit", ".3f"),
    ("wall_time_s", "wall time, s", ".2f"),
)
"""The columns of a comparison of any robot, before each task's final ``||e||``."""


@dataclass(frozen=True)
class Comparison:
    """A finished comparison.

    Attributes:
        labels: One label per scenario (its name, made unique).
        outputs: Each scenario's run: a :class:`RunOutput` (paper's robot), or the result and
            the summary (any robot).
        directory: Where the outputs were written.
    """

    labels: list[str]
    outputs: list[Any]
    directory: Path


def _labels(scenarios: Sequence[Scenario | RobotScenario]) -> list[str]:
    labels: list[str] = []
    for scenario in scenarios:
        name, k = scenario.config.name, 2
        label = name
        while label in labels:
            label, k = f"{name}-{k}", k + 1
        labels.append(label)
    return labels


def _cell(value: Any, fmt: str) -> str:
    if value is None:
        return "n/a"
    if fmt == "s":
        return str(value)
    return format(value, fmt)


def _write_table(
    staging: Path, rows: list[dict[str, Any]], columns: Sequence[tuple[str, str, str]]
) -> None:
    """``compare.csv`` (raw values) and ``compare.md`` (formatted) of ``rows``."""
    with (staging / "compare.csv").open("w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    head = ["scenario", "law", *(title.replace("|", "\\|") for _, title, _ in columns)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in rows:
        cells = [row["scenario"], f"`{row['law']}`"]
        cells += [_cell(row[key], fmt) for key, _, fmt in columns]
        lines.append("| " + " | ".join(cells) + " |")
    (staging / "compare.md").write_text("\n".join(lines) + "\n", encoding="utf-8")


def compare_scenarios(
    scenarios: Sequence[Scenario], out: Path, *, figures: bool = True, progress: bool = False
) -> Comparison:
    """Run every scenario and write the comparison into ``out`` (replacing an earlier one).

    Raises:
        ConfigError: if ``out`` holds something other than a servoqp comparison.
    """
    _prepare(out)
    labels = _labels(scenarios)
    with staged_directory(out) as staging:
        outputs = [
            run_scenario(s, staging / "runs" / label, progress=progress, figures=False)
            for s, label in zip(scenarios, labels, strict=True)
        ]
        rows = [
            {"scenario": label, "law": s.config.controller.law}
            | {key: o.summary["metrics"].get(key) for key, _, _ in COLUMNS}
            for label, s, o in zip(labels, scenarios, outputs, strict=True)
        ]
        _write_table(staging, rows, COLUMNS)
        if figures:
            _overlay(labels, scenarios, outputs, staging / "figures")
        (staging / OUTPUT_MARKER).write_text(json.dumps({"compared": labels}), encoding="utf-8")
    final = [
        RunOutput(o.result, o.summary, out / "runs" / label, [])
        for o, label in zip(outputs, labels, strict=True)
    ]
    return Comparison(labels, final, out)


def compare_robot_scenarios(
    scenarios: Sequence[RobotScenario],
    out: Path,
    *,
    figures: bool = True,
    progress: bool = False,
) -> Comparison:
    """Run scenarios of any robot (e.g. one task set, weighted and prioritised) side by side.

    The table has, beside the status, limits and wall time, each task's final ``||e||`` by its
    label (``n/a`` where a run has no such task).
    """
    _prepare(out)
    labels = _labels(scenarios)
    with staged_directory(out) as staging:
        runs = [
            run_robot_scenario(s, staging / "runs" / label, progress=progress, figures=False)
            for s, label in zip(scenarios, labels, strict=True)
        ]
        tasks: list[str] = []
        for scenario in scenarios:
            tasks += [t for t in scenario.task_labels if t not in tasks]
        columns = [*ROBOT_COLUMNS, *((f"e_{t}", f"final ||e|| {t}", ".2e") for t in tasks)]
        rows = []
        for label, scenario, (_, summary) in zip(labels, scenarios, runs, strict=True):
            metrics = summary["metrics"]
            row = {"scenario": label, "law": f"qp, {scenario.controller.mode}"}
            row |= {key: metrics.get(key) for key, _, _ in ROBOT_COLUMNS}
            row |= {f"e_{t}": metrics["final_task_errors"].get(t) for t in tasks}
            rows.append(row)
        _write_table(staging, rows, columns)
        if figures:
            _overlay_errors(labels, [result for result, _ in runs], staging / "figures")
        (staging / OUTPUT_MARKER).write_text(json.dumps({"compared": labels}), encoding="utf-8")
    return Comparison(labels, runs, out)


def compare_any(
    scenarios: Sequence[Scenario | RobotScenario],
    out: Path,
    *,
    figures: bool = True,
    progress: bool = False,
) -> Comparison:
    """:func:`compare_scenarios` or :func:`compare_robot_scenarios`, by the scenarios' kind.

    Raises:
        ConfigError: for a mix of the paper's robot and other robots.
    """
    robots = [s for s in scenarios if isinstance(s, RobotScenario)]
    papers = [s for s in scenarios if isinstance(s, Scenario)]
    if robots and papers:
        raise ConfigError(
            "compare: the scenarios must all be of the paper's robot or all of other robots "
            f"(here {len(papers)} and {len(robots)}): their tables have different columns."
        )
    if robots:
        return compare_robot_scenarios(robots, out, figures=figures, progress=progress)
    return compare_scenarios(papers, out, figures=figures, progress=progress)


def _overlay_errors(
    labels: Sequence[str], results: Sequence[KinematicResult], directory: Path
) -> None:
    """One figure per task: its ``||e||`` in every run (log scale)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    directory.mkdir(parents=True)
    tasks: list[str] = []
    for result in results:
        tasks += [t for t in result.errors if t not in tasks]
    for task in tasks:
        fig, ax = plt.subplots(figsize=(7, 3.5))
        for label, result in zip(labels, results, strict=True):
            if task in result.errors:
                ax.semilogy(result.t, result.errors[task].clip(1e-12), label=label)
        ax.set_xlabel("t, s")
        ax.set_ylabel(f"||e|| {task}")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(directory / f"error_{task}.png", dpi=110)
        plt.close(fig)


def _overlay(
    labels: Sequence[str],
    scenarios: Sequence[Scenario],
    outputs: Sequence[RunOutput],
    directory: Path,
) -> None:
    """Four figures, every run on each."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from servoqp.viz.figures import draw_obstacles

    directory.mkdir(parents=True)
    panels = (
        ("feature_error", "||s - s*||", "feature_error.png"),
        ("d_true_O0", "distance from O0 to the closest obstacle, m", "distance.png"),
        ("v_cmd", "commanded v, m/s", "v_cmd.png"),
        ("omega_cmd", "commanded omega, rad/s", "omega_cmd.png"),
    )
    for column, ylabel, name in panels:
        fig, ax = plt.subplots(figsize=(7, 3.5))
        for label, output in zip(labels, outputs, strict=True):
            log = output.result.log
            ax.plot(log["t"], log[column], label=label)
        ax.set_xlabel("t, s")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(directory / name, dpi=110)
        plt.close(fig)
    fig, ax = plt.subplots(figsize=(7, 4))
    for label, output in zip(labels, outputs, strict=True):
        log = output.result.log
        ax.plot(log["x"], log["y"], label=label)
    draw_obstacles(ax, scenarios[0].scene.obstacles)
    ax.set_aspect("equal")
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    ax.set_title("base paths (obstacles of the first scenario)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(directory / "paths.png", dpi=110)
    plt.close(fig)
