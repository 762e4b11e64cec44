"""A run's 3-D viewer: the meshcat scene of any scenario, live or as HTML."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from servoqp._validation import FloatArray
from servoqp.sensors.laser import Circle
from servoqp.sim.scenario import Scenario, marker_renderer
from servoqp.tasks import (
    BlendedTask,
    CameraPointsTask,
    FrameTask,
    ObstacleDistanceTask,
    StackedTask,
    Task,
)
from servoqp.viz import style
from servoqp.viz.meshcat_scene import RobotVisual, SceneViewer, open_visualizer, robot_visual

VIEWER_FILE = "viewer.html"
"""The name of the HTML viewer in a run's output directory."""

LIVE_PERIOD = 0.1
"""Simulated seconds between two live updates of the viewer."""


def _leaf_tasks(tasks: list[Task]) -> list[Task]:
    """The tasks and every task they are made of (stacks, blends)."""
    found: list[Task] = []
    for task in tasks:
        found.append(task)
        if isinstance(task, StackedTask):
            found.extend(_leaf_tasks(task.tasks))
        elif isinstance(task, BlendedTask):
            found.extend(_leaf_tasks([task.task_a, task.task_b]))
    return found


def _frame_pose(robot: Any, frame: str) -> Callable[[FloatArray], FloatArray]:
    def pose(q: FloatArray) -> FloatArray:
        return np.asarray(robot.frame_pose(q, frame))

    return pose


def _tracked_frame(scenario: Scenario) -> str | None:
    """The frame whose trail is drawn: the camera's, or the first camera or frame task's."""
    if scenario.sensors.camera is not None:
        return scenario.sensors.camera.frame
    for task in _leaf_tasks(list(getattr(scenario.controller, "tasks", []))):
        if isinstance(task, CameraPointsTask | FrameTask):
            return task.frame
    return None


def _fixed_scene(
    vis: Any, scenario: Scenario, envelopes: dict[str, float], visual: RobotVisual | None
) -> tuple[SceneViewer, list[FloatArray]]:
    """The scene's fixed objects, and the points the view must hold.

    The robot; the obstacles with the law's envelopes; the target, the camera and its desired
    pose when the robot carries the scene's camera; each camera task's points, frustum and
    desired pose, each frame target and each kept distance of a task stack.
    """
    robot, scene = scenario.robot, scenario.scene
    viewer = SceneViewer(vis, robot, scenario.package_dirs, visual=visual)
    viewer.add_obstacles(scene.obstacles, scene.obstacle_heights, envelopes)
    viewer.add_bodies(scene.bodies)
    spots = _obstacle_corners(scene, max(envelopes.values(), default=0.0))
    base = robot.base_pose(scenario.q0)
    spots += _joint_origins(robot, [scenario.q0])
    if base is not None:
        spots.append(np.array([base[0], base[1], 0.0]))
    camera = scenario.sensors.camera
    if camera is not None and scene.target is not None:
        viewer.add_points(scene.target.points)
        viewer.add_camera("camera", camera.pose, camera.intrinsics, x_sign=-1.0)  # paper axes
        viewer.add_pose("desired_camera", scene.desired_camera_pose())
        spots += [robot.frame_pose(scenario.q0, camera.frame)[:3, 3], *scene.target.points]
        if scenario.interaction is not None:
            intrinsics = camera.intrinsics
            points = scene.target.points

            def project(state: FloatArray) -> FloatArray:
                seen = camera.camera.project(camera.pose(state), points).s
                return np.asarray(intrinsics.to_pixels(seen))

            # above the target, upright, facing the default view
            top = points.mean(axis=0) + [0.0, 0.0, points[:, 2].max() - points[:, 2].mean() + 0.9]
            viewer.add_image(project, intrinsics.to_pixels(scenario.interaction.s_star),
                             intrinsics, top, frame=_camera_frame(scenario))  # fmt: skip
            spots += [top + [0.0, y, z] for y in (-0.8, 0.8) for z in (-0.6, 0.6)]  # its corners
    for index, task in enumerate(_leaf_tasks(list(getattr(scenario.controller, "tasks", [])))):
        if isinstance(task, CameraPointsTask):
            viewer.add_points(task.points, name=f"points{index}")
            viewer.add_camera(f"camera{index}", _frame_pose(robot, task.frame))
            viewer.add_pose(f"desired{index}", task.desired_pose.homogeneous)
            spots.extend(task.points)
        elif isinstance(task, ObstacleDistanceTask):
            viewer.add_obstacles([task.obstacle], [0.0], {"d0": task.d0}, name=f"keep{index}")
        elif isinstance(task, FrameTask) and task.target is not None:
            viewer.add_pose(f"target{index}", task.target.homogeneous)
            spots.append(task.target.translation)
    return viewer, spots


ROBOT_PAD = 0.2
"""How far the default view keeps round each of the robot's joints, m (its links' size)."""
HELD_SAMPLES = 50
"""Points of each trail the default view keeps in sight."""


def _joint_origins(robot: Any, states: Sequence[FloatArray] | FloatArray) -> list[FloatArray]:
    """Where the robot's root and each joint are at each of ``states`` (world, m): its reach.

    Each padded by :data:`ROBOT_PAD` along the axes, for the links' own size.
    """
    import pinocchio as pin

    frames = robot.model.frames
    names = [frames[1].name] + [f.name for f in frames if f.type == pin.FrameType.JOINT]
    pads = ROBOT_PAD * np.vstack([np.eye(3), -np.eye(3)])
    return [robot.frame_pose(q, name)[:3, 3] + pad for q in states for name in names
            for pad in pads]  # fmt: skip


def _obstacle_corners(scene: Any, reach: float) -> list[FloatArray]:
    """The corners of each obstacle's box with its widest envelope, at its foot and its top."""
    corners: list[FloatArray] = []
    for obstacle, height in zip(scene.obstacles, scene.obstacle_heights, strict=True):
        if isinstance(obstacle, Circle):
            low = obstacle.center - obstacle.radius - reach
            high = obstacle.center + obstacle.radius + reach
        else:
            low = obstacle.vertices.min(axis=0) - reach
            high = obstacle.vertices.max(axis=0) + reach
        corners += [np.array([x, y, z]) for x in (low[0], high[0]) for y in (low[1], high[1])
                    for z in (0.0, max(height, 0.0))]  # fmt: skip
    for body in scene.bodies:  # each solid's bounding sphere's box
        shape = body.shape
        shape.computeLocalAABB()
        centre = body.placement.act(np.asarray(shape.aabb_center, dtype=np.float64))
        size = float(shape.aabb_radius) + reach
        corners += [centre + size * np.array(signs) for signs in
                    ((-1, -1, -1), (1, 1, 1))]  # fmt: skip
    return corners


def _camera_frame(scenario: Scenario) -> Callable[[FloatArray], np.ndarray] | None:
    """The frame the camera renders at a state, where it works from pixels; else ``None``."""
    camera, config = scenario.sensors.camera, scenario.config.sensors.camera
    target = scenario.scene.target
    if camera is None or config is None or config.features != "detection" or target is None:
        return None
    renderer = marker_renderer(scenario.config, camera.camera, target.points, scenario.scene)

    def frame(state: FloatArray) -> np.ndarray:
        return renderer.render(camera.pose(state))

    return frame


def _trails(viewer: SceneViewer, scenario: Scenario, states: FloatArray) -> list[FloatArray]:
    """Draw a run's trails (a planar base's, the tracked frame's); what the view must hold."""
    sampled = states[:: max(1, len(states) // 600)]
    held: list[FloatArray] = []
    robot = scenario.robot
    held += _joint_origins(robot, states[:: max(1, len(states) // 10)])
    if robot.base_pose(states[0]) is not None:
        poses = np.array([robot.base_pose(q)[:2] for q in states])
        base = np.column_stack([poses, np.full(len(states), 0.05)])
        viewer.add_trail("base", base)
        held += list(base[:: max(1, len(base) // HELD_SAMPLES)]) + [base[-1]]
    frame = _tracked_frame(scenario)
    if frame is not None:
        path = np.array([robot.frame_pose(q, frame)[:3, 3] for q in sampled])
        viewer.add_trail(frame, path, color=style.CAMERA)
        held += list(path[:: max(1, len(path) // HELD_SAMPLES)]) + [path[-1]]
    return held


def scene_viewer(
    vis: Any,
    scenario: Scenario,
    states: FloatArray | None = None,
    envelopes: dict[str, float] | None = None,
    visual: RobotVisual | None = None,
) -> SceneViewer:
    """A scenario's scene (:func:`_fixed_scene`), with the trails of ``states`` if given.

    ``visual`` is the robot's geometry when it has been read already.
    """
    viewer, spots = _fixed_scene(vis, scenario, envelopes or {}, visual)
    viewer.held.extend(spots)
    viewer.minimum_extent = 1.5 if scenario.scene.target is not None else 1.2
    if states is not None and len(states):
        add_run(viewer, scenario, states)
    else:
        viewer.look_around()
    return viewer


def add_run(viewer: SceneViewer, scenario: Scenario, states: FloatArray) -> None:
    """A run's trails, and a view that holds them too."""
    viewer.held.extend(_trails(viewer, scenario, states))
    viewer.look_around()


def check_viewer(scenario: Scenario) -> RobotVisual:
    """Read the robot's visual geometry now, so that a missing mesh stops a run before it starts.

    Returns:
        The geometry, for the viewer to use (its meshes are read once).

    Raises:
        RobotDescriptionError: naming the URDF and what could not be read.
    """
    return robot_visual(scenario.robot, scenario.package_dirs)


def write_viewer_html(
    scenario: Scenario,
    states: FloatArray,
    dt: float,
    path: Path,
    envelopes: dict[str, float] | None = None,
    visual: RobotVisual | None = None,
) -> Path:
    """Write the run's animation as one self-contained HTML file.

    A meshcat server is started for the time it takes, and stopped.
    """
    vis = open_visualizer()
    try:
        viewer = scene_viewer(vis, scenario, states, envelopes, visual)
        viewer.animate(states, dt)
        path.write_text(viewer.static_html(), encoding="utf-8")
    finally:
        stop_server(vis)
    return path


def stop_server(vis: Any) -> None:
    """Stop the meshcat server ``vis`` started (none if it joined an existing one)."""
    process = getattr(vis.window, "server_proc", None)
    if process is not None and process.poll() is None:
        process.kill()
        process.wait()


class LiveViewer:
    """A meshcat viewer that follows a run as it is computed (``observer`` of a simulator).

    Args:
        scenario: The scenario being run.
        envelopes: Its envelopes (paper scenarios).
        zmq_url: An existing meshcat server (default: start one).
        realtime: Hold the run back to the wall clock (1 simulated second per second), so that
            it can be watched as it happens; otherwise it goes as fast as it is computed.
    """

    def __init__(
        self,
        scenario: Scenario,
        envelopes: dict[str, float] | None = None,
        zmq_url: str | None = None,
        realtime: bool = False,
    ) -> None:
        self.realtime = realtime
        self._start: float | None = None
        self.vis = open_visualizer(zmq_url)
        self.scenario = scenario
        self.viewer = scene_viewer(self.vis, scenario, None, envelopes)
        self.viewer.display(scenario.q0)
        self._next = 0.0

    @property
    def url(self) -> str:
        """Where a browser shows the scene."""
        return str(self.vis.url())

    def __call__(self, t: float, q: FloatArray) -> None:
        """Show ``q`` every :data:`LIVE_PERIOD` simulated seconds (in real time if asked)."""
        if t + 1e-9 < self._next:
            return
        if self.realtime:
            now = time.perf_counter()
            if self._start is None:
                self._start = now - t
            ahead = t - (now - self._start)
            if ahead > 0.0:
                time.sleep(ahead)
        self.viewer.display(q)
        self._next = t + LIVE_PERIOD

    def replay(self, states: FloatArray, dt: float) -> None:
        """Once the run is over: the trails and the whole animation, to replay in the browser."""
        add_run(self.viewer, self.scenario, states)
        self.viewer.animate(states, dt)

    def close(self) -> None:
        """Stop the server this viewer started."""
        stop_server(self.vis)
