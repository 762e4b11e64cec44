"""Robot models: any URDF (:class:`RobotModel`) and the paper's robot (:class:`MobileManipulator`).

Both implement :class:`Kinematics`: frame placements and Jacobians over the inputs, postures,
limits. The paper's robot adds the planar configuration, the unicycle input map and eq. (1).
"""

from servoqp.robot.description import (
    DEFAULT_PLANAR_CONFIG,
    DESCRIPTION_DIR,
    PlanarConfig,
    load_planar_config,
)
from servoqp.robot.kinematics import REFERENCE_FRAMES, Kinematics, PositionLimits
from servoqp.robot.mobile_manipulator import (
    INPUT_NAMES,
    STATE_NAMES,
    JointLimits,
    MobileManipulator,
    PaperParameters,
    load_robot,
)
from servoqp.robot.model import AddedFrame, EqualLimitsWarning, RobotModel
from servoqp.robot.unicycle import UNICYCLE_INPUT_MAP, Wheels, integrate_unicycle

__all__ = [
    "DEFAULT_PLANAR_CONFIG",
    "DESCRIPTION_DIR",
    "INPUT_NAMES",
    "REFERENCE_FRAMES",
    "STATE_NAMES",
    "UNICYCLE_INPUT_MAP",
    "AddedFrame",
    "EqualLimitsWarning",
    "JointLimits",
    "Kinematics",
    "MobileManipulator",
    "PaperParameters",
    "PlanarConfig",
    "PositionLimits",
    "RobotModel",
    "Wheels",
    "integrate_unicycle",
    "load_planar_config",
    "load_robot",
]
