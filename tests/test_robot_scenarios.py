"""Scenarios of any robot (``robot.type: urdf``): a URDF or an example-robot-data robot, a task
stack from YAML, the configuration integrated at the command; outputs and errors."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
import yaml

from servoqp.config.loader import scenario_from_mapping
from servoqp.exceptions import ServoqpError
from servoqp.runs.runner import run_scenario
from servoqp.sim.scenario import build_scenario
from servoqp.tasks import ControlContext
from test_run_outputs import servoqp

from paper_runs import CONFIGS

PANDA = CONFIGS / "panda_camera.yaml"
PAPER_URDF = CONFIGS.parent / "robot_description" / "servoqp_mobile_manipulator.urdf"


def panda(**changes):
    data = yaml.safe_load(PANDA.read_text())
    for key, value in changes.items():
        data[key] = value
    return data


def build(data):
    return build_scenario(scenario_from_mapping(data, "test.yaml"), CONFIGS)


def errors_of(data):
    with pytest.raises(ServoqpError) as info:
        build(data)
    return str(info.value)


def test_the_bundled_camera_scenario_servoes_within_the_limits():
    scenario = build(panda())
    output = run_scenario(scenario)
    result, summary = output.result, output.summary
    m = summary["metrics"]
    assert m["status"] == "completed"
    camera = result.log["e_camera_points"]
    assert camera[0] > 1.0
    assert camera[-1] < 1e-3 * camera[0]
    # exponential decay at the gain (1/s) once the interaction matrix is accurate
    late = np.log(camera[400] / camera[600]) / 2.0
    assert late == pytest.approx(1.0, rel=0.1)
    assert m["min_joint_limit_margin"] > 0.0
    assert m["max_velocity_ratio"] <= 1.0 + 1e-9
    assert np.all(np.isfinite(result.qdot))


def test_any_urdf_file_with_a_frame_task():
    """The paper robot's URDF read as any robot (a planar-free, fixed-base tree): a frame task."""
    data = {
        "name": "urdf_arm",
        "robot": {"type": "urdf", "urdf": str(PAPER_URDF)},
        "controller": {
            "law": "qp",
            "mode": "weighted",
            "tasks": [
                {"type": "frame", "frame": "camera_optical_frame", "axes": ["x", "y"], "gain": 2.0,
                 "target": {"position": [0.4, 0.3, 0.0]}},
                {"type": "posture", "weight": 1e-4},
            ],
            "constraints": [{"type": "joint_limits"}, {"type": "velocity_bounds"}],
        },
        "simulation": {"duration": 4.0},
    }  # fmt: skip
    scenario = build(data)
    output = run_scenario(scenario)
    result, summary = output.result, output.summary
    assert summary["metrics"]["status"] == "completed"
    assert result.log["e_frame"][-1] < 1e-3 < result.log["e_frame"][0]


def test_noise_is_seeded():
    noisy = panda(simulation={"duration": 1.0, "joint_noise_std": 0.01, "seed": 3})
    a = run_scenario(build(noisy)).result
    b = run_scenario(build(noisy)).result
    clean = run_scenario(build(panda(simulation={"duration": 1.0}))).result
    np.testing.assert_array_equal(a.qdot, b.qdot)
    assert np.max(np.abs(a.qdot - clean.qdot)) > 1e-3


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ({"robot": {"type": "urdff"}}, "robot.type = 'urdff': unknown robot type. Did you mean 'urdf'?"),
        ({"robot": {"type": "urdf", "urdf": "a.urdf", "example_robot_data": "panda"}},
         "give exactly one of urdf and example_robot_data"),
        ({"robot": {"type": "urdf", "example_robot_data": "pandaa"}}, "Did you mean 'panda'?"),
        ({"robot": {"type": "urdf", "example_robot_data": "panda",
                    "locked_joints": {"panda_finger_joint": 0.0}}}, "no joint 'panda_finger_joint' to lock"),
        ({"initial": {"joints": {"panda_joint44": 0.1}}}, "initial: "),
        ({"initial": {"joints": {"panda_joint44": 0.1}}}, "Did you mean 'panda_joint4'?"),
        ({"initial": {"posture": "home"}}, "initial: posture: no posture 'home'; known: neutral, default"),
        ({"simulation": {"dtt": 0.01}}, "simulation.dtt: unknown key. Did you mean 'dt'?"),
    ],
)  # fmt: skip
def test_errors_name_the_key(change, expected):
    assert expected in errors_of(panda(**change))


@pytest.mark.parametrize(
    ("task_or_constraint", "expected"),
    [
        ({"type": "frame", "frame": "panda_hnd", "target": "initial"},
         "controller.tasks[0] (frame): "),
        ({"type": "frame", "frame": "panda_hnd", "target": "initial"}, "Did you mean 'panda_hand'?"),
        ({"type": "camera_points", "frame": "panda_hand"}, "points: 'target' needs a scene target"),
        ({"type": "visual_points"}, "controller.tasks[0] (visual_points): needs a camera and a "
         "target: the paper robot's, or on any robot sensors.camera and scene.target"),
        ({"constraint": {"type": "obstacle_damper", "d_influence": 0.7, "d_security": 0.6}},
         "controller.constraints[0] (obstacle_damper): needs a laser: the paper robot's, or on "
         "any robot sensors.laser"),
        ({"type": "distance", "d0": 0.5}, "controller.tasks[0] (distance): needs a laser"),
    ],
)  # fmt: skip
def test_paper_only_parts_and_bad_names_on_any_robot(task_or_constraint, expected):
    data = panda()
    if "constraint" in task_or_constraint:
        data["controller"]["constraints"] = [task_or_constraint["constraint"]]
    else:
        data["controller"]["tasks"] = [task_or_constraint]
    assert expected in errors_of(data)


def test_cli_run_writes_the_outputs_of_any_robot(tmp_path):
    data = panda(simulation={"duration": 0.5})
    config = tmp_path / "panda.yaml"
    config.write_text(yaml.safe_dump(data))
    result = servoqp("run", config, "--out", tmp_path / "run", "--quiet")
    assert result.returncode == 0, result.stderr
    assert "panda_camera: completed after 0.5 s simulated" in result.stdout
    out = tmp_path / "run"
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["metrics"]["final_task_errors"]) == {"camera_points", "posture"}
    with (out / "log.csv").open() as log:
        rows = list(csv.reader(log))
    assert rows[0][:3] == ["t", "q_panda_joint1", "q_panda_joint2"]  # panda: a fixed base
    assert "qdot_panda_joint7" in rows[0]
    assert rows[0][-8:] == [
        "e_camera_points",
        "e_posture",
        "r_level1",
        "r_level2",
        "active_velocity_bounds",
        "active_joint_limits",
        "fault",
        "phase",
    ]
    assert len(rows) == 51
    assert sorted(p.name for p in (out / "figures").iterdir()) == [
        "active_set.png", "joints.png", "levels.png", "task_errors.png",
    ]  # fmt: skip
    resolved = yaml.safe_load((out / "config.resolved.yaml").read_text())
    assert resolved["robot"]["example_robot_data"] == "panda"
    assert servoqp("check", out / "config.resolved.yaml").returncode == 0


ONE_JOINT = """<robot name="one_joint">
  <link name="base"><visual><geometry>{base}</geometry></visual></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="arm"/>
  <joint name="tip_joint" type="fixed"><parent link="arm"/><child link="tip"/>
    <origin xyz="0.5 0 0"/></joint>
  <link name="tip"/>
</robot>
"""


def one_joint(tmp_path, base="<box size='0.1 0.1 0.1'/>"):
    (tmp_path / "one.urdf").write_text(ONE_JOINT.format(base=base))
    return {
        "name": "one_joint",
        "robot": {"type": "urdf", "urdf": str(tmp_path / "one.urdf")},
        "controller": {"law": "qp", "tasks": [
            {"type": "frame", "frame": "tip", "axes": ["y"], "gain": 2.0,
             "target": {"position": [0.0, 0.3, 0.0]}}]},
        "simulation": {"duration": 3.0},
    }  # fmt: skip


def test_a_robot_of_one_joint(tmp_path):
    """One input: Pinocchio's one-column Jacobians stay matrices (6 x 1), the hierarchy solves."""
    scenario = build(one_joint(tmp_path))
    assert scenario.robot.frame_jacobian(scenario.q0, "tip").shape == (6, 1)
    output = run_scenario(scenario)
    result, summary = output.result, output.summary
    assert summary["metrics"]["status"] == "completed"
    assert result.log["e_frame"][-1] < 1e-2 * result.log["e_frame"][0]
    task = scenario.controller.tasks[0]
    final = task.evaluate(ControlContext.at(scenario.robot, result.final_q)).e
    assert abs(final[0]) < 1e-3  # the y of log6(T_target^-1 T_tip), in the tip's axes


def test_a_missing_mesh_stops_an_html_run_before_it_starts(tmp_path):
    data = one_joint(tmp_path, base="<mesh filename='package://nowhere/base.stl'/>")
    config = tmp_path / "one.yaml"
    config.write_text(yaml.safe_dump(data))
    result = servoqp("run", config, "--out", tmp_path / "run", "--viewer", "html", "--quiet")
    assert result.returncode == 2
    assert "names 1 mesh file not on disk (first: package://nowhere/base.stl)" in result.stderr
    assert "robot.package_dirs" in result.stderr
    assert not (tmp_path / "run").exists()
    assert "Traceback" not in result.stderr


def test_compare_the_same_tasks_weighted_and_prioritised(tmp_path):
    paths = []
    for mode in ("hierarchy", "weighted"):
        data = panda(name=mode, simulation={"duration": 2.0})
        data["controller"]["mode"] = mode
        if mode == "weighted":  # one level: the posture as a light cost
            data["controller"]["tasks"][1].update(priority=0, weight=1e-4)
        paths.append(tmp_path / f"{mode}.yaml")
        paths[-1].write_text(yaml.safe_dump(data))
    result = servoqp("compare", *paths, "--out", tmp_path / "cmp", "--quiet")
    assert result.returncode == 0, result.stderr
    with (tmp_path / "cmp" / "compare.csv").open() as table:
        rows = {row["scenario"]: row for row in csv.DictReader(table)}
    assert rows["hierarchy"]["law"] == "qp, hierarchy"
    assert rows["weighted"]["law"] == "qp, weighted"
    for row in rows.values():
        assert row["status"] == "completed"
        assert float(row["e_camera_points"]) < 0.2  # from 1.34, after 2 s at 1 /s
    figures = sorted(p.name for p in (tmp_path / "cmp" / "figures").iterdir())
    assert figures == ["error_camera_points.png", "error_posture.png"]


def test_compare_puts_any_robot_and_the_paper_s_in_one_table(tmp_path):
    """A TIAGo run, a Panda run and a paper run side by side: the columns they have, n/a where
    one has not (Panda has no laser and no target)."""
    pytest.importorskip("example_robot_data")
    paths = []
    for name, data in (
        ("tiago", yaml.safe_load((CONFIGS / "tiago_pan_camera.yaml").read_text())),
        ("arm", panda()),
        ("paper", yaml.safe_load((CONFIGS / "paper_method2.yaml").read_text())),
    ):
        data["simulation"]["duration"] = 0.5
        path = tmp_path / f"{name}.yaml"
        path.write_text(yaml.safe_dump(data))
        paths.append(path)
    result = servoqp("compare", *paths, "--out", tmp_path / "c", "--quiet")
    assert result.returncode == 0, result.stderr
    with (tmp_path / "c" / "compare.csv").open() as table:
        rows = {row["scenario"]: row for row in csv.DictReader(table)}
    assert set(rows) == {"tiago_pan_camera", "panda_camera", "paper_method2"}
    assert rows["panda_camera"]["final_feature_error"] == ""  # no target: n/a
    assert rows["panda_camera"]["min_distance_true"] == ""  # no laser: n/a
    for name in ("tiago_pan_camera", "paper_method2"):
        assert float(rows[name]["final_feature_error"]) > 0.0
        assert float(rows[name]["min_distance_true"]) > 0.45
    for row in rows.values():
        assert row["status"] == "completed"
        assert float(row["min_joint_limit_margin"]) > 0.0
    table = (tmp_path / "c" / "compare.md").read_text()
    assert "| tiago_pan_camera | `qp, hierarchy` |" in table
    assert "| panda_camera | `qp, hierarchy` |" in table
    assert "| paper_method2 | `law15` |" in table
    assert "| n/a |" in table


def paper(**initial):
    data = yaml.safe_load((CONFIGS / "paper_method2.yaml").read_text())
    data["initial"] = {"x": 0.7, "y": 7.0, **initial}
    return data


@pytest.mark.parametrize(
    ("data", "message"),
    [
        (
            lambda: panda(initial={"posture": "default", "joints": {"panda_joint4": 0.5}}),
            "initial.joints.panda_joint4 = 0.5 is outside the limits of joint 'panda_joint4', "
            "[-3.072, -0.0698] rad or m ([-176, -3.999] deg).",
        ),
        # The paper's robot is checked as any other (it ran "completed" with q1 = 90 rad).
        (
            lambda: paper(joints={"q1": 90.0}),
            "initial.joints.q1 = 90 is outside the limits of joint 'arm_joint_1', [-1.396, "
            "4.538] rad or m ([-80, 260] deg). initial.joints takes rad (or m); for 90 deg "
            "write joints_deg: {q1: 90}.",
        ),
        (
            lambda: paper(joints_deg={"q1": 1000.0}),
            "initial.joints_deg.q1 = 1000 deg (17.45 rad) is outside the limits of joint "
            "'arm_joint_1'",
        ),
        (
            lambda: paper(joints_deg={"q5": -120.0}),
            "initial.joints_deg.q5 = -120 deg (-2.094 rad) is outside the limits of joint "
            "'arm_joint_5', [-2, 2] rad or m ([-114.6, 114.6] deg).",
        ),
    ],
    ids=["panda", "paper rad for deg", "paper deg", "paper q5"],
)
def test_an_initial_joint_beyond_its_limits_is_refused_on_every_robot(data, message):
    assert message in errors_of(data())


@pytest.mark.parametrize("mode", ["hierarchy", "weighted"])
def test_an_infeasible_step_commands_zero_and_says_why(mode):
    """Bounds no command meets (lb > ub): zeros, never NaN, and the solver's reason."""
    from servoqp.controllers.stack import TaskStackController
    from servoqp.qp import Bounds
    from servoqp.robot import RobotModel
    from servoqp.tasks import PostureTask

    arm = RobotModel.from_example_robot_data("ur5")
    q = arm.neutral()
    impossible = Bounds(np.full(arm.nu, 1.0), np.full(arm.nu, -1.0))
    controller = TaskStackController(
        arm, [PostureTask(q + 0.1)], mode=mode, bounds=[lambda context: impossible]
    )
    qdot, status = controller.solve(ControlContext.at(arm, q))
    np.testing.assert_array_equal(qdot, np.zeros(arm.nu))
    assert status.startswith("failed: ")
    if mode == "hierarchy":  # the cascade names the bound
        assert "infeasible: input 0 has a lower bound 1 above its upper bound -1" in status
    else:
        assert "infeasible: no command meets the hard constraints" in status


MINIMAL = {
    "distance": {"d0": 0.5},
    "blend": {"a": {"type": "posture"}, "b": {"type": "posture"}, "d_start": 0.7, "d_end": 0.6},
    "visual_points": {},
    "pan_centring": {},
    "obstacle_damper": {"d_influence": 0.7, "d_security": 0.6},
    "field_of_view": {},
    "detour": {},
}
"""A spec of each type that needs a sensor, with what it needs besides."""


def test_every_sensor_a_type_declares_is_asked_of_the_scenario():
    """The registry declares what each type needs; on a robot without a laser or a camera
    (panda), each type that needs one is refused at load, with its key path and the need."""
    from servoqp.constraints import CONSTRAINTS
    from servoqp.tasks import TASKS
    from servoqp.tasks.registry import NEEDS

    sensing = {"laser", "target", "camera"}
    declared = {
        name: set(registry.needs(name)) & sensing
        for registry in (TASKS, CONSTRAINTS)
        for name in registry
        if set(registry.needs(name)) & sensing
    }
    assert set(declared) == set(MINIMAL)  # a new type that needs a sensor gets a case here
    for name, needs in declared.items():
        data = panda()
        spec = {"type": name, **MINIMAL[name]}
        if name in CONSTRAINTS:
            data["controller"]["constraints"] = [spec]
            where = f"controller.constraints[0] ({name})"
        else:
            data["controller"]["tasks"] = [spec]
            where = f"controller.tasks[0] ({name})"
        registry = CONSTRAINTS if name in CONSTRAINTS else TASKS
        need = next(n for n in registry.needs(name) if n in needs)  # the first it lacks
        assert f"{where}: needs {NEEDS[need]}." in errors_of(data)


def test_a_camera_task_behind_its_camera_at_the_start_is_refused():
    """Points behind the camera: the task cannot be evaluated, so check and run refuse it (it
    ran 'completed', its error 0, the robot still)."""
    data = panda()
    task = data["controller"]["tasks"][0]
    task["points"] = [[x, y, 1.5] for x, y, _ in task["points"]]  # above the hand, looking down
    task["desired_pose"] = {"position": [0.307, 0.0, 1.0], "rpy_deg": [0.0, 0.0, 0.0]}
    message = errors_of(data)
    assert "controller.tasks[0] (camera_points 'camera_points'): at the initial configuration" in (
        message
    )
    assert "is behind camera frame 'panda_hand'" in message
    assert "the task cannot be evaluated" in message


def test_a_camera_task_that_becomes_unevaluable_ends_the_run_saying_so(tmp_path):
    """The hand turned away (three joints, a level above the camera task): once a point is behind
    the camera the run ends ``task_unevaluable``, exit 3, the task and the reason named."""
    data = panda()
    turn = [{"type": "joint", "joint": joint, "target": target, "gain": 1.0, "priority": 0}
            for joint, target in (("panda_joint2", 1.0), ("panda_joint4", -0.5),
                                  ("panda_joint6", 3.7))]  # fmt: skip
    data["controller"]["tasks"] = [*turn, *[dict(t, priority=t["priority"] + 1)
                                            for t in data["controller"]["tasks"]]]  # fmt: skip
    file = tmp_path / "turning.yaml"
    file.write_text(yaml.safe_dump(data))
    result = servoqp("run", file, "--out", tmp_path / "out", "--quiet", "--no-figures")
    assert result.returncode == 3, result.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    status = summary["metrics"]["status"]
    assert status == "task_unevaluable", summary["metrics"]
    assert "task 'camera_points': point " in summary["metrics"]["message"]
    assert "is behind camera frame 'panda_hand'" in summary["metrics"]["message"]


def test_a_target_out_of_view_ends_target_lost_on_the_paper_robot(tmp_path):
    """The paper's robot turned away from the target, its points still in front but outside the
    image: the run ends ``target_lost`` (exit 3) as a campaign judges it, not 'completed'."""
    data = yaml.safe_load((CONFIGS / "paper_method2.yaml").read_text())
    data["initial"]["theta_deg"] = 60.0
    data["simulation"]["duration"] = 2.0
    file = tmp_path / "away.yaml"
    file.write_text(yaml.safe_dump(data))
    result = servoqp("run", file, "--out", tmp_path / "out", "--quiet", "--no-figures")
    assert result.returncode == 3, result.stderr
    metrics = json.loads((tmp_path / "out" / "summary.json").read_text())["metrics"]
    assert metrics["status"] == "target_lost"
    assert (
        "the target was never in the camera's image (200 of 200 steps out of view)"
        in (metrics["message"])
    )


def test_posture_names_are_one_set_everywhere():
    """neutral and the SRDF's postures, in initial.posture and in a posture task alike."""
    data = panda(initial={"posture": "neutral", "joints": {"panda_joint4": -1.0}})
    data["controller"]["tasks"][1]["target"] = "neutral"
    scenario = build(data)
    expected = scenario.robot.neutral()
    expected[scenario.robot.configuration_index("panda_joint4")] = -1.0  # 0 is beyond its limit
    np.testing.assert_array_equal(scenario.q0, expected)
    data["controller"]["tasks"][1]["target"] = "home"
    assert "target: no posture 'home'; known: initial, neutral, default." in errors_of(data)
    assert "posture: no posture 'home'; known: neutral, default." in errors_of(
        panda(initial={"posture": "home"})
    )


def test_a_urdf_whose_meshes_are_missing_is_reported_by_check_and_refused_by_a_viewer(tmp_path):
    """check passed it, then run --viewer html failed after the simulation with Pinocchio's
    text. check now warns (the run itself needs no mesh); a viewer is refused up front."""
    from pathlib import Path

    source = Path(__file__).parents[1] / "robot_description" / "pioneer_pan.urdf"
    urdf = tmp_path / "pioneer_meshes.urdf"
    text = source.read_text()
    link = text.index("<link", text.index("<robot"))
    urdf.write_text(text[:link] + (
        '<link name="decor"><visual><geometry><mesh filename="package://nowhere/base.stl"/>'
        '</geometry></visual></link>\n'
        '  <joint name="decor_mount" type="fixed"><parent link="base_link"/>'
        '<child link="decor"/></joint>\n  '
    ) + text[link:])  # fmt: skip
    data = yaml.safe_load((CONFIGS / "pioneer_pan.yaml").read_text())
    data["robot"]["urdf"] = str(urdf)
    data["simulation"]["duration"] = 0.5
    config = tmp_path / "meshes.yaml"
    config.write_text(yaml.safe_dump(data))
    checked = servoqp("check", config)
    assert checked.returncode == 0, checked.stderr
    assert "names 1 mesh file not on disk (first: package://nowhere/base.stl)" in checked.stderr
    assert "robot.package_dirs" in checked.stderr
    viewed = servoqp("run", config, "--out", tmp_path / "out", "--viewer", "html")
    assert viewed.returncode == 2
    assert viewed.stderr.startswith("error: --viewer html: ")
    assert "%" not in viewed.stderr  # refused before a step was simulated
    assert not (tmp_path / "out").exists()
