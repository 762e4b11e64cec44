"""Every registered task: its Jacobian against finite differences of its error, through the sensors.

The error is measured by the simulated camera and laser at states moved along the unicycle input
map; the interaction matrix is CURRENT (true depths), so that J is the exact derivative.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from servoqp.config.schema import CameraConfig
from servoqp.exceptions import ConfigError
from servoqp.tasks import (
    TASKS,
    BlendedTask,
    CameraPointsTask,
    ControlContext,
    DampingTask,
    DetourTask,
    DistanceTask,
    FrameTask,
    GradientTask,
    JointTask,
    ObstacleDistanceTask,
    PanCentringTask,
    PostureTask,
    Registry,
    StackedTask,
    VisualPointsTask,
)

from conftest import PAPER, at, moved
from paper_runs import scenario


@pytest.fixture(scope="module")
def world():
    built = scenario("paper_method2", camera=CameraConfig(interaction="current"))
    return built


FACTORIES = {
    "visual_points": lambda w: VisualPointsTask(w.interaction),
    "joint": lambda w: JointTask("q5", 0.1),
    "distance": lambda w: DistanceTask(0.6),
    "stack": lambda w: StackedTask([VisualPointsTask(w.interaction), DistanceTask(0.6)]),
    "blend": lambda w: BlendedTask(
        StackedTask([VisualPointsTask(w.interaction), JointTask("q5", 0.0)]),
        StackedTask([VisualPointsTask(w.interaction), DistanceTask(0.6)]),
        0.7,
        0.6,
    ),
    "frame": lambda w: FrameTask(
        "camera_optical_frame",
        w.robot.frame_placement(moved(w.q0, [1.0, 0.5, 0.2, 0.1, 0.1]), "camera_optical_frame"),
    ),
    "posture": lambda w: PostureTask(moved(w.q0, [0.0, 0.0, 0.0, 0.3, -0.2])),
    "damping": lambda w: DampingTask(),
    "pan_centring": lambda w: PanCentringTask(w.interaction),
    "obstacle_distance": lambda w: ObstacleDistanceTask(
        w.scene.obstacles[0],
        0.6,
        "arm_link_1",  # the frame of O0 (the joint-1 axis' foot)
    ),
    "camera_points": lambda w: CameraPointsTask(
        "camera_optical_frame",
        w.scene.target.points,
        w.scene.desired_camera_pose(),
        interaction="current",
    ),
    "detour": lambda w: paper_detour(w),
    "gradient": lambda w: GradientTask(
        lambda c: np.array([0.0, 0.0, *(c.measurements.q[4:6] - 1.0)]), beta=0.7
    ),
}


def paper_detour(world, **arguments):
    """A detour task on the paper robot: its laser's obstacles are in F_M, its camera's frame."""
    return DetourTask(laser_frame=PAPER.frames.base, camera_frame=PAPER.frames.camera,
                      **arguments)  # fmt: skip


def test_every_registered_task_has_a_test():
    assert set(FACTORIES) == set(TASKS.names())


def error_at(world, task, q):
    context = ControlContext(world.robot, world.sensors.measure(q, 0.0, "O0"))
    return task.evaluate(context)


@pytest.mark.parametrize("name", sorted(FACTORIES))
def test_jacobian_against_finite_differences(world, name):
    task = FACTORIES[name](world)
    rng = np.random.default_rng(60)
    if name == "detour":
        check_detour_rows(world, rng)
        return
    if not task.is_task_function:
        # A velocity target: J selects the inputs; gradient asks qdot = -gain beta g, damping 0.
        q = moved(world.q0, [0.0, 0.0, 0.0, 0.2, -0.1])
        value = error_at(world, task, q)
        np.testing.assert_array_equal(value.J, np.eye(4))
        beta_g = 0.7 * np.array([0, 0, q[4] - 1, q[5] - 1]) if name == "gradient" else 0.0
        np.testing.assert_allclose(task.target_rate(value), -task.gain * beta_g)
        return
    checked = 0
    for _ in range(40):
        # Near the obstacle, in the blending zone of xi_+ .. xi_0 for most samples.
        q = at(3.0 + rng.uniform(-0.3, 0.3), 7.05 + rng.uniform(-0.05, 0.1),
               rng.uniform(-0.3, 0.3), math.pi / 2 + rng.uniform(-0.4, 0.4), rng.uniform(-0.3, 0.3))  # fmt: skip
        value = error_at(world, task, q)
        if not value.active:
            continue
        for u in np.eye(4):
            plus = error_at(world, task, world.robot.integrate(q, u, 1e-6)).e
            minus = error_at(world, task, world.robot.integrate(q, u, -1e-6)).e
            np.testing.assert_allclose(value.J @ u, (plus - minus) / 2e-6, atol=2e-6)
        checked += 1
    assert checked >= 20


def check_detour_rows(world, rng):
    """The detour's rows, its path alone: the velocity of ``P`` (``O0``) in the base frame (not
    the derivative of its error, a velocity target), asked ``speed u``, ``u`` a unit vector."""
    checked = 0
    for _ in range(40):
        # Just before the obstacle (3.5, 6.55), heading at it: in the way, within d_engage.
        q = at(2.75 + rng.uniform(-0.05, 0.05), 6.55 + rng.uniform(-0.1, 0.1),
               rng.uniform(-0.3, 0.3), math.pi / 2 + rng.uniform(-0.4, 0.4), 0.0)  # fmt: skip
        task = paper_detour(world)
        value = error_at_all(world, task, q)
        if not value.active:
            continue
        assert value.J.shape == (2, 4)
        for u in np.eye(4):
            shifted = [world.robot.integrate(q, u, h) for h in (1e-6, -1e-6)]
            c, s_ = q[2], q[3]  # cos theta, sin theta
            o0 = [PAPER.arm_base_position(m) for m in shifted]
            world_velocity = (o0[0] - o0[1]) / 2e-6
            in_base = np.array([c * world_velocity[0] + s_ * world_velocity[1],
                                -s_ * world_velocity[0] + c * world_velocity[1]])  # fmt: skip
            np.testing.assert_allclose(value.J @ u, in_base, atol=1e-6)
        asked = task.target_rate(value)  # J_P qdot = speed u
        assert np.linalg.norm(asked) == pytest.approx(task.speed, rel=1e-12)
        checked += 1
    assert checked >= 20


def error_at_all(world, task, q):
    context = ControlContext(world.robot, world.sensors.measure(q, 0.0, "O0", True))
    return task.evaluate(context)


def test_blend_covers_the_transition(world):
    task = FACTORIES["blend"](world)
    mus = []
    for y in np.linspace(7.2, 7.6, 41):
        context = ControlContext(
            world.robot,
            world.sensors.measure(at(3.3, y, 0.0, math.pi / 2, 0.0), 0.0, "O0"),
        )
        mus.append(task.mu(context))
    assert min(mus) == 0.0
    assert max(mus) == 1.0
    assert any(0.0 < m < 1.0 for m in mus)


def test_fulfilled_tasks_have_zero_error(world):
    q = world.q0.copy()
    goal = world.scene.desired_camera_pose()
    pose = PAPER.camera_pose(q)
    q[0] += goal[0, 3] - pose[0, 3]
    q[1] += goal[1, 3] - pose[1, 3]
    context = ControlContext(world.robot, world.sensors.measure(q, 0.0, "O0"))
    np.testing.assert_allclose(
        VisualPointsTask(world.interaction).evaluate(context).e, 0.0, atol=1e-12
    )
    assert JointTask("q1", q[4]).evaluate(context).e[0] == 0.0


def test_distance_task_is_inactive_without_obstacle(world):
    far = at(30.0, 30.0, 0.0, math.pi / 2, 0.0)
    value = error_at(world, DistanceTask(0.6), far)
    assert not value.active
    context = ControlContext(world.robot, world.sensors.measure(far, 0.0, "O0"))
    assert np.all(DistanceTask(0.6).objective(context).H == 0.0)


def test_registry_errors():
    with pytest.raises(
        ConfigError, match=r"unknown task type 'visual_point'\. Did you mean 'visual_points'\?"
    ):
        TASKS.get("visual_point")
    registry = Registry("task")

    class First:
        pass

    class Second:
        pass

    registry.register("x")(First)
    assert registry.get("x") is First
    with pytest.raises(ConfigError, match="registered twice"):
        registry.register("x")(Second)


@pytest.mark.parametrize(
    ("factory", "message"),
    [
        (lambda: JointTask("", 0.0), "joint must be a joint's name"),
        (lambda: DistanceTask(0.0), "d0 must be > 0"),
        (lambda: JointTask("q5", 0.0, gain=0.0), "gain must be > 0"),
        (lambda: JointTask("q5", 0.0, weight=-1.0), "weight must be > 0"),
        (lambda: JointTask("q5", 0.0, priority=-1), "priority must be an integer >= 0"),
        (lambda: StackedTask([]), "needs at least one task"),
    ],
)
def test_bad_task_parameters(factory, message):
    with pytest.raises(ConfigError, match=message):
        factory()


def test_the_context_cache_is_not_fooled_by_recycled_objects(world):
    """Values are cached per task object: a new task never gets another's cached value."""
    context = ControlContext(world.robot, world.sensors.measure(world.q0, 0.0, "O0"))
    for target in np.linspace(-1.0, 1.0, 50):
        task = JointTask("q5", float(target))  # the previous task is freed each time
        assert context.value_of(task).e[0] == pytest.approx(PAPER.q5(world.q0) - target)


def test_pan_centring_is_method_1s_e1_and_K2(world):
    """``e1`` and the first three columns of its Jacobian are (3) and ``K2`` of method 1."""
    from servoqp.sensors.visual import pan_selector

    rng = np.random.default_rng(61)
    task = PanCentringTask(world.interaction)
    l_vec = pan_selector(4)
    for _ in range(20):
        q = moved(
            world.q0,
            [rng.uniform(0, 2), rng.uniform(-0.3, 0.3), rng.uniform(-0.2, 0.2),
             rng.uniform(-0.3, 0.3), 0.0],
        )  # fmt: skip
        m = world.sensors.measure(q, 0.0, "O0")
        value = task.evaluate(ControlContext(world.robot, m))
        assert value.e[0] == pytest.approx(l_vec @ (m.s - world.interaction.s_star), abs=1e-15)
        K2 = l_vec @ world.interaction.L_red(m.s, m.depths) @ PAPER.pan_jacobian(q)
        np.testing.assert_allclose(value.J[0, :3], K2, atol=1e-14)


def test_obstacle_distance_from_geometry_is_the_lasers_d_from_O0(world):
    """On the paper robot, the geometric distance from ``O0`` and the laser's agree (the laser's
    bound: a fraction of a millimetre here), and so do their Jacobians over ``v, omega``."""
    obstacle = world.scene.obstacles[0]
    task = ObstacleDistanceTask(obstacle, 0.6, "arm_link_1")
    rng = np.random.default_rng(62)
    compared = 0
    for _ in range(20):
        q = at(3.0 + rng.uniform(-0.4, 0.2), 7.05 + rng.uniform(-0.1, 0.1),
               rng.uniform(-0.3, 0.3), math.pi / 2, 0.0)  # fmt: skip
        m = world.sensors.measure(q, 0.0, "O0")
        if not m.obstacle.detected:
            continue
        value = task.evaluate(ControlContext(world.robot, m))
        assert value.e[0] + 0.6 == pytest.approx(m.obstacle.d, abs=2e-3)
        np.testing.assert_allclose(value.J[0], m.obstacle.distance_jacobian(), atol=5e-3)
        compared += 1
    assert compared >= 15


def test_camera_task_sees_what_the_simulated_camera_sees(world):
    """The generic camera task on the paper robot: the features of the simulated camera."""
    task = FACTORIES["camera_points"](world)
    for q in (world.q0, moved(world.q0, [1.0, -0.1, 0.1, 0.2, -0.3])):
        measurements = world.sensors.measure(q, 0.0, "O0")
        value = task.evaluate(ControlContext(world.robot, measurements))
        np.testing.assert_allclose(value.e + task.s_star, measurements.s, atol=1e-12)
        np.testing.assert_allclose(task.s_star, world.interaction.s_star, atol=1e-12)
