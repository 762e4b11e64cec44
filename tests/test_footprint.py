"""A wheeled base's footprint: read from its URDF's collision geometry (boxes, cylinders, spheres,
meshes) or declared, met by the obstacles in the collision test, and its clearance the distance
of an independent polygon computation."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from servoqp.config.loader import scenario_from_mapping
from servoqp.exceptions import ConfigError, RobotDescriptionError
from servoqp.robot import RobotModel
from servoqp.robot.footprint import collision_footprint
from servoqp.robot.model import FootprintWarning
from servoqp.sensors.laser import Circle, ConvexPolygon
from servoqp.sim.scenario import build_scenario
from servoqp.sim.scene import Footprint

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"
PIONEER = ROOT / "robot_description" / "pioneer_pan.urdf"
WHEELS = ("wheel_left_joint", "wheel_right_joint")


def tiago_urdf() -> Path:
    pytest.importorskip("example_robot_data")
    robot = RobotModel.from_example_robot_data("tiago_no_hand", base="unicycle")
    assert robot.urdf_path is not None
    return robot.urdf_path


def test_the_pioneer_outline_is_its_chassis_box_and_wheels():
    """The chassis box 0.44 x 0.38 m centred 0.03 m behind the axle; the wheels (0.0975 m,
    0.165 m out, 0.04 m wide) within its width and length."""
    corners = collision_footprint(PIONEER, ("left_wheel_joint", "right_wheel_joint"))
    assert corners is not None
    assert sorted(map(tuple, np.round(corners, 12))) == [
        (-0.25, -0.19), (-0.25, 0.19), (0.19, -0.19), (0.19, 0.19)
    ]  # fmt: skip
    robot = RobotModel.from_urdf(PIONEER, base="unicycle")
    assert np.array_equal(robot.footprint, corners)  # a unicycle's, by default
    assert RobotModel.from_urdf(PIONEER).footprint is None  # a fixed base has none


def test_a_mesh_a_wheel_and_a_caster_make_the_outline_and_no_arm_does(tmp_path):
    """TIAGo's base is a mesh (a 0.25 m disc seen from above): its outline's corners lie on it;
    the tucked arm, on locked joints, is not the base's."""
    urdf = tiago_urdf()
    corners = collision_footprint(urdf, WHEELS)
    assert corners is not None
    radius = np.hypot(*corners.T)
    assert radius.min() > 0.249  # the disc's rim
    assert radius.max() < 0.2557
    # The same URDF with every link beyond a moving joint given a 1 m box: nothing changes.
    text = urdf.read_text()
    box = '<collision><geometry><box size="2 2 2"/></geometry></collision>'
    far = text.replace('<link name="arm_7_link">', f'<link name="arm_7_link">{box}', 1)
    assert far != text
    copy = tmp_path / "tiago.urdf"
    copy.write_text(far)
    moved = collision_footprint(copy, WHEELS, [urdf.parents[4]])
    assert np.array_equal(moved, corners)
    # A wheel made wide grows the outline: wheels are the base's.
    wide = text.replace('<cylinder length="0.04" radius="0.0985"/>',
                        '<cylinder length="0.4" radius="0.0985"/>')  # fmt: skip
    assert wide != text
    copy.write_text(wide)
    wider = collision_footprint(copy, WHEELS, [urdf.parents[4]])
    assert np.max(np.abs(wider[:, 1])) == pytest.approx(0.2022 + 0.2, abs=1e-9)


def test_a_mesh_that_is_not_found_is_said_with_what_to_do(tmp_path):
    text = PIONEER.read_text().replace(
        '<geometry><box size="0.44 0.38 0.17"/></geometry>\n    </collision>',
        '<geometry><mesh filename="package://nowhere/base.stl"/></geometry>\n    </collision>',
    )
    urdf = tmp_path / "robot.urdf"
    urdf.write_text(text)
    with pytest.raises(RobotDescriptionError, match=r"package://nowhere/base\.stl is not found"):
        collision_footprint(urdf)
    # The kinematics still load, the base without a footprint, and the warning says so.
    with pytest.warns(FootprintWarning, match=r"collisions with the obstacles are not tested"):
        robot = RobotModel.from_urdf(urdf, base="unicycle")
    assert robot.footprint is None
    assert robot.nu == 5  # v, omega, the two wheels (not driven here) and the pan


def test_a_malformed_collision_element_is_named(tmp_path):
    """A box whose size is not three numbers: the element and its text named (it was a
    ValueError's traceback)."""
    text = PIONEER.read_text().replace('<box size="0.44 0.38 0.17"/>', '<box size="0.44 x"/>')
    urdf = tmp_path / "robot.urdf"
    urdf.write_text(text)
    with pytest.raises(RobotDescriptionError, match=r'<box size="0.44 x">: 3 finite number'):
        collision_footprint(urdf)


def test_least_clearance_is_the_polygon_distance():
    """On random poses, circles and a polygon obstacle: the least distance from the outline,
    as an independent polygon (the outline placed in the world) measures it."""
    corners = collision_footprint(PIONEER, ()) + [0.0, 0.0]
    octagon = np.array([[math.cos(a), math.sin(a)] for a in np.arange(8) * math.pi / 4]) * 0.3
    rng = np.random.default_rng(7)
    for vertices in (corners, octagon):
        footprint = Footprint(vertices)
        for _ in range(300):
            x, y, theta = rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-3, 3)
            obstacles = [Circle(rng.uniform(-1.5, 1.5, 2), rng.uniform(0.05, 0.5)) for _ in "abc"]
            obstacles.append(ConvexPolygon(rng.uniform(-0.2, 0.2, (3, 2)) + rng.uniform(-2, 2, 2)))
            world = ConvexPolygon(footprint.in_world(x, y, theta))
            expected = min(world.distance(o.center) - o.radius for o in obstacles[:3])
            least = footprint.least_clearance(x, y, theta, obstacles)
            polygon = footprint.clearance(x, y, theta, obstacles[3])
            assert least == pytest.approx(min(expected, polygon), abs=1e-12)


def test_the_least_clearance_of_circles_is_pythons_min_of_each_to_the_last_bit():
    """One compiled call for the least: Python's ``min`` of every circle's clearance (each as
    the rectangle's pass or the outline's product gives it), a circle repeated among them."""
    from servoqp.sensors import _kernels

    corners = collision_footprint(PIONEER, ()) + [0.0, 0.0]
    octagon = np.array([[math.cos(a), math.sin(a)] for a in np.arange(8) * math.pi / 4]) * 0.3
    rng = np.random.default_rng(9)
    octagon_outline = Footprint(octagon)
    for footprint in (Footprint.rectangle(-0.3, 0.14, 0.19), Footprint(corners), octagon_outline):
        for _ in range(500):
            x, y, theta = rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-4, 4)
            circles = [Circle(rng.uniform(-1.2, 1.2, 2), rng.uniform(0.01, 0.4))
                       for _ in range(int(rng.integers(2, 6)))]  # fmt: skip
            circles.append(Circle(circles[0].center.copy(), circles[0].radius))
            if footprint is not octagon_outline:  # rectangles: each circle's own clearance
                each = [footprint.clearance(x, y, theta, o) for o in circles]
            else:  # another outline: the circles' clearances in one product
                v = footprint.vertices
                edges = np.roll(v, -1, axis=0) - v
                each = _kernels.circle_clearances(
                    x, y, theta, np.array([(*o.center, o.radius) for o in circles]), v, edges,
                    np.einsum("ij,ij->i", edges, edges),
                ).tolist()  # fmt: skip
            assert footprint.least_clearance(x, y, theta, circles) == min(each)


def box_clearance(box, x, y, theta, circle):
    """A circle's clearance to an axis-aligned box at a pose, in plain Python floats."""
    c, s = math.cos(theta), math.sin(theta)
    dx, dy = float(circle.center[0]) - x, float(circle.center[1]) - y
    px, py = c * dx + s * dy, -s * dx + c * dy
    x_min, x_max, y_min, y_max = box
    ox, oy = max(x_min - px, 0.0, px - x_max), max(y_min - py, 0.0, py - y_max)
    if ox == 0.0 and oy == 0.0:
        return -min(px - x_min, x_max - px, py - y_min, y_max - py) - float(circle.radius)
    return math.hypot(ox, oy) - float(circle.radius)


def test_a_box_outline_is_the_python_formula_to_the_last_bit():
    """The rectangle's compiled pass gives each circle's clearance as the plain formula does, at
    every pose, inside and outside, one circle or several."""
    box = (-0.3, 0.14, -0.19, 0.19)
    footprint = Footprint.rectangle(box[0], box[1], box[3])
    rng = np.random.default_rng(8)
    for _ in range(2000):
        x, y, theta = rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-4, 4)
        circles = [Circle(rng.uniform(-1.2, 1.2, 2), rng.uniform(0.01, 0.4))
                   for _ in range(int(rng.integers(1, 6)))]  # fmt: skip
        expected = [box_clearance(box, x, y, theta, o) for o in circles]
        assert [footprint.clearance(x, y, theta, o) for o in circles] == expected
        assert footprint.least_clearance(x, y, theta, circles) == min(expected)


def tiago_scenario(**robot):
    data = yaml.safe_load((CONFIGS / "tiago_clutter.yaml").read_text())
    data["robot"].update(robot)
    return data


def test_a_declared_footprint_is_its_hull_and_a_bad_one_is_named():
    pytest.importorskip("example_robot_data")
    square = [[-0.3, -0.3], [0.3, -0.3], [0.0, 0.0], [0.3, 0.3], [-0.3, 0.3]]  # one inside
    data = tiago_scenario(footprint=square)
    built = build_scenario(scenario_from_mapping(data, "tiago.yaml"), CONFIGS)
    assert sorted(map(tuple, built.robot.footprint)) == [
        (-0.3, -0.3), (-0.3, 0.3), (0.3, -0.3), (0.3, 0.3)
    ]  # fmt: skip
    with pytest.raises(ConfigError, match=r"robot\.footprint"):
        scenario_from_mapping(tiago_scenario(footprint=[[0, 0], [1, 0]]), "tiago.yaml")
    line = tiago_scenario(footprint=[[0, 0], [1, 0], [2, 0]])
    with pytest.raises(RobotDescriptionError, match="footprint: no area seen from above"):
        build_scenario(scenario_from_mapping(line, "tiago.yaml"), CONFIGS)
    fixed = yaml.safe_load((CONFIGS / "panda_camera.yaml").read_text())
    fixed["robot"]["footprint"] = square
    with pytest.raises(ConfigError, match="footprint: the outline of a planar or unicycle base"):
        scenario_from_mapping(fixed, "panda.yaml")


def test_tiago_driven_into_the_wall_collides():
    """Without the damper and the detour, the visual task drives TIAGo's base into the wall
    of configs/tiago_clutter.yaml: its outline (from its collision mesh) meets the middle
    cylinder and the run ends collided."""
    pytest.importorskip("example_robot_data")
    data = tiago_scenario()
    controller = data["controller"]
    controller["tasks"] = [t for t in controller["tasks"] if t["type"] != "detour"]
    controller["constraints"] = [
        c for c in controller["constraints"] if c["type"] != "obstacle_damper"
    ]
    data["simulation"]["duration"] = 20.0
    built = build_scenario(scenario_from_mapping(data, "tiago.yaml"), CONFIGS)
    result = built.simulator().run(built.q0)
    assert result.status == "collided"
    log = result.log
    x = float(log["x"][-1])
    # The wall's middle cylinder (radius 0.25 m at x = 4.5) met by the base's front (0.25 m).
    assert 4.5 - 0.25 - 0.25 - 0.02 < x < 4.5 - 0.25 - 0.25 + 0.01
    assert log["clearance"][-1] <= 0.0 < log["clearance"][-2]
