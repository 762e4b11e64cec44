"""The robot's Jacobians: Pinocchio against eq. (1), and against finite differences.

Finite differences perturb the state through the unicycle input map (exact arc integration),
never by adding a small vector to q.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from servoqp.exceptions import PlanarConfigError
from servoqp.robot import UNICYCLE_INPUT_MAP, integrate_unicycle

from conftest import at, random_coordinates, random_inputs, random_states

H = 1e-5


def body_twist_fd(robot, q, u, frame_pose):
    """Central difference of the body twist of a pose along the input u (6,)."""
    T0 = pin.SE3(frame_pose(q))
    T_plus = pin.SE3(frame_pose(robot.integrate(q, u, H)))
    T_minus = pin.SE3(frame_pose(robot.integrate(q, u, -H)))
    return (pin.log6(T0.actInv(T_plus)).vector - pin.log6(T0.actInv(T_minus)).vector) / (2 * H)


def test_camera_jacobian_equals_eq1_on_1000_states(robot, shape):
    rng = np.random.default_rng(2)
    worst = 0.0
    for q in random_states(rng, 1000):
        worst = max(
            worst, float(np.max(np.abs(shape.camera_jacobian(q) - shape.paper_jacobian(q))))
        )
    assert worst < 1e-10


def test_camera_jacobian_against_finite_differences_through_input_map(robot, shape):
    rng = np.random.default_rng(3)
    for q in random_states(rng, 60):
        J = shape.camera_jacobian(q)
        for u in np.vstack((np.eye(4), random_inputs(rng, 2))):
            twist = body_twist_fd(robot, q, u, shape.camera_pose)
            # Linear first, angular second; the reduced rows are V_xc, V_zc, Omega_yc.
            np.testing.assert_allclose(J @ u, twist[[0, 2, 4]], atol=1e-6)
            # Planar motion: the other three components of the camera twist vanish.
            np.testing.assert_allclose(twist[[1, 3, 5]], 0.0, atol=1e-6)


def test_full_camera_twist_jacobian_against_finite_differences(robot, shape):
    rng = np.random.default_rng(4)
    for q in random_states(rng, 20):
        u = random_inputs(rng, 1)[0]
        twist = body_twist_fd(robot, q, u, shape.camera_pose)
        np.testing.assert_allclose(
            robot.frame_jacobian(q, "camera_optical_frame") @ u, twist, atol=1e-6
        )


def test_det_of_base_and_q1_columns_is_minus_dx(robot, shape):
    """Footnote 3: det(J_VS) = -Dx, which is det(J_arm[:, :3])."""
    Dx = shape.paper_parameters()["Dx"]
    rng = np.random.default_rng(5)
    for q in random_states(rng, 1000):
        assert np.linalg.det(shape.camera_jacobian(q)[:, :3]) == pytest.approx(-Dx, abs=1e-10)


def test_pan_jacobian_equals_reduced_eq1_and_finite_differences(robot, shape):
    rng = np.random.default_rng(6)
    for c in random_coordinates(rng, 300):
        c[4] = 0.0
        q = at(*c)
        J_p1 = shape.pan_jacobian(q)
        assert J_p1.shape == (3, 3)
        np.testing.assert_allclose(J_p1, shape.paper_pan_jacobian(q), atol=1e-10)
        np.testing.assert_allclose(J_p1, shape.paper_jacobian(q)[:, :3], atol=1e-10)
    for c in random_coordinates(rng, 20):
        c[4] = 0.0
        q = at(*c)
        u = np.append(random_inputs(rng, 1)[0][:3], 0.0)
        twist = body_twist_fd(robot, q, u, shape.camera_pose)
        np.testing.assert_allclose(shape.pan_jacobian(q) @ u[:3], twist[[0, 2, 4]], atol=1e-6)


def test_pan_jacobian_refuses_a_state_with_q5(robot, shape):
    with pytest.raises(PlanarConfigError, match="locks q5 at 0"):
        shape.pan_jacobian(at(0.0, 0.0, 0.0, 1.0, 0.2))


def test_paper_parameters_match_the_robot_description_readme(robot, shape):
    params = shape.paper_parameters()
    # Values stated in robot_description/README.md.
    assert params["Dx"] == pytest.approx(0.30, abs=1e-12)
    assert params["d1"] == pytest.approx(0.45, abs=1e-12)
    assert params["d2"] == pytest.approx(0.40, abs=1e-12)
    assert params["camera_offset"] == pytest.approx((0.12, 0.04), abs=1e-12)
    assert params["camera_height"] == pytest.approx(0.50, abs=1e-12)
    assert params["laser_position"] == pytest.approx((0.42, 0.0), abs=1e-12)
    assert params["laser_height"] == pytest.approx(0.25, abs=1e-12)


@pytest.mark.parametrize(
    ("frame", "point"),
    [
        ("camera_optical_frame", (0.0, 0.0, 0.0)),
        ("camera_optical_frame", (0.1, -0.2, 1.5)),
        ("arm_link_2", (0.2, 0.05, -0.03)),
        ("base_link", (0.4, 0.2, 0.1)),
        ("laser_frame", (0.0, 0.0, 0.0)),
    ],
)
def test_point_jacobian_against_finite_differences(robot, frame, point):
    rng = np.random.default_rng(7)
    for q in random_states(rng, 30):
        J = robot.point_jacobian(q, frame, point)
        for u in np.eye(4):
            plus = robot.point_position(robot.integrate(q, u, H), frame, point)
            minus = robot.point_position(robot.integrate(q, u, -H), frame, point)
            np.testing.assert_allclose(J @ u, (plus - minus) / (2 * H), atol=1e-7)


def test_arm_base_position_and_its_jacobian(robot, shape):
    """O0 = M + Dx x_M; its velocity is v x_M + omega Dx y_M (a holonomic point)."""
    Dx = shape.paper_parameters()["Dx"]
    rng = np.random.default_rng(8)
    for c in random_coordinates(rng, 50):
        q = at(*c)
        x, y, theta = c[:3]
        np.testing.assert_allclose(
            shape.arm_base_position(q),
            [x + Dx * math.cos(theta), y + Dx * math.sin(theta)],
            atol=1e-12,
        )
        J = robot.point_jacobian(q, "arm_link_1")[:2]
        c, s = math.cos(theta), math.sin(theta)
        np.testing.assert_allclose(J, [[c, -Dx * s, 0, 0], [s, Dx * c, 0, 0]], atol=1e-12)


def test_unicycle_cannot_slide_sideways(robot):
    """The input map enforces vy = 0: M moves along x_M only."""
    rng = np.random.default_rng(9)
    for q in random_states(rng, 50):
        J_M = robot.point_jacobian(q, "base_link")
        lateral = np.array([-q[3], q[2], 0.0])  # -sin theta, cos theta
        np.testing.assert_allclose(lateral @ J_M, 0.0, atol=1e-12)
    np.testing.assert_array_equal(UNICYCLE_INPUT_MAP, [[1, 0], [0, 0], [0, 1]])


def test_exact_integration_matches_pinocchio_planar_exponential(robot):
    rng = np.random.default_rng(10)
    for q in random_states(rng, 50):
        u = random_inputs(rng, 1)[0]
        dt = rng.uniform(0.01, 2.0)
        q_next = robot.integrate(q, u, dt)
        q_pin = pin.integrate(robot.model, q, robot.input_map @ u * dt)
        np.testing.assert_allclose(q_next, q_pin, atol=1e-12)


def test_integration_follows_the_unicycle_equations():
    """(xdot, ydot, thetadot) = (v cos theta, v sin theta, omega), straight line included."""
    x, y, theta = integrate_unicycle(1.0, 2.0, 0.3, 0.5, 0.0, 2.0)
    assert (x, y, theta) == pytest.approx((1.0 + math.cos(0.3), 2.0 + math.sin(0.3), 0.3))
    # A full turn returns to the start.
    assert integrate_unicycle(0.0, 0.0, 0.0, 1.0, 1.0, 2 * math.pi) == pytest.approx(
        (0.0, 0.0, 2 * math.pi), abs=1e-12
    )
    # Derivative at t = 0 by central differences.
    p = np.array(integrate_unicycle(0.0, 0.0, 0.7, 0.8, -0.6, H))
    m = np.array(integrate_unicycle(0.0, 0.0, 0.7, 0.8, -0.6, -H))
    np.testing.assert_allclose(
        (p - m) / (2 * H), [0.8 * math.cos(0.7), 0.8 * math.sin(0.7), -0.6], atol=1e-9
    )


class TestConventions:
    """The frame conventions of docs/conventions.md, one assertion per sign convention."""

    def test_home_camera_looks_forward_upright(self, robot, shape):
        T = shape.camera_pose(shape.home())
        np.testing.assert_allclose(T[:3, 2], [1, 0, 0], atol=1e-12)  # z_c forward
        np.testing.assert_allclose(T[:3, 1], [0, 0, 1], atol=1e-12)  # y_c up
        np.testing.assert_allclose(T[:3, 0], [0, 1, 0], atol=1e-12)  # x_c left

    def test_camera_heading_is_theta_plus_q1_minus_q5_minus_half_pi(self, robot, shape):
        rng = np.random.default_rng(11)
        for c in random_coordinates(rng, 100):
            z_c = shape.camera_pose(at(*c))[:3, 2]
            expected = c[2] + c[3] - c[4] - math.pi / 2
            assert math.remainder(
                math.atan2(z_c[1], z_c[0]) - expected, 2 * math.pi
            ) == pytest.approx(0.0, abs=1e-12)

    def test_q1_turns_the_arm_left_and_q5_turns_the_camera_right(self, robot, shape):
        q = shape.home()
        o0 = shape.arm_base_position(q)
        arm = robot.point_position(at(0, 0, 0, math.pi / 2 + 0.1, 0), "arm_link_5")[:2] - o0
        assert arm[1] > 0  # q1 > pi/2 turns the arm to the left (counter-clockwise)
        z_c = shape.camera_pose(at(0, 0, 0, math.pi / 2, 0.1))[:3, 2]
        assert z_c[1] < 0  # q5 > 0 turns the camera clockwise (joint 5 about -z)

    def test_arm_points_along_x1_at_angle_q1_minus_half_pi(self, robot, shape):
        Dx, d1, d2 = (shape.paper_parameters()[k] for k in ("Dx", "d1", "d2"))
        rng = np.random.default_rng(12)
        for c in random_coordinates(rng, 50):
            q = at(*c)
            phi = c[2] + c[3] - math.pi / 2
            o5 = robot.point_position(q, "arm_link_5")[:2]
            expected = shape.arm_base_position(q) + (d1 + d2) * np.array(
                [math.cos(phi), math.sin(phi)]
            )
            np.testing.assert_allclose(o5, expected, atol=1e-12)
        assert Dx > 0

    def test_camera_offset_in_f0_depends_on_q1_minus_q5(self, robot, shape):
        c = np.array(shape.paper_parameters()["camera_offset"])
        q = at(0.0, 0.0, 0.0, 0.7, 0.2)
        angle = 0.5
        expected = [[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]] @ c
        np.testing.assert_allclose(shape.camera_offset_in_f0(q), expected, atol=1e-15)

    def test_camera_height_is_constant(self, robot, shape):
        rng = np.random.default_rng(13)
        heights = [shape.camera_pose(q)[2, 3] for q in random_states(rng, 50)]
        np.testing.assert_allclose(heights, shape.paper_parameters()["camera_height"], atol=1e-12)


def test_joint_limits_come_from_the_urdf(robot, shape):
    limits = shape.joint_limits()
    np.testing.assert_allclose(limits.lower, [-1.3962634015954636, -2.0])
    np.testing.assert_allclose(limits.upper, [4.537856055185257, 2.0])
    np.testing.assert_allclose(limits.velocity, [2.0, 2.0])


def test_cached_kinematics_follow_the_state(robot, shape):
    """Poses and Jacobians asked in any order at alternating states are those of each state."""
    rng = np.random.default_rng(14)
    states = random_states(rng, 2)
    expected = [(shape.paper_jacobian(q), shape.camera_pose(q)) for q in states]
    for _ in range(3):
        for q, (J, T) in zip(states, expected, strict=True):
            np.testing.assert_allclose(shape.camera_jacobian(q), J, atol=1e-12)
            np.testing.assert_allclose(shape.camera_pose(q), T, atol=1e-12)
            np.testing.assert_allclose(shape.camera_jacobian(q.copy()), J, atol=1e-12)


def test_laser_pose_is_the_laser_frames_at_every_state(robot, shape):
    rng = np.random.default_rng(15)
    laser = robot.model.getFrameId("laser_frame")
    data = robot.model.createData()  # not robot.data, whose kinematics the robot caches
    for q in random_states(rng, 50):
        pin.framesForwardKinematics(robot.model, data, q)
        placement = data.oMf[laser]
        yaw = math.atan2(placement.rotation[1, 0], placement.rotation[0, 0])
        x, y, laser_yaw = shape.laser_pose(q)
        np.testing.assert_allclose([x, y], placement.translation[:2], atol=1e-12)
        assert math.remainder(laser_yaw - yaw, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
