"""A campaign's report: ``report.md``, its figures and one reproducer YAML per failure.

Per controller, on the scenes with their obstacles: the success rate with its 95 % Wilson
interval, collisions, the reasons of the failures, and the distributions of the least
clearance, the time to converge and the path length; the same scenes without obstacles (the
check that the budget is enough); a gallery of the worst runs (their paths among their
obstacles); and for each failed run ``reproducers/<scene>-<controller>.yaml``, the scenario
that ``servoqp run`` replays to the same numbers.
"""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle as CirclePatch
from matplotlib.patches import Polygon as PolygonPatch
from matplotlib.ticker import MaxNLocator

from servoqp.campaigns.campaign import plan, unique, wilson
from servoqp.campaigns.runs import Job
from servoqp.campaigns.spec import CampaignSpec, dump

GALLERY = 6
"""How many of the worst runs the gallery draws."""


def _rate(rows: list[dict[str, Any]]) -> tuple[int, int, float, float, float]:
    n = len(rows)
    k = sum(int(r["success"]) for r in rows)
    low, high = wilson(k, n)
    return k, n, (k / n if n else math.nan), low, high


def _quantiles(values: list[float]) -> str:
    finite = np.array([v for v in values if math.isfinite(v)])
    if not len(finite):
        return "n/a"
    p10, p50, p90 = np.percentile(finite, [10, 50, 90])
    return f"{p50:.3g} ({p10:.3g}-{p90:.3g})"


def _dropped(dropped: list[int], kept: int, spec: CampaignSpec) -> str:
    """What the report says of the scenes dropped as impassable."""
    passage = spec.distribution.obstacles.passage
    if passage is None:
        return "Every scene drawn is kept (no passage is asked)."
    shown = ", ".join(str(i) for i in dropped[:20]) + (", ..." if len(dropped) > 20 else "")
    return (
        f"{len(dropped)} of the {kept + len(dropped)} scenes drawn were dropped as "
        f"impassable (no way for O0 keeping {passage:g} m from every obstacle)"
        + (f": {shown}." if dropped else ".")
    )


def _common_scenes(cluttered: dict[str, list[dict[str, Any]]]) -> set[int] | None:
    """The scenes every controller ran, where the controllers ran different ones (else None)."""
    ran = [{r["scene"] for r in rs} for rs in cluttered.values() if rs]
    if len(ran) < 2 or all(r == ran[0] for r in ran):
        return None
    common = set.intersection(*ran)
    return common or None


def _badness(row: dict[str, Any]) -> tuple[int, float]:
    """Failures first (collisions before all), then the least clearance."""
    order = {"collided": 0, "": 9}
    clearance = row["min_clearance"]
    return (order.get(row["reason"], 1), clearance if math.isfinite(clearance) else math.inf)


def write_report(
    spec: CampaignSpec, base_dir: Path, rows: list[dict[str, Any]], out: Path
) -> Path:
    """Write ``out/report.md``, ``out/figures/`` and ``out/reproducers/``; the report's path."""
    figures = out / "figures"
    figures.mkdir(parents=True, exist_ok=True)
    ran = len({r["scene"] for r in rows})  # the rows are of the campaign's first scenes
    runs, dropped = plan(spec, base_dir, scenes=max(1, min(ran, spec.scenes)))
    by_key = {job.key: job for job in runs}
    ran_by = {r["controller"] for r in rows}  # the controllers of the file that have rows
    names = [
        n for n in unique([*spec.controllers, *(r["controller"] for r in rows)]) if n in ran_by
    ]
    levels = list(spec.fault_levels)
    first = levels[0]
    every_level = rows
    rows = [r for r in rows if r["fault_level"] == first]  # the main table: the first level
    cluttered = {
        n: [r for r in rows if r["controller"] == n and not r["obstacle_free"]] for n in names
    }
    free = {n: [r for r in rows if r["controller"] == n and r["obstacle_free"]] for n in names}
    judged = "any link of the robot" if spec.checks_links() else "the robot's outline"
    lines = [
        f"# Campaign {spec.name}",
        "",
        spec.description.strip(),
        "",
        f"{ran} of the campaign's {spec.scenes} scenes (seed {spec.seed}) drawn on "
        f"`{spec.base}`; {len(rows)} runs in the store. {_dropped(dropped, ran, spec)}",
        "",
        f"Success: the run ends `completed` (no collision of {judged}, no "
        "failed solve), the target in view throughout, "
        f"`||s - s*|| < {spec.success.feature_error}` at the end of the budget "
        f"({spec.success.budget_s:g} s + {spec.success.budget_per_m_s:g} s per metre of "
        "target distance), not stuck, not "
        "chattering (docs/campaigns.md).",
        "",
        "| controller | success | 95 % interval | collisions | failures by reason "
        "| min clearance, m | time to converge, s | path length, m | obstacle-free success |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name in names:
        rs = cluttered[name]
        k, n, rate, low, high = _rate(rs)
        reasons = Counter(r["reason"] for r in rs if r["reason"])
        listed = ", ".join(f"{why} {count}" for why, count in reasons.most_common()) or "none"
        fk, fn, _, _, _ = _rate(free[name])
        lines.append(
            f"| {name} | {k}/{n} ({100 * rate:.1f} %) | {100 * low:.1f}-{100 * high:.1f} % | "
            f"{reasons.get('collided', 0)} | {listed} | "
            f"{_quantiles([r['min_clearance'] for r in rs])} | "
            f"{_quantiles([r['time_to_converge'] for r in rs])} | "
            f"{_quantiles([r['path_length'] for r in rs])} | "
            + (f"{fk}/{fn}" if fn else "not run")
            + " |"
        )
    lines += ["", "Distributions: median (10th-90th percentile).", ""]
    common = _common_scenes(cluttered)
    if common is not None:
        lines += [
            f"On the {len(common)} scenes every controller ran (scenes {min(common)}-"
            f"{max(common)}), side by side:",
            "",
            "| controller | success | 95 % interval | collisions |",
            "|---|---|---|---|",
        ]
        for name in names:
            rs = [r for r in cluttered[name] if r["scene"] in common]
            k, n, rate, low, high = _rate(rs)
            hits = sum(r["reason"] == "collided" for r in rs)
            lines.append(
                f"| {name} | {k}/{n} ({100 * rate:.1f} %) | {100 * low:.1f}-{100 * high:.1f} % "
                f"| {hits} |"
            )
        lines.append("")
    measured = [r for r in rows if math.isfinite(r.get("d_below_true", math.nan))]
    if measured:
        below = sum(r["d_below_true"] > 0.05 for r in measured)
        above = sum(r["d_above_true"] > 0.05 for r in measured)
        farthest = max(measured, key=lambda r: r["d_above_true"])
        lines += [
            f"The laser's `d` against the true distance from the same point: in {below} of "
            f"{len(measured)} runs it fell more than 5 cm below it at some step (an obstacle seen "
            f"closer), in {above} it rose more than 5 cm above it (seen farther: the unsafe "
            f"side), at most {farthest['d_above_true']:.3f} m (scene {farthest['scene']}, "
            f"{farthest['controller']}).",
            "",
        ]
    if len(levels) > 1:
        lines += [
            "## Success by fault level",
            "",
            "The same scenes with their obstacles under each level of `fault_levels` (the table "
            f"above: `{first}`).",
            "",
            "| controller | " + " | ".join(f"`{level}`" for level in levels) + " |",
            "|---|" + "---|" * len(levels),
        ]
        for name in names:
            cells = []
            for level in levels:
                at = [
                    r for r in every_level
                    if r["controller"] == name and r["fault_level"] == level
                    and not r["obstacle_free"]
                ]  # fmt: skip
                k, n, rate, low, high = _rate(at)
                cells.append(
                    f"{k}/{n} ({100 * rate:.0f} %, {100 * low:.0f}-{100 * high:.0f} %)"
                    if n
                    else "not run"
                )
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
        lines.append("")
    _rates_figure(names, cluttered, figures / "success.png")
    for column, label in (
        ("min_clearance", "least clearance of the robot's outline, m"),
        ("time_to_converge", "time to converge, s"),
        ("path_length", "path length of the base, m"),
    ):
        _histogram(names, cluttered, column, label, figures / f"{column}.png")
    worst = sorted((r for r in rows if not r["obstacle_free"]), key=_badness)[:GALLERY]
    if worst:
        _gallery(worst, by_key, figures / "gallery.png")
    lines += [
        "![success](figures/success.png)",
        "",
        "![least clearance](figures/min_clearance.png)",
        "![time to converge](figures/time_to_converge.png)",
        "![path length](figures/path_length.png)",
        "",
        "## The worst runs",
        "",
        "| scene | controller | reason | min clearance, m | final error | reproducer |",
        "|---|---|---|---|---|---|",
    ]
    reproducers = out / "reproducers"
    failed = [r for r in every_level if not r["success"]]
    if failed:
        reproducers.mkdir(exist_ok=True)
    for row in failed:
        job = by_key.get(_key(row))
        if job is not None:
            (reproducers / _reproducer_name(job)).write_text(reproducer(job))
    for row in worst:
        job = by_key.get(_key(row))
        link = f"[yaml](reproducers/{_reproducer_name(job)})" if job and not row["success"] else ""
        lines.append(
            f"| {row['scene']} | {row['controller']} | {row['reason'] or 'success'} | "
            f"{row['min_clearance']:.3f} | {row['final_error']:.3g} | {link} |"
        )
    if worst:
        lines += ["", "![the worst runs](figures/gallery.png)"]
    lines += [
        "",
        f"{len(failed)} failed run(s), each with its scenario in `reproducers/`: "
        "`servoqp run reproducers/<file>.yaml` replays it to the same numbers.",
        "",
    ]
    report = out / "report.md"
    report.write_text("\n".join(lines))
    return report


def _key(row: dict[str, Any]) -> tuple[int, str, int, str]:
    return (row["scene"], row["controller"], row["obstacle_free"], row["fault_level"])


def _reproducer_name(job: Job | None) -> str:
    if job is None:
        return ""
    level = "" if job.fault_level == "none" else f"-{job.fault_level}"
    suffix = "-free" if job.obstacle_free else ""
    return f"scene{job.scene:05d}-{job.controller}{level}{suffix}.yaml"


def reproducer(job: Job) -> str:
    """The YAML of a job's scenario, with where it comes from."""
    header = (
        f"# Reproducer: scene {job.scene} of the campaign, controller {job.controller}"
        f"{' (without its obstacles)' if job.obstacle_free else ''}.\n"
        "# servoqp run this-file.yaml replays the run to the same numbers.\n"
    )
    return header + dump(job.mapping)


def _rates_figure(names: list[str], rows: dict[str, list[dict[str, Any]]], path: Path) -> None:
    fig, ax = plt.subplots(figsize=(5.5, 3.2), layout="constrained")
    for i, name in enumerate(names):
        k, n, rate, low, high = _rate(rows[name])
        if not n:
            continue
        ax.bar(i, 100 * rate, color="#4C72B0")
        # the interval's ends about the rate, never below zero (round-off at 0 % and 100 %)
        below, above = max(rate - low, 0.0), max(high - rate, 0.0)
        ax.errorbar(i, 100 * rate, yerr=[[100 * below], [100 * above]], color="black",
                    capsize=4)  # fmt: skip
        ax.text(i, 2, f"{k}/{n}", ha="center", color="white")
    ax.set_xticks(range(len(names)), names)
    ax.set_ylim(0, 105)
    ax.set_ylabel("success, % (95 % interval)")
    ax.set_title("Success on the scenes with obstacles")
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _histogram(
    names: list[str], rows: dict[str, list[dict[str, Any]]], column: str, label: str, path: Path
) -> None:
    fig = _histogram_figure(names, rows, column, label)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _histogram_figure(
    names: list[str], rows: dict[str, list[dict[str, Any]]], column: str, label: str
) -> Figure:
    """The distribution of ``column`` per controller; counts of runs, whole numbers on the axis."""
    fig, ax = plt.subplots(figsize=(5.5, 3.2), layout="constrained")
    values = {n: [r[column] for r in rows[n] if math.isfinite(r[column])] for n in names}
    everything = [v for vs in values.values() for v in vs]
    if everything:
        bins = np.linspace(min(everything), max(everything) + 1e-9, 25).tolist()
        for name in names:
            if values[name]:
                ax.hist(values[name], bins=bins, histtype="step", linewidth=1.5, label=name)
        ax.legend()
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))  # a count of runs: never 2.5
    ax.set_xlabel(label)
    ax.set_ylabel("runs")
    return fig


def _gallery(worst: list[dict[str, Any]], jobs_by_key: dict[Any, Job], path: Path) -> None:
    fig = _gallery_figure(worst, jobs_by_key)
    fig.savefig(path, dpi=110, bbox_inches="tight", pad_inches=0.1)
    plt.close(fig)


def _gallery_figure(worst: list[dict[str, Any]], jobs_by_key: dict[Any, Job]) -> Figure:
    """The worst runs' paths among their obstacles, on one extent (the panels compare).

    Each panel is as tall as that extent at equal scale: no empty band above or below a scene.
    """
    drawn = []
    for row in worst:
        job = jobs_by_key.get(_key(row))
        scene = job.mapping["scene"] if job is not None else None
        path_xy = np.array(row["path"], dtype=float).reshape(-1, 2)
        drawn.append((row, scene, path_xy))
    x0, x1, y0, y1 = _gallery_extent(drawn)
    flat = (x1 - x0) / (y1 - y0) > 3.0  # long scenes: two wider panels a row
    columns = min(2 if flat else 3, len(worst))
    rows = math.ceil(len(worst) / columns)
    width = 12.6 / max(columns, 2)
    height = min(max(0.85 * width * (y1 - y0) / (x1 - x0), 0.5), 4.0) + 0.8
    fig, axes = plt.subplots(rows, columns, figsize=(width * columns, height * rows),
                             layout="constrained", squeeze=False)  # fmt: skip
    for ax, (row, scene, path_xy) in zip(axes.flat, drawn, strict=False):
        if scene is not None:
            for o in scene["obstacles"]:
                if o["type"] == "box":  # a shelf's board, over the path: the floor shows
                    ax.add_patch(PolygonPatch(_outline(o), color="#8C6D46", alpha=0.45))
                else:
                    ax.add_patch(CirclePatch(o["center"], o["radius"], color="#55555F"))
            tx, ty = scene["target"]["center"]
            ax.plot([tx, tx], [ty - 0.25, ty + 0.25], color="#C44E52", linewidth=3)
        if len(path_xy):
            ax.plot(path_xy[:, 0], path_xy[:, 1], color="#4C72B0")
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("x, m", fontsize=8)
        ax.set_ylabel("y, m", fontsize=8)
        ax.set_title(f"scene {row['scene']}, {row['controller']}: {row['reason'] or 'success'}",
                     fontsize=9)  # fmt: skip
    for ax in list(axes.flat)[len(worst) :]:
        ax.axis("off")
    return fig


def _gallery_extent(
    drawn: list[tuple[dict[str, Any], dict[str, Any] | None, np.ndarray]],
) -> tuple[float, float, float, float]:
    """``(x_min, x_max, y_min, y_max)`` round every panel's obstacles, target and path, m."""
    xs: list[float] = [0.0]
    ys: list[float] = [0.0]
    for _row, scene, path_xy in drawn:
        if scene is not None:
            for o in scene["obstacles"]:
                if o["type"] == "box":
                    corners = _outline(o)
                    xs += corners[:, 0].tolist()
                    ys += corners[:, 1].tolist()
                    continue
                (cx, cy), r = o["center"], o["radius"]
                xs += [cx - r, cx + r]
                ys += [cy - r, cy + r]
            tx, ty = scene["target"]["center"]
            xs.append(tx)
            ys += [ty - 0.25, ty + 0.25]
        xs += path_xy[:, 0].tolist()
        ys += path_xy[:, 1].tolist()
    mx = 0.04 * (max(xs) - min(xs)) + 0.1  # each axis its own margin: a long, flat scene
    my = 0.04 * (max(ys) - min(ys)) + 0.1  # keeps its height
    return min(xs) - mx, max(xs) + mx, min(ys) - my, max(ys) + my


def _outline(box: dict[str, Any]) -> np.ndarray:
    """A box obstacle's outline seen from above, its corners (4 x 2, m)."""
    yaw = math.radians(box.get("yaw_deg", 0.0))
    c, s = math.cos(yaw), math.sin(yaw)
    hx, hy = 0.5 * box["size"][0], 0.5 * box["size"][1]
    local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
    corners: np.ndarray = local @ np.array([[c, s], [-s, c]]) + np.asarray(box["center"][:2])
    return corners
