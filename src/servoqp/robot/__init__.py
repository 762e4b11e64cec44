"""Robot models: any URDF read by Pinocchio (:class:`RobotModel`), the paper's among them.

:class:`CollisionGeometry` holds a robot's collision geometry and the distances of its links to
obstacles and to each other.

:func:`load_robot` reads the paper's robot from its bundled description; :class:`PaperShape`
reads the geometry of eq. (1) off any robot of that shape, for the paper's closed-form laws.
"""

from servoqp.robot.bundled import load_robot
from servoqp.robot.collision import CollisionGeometry, Proximities, Solid, solid_obstacles
from servoqp.robot.description import (
    DEFAULT_PLANAR_CONFIG,
    DESCRIPTION_DIR,
    PlanarConfig,
    load_planar_config,
)
from servoqp.robot.kinematics import REFERENCE_FRAMES, Kinematics, PositionLimits
from servoqp.robot.model import AddedFrame, EqualLimitsWarning, FootprintWarning, RobotModel
from servoqp.robot.paper_shape import (
    PAPER_COORDINATES,
    JointLimits,
    PaperParameters,
    PaperShape,
    ShapeFrames,
)
from servoqp.robot.unicycle import UNICYCLE_INPUT_MAP, Wheels, integrate_unicycle

__all__ = [
    "DEFAULT_PLANAR_CONFIG",
    "DESCRIPTION_DIR",
    "PAPER_COORDINATES",
    "REFERENCE_FRAMES",
    "UNICYCLE_INPUT_MAP",
    "AddedFrame",
    "CollisionGeometry",
    "EqualLimitsWarning",
    "FootprintWarning",
    "JointLimits",
    "Kinematics",
    "PaperParameters",
    "PaperShape",
    "PlanarConfig",
    "PositionLimits",
    "Proximities",
    "RobotModel",
    "ShapeFrames",
    "Solid",
    "Wheels",
    "integrate_unicycle",
    "load_planar_config",
    "load_robot",
    "solid_obstacles",
]
