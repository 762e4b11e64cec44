"""``python -m servoqp``: the command line."""

from servoqp.cli import main

main()
