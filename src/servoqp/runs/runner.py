"""Run a scenario and write its outputs.

The outputs are ``config.resolved.yaml``, ``log.csv``, ``summary.json`` and ``figures/*.png``.

The outputs are written into a temporary directory beside ``DIR`` and moved into place only when
complete, so that a failed run never leaves a directory that looks like a finished one.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from servoqp.config.schema import (
    HQPConfig,
    Law15Config,
    Law16Config,
    Method1Config,
    RobotScenarioConfig,
    ScenarioConfig,
)
from servoqp.config.stack import (
    BlendSpec,
    DistanceSpec,
    JointSpec,
    ObstacleDamperSpec,
    StackSpec,
    TaskSpecBase,
    TaskStackConfig,
)
from servoqp.exceptions import ConfigError
from servoqp.sim.kinematic import (
    KinematicResult,
    RobotScenario,
    build_robot_scenario,
    log_columns,
    resolve_path,
    summarise_robot_run,
)
from servoqp.sim.scenario import Scenario, build_scenario
from servoqp.sim.scene import Footprint
from servoqp.sim.simulator import LOG_COLUMNS, PHASES, SimulationResult

OUTPUT_MARKER = "summary.json"
"""A directory holding this file is a servoqp run, which ``servoqp run`` may replace."""


@dataclass(frozen=True)
class RunOutput:
    """A finished run.

    Attributes:
        result: The simulation result (log, status).
        summary: The content of ``summary.json``.
        directory: Where the outputs were written, if anywhere.
        figures: The figure files written.
    """

    result: SimulationResult
    summary: dict[str, Any]
    directory: Path | None
    figures: list[Path]


def _finite(value: float) -> float | None:
    """JSON has no NaN: NaN and infinities become null."""
    return float(value) if math.isfinite(value) else None


def _max_abs(values: np.ndarray) -> float | None:
    finite = values[np.isfinite(values)]
    return float(np.max(np.abs(finite))) if finite.size else None


def _min(values: np.ndarray) -> float | None:
    finite = values[np.isfinite(values)]
    return float(np.min(finite)) if finite.size else None


def _max(values: np.ndarray) -> float | None:
    finite = values[np.isfinite(values)]
    return float(np.max(finite)) if finite.size else None


def _flatten(specs: list[TaskSpecBase]) -> list[TaskSpecBase]:
    """Every task spec, nested ones included."""
    found: list[TaskSpecBase] = []
    for spec in specs:
        found.append(spec)
        if isinstance(spec, StackSpec):
            found.extend(_flatten(list(spec.tasks)))
        elif isinstance(spec, BlendSpec):
            found.extend(_flatten([spec.a, spec.b]))
    return found


def stack_parameters(c: TaskStackConfig) -> dict[str, Any]:
    """``lambda``, ``q5*`` and the envelopes of a task stack, for the summary and the figures.

    ``lambda`` is the first task's gain; the envelopes come from the first blend (``d+`` its
    ``d_start``, ``d0`` its ``d_end``), else the obstacle damper (``d_influence``,
    ``d_security``), else a distance task (``d0``).
    """
    specs = _flatten(list(c.tasks))
    q5 = next((s for s in specs if isinstance(s, JointSpec) and s.joint == "q5"), None)
    blend = next((s for s in specs if isinstance(s, BlendSpec)), None)
    damper = next((s for s in c.constraints if isinstance(s, ObstacleDamperSpec)), None)
    distance = next((s for s in specs if isinstance(s, DistanceSpec)), None)
    d0: float | None = None
    d_plus: float | None = None
    if blend is not None:
        d0, d_plus = blend.d_end, blend.d_start
    elif damper is not None:
        d0, d_plus = damper.d_security, damper.d_influence
    elif distance is not None:
        d0 = distance.d0
    return {
        "lambda": c.tasks[0].gain,
        "q5_star": (
            0.0
            if q5 is None
            else math.radians(q5.target_deg)
            if q5.target_deg is not None
            else float(q5.target or 0.0)
        ),
        "d0": d0,
        "d_plus": d_plus,
        "d_minus": None,
    }


def law_parameters(scenario: Scenario) -> dict[str, Any]:
    """The law's parameters with the names of the paper (``lambda``, ``d0``, ...)."""
    c = scenario.config.controller
    common: dict[str, Any] = {"law": c.law}
    if isinstance(c, Method1Config):
        common.update(
            {
                "lambda": c.lambda2,
                "q5_star": 0.0,
                "d0": c.d0,
                "d_plus": c.d_plus,
                "d_minus": c.d_minus,
            }
        )
    elif isinstance(c, Law15Config):
        common.update(
            {
                "lambda": c.lam,
                "q5_star": math.radians(c.q5_star_deg),
                "d0": c.d0,
                "d_plus": c.d_plus,
                "d_minus": None,
            }
        )
    elif isinstance(c, HQPConfig):
        common.update(
            {
                "lambda": c.lam,
                "q5_star": math.radians(c.q5_star_deg),
                "d0": c.d_security,
                "d_plus": c.d_influence,
                "d_minus": None,
            }
        )
    elif isinstance(c, TaskStackConfig):
        common.update(stack_parameters(c))
    elif isinstance(c, Law16Config):
        common.update(
            {
                "lambda": c.lambda_vs,
                "q5_star": math.radians(c.q5_star_deg),
                "d0": c.d0,
                "d_plus": None,
                "d_minus": c.d_minus,
            }
        )
    common["controller"] = c.model_dump(by_alias=True, mode="json")
    return common


def envelopes(scenario: Scenario) -> dict[str, float]:
    """The envelopes a law uses, by name (``d+``, ``d0``, ``d-``), m."""
    p = law_parameters(scenario)
    named = {"d+": p["d_plus"], "d0": p["d0"], "d-": p["d_minus"]}
    return {name: value for name, value in named.items() if value is not None}


def summarise(scenario: Scenario, result: SimulationResult) -> dict[str, Any]:
    """The content of ``summary.json``: parameters and metrics of a run."""
    log = result.log
    parameters = law_parameters(scenario)
    parameters.update(
        {
            "Dx": scenario.robot.parameters.Dx,
            "dt": scenario.params.dt,
            "duration": scenario.params.duration,
            "s_star": scenario.interaction.s_star.tolist(),
            "Z_star": scenario.interaction.Z_star.tolist(),
            "interaction": scenario.interaction.mode.value,
            "distance_from": scenario.controller.distance_reference,
            "q0": scenario.q0.tolist(),
            "bounds": [_finite(b) for b in scenario.params.bounds.limits.tolist()],
        }
    )
    reference = "d_true_M" if scenario.controller.distance_reference == "M" else "d_true_O0"
    metrics = {
        "status": result.status,
        "message": result.message,
        "min_distance": _min(log["d"]),
        "min_distance_true": _min(log[reference]),
        "min_clearance": _min(log["clearance"]),
        "final_feature_error": _finite(float(log["feature_error"][-1])),
        "final_task_error": _finite(float(np.linalg.norm([log[f"e{i}"][-1] for i in range(3)]))),
        "max_abs_v": _max_abs(log["v"]),
        "max_abs_omega": _max_abs(log["omega"]),
        "max_abs_q1dot": _max_abs(log["q1dot"]),
        "max_abs_q5dot": _max_abs(log["q5dot"]),
        "max_abs_v_cmd": _max_abs(log["v_cmd"]),
        "max_abs_omega_cmd": _max_abs(log["omega_cmd"]),
        "max_abs_q1dot_cmd": _max_abs(log["q1dot_cmd"]),
        "max_abs_q5dot_cmd": _max_abs(log["q5dot_cmd"]),
        "saturated_fraction": float(np.mean(log["saturated"])),
        "max_mu": _max(log["mu"]),
        "min_abs_det_JT": _min(np.abs(log["det_JT"])),
        "target_always_visible": bool(np.all(log["visible"] == 1.0)),
        "steps": len(log),
        "simulated_time_s": float(log["t"][-1] + scenario.params.dt) if len(log) else 0.0,
        "wall_time_s": result.wall_time,
        "collided": result.status == "collided",
    }
    return {"scenario": scenario.config.name, "parameters": parameters, "metrics": metrics}


def write_log(result: SimulationResult, path: Path) -> None:
    """``log.csv``: one row per step, columns :data:`LOG_COLUMNS`, ``phase`` as its label."""
    phase = LOG_COLUMNS.index("phase")
    numeric = [i for i in range(len(LOG_COLUMNS)) if i != phase]
    row_format = ",".join(["%.10g"] * len(numeric)) + ",%s\n"
    data = result.log.data
    with path.open("w", encoding="utf-8") as out:
        out.write(",".join([LOG_COLUMNS[i] for i in numeric] + ["phase"]) + "\n")
        for row in data:
            out.write(row_format % (*row[numeric].tolist(), PHASES[int(row[phase])]))


def resolved_config(scenario: Scenario) -> dict[str, Any]:
    """The scenario with every default filled in and the robot files made absolute."""
    data = scenario.config.model_dump(by_alias=True, mode="json")
    data["robot"] = {
        "urdf": str(scenario.robot.urdf_path),
        "planar_config": str(scenario.robot.config.source)
        if scenario.robot.config.source
        else None,
    }
    return data


@contextmanager
def staged_directory(out: Path) -> Iterator[Path]:
    """A staging directory beside ``out``, renamed to ``out`` when the block ends.

    It replaces an earlier output, and is deleted if the block raises: no half-written output
    ever looks complete.
    """
    out.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    umask = os.umask(0)
    os.umask(umask)
    staging.chmod(0o777 & ~umask)  # mkdtemp's 0700 would make the outputs private
    try:
        yield staging
        if out.exists():
            shutil.rmtree(out)
        staging.rename(out)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise


def _prepare(out: Path) -> None:
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {out}: exists and is not a directory.")
    if out.is_dir() and any(out.iterdir()) and not (out / OUTPUT_MARKER).is_file():
        raise ConfigError(
            f"--out {out}: the directory is not empty and does not hold a servoqp run; "
            "choose another directory (servoqp only replaces its own outputs)."
        )


def build_any(
    config: ScenarioConfig | RobotScenarioConfig, base_dir: Path, source: Path | None = None
) -> Scenario | RobotScenario:
    """The scenario of either kind: the paper's robot, or any robot (``robot.type: urdf``)."""
    if isinstance(config, RobotScenarioConfig):
        return build_robot_scenario(config, base_dir=base_dir, source=source)
    return build_scenario(config, base_dir=base_dir, source=source)


def load_any(path: Path) -> Scenario | RobotScenario:
    """Read, validate and build a scenario file of either kind."""
    from servoqp.config.loader import load_scenario

    return build_any(load_scenario(path), path.parent, path)


def read_states(directory: Path, scenario: Scenario | RobotScenario) -> tuple[np.ndarray, float]:
    """The states of a finished run (its ``log.csv``) and their period, s.

    Raises:
        ConfigError: if the directory holds no servoqp run or its log is unreadable.
    """
    log = directory / "log.csv"
    if not log.is_file():
        raise ConfigError(f"{directory}: no log.csv; is this the output directory of a run?")
    with log.open(encoding="utf-8") as lines:
        header = lines.readline().strip().split(",")
        rows = [line.strip().split(",") for line in lines if line.strip()]
    if isinstance(scenario, RobotScenario):
        names = scenario.robot.configuration_names
        dt = scenario.config.simulation.dt
    else:
        names = ["x", "y", "theta", "q1", "q5"]
        dt = scenario.params.dt
    missing = [n for n in names if n not in header]
    if missing or not rows:
        raise ConfigError(
            f"{log}: not the log of this scenario (columns {', '.join(missing) or 'present'}, "
            f"{len(rows)} rows)."
        )
    columns = [header.index(n) for n in names]
    try:
        states = np.array([[float(row[c]) for c in columns] for row in rows])
    except (ValueError, IndexError) as exc:
        raise ConfigError(f"{log}: unreadable row: {exc}.") from None
    return states, dt


def _simulate(
    scenario: Scenario | RobotScenario,
    out: Path | None,
    viewer: str,
    progress: bool,
    observer: Callable[[float, np.ndarray], None] | None,
) -> tuple[Any, Any]:
    """Check that the outputs can be written, then run, under a progress bar when asked.

    ``out`` must be new or an earlier servoqp run, and for an HTML viewer the robot's meshes
    must be readable: both are checked before the first step, so that nothing is lost.

    Returns:
        The simulation's result, and the robot's visual geometry for an HTML viewer (read
        once, here) or ``None``.
    """
    if out is not None:
        _prepare(out)
    visual = None
    if viewer == "html":
        from servoqp.viz.viewer import check_viewer

        visual = check_viewer(scenario)
    simulator = scenario.simulator()
    if not progress:
        return simulator.run(scenario.q0, observer=observer), visual
    from tqdm import tqdm

    with tqdm(total=simulator.steps, delay=1.0, unit="step", desc=scenario.config.name) as bar:

        def advance(step: int, total: int) -> None:
            bar.update(step - bar.n)

        return simulator.run(scenario.q0, progress=advance, observer=observer), visual


def paper_states(log: Any) -> np.ndarray:
    """The states ``[x, y, theta, q1, q5]`` of a paper run's log, one row per step."""
    return np.column_stack([log[c] for c in ("x", "y", "theta", "q1", "q5")])


def run_scenario(
    scenario: Scenario,
    out: Path | None = None,
    *,
    progress: bool = False,
    figures: bool = True,
    viewer: str = "none",
    observer: Callable[[float, np.ndarray], None] | None = None,
) -> RunOutput:
    """Simulate ``scenario``; with ``out``, write its outputs there.

    Args:
        scenario: A built scenario.
        out: Output directory (replaced if it holds an earlier servoqp run).
        progress: Show a progress bar (from one second on).
        figures: Draw the paper's figures.
        viewer: ``html``: also write ``viewer.html``, the run's 3-D animation in one file.
        observer: Called as ``observer(t, q)`` at every step (a live viewer).
    """
    result, visual = _simulate(scenario, out, viewer, progress, observer)
    summary = summarise(scenario, result)
    if out is None:
        return RunOutput(result, summary, None, [])
    with staged_directory(out) as staging:
        (staging / "config.resolved.yaml").write_text(
            yaml.safe_dump(resolved_config(scenario), sort_keys=False), encoding="utf-8"
        )
        write_log(result, staging / "log.csv")
        written: list[Path] = []
        if figures:
            written = _draw(scenario, result, staging / "figures")
        if viewer == "html" and len(result.log):
            from servoqp.viz.viewer import VIEWER_FILE, write_viewer_html

            write_viewer_html(
                scenario, paper_states(result.log), scenario.params.dt, staging / VIEWER_FILE,
                envelopes(scenario), visual,
            )  # fmt: skip
        (staging / OUTPUT_MARKER).write_text(json.dumps(summary, indent=2), encoding="utf-8")
    return RunOutput(result, summary, out, [out / "figures" / p.name for p in written])


def run_robot_scenario(
    scenario: RobotScenario,
    out: Path | None = None,
    *,
    progress: bool = False,
    figures: bool = True,
    viewer: str = "none",
    observer: Callable[[float, np.ndarray], None] | None = None,
) -> tuple[KinematicResult, dict[str, Any]]:
    """Simulate a scenario of any robot; with ``out``, write its outputs there (atomically).

    Returns:
        The result and the content of ``summary.json``.
    """
    result, visual = _simulate(scenario, out, viewer, progress, observer)
    summary = summarise_robot_run(scenario, result)
    if out is not None:
        with staged_directory(out) as staging:
            write_robot_outputs(scenario, result, staging, figures=figures)
            if viewer == "html":
                from servoqp.viz.viewer import VIEWER_FILE, write_viewer_html

                states = np.vstack([result.q, result.final_q])
                write_viewer_html(
                    scenario,
                    states,
                    scenario.config.simulation.dt,
                    staging / VIEWER_FILE,
                    visual=visual,
                )
    return result, summary


def _draw(scenario: Scenario, result: SimulationResult, directory: Path) -> list[Path]:
    from servoqp.viz.figures import FigureContext, paper_figures, save_figures

    limits = scenario.params.bounds.limits.tolist()
    ctx = FigureContext(
        law=scenario.config.controller.law,
        scene=scenario.scene,
        envelopes=envelopes(scenario),
        distance_from=scenario.controller.distance_reference,
        Dx=scenario.robot.parameters.Dx,
        footprint=Footprint(np.array(fp)) if (fp := scenario.robot.config.footprint) else None,
        intrinsics=scenario.sensors.camera.intrinsics,
        s_star=scenario.interaction.s_star,
        bounds=dict(zip(("v", "omega", "q1dot", "q5dot"), limits, strict=True)),
        title=scenario.config.name,
        robot=scenario.robot,
    )
    return save_figures(paper_figures(result.log, ctx), directory)


def write_robot_outputs(
    scenario: RobotScenario, result: KinematicResult, staging: Path, *, figures: bool
) -> list[Path]:
    """Write a finished run's files into ``staging`` (the caller moves it into place)."""
    data = scenario.config.model_dump(by_alias=True, mode="json")
    robot = data["robot"]
    for key in ("urdf", "srdf"):
        if robot[key] is not None:
            robot[key] = str(resolve_path(robot[key], scenario.base_dir).resolve())
    robot["package_dirs"] = [
        str(resolve_path(p, scenario.base_dir).resolve()) for p in robot["package_dirs"]
    ]
    (staging / "config.resolved.yaml").write_text(
        yaml.safe_dump(data, sort_keys=False), encoding="utf-8"
    )
    laser = [] if result.laser_distance is None else [result.laser_distance]
    table = np.column_stack(
        [result.t, result.q, result.qdot, *[result.errors[k] for k in scenario.task_labels],
         *laser]
    )  # fmt: skip
    np.savetxt(
        staging / "log.csv", table, delimiter=",", fmt="%.10g",
        header=",".join(log_columns(scenario)), comments="",
    )  # fmt: skip
    written: list[Path] = []
    if figures:
        from servoqp.viz.figures import robot_figures, save_figures

        written = save_figures(robot_figures(scenario, result), staging / "figures")
    summary = summarise_robot_run(scenario, result)
    (staging / "summary.json").write_text(json.dumps(summary, indent=2), encoding="utf-8")
    return written
