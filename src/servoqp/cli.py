"""The ``servoqp`` command line.

Exit codes: 0 on success, 2 on a user's mistake (bad file, bad value: a message, no traceback),
1 on an internal error.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import click
import numpy as np

from servoqp.exceptions import ServoqpError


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
@click.option("--urdf", type=click.Path(path_type=Path), default=None, help="URDF file.")
@click.option(
    "--planar-config",
    type=click.Path(path_type=Path),
    default=None,
    help="Planar-configuration YAML (default: robot_description/planar_config.yaml).",
)
def info(urdf: Path | None, planar_config: Path | None) -> None:
    """Show the robot: its parameters and its Jacobian at the home configuration."""
    from servoqp.robot import INPUT_NAMES, load_robot

    robot = load_robot(urdf=urdf, planar_config=planar_config)
    params = robot.parameters
    q = robot.home_configuration()
    click.echo(f"Robot: {robot.urdf_path}")
    click.echo(f"Planar configuration: {robot.config.where}")
    locked = ", ".join(f"{k} = {v:.4f} rad" for k, v in robot.config.locked_joints.items())
    click.echo(f"Locked joints: {locked}")
    click.echo(f"Controlled joints: q1 = {robot.config.q1_joint}, q5 = {robot.config.q5_joint}")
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
    click.echo(f"Home configuration q = [x, y, theta, q1, q5] = {np.round(q, 4).tolist()}")
    rows = ("V_xc", "V_zc", "Omega_yc")
    J = robot.camera_jacobian(q)
    click.echo(
        _matrix("J_arm from Pinocchio (LOCAL frame Jacobian x input map)", J, INPUT_NAMES, rows)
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


@cli.command()
@click.argument("config", type=click.Path(path_type=Path))
@click.option(
    "--out",
    type=click.Path(path_type=Path),
    default=None,
    help="Output directory (default: runs/<scenario name>).",
)
@click.option("--no-figures", is_flag=True, help="Skip the figures.")
@click.option("--quiet", is_flag=True, help="No progress bar, only the summary line.")
def run(config: Path, out: Path | None, no_figures: bool, quiet: bool) -> None:
    """Run the scenario CONFIG and write its log, summary and figures."""
    from servoqp.config.loader import load_scenario
    from servoqp.sim.runner import run_scenario
    from servoqp.sim.scenario import build_scenario

    scenario_config = load_scenario(config)
    scenario = build_scenario(scenario_config, base_dir=config.parent, source=config)
    directory = out if out is not None else Path("runs") / scenario_config.name
    output = run_scenario(scenario, directory, progress=not quiet, figures=not no_figures)
    m = output.summary["metrics"]

    def show(value: float | None, unit: str = "", digits: int = 3) -> str:
        return "n/a" if value is None else f"{value:.{digits}f}{unit}"

    click.echo(
        f"{scenario_config.name}: {m['status']} after {m['simulated_time_s']:.1f} s simulated "
        f"({m['wall_time_s']:.2f} s wall); min d {show(m['min_distance'], ' m')}, final "
        f"||s - s*|| {show(m['final_feature_error'], '', 6)}, "
        f"min |det J_T| {show(m['min_abs_det_JT'])}"
    )
    if m["message"]:
        click.echo(f"  {m['message']}")
    click.echo(f"  outputs in {directory}/ (summary.json, log.csv, figures/)")


SCENARIOS_DIR = (Path(__file__).resolve().parent / "configs").resolve()
"""The bundled scenarios (``configs/`` of the repository, shipped with the package)."""


@cli.command()
@click.argument("configs", nargs=-1, required=True, type=click.Path(path_type=Path))
def check(configs: tuple[Path, ...]) -> None:
    """Validate each scenario CONFIG (schema, robot, sensors, controller) without running it.

    Exit code 2, with every problem named by file and key path, if any is invalid.
    """
    from servoqp.config.loader import load_scenario
    from servoqp.sim.scenario import build_scenario

    failures = []
    for path in configs:
        try:
            config = load_scenario(path)
            scenario = build_scenario(config, base_dir=path.parent, source=path)
        except ServoqpError as exc:
            failures.append(f"{path}: invalid\n  {exc}")
            continue
        click.echo(
            f"{path}: ok ({config.controller.law}, {scenario.params.steps} steps of "
            f"{scenario.params.dt} s, {len(scenario.scene.obstacles)} obstacles)"
        )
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
    from servoqp.config.loader import load_scenario
    from servoqp.sim.compare import compare_scenarios
    from servoqp.sim.scenario import build_scenario

    scenarios = [
        build_scenario(load_scenario(path), base_dir=path.parent, source=path) for path in configs
    ]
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

    paths = sorted(SCENARIOS_DIR.glob("*.yaml"))
    if not paths:
        raise ServoqpError(f"no bundled scenarios in {SCENARIOS_DIR}.")
    width = max(len(p.stem) for p in paths)
    for path in paths:
        data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
        law = (data.get("controller") or {}).get("law", "?")
        description = " ".join(str(data.get("description", "")).split())
        click.echo(f"{path.stem:<{width}}  {law:<11} {description}")
    click.echo(f"\n(in {SCENARIOS_DIR}; run one with: servoqp run {SCENARIOS_DIR}/<name>.yaml)")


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

    from servoqp.config.schema import ScenarioConfig

    text = json.dumps(ScenarioConfig.model_json_schema(by_alias=True), indent=2)
    if out is None:
        click.echo(text)
    else:
        out.write_text(text + "\n", encoding="utf-8")
        click.echo(f"schema written to {out}")


def main() -> None:
    """Entry point: run the CLI, turning servoqp errors into a message and exit code 2."""
    try:
        cli.main(standalone_mode=False)
    except click.exceptions.Abort:
        click.echo("Aborted.", err=True)
        sys.exit(1)
    except click.ClickException as exc:
        exc.show()
        sys.exit(2)
    except ServoqpError as exc:
        click.echo(f"error: {exc}", err=True)
        sys.exit(2)
    except click.exceptions.Exit as exc:
        sys.exit(exc.exit_code)
