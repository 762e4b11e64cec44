"""The paper's laws against independent implementations of their equations.

Every check rebuilds the law's terms here from the printed equations (eq. (1) for J_arm, the
interaction matrix of the points, the cubic mu), not from the controller's own helpers.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError

from servoqp.blending import Smoothstep
from servoqp.config.schema import Law15Config, Law16Config, Method1Config
from servoqp.controllers.law15 import MixedTaskController
from servoqp.controllers.law16 import RedundancyController
from servoqp.controllers.method1 import PanPlatformController
from servoqp.exceptions import ControlError
from servoqp.sensors import (
    Camera,
    Circle,
    LaserScanner,
    NoObstacle,
    ObstacleExtractor,
    PointTarget,
    desired_camera_pose,
)
from servoqp.sensors.measurements import Measurements
from servoqp.sensors.visual import InteractionModel, pan_selector

from conftest import PAPER, at
from equations import smoothstep


@pytest.fixture(scope="module")
def world(shape):
    height = shape.parameters.camera_height
    target = PointTarget.square([6.0, 0.1, height], math.pi, 0.5)
    star = Camera().project(desired_camera_pose(target, math.pi, 1.0), target.points)
    return target, InteractionModel(star.s, star.depths)


def measure(target, coordinates, obstacles, reference):
    """The measurements at the paper's coordinates ``[x, y, theta, q1, q5]``."""
    q = at(*coordinates)
    shape = PAPER
    projection = Camera().project(shape.camera_pose(q), target.points)
    extractor = ObstacleExtractor(laser_mount=shape.parameters.laser_mount)
    point = (0.0, 0.0) if reference == "M" else (shape.parameters.Dx, 0.0)
    obstacle = extractor.measure(LaserScanner().scan(shape.laser_pose(q), obstacles), point)
    return Measurements(0.0, q, projection.s, projection.depths, projection.visible, obstacle)


def random_state(rng):
    return np.array([rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.3, 0.3),
                     math.pi / 2 + rng.uniform(-0.6, 0.6), rng.uniform(-0.5, 0.5)])  # fmt: skip


class TestLaw15:
    params = Law15Config(lam=0.1, q5_star_deg=math.degrees(0.05), d0=0.6, d_plus=0.7)

    def test_against_the_printed_equations(self, world, shape):
        target, interaction = world
        controller = MixedTaskController(shape, interaction, self.params)
        rng = np.random.default_rng(50)
        checked_blend = 0
        for _ in range(300):
            q = random_state(rng)
            o0 = shape.arm_base_position(at(*q))
            angle = rng.uniform(-math.pi, math.pi)
            centre = o0 + (0.2 + rng.uniform(0.55, 0.85)) * np.array(
                [math.cos(angle), math.sin(angle)]
            )
            m = measure(target, q, [Circle(centre, 0.2)], "O0")
            command = controller.step(m)
            # (10)-(15), written out.
            e = interaction.C @ (m.s - interaction.s_star)
            CLJ = interaction.C @ interaction.L_star @ shape.paper_jacobian(at(*q))
            J_d = m.obstacle.side * np.array(
                [
                    math.sin(m.obstacle.alpha),
                    -shape.parameters.Dx * math.cos(m.obstacle.alpha),
                    0,
                    0,
                ]
            )
            e_VS = np.append(e, q[4] - math.radians(self.params.q5_star_deg))
            e_AV = np.append(e, m.obstacle.d - self.params.d0)
            J_VS = np.vstack((CLJ, [0, 0, 0, 1]))
            J_AV = np.vstack((CLJ, J_d))
            mu, dmu = smoothstep(m.obstacle.d, self.params.d_plus, self.params.d0)
            J_T = (1 - mu) * J_VS + mu * J_AV + np.outer(e_AV - e_VS, dmu * J_d)
            e_prime = (1 - mu) * e_VS + mu * e_AV
            np.testing.assert_allclose(J_T @ command.qdot, -self.params.lam * e_prime, atol=1e-12)
            assert command.diagnostics["mu"] == pytest.approx(mu, abs=1e-12)
            assert command.diagnostics["det_JT"] == pytest.approx(np.linalg.det(J_T), rel=1e-9)
            checked_blend += 0.0 < mu < 1.0
        assert checked_blend > 30  # the J_mu term was exercised

    def test_without_obstacle_it_is_the_visual_law(self, world, shape):
        target, interaction = world
        controller = MixedTaskController(shape, interaction, self.params)
        q = random_state(np.random.default_rng(51))
        m = measure(target, q, [], "O0")
        assert isinstance(m.obstacle, NoObstacle)
        command = controller.step(m)
        J_VS = np.vstack(
            (interaction.C @ interaction.L_star @ shape.paper_jacobian(at(*q)), [0, 0, 0, 1])
        )
        e_VS = np.append(
            interaction.C @ (m.s - interaction.s_star),
            q[4] - math.radians(self.params.q5_star_deg),
        )
        np.testing.assert_allclose(
            command.qdot, -self.params.lam * np.linalg.solve(J_VS, e_VS), atol=1e-12
        )
        assert command.diagnostics["mu"] == 0.0

    def test_fulfilled_task_gives_zero_velocity(self, world, shape):
        """At s = s* and q5 = q5*, far from obstacles: qdot = 0."""
        target, interaction = world
        controller = MixedTaskController(shape, interaction, Law15Config(q5_star_deg=0.0))
        q = np.array([0.0, 0.0, 0.0, math.pi / 2, 0.0])
        goal = desired_camera_pose(target, math.pi, 1.0)
        q[0] += goal[0, 3] - shape.camera_pose(at(*q))[0, 3]
        q[1] += goal[1, 3] - shape.camera_pose(at(*q))[1, 3]
        m = measure(target, q, [], "O0")
        np.testing.assert_allclose(m.s, interaction.s_star, atol=1e-12)
        np.testing.assert_allclose(controller.step(m).qdot, 0.0, atol=1e-12)

    def test_the_law_reads_only_the_sensors_and_the_arm_joints(self, world, shape):
        """Same features, laser reading, q1 and q5: same command, wherever the base is."""
        target, interaction = world
        controller = MixedTaskController(shape, interaction, self.params)
        coordinates = random_state(np.random.default_rng(52))
        m = measure(target, coordinates, [Circle([1.2, 0.5], 0.2)], "O0")
        moved = Measurements(
            m.t, at(*(coordinates + [5.0, -3.0, 1.0, 0.0, 0.0])), m.s, m.depths, m.visible,
            m.obstacle,
        )  # fmt: skip
        np.testing.assert_allclose(
            controller.step(moved).qdot, controller.step(m).qdot, atol=1e-12
        )

    def test_a_singular_J_T_is_a_control_error(self, world, shape):
        target, interaction = world
        m = measure(target, random_state(np.random.default_rng(53)), [], "O0")

        class Frozen:
            """A robot whose camera does not move: J_arm = 0, so J_T is singular."""

            def camera_jacobian(self, q):
                return np.zeros((3, 4))

            def q5(self, q):
                return PAPER.q5(q)

            def require_q5(self, law):
                return PAPER.require_q5(law)

        with pytest.raises(ControlError, match="J_T is singular"):
            MixedTaskController(Frozen(), interaction, self.params).step(m)  # type: ignore[arg-type]
        assert np.all(
            np.isfinite(MixedTaskController(shape, interaction, self.params).step(m).qdot)
        )

    def test_bad_parameters(self):
        with pytest.raises(ValidationError, match="the envelopes need d0 < d_plus"):
            Law15Config(d0=0.7, d_plus=0.6)
        with pytest.raises(ValidationError, match="greater than 0"):
            Law15Config(lam=0.0)


class TestLaw16:
    params = Law16Config(
        lambda_vs=0.2, lambda_av=1.5, beta_vs=0.7, beta_av=1.3,
        q1_star_deg=math.degrees(1.5), q5_star_deg=math.degrees(0.1),
    )  # fmt: skip

    def test_against_the_printed_equations(self, world, shape):
        target, interaction = world
        controller = RedundancyController(shape, interaction, self.params)
        rng = np.random.default_rng(54)
        for _ in range(200):
            q = random_state(rng)
            o0 = shape.arm_base_position(at(*q))
            angle = rng.uniform(-math.pi, math.pi)
            centre = o0 + (0.2 + rng.uniform(0.45, 0.65)) * np.array(
                [math.cos(angle), math.sin(angle)]
            )
            m = measure(target, q, [Circle(centre, 0.2)], "O0")
            qdot = controller.step(m).qdot
            J = shape.paper_jacobian(at(*q))
            L = interaction.L_star
            W_VS = interaction.C @ L @ J
            e = interaction.C @ (m.s - interaction.s_star)
            g_VS = np.array([0, 0, q[3] - 1.5, q[4] - 0.1])
            P = np.eye(4) - np.linalg.pinv(W_VS) @ W_VS
            e_VS = np.linalg.pinv(W_VS) @ e + 0.7 * P @ g_VS
            J_d = m.obstacle.distance_jacobian()
            W_AV = J_d.reshape(1, 4)
            g_AV = J.T @ L.T @ (m.s - interaction.s_star)
            e_AV = (np.linalg.pinv(W_AV) * (m.obstacle.d - 0.6)).ravel() + 1.3 * (
                np.eye(4) - np.linalg.pinv(W_AV) @ W_AV
            ) @ g_AV
            mu, _ = smoothstep(m.obstacle.d, 0.6, 0.5)
            np.testing.assert_allclose(qdot, (1 - mu) * -0.2 * e_VS + mu * -1.5 * e_AV, atol=1e-12)

    def test_primary_tasks_are_realised(self, world, shape):
        """W_VS qdot_VS = -lambda_VS e and J_d qdot_AV = -lambda_AV (d - d0): the projectors work."""
        target, interaction = world
        controller = RedundancyController(shape, interaction, self.params)
        q = random_state(np.random.default_rng(55))
        m = measure(target, q, [Circle(shape.arm_base_position(at(*q)) + [0.0, 0.75], 0.2)], "O0")
        terms = controller.terms(m)
        W_VS = interaction.C @ interaction.L_star @ shape.paper_jacobian(at(*q))
        np.testing.assert_allclose(
            W_VS @ terms.qdot_VS, -0.2 * interaction.C @ (m.s - interaction.s_star), atol=1e-12
        )
        assert m.obstacle.distance_jacobian() @ terms.qdot_AV == pytest.approx(
            -1.5 * (m.obstacle.d - 0.6), abs=1e-12
        )


class TestMethod1:
    params = Method1Config(lambda2=1.3)

    def test_e1_averages_the_horizontal_coordinates(self):
        l_vec = pan_selector(4)
        s = np.array([1.0, 10.0, 2.0, 20.0, 3.0, 30.0, 4.0, 40.0])
        assert l_vec @ s == pytest.approx(2.5)

    def test_laws_7_and_8_against_the_printed_equations(self, world, shape):
        target, interaction = world
        controller = PanPlatformController(shape, interaction, self.params)
        Dx = shape.parameters.Dx
        rng = np.random.default_rng(56)
        for t in (0.0, 0.4, 3.0, 20.0):
            q = random_state(rng)
            q[4] = 0.0
            m = measure(target, q, [], "M")
            m = Measurements(t, m.q, m.s, m.depths, m.visible, m.obstacle)
            controller.reset()
            command = controller.step(m)
            v, omega, q1dot, q5dot = command.qdot
            J_p1 = shape.paper_jacobian(at(*q))[:, :3]
            K2 = pan_selector(4) @ interaction.L_star @ J_p1
            e1 = pan_selector(4) @ (m.s - interaction.s_star)
            phi = q[3] - math.pi / 2
            # (5)-(7): the first row is e1dot = -lambda2 e1, the second omega = v / Dx tan(phi_bar).
            assert K2 @ [v, omega, q1dot] == pytest.approx(-1.3 * e1, abs=1e-12)
            assert omega == pytest.approx(
                v / Dx * math.tan((1 - math.exp(-t) / 2) * phi), abs=1e-12
            )
            assert v == pytest.approx(0.9 * (1 - math.exp(-t / 1.0)), abs=1e-12)
            assert q5dot == 0.0

    def test_external_velocity_profile(self, world, shape):
        controller = PanPlatformController(shape, world[1], self.params)
        assert controller.linear_velocity(100.0, math.inf) == pytest.approx(0.9)
        assert controller.linear_velocity(100.0, 5.0) == pytest.approx(0.9)
        assert controller.linear_velocity(100.0, 2.0) == pytest.approx(0.5)
        assert controller.linear_velocity(100.0, 1.0) == pytest.approx(0.5)
        assert 0.5 < controller.linear_velocity(100.0, 3.5) < 0.9
        assert controller.linear_velocity(0.5, math.inf) == pytest.approx(
            0.9 * (1 - math.exp(-0.5))
        )

    def test_printed_reading_of_phi_bar(self, world, shape):
        target, interaction = world
        controller = PanPlatformController(shape, interaction, Method1Config(phi_bar="printed"))
        q = np.array([0.0, 0.0, 0.0, 1.2, 0.0])
        m = measure(target, q, [], "M")
        m = Measurements(0.5, at(*q), m.s, m.depths, m.visible, m.obstacle)
        v, omega, _, _ = controller.step(m).qdot
        assert omega == pytest.approx(
            v / shape.parameters.Dx * math.tan((1 - math.exp(-0.5)) * (1.2 - math.pi / 2))
        )

    def test_q5_must_stay_locked(self, world, shape):
        target, interaction = world
        m = measure(target, np.array([0.0, 0.0, 0.0, 1.5, 0.1]), [], "M")
        with pytest.raises(ControlError, match="locks q5 at 0"):
            PanPlatformController(shape, interaction, self.params).step(m)

    def test_bad_parameters(self):
        with pytest.raises(ValidationError, match="d_minus < d0 < d_plus"):
            Method1Config(d_minus=3.0, d0=2.0)
        with pytest.raises(ValidationError, match="must not exceed v_max"):
            Method1Config(v_sec=1.0, v_max=0.9)
        with pytest.raises(ValidationError, match="'bisector' or 'printed'"):
            Method1Config(phi_bar="halfway")  # type: ignore[arg-type]


def test_smoothstep_helper_matches_the_library():
    mu = Smoothstep(0.7, 0.6)
    for d in np.linspace(0.55, 0.75, 41):
        assert smoothstep(d, 0.7, 0.6) == pytest.approx((mu(d), mu.derivative(d)))
