"""A run's 3-D viewer: the meshcat scene of a paper scenario or of any robot, live or as HTML."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from servoqp._validation import FloatArray
from servoqp.sim.kinematic import RobotScenario
from servoqp.sim.scenario import Scenario
from servoqp.tasks import CameraPointsTask, FrameTask, ObstacleDistanceTask, StackedTask, Task
from servoqp.viz.meshcat_scene import SceneViewer, open_visualizer, robot_visual

VIEWER_FILE = "viewer.html"
"""The name of the HTML viewer in a run's output directory."""

LIVE_PERIOD = 0.1
"""Simulated seconds between two live updates of the viewer."""


def _look_around(viewer: SceneViewer, points: FloatArray, minimum: float = 1.5) -> None:
    """Look at the middle of ``points`` from behind and above, far enough to see them all."""
    low, high = points.min(axis=0), points.max(axis=0)
    centre = (low + high) / 2
    extent = max(minimum, float(np.linalg.norm(high - low)))
    viewer.look_at(centre, centre + extent * np.array([-0.12, -0.5, 0.33]))


def _leaf_tasks(tasks: list[Task]) -> list[Task]:
    found: list[Task] = []
    for task in tasks:
        found.append(task)
        if isinstance(task, StackedTask):
            found.extend(_leaf_tasks(task.tasks))
        for attribute in ("task_a", "task_b"):
            inner = getattr(task, attribute, None)
            if isinstance(inner, Task):
                found.extend(_leaf_tasks([inner]))
    return found


def _frame_pose(robot: Any, frame: str) -> Callable[[FloatArray], FloatArray]:
    def pose(q: FloatArray) -> FloatArray:
        return np.asarray(robot.frame_pose(q, frame))

    return pose


def paper_viewer(
    vis: Any, scenario: Scenario, envelopes: dict[str, float], states: FloatArray | None = None
) -> SceneViewer:
    """The scene of a paper scenario: robot, obstacles and envelopes, target, camera, trails."""
    robot, scene = scenario.robot, scenario.scene
    viewer = SceneViewer(vis, robot)
    viewer.add_obstacles(scene.obstacles, scene.obstacle_heights, envelopes)
    viewer.add_points(scene.target.points)
    viewer.add_camera("camera", robot.camera_pose, scenario.sensors.camera.intrinsics, x_sign=-1.0)
    viewer.add_pose("desired_camera", scene.desired_camera_pose())
    start = robot.camera_pose(scenario.q0)[:3, 3]
    spots = [start, np.array([scenario.q0[0], scenario.q0[1], 0.0]), *scene.target.points]
    if states is not None and len(states):
        base = np.column_stack([states[:, 0], states[:, 1], np.full(len(states), 0.05)])
        viewer.add_trail("base", base)
        sampled = states[:: max(1, len(states) // 600)]
        camera = np.array([robot.camera_pose(q)[:3, 3] for q in sampled])
        viewer.add_trail("camera", camera, color=0xDD8452)
        spots.extend([base.min(axis=0), base.max(axis=0)])
    _look_around(viewer, np.array(spots))
    return viewer


def robot_viewer(
    vis: Any, scenario: RobotScenario, states: FloatArray | None = None
) -> SceneViewer:
    """The scene of any robot: the robot, obstacles, camera tasks' points, frame targets."""
    robot = scenario.robot
    viewer = SceneViewer(vis, robot, scenario.package_dirs)
    viewer.add_obstacles(scenario.obstacles, scenario.obstacle_heights)
    spots = [robot.frame_pose(scenario.q0, robot.model.frames[1].name)[:3, 3]]
    tracked: str | None = None
    for index, task in enumerate(_leaf_tasks(scenario.controller.tasks)):
        if isinstance(task, CameraPointsTask):
            frame = task.frame
            viewer.add_points(task.points, name=f"points{index}")
            viewer.add_camera(f"camera{index}", _frame_pose(robot, frame))
            viewer.add_pose(f"desired{index}", task.desired_pose.homogeneous)
            spots.extend(task.points)
            tracked = tracked or frame
        elif isinstance(task, ObstacleDistanceTask):
            viewer.add_obstacles([task.obstacle], [0.0], {"d0": task.d0}, name=f"keep{index}")
        elif isinstance(task, FrameTask) and task.target is not None:
            viewer.add_pose(f"target{index}", task.target.homogeneous)
            spots.append(task.target.translation)
            tracked = tracked or task.frame
    if states is not None and tracked is not None:
        sampled = states[:: max(1, len(states) // 600)]
        path = np.array([robot.frame_pose(q, tracked)[:3, 3] for q in sampled])
        viewer.add_trail(tracked, path, color=0xDD8452)
        spots.extend(path)
    _look_around(viewer, np.array(spots), minimum=1.2)
    return viewer


def scene_viewer(
    vis: Any,
    scenario: Scenario | RobotScenario,
    states: FloatArray | None = None,
    envelopes: dict[str, float] | None = None,
) -> SceneViewer:
    """The viewer of either kind of scenario."""
    if isinstance(scenario, RobotScenario):
        return robot_viewer(vis, scenario, states)
    return paper_viewer(vis, scenario, envelopes or {}, states)


def check_viewer(scenario: Scenario | RobotScenario) -> None:
    """Read the robot's visual geometry now, so that a missing mesh stops a run before it starts.

    Raises:
        RobotDescriptionError: naming the URDF and what could not be read.
    """
    packages = scenario.package_dirs if isinstance(scenario, RobotScenario) else ()
    robot_visual(scenario.robot, packages)


def write_viewer_html(
    scenario: Scenario | RobotScenario,
    states: FloatArray,
    dt: float,
    path: Path,
    envelopes: dict[str, float] | None = None,
) -> Path:
    """Write the run's animation as one self-contained HTML file.

    A meshcat server is started for the time it takes, and stopped.
    """
    vis = open_visualizer()
    try:
        viewer = scene_viewer(vis, scenario, states, envelopes)
        viewer.animate(states, dt)
        path.write_text(viewer.static_html(), encoding="utf-8")
    finally:
        _stop(vis)
    return path


def _stop(vis: Any) -> None:
    process = getattr(vis.window, "server_proc", None)
    if process is not None:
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
        scenario: Scenario | RobotScenario,
        envelopes: dict[str, float] | None = None,
        zmq_url: str | None = None,
        realtime: bool = False,
    ) -> None:
        self.realtime = realtime
        self._start: float | None = None
        self.vis = open_visualizer(zmq_url)
        self.scenario = scenario
        self.viewer = scene_viewer(self.vis, scenario, None, envelopes)
        self.envelopes = envelopes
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
        self.viewer = scene_viewer(self.vis, self.scenario, states, self.envelopes)
        self.viewer.animate(states, dt)

    def close(self) -> None:
        """Stop the server this viewer started."""
        _stop(self.vis)
