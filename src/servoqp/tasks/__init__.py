"""Tasks: an error, its Jacobian over the robot's inputs, a gain, a weight, a priority.

Importing this package registers every task type in :data:`TASKS`.
"""

from servoqp.tasks.base import ControlContext, Task, TaskRows, TaskValue
from servoqp.tasks.camera_points import CameraPointsTask
from servoqp.tasks.composite import BlendedTask, StackedTask
from servoqp.tasks.damping import DampingTask
from servoqp.tasks.detour import DetourTask
from servoqp.tasks.distance import DistanceTask
from servoqp.tasks.frame import FrameTask
from servoqp.tasks.gradient import GradientTask
from servoqp.tasks.joint import JointTask
from servoqp.tasks.obstacle_distance import ObstacleDistanceTask
from servoqp.tasks.pan import PanCentringTask
from servoqp.tasks.posture import PostureTask
from servoqp.tasks.registry import TASKS, Registry
from servoqp.tasks.visual import VisualPointsTask

__all__ = [
    "TASKS",
    "BlendedTask",
    "CameraPointsTask",
    "ControlContext",
    "DampingTask",
    "DetourTask",
    "DistanceTask",
    "FrameTask",
    "GradientTask",
    "JointTask",
    "ObstacleDistanceTask",
    "PanCentringTask",
    "PostureTask",
    "Registry",
    "StackedTask",
    "Task",
    "TaskRows",
    "TaskValue",
    "VisualPointsTask",
]
