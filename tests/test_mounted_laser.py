"""A laser on a frame of any robot (``MountedLaser``, YAML ``sensors.laser``).

On the paper robot's own URDF read as any robot (a unicycle base, the paper's locked joints),
a laser on its laser frame, measuring from ``O0``, must give what the paper robot's pipeline
gives: the same ``d`` and the ``J_d`` of eq. (13). Its ``J_d`` is checked against finite
differences of the measured distance, and the obstacle damper keeps any robot off an obstacle.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from servoqp.config.loader import scenario_from_mapping
from servoqp.exceptions import ServoqpError
from servoqp.robot import DESCRIPTION_DIR, RobotModel
from servoqp.runs.runner import load, run_scenario
from servoqp.sensors import Circle, LaserScanner, MountedLaser, ObstacleExtractor
from servoqp.sim.scenario import build_scenario

from conftest import PAPER, random_coordinates

URDF = DESCRIPTION_DIR / "servoqp_mobile_manipulator.urdf"
LOCKED = dict(PAPER.robot.locked_joints)
OBSTACLES = [Circle(np.array([1.6, 0.5]), 0.3), Circle(np.array([0.4, -1.4]), 0.25)]


@pytest.fixture(scope="module")
def robot():
    return RobotModel.from_urdf(URDF, base="unicycle", locked_joints=LOCKED)


def o0_in_laser_frame():
    """``O0 = (Dx, 0)`` of ``F_M`` in the laser's frame."""
    lx, ly, yaw = PAPER.parameters.laser_mount
    dx, dy = PAPER.parameters.Dx - lx, -ly
    return (math.cos(yaw) * dx + math.sin(yaw) * dy, -math.sin(yaw) * dx + math.cos(yaw) * dy)


def states(count, seed=3):
    return random_coordinates(np.random.default_rng(seed), count, position=0.3)


def test_the_mounted_laser_is_the_paper_robot_s(robot):
    scanner = LaserScanner(max_range=6.0)
    mounted = MountedLaser(robot, PAPER.frames.laser, scanner, 0.25, o0_in_laser_frame())
    paper = ObstacleExtractor(laser_mount=PAPER.parameters.laser_mount, window=0.25)
    o0 = np.array([PAPER.parameters.Dx, 0.0])
    for state in states(20):
        q = PAPER.configuration(state)
        closest, seen = mounted.measure(q, OBSTACLES)
        expected = paper.measure_all(
            scanner.scan(PAPER.laser_pose(PAPER.configuration(state)), OBSTACLES), o0
        )
        assert len(seen) == len(expected) > 0
        for ours, theirs in zip(seen, expected, strict=True):
            assert ours.d == pytest.approx(theirs.d, abs=1e-12)
            assert theirs.jacobian is None  # eq. (13)'s closed form, over the same 4 inputs
            np.testing.assert_allclose(
                ours.distance_jacobian(), theirs.distance_jacobian(), atol=1e-12
            )
        assert closest is seen[0]


def test_a_reach_keeps_the_obstacles_nearer_and_the_closest(robot):
    """``reach``: the records of the obstacles nearer than it, and the closest whatever its
    distance: those of the whole scan, the same values, in the same order."""
    scanner = LaserScanner(max_range=6.0)
    mounted = MountedLaser(robot, PAPER.frames.laser, scanner, 0.25, o0_in_laser_frame())
    many = [*OBSTACLES, Circle(np.array([-1.5, 0.8]), 0.2), Circle(np.array([2.5, -1.0]), 0.3)]
    for state in states(20, seed=4):
        q = PAPER.configuration(state)
        closest, every = mounted.measure(q, many)
        assert len(every) >= 3
        for reach in (0.0, every[1].d, every[1].d + 1e-9, math.inf):
            near_closest, near = mounted.measure(q, many, reach=reach)
            expected = [every[0], *(o for o in every[1:] if o.d < reach)]
            assert [o.d for o in near] == [o.d for o in expected]
            assert [o.alpha for o in near] == [o.alpha for o in expected]
            assert near_closest.d == closest.d


def test_a_controller_reads_obstacles_as_far_as_its_tasks_and_constraints_do():
    from servoqp.constraints.obstacle import ObstacleDamper
    from servoqp.controllers.stack import TaskStackController
    from servoqp.tasks import DetourTask, PostureTask

    robot = RobotModel.from_urdf(URDF, base="unicycle", locked_joints=LOCKED)
    damper = ObstacleDamper(0.7, 0.6, 0.05)
    posture = PostureTask(robot.neutral())
    plain = TaskStackController(
        robot,
        [posture],
        inequalities=[damper.inequality],
        uses_all_obstacles=True,
        obstacle_reach=damper.obstacle_reach,
    )
    assert plain.obstacle_reach == 0.7
    detour = DetourTask(
        d_release=1.2, laser_frame=PAPER.frames.laser, camera_frame=PAPER.frames.camera
    )
    both = TaskStackController(
        robot,
        [posture, detour],
        inequalities=[damper.inequality],
        uses_all_obstacles=True,
        obstacle_reach=0.7,
    )
    assert both.obstacle_reach == 1.2
    assert TaskStackController(robot, [posture]).obstacle_reach == 0.0


def test_the_distance_jacobian_matches_finite_differences(robot):
    scanner = LaserScanner(max_range=6.0, resolution=math.radians(0.05))  # dense: a smooth d
    mounted = MountedLaser(robot, PAPER.frames.laser, scanner, 0.25, (0.1, 0.05))
    h = 1e-5
    for state in states(5, seed=8):
        q = PAPER.configuration(state)
        closest, _ = mounted.measure(q, OBSTACLES)
        J = closest.distance_jacobian()
        for i in range(robot.nu):
            step = np.zeros(robot.nu)
            step[i] = h
            ahead, _ = mounted.measure(robot.integrate(q, step, 1.0), OBSTACLES)
            behind, _ = mounted.measure(robot.integrate(q, -step, 1.0), OBSTACLES)
            assert (ahead.d - behind.d) / (2 * h) == pytest.approx(J[i], abs=2e-4)


def scenario(damper: bool):
    constraints = [{"type": "velocity_bounds", "limits": [0.5, 1.0, 1.0, 1.0]}]
    if damper:
        constraints.append(
            {"type": "obstacle_damper", "d_influence": 0.6, "d_security": 0.35, "xi": 0.1}
        )
    return {
        "name": "laser",
        "robot": {"type": "urdf", "urdf": str(URDF), "base": "unicycle", "locked_joints": LOCKED},
        "initial": {"joints": {"arm_joint_1": 1.5}},
        "scene": {"obstacles": [{"type": "circle", "center": [1.5, 0.05], "radius": 0.3}]},
        "sensors": {"laser": {"frame": PAPER.frames.laser, "max_range": 4.0}},
        "controller": {"law": "qp", "mode": "hierarchy", "tasks": [
            {"type": "frame", "frame": "base_link", "axes": ["x", "y"], "gain": 0.5,
             "target": {"position": [3.0, 0.0, 0.0]}, "priority": 0},
            {"type": "posture", "priority": 1}],
            "constraints": constraints},
        "simulation": {"duration": 20.0},
    }  # fmt: skip


def test_the_obstacle_damper_keeps_any_robot_off_the_obstacle():
    """Straight into a circle without the damper (the base's outline, from its URDF's collision
    geometry, meets it: the run says collided); with it, never closer than d_s."""
    run = {}
    for damper in (False, True):
        built = build_scenario(scenario_from_mapping(scenario(damper), "laser.yaml"), Path.cwd())
        output = run_scenario(built)
        result, summary = output.result, output.summary
        assert summary["metrics"]["status"] == ("completed" if damper else "collided")
        run[damper] = summary["metrics"]["min_distance"]
        assert len(result.log["d"]) == len(result.t)
    assert run[False] < 0.2  # the laser's reference point runs into the obstacle
    assert run[True] >= 0.35 - 1e-3  # the damper: d_s is never crossed (to one step's drift)


def test_a_laser_frame_must_be_level_and_exist():
    data = scenario(True)
    data["sensors"]["laser"]["frame"] = "camera_optical_frame"  # z forward, not up
    with pytest.raises(ServoqpError, match=r"sensors.laser: laser frame 'camera_optical_frame'"):
        build_scenario(scenario_from_mapping(data, "laser.yaml"), Path.cwd())
    data["sensors"]["laser"]["frame"] = "laser_fram"
    with pytest.raises(ServoqpError, match="Did you mean 'laser_frame'"):
        build_scenario(scenario_from_mapping(data, "laser.yaml"), Path.cwd())


def test_the_bundled_tiago_scenario_keeps_its_laser_distance():
    """configs/tiago_obstacles.yaml: TIAGo's base laser (a frame added in YAML) measures three
    obstacles; the damper's rows act, d never goes below d_s, the camera task converges."""
    pytest.importorskip("example_robot_data")
    config = Path(__file__).resolve().parents[1] / "configs" / "tiago_obstacles.yaml"
    built = load(config)
    assert built.sensors.laser is not None
    assert built.sensors.laser.frame == "base_laser"
    output = run_scenario(built)
    result, summary = output.result, output.summary
    m = summary["metrics"]
    assert m["status"] == "completed"
    assert m["min_distance"] >= 0.45 - 1e-6  # d_security
    assert np.mean(result.log["d"] < 0.8) > 0.2  # the damper's rows are in play
    camera = result.log["e_camera_points"]
    assert camera[-1] < 2e-3 * camera[0]
    from servoqp.viz.figures import robot_figures

    figures = robot_figures(built, result)  # the base's path and the laser's d, drawn
    assert set(figures) == {"task_errors", "joints", "base", "levels", "active_set"}
    assert len(figures["base"].axes) == 2
    distances = figures["base"].axes[1]  # the laser's d over each obstacle's true distance
    lines = {line.get_label(): line for line in distances.get_lines()}
    assert {"obstacle 1 (true)", "obstacle 2 (true)", "obstacle 3 (true)"} <= set(lines)
    true = np.min([lines[f"obstacle {i} (true)"].get_ydata() for i in (1, 2, 3)], axis=0)
    np.testing.assert_allclose(true, result.log["d_true_P"], atol=1e-12)
    from servoqp.constraints.field_of_view import FrameFieldOfView
    from servoqp.sensors import CameraIntrinsics
    from servoqp.tasks import ControlContext

    camera = built.config.sensors.camera
    assert camera is not None
    spec = built.config.controller.constraints[-1]
    view = FrameFieldOfView(
        CameraIntrinsics(**camera.intrinsics.model_dump()), camera.frame,
        np.array(spec.points), spec.margin_px, 1.0, camera.axes,
    )  # fmt: skip
    for q in result.q[::100]:  # every point 20 px inside the image throughout
        assert np.all(view.inequality(ControlContext.at(built.robot, q)).h >= -1e-9)


def test_the_blend_on_any_robot_is_the_paper_robot_s(robot):
    """(1 - mu(d)) e_a + mu(d) e_b and its J_mu term from a mounted laser: the paper robot's
    blend of the same tasks from its own laser, to 1e-12 (e and J), inside the blend region."""
    from servoqp.sensors.measurements import Measurements
    from servoqp.sensors.suite import SensorSuite
    from servoqp.tasks import BlendedTask, ControlContext, DistanceTask, JointTask

    scanner = LaserScanner(max_range=6.0)
    mounted = MountedLaser(robot, PAPER.frames.laser, scanner, 0.25, o0_in_laser_frame())
    paper = ObstacleExtractor(laser_mount=PAPER.parameters.laser_mount, window=0.25)
    o0 = np.array([PAPER.parameters.Dx, 0.0])
    ours = BlendedTask(JointTask("arm_joint_1", 1.0), DistanceTask(0.6), 2.0, 0.6)
    theirs = BlendedTask(JointTask("q1", 1.0), DistanceTask(0.6), 2.0, 0.6)
    sensors = SensorSuite(robot, OBSTACLES, laser=mounted)
    blended = 0
    for state in states(20):
        q = PAPER.configuration(state)
        sensed = ControlContext(robot, sensors.measure(q, 0.0, all_obstacles=True))
        mine = ours.evaluate(sensed)
        closest = paper.measure(
            scanner.scan(PAPER.laser_pose(PAPER.configuration(state)), OBSTACLES), o0
        )
        empty = np.zeros(0)
        context = ControlContext(PAPER.robot, Measurements(0.0, q, empty, empty, False, closest))
        reference = theirs.evaluate(context)
        np.testing.assert_allclose(mine.e, reference.e, atol=1e-12)
        np.testing.assert_allclose(mine.J, reference.J, atol=1e-12)
        blended += 0.0 < ours.mu(sensed) < 1.0
    assert blended >= 10  # most states inside the blend, where J_mu counts


def test_the_bundled_tiago_pan_camera_scenario():
    """configs/tiago_pan_camera.yaml: TIAGo's head pan as method 1's pan platform (inputs v,
    omega and the pan), its head camera on the scene's target (visual_points, pan_centring on
    any robot), its base laser's damper binding on the approach of three obstacles (hqp)."""
    pytest.importorskip("example_robot_data")
    config = Path(__file__).resolve().parents[1] / "configs" / "tiago_pan_camera.yaml"
    built = load(config)
    assert built.robot.input_names == ["v", "omega", "qdot_head_1_joint"]
    output = run_scenario(built)
    log, m = output.result.log, output.summary["metrics"]
    assert m["status"] == "completed"
    assert m["target_always_visible"]
    assert m["min_distance"] >= 0.45 - 1e-6  # d_security
    d = log["d"]
    rate, bound = np.diff(d) / 0.01, -0.2 * (d[:-1] - 0.45) / (0.8 - 0.45)
    assert np.sum((d[:-1] < 0.8) & (rate - bound < 1e-3)) > 100  # the damper binds
    assert np.max(log["e_pan_centring"]) < 5e-3  # the pan keeps the target centred throughout
    assert m["final_task_errors"]["pan_centring"] < 1e-9
    assert m["final_feature_error"] < 1e-3 < log["feature_error"][0]
    assert np.max(np.abs(np.diff(log["omega"]))) < 0.01  # no chattering: the levels damped


def _eye_in_hand_hqp(data: dict) -> dict:
    """configs/tiago_eye_in_hand.yaml's scene under hqp: its camera task at level 0, the posture
    at level 1, the damper's rows hard (d_security = the blend's d0)."""
    camera = data["controller"]["tasks"][0]["a"]["tasks"][0]
    constraints = data["controller"]["constraints"]
    return {
        **data,
        "name": "tiago_eye_in_hand_hqp",
        "controller": {
            "law": "qp", "mode": "hierarchy", "damping": 1e-3,
            "tasks": [{**camera, "gain": 0.3, "priority": 0}, {"type": "posture", "priority": 1}],
            "constraints": [*constraints, {"type": "obstacle_damper", "d_influence": 0.8,
                                           "d_security": 0.6, "xi": 0.1}],
        },
    }  # fmt: skip


def test_the_bundled_tiago_eye_in_hand_scenario_against_hqp(tmp_path):
    """configs/tiago_eye_in_hand.yaml: law (15)'s strategy as a task stack, a camera on TIAGo's
    wrist, the torso and the arm redundant: the blend takes the base past the obstacle (mu up to
    0.9, d kept above d0) and the camera to its desired image. hqp on the same scene holds
    d_security as a hard row but stops in front of the obstacle: a unicycle whose straight path
    the envelope crosses, with nothing in the hierarchy to turn it away."""
    pytest.importorskip("example_robot_data")
    import yaml

    from servoqp.config.loader import scenario_from_mapping
    from servoqp.runs.compare import compare_scenarios

    config = Path(__file__).resolve().parents[1] / "configs" / "tiago_eye_in_hand.yaml"
    data = yaml.safe_load(config.read_text())
    blend = load(config)
    assert blend.robot.input_names[:3] == ["v", "omega", "qdot_torso_lift_joint"]
    hqp = build_scenario(scenario_from_mapping(_eye_in_hand_hqp(data)), config.parent)
    comparison = compare_scenarios([blend, hqp], tmp_path / "cmp", figures=False)
    law15, hierarchy = (o.summary["metrics"] for o in comparison.outputs)
    assert law15["status"] == "completed"
    stuck = comparison.outputs[1].result.log
    last = stuck["t"] > stuck["t"][-1] - 10.0
    assert np.ptp(stuck["x"][last]) < 0.01  # the base has stopped, 10 s before the end
    assert law15["max_mu"] > 0.9
    assert law15["min_distance"] > 0.6  # the distance regulated to d0 from above
    assert law15["final_feature_error"] < 2e-3
    assert hierarchy["min_distance"] >= 0.6 - 1e-6  # the hard row
    assert hierarchy["final_feature_error"] > 0.1  # stopped at the envelope
    table = (tmp_path / "cmp" / "compare.md").read_text()
    assert "| tiago_eye_in_hand |" in table
    assert "| tiago_eye_in_hand_hqp |" in table
