"""A run's ``summary.json``: the scenario's parameters and the metrics of its log, for any robot.

Each metric comes from the log's columns where the run has them: the laser's distances, the
camera's feature error, the law's ``mu`` and ``det(J_T)``, each task's ``||e||``; every run has
its inputs' extremes, its joint-limit margin and its status.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from servoqp.sensors.suite import FAULTS
from servoqp.sim.scenario import Scenario
from servoqp.sim.simulator import SimulationResult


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


def envelopes(scenario: Scenario) -> dict[str, float]:
    """The distances to the obstacles the controller acts at, outermost first, m.

    By the name the controller declares (``Controller.envelopes``): the paper's ``d+``, ``d0``,
    ``d-`` (``xi_+``, ``xi_0``, ``xi_-``) for its laws, the keys of the scenario file for a task
    stack (``d_influence``, ``d_security``, ``d_start``, ``d_end``, ``d_follow``).
    """
    declared = getattr(scenario.controller, "envelopes", {})
    return dict(sorted(declared.items(), key=lambda item: -item[1]))


def distance_reference(scenario: Scenario) -> str | None:
    """The laser reference point the run's ``d`` is measured from (``None`` without a laser)."""
    laser = scenario.sensors.laser
    if laser is None:
        return None
    return laser.reference_name(getattr(scenario.controller, "distance_reference", None))


def _limits(scenario: Scenario, result: SimulationResult) -> tuple[float | None, float | None]:
    """The smallest joint-limit margin (rad or m) and the largest ``|u| / u_max`` of a run."""
    robot = scenario.robot
    limits = robot.position_limits()
    margin = None
    if len(limits.configuration_indices) and len(result.log):
        positions = result.states[:, limits.configuration_indices]
        margin = float(np.min(np.minimum(positions - limits.lower, limits.upper - positions)))
    velocity = np.asarray(robot.velocity_limits())
    finite = np.isfinite(velocity)
    ratio = None
    if finite.any() and len(result.log):
        ratio = float(np.max(np.abs(result.qdot[:, finite]) / velocity[finite]))
    return margin, ratio


def summarise(scenario: Scenario, result: SimulationResult) -> dict[str, Any]:
    """The content of ``summary.json``: parameters and metrics of a run."""
    log = result.log
    robot = scenario.robot
    controller = scenario.config.controller
    parameters: dict[str, Any] = {
        "law": controller.law,
        "controller": controller.model_dump(by_alias=True, mode="json"),
        "envelopes": envelopes(scenario),
    }
    parameters.update(
        {
            "robot": robot.name,
            "urdf": robot.source,
            "nq": len(robot.configuration_names),
            "nu": len(robot.input_names),
            "dt": scenario.params.dt,
            "duration": scenario.params.duration,
            "q0": scenario.q0.tolist(),
        }
    )
    shape = scenario.shape
    if shape is not None:  # a robot of the paper's shape: its eq. (1) geometry
        parameters["Dx"] = shape.parameters.Dx
    if scenario.interaction is not None:
        parameters.update(
            {
                "s_star": scenario.interaction.s_star.tolist(),
                "Z_star": scenario.interaction.Z_star.tolist(),
                "interaction": scenario.interaction.mode.value,
            }
        )
    reference = distance_reference(scenario)
    if reference is not None:
        parameters["distance_from"] = reference
    if scenario.params.bounds is not None:
        parameters["bounds"] = [_finite(b) for b in scenario.params.bounds.limits.tolist()]
    metrics: dict[str, Any] = {"status": result.status, "message": result.message}
    if reference is not None:
        metrics.update(
            {
                "min_distance": _min(log["d"]),
                "min_distance_true": _min(log[f"d_true_{reference}"]),
                "min_clearance": _min(log["clearance"]),
            }
        )
    if "d_links" in log:  # a collision damper's nearest pair (NaN while none within d_i)
        metrics["min_link_distance"] = _min(log["d_links"])
    if "feature_error" in log and len(log):
        metrics["final_feature_error"] = _finite(float(log["feature_error"][-1]))
    if "e0" in log and len(log):
        rows = [log[f"e{i}"][-1] for i in range(scenario.interaction.C.shape[0])]  # type: ignore[union-attr]
        metrics["final_task_error"] = _finite(float(np.linalg.norm(rows)))
    labels = scenario.task_labels
    if labels and len(log):
        metrics["final_task_errors"] = {k: float(log[f"e_{k}"][-1]) for k in labels}
        metrics["initial_task_errors"] = {k: float(log[f"e_{k}"][0]) for k in labels}
    for name in robot.input_names:
        metrics[f"max_abs_{name}"] = _max_abs(log[name])
    for name in robot.input_names:
        metrics[f"max_abs_{name}_cmd"] = _max_abs(log[f"{name}_cmd"])
    margin, ratio = _limits(scenario, result)
    metrics.update(
        {
            "saturated_fraction": float(np.mean(log["saturated"])) if len(log) else 0.0,
            "min_joint_limit_margin": margin,
            "max_velocity_ratio": ratio,
            "max_mu": _max(log["mu"]) if "mu" in log else None,
            "min_abs_det_JT": _min(np.abs(log["det_JT"])) if "det_JT" in log else None,
        }
    )
    if "visible" in log:
        metrics["target_always_visible"] = bool(np.all(log["visible"] == 1.0))
    codes = log["fault"] if "fault" in log else np.zeros(0)
    metrics["fault_steps"] = int(np.count_nonzero(codes))
    if metrics["fault_steps"]:
        metrics["faults"] = {
            FAULTS[code]: int(np.count_nonzero(codes == code))
            for code in sorted({int(c) for c in codes if c})
        }
    metrics.update(
        {
            "steps": len(log),
            "simulated_time_s": float(log["t"][-1] + scenario.params.dt) if len(log) else 0.0,
            "wall_time_s": result.wall_time,
            "collided": result.status == "collided",
        }
    )
    return {"scenario": scenario.config.name, "parameters": parameters, "metrics": metrics}
