"""Shared fixtures: the bundled robot and seeded random states."""

from __future__ import annotations

import math

import numpy as np
import pytest

from servoqp import MobileManipulator, load_robot


@pytest.fixture(scope="session")
def robot() -> MobileManipulator:
    return load_robot()


def random_states(rng: np.random.Generator, count: int, position: float = 10.0) -> np.ndarray:
    """States [x, y, theta, q1, q5] over wide ranges (eq. (1) holds at any angle).

    ``x`` and ``y`` within ``position`` m of the origin.
    """
    low = [-position, -position, -math.pi, -math.pi, -math.pi]
    high = [position, position, math.pi, 2 * math.pi, math.pi]
    return rng.uniform(low, high, size=(count, 5))


def random_inputs(rng: np.random.Generator, count: int) -> np.ndarray:
    """Inputs [v, omega, q1dot, q5dot] within the paper's bounds."""
    return rng.uniform([-0.9, -1.0, -1.4, -2.0], [0.9, 1.0, 1.4, 2.0], size=(count, 4))
