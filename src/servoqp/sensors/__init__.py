"""Sensors: the pinhole camera and its interaction matrices, the 2-D laser range finder.

The laser is the paper robot's, on its base, or one on a frame of any robot
(:class:`MountedLaser`).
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
from servoqp.sensors.visual import (
    REDUCED_COLUMNS,
    InteractionMode,
    InteractionModel,
    interaction_matrix,
    reduced_interaction_matrix,
)

__all__ = [
    "REDUCED_COLUMNS",
    "Camera",
    "CameraIntrinsics",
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
    "camera_looking_at",
    "desired_camera_pose",
    "interaction_matrix",
    "reduced_interaction_matrix",
]
