"""Scenario YAML: every bundled file validates; every mistake is reported with its key path."""

from __future__ import annotations

import math

import pytest
import yaml

from servoqp.config.loader import load_scenario, scenario_from_mapping
from servoqp.exceptions import ConfigError

from paper_runs import CONFIGS

BUNDLED = sorted(CONFIGS.glob("*.yaml"))


@pytest.mark.parametrize("path", BUNDLED, ids=[p.stem for p in BUNDLED])
def test_bundled_scenarios_validate(path):
    config = load_scenario(path)
    assert config.name == path.stem


def base():
    return yaml.safe_load((CONFIGS / "paper_method2.yaml").read_text())


def errors_of(data):
    with pytest.raises(ConfigError) as info:
        scenario_from_mapping(data, "test.yaml")
    return info.value.errors


def test_unknown_key_with_a_suggestion():
    data = base()
    data["controller"]["lamda"] = 0.2
    (error,) = errors_of(data)
    assert error.startswith("test.yaml: controller.lamda: unknown key. Did you mean 'lambda'?")
    assert "Allowed keys here:" in error


def test_unknown_top_level_key():
    data = base()
    data["simulaton"] = {}
    (error,) = errors_of(data)
    assert "simulaton: unknown key. Did you mean 'simulation'?" in error


def test_wrong_value_names_path_value_and_unit():
    data = base()
    data["scene"]["obstacles"][0]["radius"] = -0.2
    (error,) = errors_of(data)
    assert "scene.obstacles[0].radius = -0.2: Input should be greater than 0" in error
    assert "[Radius, m.]" in error


def test_unknown_law_lists_the_allowed_ones():
    data = base()
    data["controller"]["law"] = "law17"
    (error,) = errors_of(data)
    assert "controller.law = 'law17': unknown. Did you mean 'law16'?" in error
    # each law once (pydantic's message listed them, then servoqp again)
    assert error.endswith("Allowed: method1, law15, law16, paper15-qp, paper16-qp, hqp, qp.")
    assert error.count("law15") == 1


def test_missing_required_key():
    data = base()
    del data["scene"]["target"]["center"]
    (error,) = errors_of(data)
    assert (
        "scene.target.center: missing (Centre of the square in the world plane (x, y), m.)"
        in error
    )


def test_all_errors_are_reported_at_once():
    data = base()
    data["simulation"]["dt"] = 0
    data["bounds"]["v"] = "fast"
    assert len(errors_of(data)) == 2


def test_file_errors(tmp_path):
    with pytest.raises(ConfigError, match="Scenario file not found"):
        load_scenario(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nscene: [1, 2\n")
    with pytest.raises(ConfigError, match=r"bad\.yaml: not valid YAML at line 3"):
        load_scenario(bad)
    listed = tmp_path / "list.yaml"
    listed.write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError, match="a scenario is a mapping of keys"):
        load_scenario(listed)


# --------------------------------------------------------------------------- one schema
def urdf_robot():
    return yaml.safe_load((CONFIGS / "pioneer_pan.yaml").read_text())


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        (lambda d: d.update(initial_state={"x": 0.7}),
         "test.yaml: initial_state: moved to initial (x, y, theta_deg, and joints_deg"),
        (lambda d: d.update(camera={"interaction": "current"}),
         "test.yaml: camera: moved to sensors.camera"),
        (lambda d: d.update(laser={"fov_deg": 180.0}), "test.yaml: laser: moved to sensors.laser"),
        (lambda d: d["sensors"].update(camera={"frame": "camera_optical_frame"}),
         "test.yaml: sensors.camera.frame: the paper's robot carries its camera where its "
         "description puts it"),
        (lambda d: d["sensors"]["laser"].update(reference_point=[0.1, 0.0]),
         "sensors.laser.reference_point: the paper's robot measures from M or O0"),
        (lambda d: d["sensors"].update(camera={"axes": "opencv"}),
         "sensors.camera.axes: the paper's robot's camera has the paper's axes"),
        (lambda d: d["scene"].pop("target"), "scene.target: the paper's robot servoes on a target"),
    ],
)  # fmt: skip
def test_a_paper_scenario_is_told_what_does_not_fit_its_robot(change, expected):
    data = base()
    change(data)
    assert any(e.startswith(expected) or expected in e for e in errors_of(data)), errors_of(data)


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        (lambda d: d["sensors"]["laser"].pop("frame"),
         "sensors.laser.frame: the laser's frame on the robot is needed"),
        (lambda d: d["initial"].update(base_pose=[0.0, 0.0, 0.0]),
         "initial.base_pose: moved to initial.x, initial.y, initial.theta_deg"),
        (lambda d: (d["robot"].update(base="fixed"), d["robot"].pop("wheels", None),
                    d["simulation"].update(integrator="euler")),
         "simulation.integrator: euler (first order) is for a planar or unicycle base"),
        (lambda d: (d["sensors"].pop("camera"),
                    d["scene"].update(target={"center": [3.0, 0.0], "facing_deg": 180.0})),
         "scene.target: a camera sees it: give sensors.camera (its frame)"),
    ],
)  # fmt: skip
def test_any_robot_s_scenario_is_told_what_does_not_fit_it(change, expected):
    data = urdf_robot()
    change(data)
    assert any(expected in e for e in errors_of(data)), errors_of(data)


def test_a_bound_names_an_input_of_the_robot():
    from servoqp.sim.scenario import build_scenario

    data = base()
    data["bounds"]["q1_dot"] = 1.0
    with pytest.raises(
        ConfigError, match=r"bounds.q1_dot: no input 'q1_dot'. Did you mean 'q1dot'"
    ):
        build_scenario(scenario_from_mapping(data, "test.yaml"), CONFIGS)


def test_one_schema_for_both_robots():
    """The paper's robot without a robot section, and a URDF robot: the same class, the robot a
    tagged union; the paper's robot carries both sensors by default."""
    from servoqp.config.schema import PaperRobotConfig, ScenarioConfig, URDFRobotConfig

    paper, other = scenario_from_mapping(base()), scenario_from_mapping(urdf_robot())
    assert type(paper) is type(other) is ScenarioConfig
    assert isinstance(paper.robot, PaperRobotConfig)
    assert isinstance(other.robot, URDFRobotConfig)
    assert paper.sensors.camera is not None
    assert paper.sensors.laser is not None


def test_the_paper_robot_s_joints_by_their_urdf_names():
    """``initial.joints_deg`` names q1 and q5, or their URDF joints: the same state."""
    from servoqp.robot import load_robot
    from servoqp.sim.scenario import build_scenario

    robot = load_robot()
    data = base()
    data["initial"]["joints_deg"] = {"arm_joint_1": 80.0, "arm_joint_5": 5.0}
    by_urdf = build_scenario(scenario_from_mapping(data), CONFIGS, robot=robot).q0
    data["initial"]["joints_deg"] = {"q1": 80.0, "q5": 5.0}
    by_paper = build_scenario(scenario_from_mapping(data), CONFIGS, robot=robot).q0
    assert by_urdf.tolist() == by_paper.tolist()
    assert by_paper[robot.configuration_index("q1")] == pytest.approx(math.radians(80.0))
