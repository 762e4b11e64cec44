"""The 3-D scene of a run in meshcat: live, replayed, or as one self-contained HTML file.

The robot comes from its URDF through Pinocchio's ``MeshcatVisualizer`` (the same locked joints
as the controlled model); around it the obstacles, their envelopes, the target and its points,
the camera's frustum and the trails of the base and the camera. An animation is a meshcat
``Animation`` whose frames Pinocchio's own ``display`` fills, so the robot moves exactly as the
model's forward kinematics place it. :func:`write_static_html` asks the meshcat server for the
scene and writes it with the viewer's JavaScript in one file that opens without a server.
"""

from __future__ import annotations

import base64
import contextlib
import io
import math
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import meshcat
import meshcat.geometry as g
import meshcat.transformations as tf
import numpy as np
import pinocchio as pin
from meshcat.animation import Animation
from pinocchio.visualize import MeshcatVisualizer

from servoqp._validation import FloatArray
from servoqp.exceptions import RobotDescriptionError
from servoqp.robot import RobotModel
from servoqp.robot.collision import Solid, shape_of
from servoqp.sensors.camera import CameraIntrinsics
from servoqp.sensors.laser import Circle, ConvexPolygon
from servoqp.tasks.base import envelope_role
from servoqp.viz import style
from servoqp.viz.figures import offset_outline

ROOT = "servoqp"
"""The scene's root node; the robot is ``servoqp/robot``."""

_OBSTACLE = 0x8C8C8C
_TARGET = 0x2D2D2D
_POINT = 0xC44E52
_BASE_TRAIL = style.BASE_TRAIL
_CAMERA_TRAIL = style.CAMERA
PANE_FRAMES = 60
"""The most camera frames an animation's image pane holds (one shown at a time)."""
PANE_PIXELS = 320
"""The width of a frame on the image pane, px (the camera's image scaled down)."""
PANE_QUALITY = 85
"""The JPEG quality of a frame on the pane: a noisy frame is 3 KB, where a PNG is 30 KB."""
VIEW_DIRECTION = np.array([-0.12, -0.5, 0.45])
"""From the scene's middle towards the default view's eye: behind (``-x``), to the right
(``-y``) and above."""
VIEW_FIELD_DEG = 75.0
"""meshcat's camera: a perspective of this vertical field of view."""
VIEW_ASPECT = 4.0 / 3.0
"""The narrowest window the default view is framed for (a wider one shows more at the sides)."""
VIEW_FILL = 0.85
"""The share of the view's half-height and half-width the scene may fill."""
MAX_FRAMES = 1500
"""At most this many animation frames (longer runs are sampled more sparsely)."""


@contextlib.contextmanager
def quiet() -> Iterator[None]:
    """Silence meshcat's "You can open the visualizer..." message."""
    with contextlib.redirect_stdout(io.StringIO()):
        yield


def open_visualizer(zmq_url: str | None = None) -> meshcat.Visualizer:
    """A meshcat visualizer: its own server (a subprocess), or an existing one at ``zmq_url``."""
    with quiet():
        return meshcat.Visualizer(zmq_url=zmq_url)


@dataclass
class RobotVisual:
    """The robot's visual geometry, on the controlled model.

    Attributes:
        model: The controlled robot's Pinocchio model.
        visual_model: Its visual geometry.
    """

    model: pin.Model
    visual_model: pin.GeometryModel


def robot_visual(robot: RobotModel, package_dirs: Sequence[Path] = ()) -> RobotVisual:
    """The robot's visual geometry from its URDF, on the controlled model itself.

    Pinocchio places each body by its link's frame, which the reduced model keeps for the locked
    joints too, so the geometry follows the controlled model exactly (meshes from
    ``package_dirs`` and the URDF's own ancestors).

    Raises:
        RobotDescriptionError: the URDF is unknown or its meshes cannot be found.
    """
    urdf = robot.urdf_path
    if urdf is None:
        raise RobotDescriptionError("the robot has no URDF file to draw it from.")
    dirs = [str(p) for p in [*package_dirs, *urdf.parents] if p.is_dir()]
    try:
        with warnings.catch_warnings():  # Pinocchio warns of package_dirs given twice
            warnings.simplefilter("ignore", UserWarning)
            visual = pin.buildGeomFromUrdf(robot.model, str(urdf), pin.GeometryType.VISUAL, dirs)
    except (RuntimeError, ValueError) as exc:
        raise RobotDescriptionError(
            f"{urdf}: cannot read its visual geometry ({exc}); if a mesh it names is missing, "
            "give the directory holding its package in robot.package_dirs."
        ) from exc
    return RobotVisual(robot.model, visual)


def _prism(vertices: FloatArray, height: float) -> g.TriangularMeshGeometry:
    """A vertical prism on a convex polygon, from the ground up to ``height``."""
    n = len(vertices)
    bottom = np.column_stack([vertices, np.zeros(n)])
    top = np.column_stack([vertices, np.full(n, height)])
    points = np.vstack([bottom, top])
    faces = [[0, i + 1, i] for i in range(1, n - 1)]  # bottom, facing down
    faces += [[n, n + i, n + i + 1] for i in range(1, n - 1)]  # top, facing up
    for i in range(n):
        j = (i + 1) % n
        faces += [[i, j, n + j], [i, n + j, n + i]]
    return g.TriangularMeshGeometry(points, np.array(faces))


def _loop(points: FloatArray, color: int, width: float = 2.0) -> g.Line:
    return g.Line(
        g.PointsGeometry(np.ascontiguousarray(points.T, dtype=np.float32)),
        g.LineBasicMaterial(color=color, linewidth=width),
    )


def _z_up(height: float) -> FloatArray:
    """A turn making a meshcat cylinder (along y) stand on the ground, ``height`` tall."""
    turn: FloatArray = tf.translation_matrix([0.0, 0.0, height / 2]) @ tf.rotation_matrix(
        math.pi / 2, [1, 0, 0]
    )
    return turn


@dataclass
class Replay:
    """An animation set in the viewer.

    Attributes:
        animation: The meshcat animation.
        indices: The state shown at each frame, by index in the states given.
        fps: Frames per second of playback (real time).
    """

    animation: Animation
    indices: list[int]
    fps: float

    @property
    def frames(self) -> int:
        """Number of frames."""
        return len(self.indices)


class SceneViewer:
    """A run's 3-D scene in a meshcat visualizer.

    Args:
        vis: The visualizer (:func:`open_visualizer`).
        robot: The robot drawn.
        package_dirs: Where its ``package://`` meshes are.
        visual: Its geometry, if already read (:func:`robot_visual`).

    Attributes:
        held: Points (world, m) the view keeps in sight (:meth:`look_around`).
        minimum_extent: The smallest width of scene the view shows, m.
        view: The default view's ``(target, eye)`` (world, m) once set (:meth:`look_at`): the
            camera at ``eye`` looks at ``target``, world ``z`` up; meshcat's perspective camera,
            75 deg vertical field of view.
    """

    def __init__(
        self,
        vis: meshcat.Visualizer,
        robot: RobotModel,
        package_dirs: Sequence[Path] = (),
        visual: RobotVisual | None = None,
    ) -> None:
        self.vis = vis
        self.robot = robot
        self.visual = visual if visual is not None else robot_visual(robot, package_dirs)
        self.held: list[FloatArray] = []
        self.minimum_extent = 1.5
        self.view: tuple[FloatArray, FloatArray] | None = None
        self.pin_viz = MeshcatVisualizer(self.visual.model, None, self.visual.visual_model)
        with quiet():
            self.pin_viz.initViewer(viewer=vis)
        self.pin_viz.loadViewerModel(rootNodeName=f"{ROOT}/robot")
        self.cameras: list[tuple[str, Callable[[FloatArray], FloatArray]]] = []
        self.image: tuple[
            Callable[[FloatArray], FloatArray], Callable[[FloatArray], FloatArray]
        ] | (None) = None
        """The camera's image pane (:meth:`add_image`): a state's pixels, and where they go."""
        self.frame: Callable[[FloatArray], np.ndarray] | None = None
        """The camera's rendered frame at a state, shown on the image pane (:meth:`add_image`)."""
        self._pane = ""
        self._animated = False

    # ---------------------------------------------------------------- the static scene
    def add_obstacles(
        self,
        obstacles: Sequence[Circle | ConvexPolygon],
        heights: Sequence[float],
        envelopes: dict[str, float] | None = None,
        name: str = "obstacles",
    ) -> None:
        """The obstacles, and each envelope (``d+``, ``d0``, ``d-``: m) as a loop on the ground.

        An obstacle of height 0 is not drawn, only its envelopes.
        """
        for index, (obstacle, height) in enumerate(zip(obstacles, heights, strict=True)):
            for key, distance in (envelopes or {}).items():
                outline = offset_outline(obstacle, distance)
                ring = np.column_stack([outline, np.full(len(outline), 0.01)])
                self.vis[f"{ROOT}/envelopes/{name}/{key}/{index}"].set_object(
                    _loop(ring, style.ENVELOPE_COLOURS.get(envelope_role(key), style.OTHER))
                )
            if height <= 0.0:
                continue
            node = self.vis[f"{ROOT}/{name}/{index}"]
            material = g.MeshLambertMaterial(color=_OBSTACLE, opacity=0.9)
            if isinstance(obstacle, Circle):
                node.set_object(g.Cylinder(height, obstacle.radius), material)
                node.set_transform(tf.translation_matrix([*obstacle.center, 0.0]) @ _z_up(height))
            else:
                node.set_object(_prism(obstacle.vertices, height), material)

    def add_bodies(self, bodies: Sequence[Solid], name: str = "bodies") -> None:
        """The scene's solids (boxes, spheres, vertical cylinders), where they stand."""
        material = g.MeshLambertMaterial(color=_OBSTACLE, opacity=0.9)
        for index, body in enumerate(bodies):
            kind, sizes = shape_of(body)
            placement = np.asarray(body.placement.homogeneous)
            node = self.vis[f"{ROOT}/{name}/{index}"]
            if body.mesh_file is not None:  # the mesh itself (the links meet its hull)
                node.set_object(_mesh_geometry(body.mesh_file), material)
                node.set_transform(placement @ np.diag([*body.scale, 1.0]))
            elif kind == "box":
                node.set_object(g.Box(list(sizes)), material)
                node.set_transform(placement)
            elif kind == "sphere":
                node.set_object(g.Sphere(sizes[0]), material)
                node.set_transform(placement)
            elif kind == "cylinder":  # meshcat's along y, turned up
                node.set_object(g.Cylinder(sizes[1], sizes[0]), material)
                node.set_transform(placement @ tf.rotation_matrix(math.pi / 2, [1, 0, 0]))

    def add_points(self, points: FloatArray, name: str = "target", plate: bool = True) -> None:
        """Target points (spheres), and the plate they lie on when there are four."""
        for index, point in enumerate(points):
            node = self.vis[f"{ROOT}/{name}/point{index}"]
            node.set_object(g.Sphere(0.03), g.MeshLambertMaterial(color=_POINT))
            node.set_transform(tf.translation_matrix(point))
        if plate and len(points) == 4:
            closed = np.vstack([points, points[:1]])
            self.vis[f"{ROOT}/{name}/outline"].set_object(_loop(closed, _TARGET, 3.0))
            # a stand from the ground to the plate's lowest edge: the target stands on something
            foot = points[:, :2].mean(axis=0)
            top = float(points[:, 2].min())
            if top > 0.05:
                stand = self.vis[f"{ROOT}/{name}/stand"]
                stand.set_object(g.Cylinder(top, 0.02), g.MeshLambertMaterial(color=_TARGET))
                stand.set_transform(tf.translation_matrix([*foot, 0.0]) @ _z_up(top))

    def add_camera(
        self,
        name: str,
        pose: Callable[[FloatArray], FloatArray],
        intrinsics: CameraIntrinsics | None = None,
        depth: float = 0.4,
        x_sign: float = 1.0,
    ) -> None:
        """A camera's frustum, moved with the robot: ``pose(state)`` is ``T_world_camera``.

        Args:
            name: Its node name.
            pose: ``T_world_camera`` (4x4) of a state.
            intrinsics: Its image edges (default: a 60 by 45 degree view).
            depth: Length of the frustum, m.
            x_sign: ``-1`` for the paper's camera, whose ``x`` points left (docs/conventions.md).
        """
        if intrinsics is not None:
            i = intrinsics
            xs = (np.array([0.0, i.width]) - i.cx) / i.fx
            ys = (np.array([0.0, i.height]) - i.cy) / i.fy
        else:
            xs, ys = np.array([-0.577, 0.577]), np.array([-0.414, 0.414])
        corners = [np.array([x_sign * x, y, 1.0]) * depth for x in xs for y in ys]
        corners = [corners[0], corners[1], corners[3], corners[2]]
        segments = []
        for k, corner in enumerate(corners):
            segments += [np.zeros(3), corner, corner, corners[(k + 1) % 4]]
        lines = np.array(segments, dtype=np.float32).T
        self.vis[f"{ROOT}/{name}/frustum"].set_object(
            g.LineSegments(g.PointsGeometry(lines), g.LineBasicMaterial(color=_CAMERA_TRAIL))
        )
        self.cameras.append((name, pose))

    def add_image(
        self,
        project: Callable[[FloatArray], FloatArray],
        desired: FloatArray,
        intrinsics: CameraIntrinsics,
        centre: Sequence[float],
        width: float = 1.6,
        frame: Callable[[FloatArray], np.ndarray] | None = None,
    ) -> None:
        """The camera's image as a pane standing in the scene, at the same time step as the robot.

        The image's border, the desired points (red) and the points the camera sees (blue, moved
        with every state; on the border when out of the image); where the camera renders its
        frames, the frame itself. The pane is upright, facing ``-x`` (the default view's side),
        its centre at ``centre`` (world, m).

        Args:
            project: A state's points in the image, pixels (n x 2).
            desired: The desired points, pixels (n x 2).
            intrinsics: The image's size.
            centre: Where the pane stands.
            width: Its width, m (its height follows the image's).
            frame: The grey image the camera renders at a state (``features: detection``),
                shown on the pane at the step shown and, in an animation, at up to
                :data:`PANE_FRAMES` steps (each until the next); ``None``: the points alone.
        """
        scale = width / intrinsics.width
        height = intrinsics.height * scale
        middle = np.asarray(centre, dtype=float)

        def place(uv: FloatArray) -> FloatArray:
            u = np.clip(uv[:, 0], 0.0, intrinsics.width)
            v = np.clip(uv[:, 1], 0.0, intrinsics.height)
            return np.column_stack((
                np.full(len(u), middle[0]),
                middle[1] - (u - intrinsics.width / 2) * scale,  # image right is world -y here
                middle[2] - (v - intrinsics.height / 2) * scale,
            ))  # fmt: skip

        corners = place(np.array([[0, 0], [intrinsics.width, 0],
                                  [intrinsics.width, intrinsics.height], [0, intrinsics.height],
                                  [0, 0]], dtype=float))  # fmt: skip
        self.vis[f"{ROOT}/image/border"].set_object(_loop(corners, _TARGET, 3.0))
        back = self.vis[f"{ROOT}/image/back"]
        back.set_object(
            g.Box([0.005, width, height]),
            g.MeshLambertMaterial(color=0xFFFFFF, opacity=0.85, transparent=True),
        )
        back.set_transform(tf.translation_matrix(middle + [0.01, 0.0, 0.0]))
        for index, point in enumerate(place(np.asarray(desired, dtype=float))):
            node = self.vis[f"{ROOT}/image/desired{index}"]
            node.set_object(g.Sphere(0.025), g.MeshLambertMaterial(color=_POINT))
            node.set_transform(tf.translation_matrix(point - [0.02, 0.0, 0.0]))
        for index in range(len(desired)):
            self.vis[f"{ROOT}/image/seen{index}"].set_object(
                g.Sphere(0.03), g.MeshLambertMaterial(color=style.BASE)
            )
        self.image = (project, place)
        self.frame = frame
        if frame is not None:  # a quad of the image's size, just in front of the back
            x = middle[0] + 0.005
            y0, y1 = middle[1] + width / 2, middle[1] - width / 2  # image left is world +y
            z0, z1 = middle[2] - height / 2, middle[2] + height / 2
            self._pane = (
                f"v {x} {y0} {z0}\nv {x} {y1} {z0}\nv {x} {y1} {z1}\nv {x} {y0} {z1}\n"
                "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn -1 0 0\n"
                "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n"
            )

    def _show_frame(self, path: str, image: np.ndarray) -> None:
        """``image`` (grey, the camera's size) on the pane, as the object at ``path``."""
        import cv2  # opencv-python-headless: the camera from pixels' own dependency

        scale = PANE_PIXELS / image.shape[1]
        small = cv2.resize(image, (PANE_PIXELS, round(image.shape[0] * scale)),
                           interpolation=cv2.INTER_AREA)  # fmt: skip
        ok, jpeg = cv2.imencode(".jpg", small, [cv2.IMWRITE_JPEG_QUALITY, PANE_QUALITY])
        if not ok:  # pragma: no cover (a grey uint8 image always encodes)
            raise RuntimeError("the camera frame could not be encoded as JPEG")
        texture = g.ImageTexture(image=_JpegImage(jpeg.tobytes()))
        self.vis[path].set_object(g.MeshGeometry(self._pane, "obj"),
                                  g.MeshBasicMaterial(map=texture))  # fmt: skip

    def add_trail(self, name: str, points: FloatArray, color: int = _BASE_TRAIL) -> None:
        """A path as a line (``points``: n x 3, m)."""
        if len(points) >= 2:
            self.vis[f"{ROOT}/trails/{name}"].set_object(_loop(points, color, 2.0))

    def add_pose(self, name: str, pose: FloatArray, scale: float = 0.15) -> None:
        """A fixed frame (a target pose, the desired camera pose) as a triad."""
        node = self.vis[f"{ROOT}/poses/{name}"]
        node.set_object(g.triad(scale))
        node.set_transform(np.asarray(pose))

    def look_at(self, target: Sequence[float], eye: Sequence[float]) -> None:
        """Look from ``eye`` at ``target`` (world, m).

        meshcat's orbit controls turn about the viewer's origin: the scene's root is moved so
        that ``target`` sits there, and the camera is placed at ``eye - target``.
        """
        target_ = np.asarray(target, dtype=float)
        offset = np.asarray(eye, dtype=float) - target_
        self.view = (target_, target_ + offset)
        for node in (ROOT, "/Grid", "/Axes"):  # the ground grid stays under the scene
            self.vis[node].set_transform(tf.translation_matrix(-target_))
        # The camera node is y-up: world (x, y, z) is (x, z, -y) there.
        self.vis["/Cameras/default/rotated/<object>"].set_property(
            "position", [offset[0], offset[2], -offset[1]]
        )

    def look_around(self) -> None:
        """Look at the middle of :attr:`held` from behind and above, holding all of it.

        From :data:`VIEW_DIRECTION`, as near as every point of :attr:`held` fits in
        :data:`VIEW_FILL` of meshcat's view (a perspective of :data:`VIEW_FIELD_DEG` vertical,
        at least :data:`VIEW_ASPECT` wide), and no nearer than shows :attr:`minimum_extent`
        across.
        """
        points = np.array(self.held)
        centre = (points.min(axis=0) + points.max(axis=0)) / 2
        direction = VIEW_DIRECTION / np.linalg.norm(VIEW_DIRECTION)
        half = math.tan(math.radians(VIEW_FIELD_DEG) / 2)
        nearest = self.minimum_extent / (2 * half * VIEW_ASPECT)
        self.look_at(centre, centre + max(nearest, _fit(points, centre, direction)) * direction)

    # ---------------------------------------------------------------- motion
    def _place(self, target: Any, state: FloatArray) -> None:
        self.pin_viz.viewer = target
        self.pin_viz.display(np.asarray(state))
        for name, pose in self.cameras:
            target[f"{ROOT}/{name}"].set_transform(np.asarray(pose(state)))
        if self.image is not None:
            project, place = self.image
            for index, point in enumerate(place(project(state))):
                target[f"{ROOT}/image/seen{index}"].set_transform(
                    tf.translation_matrix(point - [0.04, 0.0, 0.0])
                )

    def display(self, state: FloatArray) -> None:
        """Show one state now (live): the robot, and the camera's frame at it on the pane."""
        try:
            self._place(self.vis, state)
        finally:
            self.pin_viz.viewer = self.vis
        if self.frame is not None and not self._animated:
            self._show_frame(f"{ROOT}/image/frame", self.frame(state))

    def animate(self, states: FloatArray, dt: float) -> Replay:
        """Set the animation of ``states`` (one per ``dt`` s), played in real time.

        At most 30 frames per simulated second and :data:`MAX_FRAMES` in all; the last state is
        always the last frame.
        """
        step = max(1, round(1.0 / (30.0 * dt)), math.ceil(len(states) / (MAX_FRAMES - 1)))
        indices = list(range(0, len(states), step))
        if indices[-1] != len(states) - 1:
            indices.append(len(states) - 1)
        fps = 1.0 / (step * dt)
        animation = Animation(default_framerate=max(1, round(fps)))
        try:
            for frame_index, state_index in enumerate(indices):
                with animation.at_frame(self.vis, frame_index) as frame:
                    self._place(frame, states[state_index])
        finally:
            self.pin_viz.viewer = self.vis
        if self.frame is not None:
            self._animate_frames(animation, states, indices)
        self.display(states[0])
        self.vis.set_animation(animation, play=True, repetitions=1)
        return Replay(animation, indices, fps)

    def _animate_frames(
        self, animation: Animation, states: FloatArray, indices: list[int]
    ) -> None:
        """The camera's frames on the pane: one per shown step, each visible until the next.

        Up to :data:`PANE_FRAMES`, evenly over the animation's frames; the still frame of
        :meth:`display` gives way to them.
        """
        self.vis[f"{ROOT}/image/frame"].delete()
        self._animated = True
        assert self.frame is not None
        count = min(PANE_FRAMES, len(indices))
        starts = sorted({round(j * (len(indices) - 1) / max(count - 1, 1)) for j in range(count)})
        for j, start in enumerate(starts):
            path = f"{ROOT}/image/frames/{j}"
            self._show_frame(path, self.frame(states[indices[start]]))
            self.vis[path].set_property("visible", j == 0)
            with animation.at_frame(self.vis, start) as frame:
                frame[path].set_property("visible", "boolean", True)
                if j > 0:
                    frame[f"{ROOT}/image/frames/{j - 1}"].set_property("visible", "boolean", False)
            if j > 0:  # hidden until its start
                with animation.at_frame(self.vis, 0) as frame:
                    frame[path].set_property("visible", "boolean", False)

    def static_html(self) -> str:
        """The whole scene and its animation as one HTML page (no server needed to open it)."""
        return str(self.vis.static_html())


def _fit(points: FloatArray, target: FloatArray, direction: FloatArray) -> float:
    """The least distance from ``target`` along ``direction`` at which ``points`` fit the view.

    Each point in front of the eye, within :data:`VIEW_FILL` of the half-height and half-width
    of a :data:`VIEW_FIELD_DEG` perspective of aspect :data:`VIEW_ASPECT`, world ``z`` up (by
    bisection: farther, every point moves towards the middle of the view).
    """
    forward = -direction
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    half = math.tan(math.radians(VIEW_FIELD_DEG) / 2)
    rel = points - target

    def fits(distance: float) -> bool:
        depth = rel @ forward + distance
        if np.any(depth <= 0.05):
            return False
        x = np.abs(rel @ right) / (depth * half * VIEW_ASPECT)
        y = np.abs(rel @ up) / (depth * half)
        return bool(np.all(x <= VIEW_FILL) and np.all(y <= VIEW_FILL))

    near, far = 0.0, 1.0
    while not fits(far):
        far *= 2.0
    for _ in range(40):
        middle = (near + far) / 2
        near, far = (near, middle) if fits(middle) else (middle, far)
    return far


class _JpegImage(g.PngImage):  # type: ignore[misc]
    """An image for a texture, as JPEG (meshcat's own class says PNG in its data URL)."""

    def lower(self, object_data: Any) -> dict[str, str]:
        encoded = base64.b64encode(self.data).decode("ascii")
        return {"uuid": self.uuid, "url": f"data:image/jpeg;base64,{encoded}"}


def write_static_html(viewer: SceneViewer, path: Path) -> Path:
    """Write :meth:`SceneViewer.static_html` to ``path``."""
    path.write_text(viewer.static_html(), encoding="utf-8")
    return path


def _mesh_geometry(path: str) -> g.MeshGeometry:
    """A mesh file (STL, OBJ or DAE: what a scene's mesh obstacle may be) as meshcat's."""
    kinds = {".stl": g.StlMeshGeometry, ".obj": g.ObjMeshGeometry, ".dae": g.DaeMeshGeometry}
    mesh: g.MeshGeometry = kinds[Path(path).suffix.lower()].from_file(path)
    return mesh
