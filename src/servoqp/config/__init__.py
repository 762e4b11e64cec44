"""servoqp.config."""
