"""servoqp.sim."""
