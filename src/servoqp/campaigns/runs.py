"""One run of a campaign, from its scenario mapping to its row: success, and why not.

A run succeeds (docs/campaigns.md, "Success") when it ends ``completed`` (no collision of the
robot's outline with the true obstacles, nor of any link where the campaign checks its links,
no failed solve), the target is in view at every
step, and ``||s - s*||`` is below the threshold at the end of the time budget (the run's
duration) after having come below it for good at ``time_to_converge``. A run that fails is
given its first reason in this order: ``collided``, ``solver_failed`` (or another status),
``target_lost``, ``stuck`` (its base moved less than ``stuck_distance_m`` in the last
``stuck_window_s``), ``chattering`` (more sign changes of ``v`` or ``omega`` per second than
``chatter_per_s`` in the last ``chatter_window_s``), ``not_converged``. The error is judged on
the steps that measured it (a step without data, a sensor fault, has none).
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from servoqp._validation import FloatArray
from servoqp.campaigns.spec import SuccessConfig
from servoqp.config.loader import scenario_from_mapping
from servoqp.sim.scenario import build_scenario
from servoqp.sim.summary import distance_reference

DEADBAND = 1e-3
"""Commands smaller than this (m/s, rad/s) do not count in the sign changes of chattering."""

PATH_POINTS = 200
"""How many points of the base's path a row keeps (for the gallery)."""


@dataclass(frozen=True)
class Job:
    """One (scene, controller) run, complete in itself (it crosses process boundaries).

    Attributes:
        scene: The scene's index.
        controller: The controller's name in the campaign.
        obstacle_free: Whether the scene's obstacles were taken away.
        fault_level: The name of the sensor faults it runs under (the campaign's levels).
        mapping: The scenario, controller included.
        base_dir: The directory its paths are relative to.
        distance: The target's distance from the camera at the start, m.
        obstacles: How many obstacles the scene has (before any is taken away).
        success: What success is.
    """

    scene: int
    controller: str
    obstacle_free: bool
    fault_level: str
    mapping: dict[str, Any]
    base_dir: str
    distance: float
    obstacles: int
    success: SuccessConfig

    def head(self) -> dict[str, Any]:
        """The row's first columns: the key, and what the scene is."""
        return {
            "scene": self.scene,
            "controller": self.controller,
            "obstacle_free": int(self.obstacle_free),
            "fault_level": self.fault_level,
            "distance": self.distance,
            "obstacles": 0 if self.obstacle_free else self.obstacles,
        }

    @property
    def key(self) -> tuple[int, str, int, str]:
        """The row's key in the store."""
        return (self.scene, self.controller, int(self.obstacle_free), self.fault_level)


def sign_changes_per_second(values: FloatArray, dt: float) -> float:
    """Sign changes per second of a command, among its values above :data:`DEADBAND`."""
    kept = values[np.abs(values) > DEADBAND]
    if len(values) == 0:
        return 0.0
    changes = int(np.count_nonzero(np.signbit(kept[1:]) != np.signbit(kept[:-1])))
    return changes / (len(values) * dt)


def _window(t: FloatArray, seconds: float) -> np.ndarray:
    inside: np.ndarray = t >= t[-1] - seconds
    return inside


def evaluate(
    log: Any, status: str, dt: float, success: SuccessConfig, reference: str | None = None
) -> dict[str, Any]:
    """The row's measures of a finished run's log (see the module docstring).

    ``reference``: the laser's reference point the controller measured ``d`` from: the row
    then says how far ``d`` fell below, and rose above, the true distance from that point.
    """
    t = log["t"]
    measured = np.isfinite(log["feature_error"])  # not on the steps without data (faults)
    times, error = t[measured], log["feature_error"][measured]
    below = error < success.feature_error
    converged = bool(len(error) and below[-1])
    if converged:
        above = np.flatnonzero(~below)
        time_to_converge = float(times[above[-1] + 1]) if len(above) else float(times[0])
    else:
        time_to_converge = math.nan
    x, y = log["x"], log["y"]
    steps = np.hypot(np.diff(x), np.diff(y))
    recent = _window(t, success.stuck_window_s)
    moved = float(np.hypot(x[recent][-1] - x[recent][0], y[recent][-1] - y[recent][0]))
    stuck = bool(
        not converged and t[-1] >= success.stuck_window_s and moved < success.stuck_distance_m
    )
    chatter_window = _window(t, success.chatter_window_s)
    chatter = max(
        sign_changes_per_second(log["v_cmd"][chatter_window], dt),
        sign_changes_per_second(log["omega_cmd"][chatter_window], dt),
    )
    chattering = chatter > success.chatter_per_s
    visible = bool(np.all(log["visible"] == 1.0))
    if status == "collided":
        reason = "collided"
    elif status != "completed":
        reason = status
    elif not visible:
        reason = "target_lost"
    elif stuck:
        reason = "stuck"
    elif chattering:
        reason = "chattering"
    elif not converged:
        reason = "not_converged"
    else:
        reason = ""
    below_true = above_true = math.nan
    if reference is not None and f"d_true_{reference}" in log:
        gap = log["d"] - log[f"d_true_{reference}"]
        gap = gap[np.isfinite(gap)]
        if len(gap):
            below_true, above_true = max(0.0, float(-gap.min())), max(0.0, float(gap.max()))
    decimate = max(1, len(x) // PATH_POINTS)
    clearance = log["clearance"]
    return {
        "success": int(reason == ""),
        "reason": reason,
        "status": status,
        "final_error": float(error[-1]) if len(error) else math.nan,
        "fault_fraction": float(np.mean(log["fault"] > 0)) if "fault" in log else 0.0,
        "d_below_true": below_true,
        "d_above_true": above_true,
        "time_to_converge": time_to_converge,
        "min_clearance": float(np.nanmin(clearance))
        if np.any(np.isfinite(clearance))
        else math.nan,
        "min_distance": float(np.nanmin(log["d"])) if np.any(np.isfinite(log["d"])) else math.nan,
        "path_length": float(steps.sum()),
        "moved_last_window": moved,
        "chatter_per_s": chatter,
        "visible_fraction": float(np.mean(log["visible"] == 1.0)),
        "simulated_s": float(t[-1] + dt),
        "path": [
            [round(float(a), 4), round(float(b), 4)]
            for a, b in zip(x[::decimate], y[::decimate], strict=True)
        ],
    }


def run_job(job: Job) -> dict[str, Any]:
    """Run ``job`` and return its row (a plain dict: it crosses process boundaries).

    The simulator's warning of a run that stops (a collision, a failed solve) is not logged:
    the row's status and reason say it, and a campaign of thousands of runs stays readable.
    """
    logging.getLogger("servoqp.sim").setLevel(logging.ERROR)
    start = time.perf_counter()
    config = scenario_from_mapping(job.mapping, f"{job.mapping['name']}")
    scenario = build_scenario(config, Path(job.base_dir))
    result = scenario.simulator().run(scenario.q0)
    row = job.head()
    reference = distance_reference(scenario)
    row.update(evaluate(result.log, result.status, scenario.params.dt, job.success, reference))
    row["wall_time"] = time.perf_counter() - start
    return row
