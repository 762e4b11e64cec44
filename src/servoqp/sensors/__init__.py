"""Sensors: the pinhole camera and its interaction matrices, the 2-D laser range finder.

The camera and the laser sit on frames of any robot (:class:`CameraSensor`,
:class:`MountedLaser`); :class:`SensorSuite` is what a robot senses at each step, with the
faults of real sensors.
"""

from servoqp.sensors.camera import (
    Camera,
    CameraIntrinsics,
    PointTarget,
    Projection,
    camera_looking_at,
    desired_camera_pose,
)
from servoqp.sensors.laser import (
    Circle,
    ConvexPolygon,
    LaserScan,
    LaserScanner,
    NoObstacle,
    Obstacle,
    ObstacleExtractor,
    ObstacleMeasurement,
    ObstacleReading,
)
from servoqp.sensors.mounted import MountedLaser
from servoqp.sensors.suite import FAULTS, CameraSensor, SensorSuite
from servoqp.sensors.visual import (
    REDUCED_COLUMNS,
    InteractionMode,
    InteractionModel,
    interaction_matrix,
    reduced_interaction_matrix,
)

__all__ = [
    "FAULTS",
    "REDUCED_COLUMNS",
    "Camera",
    "CameraIntrinsics",
    "CameraSensor",
    "Circle",
    "ConvexPolygon",
    "InteractionMode",
    "InteractionModel",
    "LaserScan",
    "LaserScanner",
    "MountedLaser",
    "NoObstacle",
    "Obstacle",
    "ObstacleExtractor",
    "ObstacleMeasurement",
    "ObstacleReading",
    "PointTarget",
    "Projection",
    "SensorSuite",
    "camera_looking_at",
    "desired_camera_pose",
    "interaction_matrix",
    "reduced_interaction_matrix",
]
