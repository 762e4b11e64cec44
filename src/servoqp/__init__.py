"""servoqp: sensor-based, QP-based whole-body control of robots.

Reproduces "Two multi-sensor-based control strategies for driving a robot amidst obstacles"
and generalises it: the robot comes from a URDF loaded in Pinocchio, the sensors (camera, 2-D
laser range finder) are simulated, and the tasks are solved as QPs.
"""

from servoqp.exceptions import ServoqpError, ServoqpWarning
from servoqp.robot import PaperShape, RobotModel, load_robot

__version__ = "0.1.0"

__all__ = [
    "PaperShape",
    "RobotModel",
    "ServoqpError",
    "ServoqpWarning",
    "__version__",
    "load_robot",
]
