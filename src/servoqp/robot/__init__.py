"""Robot models: URDF loading, the planar configuration, the unicycle input map, Jacobians."""

from servoqp.robot.description import (
    DEFAULT_PLANAR_CONFIG,
    DESCRIPTION_DIR,
    PlanarConfig,
    load_planar_config,
)
from servoqp.robot.mobile_manipulator import (
    INPUT_NAMES,
    STATE_NAMES,
    JointLimits,
    MobileManipulator,
    PaperParameters,
    load_robot,
)
from servoqp.robot.unicycle import UNICYCLE_INPUT_MAP, integrate_unicycle

__all__ = [
    "DEFAULT_PLANAR_CONFIG",
    "DESCRIPTION_DIR",
    "INPUT_NAMES",
    "STATE_NAMES",
    "UNICYCLE_INPUT_MAP",
    "JointLimits",
    "MobileManipulator",
    "PaperParameters",
    "PlanarConfig",
    "integrate_unicycle",
    "load_planar_config",
    "load_robot",
]
