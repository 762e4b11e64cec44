"""Constraints: bounds on the inputs and inequality rows, as functions of the control context.

Every constraint implements ``bounds(context) -> Bounds | None`` or
``inequality(context) -> Inequality | None``; a constraint with nothing to say this step
returns ``None``. Importing this package registers every constraint type in
:data:`CONSTRAINTS`, by the name scenario files use.
"""

from servoqp.constraints.collision import CollisionDamper
from servoqp.constraints.field_of_view import FieldOfView
from servoqp.constraints.limits import (
    AccelerationBounds,
    JointPositionLimits,
    VelocityBounds,
    combine_bounds,
)
from servoqp.constraints.obstacle import ObstacleDamper
from servoqp.tasks.registry import CONSTRAINTS

__all__ = [
    "CONSTRAINTS",
    "AccelerationBounds",
    "CollisionDamper",
    "FieldOfView",
    "JointPositionLimits",
    "ObstacleDamper",
    "VelocityBounds",
    "combine_bounds",
]
