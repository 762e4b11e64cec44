"""Run a scenario and write its outputs, for any robot.

The outputs are ``config.resolved.yaml``, ``log.csv``, ``summary.json``, ``figures/*.png`` and,
when asked, ``viewer.html``.

The outputs are written into a temporary directory beside ``DIR`` and moved into place only when
complete, so that a failed run never leaves a directory that looks like a finished one.
"""

from __future__ import annotations

import json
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

from servoqp.config.schema import URDFRobotConfig
from servoqp.exceptions import ConfigError
from servoqp.sim.scenario import (
    Scenario,
    build_scenario,
    marker_renderer,
    resolve_path,
)
from servoqp.sim.simulator import PHASES, SimulationResult
from servoqp.sim.summary import envelopes, summarise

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


def write_log(result: SimulationResult, path: Path) -> None:
    """``log.csv``: one row per step, the log's columns, ``phase`` (last) as its label."""
    log = result.log
    phase = log.columns.index("phase")
    numeric = [i for i in range(len(log.columns)) if i != phase]
    row_format = ",".join(["%.10g"] * len(numeric)) + ",%s\n"
    with path.open("w", encoding="utf-8") as out:
        out.write(",".join([log.columns[i] for i in numeric] + ["phase"]) + "\n")
        for block in log.blocks():  # a long log is never read whole
            for row in block:
                out.write(row_format % (*row[numeric].tolist(), PHASES[int(row[phase])]))


def resolved_config(scenario: Scenario) -> dict[str, Any]:
    """The scenario with every default filled in and the robot files made absolute."""
    data = scenario.config.model_dump(by_alias=True, mode="json")
    robot = data["robot"]
    if isinstance(scenario.config.robot, URDFRobotConfig):
        for key in ("urdf", "srdf"):
            if robot[key] is not None:
                robot[key] = str(resolve_path(robot[key], scenario.base_dir).resolve())
        robot["package_dirs"] = [
            str(resolve_path(p, scenario.base_dir).resolve()) for p in robot["package_dirs"]
        ]
    else:
        source = scenario.robot.description_file
        data["robot"] = {
            "type": "paper",
            "urdf": str(scenario.robot.urdf_path),
            "planar_config": str(source) if source else None,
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


def load(path: Path | str, *, duration: float | None = None) -> Scenario:
    """Read, validate and build a scenario file (of the paper's robot or of any robot), or a
    bundled scenario by its name (``paper_method2``).

    ``duration``: the simulated time instead of the file's ``simulation.duration``, s (checked
    as that key is: a positive, finite time of at most 10 million steps).
    """
    from servoqp.config.loader import find_file, load_scenario, load_yaml, scenario_from_mapping

    file = find_file(path)
    if duration is None:
        return build_scenario(load_scenario(file), file.parent, file)
    data = load_yaml(file)
    if not isinstance(data, dict):
        return build_scenario(load_scenario(file), file.parent, file)  # its own error
    simulation = data.get("simulation")
    data["simulation"] = {**(simulation if isinstance(simulation, dict) else {}), "duration": duration}
    return build_scenario(scenario_from_mapping(data, f"{file} (--duration {duration:g})"), file.parent, file)


def read_states(directory: Path, scenario: Scenario) -> tuple[np.ndarray, float]:
    """The configurations of a finished run (its ``log.csv``) and their period, s.

    Raises:
        ConfigError: if the directory holds no servoqp run or its log is unreadable.
    """
    log = directory / "log.csv"
    if not log.is_file():
        raise ConfigError(f"{directory}: no log.csv; is this the output directory of a run?")
    with log.open(encoding="utf-8") as lines:
        header = lines.readline().strip().split(",")
        rows = [line.strip().split(",") for line in lines if line.strip()]
    names = list(scenario.robot.configuration_names)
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
    return states, scenario.params.dt


def _simulate(
    scenario: Scenario,
    out: Path | None,
    viewer: str,
    progress: bool,
    observer: Callable[[float, np.ndarray], None] | None,
) -> tuple[SimulationResult, Any]:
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
    from servoqp.progress import progress_bar

    with progress_bar(simulator.steps, scenario.config.name, "step") as bar:

        def advance(step: int, total: int) -> None:
            bar.update(step - bar.n)

        return simulator.run(scenario.q0, progress=advance, observer=observer), visual


def run_scenario(
    scenario: Scenario,
    out: Path | None = None,
    *,
    progress: bool = False,
    figures: bool = True,
    viewer: str = "none",
    observer: Callable[[float, np.ndarray], None] | None = None,
    frames: bool = False,
) -> RunOutput:
    """Simulate ``scenario``; with ``out``, write its outputs there.

    Args:
        scenario: A built scenario.
        out: Output directory (replaced if it holds an earlier servoqp run).
        progress: Show a progress bar (from one second on).
        figures: Draw the figures (:func:`~servoqp.viz.figures.run_figures`).
        viewer: ``html``: also write ``viewer.html``, the run's 3-D animation in one file.
        observer: Called as ``observer(t, q)`` at every step (a live viewer).
        frames: Also write the camera's frames, ``camera.mp4`` (:func:`camera_frames`).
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
        if figures and len(result.log):
            from servoqp.viz.figures import run_figures, save_figures

            written = save_figures(run_figures(scenario, result), staging / "figures")
        if viewer == "html" and len(result.log):
            from servoqp.viz.viewer import VIEWER_FILE, write_viewer_html

            write_viewer_html(
                scenario, result.states, scenario.params.dt, staging / VIEWER_FILE,
                envelopes(scenario), visual,
            )  # fmt: skip
        if frames and len(result.log):
            camera_frames(scenario, result, staging)
        (staging / OUTPUT_MARKER).write_text(json.dumps(summary, indent=2), encoding="utf-8")
    return RunOutput(result, summary, out, [out / "figures" / p.name for p in written])


FRAMES_RATE = 30.0
"""The frames' rate when the camera has no ``frame_rate_hz`` (the projection), Hz."""


def camera_frames(scenario: Scenario, result: SimulationResult, directory: Path) -> Path:
    """Write the run's camera frames (``camera.mp4``), the paper's robot.

    At the camera's frame rate (``sensors.camera.frame_rate_hz``, else :data:`FRAMES_RATE`):
    the marker rendered as the camera saw it (the same renderer, seed and blur, the frames
    rendered in the run's order, so that a detected run's images are those it detected on), the
    features measured at that step (green; the detected corners, or the projection) and the
    desired ones (red).

    Raises:
        ConfigError: a scenario without the paper's camera and target.
    """
    from servoqp.sensors.fiducial import FRAMES_FILE, write_frames

    camera, config = scenario.sensors.camera, scenario.config.sensors.camera
    target = scenario.scene.target
    if camera is None or scenario.interaction is None or config is None or target is None:
        raise ConfigError("--frames: the paper robot's camera and target.")
    period = config.frame_period(scenario.config.simulation.dt, FRAMES_RATE)
    renderer = marker_renderer(scenario.config, camera.camera, target.points, scenario.scene)
    steps = range(0, len(result.log), period)
    states = result.q
    columns = [f"s{i}" for i in range(len(scenario.interaction.s_star))]
    features = result.log.block(columns)
    seen = [
        None if not np.all(np.isfinite(features[k])) else camera.intrinsics.to_pixels(features[k])
        for k in steps
    ]
    path = directory / FRAMES_FILE
    write_frames(
        renderer, [camera.pose(states[k]) for k in steps], seen,
        camera.intrinsics.to_pixels(scenario.interaction.s_star), 1.0 / (period *
        scenario.params.dt), str(path),
    )  # fmt: skip
    return path
