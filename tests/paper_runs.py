"""The bundled paper scenarios, run once per test session (shared by several test files)."""

from __future__ import annotations

from functools import cache
from pathlib import Path

from servoqp.config.loader import load_scenario
from servoqp.config.schema import ScenarioConfig
from servoqp.runs.runner import RunOutput, run_scenario
from servoqp.sim.scenario import Scenario, build_scenario

CONFIGS = Path(__file__).resolve().parent.parent / "configs"


def updated(config: ScenarioConfig, **updates: object) -> ScenarioConfig:
    """``config`` with sections replaced; ``camera=`` replaces ``sensors.camera``."""
    if "camera" in updates:
        sensors = config.sensors.model_copy(update={"camera": updates.pop("camera")})
        updates["sensors"] = sensors
    return config.model_copy(update=updates) if updates else config


def scenario(name: str, **updates: object) -> Scenario:
    path = CONFIGS / f"{name}.yaml"
    config = updated(load_scenario(path), **updates)
    return build_scenario(config, path.parent, path)


@cache
def paper_run(name: str) -> tuple[Scenario, RunOutput]:
    built = scenario(name)
    return built, run_scenario(built)
