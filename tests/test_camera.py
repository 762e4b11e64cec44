"""Camera: projection, pixel conventions, interaction matrices, the C matrix of task (2)."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from servoqp.exceptions import SensorConfigError
from servoqp.sensors import (
    Camera,
    CameraIntrinsics,
    InteractionMode,
    InteractionModel,
    PointTarget,
    camera_looking_at,
    desired_camera_pose,
    interaction_matrix,
    reduced_interaction_matrix,
)

from conftest import random_inputs

H = 1e-6


def random_camera_and_points(rng):
    pose = pin.SE3.Random().homogeneous
    p_c = np.column_stack((rng.uniform(-1, 1, 4), rng.uniform(-1, 1, 4), rng.uniform(1.0, 5.0, 4)))
    points = p_c @ pose[:3, :3].T + pose[:3, 3]
    return pose, points


def test_interaction_matrix_against_finite_differences_of_the_projection():
    rng = np.random.default_rng(20)
    camera = Camera()
    for _ in range(50):
        pose, points = random_camera_and_points(rng)
        projection = camera.project(pose, points)
        L = interaction_matrix(projection.s, projection.depths)
        for _ in range(3):
            twist = rng.normal(size=6)  # (v, w) in the camera frame, linear first
            plus = pose @ pin.exp6(twist * H).homogeneous
            minus = pose @ pin.exp6(-twist * H).homogeneous
            fd = (camera.project(plus, points).s - camera.project(minus, points).s) / (2 * H)
            np.testing.assert_allclose(L @ twist, fd, atol=1e-6)


def test_reduced_interaction_matrix_keeps_vx_vz_wy():
    rng = np.random.default_rng(21)
    s = rng.uniform(-0.5, 0.5, 8)
    Z = rng.uniform(1, 4, 4)
    np.testing.assert_array_equal(
        reduced_interaction_matrix(s, Z), interaction_matrix(s, Z)[:, [0, 2, 4]]
    )


def test_c_times_l_star_is_identity():
    target = PointTarget.square([3.0, 0.0, 0.5], facing=math.pi, side=0.4)
    pose = desired_camera_pose(target, facing=math.pi, distance=1.2)
    projection = Camera().project(pose, target.points)
    model = InteractionModel(projection.s, projection.depths)
    np.testing.assert_allclose(model.C @ model.L_star, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(model.task_error(projection.s), 0.0, atol=1e-15)


def test_desired_view_of_a_square_target():
    """Straight on, at distance D: all depths D, points symmetric about the image centre."""
    side, D = 0.4, 1.5
    target = PointTarget.square([5.0, 2.0, 0.5], facing=0.3, side=side)
    pose = desired_camera_pose(target, facing=0.3, distance=D)
    projection = Camera().project(pose, target.points)
    np.testing.assert_allclose(projection.depths, D, atol=1e-12)
    xy = projection.s.reshape(4, 2)
    np.testing.assert_allclose(np.abs(xy), side / 2 / D, atol=1e-12)
    np.testing.assert_allclose(xy.sum(axis=0), 0.0, atol=1e-12)
    assert projection.visible


def test_interaction_modes():
    target = PointTarget.square([3.0, 0.0, 0.5], facing=math.pi, side=0.4)
    camera = Camera()
    star = camera.project(desired_camera_pose(target, math.pi, 1.0), target.points)
    now = camera.project(camera_looking_at([0.5, 0.3, 0.5], 0.1), target.points)
    L_now = reduced_interaction_matrix(now.s, now.depths)
    desired = InteractionModel(star.s, star.depths)
    np.testing.assert_array_equal(desired.L_red(now.s, now.depths), desired.L_star)
    current = InteractionModel(star.s, star.depths, InteractionMode.CURRENT)
    np.testing.assert_array_equal(current.L_red(now.s, now.depths), L_now)
    mean = InteractionModel(star.s, star.depths, "mean")
    np.testing.assert_allclose(mean.L_red(now.s, now.depths), 0.5 * (L_now + desired.L_star))
    with pytest.raises(SensorConfigError, match="needs the current features and depths"):
        current.L_red()


def test_features_along_the_robot_motion_follow_l_red_times_j_arm(robot, shape):
    """sdot = L_red(s, Z) J_arm qdot: the chain of sec. 3, against finite differences."""
    rng = np.random.default_rng(22)
    camera = Camera()
    height = shape.paper_parameters()["camera_height"]
    target = PointTarget.square([4.0, 0.5, height], facing=math.pi, side=0.5)
    for _ in range(30):
        q = np.array(
            [rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-0.3, 0.3), math.pi / 2, 0.0]
        )
        q[3:] += rng.uniform(-0.3, 0.3, 2)
        q = shape.configuration(q)
        projection = camera.project(shape.camera_pose(q), target.points)
        L_red = reduced_interaction_matrix(projection.s, projection.depths)
        for u in random_inputs(rng, 3):
            plus = camera.project(shape.camera_pose(robot.integrate(q, u, 1e-5)), target.points).s
            minus = camera.project(
                shape.camera_pose(robot.integrate(q, u, -1e-5)), target.points
            ).s
            np.testing.assert_allclose(
                L_red @ shape.camera_jacobian(q) @ u, (plus - minus) / 2e-5, atol=1e-6
            )


def test_vertical_coordinates_of_a_centred_square_average_to_zero(robot, shape):
    """With the target centred at camera height, mean(Y_i) = 0 at any pose."""
    rng = np.random.default_rng(23)
    height = shape.paper_parameters()["camera_height"]
    target = PointTarget.square([6.0, 0.0, height], facing=math.pi, side=0.5)
    for _ in range(20):
        q = np.array(
            [rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-0.5, 0.5), math.pi / 2, 0.0]
        )
        q = shape.configuration(q)
        s = Camera().project(shape.camera_pose(q), target.points).s
        assert s[1::2].mean() == pytest.approx(0.0, abs=1e-12)


class TestPixelConventions:
    def test_left_is_left_and_up_is_up_in_the_image(self):
        camera = Camera()
        pose = camera_looking_at([0.0, 0.0, 0.5], 0.0)  # looking along world x
        left_and_up = camera.project(pose, [[2.0, 0.3, 0.7]])  # +y world is the camera's left
        u, v = camera.intrinsics.to_pixels(left_and_up.s)[0]
        assert u < camera.intrinsics.cx
        assert v < camera.intrinsics.cy
        assert left_and_up.s[0] > 0  # X > 0: x_c points left
        assert left_and_up.s[1] > 0  # Y > 0: y_c points up

    def test_pixel_round_trip(self):
        intrinsics = CameraIntrinsics(fx=500, fy=520, cx=300, cy=250, width=600, height=500)
        s = np.array([0.1, -0.2, -0.3, 0.05])
        np.testing.assert_allclose(intrinsics.to_normalized(intrinsics.to_pixels(s)), s)

    def test_field_of_view(self):
        intrinsics = CameraIntrinsics.from_fov(math.radians(60), 640, 480)
        assert intrinsics.horizontal_fov == pytest.approx(math.radians(60))
        edge = math.tan(math.radians(30))
        assert intrinsics.in_image(np.array([0.99 * edge, 0.0, 1.01 * edge, 0.0])).tolist() == [
            True,
            False,
        ]
        assert intrinsics.in_image(np.array([0.99 * edge, 0.0]), margin=20.0).tolist() == [False]

    def test_points_behind_the_camera_are_not_visible(self):
        camera = Camera()
        projection = camera.project(
            camera_looking_at([0, 0, 0.5], 0.0), [[-2.0, 0.0, 0.5], [2.0, 0.0, 0.5]]
        )
        assert projection.in_front.tolist() == [False, True]
        assert not projection.visible
        assert np.all(np.isfinite(projection.s))

    def test_a_point_in_the_focal_plane_is_an_error(self):
        with pytest.raises(SensorConfigError, match="focal plane"):
            Camera().project(camera_looking_at([0, 0, 0.5], 0.0), [[0.0, 1.0, 0.5]])


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"fx": -1.0}, "fx must be a positive number"),
        ({"width": 0}, "width must be a positive number"),
        ({"cx": 700.0}, "cx = 700.0 px must lie in the image"),
    ],
)
def test_bad_intrinsics(kwargs, message):
    with pytest.raises(SensorConfigError, match=message):
        CameraIntrinsics(**kwargs)


def test_bad_targets():
    with pytest.raises(SensorConfigError, match=r"shape \(n, 3\)"):
        PointTarget(np.zeros((4, 2)))
    with pytest.raises(SensorConfigError, match="side must be a positive number"):
        PointTarget.square([0, 0, 0], 0.0, -1.0)
    with pytest.raises(SensorConfigError, match="rank < 3"):
        InteractionModel(np.zeros(8), np.ones(4))
