"""A unicycle base for any URDF (``RobotModel.from_urdf(..., base="unicycle")``).

The paper robot's own URDF, read as any robot on a unicycle base with the paper's locked joints,
must be the paper robot: the same camera Jacobian (hence eq. (1)), the same exact integration.
Jacobians over the inputs are checked against finite differences of the integration.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from servoqp.config.loader import scenario_from_mapping
from servoqp.exceptions import RobotDescriptionError, ServoqpError
from servoqp.robot import DESCRIPTION_DIR, RobotModel, Wheels, integrate_unicycle, load_robot
from servoqp.runs.runner import load, run_scenario
from servoqp.sim.scenario import build_scenario

from conftest import PAPER, random_coordinates

URDF = DESCRIPTION_DIR / "servoqp_mobile_manipulator.urdf"
LOCKED = dict(PAPER.robot.locked_joints)


@pytest.fixture(scope="module")
def unicycle():
    return RobotModel.from_urdf(URDF, base="unicycle", locked_joints=LOCKED)


def states(count, seed=3):
    return random_coordinates(np.random.default_rng(seed), count, position=2.0)


def test_the_inputs_are_v_omega_and_the_joints(unicycle):
    assert unicycle.base == "unicycle"
    assert (unicycle.nq, unicycle.nv, unicycle.nu) == (6, 5, 4)
    S = unicycle.input_map
    np.testing.assert_array_equal(S[:3, :2], [[1, 0], [0, 0], [0, 1]])  # vy = 0
    np.testing.assert_array_equal(S[3:, 2:], np.eye(2))
    assert unicycle.joint_names == ["arm_joint_1", "arm_joint_5"]
    limits = unicycle.position_limits()
    np.testing.assert_array_equal(limits.input_indices, [2, 3])  # input columns, not nv's


def test_the_paper_robot_is_a_urdf_on_a_unicycle_base(unicycle):
    for state in states(20):
        q = PAPER.configuration(state)
        local = unicycle.frame_jacobian(q, PAPER.frames.camera, "local")
        assert local.shape == (6, 4)
        # rows vx, vz, wy of the camera twist: the paper's T_red = J_arm qdot, eq. (1)
        np.testing.assert_allclose(
            local[[0, 2, 4]], PAPER.camera_jacobian(PAPER.configuration(state)), atol=1e-12
        )
        np.testing.assert_allclose(
            local[[0, 2, 4]], PAPER.paper_jacobian(PAPER.configuration(state)), atol=1e-12
        )


def test_integration_is_the_exact_unicycle_arc(unicycle):
    u = np.array([0.4, 0.7, -0.3, 0.2])
    for state in states(10):
        q = PAPER.configuration(state)
        for dt in (0.01, 0.5, 2.0):  # long steps: the arc, not a first-order step
            x, y, theta = integrate_unicycle(*state[:3], u[0], u[1], dt)
            arm = state[3:] + dt * u[2:]
            expected = PAPER.configuration([x, y, theta, *arm])
            np.testing.assert_allclose(unicycle.integrate(q, u, dt), expected, atol=1e-12)


def test_jacobians_over_the_inputs_match_finite_differences(unicycle):
    frame = PAPER.frames.camera
    h = 1e-6
    for state in states(5, seed=11):
        q = PAPER.configuration(state)
        J = unicycle.frame_jacobian(q, frame, "local")
        placement = unicycle.frame_placement(q, frame)
        columns = []
        for i in range(unicycle.nu):
            step = np.zeros(unicycle.nu)
            step[i] = h
            moved = unicycle.frame_placement(unicycle.integrate(q, step, 1.0), frame)
            columns.append(pin.log6(placement.actInv(moved)).vector / h)  # LOCAL twist
        np.testing.assert_allclose(J, np.column_stack(columns), atol=1e-6)
        P = unicycle.point_jacobian(q, frame, [0.1, 0.0, 0.2])
        p0 = unicycle.point_position(q, frame, [0.1, 0.0, 0.2])
        fd = [
            (unicycle.point_position(unicycle.integrate(q, e * h, 1.0), frame, [0.1, 0.0, 0.2])
             - p0) / h
            for e in np.eye(unicycle.nu)
        ]  # fmt: skip
        np.testing.assert_allclose(P, np.column_stack(fd), atol=1e-6)


def test_a_sideways_velocity_is_no_input(unicycle):
    q = PAPER.configuration(np.array([0.0, 0.0, 0.3, 1.0, 0.0]))
    J = unicycle.point_jacobian(q, "base_link")
    heading = np.array([math.cos(0.3), math.sin(0.3), 0.0])
    np.testing.assert_allclose(J[:, 0], heading, atol=1e-12)  # v moves the base forward only
    np.testing.assert_allclose(J[:, 1], 0.0, atol=1e-12)  # omega turns it on the spot


def test_the_planar_base_keeps_its_three_velocities():
    planar = RobotModel.from_urdf(URDF, base="planar", locked_joints=LOCKED)
    assert (planar.base, planar.nu) == ("planar", 5)
    np.testing.assert_array_equal(planar.input_map, np.eye(5))


def test_a_base_must_be_one_of_four():
    with pytest.raises(RobotDescriptionError, match="fixed, floating, planar, unicycle"):
        RobotModel.from_urdf(URDF, base="wheels")  # type: ignore[arg-type]


def scenario(**initial):
    return {
        "name": "unicycle",
        "robot": {"type": "urdf", "urdf": str(URDF), "base": "unicycle", "locked_joints": LOCKED},
        "initial": {"joints": {"arm_joint_1": 1.5}, **initial},
        "controller": {"law": "qp", "tasks": [
            {"type": "frame", "frame": "base_link", "axes": ["x", "y"], "gain": 1.0,
             "target": {"position": [1.5, 0.8, 0.0]}},
            {"type": "posture", "weight": 1e-4}],
            "constraints": [{"type": "velocity_bounds", "limits": [0.5, 1.0, 1.0, 1.0]}]},
        "simulation": {"duration": 12.0},
    }  # fmt: skip


def test_a_scenario_drives_a_unicycle_base_to_a_point():
    """YAML: robot.base unicycle and initial's x, y, theta_deg; the base reaches a point to its side,
    which it can only do by turning (it never slides), within its velocity bounds."""
    built = build_scenario(
        scenario_from_mapping(scenario(x=0.0, y=0.0, theta_deg=0.0), "u.yaml"), Path.cwd()
    )
    output = run_scenario(built)
    result, summary = output.result, output.summary
    assert summary["metrics"]["status"] == "completed"
    assert result.log["e_frame"][-1] < 0.02 * result.log["e_frame"][0]
    assert np.max(np.abs(result.qdot[:, 0])) <= 0.5 + 1e-9
    headings = np.unwrap(np.arctan2(result.q[:, 3], result.q[:, 2]))
    assert np.ptp(headings) > 0.3  # it turned
    steps = np.diff(result.q[:, :2], axis=0)
    middle = 0.5 * (headings[:-1] + headings[1:])  # an arc's chord is along its mid-heading
    sideways = -steps[:, 0] * np.sin(middle) + steps[:, 1] * np.cos(middle)
    assert np.max(np.abs(sideways)) < 1e-12


def test_a_base_pose_needs_a_planar_base():
    data = scenario(x=0.0, y=0.0, theta_deg=0.0)
    data["robot"]["base"] = "fixed"
    with pytest.raises(ServoqpError, match="x, y, theta_deg: only a planar or unicycle base"):
        build_scenario(scenario_from_mapping(data, "u.yaml"), Path.cwd())


TIAGO_WHEELS = Wheels("wheel_left_joint", "wheel_right_joint", radius=0.0985, track=0.4044)


@pytest.fixture(scope="module")
def tiago():
    pytest.importorskip("example_robot_data")
    return RobotModel.from_example_robot_data(
        "tiago_no_hand", base="unicycle", wheels=TIAGO_WHEELS
    )


def test_tiago_s_wheels_roll_without_slipping(tiago):
    """The wheels turn with (v, omega): each wheel's contact point with the floor is still."""
    assert tiago.nu == tiago.nv - 3  # vy and the two wheels are no inputs
    assert "wheel_left_joint" not in tiago.joint_names
    rng = np.random.default_rng(5)
    for _ in range(5):
        q = tiago.random_configuration(rng, margin=0.1)
        for link in ("wheel_left_link", "wheel_right_link"):
            centre = tiago.point_position(q, link)
            assert centre[2] == pytest.approx(TIAGO_WHEELS.radius, abs=1e-4)  # on the floor
            rotation = tiago.frame_placement(q, link).rotation
            contact = rotation.T @ np.array([0.0, 0.0, -centre[2]])  # in the wheel's frame
            J = tiago.point_jacobian(q, link, contact)
            np.testing.assert_allclose(J[:, :2], 0.0, atol=1e-9)  # v and omega move it not
            np.testing.assert_allclose(J[:, 2:], 0.0, atol=1e-12)  # nor do the arm's joints


def test_tiago_s_wheel_angles_follow_the_base(tiago):
    q = tiago.neutral()
    u = np.zeros(tiago.nu)
    u[:2] = 0.3, 0.5  # m/s, rad/s
    moved = tiago.integrate(q, u, 0.5)  # each wheel turns less than pi: no wrap
    turned = tiago.difference(q, moved) / 0.5  # the constant generalised velocity
    left = tiago.model.joints[tiago.model.getJointId("wheel_left_joint")].idx_v
    right = tiago.model.joints[tiago.model.getJointId("wheel_right_joint")].idx_v
    half = TIAGO_WHEELS.track / 2
    assert turned[left] == pytest.approx((0.3 - 0.5 * half) / TIAGO_WHEELS.radius, rel=1e-12)
    assert turned[right] == pytest.approx((0.3 + 0.5 * half) / TIAGO_WHEELS.radius, rel=1e-12)


def test_wheels_are_refused_without_a_unicycle_base():
    with pytest.raises(RobotDescriptionError, match="wheels need a unicycle base"):
        RobotModel.from_urdf(URDF, base="planar", wheels=TIAGO_WHEELS)
    with pytest.raises(RobotDescriptionError, match="no joint 'wheel_left_joint'"):
        RobotModel.from_urdf(URDF, base="unicycle", wheels=TIAGO_WHEELS)
    with pytest.raises(RobotDescriptionError, match="radius must be > 0"):
        Wheels("a", "b", radius=0.0, track=0.4)


def test_the_bundled_tiago_scenario_servoes_with_its_wheeled_base():
    """configs/tiago_camera.yaml: the head camera's error decays at about its gain (0.5 / s)
    while the base drives and turns without sliding, within its bounds and the URDF limits."""
    pytest.importorskip("example_robot_data")
    config = Path(__file__).resolve().parents[1] / "configs" / "tiago_camera.yaml"
    built = load(config)
    assert built.robot.base == "unicycle"
    output = run_scenario(built)
    result, summary = output.result, output.summary
    m = summary["metrics"]
    assert m["status"] == "completed"
    assert m["min_joint_limit_margin"] > 0.0
    assert m["max_velocity_ratio"] <= 1.0 + 1e-9
    camera = result.log["e_camera_points"]
    assert camera[-1] < 2e-3 * camera[0]
    rate = np.log(camera[500] / camera[1400]) / 9.0
    assert rate == pytest.approx(0.5, rel=0.15)
    headings = np.unwrap(np.arctan2(result.q[:, 3], result.q[:, 2]))
    assert np.ptp(headings) > 0.2  # it turned
    assert np.ptp(result.q[:, 0]) > 0.5  # and drove
    middle = 0.5 * (headings[:-1] + headings[1:])
    steps = np.diff(result.q[:, :2], axis=0)
    sideways = -steps[:, 0] * np.sin(middle) + steps[:, 1] * np.cos(middle)
    assert np.max(np.abs(sideways)) < 1e-12


def test_a_joint_task_by_name_on_any_robot(tiago):
    from servoqp.tasks import ControlContext, JointTask

    q = tiago.neutral()
    q[tiago.configuration_index("head_1_joint")] = 0.3
    value = JointTask("head_1_joint", 0.1).evaluate(ControlContext.at(tiago, q))
    assert value.e[0] == pytest.approx(0.2)
    iq, iu = tiago.joint_input("head_1_joint")
    assert iq == tiago.configuration_index("head_1_joint")
    expected = np.zeros((1, tiago.nu))
    expected[0, iu] = 1.0
    np.testing.assert_array_equal(value.J, expected)
    # the row is the joint's input: the task's rate is J u for any input
    u = np.random.default_rng(1).normal(size=tiago.nu)
    rate = (tiago.integrate(q, u, 1e-6)[iq] - q[iq]) / 1e-6
    assert rate == pytest.approx(float((value.J @ u)[0]), rel=1e-6)
    with pytest.raises(RobotDescriptionError, match="Did you mean 'head_1_joint'"):
        JointTask("head_1_joynt", 0.0).evaluate(ControlContext.at(tiago, q))


def test_frames_added_to_a_urdf():
    import pinocchio as pin

    from servoqp.robot import AddedFrame

    offset = pin.SE3(pin.rpy.rpyToMatrix(0.1, 0.2, 0.3), np.array([0.1, -0.2, 0.3]))
    robot = RobotModel.from_urdf(
        URDF, base="unicycle", locked_joints=LOCKED,
        frames=[AddedFrame("tool", "camera_optical_frame", offset)],
    )  # fmt: skip
    q = PAPER.configuration(np.array([0.3, -0.2, 0.4, 1.2, 0.3]))
    expected = robot.frame_placement(q, "camera_optical_frame") * offset
    np.testing.assert_allclose(robot.frame_pose(q, "tool"), expected.homogeneous, atol=1e-12)
    # it moves with its parent: the same point Jacobian as the offset point of the parent
    np.testing.assert_allclose(
        robot.point_jacobian(q, "tool"),
        robot.point_jacobian(q, "camera_optical_frame", offset.translation), atol=1e-12,
    )  # fmt: skip
    with pytest.raises(RobotDescriptionError, match="'base_link' is already a frame"):
        RobotModel.from_urdf(URDF, frames=[AddedFrame("base_link", "base_link", offset)])
    with pytest.raises(RobotDescriptionError, match="Did you mean 'arm_link_6'"):
        RobotModel.from_urdf(URDF, frames=[AddedFrame("cam", "arm_link_7", offset)])


def test_logs_name_the_base_and_the_joints(tiago):
    assert len(tiago.configuration_names) == tiago.nq
    assert len(tiago.input_names) == tiago.nu
    assert tiago.configuration_names[:5] == [
        "x",
        "y",
        "cos_theta",
        "sin_theta",
        "q_torso_lift_joint",
    ]
    assert tiago.input_names[:3] == ["v", "omega", "qdot_torso_lift_joint"]
    assert "q_wheel_left_joint_cos" in tiago.configuration_names  # a continuous joint: 2 numbers
    assert not any("wheel" in name for name in tiago.input_names)  # the base turns them


def test_the_field_of_view_on_any_robot_is_the_paper_robot_s(unicycle):
    """FrameFieldOfView (a camera on a frame, world points, the full L J_frame) on the paper
    URDF read as any robot: the paper's field-of-view rows, to 1e-12 (the camera's twist has
    only the three components of T_red in the planar configuration)."""
    from servoqp.config.loader import load_scenario
    from servoqp.constraints.field_of_view import FieldOfView, FrameFieldOfView
    from servoqp.sim.scenario import build_scenario
    from servoqp.tasks import ControlContext

    scene = build_scenario(
        load_scenario(Path(__file__).parents[1] / "configs" / "paper_method2.yaml")
    )
    intrinsics = scene.sensors.camera.intrinsics
    theirs = FieldOfView(intrinsics, 20.0, 1.5)
    ours = FrameFieldOfView(
        intrinsics, PAPER.frames.camera, scene.scene.target.points, 20.0, 1.5, "paper"
    )
    for offset in states(10, seed=4):
        # near the start: the target ahead
        state = PAPER.configuration(PAPER.state(scene.q0) + 0.05 * offset)
        expected = theirs.inequality(
            ControlContext(scene.robot, scene.sensors.measure(state, 0.0, "O0"))
        )
        got = ours.inequality(ControlContext.at(unicycle, state))
        np.testing.assert_allclose(got.G, expected.G, atol=1e-12)
        np.testing.assert_allclose(got.h, expected.h, atol=1e-12)


def test_opencv_axes_put_the_image_edges_where_the_pixels_are():
    from servoqp.constraints.field_of_view import FieldOfView
    from servoqp.sensors import CameraIntrinsics

    intrinsics = CameraIntrinsics(fx=500.0, fy=400.0, cx=300.0, cy=200.0, width=640, height=480)
    view = FieldOfView(intrinsics, 10.0, axes="opencv")  # u = cx + fx X within [10, 630] px
    assert 300.0 + 500.0 * np.array(view.x_range) == pytest.approx([10.0, 630.0])
    assert 200.0 + 400.0 * np.array(view.y_range) == pytest.approx([10.0, 470.0])
    paper = FieldOfView(intrinsics, 10.0)  # u = cx - fx X
    assert 300.0 - 500.0 * np.array(paper.x_range) == pytest.approx([630.0, 10.0])


def test_the_bundled_pioneer_pan_scenario():
    """configs/pioneer_pan.yaml, from its own URDF: the camera on a point ahead of the axle and
    a pan joint, so its planar pose is fully actuated: the image error decays at the gain
    (0.4 / s) once clear of the obstacle, which the laser's damper keeps beyond d_s."""
    config = Path(__file__).resolve().parents[1] / "configs" / "pioneer_pan.yaml"
    built = load(config)
    assert built.robot.input_names == ["v", "omega", "qdot_pan_joint"]
    camera = built.robot.frame_placement(built.q0, "camera_optical_frame").translation
    np.testing.assert_allclose(camera, [0.103, 0.0, 0.335], atol=1e-12)  # 0.27 + 0.065 m up
    output = run_scenario(built)
    result, summary = output.result, output.summary
    m = summary["metrics"]
    assert m["status"] == "completed"
    assert m["min_distance"] >= 0.4 - 1e-6
    assert np.any(result.log["d"] < 0.7)  # the damper's rows were in play
    error = result.log["e_camera_points"]
    assert error[-1] < 1e-4 * error[0]
    rate = np.log(error[1200] / error[2700]) / 15.0
    assert rate == pytest.approx(0.4, rel=0.05)


def test_pan_centring_on_any_robot_is_the_paper_robot_s(unicycle):
    """Method 1's e1 = l^T (s - s*) from a camera task on the paper URDF read as any robot
    (camera_points at the paper's target and desired pose, L at s*): the paper's e1 and its
    row l^T L_red J_arm, to 1e-12."""
    from servoqp.config.loader import load_scenario
    from servoqp.sim.scenario import build_scenario
    from servoqp.tasks import CameraPointsTask, ControlContext, PanCentringTask

    scene = build_scenario(
        load_scenario(Path(__file__).parents[1] / "configs" / "paper_method1.yaml")
    )
    camera = CameraPointsTask(
        PAPER.frames.camera, scene.scene.target.points, scene.scene.desired_camera_pose(),
        interaction="desired",
    )  # fmt: skip
    ours, theirs = PanCentringTask(camera=camera), PanCentringTask(scene.interaction)
    for offset in states(10, seed=6):
        # near the start: the target in view
        state = PAPER.configuration(PAPER.state(scene.q0) + 0.05 * offset)
        sensed = scene.sensors.measure(state, 0.0, "M")
        expected = theirs.evaluate(ControlContext(scene.robot, sensed))
        assert abs(expected.e[0]) > 1e-3
        got = ours.evaluate(ControlContext.at(unicycle, state))
        np.testing.assert_allclose(got.e, expected.e, atol=1e-12)
        np.testing.assert_allclose(got.J, expected.J, atol=1e-12)


def test_pan_centring_in_yaml_on_any_robot():
    """``{type: pan_centring, of: {camera_points ...}}`` builds on any robot; without ``of`` it
    needs the paper robot's camera."""
    import yaml

    config = Path(__file__).resolve().parents[1] / "configs" / "pioneer_pan.yaml"
    data = yaml.safe_load(config.read_text())
    camera = data["controller"]["tasks"][0]
    data["controller"]["tasks"][1] = {"type": "pan_centring", "of": camera, "priority": 1}
    built = build_scenario(scenario_from_mapping(data, "pioneer.yaml"), config.parent)
    pan = built.controller.tasks[1]
    from servoqp.tasks import ControlContext

    context = ControlContext.at(built.robot, built.q0)
    e = pan.evaluate(context).e[0]
    assert e == pytest.approx(float(np.mean(built.controller.tasks[0].evaluate(context).e[0::2])))
    data["controller"]["tasks"][1] = {"type": "pan_centring", "priority": 1}
    with pytest.raises(ServoqpError, match=r"tasks\[1\] \(pan_centring\)"):
        build_scenario(scenario_from_mapping(data, "pioneer.yaml"), config.parent)


def _as_any_robot(paper: dict, camera: dict, frames: list) -> dict:
    """The paper's scene on the paper's own URDF read as any robot (unicycle base)."""
    return {
        "name": "any",
        "robot": {"type": "urdf", "urdf": str(URDF), "base": "unicycle", "locked_joints": LOCKED,
                  "frames": frames},
        "sensors": {"camera": camera,
                    "laser": {**paper["sensors"]["laser"], "frame": PAPER.frames.laser,
                              "reference_point": o0_in_laser()}},
        "scene": paper["scene"],
        "initial": {"x": paper["initial"]["x"], "y": paper["initial"]["y"],
                    "theta_deg": paper["initial"]["theta_deg"],
                    "joints_deg": {PAPER.frames.q1: 90.0, PAPER.frames.q5: 0.0}},
        "bounds": {},
        "simulation": paper["simulation"],
    }  # fmt: skip


def o0_in_laser() -> list[float]:
    """``O0`` in the laser's frame (the laser is level, on the base)."""
    lx, ly, lyaw = PAPER.parameters.laser_mount
    c, s = math.cos(lyaw), math.sin(lyaw)
    dx, dy = PAPER.parameters.Dx - lx, -ly
    return [c * dx + s * dy, -s * dx + c * dy]


@pytest.mark.parametrize(
    ("camera", "frames"),
    [
        ({"frame": PAPER.frames.camera, "axes": "paper"}, []),
        ({"frame": "opencv_camera", "axes": "opencv"},  # the same camera, x right and y down
         [{"name": "opencv_camera", "parent": PAPER.frames.camera,
           "rpy_deg": [0.0, 0.0, 180.0]}]),
    ],
    ids=["paper axes", "opencv axes"],
)  # fmt: skip
def test_the_paper_s_visual_task_on_any_robot_is_the_paper_robot_s(camera, frames):
    """visual_points and the blend of law (15) on the paper URDF read as any robot, its camera
    and its laser on frames, seeing the scene's target: in closed loop, the paper robot's image
    features and commands (5 s of law (15) as tasks, mu rising to 0.8, det(J_T) >= 0.2), with
    either axes."""
    import yaml

    paper = yaml.safe_load(
        (Path(__file__).parents[1] / "configs" / "paper_method2.yaml").read_text()
    )
    q5 = PAPER.frames.q5
    blend = lambda joint: {  # noqa: E731
        "type": "blend", "d_start": 0.7, "d_end": 0.6, "gain": 0.1,
        "a": {"type": "stack", "tasks": [{"type": "visual_points"},
                                          {"type": "joint", "joint": joint, "target_deg": 0.0}]},
        "b": {"type": "stack", "tasks": [{"type": "visual_points"},
                                          {"type": "distance", "d0": 0.6}]},
    }  # fmt: skip
    o0_x = paper["initial"]["x"] + PAPER.parameters.Dx
    paper["scene"]["obstacles"][0]["center"] = [o0_x + 1.0, 6.5]  # ahead on the right
    paper["simulation"]["duration"] = 5.0
    paper["bounds"] = {}
    paper["controller"] = {"law": "qp", "mode": "weighted", "tasks": [blend("q5")]}
    other = _as_any_robot(paper, camera, frames)
    other["controller"] = {"law": "qp", "mode": "weighted", "tasks": [blend(q5)]}
    configs = Path(__file__).parents[1] / "configs"
    theirs = run_scenario(build_scenario(scenario_from_mapping(paper), configs)).result.log
    ours = run_scenario(build_scenario(scenario_from_mapping(other), configs)).result.log
    assert np.nanmax(theirs["mu"]) > 0.5  # the blend is in play
    features = [f"s{i}" for i in range(8)]
    np.testing.assert_allclose(ours.block(features), theirs.block(features), rtol=0, atol=1e-11)
    commands = ["v_cmd", "omega_cmd", f"qdot_{PAPER.frames.q1}_cmd", f"qdot_{q5}_cmd"]
    np.testing.assert_allclose(
        ours.block(commands), theirs.block(["v_cmd", "omega_cmd", "q1dot_cmd", "q5dot_cmd"]),
        rtol=0, atol=1e-11,
    )  # fmt: skip


def test_the_paper_robot_is_a_preset_of_any_robot_s_model():
    """``load_robot()`` is RobotModel's reading of its URDF (base unicycle, the planar
    configuration's locked joints), named by its description: the same placements and camera
    Jacobian as the URDF read as any robot, bit for bit, at every state; the paper's shape
    reads J_arm off it."""
    paper = load_robot()
    generic = RobotModel.from_urdf(URDF, base="unicycle", locked_joints=LOCKED)
    assert isinstance(paper, RobotModel)
    assert paper.base == "unicycle"
    assert paper.configuration_names == ["x", "y", "cos_theta", "sin_theta", "q1", "q5"]
    assert paper.input_names == ["v", "omega", "q1dot", "q5dot"]
    assert paper.joint_names == generic.joint_names == ["arm_joint_1", "arm_joint_5"]
    for state in states(10, seed=8):
        q = PAPER.configuration(state)
        for frame in (PAPER.frames.camera, PAPER.frames.laser):
            assert np.array_equal(paper.frame_pose(q, frame), generic.frame_pose(q, frame))
        local = generic.frame_jacobian(q, PAPER.frames.camera, "local")
        assert np.array_equal(PAPER.camera_jacobian(q), local[[0, 2, 4]])


def test_the_first_order_integrator_holds_the_heading_over_a_step(unicycle):
    """``integrate_euler``: x += dt v cos(theta), y += dt v sin(theta), theta += dt omega, the
    joints as by the exact motion; the two agree to first order in dt."""
    u = np.array([0.4, 0.7, -0.3, 0.2])
    for state in states(10, seed=12):
        q = PAPER.configuration(state)
        x, y, theta, q1, q5 = state
        dt = 0.3
        moved = PAPER.state(unicycle.integrate_euler(q, u, dt))
        expected = [x + dt * 0.4 * math.cos(theta), y + dt * 0.4 * math.sin(theta),
                    math.remainder(theta + dt * 0.7, 2 * math.pi), q1 - dt * 0.3, q5 + dt * 0.2]  # fmt: skip
        np.testing.assert_allclose(moved, expected, atol=1e-12)
        exact = PAPER.state(unicycle.integrate(q, u, 1e-4))
        first = PAPER.state(unicycle.integrate_euler(q, u, 1e-4))
        np.testing.assert_allclose(first, exact, atol=1e-8)
    with pytest.raises(ServoqpError, match="planar or unicycle base"):
        RobotModel.from_urdf(URDF, locked_joints=LOCKED).integrate_euler(np.zeros(2), [0, 0], 0.1)
