"""Several scenarios side by side: a table (Markdown and CSV) and overlaid figures.

``servoqp compare A.yaml B.yaml ... --out DIR`` writes, atomically (into a staging directory
renamed at the end, so that a failed comparison leaves nothing that looks complete):

- ``compare.md`` and ``compare.csv``: one row per scenario, the metrics of its ``summary.json``;
- ``figures/``: the feature error, the distance to the obstacles, the commanded ``v`` and
  ``omega``, and the paths of the base, overlaid;
- ``runs/<label>/``: each run's own outputs (``summary.json``, ``log.csv``).
"""

from __future__ import annotations

import csv
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from servoqp.sim.runner import OUTPUT_MARKER, RunOutput, _prepare, run_scenario, staged_directory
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
        with (staging / "compare.csv").open("w", newline="", encoding="utf-8") as handle:
            writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
        head = ["scenario", "law", *(title.replace("|", "\\|") for _, title, _ in COLUMNS)]
        lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for row in rows:
            cells = [row["scenario"], f"`{row['law']}`"]
            cells += [_cell(row[key], fmt) for key, _, fmt in COLUMNS]
            lines.append("| " + " | ".join(cells) + " |")
        (staging / "compare.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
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
