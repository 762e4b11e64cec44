"""The paper's figures, from a run's log, and those of the laws the paper does not have.

Method 1 (sec. 6): trajectory (fig. 4), image features (5), ``v`` (6), ``omega`` (7), ``q1`` (8).
Method 2: trajectory (9), image features (10), ``mu`` (11), ``det(J_T)`` (12), ``v`` (13),
``omega`` (14), ``q1`` (15), ``q5`` (16). The variant (16) gets the method-2 set. A law without
``mu`` or ``det(J_T)`` (``hqp``, a task stack) gets no empty panel for them: a hierarchy gets one
panel per level (its residual, its tasks' errors); a task stack, on any robot, the active set over
time (which hard bound or row binds, from the log) and each command against its bound.
Every run of the paper's robot gets the distance to each obstacle with the envelopes. Colours and
line styles of the envelopes are those of :mod:`servoqp.viz.style`, in every figure and the viewer.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle as CirclePatch
from matplotlib.patches import Polygon as PolygonPatch

from servoqp._validation import FloatArray
from servoqp.robot import PaperShape
from servoqp.sensors.camera import CameraIntrinsics
from servoqp.sensors.laser import Circle, ConvexPolygon, Obstacle
from servoqp.sensors.suite import CameraSensor
from servoqp.sensors.visual import InteractionModel
from servoqp.sim.scenario import Scenario
from servoqp.sim.scene import Footprint, Scene
from servoqp.sim.simulator import SimulationLog, SimulationResult
from servoqp.sim.summary import distance_reference, envelopes
from servoqp.viz import style

_BASE = style.hex_colour(style.BASE)
_CAMERA = style.hex_colour(style.CAMERA)
_OBSTACLE = style.hex_colour(style.OBSTACLE)
_TARGET = style.hex_colour(style.TARGET)
_POINTS = ("#4C72B0", "#DD8452", "#55A868", "#C44E52", "#8172B3", "#937860", "#DA8BC3", "#8C8C8C")
"""The target points' colours, point by point (the same in the image and over time)."""
_OBSTACLES = ("#4C72B0", "#DD8452", "#CCB974", "#64B5CD", "#DA8BC3", "#8C8C8C", "#937860")
"""The obstacles' colours in the distance plot: none of the envelopes' (green, red, purple)."""


@dataclass(frozen=True)
class FigureContext:
    """What the figures need besides the log.

    Attributes:
        law: ``method1``, ``law15`` or ``law16``.
        scene: Target and obstacles.
        envelopes: ``{"d+": ..., "d0": ..., "d-": ...}`` of the law, m (those it uses).
        distance_from: ``M`` or ``O0``: the point the envelopes are measured from.
        Dx: ``M`` to ``O0``, m.
        footprint: The base outline, if the robot description gives one.
        intrinsics: The camera's, for the image plot.
        s_star: Desired features.
        bounds: ``{"v": ..., "omega": ..., "q1dot": ..., "q5dot": ...}`` to draw, where finite.
        title: A short scenario name for the figure titles.
        robot: The robot, for the camera's track.
        levels: A hierarchy's levels, from the top: each its name and its tasks' labels
            (empty for a law that is not one).
        active: The log's active-set columns and what each holds (a task stack's
            :attr:`~servoqp.controllers.stack.TaskStackController.active_columns`).
    """

    law: str
    scene: Scene
    envelopes: dict[str, float]
    distance_from: str
    Dx: float
    footprint: Footprint | None
    intrinsics: CameraIntrinsics
    s_star: FloatArray
    bounds: dict[str, float]
    title: str
    robot: PaperShape
    levels: tuple[tuple[str, tuple[str, ...]], ...] = ()
    active: dict[str, str] | None = None


def offset_outline(obstacle: Obstacle, distance: float) -> FloatArray:
    """Points at ``distance`` from an obstacle (an envelope ``xi``)."""
    if isinstance(obstacle, Circle):
        angles = np.linspace(0.0, 2.0 * math.pi, 181)
        radius = obstacle.radius + distance
        return np.column_stack(
            (
                obstacle.center[0] + radius * np.cos(angles),
                obstacle.center[1] + radius * np.sin(angles),
            )
        )
    assert isinstance(obstacle, ConvexPolygon)
    pieces = []
    vertices = obstacle.vertices
    for i, corner in enumerate(vertices):
        before = corner - vertices[i - 1]
        after = vertices[(i + 1) % len(vertices)] - corner
        a0 = math.atan2(-before[0], before[1])  # outward normal of the edge ending at corner
        a1 = math.atan2(-after[0], after[1])
        if a1 < a0:
            a1 += 2.0 * math.pi
        arc = np.linspace(a0, a1, 12)
        pieces.append(corner + distance * np.column_stack((np.cos(arc), np.sin(arc))))
    pieces.append(pieces[0][:1])
    return np.vstack(pieces)


def draw_obstacles(
    ax: Axes, obstacles: Sequence[Obstacle], above: Sequence[Obstacle] = ()
) -> None:
    """The obstacles, filled, in the world plane.

    ``above``: what the laser's band also sees (a shelf's board over the plane), hatched.
    """
    for obstacle in obstacles:
        if isinstance(obstacle, Circle):
            ax.add_patch(
                CirclePatch(tuple(obstacle.center), obstacle.radius, color=_OBSTACLE, zorder=3)
            )
        else:
            ax.add_patch(PolygonPatch(obstacle.vertices, closed=True, color=_OBSTACLE, zorder=3))
    for i, obstacle in enumerate(above):
        kind = {"fill": False, "ec": _OBSTACLE, "hatch": "////", "lw": 0.8, "zorder": 3,
                "label": "seen in the laser's band" if i == 0 else None}  # fmt: skip
        if isinstance(obstacle, Circle):
            ax.add_patch(CirclePatch(tuple(obstacle.center), obstacle.radius, **kind))
        else:
            ax.add_patch(PolygonPatch(obstacle.vertices, closed=True, **kind))


def _draw_obstacles(ax: Axes, ctx: FigureContext) -> None:
    draw_obstacles(ax, ctx.scene.obstacles, ctx.scene.above)
    for name, distance in ctx.envelopes.items():
        colour, line = style.envelope_colour(name), style.envelope_style(name)
        for obstacle in [*ctx.scene.obstacles, *ctx.scene.above]:  # the laser sees both
            outline = offset_outline(obstacle, distance)
            ax.plot(outline[:, 0], outline[:, 1], line, color=colour, lw=0.9, label=None)
        ax.plot([], [], line, color=colour, lw=0.9, label=f"{name} = {distance:g} m")


def _target_points(ctx: FigureContext) -> FloatArray:
    assert ctx.scene.target is not None  # the paper's figures are of a scene with a target
    return ctx.scene.target.points


def _draw_target(ax: Axes, ctx: FigureContext) -> None:
    points = _target_points(ctx)
    ax.plot(points[:, 0], points[:, 1], "s", color=_TARGET, ms=5, zorder=4, label="target")
    pose = ctx.scene.desired_camera_pose()
    ax.plot(pose[0, 3], pose[1, 3], "*", color=_TARGET, ms=11, zorder=4, label="desired camera")


def trajectory_figure(log: SimulationLog, ctx: FigureContext, figure_number: int) -> Figure:
    """The robot's trajectory with the obstacles, the envelopes and the target."""
    x, y, theta, q1, q5 = (log[c] for c in ("x", "y", "theta", "q1", "q5"))
    span = _extent(log, ctx)
    width = 10.0
    height = min(max(width * (span[3] - span[2]) / (span[1] - span[0]), 2.5), 8.0) + 2.2
    fig, ax = plt.subplots(figsize=(width, height), constrained_layout=True)
    o0 = np.column_stack((x + ctx.Dx * np.cos(theta), y + ctx.Dx * np.sin(theta)))
    _draw_obstacles(ax, ctx)
    _draw_target(ax, ctx)
    ax.plot(x, y, color=_BASE, lw=1.6, label="M (base reference point)")
    ax.plot(o0[:, 0], o0[:, 1], color=_BASE, lw=0.8, ls=":", label="$O_0$")
    camera = _camera_track(log, ctx)
    ax.plot(camera[:, 0], camera[:, 1], color=_CAMERA, lw=1.2, label="camera C")
    for k in np.linspace(0, len(log) - 1, 12).astype(int):
        if ctx.footprint is not None:
            outline = ctx.footprint.in_world(float(x[k]), float(y[k]), float(theta[k]))
            ax.add_patch(
                PolygonPatch(outline, closed=True, fill=False, ec=_BASE, lw=0.7, alpha=0.7)
            )
        heading = theta[k] + q1[k] - q5[k] - math.pi / 2
        cx, cy = camera[k]
        ax.annotate(
            "",
            xy=(cx + 0.35 * math.cos(heading), cy + 0.35 * math.sin(heading)),
            xytext=(cx, cy),
            arrowprops={"arrowstyle": "->", "color": _CAMERA, "lw": 1.0},
        )
        ax.plot([o0[k, 0], cx], [o0[k, 1], cy], color=_CAMERA, lw=0.6, alpha=0.6)
    ax.set_aspect("equal")
    ax.set_xlim(span[0], span[1])
    ax.set_ylim(span[2], span[3])
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=4, fontsize=8, frameon=False)
    every = log["t"][-1] / 11
    ax.set_title(
        f"Fig. {figure_number}: trajectory ({ctx.title}); base and camera every {every:.1f} s"
    )
    return fig


def _extent(log: SimulationLog, ctx: FigureContext) -> tuple[float, float, float, float]:
    """``(x_min, x_max, y_min, y_max)`` around the path, the target and the largest envelope."""
    xs = [log["x"], _target_points(ctx)[:, 0]]
    ys = [log["y"], _target_points(ctx)[:, 1]]
    reach = max(ctx.envelopes.values(), default=0.0)
    for obstacle in [*ctx.scene.obstacles, *ctx.scene.above]:
        outline = offset_outline(obstacle, reach)
        xs.append(outline[:, 0])
        ys.append(outline[:, 1])
    x = np.concatenate(xs)
    y = np.concatenate(ys)
    margin = 0.06 * max(float(np.ptp(x)), float(np.ptp(y)), 1.0)
    return (
        float(x.min()) - margin,
        float(x.max()) + margin,
        float(y.min()) - margin,
        float(y.max()) + margin,
    )


def _camera_track(log: SimulationLog, ctx: FigureContext) -> FloatArray:
    """Camera positions in the world plane at every logged state, m."""
    configurations = log.block(ctx.robot.robot.configuration_names)
    return np.array([ctx.robot.camera_pose(q)[:2, 3] for q in configurations])


def features_figure(
    log: SimulationLog,
    intr: CameraIntrinsics,
    s_star: FloatArray,
    title: str,
    figure_number: int | None = None,
) -> Figure:
    """The target's points in the image (pixels), and their ``X - X*``, ``Y - Y*`` over time.

    One colour per point in all three panels.
    """
    fig, (ax_image, ax_x, ax_y) = plt.subplots(
        1, 3, figsize=(14.0, 4.4), constrained_layout=True
    )  # fmt: skip
    n = len(s_star) // 2
    s = log.block([f"s{i}" for i in range(2 * n)])
    t = log["t"]
    star = intr.to_pixels(s_star)
    for i in range(n):
        colour = _POINTS[i % len(_POINTS)]
        uv = intr.to_pixels(s[:, 2 * i : 2 * i + 2].ravel())
        ax_image.plot(uv[:, 0], uv[:, 1], lw=1.0, color=colour, label=f"point {i + 1}")
        ax_image.plot(uv[0, 0], uv[0, 1], "o", color=colour, ms=4)
        ax_image.plot(star[i, 0], star[i, 1], "x", color=colour, ms=8, mew=2)
        dash = style.DASHES[i % len(style.DASHES)]  # where two points' curves coincide, both show
        ax_x.plot(t, s[:, 2 * i] - s_star[2 * i], lw=1.3, ls=dash, color=colour,
                  label=f"point {i + 1}")  # fmt: skip
        ax_y.plot(t, s[:, 2 * i + 1] - s_star[2 * i + 1], lw=1.3, ls=dash, color=colour)
    ax_image.set_xlim(0, intr.width)
    ax_image.set_ylim(intr.height, 0)
    ax_image.set_aspect("equal")
    ax_image.set_xlabel("u (px)")
    ax_image.set_ylabel("v (px)")
    ax_image.set_title("image plane (o: start, x: desired)")
    ax_image.legend(fontsize=7, loc="lower right")
    for ax, axis in ((ax_x, "X"), (ax_y, "Y")):
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(f"${axis}_i - {axis}_i^*$ (normalised)")
        ax.grid(alpha=0.3)
        ax.set_title(f"{'horizontal' if axis == 'X' else 'vertical'} coordinates")
    ax_x.legend(fontsize=7)
    ax_y.text(
        0.99, 0.02, "points on one edge of the target share X (or Y): their curves coincide",
        transform=ax_y.transAxes, ha="right", va="bottom", fontsize=6, color="#555555",
    )  # fmt: skip
    prefix = f"Fig. {figure_number}: " if figure_number is not None else ""
    fig.suptitle(f"{prefix}image features ({title})")
    return fig


Line = tuple[float, str, str, str]
"""A horizontal line of a time plot: its value, label, colour and line style."""


def _draw_bound(ax: Axes, bound: float, unit: str, scale: float = 1.0) -> None:
    """``+-bound`` (times ``scale``, in ``unit``) as dashed lines, labelled once with its unit.

    None where it is infinite.
    """
    if not math.isfinite(bound):
        return
    for sign in (1, -1):
        ax.axhline(sign * bound * scale, color="#C44E52", ls="--", lw=0.8)
    ax.plot(
        [], [], color="#C44E52", ls="--", lw=0.8, label=f"bound \u00b1{bound * scale:g} {unit}"
    )


def _time_figure(
    log: SimulationLog,
    ctx: FigureContext,
    column: str,
    label: str,
    figure_number: int | None,
    *,
    bound: float | None = None,
    unit: str = "",
    commanded: str | None = None,
    degrees: bool = False,
    lines: Sequence[Line] = (),
) -> Figure:
    fig, ax = plt.subplots(figsize=(7.0, 3.6), constrained_layout=True)
    t = log["t"]
    values = log[column]
    prefix = f"Fig. {figure_number}: " if figure_number is not None else ""
    scale = 180.0 / math.pi if degrees else 1.0
    if commanded is not None and not np.allclose(log[commanded], values, equal_nan=True):
        ax.plot(t, log[commanded] * scale, color="#999999", lw=0.8, label="commanded")
    ax.plot(t, values * scale, color=_BASE, lw=1.4, label="applied" if commanded else None)
    if bound is not None:
        _draw_bound(ax, bound, unit, scale)
    for value, text, colour, line in lines:
        ax.axhline(value * scale, color=colour, ls=line, lw=0.9)
        ax.plot([], [], color=colour, ls=line, lw=0.9, label=text)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(label)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    ax.set_title(f"{prefix}{label} ({ctx.title})")
    return fig


def _reference_track(log: SimulationLog, ctx: FigureContext) -> FloatArray:
    """The world positions of the point ``d`` is measured from (``O0`` or ``M``), m."""
    x, y, theta = log["x"], log["y"], log["theta"]
    ahead = ctx.Dx if ctx.distance_from == "O0" else 0.0
    return np.column_stack((x + ahead * np.cos(theta), y + ahead * np.sin(theta)))


def _draw_distances(
    ax: Axes,
    t: FloatArray,
    points: FloatArray,
    obstacles: Sequence[Obstacle],
    measured: FloatArray,
    bands: dict[str, float],
) -> None:
    """The true distance from ``points`` to each obstacle, the laser's ``d``, the envelopes."""
    for i, obstacle in enumerate(obstacles):
        colour = _OBSTACLES[i % len(_OBSTACLES)]
        ax.plot(t, obstacle.distances(points), lw=0.9, color=colour, alpha=0.8,
                label=f"obstacle {i + 1} (true)")  # fmt: skip
    ax.plot(t, np.where(np.isfinite(measured), measured, np.nan), color="k", lw=1.4,
            label="d, the laser's closest")  # fmt: skip
    for name, value in bands.items():
        ax.axhline(value, color=style.envelope_colour(name), ls=style.envelope_style(name),
                   lw=1.1, label=f"{name} = {value:g} m")  # fmt: skip
    ax.set_ylim(0.0, max(3.0 * max(bands.values(), default=1.0), 1.0))
    ax.set_xlabel("t (s)")
    ax.grid(alpha=0.3)


def distance_figure(log: SimulationLog, ctx: FigureContext) -> Figure:
    """``d`` from the laser, the true distance to each obstacle, the law's envelopes.

    The true distances are from the same point as ``d`` (not a figure of the paper).
    """
    fig, ax = plt.subplots(figsize=(7.5, 3.8), constrained_layout=True)
    _draw_distances(ax, log["t"], _reference_track(log, ctx), ctx.scene.obstacles, log["d"],
                    ctx.envelopes)  # fmt: skip
    ax.set_ylabel(f"distance from {ctx.distance_from or 'the base'} (m)")
    ax.legend(fontsize=7, ncol=2)
    ax.set_title(f"Distance to the obstacles ({ctx.title})")
    return fig


MET = 1e-9
"""A level whose residual never exceeds this is drawn as met (its axis from 0 to this)."""


def levels_figure(
    log: SimulationLog, levels: Sequence[tuple[str, Sequence[str]]], title: str
) -> Figure:
    """A hierarchy, one panel per level from the top: its residual and its tasks' ``||e||``.

    The residual is ``||A_k qdot + b_k||`` at the command sent (``r_level<k>`` of the log, ``k``
    counting the levels from 1 at the top; the panel is named by the level's ``priority`` as the
    scenario file writes it): zero where the level is met, the price of the levels above and of
    the hard rows where it is not.
    """
    fig, axes = plt.subplots(
        len(levels), 1, figsize=(7.5, 1.9 * len(levels) + 0.8), sharex=True,
        constrained_layout=True, squeeze=False,
    )  # fmt: skip
    t = log["t"]
    for k, (ax, (name, labels)) in enumerate(zip(axes[:, 0], levels, strict=True)):
        residual = f"r_level{k + 1}"
        if residual in log:
            ax.plot(t, log[residual], color="k", lw=1.4, label="residual")
            largest = float(np.nanmax(log[residual])) if np.isfinite(log[residual]).any() else 0.0
            if largest < MET:  # round-off: an axis of 1e-13 would make it look like a miss
                ax.set_ylim(-0.05 * MET, MET)
                ax.text(0.02, 0.5, f"met at every step (largest {largest:.1e})", fontsize=8,
                        transform=ax.transAxes, va="center")  # fmt: skip
        ax.set_ylabel(f"{name}\nresidual ({residual})")
        ax.grid(alpha=0.3)
        errors = ax.twinx()
        for i, label in enumerate(labels):
            errors.plot(t, log[f"e_{label}"], lw=1.0, ls="--", color=_POINTS[i % len(_POINTS)],
                        label=f"||e_{label}||")  # fmt: skip
        errors.set_ylabel("task error")
        lines = ax.get_legend_handles_labels()
        more = errors.get_legend_handles_labels()
        ax.legend(lines[0] + more[0], lines[1] + more[1], fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("t (s)")
    fig.suptitle(
        f"The hierarchy, level by level ({title}):\n"
        "its residual ||A_k qdot + b_k|| (solid) and its tasks' errors (dashed)",
        fontsize=10,
    )
    return fig


def active_set(
    log: SimulationLog, active: dict[str, str], inputs: Sequence[str]
) -> dict[str, np.ndarray]:
    """Where each hard bound and row source binds, step by step, by a row's label.

    From the log's ``active_<source>`` columns (``active`` says which hold a bound source's
    bit mask and which a row source's count): a bound source gets a row per input it ever
    holds at a bound (``joint_limits: q5dot``; one row ``velocity_bounds: never binds`` if
    none); a row source one row, where at least one of its rows binds (with the most that bind
    at once, where more than one). A failed step binds nothing.
    """
    found: dict[str, np.ndarray] = {}
    for column, kind in active.items():
        source = column.removeprefix("active_")
        values = log[column]
        known = np.isfinite(values)
        if kind == "rows":
            most = int(np.max(values[known], initial=0.0))
            label = f"{source} ({most} rows at most)" if most > 1 else source
            found[label] = known & (np.where(known, values, 0.0) > 0.0)
            continue
        masks = np.where(known, values, 0.0).astype(np.int64)
        held = [i for i in range(len(inputs)) if np.any(masks & (1 << i))]
        for i in held:
            found[f"{source}: {inputs[i]}"] = (masks & (1 << i)) != 0
        if not held:
            found[f"{source}: never binds"] = np.zeros(len(values), dtype=bool)
    return found


def active_set_figure(
    log: SimulationLog, active: dict[str, str], inputs: Sequence[str], title: str
) -> Figure:
    """The active set over time, a raster: a bar where each bound or row binds."""
    rows = active_set(log, active, inputs)
    fig, ax = plt.subplots(figsize=(7.5, 0.45 * len(rows) + 1.5), constrained_layout=True)
    t = log["t"]
    dt = float(t[1] - t[0]) if len(t) > 1 else 1.0
    for k, binds in enumerate(reversed(rows.values())):  # the first source at the top
        starts = t[binds]
        ax.broken_barh([(float(a), dt) for a in starts], (k - 0.35, 0.7), color="#4C72B0")
        ax.text(t[-1], k, f" {100 * float(np.mean(binds)):.0f} %", va="center", fontsize=7)
    ax.set_yticks(range(len(rows)), list(reversed(rows)))
    ax.set_ylim(-0.6, len(rows) - 0.4)
    ax.set_xlim(t[0], t[-1] * 1.08 if len(t) else 1.0)
    ax.set_xlabel("t (s)")
    ax.grid(alpha=0.3, axis="x")
    ax.set_title(f"Active set: where each hard bound or row binds\n(share of the steps; {title})",
                 fontsize=10)  # fmt: skip
    return fig


def commands_figure(log: SimulationLog, ctx: FigureContext) -> Figure:
    """Each input, commanded and applied, against its bound (one panel each, its own unit)."""
    units = {"v": "m/s", "omega": "rad/s", "q1dot": "rad/s", "q5dot": "rad/s"}
    names = [n for n in ("v", "omega", "q1dot", "q5dot") if n in log]
    fig, axes = plt.subplots(
        len(names), 1, figsize=(7.5, 1.7 * len(names) + 0.8), sharex=True,
        constrained_layout=True, squeeze=False,
    )  # fmt: skip
    t = log["t"]
    for ax, name in zip(axes[:, 0], names, strict=True):
        ax.plot(t, log[f"{name}_cmd"], color="#999999", lw=0.8, label="commanded")
        ax.plot(t, log[name], color=_BASE, lw=1.1, label="applied")
        _draw_bound(ax, ctx.bounds.get(name, math.inf), units[name])
        ax.set_ylabel(f"{name} ({units[name]})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right", ncol=3)
    axes[-1, 0].set_xlabel("t (s)")
    fig.suptitle(f"The commands against their bounds ({ctx.title})")
    return fig


def paper_figures(log: SimulationLog, ctx: FigureContext) -> dict[str, Figure]:
    """The paper's figure set for ``ctx.law``, by file stem, and the distance plot.

    Each panel where the run has what it draws: the distance where there is a laser
    (``ctx.distance_from``), ``q5`` where the robot has the joint, ``mu`` and ``det(J_T)``
    where the law logs them; a hierarchy's levels (``levels``); a task stack's active set and
    commands (``active_set``, ``commands``).
    """
    b = ctx.bounds
    distance = {"distance": distance_figure(log, ctx)} if ctx.distance_from else {}
    if ctx.law == "method1":
        return distance | {
            "fig04_trajectory": trajectory_figure(log, ctx, 4),
            "fig05_features": features_figure(log, ctx.intrinsics, ctx.s_star, ctx.title, 5),
            "fig06_v": _time_figure(
                log, ctx, "v", "v (m/s)", 6, bound=b.get("v"), unit="m/s", commanded="v_cmd"
            ),
            "fig07_omega": _time_figure(
                log,
                ctx,
                "omega",
                "omega (rad/s)",
                7,
                bound=b.get("omega"),
                unit="rad/s",
                commanded="omega_cmd",
            ),
            "fig08_q1": _time_figure(
                log,
                ctx,
                "q1",
                "q1 (deg)",
                8,
                degrees=True,
                lines=[(math.pi / 2, "q1 = 90 deg", "#8172B3", ":")],
            ),
        }
    figures = {
        "fig09_trajectory": trajectory_figure(log, ctx, 9),
        "fig10_features": features_figure(log, ctx.intrinsics, ctx.s_star, ctx.title, 10),
    }
    if "mu" in log and np.any(np.isfinite(log["mu"])):
        figures["fig11_mu"] = _time_figure(log, ctx, "mu", "mu", 11)
    if "det_JT" in log and np.any(np.isfinite(log["det_JT"])):
        figures["fig12_det_JT"] = _time_figure(
            log, ctx, "det_JT", "det(J_T)", 12, lines=[(0.0, "det(J_T) = 0", "#8172B3", ":")]
        )
    figures |= {
        "fig13_v": _time_figure(
            log, ctx, "v", "v (m/s)", 13, bound=b.get("v"), unit="m/s", commanded="v_cmd"
        ),
        "fig14_omega": _time_figure(
            log,
            ctx,
            "omega",
            "omega (rad/s)",
            14,
            bound=b.get("omega"),
            unit="rad/s",
            commanded="omega_cmd",
        ),
        "fig15_q1": _time_figure(log, ctx, "q1", "q1 (deg)", 15, degrees=True),
    }
    if ctx.robot.has_q5:
        figures["fig16_q5"] = _time_figure(log, ctx, "q5", "q5 (deg)", 16, degrees=True)
    figures |= distance
    if ctx.levels:
        figures["levels"] = levels_figure(log, ctx.levels, ctx.title)
    if ctx.active:
        inputs = ctx.robot.robot.input_names
        figures["active_set"] = active_set_figure(log, ctx.active, inputs, ctx.title)
        figures["commands"] = commands_figure(log, ctx)
    return figures


def save_figures(figures: dict[str, Figure], directory: Path) -> list[Path]:
    """Write each figure as ``directory/<stem>.png`` and close it."""
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for stem, fig in figures.items():
        path = directory / f"{stem}.png"
        # tight: a plan drawn at equal scale leaves no empty band round it
        fig.savefig(path, dpi=110, bbox_inches="tight", pad_inches=0.1)
        plt.close(fig)
        paths.append(path)
    return paths


# --------------------------------------------------------------------------- any robot
def run_figures(scenario: Scenario, result: SimulationResult) -> dict[str, Figure]:
    """A run's figures, by file stem: each panel where the run has what it draws.

    A robot of the paper's shape (:class:`~servoqp.robot.PaperShape`) with its camera on a
    target: the paper's figure set for the law (:func:`paper_figures`: the distance and the
    envelopes where it has a laser, ``q5`` where it has the joint, ``mu`` and ``det(J_T)``
    where the law logs them), and a task stack's task errors and joints. Any other robot or
    scene: :func:`robot_figures` (the image where there is a target, the base where it moves
    in the plane, the laser's distance where it has one).
    """
    shape, camera, interaction = scenario.shape, scenario.sensors.camera, scenario.interaction
    if shape is None or camera is None or interaction is None:
        return robot_figures(scenario, result)
    figures = _paper_set(scenario, result, shape, camera, interaction)
    if scenario.task_labels:  # a task stack: its tasks and the joints it drives
        figures["task_errors"] = _task_errors_figure(scenario, result)
        figures["joints"] = _joints_figure(scenario, result)
    figures.update(_links(scenario, result))
    return figures


def _links(scenario: Scenario, result: SimulationResult) -> dict[str, Figure]:
    """The nearest pair of links where a collision damper logs it (``d_links``), else none."""
    dampers = [owner for owner in getattr(scenario.controller, "reporters", [])
               if "d_links" in getattr(owner, "logged", ())]  # fmt: skip
    if not dampers or "d_links" not in result.log:
        return {}
    return {"links": _links_figure(result, dampers[0], scenario.config.name)}


def _paper_set(
    scenario: Scenario,
    result: SimulationResult,
    shape: PaperShape,
    camera: CameraSensor,
    interaction: InteractionModel,
) -> dict[str, Figure]:
    """:func:`paper_figures` of a run on a robot of the paper's shape."""
    robot = scenario.robot
    limits = scenario.params.bounds.limits.tolist() if scenario.params.bounds else []
    inputs = PAPER_INPUTS[: len(robot.input_names)]
    ctx = FigureContext(
        law=scenario.config.controller.law,
        scene=scenario.scene,
        envelopes=envelopes(scenario) if scenario.sensors.laser is not None else {},
        distance_from=distance_reference(scenario) or "",
        Dx=shape.parameters.Dx,
        footprint=Footprint(robot.footprint) if robot.footprint is not None else None,
        intrinsics=camera.intrinsics,
        s_star=interaction.s_star,
        bounds=dict(zip(inputs, limits, strict=False)),
        title=scenario.config.name,
        robot=shape,
        levels=hierarchy_levels(scenario.controller),
        active=getattr(scenario.controller, "active_columns", None),
    )
    return paper_figures(paper_log(result.log, shape), ctx)


PAPER_INPUTS = ("v", "omega", "q1dot", "q5dot")
"""The paper's names of the inputs of a robot of its shape, in order."""


def paper_log(log: SimulationLog, shape: PaperShape) -> SimulationLog:
    """The log with the paper's names for what a robot of its shape logs under its own.

    ``q1`` and ``q5`` (the paper's angles, :meth:`~servoqp.robot.PaperShape.state`; ``q5 = 0``
    on a pan platform) and the inputs ``q1dot``, ``q5dot`` (and ``_cmd``), where the robot's
    joints have other names (a pan head's ``q_pan_joint``); the log itself where it has them.
    """
    robot = shape.robot
    extra: dict[str, FloatArray] = {}
    if "q1" not in log or "q5" not in log:
        states = np.array([shape.state(q) for q in log.block(robot.configuration_names)])
        states = states.reshape(-1, 5)
        extra["q1"], extra["q5"] = states[:, 3], states[:, 4]
    for own, paper in zip(robot.input_names, PAPER_INPUTS, strict=False):
        for suffix in ("", "_cmd"):
            if f"{paper}{suffix}" not in log:
                extra[f"{paper}{suffix}"] = log[f"{own}{suffix}"]
    if not shape.has_q5:
        for suffix in ("", "_cmd"):
            extra[f"q5dot{suffix}"] = np.zeros(len(log))
    if not extra:
        return log
    data = np.column_stack([log.data, *extra.values()])
    return SimulationLog((*log.columns, *extra), data)


def hierarchy_levels(controller: object) -> tuple[tuple[str, tuple[str, ...]], ...]:
    """A strict hierarchy's levels from the top, each its name and its tasks' labels.

    A level is named by its ``priority`` as the scenario file writes it (``priority 0`` at the
    top); none for a controller that is not a hierarchy.
    """
    from servoqp.controllers.stack import TaskStackController

    if not isinstance(controller, TaskStackController) or controller.mode != "hierarchy":
        return ()
    return tuple(
        (
            f"priority {priority}",
            tuple(
                label
                for label, task in zip(controller.labels, controller.tasks, strict=True)
                if task.priority == priority
            ),
        )
        for priority in controller.levels
    )


def robot_figures(scenario: Scenario, result: SimulationResult) -> dict[str, Figure]:
    """Each task's ``||e||``, the joints against their limits, a base's path, the image.

    The image features where the scene has a target; the path of a planar or unicycle base; a
    hierarchy's levels and a task stack's active set.
    """
    figures: dict[str, Figure] = {}
    camera = scenario.sensors.camera
    if scenario.interaction is not None and camera is not None:
        figures["features"] = features_figure(
            result.log, camera.intrinsics, scenario.interaction.s_star, scenario.config.name
        )
    title = scenario.config.name
    figures["task_errors"] = _task_errors_figure(scenario, result)
    figures["joints"] = _joints_figure(scenario, result)
    if scenario.robot.base in ("planar", "unicycle"):
        figures["base"] = _base_figure(scenario, result)
    levels = hierarchy_levels(scenario.controller)
    if levels:
        figures["levels"] = levels_figure(result.log, levels, title)
    active = getattr(scenario.controller, "active_columns", None)
    if active:
        figures["active_set"] = active_set_figure(result.log, active, result.input_names, title)
    figures.update(_links(scenario, result))
    return figures


def _links_figure(result: SimulationResult, damper: Any, title: str) -> Figure:
    """The nearest pair of links (or link and obstacle) over time, with the damper's envelopes.

    From the log's ``d_links`` (NaN, a gap, while no pair is within ``d_influence``).
    """
    fig, ax = plt.subplots(figsize=(7.0, 3.2), constrained_layout=True)
    ax.plot(result.t, result.log["d_links"], color=_BASE, lw=1.4, label="nearest pair")
    for value, name, dashes in ((damper.d_influence, "d_influence", ":"),
                                (damper.d_security, "d_security", "--")):  # fmt: skip
        ax.axhline(value, color="0.4", lw=1.0, ls=dashes, label=f"{name} {value:g} m")
    ax.set_xlim(float(result.t[0]), float(result.t[-1]))
    ax.set_xlabel("t (s)")
    ax.set_ylabel("distance (m)")
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"Links kept apart ({title})")
    return fig


def _joints_figure(scenario: Scenario, result: SimulationResult) -> Figure:
    """The joints within their position limits, and the inputs within their velocity limits."""
    title = scenario.config.name
    robot = scenario.robot
    limits = robot.position_limits()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.0, 5.6), constrained_layout=True)
    if len(limits.configuration_indices):
        span = limits.upper - limits.lower
        where = (result.q[:, limits.configuration_indices] - limits.lower) / span
        names = [result.configuration_names[i] for i in limits.configuration_indices]
        for column, name in zip(where.T, names, strict=True):
            top.plot(result.t, column, lw=1.0, label=name)
        for edge in (0.0, 1.0):
            top.axhline(edge, color="#C44E52", ls="--", lw=0.8)
        top.set_ylabel("(q - q_min) / (q_max - q_min)")
        top.legend(fontsize=6, ncol=min(len(names), 5), loc="upper right")
    top.set_title(f"Joints within their limits ({title})")
    top.grid(alpha=0.3)
    velocity = robot.velocity_limits()
    finite = np.isfinite(velocity)
    if finite.any():
        inputs = [n for n, keep in zip(result.input_names, finite, strict=True) if keep]
        for column, name in zip(
            (result.qdot[:, finite] / velocity[finite]).T, inputs, strict=True
        ):
            bottom.plot(result.t, column, lw=1.0, label=name)
        for edge in (-1.0, 1.0):
            bottom.axhline(edge, color="#C44E52", ls="--", lw=0.8)
        bottom.set_ylabel("qdot / qdot_max")
        bottom.legend(fontsize=6, ncol=min(len(inputs), 5), loc="upper right")
    bottom.set_xlabel("t (s)")
    bottom.grid(alpha=0.3)
    return fig


UNITS = {
    "visual_points": "normalised image coordinates",
    "camera_points": "normalised image coordinates",
    "pan_centring": "normalised image coordinates",
    "joint": "rad or m",
    "posture": "rad or m",
    "distance": "m",
    "obstacle_distance": "m",
    "frame": "m and rad (log6)",
    "detour": "m/s",
}
"""The unit of each task type's ``||e||``: the task errors are drawn one axis per unit."""


def _task_errors_figure(scenario: Scenario, result: SimulationResult) -> Figure:
    """Each task's ``||e||`` (log scale), one panel per unit, the tasks named."""
    tasks = getattr(scenario.controller, "tasks", [])
    types = {label: getattr(task, "type_name", "") for label, task in zip(
        scenario.task_labels, tasks, strict=False)}  # fmt: skip
    by_unit: dict[str, list[str]] = {}
    for label in scenario.task_labels:
        by_unit.setdefault(UNITS.get(types.get(label, ""), "task units"), []).append(label)
    fig, axes = plt.subplots(
        len(by_unit), 1, figsize=(7.0, 2.4 * len(by_unit) + 0.6), sharex=True,
        constrained_layout=True, squeeze=False,
    )  # fmt: skip
    for ax, (unit, labels) in zip(axes[:, 0], by_unit.items(), strict=True):
        for label in labels:
            ax.semilogy(result.t, np.maximum(result.log[f"e_{label}"], 1e-12), lw=1.4,
                        label=label)  # fmt: skip
        ax.set_ylabel(f"||e|| ({unit})")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel("t (s)")
    fig.suptitle(f"Task errors ({scenario.config.name})")
    return fig


def _base_figure(scenario: Scenario, result: SimulationResult) -> Figure:
    """A planar base's path among the obstacles, and the laser's ``d``.

    With the envelopes the controller acts at (a blend's, a damper's), where it has a laser.
    """
    laser = result.log["d"] if scenario.sensors.laser is not None else None
    fig, axes = plt.subplots(
        1, 2 if laser is not None else 1, figsize=(10.0 if laser is not None else 5.6, 4.4),
        constrained_layout=True, squeeze=False,
    )  # fmt: skip
    path = result.states[:, :2]
    ax = axes[0, 0]
    draw_obstacles(ax, scenario.scene.obstacles, scenario.scene.above)
    footprint = scenario.robot.footprint
    if footprint is not None:  # the outline the collision test meets the obstacles with
        outline = Footprint(footprint)
        x, y, theta = (result.log[c] for c in ("x", "y", "theta"))
        for i, k in enumerate(np.linspace(0, len(theta) - 1, 8).astype(int)):
            ax.add_patch(PolygonPatch(
                outline.in_world(float(x[k]), float(y[k]), float(theta[k])),
                closed=True, fill=False, ec=_BASE, lw=0.7, alpha=0.7,
                label="footprint" if i == 0 else None,
            ))  # fmt: skip
    ax.plot(path[:, 0], path[:, 1], color=_BASE, lw=1.4, label="base")
    ax.plot(*path[0], "o", color=_BASE, ms=5, label="start")
    ax.plot(*path[-1], "s", color=_BASE, ms=5, label="end")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"The base ({scenario.config.name})")
    if laser is not None:
        ax = axes[0, 1]
        _draw_distances(ax, result.t, _laser_track(scenario, result), scenario.scene.obstacles,
                        laser, envelopes(scenario))  # fmt: skip
        ax.set_ylabel("d (m), from the laser")
        ax.legend(fontsize=8)
        ax.set_title("Distance to the obstacles, from the laser's point")
    return fig


def _laser_track(scenario: Scenario, result: SimulationResult) -> FloatArray:
    """The world positions of the point a mounted laser's ``d`` is measured from, m."""
    from servoqp.sensors.mounted import MountedLaser

    laser = scenario.sensors.laser
    name = distance_reference(scenario)
    assert isinstance(laser, MountedLaser)  # any robot's laser, on a frame
    assert name is not None
    px, py = laser.references[name].tolist()
    poses = np.array([laser.robot.planar_pose(q, laser.frame) for q in result.q])
    x, y, yaw = poses[:, 0], poses[:, 1], poses[:, 2]
    c, s = np.cos(yaw), np.sin(yaw)
    return np.column_stack((x + c * px - s * py, y + s * px + c * py))
