"""The README's Python examples run as written (from the repository root)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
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
    from servoqp.sim.scenario import build_scenario

    data = yaml.safe_load(text)
    if "name" not in data:  # a controller section alone: put it in the method-2 scene
        data = {**yaml.safe_load((ROOT / "configs" / "paper_method2.yaml").read_text()), **data}
    build_scenario(scenario_from_mapping(data, "README.md"), ROOT / "configs")


def test_there_are_yaml_examples():
    assert len(YAML_BLOCKS) >= 3


def test_the_readme_s_own_robot_runs_as_it_says():
    """The 29-line scenario of a URDF with a camera and a laser added in YAML servoes."""
    import yaml

    from servoqp.config.loader import scenario_from_mapping
    from servoqp.runs.runner import run_scenario
    from servoqp.sim.scenario import build_scenario

    (text,) = [t for t in YAML_BLOCKS if "my_camera" in t]
    assert len(text.strip().splitlines()) < 30
    scenario = build_scenario(
        scenario_from_mapping(yaml.safe_load(text), "README.md"), ROOT / "configs"
    )
    output = run_scenario(scenario)
    result, summary = output.result, output.summary
    m = summary["metrics"]
    assert m["status"] == "completed"
    camera = result.log["e_camera_points"]
    assert camera[0] == pytest.approx(0.55, abs=0.01)
    assert camera[-1] < 2.5e-4
    assert 0.45 <= m["min_distance"] < 0.7  # the damper acted, d_s kept


def test_the_readme_s_own_robot_keeps_its_points_in_view():
    """The same scenario with a camera's intrinsics (sensors.camera) and the field of view as
    hard rows: it still servoes, and every point stays 20 px inside the image."""
    import yaml

    from servoqp.config.loader import scenario_from_mapping
    from servoqp.exceptions import ConfigError
    from servoqp.runs.runner import run_scenario
    from servoqp.sim.scenario import build_scenario
    from servoqp.tasks import ControlContext

    (text,) = [t for t in YAML_BLOCKS if "my_camera" in t]
    data = yaml.safe_load(text)
    points = data["controller"]["tasks"][0]["points"]
    data["sensors"]["camera"] = {"frame": "my_camera", "axes": "paper"}  # x left, y up
    data["controller"]["constraints"].append({"type": "field_of_view", "margin_px": 20.0})
    with pytest.raises(ConfigError, match=r"constraints\[2\] \(field_of_view\): points"):
        build_scenario(scenario_from_mapping(data, "README.md"), ROOT / "configs")
    data["controller"]["constraints"][-1]["points"] = points
    scenario = build_scenario(scenario_from_mapping(data, "README.md"), ROOT / "configs")
    output = run_scenario(scenario)
    result, summary = output.result, output.summary
    assert summary["metrics"]["status"] == "completed"
    assert result.log["e_camera_points"][-1] < 2.5e-4
    from servoqp.constraints.field_of_view import FrameFieldOfView
    from servoqp.sensors import CameraIntrinsics

    check = FrameFieldOfView(CameraIntrinsics(), "my_camera", np.array(points), 20.0, 1.0, "paper")
    for q in result.q[::50]:
        room = check.inequality(ControlContext.at(scenario.robot, q)).h  # gain (edge - s)
        assert np.all(room >= -1e-9)  # every coordinate 20 px inside the image
