"""The paper's laws on any robot of the paper's shape: the Pioneer with a pan head.

``PaperShape`` reads the geometry of eq. (1) off a robot it was not written for; its ``J_arm``
is proved here against eq. (1) and finite differences, method 1 drives it to its target, and a
law or a robot that does not fit is refused in one line naming what is missing.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml

from servoqp.config.loader import load_scenario, scenario_from_mapping
from servoqp.exceptions import ConfigError
from servoqp.runs.runner import run_scenario
from servoqp.sim.scenario import build_scenario
from servoqp.viz.figures import run_figures

CONFIGS = Path(__file__).resolve().parent.parent / "configs"
PIONEER = CONFIGS / "pioneer_method1.yaml"


@pytest.fixture(scope="module")
def pioneer():
    return build_scenario(load_scenario(PIONEER), PIONEER.parent, PIONEER)


def test_the_pioneer_is_a_pan_platform_of_the_paper_s_shape(pioneer):
    """Dx is the pan axis' distance ahead of the axle (0.103 m in its URDF); the pan's zero
    looks forward, so the paper's q1 is the pan's angle plus 90 deg; no q5, three inputs."""
    shape = pioneer.shape
    assert shape is not None
    assert not shape.has_q5
    assert shape.nu == 3
    assert shape.parameters.Dx == pytest.approx(0.103, abs=1e-12)
    assert shape.q1_offset == math.pi / 2
    assert shape.parameters.d1 + shape.parameters.d2 == 0.0  # the camera on the pan axis
    q = shape.home()  # the paper's q1 = 90 deg: the pan at 0
    assert q[pioneer.robot.configuration_index("pan_joint")] == 0.0
    np.testing.assert_allclose(shape.camera_pose(q)[:3, 2], [1.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(shape.camera_pose(q)[:3, 1], [0.0, 0.0, 1.0], atol=1e-12)


def test_the_pioneer_s_j_arm_is_eq_1_and_the_finite_differences(pioneer):
    shape, robot = pioneer.shape, pioneer.robot
    rng = np.random.default_rng(40)
    worst = 0.0
    for _ in range(300):
        x, y, theta, q1 = rng.uniform([-3, -3, -math.pi, 0.0], [3, 3, math.pi, math.pi])
        q = shape.configuration([x, y, theta, q1, 0.0])
        J = shape.camera_jacobian(q)
        assert J.shape == (3, 3)
        worst = max(worst, float(np.max(np.abs(J - shape.paper_jacobian(q)))))
        assert np.linalg.det(J) == pytest.approx(-shape.parameters.Dx, abs=1e-12)  # footnote 3
    assert worst < 1e-12
    h = 1e-6
    for _ in range(10):
        x, y, theta, q1 = rng.uniform([-3, -3, -math.pi, 0.0], [3, 3, math.pi, math.pi])
        q = shape.configuration([x, y, theta, q1, 0.0])
        T0 = pin.SE3(shape.camera_pose(q))
        for u in np.eye(3):
            moved = pin.SE3(shape.camera_pose(robot.integrate(q, u, h)))
            twist = pin.log6(T0.actInv(moved)).vector / h
            np.testing.assert_allclose(shape.camera_jacobian(q) @ u, twist[[0, 2, 4]], atol=1e-5)


def test_method_1_drives_the_pioneer_round_the_obstacle_to_its_target(pioneer):
    output = run_scenario(pioneer)
    result, metrics = output.result, output.summary["metrics"]
    log = result.log
    assert result.status == "completed"
    assert log["feature_error"][-1] < 1e-3
    assert metrics["target_always_visible"]
    assert np.nanmax(log["mu"]) > 0.9  # the avoidance (8) took over by the obstacle
    assert np.nanmin(log["d"]) > pioneer.config.controller.d_minus  # never inside xi_-
    assert "final" in log.phases()  # task (2) at the end
    assert np.all(np.abs(log["qdot_pan_joint"]) <= 1.5 + 1e-12)
    # the paper's figures, its q1 read through the shape (the pan's angle + 90 deg)
    figures = run_figures(pioneer, result)
    assert {"fig04_trajectory", "fig06_v", "fig08_q1"} <= set(figures)


def mapping(path: Path) -> dict:
    return yaml.safe_load(path.read_text())


@pytest.mark.parametrize("law", ["law15", "law16", "hqp", "paper15-qp", "paper16-qp"])
def test_a_law_that_drives_q5_is_refused_on_a_pan_platform(law):
    data = mapping(PIONEER)
    data["controller"] = {"law": law}
    with pytest.raises(ConfigError, match=rf"{law} drives a joint q5 .* takes method1"):
        build_scenario(scenario_from_mapping(data, str(PIONEER)), PIONEER.parent, PIONEER)


def test_a_robot_of_another_shape_is_refused_in_one_line():
    tiago = CONFIGS / "tiago_obstacles.yaml"  # its head's two joints and its arm's
    data = mapping(tiago)
    data["controller"] = {"law": "method1"}
    data["scene"]["target"] = {"center": [4.0, 0.0], "facing_deg": 180.0}
    with pytest.raises(ConfigError, match=r"method1: .*this robot's joints are .*lock the others"):
        build_scenario(scenario_from_mapping(data, str(tiago)), tiago.parent, tiago)
    data = mapping(PIONEER)
    data["robot"]["base"] = "planar"
    data["robot"].pop("wheels")
    with pytest.raises(ConfigError, match=r"method1: .*need a unicycle base .* planar"):
        build_scenario(scenario_from_mapping(data, str(PIONEER)), PIONEER.parent, PIONEER)


def test_a_laser_off_the_base_s_axes_is_refused_for_a_law_of_the_paper(tmp_path):
    urdf = (CONFIGS.parent / "robot_description" / "pioneer_pan.urdf").read_text()
    turned = urdf.replace('<origin xyz="0.14 0 0.20" rpy="0 0 0"/>',
                          '<origin xyz="0.14 0 0.20" rpy="0 0 0.3"/>')  # fmt: skip
    assert turned != urdf
    (tmp_path / "pioneer.urdf").write_text(turned)
    data = mapping(PIONEER)
    data["robot"]["urdf"] = str(tmp_path / "pioneer.urdf")
    with pytest.raises(ConfigError, match=r"laser_frame' is turned 17.2 deg from the base's x"):
        build_scenario(scenario_from_mapping(data, str(PIONEER)), PIONEER.parent, PIONEER)
