"""Several scenarios side by side, of any robots: a table (Markdown and CSV) and overlaid figures.

``servoqp compare A.yaml B.yaml ... --out DIR`` writes, atomically (into a staging directory
renamed at the end, so that a failed comparison leaves nothing that looks complete):

- ``compare.md`` and ``compare.csv``: one row per scenario, the metrics of its ``summary.json``
  (the CSV every metric of :data:`COLUMNS`, the Markdown those some run has);
- ``figures/``: the feature error, the distance to the obstacles, the commanded ``v`` and
  ``omega`` and the paths of the base, of the runs that have them; each task's error in the
  runs that have the task; overlaid;
- ``runs/<label>/``: each run's own outputs (``summary.json``, ``log.csv``).

The paper's robot and any other robot can be compared in one table: a column a run does not
have (a feature error without the paper's target, a clearance without a footprint) reads
``n/a``.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from servoqp.runs.runner import OUTPUT_MARKER, RunOutput, _prepare, run_scenario, staged_directory
from servoqp.sim.scenario import Scenario
from servoqp.sim.summary import distance_reference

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
    ("min_joint_limit_margin", "min joint-limit margin, rad or m", ".3f"),
    ("max_velocity_ratio", "max |u| / URDF limit", ".3f"),
)
"""Metric key, column title (with unit), format."""


@dataclass(frozen=True)
class Comparison:
    """A finished comparison.

    Attributes:
        labels: One label per scenario (its name, made unique).
        outputs: Each scenario's run.
        directory: Where the outputs were written.
    """

    labels: list[str]
    outputs: list[RunOutput]
    directory: Path


def _labels(scenarios: Sequence[Scenario]) -> list[str]:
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


def _law(scenario: Scenario) -> str:
    """The law's name; a task stack of the scenario's (``law: qp``) with its mode."""
    law = scenario.config.controller.law
    mode = getattr(scenario.controller, "mode", None)
    return f"{law}, {mode}" if law == "qp" and mode is not None else law


def _write_table(
    staging: Path, rows: list[dict[str, Any]], columns: Sequence[tuple[str, str, str]]
) -> None:
    """``compare.csv`` (raw values, every column) and ``compare.md`` (those some row has)."""
    with (staging / "compare.csv").open("w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    shown = [c for c in columns if any(row[c[0]] is not None for row in rows)]
    head = ["scenario", "law", *(title.replace("|", "\\|") for _, title, _ in shown)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in rows:
        cells = [row["scenario"], f"`{row['law']}`"]
        cells += [_cell(row[key], fmt) for key, _, fmt in shown]
        lines.append("| " + " | ".join(cells) + " |")
    (staging / "compare.md").write_text("\n".join(lines) + "\n", encoding="utf-8")


def compare_scenarios(
    scenarios: Sequence[Scenario], out: Path, *, figures: bool = True, progress: bool = False
) -> Comparison:
    """Run every scenario and write the comparison into ``out`` (replacing an earlier one).

    Where every run is a task stack, the table also has each task's final ``||e||`` by its
    label (``n/a`` where a run has no such task).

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
        tasks: list[str] = []
        if all(s.task_labels for s in scenarios):
            for scenario in scenarios:
                tasks += [t for t in scenario.task_labels if t not in tasks]
        columns = [*COLUMNS, *((f"e_{t}", f"final ||e|| {t}", ".2e") for t in tasks)]
        rows = []
        for label, scenario, output in zip(labels, scenarios, outputs, strict=True):
            metrics = output.summary["metrics"]
            row = {"scenario": label, "law": _law(scenario)}
            row |= {key: metrics.get(key) for key, _, _ in COLUMNS}
            row |= {f"e_{t}": metrics.get("final_task_errors", {}).get(t) for t in tasks}
            row["wall_time_s"] = metrics["wall_time_s"]
            rows.append(row)
        _write_table(staging, rows, columns)
        if figures:
            _overlay(labels, scenarios, outputs, staging / "figures")
        (staging / OUTPUT_MARKER).write_text(json.dumps({"compared": labels}), encoding="utf-8")
    final = [
        RunOutput(o.result, o.summary, out / "runs" / label, [])
        for o, label in zip(outputs, labels, strict=True)
    ]
    return Comparison(labels, final, out)


def _overlay(
    labels: Sequence[str],
    scenarios: Sequence[Scenario],
    outputs: Sequence[RunOutput],
    directory: Path,
) -> None:
    """One figure per quantity some run has, every run that has it on it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from servoqp.viz import style
    from servoqp.viz.figures import draw_obstacles, offset_outline

    directory.mkdir(parents=True)
    runs = list(zip(labels, scenarios, outputs, strict=True))

    def distance(scenario: Scenario) -> str | None:
        reference = distance_reference(scenario)
        return None if reference is None else f"d_true_{reference}"

    panels: list[tuple[Any, str, str]] = [
        (lambda s: "feature_error", "||s - s*||", "feature_error.png"),
        (distance, "true distance to the closest obstacle, m", "distance.png"),
        (lambda s: "v_cmd", "commanded v, m/s", "v_cmd.png"),
        (lambda s: "omega_cmd", "commanded omega, rad/s", "omega_cmd.png"),
    ]
    tasks: list[str] = []
    for scenario in scenarios:
        tasks += [t for t in scenario.task_labels if t not in tasks]
    for task in tasks:
        panels.append((lambda s, t=task: f"e_{t}", f"||e|| {task}", f"error_{task}.png"))
    for column_of, ylabel, name in panels:
        drawn = [
            (label, output.result.log, column)
            for label, scenario, output in runs
            if (column := column_of(scenario)) is not None and column in output.result.log
        ]
        if not drawn:
            continue
        fig, ax = plt.subplots(figsize=(7, 3.5))
        for index, (label, log, column) in enumerate(drawn):
            # a line style and width each: runs whose curves coincide (a law and its QP form)
            # all show, the first one widest, underneath
            look: dict[str, Any] = {"ls": style.DASHES[index % len(style.DASHES)],
                                    "lw": max(2.6 - 0.5 * index, 1.0)}  # fmt: skip
            if name.startswith("error_"):
                ax.semilogy(log["t"], log[column].clip(1e-12), label=label, **look)
            else:
                ax.plot(log["t"], log[column], label=label, **look)
        ax.set_xlabel("t, s")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(directory / name, dpi=110)
        plt.close(fig)
    bases = [
        (label, scenario, output)
        for label, scenario, output in runs
        if scenario.robot.base_pose(scenario.q0) is not None
    ]
    if not bases:
        return
    fig, ax = plt.subplots(figsize=(7, 4))
    seen: set[bytes] = set()  # an obstacle that several scenarios share is drawn once
    for label, scenario, output in bases:
        path = [scenario.robot.base_pose(q)[:2] for q in output.result.states]
        (line,) = ax.plot([p[0] for p in path], [p[1] for p in path], label=label)
        mine = []
        for obstacle in scenario.scene.obstacles:
            outline = offset_outline(obstacle, 0.0)
            if outline.tobytes() not in seen:
                seen.add(outline.tobytes())
                mine.append(obstacle)
                ax.plot(outline[:, 0], outline[:, 1], color=line.get_color(), lw=1.8, zorder=4)
        draw_obstacles(ax, mine)
    ax.set_aspect("equal")
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    ax.set_title("base paths, and every scenario's obstacles (outlined in its colour)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    # tight: the plan is drawn at equal scale, and leaves no empty band round it
    fig.savefig(directory / "paths.png", dpi=110, bbox_inches="tight", pad_inches=0.1)
    plt.close(fig)
