"""servoqp.controllers."""
