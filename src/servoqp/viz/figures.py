"""The paper's figures, from a run's log.

Method 1 (sec. 6): trajectory (fig. 4), image features (5), ``v`` (6), ``omega`` (7), ``q1`` (8).
Method 2: trajectory (9), image features (10), ``mu`` (11), ``det(J_T)`` (12), ``v`` (13),
``omega`` (14), ``q1`` (15), ``q5`` (16). The variant (16) gets the method-2 set.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle as CirclePatch
from matplotlib.patches import Polygon as PolygonPatch

from servoqp._validation import FloatArray
from servoqp.robot import MobileManipulator
from servoqp.sensors.camera import CameraIntrinsics
from servoqp.sensors.laser import Circle, ConvexPolygon, Obstacle
from servoqp.sim.scenario import Scenario
from servoqp.sim.scene import Footprint, Scene
from servoqp.sim.simulator import SimulationLog, SimulationResult
from servoqp.sim.summary import distance_reference, envelopes

_BASE = "#4C72B0"
_CAMERA = "#DD8452"
_OBSTACLE = "#55555F"
_ENVELOPES = ("#C44E52", "#8172B3", "#937860")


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
    robot: MobileManipulator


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


def draw_obstacles(ax: Axes, obstacles: Sequence[Obstacle]) -> None:
    """The obstacles, filled, in the world plane."""
    for obstacle in obstacles:
        if isinstance(obstacle, Circle):
            ax.add_patch(
                CirclePatch(tuple(obstacle.center), obstacle.radius, color=_OBSTACLE, zorder=3)
            )
        else:
            ax.add_patch(PolygonPatch(obstacle.vertices, closed=True, color=_OBSTACLE, zorder=3))


def _draw_obstacles(ax: Axes, ctx: FigureContext) -> None:
    draw_obstacles(ax, ctx.scene.obstacles)
    for obstacle in ctx.scene.obstacles:
        for distance, colour in zip(ctx.envelopes.values(), _ENVELOPES, strict=False):
            outline = offset_outline(obstacle, distance)
            ax.plot(outline[:, 0], outline[:, 1], "--", color=colour, lw=0.9, label=None)
    for (name, distance), colour in zip(ctx.envelopes.items(), _ENVELOPES, strict=False):
        ax.plot(
            [],
            [],
            "--",
            color=colour,
            lw=0.9,
            label=f"$\\xi_{{{name[1:] or '0'}}}$: {name} = {distance:g} m",
        )


def _target_points(ctx: FigureContext) -> FloatArray:
    assert ctx.scene.target is not None  # the paper's figures are of a scene with a target
    return ctx.scene.target.points


def _draw_target(ax: Axes, ctx: FigureContext) -> None:
    points = _target_points(ctx)
    ax.plot(points[:, 0], points[:, 1], "s", color="#2CA02C", ms=5, zorder=4, label="target")
    pose = ctx.scene.desired_camera_pose()
    ax.plot(pose[0, 3], pose[1, 3], "*", color="#2CA02C", ms=11, zorder=4, label="desired camera")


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
            outline = ctx.footprint.in_world(x[k], y[k], theta[k])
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
    for obstacle in ctx.scene.obstacles:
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
    states = log.block(("x", "y", "theta", "q1", "q5"))
    return np.array([ctx.robot.camera_pose(q)[:2, 3] for q in states])


def features_figure(
    log: SimulationLog,
    intr: CameraIntrinsics,
    s_star: FloatArray,
    title: str,
    figure_number: int | None = None,
) -> Figure:
    """The target's points in the image (pixels) and their coordinates over time."""
    fig, (ax_image, ax_time) = plt.subplots(1, 2, figsize=(11.0, 4.4), constrained_layout=True)
    n = len(s_star) // 2
    s = log.block([f"s{i}" for i in range(2 * n)])
    for i in range(n):
        uv = intr.to_pixels(s[:, 2 * i : 2 * i + 2].ravel())
        ax_image.plot(uv[:, 0], uv[:, 1], lw=1.0, label=f"point {i + 1}")
        ax_image.plot(uv[0, 0], uv[0, 1], "o", color="k", ms=3)
    star = intr.to_pixels(s_star)
    ax_image.plot(star[:, 0], star[:, 1], "x", color="#C44E52", ms=8, mew=2, label="s*")
    ax_image.set_xlim(0, intr.width)
    ax_image.set_ylim(intr.height, 0)
    ax_image.set_aspect("equal")
    ax_image.set_xlabel("u (px)")
    ax_image.set_ylabel("v (px)")
    ax_image.set_title("image plane (o: start, x: desired)")
    ax_image.legend(fontsize=7, loc="lower right")
    t = log["t"]
    for i in range(2 * n):
        ax_time.plot(t, s[:, i] - s_star[i], lw=0.9, label=f"{'XY'[i % 2]}{i // 2 + 1}")
    ax_time.set_xlabel("t (s)")
    ax_time.set_ylabel("$s - s^*$ (normalised)")
    ax_time.grid(alpha=0.3)
    ax_time.legend(ncol=4, fontsize=7)
    prefix = f"Fig. {figure_number}: " if figure_number is not None else ""
    fig.suptitle(f"{prefix}image features ({title})")
    return fig


def _time_figure(
    log: SimulationLog,
    ctx: FigureContext,
    column: str,
    label: str,
    figure_number: int | None,
    *,
    bound: float | None = None,
    commanded: str | None = None,
    degrees: bool = False,
    lines: Sequence[tuple[float, str]] = (),
) -> Figure:
    fig, ax = plt.subplots(figsize=(7.0, 3.6), constrained_layout=True)
    t = log["t"]
    values = log[column]
    prefix = f"Fig. {figure_number}: " if figure_number is not None else ""
    if not np.any(np.isfinite(values)):
        ax.text(0.5, 0.5, f"{label} is not defined for {ctx.law}", ha="center", va="center")
        ax.set_axis_off()
        ax.set_title(f"{prefix}{label} ({ctx.title})")
        return fig
    scale = 180.0 / math.pi if degrees else 1.0
    if commanded is not None and not np.allclose(log[commanded], values, equal_nan=True):
        ax.plot(t, log[commanded] * scale, color="#999999", lw=0.8, label="commanded")
    ax.plot(t, values * scale, color=_BASE, lw=1.4, label="applied" if commanded else None)
    if bound is not None and math.isfinite(bound):
        for sign in (1, -1):
            ax.axhline(sign * bound * scale, color="#C44E52", ls="--", lw=0.8)
        ax.plot([], [], color="#C44E52", ls="--", lw=0.8, label=f"bound {bound:g}")
    for value, text in lines:
        ax.axhline(value * scale, color="#8172B3", ls=":", lw=0.9)
        ax.plot([], [], color="#8172B3", ls=":", lw=0.9, label=text)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(label)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    ax.set_title(f"{prefix}{label} ({ctx.title})")
    return fig


def distance_figure(log: SimulationLog, ctx: FigureContext) -> Figure:
    """``d`` measured by the laser, with the law's envelopes (not a figure of the paper)."""
    return _time_figure(
        log,
        ctx,
        "d",
        f"d from {ctx.distance_from} (m)",
        None,
        lines=[(value, f"{name} = {value:g} m") for name, value in ctx.envelopes.items()],
    )


def paper_figures(log: SimulationLog, ctx: FigureContext) -> dict[str, Figure]:
    """The paper's figure set for ``ctx.law``, by file stem, and the distance plot."""
    b = ctx.bounds
    if ctx.law == "method1":
        return {
            "distance": distance_figure(log, ctx),
            "fig04_trajectory": trajectory_figure(log, ctx, 4),
            "fig05_features": features_figure(log, ctx.intrinsics, ctx.s_star, ctx.title, 5),
            "fig06_v": _time_figure(
                log, ctx, "v", "v (m/s)", 6, bound=b.get("v"), commanded="v_cmd"
            ),
            "fig07_omega": _time_figure(
                log, ctx, "omega", "omega (rad/s)", 7, bound=b.get("omega"), commanded="omega_cmd"
            ),
            "fig08_q1": _time_figure(
                log, ctx, "q1", "q1 (deg)", 8, degrees=True, lines=[(math.pi / 2, "q1 = 90 deg")]
            ),
        }
    return {
        "fig09_trajectory": trajectory_figure(log, ctx, 9),
        "fig10_features": features_figure(log, ctx.intrinsics, ctx.s_star, ctx.title, 10),
        "fig11_mu": _time_figure(log, ctx, "mu", "mu", 11),
        "fig12_det_JT": _time_figure(log, ctx, "det_JT", "det(J_T)", 12, lines=[(0.0, "0")]),
        "fig13_v": _time_figure(log, ctx, "v", "v (m/s)", 13, bound=b.get("v"), commanded="v_cmd"),
        "fig14_omega": _time_figure(
            log, ctx, "omega", "omega (rad/s)", 14, bound=b.get("omega"), commanded="omega_cmd"
        ),
        "fig15_q1": _time_figure(log, ctx, "q1", "q1 (deg)", 15, degrees=True),
        "fig16_q5": _time_figure(log, ctx, "q5", "q5 (deg)", 16, degrees=True),
        "distance": distance_figure(log, ctx),
    }


def save_figures(figures: dict[str, Figure], directory: Path) -> list[Path]:
    """Write each figure as ``directory/<stem>.png`` and close it."""
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for stem, fig in figures.items():
        path = directory / f"{stem}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths


# --------------------------------------------------------------------------- any robot
def run_figures(scenario: Scenario, result: SimulationResult) -> dict[str, Figure]:
    """A run's figures, by file stem.

    The paper's robot: the paper's figure set for the law (:func:`paper_figures`). Any other
    robot: :func:`robot_figures`.
    """
    if not isinstance(scenario.robot, MobileManipulator):
        return robot_figures(scenario, result)
    assert scenario.interaction is not None  # the paper's robot sees its target
    assert scenario.sensors.camera is not None
    robot = scenario.robot
    limits = scenario.params.bounds.limits.tolist() if scenario.params.bounds else []
    ctx = FigureContext(
        law=scenario.config.controller.law,
        scene=scenario.scene,
        envelopes=envelopes(scenario),
        distance_from=distance_reference(scenario) or "",
        Dx=robot.parameters.Dx,
        footprint=Footprint(robot.footprint) if robot.footprint is not None else None,
        intrinsics=scenario.sensors.camera.intrinsics,
        s_star=scenario.interaction.s_star,
        bounds=dict(zip(robot.input_names, limits, strict=False)),
        title=scenario.config.name,
        robot=robot,
    )
    return paper_figures(result.log, ctx)


def robot_figures(scenario: Scenario, result: SimulationResult) -> dict[str, Figure]:
    """Each task's ``||e||``, the joints against their limits, a base's path, the image.

    The image features where the scene has a target; the path of a planar or unicycle base.
    """
    figures: dict[str, Figure] = {}
    camera = scenario.sensors.camera
    if scenario.interaction is not None and camera is not None:
        figures["features"] = features_figure(
            result.log, camera.intrinsics, scenario.interaction.s_star, scenario.config.name
        )
    title = scenario.config.name
    fig, ax = plt.subplots(figsize=(7.0, 3.6), constrained_layout=True)
    for label in scenario.task_labels:
        ax.semilogy(result.t, np.maximum(result.log[f"e_{label}"], 1e-12), lw=1.4, label=label)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("||e||")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    ax.set_title(f"Task errors ({title})")
    figures["task_errors"] = fig

    robot = scenario.robot
    limits = robot.position_limits()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.0, 5.6), constrained_layout=True)
    if len(limits.configuration_indices):
        span = limits.upper - limits.lower
        where = (result.q[:, limits.configuration_indices] - limits.lower) / span
        top.plot(result.t, where, lw=1.0)
        for edge in (0.0, 1.0):
            top.axhline(edge, color="#C44E52", ls="--", lw=0.8)
        top.set_ylabel("(q - q_min) / (q_max - q_min)")
    top.set_title(f"Joints within their limits ({title})")
    top.grid(alpha=0.3)
    velocity = robot.velocity_limits()
    finite = np.isfinite(velocity)
    if finite.any():
        bottom.plot(result.t, result.qdot[:, finite] / velocity[finite], lw=1.0)
        for edge in (-1.0, 1.0):
            bottom.axhline(edge, color="#C44E52", ls="--", lw=0.8)
        bottom.set_ylabel("qdot / qdot_max")
    bottom.set_xlabel("t (s)")
    bottom.grid(alpha=0.3)
    figures["joints"] = fig
    if robot.base in ("planar", "unicycle"):
        figures["base"] = _base_figure(scenario, result)
    return figures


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
    draw_obstacles(ax, scenario.scene.obstacles)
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
        ax.plot(result.t, np.where(np.isfinite(laser), laser, np.nan), color=_BASE, lw=1.2)
        for (name, value), colour in zip(envelopes(scenario).items(), _ENVELOPES, strict=False):
            ax.axhline(value, color=colour, ls="--", lw=0.9, label=f"{name} = {value:g} m")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("d (m), from the laser")
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
        ax.set_title("The closest obstacle")
    return fig
