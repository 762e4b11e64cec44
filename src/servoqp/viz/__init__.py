"""servoqp.viz."""
