"""The same tasks and solvers on robots of example-robot-data: panda, ur5, talos.

The models are read from the installed package (no network, no meshes). Jacobians against finite
differences through ``pin.integrate``; panda reaches frame targets within every URDF limit on
every required backend; on talos, a lower level of a strict hierarchy cannot degrade an upper
one, in single steps and in closed loop.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from servoqp.constraints import JointPositionLimits, VelocityBounds
from servoqp.exceptions import ConfigError, RobotDescriptionError, StateError
from servoqp.qp import HierarchicalQP, Level, WeightedQP
from servoqp.robot import RobotModel
from servoqp.sensors import Circle, ConvexPolygon
from servoqp.tasks import (
    CameraPointsTask,
    ControlContext,
    DampingTask,
    FrameTask,
    ObstacleDistanceTask,
    PostureTask,
)
from test_dependencies import REQUIRED_SOLVERS

FINGERS = {"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0}


@pytest.fixture(scope="module")
def panda():
    return RobotModel.from_example_robot_data("panda", locked_joints=FINGERS)


@pytest.fixture(scope="module")
def talos():
    return RobotModel.from_example_robot_data("talos")


@pytest.fixture(scope="module")
def ur5():
    return RobotModel.from_example_robot_data("ur5")


def test_models_come_from_the_installed_package(panda, talos, ur5):
    assert (panda.nq, panda.nu) == (7, 7)  # the fingers locked
    assert panda.reference_configurations["default"].shape == (7,)
    assert (ur5.nq, ur5.nu) == (6, 6)
    assert talos.floating_base
    assert (talos.nq, talos.nu) == (39, 38)
    assert "half_sitting" in talos.reference_configurations
    assert np.all(np.isinf(talos.velocity_limits()[:6]))  # the free flyer has no limit
    assert np.all(np.isfinite(talos.velocity_limits()[6:]))


def finite_difference(robot, task, q, u, h=1e-6):
    plus = task.evaluate(ControlContext.at(robot, robot.integrate(q, u, h))).e
    minus = task.evaluate(ControlContext.at(robot, robot.integrate(q, u, -h))).e
    return (plus - minus) / (2 * h)


@pytest.mark.parametrize(
    ("name", "frame"),
    [("panda", "panda_hand_tcp"), ("ur5", "tool0"), ("talos", "gripper_left_base_link")],
)
@pytest.mark.parametrize("axes", ["all", ["x", "y", "z"], ["rz"], ["y", "rx"]])
def test_frame_task_jacobian_against_finite_differences(request, name, frame, axes):
    robot = request.getfixturevalue(name)
    rng = np.random.default_rng(90)
    task = FrameTask(
        frame, robot.frame_placement(robot.random_configuration(rng, 0.1), frame), axes=axes
    )
    for _ in range(5):
        q = robot.random_configuration(rng, 0.1)
        value = task.evaluate(ControlContext.at(robot, q))
        assert value.J.shape == (len(value.e), robot.nu)
        for u in np.eye(robot.nu):
            np.testing.assert_allclose(
                value.J @ u, finite_difference(robot, task, q, u), atol=1e-6
            )


@pytest.mark.parametrize("name", ["panda", "ur5", "talos"])
def test_posture_task_jacobian_against_finite_differences(request, name):
    robot = request.getfixturevalue(name)
    rng = np.random.default_rng(91)
    task = PostureTask(robot.random_configuration(rng))
    for _ in range(5):
        q = robot.random_configuration(rng, 0.1)
        value = task.evaluate(ControlContext.at(robot, q))
        assert len(value.e) == len(robot.joint_names)  # the free flyer is not a posture
        for u in np.eye(robot.nu):
            np.testing.assert_allclose(
                value.J @ u, finite_difference(robot, task, q, u), atol=1e-6
            )


@pytest.mark.parametrize("reference", ["local", "world", "local_world_aligned"])
def test_frame_jacobians_in_each_reference(talos, reference):
    """``local_world_aligned``: the origin's velocity in world axes; ``world``: the spatial twist;
    ``local``: the body twist. Checked against finite differences of the placement."""
    rng = np.random.default_rng(92)
    q = talos.random_configuration(rng, 0.1)
    frame = "right_sole_link"
    J = talos.frame_jacobian(q, frame, reference)
    T = talos.frame_placement(q, frame)
    for u in np.eye(talos.nu)[::5]:
        h = 1e-6
        plus = talos.frame_placement(talos.integrate(q, u, h), frame)
        minus = talos.frame_placement(talos.integrate(q, u, -h), frame)
        body = pin.log6(minus.actInv(plus)).vector / (2 * h)  # twist in the frame
        expected = {
            "local": body,
            "world": T.toActionMatrix() @ body,
            "local_world_aligned": np.concatenate((T.rotation @ body[:3], T.rotation @ body[3:])),
        }[reference]
        np.testing.assert_allclose(J @ u, expected, atol=1e-6)


def integrate(robot, qp, q, steps, dt=0.01, check=None):
    for _ in range(steps):
        result = qp.solve(ControlContext.at(robot, q))
        assert result.ok, result.status
        if check is not None:
            check(q, result.qdot)
        q = robot.integrate(q, result.qdot, dt)
    return q


@pytest.mark.parametrize("solver", sorted(REQUIRED_SOLVERS))
def test_panda_reaches_frame_targets_within_every_limit(panda, solver):
    rng = np.random.default_rng(93)
    limits = panda.position_limits()
    velocity = panda.velocity_limits()
    frame = "panda_hand_tcp"

    def within_limits(q, qdot):
        assert np.all(q[limits.configuration_indices] >= limits.lower - 1e-9)
        assert np.all(q[limits.configuration_indices] <= limits.upper + 1e-9)
        assert np.all(np.abs(qdot) <= velocity + 1e-7)

    for _ in range(3):
        goal = panda.random_configuration(rng, 0.15)
        target = panda.frame_placement(goal, frame)
        task = FrameTask(frame, target, gain=2.0)
        posture = PostureTask(panda.reference_configuration("default"), weight=1e-5)
        qp = WeightedQP(
            [task, posture, DampingTask(weight=1e-6)],
            bounds=[
                VelocityBounds.from_robot(panda).bounds,
                JointPositionLimits.from_robot(panda, 10.0).bounds,
            ],
            solver=solver,
        )
        q = integrate(
            panda, qp, panda.reference_configuration("default"), 600, check=within_limits
        )
        error = task.evaluate(ControlContext.at(panda, q)).e
        assert np.linalg.norm(error[:3]) < 2e-3  # m
        assert np.linalg.norm(error[3:]) < 1e-2  # rad


def test_panda_stops_at_a_joint_limit_rather_than_cross_it(panda):
    """A posture beyond the elbow's (joint 4) upper limit of -0.07 rad, and a frame target
    that needs it: the elbow goes to its limit, never past it."""
    q0 = panda.reference_configuration("default")
    limits = panda.position_limits()
    beyond = q0.copy()
    beyond[3] = 0.5
    frame = "panda_hand_tcp"
    reach = FrameTask(frame, panda.frame_placement(beyond, frame), axes=["x", "y", "z"], gain=2.0)
    qp = WeightedQP(
        [PostureTask(beyond, gain=2.0), reach, DampingTask(weight=1e-6)],
        bounds=[
            VelocityBounds.from_robot(panda).bounds,
            JointPositionLimits.from_robot(panda, 10.0).bounds,
        ],
    )
    elbow = []
    integrate(panda, qp, q0, 400, check=lambda q, _: elbow.append(q[3]))
    assert limits.upper[3] == pytest.approx(-0.0698)
    assert max(elbow) <= limits.upper[3] + 1e-9
    assert elbow[-1] > limits.upper[3] - 1e-4  # it did press on the limit


def talos_levels(talos, q, rng):
    feet = [
        FrameTask(f, talos.frame_placement(q, f), gain=5.0)
        for f in ("left_sole_link", "right_sole_link")
    ]
    hands = [
        FrameTask(
            f,
            pin.SE3(
                np.eye(3), talos.frame_placement(q, f).translation + rng.uniform(-0.6, 0.6, 3)
            ),
            axes=["x", "y", "z"],
            gain=5.0,
        )
        for f in ("gripper_left_base_link", "gripper_right_base_link")
    ]
    posture = PostureTask(talos.reference_configuration("half_sitting"), gain=1.0)
    return feet, hands, posture


def test_a_lower_level_cannot_degrade_the_upper_one_on_talos(talos):
    """Feet and joint limits first, hands second, posture third. Adding the posture level leaves
    the hands' (bounded, conflicting) optimum unchanged; merging it into the hands' level in a
    weighted sum does degrade them."""
    rng = np.random.default_rng(94)
    bounds = [
        VelocityBounds.from_robot(talos, 0.5).bounds,
        JointPositionLimits.from_robot(talos, 5.0).bounds,
    ]
    degraded = 0
    for _ in range(10):
        q = talos.reference_configuration("half_sitting")
        q[7:] += rng.uniform(-0.1, 0.1, talos.nq - 7)
        feet, hands, posture = talos_levels(talos, q, rng)
        two = HierarchicalQP([Level(feet), Level(hands)], bounds=bounds)
        three = HierarchicalQP([Level(feet), Level(hands), Level([posture])], bounds=bounds)
        merged = HierarchicalQP([Level(feet), Level([*hands, posture])], bounds=bounds)
        context = ControlContext.at(talos, q)
        r2, r3, rm = two.solve(context), three.solve(context), merged.solve(context)
        assert r2.ok
        assert r3.ok
        assert rm.ok
        assert r3.levels[0].task_residual < 1e-9  # the feet stay
        assert r3.levels[1].task_residual == pytest.approx(r2.levels[1].task_residual, abs=1e-7)
        hands_in_merged = np.sqrt(
            sum(
                np.sum((t.evaluate(context).J @ rm.qdot + t.gain * t.evaluate(context).e) ** 2)
                for t in hands
            )
        )
        degraded += hands_in_merged > r2.levels[1].task_residual + 1e-6
        # The posture level did use the freedom left: it is no worse than under two levels.
        value = posture.evaluate(context)
        with_posture = np.linalg.norm(value.J @ r3.qdot + posture.gain * value.e)
        without = np.linalg.norm(value.J @ r2.qdot + posture.gain * value.e)
        assert with_posture <= without + 1e-9
    assert degraded >= 8


def test_talos_reaches_with_its_hands_and_keeps_its_feet(talos):
    rng = np.random.default_rng(95)
    q = talos.reference_configuration("half_sitting")
    feet, hands, posture = talos_levels(talos, q, rng)
    for hand in hands:  # reachable targets, 0.15 m away
        hand.set_target(
            pin.SE3(
                np.eye(3), talos.frame_placement(q, hand.frame).translation + [0.15, 0.0, 0.05]
            )
        )
    limits = talos.position_limits()
    qp = HierarchicalQP(
        [Level(feet), Level(hands), Level([posture, DampingTask(weight=1e-4)])],
        bounds=[
            VelocityBounds.from_robot(talos).bounds,
            JointPositionLimits.from_robot(talos, 5.0).bounds,
        ],
    )

    def check(q, qdot):
        assert np.all(q[limits.configuration_indices] >= limits.lower - 1e-9)
        assert np.all(q[limits.configuration_indices] <= limits.upper + 1e-9)

    q = integrate(talos, qp, q, 200, check=check)
    context = ControlContext.at(talos, q)
    for foot in feet:
        assert np.linalg.norm(foot.evaluate(context).e) < 1e-4
    for hand in hands:
        assert np.linalg.norm(hand.evaluate(context).e) < 5e-3


def test_bad_input_on_generic_robots(panda, tmp_path):
    with pytest.raises(RobotDescriptionError, match=r"no frame 'panda_hand_tpc'.*panda_hand_tcp"):
        FrameTask("panda_hand_tpc", pin.SE3.Identity()).evaluate(
            ControlContext.at(panda, panda.neutral())
        )
    with pytest.raises(ConfigError, match="unknown axis 'yaw'"):
        FrameTask("panda_hand_tcp", axes=["x", "yaw"])
    with pytest.raises(ConfigError, match="no target"):
        FrameTask("panda_hand_tcp").evaluate(ControlContext.at(panda, panda.neutral()))
    with pytest.raises(ConfigError, match="not a rotation matrix"):
        FrameTask("panda_hand_tcp", 2.0 * np.eye(4))
    with pytest.raises(StateError, match="nq = 7"):
        ControlContext.at(panda, np.zeros(9))
    with pytest.raises(RobotDescriptionError, match=r"no robot 'pandas'.*Did you mean 'panda'"):
        RobotModel.from_example_robot_data("pandas")
    with pytest.raises(RobotDescriptionError, match="no joint 'panda_finger_joint3' to lock"):
        RobotModel.from_example_robot_data("panda", locked_joints={"panda_finger_joint3": 0.0})
    with pytest.raises(RobotDescriptionError, match="URDF file not found"):
        RobotModel.from_urdf(tmp_path / "missing.urdf")
    with pytest.raises(StateError, match=r"no posture 'home'\. Known: neutral, default\."):
        panda.reference_configuration("home")
    # One set of names everywhere (initial.posture, a posture task, the Python API): neutral
    # and the SRDF's ('neutral' gave "Known: none" here, "known: initial" in a posture task).
    np.testing.assert_array_equal(panda.reference_configuration("neutral"), panda.neutral())
    assert panda.posture_names() == ["neutral", "default"]
    with pytest.raises(ConfigError, match=r"4 limits for a robot with 7 inputs"):
        VelocityBounds([1.0, 1.0, 1.0, 1.0]).bounds(ControlContext.at(panda, panda.neutral()))


@pytest.mark.parametrize(
    "obstacle",
    [Circle([0.5, 0.3], 0.1), ConvexPolygon([[0.4, -0.5], [0.8, -0.5], [0.8, -0.2], [0.4, -0.2]])],
    ids=["circle", "polygon"],
)
def test_obstacle_distance_task_on_panda_against_finite_differences(panda, obstacle):
    rng = np.random.default_rng(96)
    task = ObstacleDistanceTask(obstacle, 0.1, "panda_hand_tcp", point=[0.0, 0.0, 0.05])
    for _ in range(8):
        q = panda.random_configuration(rng, 0.1)
        value = task.evaluate(ControlContext.at(panda, q))
        p = panda.point_position(q, "panda_hand_tcp", [0.0, 0.0, 0.05])
        assert value.e[0] == pytest.approx(obstacle.distance(p[:2]) - 0.1)
        for u in np.eye(panda.nu):
            np.testing.assert_allclose(
                value.J @ u, finite_difference(panda, task, q, u), atol=1e-6
            )


def test_point_jacobian_against_finite_differences(talos):
    rng = np.random.default_rng(97)
    q = talos.random_configuration(rng, 0.1)
    offset = [0.05, -0.02, 0.1]
    J = talos.point_jacobian(q, "gripper_left_base_link", offset)
    for u in np.eye(talos.nu)[::3]:
        plus = talos.point_position(talos.integrate(q, u, 1e-6), "gripper_left_base_link", offset)
        minus = talos.point_position(
            talos.integrate(q, u, -1e-6), "gripper_left_base_link", offset
        )
        np.testing.assert_allclose(J @ u, (plus - minus) / 2e-6, atol=1e-6)


def test_acceleration_bounds_limit_each_change_of_command(panda):
    """Panda reaching with |du| <= a dt at every step; without them the first step jumps."""
    from servoqp.constraints import AccelerationBounds

    q0 = panda.reference_configuration("default")
    goal = panda.frame_placement(q0, "panda_hand_tcp")
    goal.translation += np.array([0.15, -0.1, -0.1])
    dt, accel = 0.01, np.full(7, 5.0)  # rad/s^2

    def run(with_accel):
        task = FrameTask("panda_hand_tcp", goal, gain=5.0)
        limit = AccelerationBounds(accel, dt)
        bounds = [
            VelocityBounds.from_robot(panda).bounds,
            JointPositionLimits.from_robot(panda, 10.0).bounds,
        ]
        qp = WeightedQP(
            [task, DampingTask(weight=1e-6)],
            bounds=[*bounds, limit.bounds] if with_accel else bounds,
        )
        q, commands = q0.copy(), [np.zeros(7)]
        limit.record(commands[0])
        for _ in range(150):
            result = qp.solve(ControlContext.at(panda, q))
            assert result.ok
            limit.record(result.qdot)
            commands.append(result.qdot)
            q = panda.integrate(q, result.qdot, dt)
        return np.abs(np.diff(np.array(commands), axis=0)).max(axis=1), task.evaluate(
            ControlContext.at(panda, q)
        ).e

    bounded, error = run(True)
    assert np.all(bounded <= accel[0] * dt + 1e-9)
    assert np.linalg.norm(error[:3]) < 0.02  # still reaching
    free, _ = run(False)
    assert free[0] > 5 * accel[0] * dt


def _square_seen_from(T_world_camera, distance=0.5, side=0.1):
    """Four world points, a square facing the camera ``distance`` ahead of it."""
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=float) * side / 2
    in_camera = np.column_stack([corners, np.full(4, distance)])
    return in_camera @ T_world_camera.rotation.T + T_world_camera.translation


@pytest.mark.parametrize("interaction", ["desired", "current", "mean"])
def test_camera_task_jacobian_against_finite_differences(panda, interaction):
    rng = np.random.default_rng(92)
    desired = panda.frame_placement(panda.reference_configurations["default"], "panda_hand")
    task = CameraPointsTask(
        "panda_hand", _square_seen_from(desired), desired, interaction=interaction
    )
    for _ in range(5):
        q = panda.integrate(panda.reference_configurations["default"], rng.normal(0, 0.05, 7), 1)
        value = task.evaluate(ControlContext.at(panda, q))
        assert value.active
        assert value.J.shape == (8, 7)
        if interaction != "current":
            continue  # only L(s, Z) is the derivative of s; the others are approximations
        for u in np.eye(panda.nu):
            np.testing.assert_allclose(
                value.J @ u, finite_difference(panda, task, q, u), atol=1e-6
            )


def test_camera_task_is_zero_at_the_desired_pose_and_converges(panda):
    """Image-based servoing of the hand camera from a perturbed posture, within the limits."""
    home = panda.reference_configurations["default"]
    desired = panda.frame_placement(home, "panda_hand")
    task = CameraPointsTask("panda_hand", _square_seen_from(desired), desired, gain=2.0)
    assert np.max(np.abs(task.evaluate(ControlContext.at(panda, home)).e)) < 1e-12
    qp = WeightedQP(
        [task, PostureTask(home, weight=1e-4)],
        bounds=[
            JointPositionLimits.from_robot(panda).bounds,
            VelocityBounds.from_robot(panda).bounds,
        ],
        damping=1e-6,
    )
    q = panda.integrate(home, np.array([0.2, -0.15, 0.1, 0.1, -0.1, 0.15, 0.2]), 1.0)
    first = np.linalg.norm(task.evaluate(ControlContext.at(panda, q)).e)
    for _ in range(500):  # 5 s at gain 2: exp(-10) if the decay is exponential
        result = qp.solve(ControlContext.at(panda, q))
        assert result.ok
        q = panda.integrate(q, result.qdot, 0.01)
    last = np.linalg.norm(task.evaluate(ControlContext.at(panda, q)).e)
    assert first > 0.05
    assert last < 1e-3 * first
    placement = panda.frame_placement(q, "panda_hand")
    assert np.linalg.norm(placement.translation - desired.translation) < 1e-3
