"""The whole body's distances: to obstacles and to itself, their derivatives, and the damper on them.

The distances are coal's between the robot's collision geometry (meshes as their convex hulls)
and the scene's solids; ``d_dot = n^T (J_1(p1) - J_2(p2)) qdot`` is checked against finite
differences through ``pin.integrate`` on every bundled robot that has collision geometry,
against Pink's ``SelfCollisionBarrier`` on the same pairs (distances and rows), and the damper
in closed loop, where it keeps every pair from coming nearer than ``d_s``.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pinocchio as pin
import pytest

from servoqp.constraints import CollisionDamper, JointPositionLimits, VelocityBounds
from servoqp.exceptions import ConfigError, RobotDescriptionError
from servoqp.qp import HierarchicalQP, Level
from servoqp.robot import RobotModel, load_robot
from servoqp.robot.collision import (
    GJK_TOLERANCE,
    CollisionGeometry,
    Solid,
    describe,
    shape_of,
    solid_obstacles,
)
from servoqp.robot.description import DESCRIPTION_DIR
from servoqp.sensors import Circle, ConvexPolygon
from servoqp.tasks import ControlContext, FrameTask, PostureTask

try:
    import coal
except ImportError:  # pragma: no cover
    import hppfcl as coal

FINGERS = {"panda_finger_joint1": 0.02, "panda_finger_joint2": 0.02}


@pytest.fixture(scope="module")
def robots():
    return {
        "panda": RobotModel.from_example_robot_data("panda", locked_joints=FINGERS),
        "tiago": RobotModel.from_example_robot_data("tiago"),
        "talos": RobotModel.from_example_robot_data("talos"),
        "pioneer_pan": RobotModel.from_urdf(DESCRIPTION_DIR / "pioneer_pan.urdf", base="unicycle"),
    }


def random_configuration(robot, rng):
    model = robot.model
    low = np.maximum(model.lowerPositionLimit, -3.0)
    high = np.minimum(model.upperPositionLimit, 3.0)
    return robot.check_configuration(pin.randomConfiguration(model, low, high))


def bare(tmp_path):
    """The bundled Pioneer's URDF without its collision elements."""
    text = (DESCRIPTION_DIR / "pioneer_pan.urdf").read_text()
    path = tmp_path / "bare.urdf"
    path.write_text(re.sub(r"<collision>.*?</collision>", "", text, flags=re.S))
    return path


def test_every_bundled_robot_says_what_collision_geometry_it_has(robots, tmp_path):
    paper = describe(load_robot())
    assert paper.startswith("servoqp_mobile_manipulator: 12 collision objects"), paper
    robot = RobotModel.from_urdf(bare(tmp_path), base="unicycle")
    line = describe(robot)
    assert "no collision geometry" in line
    assert "no <collision> element" in line
    assert "runs without link constraints" in line
    with pytest.raises(RobotDescriptionError, match="no <collision> element"):
        CollisionGeometry.from_robot(robot)
    for _name, robot in robots.items():
        line = describe(robot)
        assert line.startswith(f"{robot.name}: "), line
        assert "collision objects" in line, line
        assert "\n" not in line
    panda = CollisionGeometry.from_robot(robots["panda"])
    assert panda.robot_objects == 17
    assert len(panda.self_pairs) == 44  # the SRDF's pairs kept (as example-robot-data's own)


def test_meshes_become_their_convex_hulls(robots):
    """A mesh taken as convex when it is not gives a wrong distance (its support function
    climbs to a local maximum: 4.6 cm too far on TIAGo's base against its arm); its hull,
    which contains it, is what the distances are measured to."""
    for name in ("panda", "tiago", "talos"):
        geometry = CollisionGeometry.from_robot(robots[name])
        for item in geometry.model.geometryObjects:
            assert not isinstance(item.geometry, coal.BVHModelBase), (name, item.name)


def own(found):
    """Each pair's own distance, by pair (every pair within an infinite reach)."""
    return found.distances[found.witness]


def box(name, centre, size, yaw=0.0):
    turn = pin.utils.rpyToMatrix(0.0, 0.0, yaw)
    return Solid(name, coal.Box(*size), pin.SE3(turn, np.array(centre, dtype=float)))


@pytest.mark.parametrize("name", ["panda", "tiago", "talos", "pioneer_pan"])
def test_the_distance_derivative_against_finite_differences(robots, name):
    """Random configurations and input velocities: ``n^T (J_1 - J_2) u`` is the central
    difference of every pair's distance (self-collision and link-obstacle pairs, 5 mm apart
    or more), to 1e-3 relative (the step 1e-5; coal's GJK to 1e-10 m)."""
    robot = robots[name]
    rng = np.random.default_rng(7)
    solids = [box("table", (0.6, 0.0, 0.4), (0.4, 1.0, 0.05)),
              Solid("pillar", coal.Cylinder(0.1, 1.5), pin.SE3(np.eye(3), np.array([0.0, 0.7, 0.75])))]  # fmt: skip
    geometry = CollisionGeometry.from_robot(robot).with_obstacles(solids)
    checked = worst = 0
    h = 1e-5
    for _ in range(6 if len(geometry.pairs) > 20 else 30):  # (the Pioneer: 3 objects)
        q = random_configuration(robot, rng)
        found = geometry.proximities(q, 0.5)
        u = rng.normal(size=robot.nu)
        ahead = own(geometry.proximities(robot.integrate(q, u, h), math.inf))
        behind = own(geometry.proximities(robot.integrate(q, -u, h), math.inf))
        for row, pair in enumerate(found.pairs.tolist()):
            if not found.witness[row] or found.distances[row] < 5e-3:
                continue
            fd = (ahead[pair] - behind[pair]) / (2 * h)
            analytic = float(found.jacobians[row] @ u)
            worst = max(worst, abs(fd - analytic) / (1.0 + abs(analytic)))
            checked += 1
    assert checked > 10
    assert worst < 1e-3


def test_the_broad_phase_keeps_every_pair_within_reach(robots):
    """A pair left out by the bounding boxes is farther than the reach."""
    robot = robots["tiago"]
    geometry = CollisionGeometry.from_robot(robot)
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = random_configuration(robot, rng)
        everything = own(geometry.proximities(q, math.inf))
        near = geometry.proximities(q, 0.1)
        assert len(everything) == len(geometry.pairs)
        left_out = np.setdiff1d(np.arange(len(geometry.pairs)), near.pairs)
        assert np.all(everything[left_out] >= 0.1)
        assert len(set(near.pairs.tolist())) < len(geometry.pairs)


@pytest.mark.parametrize("name", ["panda", "tiago"])
def test_self_collision_is_pinks_on_the_same_pairs(robots, name):
    """Pink's ``SelfCollisionBarrier`` on the same geometry and pairs: the same distances to
    1e-9 m, and its rows (the barrier's Jacobian, a distance's gradient) ours to 1e-8 where both
    found the same closest points (to 1e-9 m; Pink's normal is divided by their gap, ours by
    the distance)."""
    pink = pytest.importorskip("pink")
    from pink.barriers import SelfCollisionBarrier

    robot = robots[name]
    geometry = CollisionGeometry.from_robot(robot)
    pairs = len(geometry.pairs)
    barrier = SelfCollisionBarrier(n_collision_pairs=pairs, d_min=0.0)
    rng = np.random.default_rng(11)
    for _ in range(4):
        q = random_configuration(robot, rng)
        found = geometry.proximities(q, math.inf)
        ours = found._replace(**{field: getattr(found, field)[found.witness]
                                 for field in ("pairs", "witness", "distances", "jacobians",
                                               "normals", "points")})  # fmt: skip
        data = pin.GeometryData(geometry.model)
        for request in data.distanceRequests:  # GJK to the same tolerance as ours
            request.gjk_tolerance = GJK_TOLERANCE
        configuration = pink.Configuration(
            robot.model, robot.model.createData(), q, collision_model=geometry.model,
            collision_data=data,
        )  # fmt: skip
        theirs = np.array([data.distanceResults[k].min_distance for k in range(pairs)])
        apart = ours.distances > 1e-3  # (overlapping pairs: coal's penetration depth there)
        np.testing.assert_allclose(ours.distances[apart], theirs[apart], atol=1e-9, rtol=0)
        rows = barrier.compute_jacobian(configuration)
        order = np.argpartition(-(theirs - barrier.d_min), -pairs)[-pairs:]
        # Where two faces or an edge and a face are closest, any of their points is a witness
        # (each run of GJK may return another, and so another row of the same d_dot's
        # subgradient): the rows are compared where both runs found the same points.
        points = np.array([[data.distanceResults[k].getNearestPoint1(),
                            data.distanceResults[k].getNearestPoint2()] for k in order.tolist()])  # fmt: skip
        same = apart[order] & np.all(np.abs(points - ours.points[order]) < 1e-9, axis=(1, 2))
        assert same.sum() >= 0.75 * apart.sum()  # (TIAGo's boxes: 81 % of its pairs)
        np.testing.assert_allclose(rows[same], ours.jacobians[order][same], atol=1e-8, rtol=0)
        kept = apart[order]  # elsewhere two rows of one subgradient, close
        np.testing.assert_allclose(rows[kept], ours.jacobians[order][kept], atol=1e-4, rtol=0)


def test_the_scenes_obstacles_are_solids_of_their_heights():
    circle, polygon = (
        Circle(np.array([2.0, 1.0]), 0.3),
        ConvexPolygon(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 2.0], [0.0, 2.0]])),
    )
    cylinder, prism = solid_obstacles([circle, polygon], [1.2, 0.5])
    assert cylinder.shape.radius == 0.3
    assert cylinder.shape.halfLength == 0.6
    np.testing.assert_allclose(cylinder.placement.translation, [2.0, 1.0, 0.6])
    point = coal.Sphere(1e-6)
    above = pin.SE3(np.eye(3), np.array([0.5, 1.0, 0.9]))  # 0.4 m above the prism's top
    request, result = coal.DistanceRequest(), coal.DistanceResult()
    distance = coal.distance(prism.shape, coal.Transform3s(), point,
                             coal.Transform3s(above.rotation, above.translation), request, result)  # fmt: skip
    assert distance == pytest.approx(0.4, abs=1e-5)


def test_the_damper_refuses_what_it_cannot_do(robots):
    geometry = CollisionGeometry.from_robot(robots["panda"])
    with pytest.raises(ConfigError, match="d_security < d_influence"):
        CollisionDamper(geometry, 0.05, 0.1, 0.1)
    with pytest.raises(ConfigError, match="xi must be > 0"):
        CollisionDamper(geometry, 0.1, 0.02, 0.0)


@pytest.mark.parametrize("scene", ["obstacle", "self"])
def test_the_damper_keeps_every_pair_from_d_s_in_closed_loop(robots, scene):
    """Panda drawn into a box on its way (``obstacle``) or folded by its posture task into its
    own body (``self``): with the damper as hard rows of the hierarchy, no pair comes nearer
    than ``d_s - 1e-6`` over the run, while without it a pair does."""
    robot = robots["panda"]
    home = robot.reference_configuration("default")
    d_s = 0.03
    if scene == "obstacle":
        start = robot.frame_placement(home, "panda_hand_tcp")
        target = pin.SE3(start.rotation, start.translation + np.array([0.0, 0.0, -0.45]))
        solids = [box("block", start.translation + np.array([0.0, 0.0, -0.25]), (0.3, 0.3, 0.04))]
        geometry = CollisionGeometry.from_robot(robot).with_obstacles(solids)
        tasks = [FrameTask("panda_hand_tcp", target, axes=["x", "y", "z"], gain=1.0)]
    else:
        geometry = CollisionGeometry.from_robot(robot)
        folded = home.copy()
        folded[1], folded[3], folded[5] = 1.2, -2.9, 3.6  # the hand into the base
        tasks = [PostureTask(folded, gain=1.0)]
    assert closest_over_run(robot, geometry, tasks, home, False) < d_s - 1e-3  # (a pair does)
    assert closest_over_run(robot, geometry, tasks, home, True) >= d_s - 1e-6


def closest_over_run(robot, geometry, tasks, q0, with_damper, steps=300, d_i=0.10, d_s=0.03):
    """The nearest pair's distance over a closed-loop run of ``tasks`` from ``q0`` (0.01 s
    steps), with or without the damper (``xi`` 0.2) as hard rows of the hierarchy."""
    damper = CollisionDamper(geometry, d_i, d_s, 0.2)
    qp = HierarchicalQP(
        [Level(tasks)],
        bounds=[VelocityBounds.from_robot(robot).bounds,
                JointPositionLimits.from_robot(robot, 10.0).bounds],
        inequalities=[damper.inequality] if with_damper else [],
    )  # fmt: skip
    q, least = q0.copy(), math.inf
    for _ in range(steps):
        result = qp.solve(ControlContext.at(robot, q))
        assert result.ok, result.status
        q = robot.integrate(q, result.qdot, 0.01)
        # every pair within d_i (those beyond are farther: the broad phase's bound)
        least = min(least, geometry.proximities(q, d_i).closest()[1])
    return least


def test_the_damper_keeps_every_pair_from_d_s_on_random_scenes(robots):
    """Random scenes on panda: the hand sent through a block drawn on its way (its place, sides
    and turn drawn; the hand's orientation held), and postures drawn about one that folds the
    forearm into the base. With the damper no pair comes nearer than ``d_s - 1e-6`` in any of
    them; without it, a pair does in most (the scenes test something)."""
    robot, rng, d_i, d_s = robots["panda"], np.random.default_rng(29), 0.10, 0.03
    home = robot.reference_configuration("default")
    start = robot.frame_placement(home, "panda_hand_tcp")
    low, high = robot.model.lowerPositionLimit, robot.model.upperPositionLimit
    base = CollisionGeometry.from_robot(robot)
    through = 0
    for k in range(10):
        if k % 2 == 0:  # the hand through a block, drawn clear of the start by d_i
            while True:
                goal = start.translation + rng.uniform([-0.15, -0.15, -0.5], [0.15, 0.15, -0.3])
                middle = start.translation + rng.uniform(0.4, 0.7) * (goal - start.translation)
                sides = rng.uniform([0.2, 0.2, 0.03], [0.4, 0.4, 0.08])
                block = box("block", middle, tuple(sides), yaw=rng.uniform(-math.pi, math.pi))
                geometry = base.with_obstacles([block], self_collision=False)
                if geometry.proximities(home, d_i).closest()[1] > d_i:
                    break
            tasks = [FrameTask("panda_hand_tcp", pin.SE3(start.rotation, goal), gain=1.0)]
        else:  # a posture folding the forearm into the base
            folded = home.copy()
            folded[1], folded[3], folded[5] = 1.2, -2.9, 3.6
            folded = np.clip(folded + rng.uniform(-0.3, 0.3, len(folded)), low, high)
            geometry, tasks = base, [PostureTask(folded, gain=1.0)]
        free = closest_over_run(robot, geometry, tasks, home, False, steps=200)
        kept = closest_over_run(robot, geometry, tasks, home, True, steps=200)
        assert kept >= d_s - 1e-6, f"scene {k}: a pair at {kept:.6f} m"
        through += free < d_s - 1e-3
    assert through >= 6, f"only {through} of 10 scenes bring a pair together without the damper"


def test_the_damper_in_yaml_and_a_robot_without_geometry(tmp_path):
    """``type: collision_damper`` in a stack builds the damper on the robot's geometry and the
    scene's obstacles; on a robot without collision geometry (the Pioneer's URDF stripped of
    its ``<collision>`` elements) it is refused, saying why and where."""
    import yaml

    from servoqp.config.loader import scenario_from_mapping
    from servoqp.sim.scenario import build_scenario
    from test_config_stack import CONFIGS

    damper = {"type": "collision_damper", "d_influence": 0.1, "d_security": 0.02}
    data = yaml.safe_load((CONFIGS / "tiago_obstacles.yaml").read_text())
    data["controller"]["constraints"].append(dict(damper, self_collision=False))
    data["simulation"]["duration"] = 0.5
    built = build_scenario(scenario_from_mapping(data, "test.yaml"), base_dir=CONFIGS)
    sources = [getattr(source, "__self__", None) for source in built.controller.qp.hard_sources]
    found = [s for s in sources if isinstance(s, CollisionDamper)]
    assert len(found) == 1
    geometry = found[0].geometry
    assert not geometry.self_pairs
    assert len(geometry.pairs) == geometry.robot_objects * len(data["scene"]["obstacles"])
    result = built.simulator().run(built.q0)
    assert result.status == "completed", result.message
    pioneer = yaml.safe_load((CONFIGS / "pioneer_pan.yaml").read_text())
    pioneer["robot"]["urdf"] = str(bare(tmp_path))
    pioneer["controller"]["constraints"].append(damper)
    with pytest.raises(ConfigError) as info:
        build_scenario(scenario_from_mapping(pioneer, "pioneer.yaml"), base_dir=CONFIGS)
    message = "\n".join(info.value.errors) or str(info.value)
    assert "no <collision> element" in message
    assert "collision damper needs the robot's collision geometry" in message


def test_the_bundled_self_collision_scene():
    """configs/panda_self_collision.yaml: the posture would fold the forearm into the base; the
    damper holds every pair at d_s (the logged ``d_links``, and the true geometry along the
    run), while the same scene without it goes through."""
    import yaml

    from servoqp.config.loader import scenario_from_mapping
    from servoqp.sim.scenario import build_scenario
    from test_config_stack import CONFIGS

    data = yaml.safe_load((CONFIGS / "panda_self_collision.yaml").read_text())
    built = build_scenario(scenario_from_mapping(data, "panda_self_collision.yaml"), CONFIGS)
    result = built.simulator().run(built.q0)
    assert result.status == "completed", result.message
    logged = result.log["d_links"]
    assert np.isfinite(logged).sum() > 100  # the pair came within d_i and stayed
    assert np.nanmin(logged) >= 0.03 - 1e-6
    assert np.nanmin(logged) < 0.031  # held at d_s, not kept far from it
    from servoqp.sim.summary import summarise

    assert summarise(built, result)["metrics"]["min_link_distance"] == np.nanmin(logged)
    geometry = CollisionGeometry.from_robot(built.robot)
    states = result.states[::20]
    assert min(geometry.proximities(q, 0.1).closest()[1] for q in states) >= 0.03 - 1e-6
    data["controller"]["constraints"].pop()  # the damper
    free = build_scenario(scenario_from_mapping(data, "free.yaml"), CONFIGS)
    through = free.simulator().run(free.q0)
    least = min(geometry.proximities(q, 0.1).closest()[1] for q in through.states[::20])
    assert least < 0.03 - 1e-3


def table(x, y, top=0.75, size=(0.8, 0.6), leg=0.05):
    """A table as solids: its top and four legs at its corners (m)."""
    legs = [
        {"type": "box", "center": [x + sx * (size[0] / 2 - leg), y + sy * (size[1] / 2 - leg),
                                   top / 2], "size": [leg, leg, top]}
        for sx in (-1, 1) for sy in (-1, 1)
    ]  # fmt: skip
    board = {"type": "box", "center": [x, y, top + 0.02], "size": [size[0], size[1], 0.04]}
    return [board, *legs]


def test_solids_in_yaml_the_laser_sees_their_slice():
    """A table (a top above the laser's plane, four legs through it), a ball and a lamp: the
    laser meets the legs' rectangles and the ball's circle at its height, not the top nor the
    lamp above it; every solid is a body the links are kept from."""
    import yaml

    from servoqp.config.loader import scenario_from_mapping
    from servoqp.sim.scenario import build_scenario
    from test_config_stack import CONFIGS

    data = yaml.safe_load((CONFIGS / "tiago_obstacles.yaml").read_text())
    plane = len(data["scene"]["obstacles"])
    data["scene"]["obstacles"] += table(4.0, 0.0) + [
        {"type": "sphere", "center": [5.0, 1.0, 0.2], "radius": 0.3},
        {"type": "cylinder", "center": [5.0, -1.0], "radius": 0.2, "bottom": 1.5,
         "height": 0.3},
    ]  # fmt: skip
    data["controller"]["constraints"].append(
        {"type": "collision_damper", "d_influence": 0.1, "d_security": 0.02,
         "self_collision": False}
    )  # fmt: skip
    built = build_scenario(scenario_from_mapping(data, "table.yaml"), base_dir=CONFIGS)
    scene, laser = built.scene, built.sensors.laser
    height = float(built.robot.frame_pose(built.q0, laser.frame)[2, 3])
    assert 0.0 < height < 0.75  # the laser's plane: under the top, above the floor
    seen = scene.obstacles[plane:]
    assert len(seen) == 5  # four legs and the ball
    legs = [o for o in seen if isinstance(o, ConvexPolygon)]
    assert len(legs) == 4
    np.testing.assert_allclose(np.ptp(legs[0].vertices, axis=0), [0.05, 0.05], atol=1e-12)
    (ball,) = [o for o in seen if isinstance(o, Circle)]
    assert ball.radius == pytest.approx(math.sqrt(0.3**2 - (height - 0.2) ** 2))
    assert len(scene.bodies) == 7
    assert len(scene.solids()) == plane + 7
    damper = next(s.__self__ for s in built.controller.qp.hard_sources
                  if isinstance(getattr(s, "__self__", None), CollisionDamper))  # fmt: skip
    assert len(damper.geometry.pairs) == damper.geometry.robot_objects * (plane + 7)
    top = damper.geometry.names.index(
        f"scene.obstacles[{plane}] (box)"
    )  # the table's top, 0.77 m up
    placement = damper.geometry.model.geometryObjects[top].placement
    np.testing.assert_allclose(placement.translation, [4.0, 0.0, 0.77])


def test_a_solids_slice_and_its_turn():
    from servoqp.config.schema import BoxConfig, CylinderConfig, SphereConfig

    board = BoxConfig(type="box", center=(1.0, 2.0, 0.5), size=(2.0, 1.0, 0.2), yaw_deg=90.0)
    assert board.slice(0.7) is None
    cut = board.slice(0.5)
    np.testing.assert_allclose(cut.vertices.min(axis=0), [0.5, 1.0], atol=1e-12)  # turned
    np.testing.assert_allclose(cut.vertices.max(axis=0), [1.5, 3.0], atol=1e-12)
    assert SphereConfig(type="sphere", center=(0.0, 0.0, 1.0), radius=0.5).slice(0.4) is None
    lamp = CylinderConfig(type="cylinder", center=(0.0, 0.0), radius=0.2, bottom=1.0, height=0.5)
    assert lamp.slice(0.9) is None
    assert lamp.slice(1.2).radius == 0.2
    kind, sizes = shape_of(board.solid("board"))
    assert kind == "box"
    assert sizes == pytest.approx((2.0, 1.0, 0.2))


def test_the_bundled_table_scene():
    """configs/tiago_table.yaml, its first 17 s: the laser sees the pillars and the table's
    legs, not its top; the wrist reaching over the table comes within d_influence of the top
    and no nearer than d_s, while the same run without the collision damper puts the wrist
    into the table's edge (from 14.9 s)."""
    import yaml

    from servoqp.config.loader import scenario_from_mapping
    from servoqp.sim.scenario import build_scenario
    from test_config_stack import CONFIGS

    data = yaml.safe_load((CONFIGS / "tiago_table.yaml").read_text())
    data["simulation"]["duration"] = 17.0
    built = build_scenario(scenario_from_mapping(data, "tiago_table.yaml"), CONFIGS)
    assert len(built.scene.obstacles) == 6  # two pillars, four legs
    result = built.simulator().run(built.q0)
    assert result.status == "completed", result.message
    logged = result.log["d_links"]
    assert np.isfinite(logged).sum() > 100
    geometry = CollisionGeometry.from_robot(built.robot).with_obstacles(
        built.scene.solids(), self_collision=False
    )
    near = [geometry.proximities(q, 0.1).closest()[1] for q in result.states[::10]]
    assert min(min(near), np.nanmin(logged)) >= 0.03 - 1e-6
    data["controller"]["constraints"].pop()  # the collision damper
    free = build_scenario(scenario_from_mapping(data, "free.yaml"), CONFIGS)
    through = free.simulator().run(free.q0)
    assert min(geometry.proximities(q, 0.1).closest()[1] for q in through.states[::10]) < 0.029


def test_the_bundled_overhang_scene():
    """configs/paper_overhang.yaml, its first 55 s: the paper robot's camera, which goes through
    the shelf's board at 27.8 s without the collision damper, is held no nearer than d_s, and
    the base passes beneath the board (0.13 m under it, from 47.6 s), the target in view
    throughout."""
    import yaml

    from servoqp.config.loader import scenario_from_mapping
    from servoqp.sim.scenario import build_scenario
    from test_config_stack import CONFIGS

    data = yaml.safe_load((CONFIGS / "paper_overhang.yaml").read_text())
    data["simulation"]["duration"] = 55.0
    built = build_scenario(scenario_from_mapping(data, "paper_overhang.yaml"), CONFIGS)
    assert len(built.scene.obstacles) == 2  # the legs: the board is above the laser's plane
    result = built.simulator().run(built.q0)
    assert result.status == "completed", result.message
    assert np.all(result.log["visible"] == 1.0)
    assert np.nanmin(result.log["d_links"]) >= 0.03 - 1e-6
    geometry = CollisionGeometry.from_robot(built.robot).with_obstacles(
        built.scene.solids(), self_collision=False
    )
    base = geometry.pairs.index((geometry.names.index("base_link_0"),
                                 geometry.names.index("scene.obstacles[0] (box)")))  # fmt: skip
    under = [math.inf]
    for q in result.states[::10]:
        found = geometry.proximities(q, 0.2)  # (farther pairs: beyond d_s and the board)
        assert found.closest()[1] >= 0.03 - 1e-6
        own = found.witness & (found.pairs == base)
        under += found.distances[own].tolist()
    assert min(under) == pytest.approx(0.13, abs=1e-6)  # beneath the board: 0.48 - 0.35 m
    data["controller"]["constraints"].pop()  # the collision damper
    data["simulation"]["duration"] = 30.0
    free = build_scenario(scenario_from_mapping(data, "free.yaml"), CONFIGS)
    through = free.simulator().run(free.q0)
    assert min(geometry.proximities(q, 0.1).closest()[1] for q in through.states[::10]) < 0.029


def write_obj(path, vertices, faces):
    """An OBJ file of ``vertices`` (n x 3, m) and triangles (0-based)."""
    lines = [f"v {x!r} {y!r} {z!r}" for x, y, z in vertices]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces]
    path.write_text("\n".join(lines) + "\n")
    return path


BOX_FACES = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4),
             (1, 2, 6), (1, 6, 5), (2, 3, 7), (2, 7, 6), (3, 0, 4), (3, 4, 7)]  # fmt: skip


def box_obj(path, size):
    """A box of sides ``size`` with a corner at the origin, as an OBJ file."""
    x, y, z = size
    corners = [(0, 0, 0), (x, 0, 0), (x, y, 0), (0, y, 0),
               (0, 0, z), (x, 0, z), (x, y, z), (0, y, z)]  # fmt: skip
    return write_obj(path, corners, BOX_FACES)


def test_a_mesh_obstacle_is_its_convex_hull(robots, tmp_path):
    """A box read from an OBJ file, scaled, turned and placed, is the box primitive at the same
    place: the same distances to every link of TIAGo (1e-9), the same laser slice; the bundled
    traffic cone's slice is the circle of its radius at that height (its 16-gon)."""
    from servoqp.config.schema import BoxConfig, MeshConfig
    from test_config_stack import CONFIGS

    box_obj(tmp_path / "unit.obj", (1.0, 1.0, 1.0))
    read = MeshConfig(type="mesh", file="unit.obj", position=(1.0, -0.3, 0.2),
                      rpy_deg=(0.0, 0.0, 90.0), scale=(0.6, 0.4, 0.9))  # fmt: skip
    # the mesh's origin is its corner: turned 90 deg, x runs along +y and y along -x
    same = BoxConfig(type="box", center=(1.0 - 0.2, -0.3 + 0.3, 0.65), size=(0.6, 0.4, 0.9),
                     yaw_deg=90.0)  # fmt: skip
    body, solid = read.solid("mesh", tmp_path), same.solid("box")
    assert body.mesh_file == str(tmp_path / "unit.obj")
    assert body.scale == (0.6, 0.4, 0.9)
    robot = robots["tiago"]
    geometry = CollisionGeometry.from_robot(robot)
    rng = np.random.default_rng(4)
    for q in (random_configuration(robot, rng) for _ in range(5)):
        a = geometry.with_obstacles([body], self_collision=False).proximities(q, 10.0)
        b = geometry.with_obstacles([solid], self_collision=False).proximities(q, 10.0)
        np.testing.assert_allclose(a.distances[a.witness], b.distances[b.witness], atol=1e-9)
    cut, expected = read.slice_of(body, 0.5), same.slice(0.5)
    np.testing.assert_allclose(cut.vertices.min(axis=0), expected.vertices.min(axis=0), atol=1e-12)
    np.testing.assert_allclose(cut.vertices.max(axis=0), expected.vertices.max(axis=0), atol=1e-12)
    assert read.slice_of(body, 1.2) is None
    assert read.slice_of(body, 0.1) is None
    cone = MeshConfig(type="mesh", file="meshes/traffic_cone.obj", position=(2.0, 1.0, 0.0))
    ring = cone.slice_of(cone.solid("cone", CONFIGS), 0.35).vertices
    radius = 0.16 - (0.16 - 0.03) * 0.35 / 0.7  # its foot's radius to its top's, 0.7 m up
    reach = np.hypot(*(ring - [2.0, 1.0]).T)
    assert reach.max() == pytest.approx(radius, abs=1e-6)  # (the file: 6 decimals)
    assert reach.min() >= radius * math.cos(math.pi / 16) - 1e-6


def test_a_mesh_that_cannot_be_read_is_said_by_its_key(tmp_path, monkeypatch):
    """A missing, unreadable, flat, too large or too fine mesh is refused at load, by its key
    path; a mesh far from convex is read as its hull, with a warning that says so."""
    import yaml

    from servoqp.config.loader import scenario_from_mapping
    from servoqp.exceptions import ServoqpWarning
    from servoqp.robot import collision
    from servoqp.sim.scenario import build_scenario
    from test_config_stack import CONFIGS

    data = yaml.safe_load((CONFIGS / "paper_overhang.yaml").read_text())

    def build(**obstacle):
        data["scene"]["obstacles"] = [{"type": "mesh", **obstacle}]
        return build_scenario(scenario_from_mapping(data, "mesh.yaml"), tmp_path)

    with pytest.raises(ConfigError, match=r"obstacles\[0\]\.file = 'cone\.ply'.*not a mesh file"):
        build(file="cone.ply")
    with pytest.raises(ConfigError, match=r"scene\.obstacles\[0\]\.file: .*gone\.obj: no such"):
        build(file="gone.obj")
    (tmp_path / "junk.obj").write_text("not a mesh\n")
    with pytest.raises(ConfigError, match=r"obstacles\[0\]\.file: .*not a mesh coal can read"):
        build(file="junk.obj")
    write_obj(tmp_path / "flat.obj", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(0, 1, 2)])
    with pytest.raises(ConfigError, match="flat"):
        build(file="flat.obj")
    box_obj(tmp_path / "box.obj", (0.2, 0.2, 1.0))
    monkeypatch.setattr(collision, "MESH_BYTES", 100)
    with pytest.raises(ConfigError, match="at most 100"):
        build(file="box.obj", position=[3.0, 9.0, 0.0])
    monkeypatch.setattr(collision, "MESH_BYTES", 10**6)
    monkeypatch.setattr(collision, "MESH_VERTICES", 7)
    with pytest.raises(ConfigError, match="8 vertices; a mesh obstacle has at most 7"):
        build(file="box.obj", position=[3.0, 9.0, 0.0])
    monkeypatch.setattr(collision, "MESH_VERTICES", 10**5)
    # an L of two boxes in one mesh: 1.25 m^3 (before its scale) of its hull's 1.625
    corners = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1),
               (0, 1, 1)]  # fmt: skip
    other = [(x + 1.0, y, z) for x, y, z in corners[:4]] + [
        (x + 1.0, y, 0.25 * z) for x, y, z in corners[4:]
    ]
    faces = BOX_FACES + [(a + 8, b + 8, c + 8) for a, b, c in BOX_FACES]
    write_obj(tmp_path / "ell.obj", corners + other, faces)
    with pytest.warns(ServoqpWarning, match="not convex .* 77 % of its convex hull"):
        built = build(file="ell.obj", position=[3.0, 9.0, 0.0], scale=0.3)
    assert built.links is not None  # a solid in the scene: every link checked


def test_every_link_is_judged_against_the_scenes_solids(tmp_path):
    """configs/paper_overhang.yaml without its collision damper: the camera's link goes into
    the board, and the run ends collided there, naming the pair (the base's footprint never
    touches anything); link_collisions false lets it through; true on a robot without
    collision geometry is refused, naming the key."""
    import yaml

    from servoqp.config.loader import scenario_from_mapping
    from servoqp.sim.scenario import build_scenario
    from test_config_stack import CONFIGS

    data = yaml.safe_load((CONFIGS / "paper_overhang.yaml").read_text())
    data["controller"]["constraints"].pop()  # the collision damper
    data["simulation"]["duration"] = 30.0
    built = build_scenario(scenario_from_mapping(data, "free.yaml"), CONFIGS)
    assert built.links is not None
    assert len(built.links.pairs) == 12 * 3
    result = built.simulator().run(built.q0)
    assert result.status == "collided"
    assert result.message == "t = 27.78 s: arm_link_6_1 touches scene.obstacles[0] (box)."
    assert np.nanmin(result.log["clearance"]) > 0.1  # the base, far from the legs
    inside = built.links.contact(result.final_q)  # the state it stopped at is a touch ...
    assert inside is not None
    assert built.links.pair_names(inside)[1] == "scene.obstacles[0] (box)"
    assert built.links.contact(result.states[-100]) is None  # ... and one second before, none
    data["simulation"]["link_collisions"] = False
    blind = build_scenario(scenario_from_mapping(data, "blind.yaml"), CONFIGS)
    assert blind.links is None
    assert blind.simulator().run(blind.q0).status == "completed"
    data = yaml.safe_load((CONFIGS / "pioneer_pan.yaml").read_text())
    data["simulation"]["link_collisions"] = True
    data["robot"]["urdf"] = str(bare(tmp_path))
    with pytest.raises(ConfigError, match=r"simulation\.link_collisions: .*no <collision>"):
        build_scenario(scenario_from_mapping(data, "bare.yaml"), CONFIGS)


def test_the_broad_phase_kernel_keeps_the_pairs_of_its_numpy_statement(robots):
    """The compiled broad phase against the numpy statements it replaced, on 200 random
    configurations of TIAGo among solids and on its self pairs, at four reaches: the same
    pairs."""
    robot = robots["tiago"]
    solids = [box(f"b{k}", (0.3 * k, 0.4 - 0.2 * k, 0.5), (0.3, 0.2, 0.4)) for k in range(4)]
    geometry = CollisionGeometry.from_robot(robot).with_obstacles(solids)
    rng = np.random.default_rng(11)
    for _ in range(200):
        q = random_configuration(robot, rng)
        reach = float(rng.choice([0.0, 0.02, 0.1, 0.5]))
        _, rotations, origins, near = geometry._broad_phase(q, reach)
        centres = (rotations @ geometry._centres[:, :, None])[:, :, 0] + origins
        halves = (np.abs(rotations) @ geometry._halves[:, :, None])[:, :, 0]
        first, second = geometry._first, geometry._second
        offsets = centres[first] - centres[second]
        apart = np.abs(offsets) - halves[first] - halves[second]
        boxes = np.linalg.norm(np.maximum(apart, 0.0), axis=1)
        spheres = (
            np.linalg.norm(offsets, axis=1) - geometry._radii[first] - geometry._radii[second]
        )
        np.testing.assert_array_equal(near, np.flatnonzero(np.maximum(boxes, spheres) < reach))


def test_hqp_keeps_every_link_with_its_collision_key():
    """The hqp preset under the shelf of configs/paper_overhang.yaml: without ``collision`` its
    camera goes into the board (the run ends collided), with it every link is held no nearer
    than d_s (its d_links logged), the target in view; a wrong envelope is refused by its key."""
    import yaml

    from servoqp.config.loader import scenario_from_mapping
    from servoqp.sim.scenario import build_scenario
    from test_config_stack import CONFIGS

    data = yaml.safe_load((CONFIGS / "paper_overhang.yaml").read_text())
    data["simulation"]["duration"] = 45.0
    data["controller"] = {"law": "hqp"}
    plain = build_scenario(scenario_from_mapping(data, "hqp.yaml"), CONFIGS)
    assert plain.simulator().run(plain.q0).status == "collided"
    data["controller"]["collision"] = {"d_influence": 0.1, "d_security": 0.03}
    kept = build_scenario(scenario_from_mapping(data, "hqp.yaml"), CONFIGS)
    result = kept.simulator().run(kept.q0)
    assert result.status == "completed", result.message
    assert np.isfinite(result.log["d_links"]).sum() > 100
    assert np.nanmin(result.log["d_links"]) >= 0.03 - 1e-6
    assert np.all(result.log["visible"] == 1.0)
    data["controller"]["collision"] = {"d_influence": 0.03, "d_security": 0.1}
    with pytest.raises(ConfigError, match=r"controller\.collision: .*d_security < d_influence"):
        build_scenario(scenario_from_mapping(data, "hqp.yaml"), CONFIGS)


def test_the_laser_sees_a_band_and_the_base_meets_its_plane(tmp_path):
    """sensors.laser.band_m: each solid's part between the band's heights, seen from above
    (a box's rectangle, a ball's widest circle there, a cylinder's circle, a mesh's hull's
    shadow), is in the laser's scan; the base's outline still meets only what crosses the
    scan's plane. A board over the path at the arm's height, which the laser's plane misses,
    is then seen, nearer than the shelf's legs; without a band nothing changes."""
    import copy

    import yaml

    from servoqp.config.loader import scenario_from_mapping
    from servoqp.config.schema import BoxConfig, CylinderConfig, MeshConfig, SphereConfig
    from servoqp.sim.scenario import build_scenario
    from test_config_stack import CONFIGS

    board = BoxConfig(type="box", center=(1.0, 0.0, 0.5), size=(2.0, 1.0, 0.1))
    body = board.solid("board")
    assert board.band_of(body, 0.3, 0.46) is not None
    assert board.band_of(body, 0.56, 1.0) is None
    assert board.band_of(body, 0.3, 0.46).vertices.tolist() == board.slice(0.5).vertices.tolist()
    ball = SphereConfig(type="sphere", center=(0.0, 0.0, 1.0), radius=0.5)
    assert ball.band_of(ball.solid("ball"), 0.0, 0.8).radius == pytest.approx(math.sqrt(0.21))
    assert ball.band_of(ball.solid("ball"), 0.9, 2.0).radius == 0.5  # its equator within
    lamp = CylinderConfig(type="cylinder", center=(0.0, 0.0), radius=0.2, bottom=1.5, height=0.3)
    assert lamp.band_of(lamp.solid("lamp"), 0.3, 1.4) is None
    assert lamp.band_of(lamp.solid("lamp"), 0.3, 1.6).radius == 0.2
    box_obj(tmp_path / "unit.obj", (1.0, 1.0, 1.0))
    cube = MeshConfig(type="mesh", file="unit.obj", position=(2.0, 0.0, 1.0))  # 1 to 2 m up
    shadow = cube.band_of(cube.solid("cube", tmp_path), 0.5, 1.2)
    np.testing.assert_allclose(shadow.vertices.min(axis=0), [2.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(shadow.vertices.max(axis=0), [3.0, 1.0], atol=1e-12)
    assert cube.band_of(cube.solid("cube", tmp_path), 0.2, 0.9) is None

    data = yaml.safe_load((CONFIGS / "paper_overhang.yaml").read_text())
    data["simulation"]["duration"] = 2.0
    plain = build_scenario(scenario_from_mapping(copy.deepcopy(data), "plane.yaml"), CONFIGS)
    data["sensors"] = {"laser": {"band_m": [0.35, 0.55]}}
    banded = build_scenario(scenario_from_mapping(data, "band.yaml"), CONFIGS)
    assert len(plain.scene.above) == 0
    assert len(banded.scene.above) == 3  # the board's shadow, and the legs' again
    assert len(banded.sensors.obstacles) == len(plain.sensors.obstacles) == 2  # the legs
    a, b = plain.simulator().run(plain.q0), banded.simulator().run(banded.q0)
    assert b.log["d"][0] < a.log["d"][0] - 0.1  # the board's edge, nearer than the legs
    np.testing.assert_array_equal(a.log["clearance"][:1], b.log["clearance"][:1])
    data["sensors"]["laser"]["band_m"] = [0.6, 0.4]
    with pytest.raises(ConfigError, match=r"sensors\.laser.*band_m: \[low, high\]"):
        build_scenario(scenario_from_mapping(data, "band.yaml"), CONFIGS)
