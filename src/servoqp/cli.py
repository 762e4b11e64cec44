"""The ``servoqp`` command line.

Exit codes: 0 on success, 2 on a user's mistake (bad file, bad value: a message, no traceback),
3 for a run that did not complete (collided, solver_failed, control_error, sensor_fault,
target_lost, task_unevaluable, stalled: its outputs are written), 1 on an internal error.
"""

from __future__ import annotations

import math
import os
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import click
import numpy as np

from servoqp.exceptions import ConfigError, ServoqpError


def _matrix(name: str, matrix: np.ndarray, columns: tuple[str, ...], rows: tuple[str, ...]) -> str:
    width = 11
    head = " " * 10 + "".join(f"{c:>{width}}" for c in columns)
    lines = [f"{name}:", head]
    for label, row in zip(rows, matrix, strict=True):
        lines.append(f"{label:>10}" + "".join(f"{value:>{width}.5f}" for value in row))
    return "\n".join(lines)


@click.group()
@click.version_option(package_name="servoqp")
def cli() -> None:
    """servoqp: sensor-based, QP-based whole-body control of robots."""


@cli.command()
@click.argument("robot_name", metavar="[ROBOT]", required=False, default=None)
@click.option(
    "--base",
    type=click.Choice(["fixed", "floating", "planar", "unicycle"]),
    default=None,
    help="With ROBOT: its base (default: fixed for a URDF, as example-robot-data says for its "
    "robots).",
)
@click.option(
    "--posture",
    default="neutral",
    show_default=True,
    help="With ROBOT: the posture the frames are shown at (neutral or an SRDF's).",
)
@click.option(
    "--urdf", type=click.Path(path_type=Path), default=None, help="The paper robot's URDF file."
)
@click.option(
    "--planar-config",
    type=click.Path(path_type=Path),
    default=None,
    help="The paper robot's planar-configuration YAML (default: "
    "robot_description/planar_config.yaml).",
)
def info(
    robot_name: str | None,
    base: str | None,
    posture: str,
    urdf: Path | None,
    planar_config: Path | None,
) -> None:
    """Show a robot: ROBOT a URDF file or an example-robot-data name.

    With ROBOT: its joints and limits, inputs, postures, frames (and where their z axes point)
    and collision geometry, in tables. Without: the paper's robot, its parameters and its
    Jacobian at the home configuration.
    """
    if robot_name is not None:
        _robot_info(robot_name, base, posture)
        return
    from servoqp.robot import PaperShape, load_robot

    model = load_robot(urdf=urdf, planar_config=planar_config)
    robot = PaperShape(model)
    params = robot.parameters
    q = robot.home()
    click.echo(f"Robot: {model.urdf_path}")
    click.echo(f"Planar configuration: {model.description_file}")
    locked = ", ".join(f"{k} = {v:.4f} rad" for k, v in model.locked_joints.items())
    click.echo(f"Locked joints: {locked}")
    click.echo(f"Controlled joints: q1 = {robot.frames.q1}, q5 = {robot.frames.q5}")
    click.echo("")
    click.echo("Parameters of eq. (1) (m):")
    click.echo(f"  Dx = {params.Dx:.4f}   d1 = {params.d1:.4f}   d2 = {params.d2:.4f}")
    c1, c2 = params.camera_offset
    click.echo(f"  O6C in F0 at q1 = q5: ({c1:.4f}, {c2:.4f})")
    click.echo(f"  camera height = {params.camera_height:.4f}")
    lx, ly = params.laser_position
    click.echo(f"  laser at ({lx:.4f}, {ly:.4f}) in F_M, height {params.laser_height:.4f}")
    limits = robot.joint_limits()
    for i, joint in enumerate(("q1", "q5")):
        click.echo(
            f"  {joint} in [{limits.lower[i]:.3f}, {limits.upper[i]:.3f}] rad,"
            f" |{joint}dot| <= {limits.velocity[i]:.2f} rad/s"
        )
    click.echo("")
    state = np.round(robot.state(q), 4).tolist()
    click.echo(f"Home configuration [x, y, theta, q1, q5] = {state}")
    rows = ("V_xc", "V_zc", "Omega_yc")
    J = robot.camera_jacobian(q)
    click.echo(
        _matrix(
            "J_arm from Pinocchio (LOCAL frame Jacobian x input map)",
            J,
            tuple(model.input_names),
            rows,
        )
    )
    gap = float(np.max(np.abs(J - robot.paper_jacobian(q))))
    click.echo(f"max |J_pinocchio - J_eq.(1)| = {gap:.2e}")
    det = float(np.linalg.det(J[:, :3]))
    click.echo(f"det(J_arm[:, :3]) = {det:.6f}  (footnote 3: -Dx = {-params.Dx:.6f})")
    pose = robot.camera_pose(q)
    heading = round(math.degrees(math.atan2(pose[1, 2], pose[0, 2])), 1) + 0.0
    click.echo(
        f"Camera at {np.round(pose[:3, 3], 4).tolist()} m, optical axis heading {heading:.1f} deg"
    )


VIEWERS = ("none", "meshcat", "html")


def checked_output(path: Path, option: str, kind: str) -> Path:
    """``path``, once it can be written as a ``kind`` (``directory`` or ``file``).

    Checked before anything runs, so that a mistake costs no run and leaves nothing behind: the
    path is not the other kind, no part of the way to it is a file, and the nearest directory
    that exists on the way can be written in.

    Raises:
        ServoqpError: ``--out PATH: ...`` naming what is wrong.
    """
    if path.exists():
        if kind == "directory" and not path.is_dir():
            raise ServoqpError(f"{option} {path}: a file is there; give a directory.")
        if kind == "file" and path.is_dir():
            raise ServoqpError(f"{option} {path}: a directory is there; give a file's path.")
    existing = path if path.exists() else path.parent
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise ServoqpError(f"{option} {path}: {existing} is a file, not a directory.")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise ServoqpError(f"{option} {path}: {existing} cannot be written in.")
    try:  # as the outputs will be (os.access says yes to root on /proc, to a read-only mount)
        os.rmdir(tempfile.mkdtemp(prefix=".servoqp-probe-", dir=existing))
    except OSError as exc:
        raise ServoqpError(
            f"{option} {path}: {existing} cannot be written in ({exc.strerror or exc})."
        ) from None
    return path


def _robot_info(name: str, base: str | None, posture: str) -> None:
    """``servoqp info ROBOT``: any robot, in tables."""
    import pinocchio as pin

    from servoqp.exceptions import RobotDescriptionError
    from servoqp.robot import RobotModel
    from servoqp.robot.collision import CollisionGeometry, summary

    path = Path(name)
    if path.suffix == ".urdf" or path.exists():
        robot = RobotModel.from_urdf(path, base=base or "fixed")  # type: ignore[arg-type]
    else:
        robot = RobotModel.from_example_robot_data(name, base=base)  # type: ignore[arg-type]
    model = robot.model
    q = robot.reference_configuration(posture)
    click.echo(f"Robot: {robot.name} ({Path(robot.source).resolve()}), base: {robot.base}")
    click.echo(
        f"Configuration: nq = {robot.nq}; inputs: {robot.nu} ({', '.join(robot.input_names)})"
    )
    click.echo(f"Postures: {', '.join(robot.posture_names())}")
    click.echo("")
    rows = [("joint", "type", "lower", "upper", "velocity")]
    first = 1 if robot.base == "fixed" else 2
    for joint_id in range(first, model.njoints):
        joint = model.joints[joint_id]
        kind = _joint_kind(joint.shortname().removeprefix("JointModel"))
        lower = model.lowerPositionLimit[joint.idx_q : joint.idx_q + joint.nq]
        upper = model.upperPositionLimit[joint.idx_q : joint.idx_q + joint.nq]
        velocity = model.velocityLimit[joint.idx_v : joint.idx_v + joint.nv]
        limited = joint.nq == 1 and np.isfinite(lower[0]) and np.isfinite(upper[0])
        rows.append((
            str(model.names[joint_id]), kind,
            f"{lower[0]:.4g}" if limited else "-", f"{upper[0]:.4g}" if limited else "-",
            f"{velocity[0]:.4g}" if joint.nv == 1 else "-",
        ))  # fmt: skip
    click.echo("Joints (limits in rad or m, velocities in rad/s or m/s, from the URDF):")
    click.echo(_table(rows))
    click.echo("")
    click.echo(f"Frames at posture '{posture}' (position in the world, m; z axis in the world):")
    frames = [("frame", "type", "position", "z axis")]
    for frame in model.frames:
        if frame.type not in (pin.FrameType.BODY, pin.FrameType.OP_FRAME):
            continue
        placement = robot.frame_placement(q, frame.name)
        z = placement.rotation[:, 2]
        frames.append((
            frame.name, "link" if frame.type == pin.FrameType.BODY else "frame",
            " ".join(f"{v + 0.0:+.3f}" for v in placement.translation),
            " ".join(f"{round(v, 2) + 0.0:+.2f}" for v in z),
        ))  # fmt: skip
    click.echo(_table(frames))
    click.echo("")
    if robot.footprint is not None:
        corners = robot.footprint
        low, high = corners.min(axis=0), corners.max(axis=0)
        click.echo(
            f"Footprint (the base's outline, m): {len(corners)} corners, x {low[0]:+.3f} to "
            f"{high[0]:+.3f}, y {low[1]:+.3f} to {high[1]:+.3f}, within "
            f"{float(np.max(np.hypot(*corners.T))):.3f} of the base's origin"
        )
        click.echo("")
    try:
        geometry = CollisionGeometry.from_robot(robot)
    except RobotDescriptionError as exc:
        reason = str(exc).rstrip(".")
        click.echo(f"Collision geometry: none ({reason}); it runs without link constraints.")
        return
    objects = [("collision object", "on frame", "shape")]
    for item in list(geometry.model.geometryObjects)[: geometry.robot_objects]:
        objects.append((item.name, str(model.frames[item.parentFrame].name),
                        type(item.geometry).__name__))  # fmt: skip
    click.echo(f"Collision geometry: {summary(geometry)}")
    click.echo(_table(objects))


def _joint_kind(short: str) -> str:
    """Pinocchio's joint type, in words: ``RZ`` revolute z, ``RUBY`` continuous y, ..."""
    for prefix, word in (("RUB", "continuous"), ("R", "revolute"), ("P", "prismatic")):
        if short.startswith(prefix) and short[len(prefix) :] in ("X", "Y", "Z", ""):
            axis = short[len(prefix) :].lower()
            return f"{word} {axis}" if axis else f"{word} (its axis)"
    return short.lower()


def _table(rows: Sequence[Sequence[str]]) -> str:
    """Left-aligned columns, the first row a header."""
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    lines = ["  " + "  ".join(cell.ljust(w) for cell, w in zip(row, widths, strict=True))
             for row in rows]  # fmt: skip
    return "\n".join(line.rstrip() for line in lines)


def _meshes_missing(scenario: Any) -> str:
    """What the viewer would miss of the robot's meshes, as a sentence ("" when none)."""
    from servoqp.robot.description import missing_meshes

    urdf = getattr(scenario.robot, "urdf_path", None)
    if urdf is None:
        return ""
    missing = missing_meshes(Path(urdf), scenario.package_dirs)
    if not missing:
        return ""
    return (
        f"{urdf} names {_count(len(missing), 'mesh file')} not on disk (first: {missing[0]}): the "
        "run simulates, but a viewer cannot draw the robot; give the directory holding its "
        "package in robot.package_dirs."
    )


def _show(value: float | None, unit: str = "", digits: int = 3) -> str:
    return "n/a" if value is None else f"{value:.{digits}f}{unit}"


def _wait_in_viewer(url: str, serve_for: float | None) -> None:
    """Keep the meshcat server up: ``serve_for`` seconds, or until Ctrl-C at a terminal.

    Without a terminal and without ``serve_for`` it says that the viewer closes, and how to keep
    it (its URL would be dead at once). The server is stopped by the caller's ``finally``, on a
    signal too (:class:`Terminated`).
    """
    import time

    if serve_for is not None:
        click.echo(f"Replay in the viewer: {url}  (served for {serve_for:g} s, Ctrl-C to stop)")
        deadline = time.monotonic() + serve_for
        try:
            while time.monotonic() < deadline:
                time.sleep(min(0.2, max(deadline - time.monotonic(), 0.0)))
        except KeyboardInterrupt:
            click.echo("")
        return
    if not sys.stdin.isatty():
        click.echo("No terminal to wait at: the viewer closes now (--serve-for SECONDS keeps it).")
        return
    click.echo(f"Replay in the viewer: {url}  (Ctrl-C to close it)")
    try:
        while True:
            time.sleep(0.5)
    except KeyboardInterrupt:
        click.echo("")


class Terminated(BaseException):
    """A SIGTERM or SIGHUP, raised where the program is.

    Every ``finally`` then runs (the meshcat server is stopped), and the exit code says which
    signal (128 + its number). A ``BaseException``, as ``KeyboardInterrupt`` is: no
    ``except Exception`` swallows it.
    """

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


def _raise_terminated(signum: int, _frame: Any) -> None:
    raise Terminated(signum)


SERVE_FOR = click.option(
    "--serve-for",
    type=click.FloatRange(min=0.0, min_open=True),
    default=None,
    metavar="SECONDS",
    help="Serve the meshcat viewer this long, then stop (default: until Ctrl-C at a terminal).",
)


@cli.command()
@click.argument("config", type=click.Path(path_type=Path))
@click.option(
    "--out",
    type=click.Path(path_type=Path),
    default=None,
    help="Output directory (default: runs/<scenario name>).",
)
@click.option(
    "--viewer",
    type=click.Choice(VIEWERS),
    default=None,
    help="meshcat: follow the run live in a browser, then replay it; html: also write "
    "viewer.html (a self-contained 3-D animation); none. Default: the scenario's "
    "outputs.viewer.",
)
@click.option(
    "--realtime",
    is_flag=True,
    help="With --viewer meshcat: run at the wall clock's pace, to watch it as it happens.",
)
@click.option("--no-figures", is_flag=True, help="Skip the figures.")
@click.option("--quiet", is_flag=True, help="No progress bar, only the summary line.")
@click.option(
    "--force",
    is_flag=True,
    help="Replace the finished run already in the output directory (without it, such a "
    "directory is refused and kept).",
)
@click.option(
    "--duration",
    type=float,
    default=None,
    metavar="SECONDS",
    help="Simulate this long instead of the file's simulation.duration (a short trial).",
)
@click.option(
    "--frames",
    is_flag=True,
    help="Also write camera.mp4: the camera's frames with the features measured (green) and "
    "the desired ones (red); the paper's robot.",
)
@SERVE_FOR
def run(
    config: Path,
    out: Path | None,
    viewer: str | None,
    realtime: bool,
    no_figures: bool,
    quiet: bool,
    force: bool,
    duration: float | None,
    frames: bool,
    serve_for: float | None,
) -> None:
    """Run the scenario CONFIG and write its log, summary, figures (and viewer)."""
    from servoqp.runs.runner import load, run_scenario
    from servoqp.sim.summary import envelopes

    if out is not None:  # before the scenario is even read
        checked_output(out, "--out", "directory")
    scenario = load(config, duration=duration)
    name = scenario.config.name
    directory = (
        out if out is not None else checked_output(Path("runs") / name, "--out", "directory")
    )
    from servoqp.runs.runner import OUTPUT_MARKER

    if (directory / OUTPUT_MARKER).is_file() and not force:  # a finished run is kept
        raise ServoqpError(
            f"--out {directory}: holds a finished run ({OUTPUT_MARKER}); --force replaces it, "
            "or give another --out."
        )
    chosen = viewer if viewer is not None else scenario.config.outputs.viewer
    if chosen in ("html", "meshcat"):
        meshes = _meshes_missing(scenario)
        if meshes:  # before the simulation, not after it
            raise ServoqpError(f"--viewer {chosen}: {meshes}")
    if realtime and chosen != "meshcat":
        raise click.UsageError("--realtime paces the live viewer: give it with --viewer meshcat.")
    if frames and (scenario.interaction is None or scenario.sensors.camera is None):
        raise ServoqpError(
            f"--frames: {config} has no camera on a target (scene.target, sensors.camera): the "
            "frames render the target's marker as the camera sees it."
        )
    figures = scenario.config.outputs.figures and not no_figures
    live = None
    if chosen == "meshcat":
        from servoqp.viz.viewer import LiveViewer

        live = LiveViewer(scenario, envelopes(scenario), realtime=realtime)
        click.echo(f"meshcat viewer: {live.url}")
        if sys.stdin.isatty():
            click.echo("Waiting for a browser to open it (Ctrl-C to cancel)...")
            live.vis.wait()
    html = "html" if chosen == "html" else "none"
    try:
        output = run_scenario(
            scenario,
            directory,
            progress=not quiet,
            figures=figures,
            viewer=html,
            observer=live,
            frames=frames,
        )
        m = output.summary["metrics"]
        click.echo(f"{name}: {_summary_line(m)}")
        if m["message"]:
            click.echo(f"  {m['message']}")
        listing = (
            "summary.json, log.csv" + (", figures/" if figures else "")
            + (", camera.mp4" if frames else "")
        )  # fmt: skip
        click.echo(f"  outputs in {directory}/ ({listing})")
        if html == "html":
            click.echo(f"  3-D viewer: {directory / 'viewer.html'} (open it in a browser)")
        if live is not None:
            live.replay(output.result.states, scenario.params.dt)
            _wait_in_viewer(live.url, serve_for)
    finally:
        if live is not None:
            live.close()
    if m["status"] != "completed":  # its outputs are written; the run did not succeed
        sys.exit(NOT_COMPLETED)


NOT_COMPLETED = 3
"""The exit code of a run that ends otherwise than ``completed`` (collided, solver_failed,
control_error, sensor_fault, target_lost, task_unevaluable, stalled): its outputs are written,
and the status says why."""


def _count(n: int, noun: str) -> str:
    """``1 obstacle``, ``3 obstacles``."""
    return f"{n} {noun}" + ("" if n == 1 else "s")


def _summary_line(m: dict[str, Any]) -> str:
    """A run's status and the metrics it has, on one line."""
    parts = []
    if "min_distance" in m:
        parts.append(f"min d {_show(m['min_distance'], ' m')}")
    if m.get("min_link_distance") is not None:
        parts.append(f"nearest links {_show(m['min_link_distance'], ' m')}")
    if "final_feature_error" in m:
        parts.append(f"final ||s - s*|| {_show(m['final_feature_error'], '', 6)}")
    if m.get("min_abs_det_JT") is not None:
        parts.append(f"min |det J_T| {_show(m['min_abs_det_JT'])}")
    if "final_task_errors" in m:
        errors = ", ".join(f"{k} {v:.2e}" for k, v in m["final_task_errors"].items())
        parts.append(f"final ||e||: {errors}")
        parts.append(f"min joint-limit margin {_show(m['min_joint_limit_margin'])}")
    return (
        f"{m['status']} after {m['simulated_time_s']:.1f} s simulated "
        f"({m['wall_time_s']:.2f} s wall); " + "; ".join(parts)
    )


@cli.command()
@click.argument("directory", type=click.Path(path_type=Path))
@click.option(
    "--html",
    type=click.Path(path_type=Path),
    default=None,
    help="Write the replay as one self-contained HTML file instead of serving it.",
)
@SERVE_FOR
def show(directory: Path, html: Path | None, serve_for: float | None) -> None:
    """Replay the finished run in DIRECTORY in meshcat (or write it as HTML).

    The viewer is served until Ctrl-C at a terminal, or for --serve-for SECONDS; without a
    terminal, give one of --serve-for and --html.
    """
    from servoqp.config.loader import load_scenario
    from servoqp.runs.runner import OUTPUT_MARKER, read_states
    from servoqp.sim.scenario import build_scenario
    from servoqp.sim.summary import envelopes

    if html is not None:
        checked_output(html, "--html", "file")
    resolved = directory / "config.resolved.yaml"
    if not (directory / OUTPUT_MARKER).is_file() or not resolved.is_file():
        raise ServoqpError(
            f"{directory}: not the output directory of a finished run (no {OUTPUT_MARKER} or "
            "config.resolved.yaml)."
        )
    if html is None and serve_for is None and not sys.stdin.isatty():
        raise ServoqpError(
            f"show {directory}: no terminal to keep the viewer up at; give --html FILE to write "
            "the replay as one file, or --serve-for SECONDS to serve it that long."
        )
    scenario = build_scenario(load_scenario(resolved), directory, resolved)
    states, dt = read_states(directory, scenario)
    bands = envelopes(scenario)
    if html is not None:
        from servoqp.viz.viewer import write_viewer_html

        write_viewer_html(scenario, states, dt, html, bands)
        click.echo(f"{scenario.config.name}: {len(states)} steps written to {html}")
        return
    from servoqp.viz.meshcat_scene import open_visualizer
    from servoqp.viz.viewer import scene_viewer, stop_server

    vis = None
    try:
        vis = open_visualizer()
        viewer = scene_viewer(vis, scenario, states, bands)
        frames = viewer.animate(states, dt).frames
        click.echo(f"{scenario.config.name}: {len(states)} steps, {frames} frames at {vis.url()}")
        _wait_in_viewer(vis.url(), serve_for)
    finally:
        if vis is not None:
            stop_server(vis)


def _is_campaign(path: Path) -> bool:
    """Whether a file is a campaign's (its top-level keys base and controllers)."""
    from servoqp.config.loader import find_file, load_yaml

    data = load_yaml(find_file(path))
    return isinstance(data, dict) and {"base", "controllers"} <= set(data)


def _checked_campaign(path: Path) -> str:
    """A campaign checked as ``servoqp campaign`` does before it runs: what it holds."""
    from servoqp.campaigns.campaign import schedule
    from servoqp.campaigns.spec import load_campaign

    spec, base_dir = load_campaign(path)
    try:
        runs = schedule(spec, base_dir).total  # every controller built on the first scene
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from None
    return (
        f"campaign: {_count(spec.scenes, 'scene')} x {_count(len(spec.controllers), 'controller')}"
        f", {_count(runs, 'run')}"
    )


@cli.command()
@click.argument("configs", nargs=-1, required=True, type=click.Path(path_type=Path))
def check(configs: tuple[Path, ...]) -> None:
    """Validate each scenario CONFIG (schema, robot, sensors, controller) without running it.

    A campaign file (its keys base and controllers) is checked as a campaign: its schema, its
    base scenario, and every controller on its first scene. Exit code 2, with every problem
    named by file and key path, if any is invalid.
    """
    from servoqp.runs.runner import load

    failures = []
    for path in configs:
        try:
            if _is_campaign(path):
                click.echo(f"{path}: ok ({_checked_campaign(path)})")
                continue
            scenario = load(path)
        except ServoqpError as exc:
            message = str(exc)
            if "\n" in message:  # every error of the file, one a line
                failures.append(f"{path}: invalid\n  {message}")
            else:
                failures.append(f"{path}: invalid: {message.removeprefix(f'{path}: ')}")
            continue
        tasks = getattr(scenario.controller, "tasks", None)
        law = (
            scenario.config.controller.law
            if tasks is None
            else f"{len(tasks)} tasks in {scenario.controller.mode} mode"  # type: ignore[attr-defined]
        )
        click.echo(
            f"{path}: ok ({scenario.robot.name}, {law}, {scenario.params.steps} steps of "
            f"{scenario.params.dt} s, {_count(len(scenario.scene.obstacles), 'obstacle')})"
        )
        meshes = _meshes_missing(scenario)
        if meshes:  # it runs; the viewer cannot draw it
            click.echo(f"{path}: warning: {meshes}", err=True)
    if failures:
        for failure in failures:
            click.echo(failure, err=True)
        raise SystemExit(2)


@cli.command()
@click.argument("configs", nargs=-1, required=True, type=click.Path(path_type=Path))
@click.option(
    "--out",
    type=click.Path(path_type=Path),
    default=Path("runs/compare"),
    show_default=True,
    help="Output directory.",
)
@click.option("--no-figures", is_flag=True, help="Skip the overlaid figures.")
@click.option("--quiet", is_flag=True, help="No progress bars.")
def compare(configs: tuple[Path, ...], out: Path, no_figures: bool, quiet: bool) -> None:
    """Run several scenarios (e.g. one scene under several controllers) and compare them.

    Writes compare.md, compare.csv, overlaid figures and each run's outputs. Every CONFIG is
    checked before anything runs.
    """
    from servoqp.runs.compare import compare_scenarios
    from servoqp.runs.runner import load

    checked_output(out, "--out", "directory")
    scenarios = [load(path) for path in configs]
    result = compare_scenarios(scenarios, out, figures=not no_figures, progress=not quiet)
    click.echo((out / "compare.md").read_text(encoding="utf-8").rstrip())
    click.echo(
        f"\n{len(result.labels)} runs compared; outputs in {out}/ (compare.md, "
        "compare.csv, figures/, runs/)"
    )


@cli.command(name="list")
def list_scenarios() -> None:
    """List the bundled scenarios, with their law and description."""
    import yaml

    from servoqp.config.loader import BUNDLED

    paths = sorted(BUNDLED.glob("*.yaml"))
    if not paths:
        raise ServoqpError(f"no bundled scenarios in {BUNDLED}.")
    width = max(len(p.stem) for p in paths)
    for path in paths:
        data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
        law = (data.get("controller") or {}).get("law", "?")
        description = " ".join(str(data.get("description", "")).split())
        click.echo(f"{path.stem:<{width}}  {law:<11} {description}")
    click.echo(
        f"\n(in {BUNDLED}; run one by its name from anywhere: servoqp run <name>; the "
        "campaigns: servoqp campaign clutter --out DIR)"
    )


@cli.command()
@click.option(
    "--out",
    type=click.Path(path_type=Path),
    default=None,
    help="Write the schema to this file (default: print it).",
)
def schema(out: Path | None) -> None:
    """The JSON schema of scenario files, for editors (YAML language servers, VS Code)."""
    import json

    from pydantic import TypeAdapter

    from servoqp.config.schema import ScenarioConfig

    if out is not None:
        checked_output(out, "--out", "file")
    document = TypeAdapter(ScenarioConfig).json_schema(by_alias=True)
    document["title"] = "servoqp scenario"
    document["description"] = (
        "A scenario of the paper's robot (robot.type: paper, the default) or of any robot "
        "(robot.type: urdf)."
    )
    text = json.dumps(document, indent=2)
    if out is None:
        click.echo(text)
    else:
        out.write_text(text + "\n", encoding="utf-8")
        click.echo(f"schema written to {out}")


class TruncatedSourceError(ServoqpError):
    """A video that ends before the frames its header announces (exit 3: data lost)."""


def _image_size(path: Path) -> tuple[int, int] | None:
    """An image file's ``(width, height)`` from its header alone.

    ``None``: not one Pillow reads (OpenCV then says whether it can).
    """
    from PIL import Image

    limit = Image.MAX_IMAGE_PIXELS  # Pillow's guard refuses to name a huge image's size
    Image.MAX_IMAGE_PIXELS = None
    try:
        with Image.open(path) as image:  # reads the header, decodes nothing
            width, height = image.size
            return int(width), int(height)
    except (OSError, ValueError):
        return None
    finally:
        Image.MAX_IMAGE_PIXELS = limit


def _frames(source: str, expected: tuple[int, int]) -> Any:
    """The frames of ``source``: a camera's index, a video file or a folder of images, in order.

    ``expected``: the camera's ``(width, height)``. A folder's image of another size is given
    as its name and size (not decoded); a video or camera of another size is refused.

    Raises:
        ServoqpError: a source that cannot be opened, with what was tried.
    """
    from servoqp.sensors.fiducial import opencv

    cv2 = opencv()
    path = Path(source)
    if path.is_dir():
        images = sorted(
            p for p in path.iterdir() if p.suffix.lower() in (".png", ".jpg", ".jpeg", ".bmp")
        )
        if not images:
            raise ServoqpError(f"detect {source}: a folder without images (.png, .jpg, .bmp).")
        for image in images:
            size = _image_size(image)  # from its header: an image of another size is not decoded
            if size is not None and size != expected:
                yield image.name, size
                continue
            frame = cv2.imread(str(image), cv2.IMREAD_GRAYSCALE)
            if frame is None:
                raise ServoqpError(f"detect {source}: {image.name} is not an image OpenCV reads.")
            yield image.name, frame
        return
    if source.isdigit():
        capture = cv2.VideoCapture(int(source))
        what = f"camera {source}"
    elif path.is_file():
        size = _image_size(path)  # an image file: its size from its header, before decoding
        if size is not None and size != expected:
            raise ServoqpError(
                f"detect {source}: the image is {size[0]} x {size[1]} px; the scenario's camera "
                f"is {expected[0]} x {expected[1]}."
            )
        capture = cv2.VideoCapture(str(path))
        what = f"video {path}"
    else:
        raise ServoqpError(
            f"detect {source}: neither a camera index, a video file nor a folder of images."
        )
    if not capture.isOpened():
        raise ServoqpError(f"detect {source}: OpenCV cannot open the {what}.")
    width = int(capture.get(cv2.CAP_PROP_FRAME_WIDTH))
    height = int(capture.get(cv2.CAP_PROP_FRAME_HEIGHT))
    if width and height and (width, height) != expected:  # refused before a frame is decoded
        capture.release()
        raise ServoqpError(
            f"detect {source}: the {what}'s frames are {width} x {height} px; the scenario's "
            f"camera is {expected[0]} x {expected[1]}."
        )
    announced = int(capture.get(cv2.CAP_PROP_FRAME_COUNT)) if path.is_file() else 0
    k = 0
    try:
        while True:
            ok, frame = capture.read()
            if not ok:
                break
            if frame.ndim == 3:
                frame = cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY)
            yield f"frame {k}", frame
            k += 1
    finally:
        capture.release()
    if k < announced:  # the file ended before the frames its header counts
        raise TruncatedSourceError(
            f"detect {source}: the video is truncated: {k} of the {announced} frames its header "
            "announces could be read."
        )


@cli.command()
@click.argument("source")
@click.option(
    "--scenario",
    default="paper_method2",
    show_default=True,
    help="The scenario whose marker (sensors.camera.marker), intrinsics and desired image s* "
    "are used.",
)
@click.option("--max-frames", type=click.IntRange(min=1), default=None, help="Stop after N.")
def detect(source: str, scenario: str, max_frames: int | None) -> None:
    """Find the marker in real frames: SOURCE a camera index (0), a video file or a folder.

    Prints, per frame, the four corners (px, in the target's order) and the task error
    ||s - s*|| against the scenario's desired image, or that the marker is not there: check a
    printed marker in front of a webcam before closing any loop.
    """
    from servoqp.runs.runner import load
    from servoqp.sensors.fiducial import MarkerDetector, MarkerSpec

    built = load(scenario)
    camera = built.sensors.camera
    if camera is None or built.interaction is None or built.config.sensors.camera is None:
        raise ServoqpError(f"detect --scenario {scenario}: a scenario of the paper's robot.")
    c = built.config.sensors.camera.marker
    detector = MarkerDetector(MarkerSpec(c.dictionary, c.id, c.border))
    intrinsics = camera.intrinsics
    s_star = built.interaction.s_star
    folder = Path(source).is_dir()
    seen = found = skipped = 0
    try:
        for name, frame in _frames(source, (intrinsics.width, intrinsics.height)):
            width, height = frame if isinstance(frame, tuple) else frame.shape[::-1]
            if (width, height) != (intrinsics.width, intrinsics.height):
                size = (
                    f"{name} is {width} x {height} px; the scenario's camera is "
                    f"{intrinsics.width} x {intrinsics.height}"
                )
                if not folder:  # a camera's or a video's frames are all of one size
                    raise ServoqpError(f"detect {source}: {size}.")
                click.echo(f"skipped: {size}.", err=True)  # one odd image in a folder
                skipped += 1
                continue
            seen += 1
            corners = detector.detect(frame)
            if corners is None:
                click.echo(f"{name}: marker {c.id} ({c.dictionary}) not found")
            else:
                found += 1
                s = intrinsics.to_normalized(corners)
                error = float(np.linalg.norm(s - s_star))
                listed = "  ".join(f"{u:.2f} {v:.2f}" for u, v in corners)
                click.echo(f"{name}: corners (u v, px) {listed}; ||s - s*|| {error:.4f}")
            if max_frames is not None and seen >= max_frames:
                break
    except TruncatedSourceError as exc:
        click.echo(f"{found} of {seen} frames with the marker.")
        click.echo(f"error: {exc}", err=True)
        sys.exit(3)
    also = f" ({skipped} image{'s' if skipped > 1 else ''} of another size skipped)"
    click.echo(f"{found} of {seen} frames with the marker{also if skipped else ''}.")


@cli.command()
@click.option("--out", type=click.Path(path_type=Path), required=True, help="The PNG to write.")
@click.option(
    "--scenario",
    default="paper_method2_detection",
    show_default=True,
    help="The scenario whose marker (sensors.camera.marker) and target side are printed.",
)
@click.option(
    "--dpi",
    type=click.IntRange(50, 1200),
    default=300,
    show_default=True,
    help="Print resolution.",
)
def marker(out: Path, scenario: str, dpi: int) -> None:
    """Write the scenario's marker as a PNG to print at 100 %: its square the target's side."""
    from PIL import Image

    from servoqp.runs.runner import load
    from servoqp.sensors.fiducial import MarkerSpec

    checked_output(out, "--out", "file")
    built = load(scenario)
    camera = built.config.sensors.camera
    target = built.config.scene.target
    if camera is None or target is None:
        raise ServoqpError(f"marker --scenario {scenario}: a scenario with a camera's target.")
    c = camera.marker
    spec = MarkerSpec(c.dictionary, c.id, c.border)
    side = round(target.side / 0.0254 * dpi)  # the target's side, m, at dpi dots per inch
    if not 50 <= side <= MAX_MARKER_PIXELS:
        raise ServoqpError(
            f"marker: a {target.side:g} m square at {dpi} dpi is {side} px; 50 to "
            f"{MAX_MARKER_PIXELS} px (another --dpi)."
        )
    sheet = spec.sheet(side)
    Image.fromarray(sheet).save(out, dpi=(dpi, dpi))
    click.echo(
        f"{out}: {c.dictionary} id {c.id}, a {target.side:g} m square ({side} px) with a white "
        f"border of {c.border:g} of its side round it, {sheet.shape[0]} px at {dpi} dpi: print "
        "it at 100 % (no scaling to the page)."
    )


MAX_MARKER_PIXELS = 20_000
"""The widest marker ``servoqp marker`` draws, px (a 0.5 m square at 1016 dpi)."""


@cli.command()
@click.argument("spec_file", metavar="SPEC", type=click.Path(path_type=Path))
@click.option(
    "--out",
    type=click.Path(path_type=Path),
    required=True,
    help="The campaign's directory: campaign.sqlite, report.md, figures/, reproducers/.",
)
@click.option("--resume", is_flag=True, help="Go on with the campaign already in --out.")
@click.option(
    "--workers",
    type=click.IntRange(min=1),
    default=None,
    help="Processes of the local pool, or of a local Dask or Ray cluster (default and most: "
    "the machine's cores; with --address, at most 4096).",
)
@click.option(
    "--engine",
    type=click.Choice(["local", "dask", "ray"]),
    default="local",
    show_default=True,
    help="Where the runs go: a local process pool, Dask, Ray.",
)
@click.option(
    "--address",
    default=None,
    help="The cluster's address (dask: tcp://HOST:PORT; ray: HOST:PORT); default: a "
    "local cluster of --workers processes.",
)
@click.option(
    "--scenes",
    type=click.IntRange(min=1),
    default=None,
    help="Run only the campaign's first N scenes (the rest may follow with --resume).",
)
@click.option(
    "--controllers",
    default=None,
    help="Run only these of the campaign's controllers, comma-separated (the rest may follow "
    "with --resume).",
)
@click.option("--quiet", is_flag=True, help="No progress bar.")
def campaign(
    spec_file: Path, out: Path, resume: bool, workers: int | None, engine: str,
    address: str | None, scenes: int | None, controllers: str | None, quiet: bool,
) -> None:  # fmt: skip
    """Run the campaign SPEC: random scenes under each controller, a row per run, a report.

    Rows are committed to OUT/campaign.sqlite as runs finish: a campaign killed at any moment
    goes on with --resume, losing and repeating nothing. Exit code 0 when every run could be
    run (whatever its success), 2 on a mistake in SPEC.
    """
    from servoqp.campaigns.campaign import default_workers, run_campaign
    from servoqp.campaigns.report import write_report
    from servoqp.campaigns.spec import load_campaign

    checked_output(out, "--out", "directory")
    spec, base_dir = load_campaign(spec_file)
    try:
        store = run_campaign(
            spec, base_dir, out, resume=resume, workers=workers or default_workers(),
            engine=engine, address=address, quiet=quiet, scenes=scenes,
            controllers=[c.strip() for c in controllers.split(",")] if controllers else None,
        )  # fmt: skip
    except ConfigError as exc:  # a mistake in the file, found as its scenes are drawn: name it
        text = str(exc)
        located = text if text.startswith(str(spec_file)) else f"{spec_file}: {text}"
        raise ConfigError(located) from None
    rows = store.rows()
    store.close()
    report = write_report(spec, base_dir, rows, out)
    errors = [r for r in rows if r["status"] == "error"]
    click.echo(f"{len(rows)} runs in {out / 'campaign.sqlite'}; report: {report}")
    if errors:
        click.echo(f"{len(errors)} run(s) raised an error: {errors[0]['reason']}", err=True)
        sys.exit(1)


def _signal_within(exc: BaseException) -> BaseException | None:
    """The Ctrl-C or :class:`Terminated` an error was raised from, if any.

    A signal that lands while C code calls back into Python (numba loading a compiled kernel)
    comes out as a ``SystemError`` whose cause is the signal's exception.
    """
    seen: BaseException | None = exc
    while seen is not None:
        if isinstance(seen, (KeyboardInterrupt, Terminated)):
            return seen
        seen = seen.__cause__ or seen.__context__
    return None


def main() -> None:
    """Entry point: run the CLI, turning servoqp errors into a message and exit code 2.

    SIGTERM and SIGHUP end it as Ctrl-C does, through every ``finally`` (a meshcat server it
    started is stopped), with the exit code ``128 + signal`` (Ctrl-C: 130; 1 is an internal
    error). Ctrl-C where a command waits for it (a viewer served until then) ends it with 0.
    """
    import signal

    for name in ("SIGTERM", "SIGHUP"):
        if hasattr(signal, name):
            signal.signal(getattr(signal, name), _raise_terminated)
    try:
        try:
            cli.main(standalone_mode=False)
        except SystemError as exc:  # a signal raised inside a C callback (numba's cache loader)
            signalled = _signal_within(exc)
            if signalled is None:
                raise
            raise signalled from None
    except Terminated as exc:
        click.echo(f"Stopped by {signal.Signals(exc.signum).name}.", err=True)
        sys.exit(128 + exc.signum)
    except (click.exceptions.Abort, KeyboardInterrupt):  # click's Abort is its Ctrl-C
        click.echo("Stopped by SIGINT (Ctrl-C).", err=True)
        sys.exit(128 + signal.SIGINT)
    except click.ClickException as exc:
        exc.show()
        sys.exit(2)
    except ServoqpError as exc:
        click.echo(f"error: {exc}", err=True)
        sys.exit(2)
    except OSError as exc:  # the system refused a path (a full disk, a permission): no traceback
        where = f" ({exc.filename})" if exc.filename else ""
        click.echo(f"error: {exc.strerror or exc}{where}", err=True)
        sys.exit(2)
    except click.exceptions.Exit as exc:
        sys.exit(exc.exit_code)
