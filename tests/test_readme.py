"""The README's Python examples run as written (from the repository root)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
BLOCKS = re.findall(r"```python\n(.*?)```", (ROOT / "README.md").read_text(), re.S)


@pytest.mark.parametrize("code", BLOCKS, ids=[f"block{i}" for i in range(len(BLOCKS))])
def test_readme_example_runs(code, monkeypatch, capsys):
    from servoqp.tasks import TASKS

    monkeypatch.chdir(ROOT)
    monkeypatch.setattr(TASKS, "_types", dict(TASKS._types))  # an example may register a task
    exec(compile(code, "README.md", "exec"), {})
    assert capsys.readouterr().out  # every example prints what it computed


def test_there_are_examples():
    assert len(BLOCKS) >= 2


YAML_BLOCKS = re.findall(r"```yaml\n(.*?)```", (ROOT / "README.md").read_text(), re.S)


@pytest.mark.parametrize("text", YAML_BLOCKS, ids=[f"yaml{i}" for i in range(len(YAML_BLOCKS))])
def test_readme_yaml_is_valid(text):
    """A whole scenario validates and builds; a controller section fits a bundled scene."""
    import yaml

    from servoqp.config.loader import scenario_from_mapping
    from servoqp.sim.runner import build_any

    data = yaml.safe_load(text)
    if "name" not in data:  # a controller section alone: put it in the method-2 scene
        data = {**yaml.safe_load((ROOT / "configs" / "paper_method2.yaml").read_text()), **data}
    build_any(scenario_from_mapping(data, "README.md"), ROOT / "configs")


def test_there_are_yaml_examples():
    assert len(YAML_BLOCKS) >= 3


def test_the_readme_s_own_robot_runs_as_it_says():
    """The 29-line scenario of a URDF with a camera and a laser added in YAML servoes."""
    import yaml

    from servoqp.config.loader import scenario_from_mapping
    from servoqp.sim.runner import build_any, run_robot_scenario

    (text,) = [t for t in YAML_BLOCKS if "my_camera" in t]
    assert len(text.strip().splitlines()) < 30
    scenario = build_any(
        scenario_from_mapping(yaml.safe_load(text), "README.md"), ROOT / "configs"
    )
    result, summary = run_robot_scenario(scenario)
    m = summary["metrics"]
    assert m["status"] == "completed"
    camera = result.errors["camera_points"]
    assert camera[0] == pytest.approx(0.55, abs=0.01)
    assert camera[-1] < 2.5e-4
    assert 0.45 <= m["min_laser_distance"] < 0.7  # the damper acted, d_s kept
