"""Shared fixtures: the bundled robot, its paper shape, and seeded random configurations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from servoqp import PaperShape, RobotModel, load_robot

PAPER = PaperShape(load_robot())
"""The paper's robot read as its shape (one per session: the model caches its kinematics)."""


@pytest.fixture(scope="session")
def robot() -> RobotModel:
    return PAPER.robot


@pytest.fixture(scope="session")
def shape() -> PaperShape:
    return PAPER


def at(x: float, y: float, theta: float, q1: float, q5: float) -> np.ndarray:
    """The paper robot's configuration at the paper's coordinates ``[x, y, theta, q1, q5]``."""
    return PAPER.configuration([x, y, theta, q1, q5])


def random_coordinates(rng: np.random.Generator, count: int, position: float = 10.0) -> np.ndarray:
    """The paper's coordinates [x, y, theta, q1, q5] over wide ranges (eq. (1) holds at any
    angle); ``x`` and ``y`` within ``position`` m of the origin."""
    low = [-position, -position, -math.pi, -math.pi, -math.pi]
    high = [position, position, math.pi, 2 * math.pi, math.pi]
    return rng.uniform(low, high, size=(count, 5))


def random_states(rng: np.random.Generator, count: int, position: float = 10.0) -> np.ndarray:
    """Configurations of the paper's robot at :func:`random_coordinates` (``count x 6``)."""
    return np.array([PAPER.configuration(c) for c in random_coordinates(rng, count, position)])


def random_inputs(rng: np.random.Generator, count: int) -> np.ndarray:
    """Inputs [v, omega, q1dot, q5dot] within the paper's bounds."""
    return rng.uniform([-0.9, -1.0, -1.4, -2.0], [0.9, 1.0, 1.4, 2.0], size=(count, 4))


def moved(q: np.ndarray, delta) -> np.ndarray:
    """The paper robot's configuration ``q`` moved by ``delta`` in the paper's coordinates."""
    return PAPER.configuration(PAPER.state(q) + np.asarray(delta, dtype=float))
