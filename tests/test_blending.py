"""mu(d): the cubic blending of (9) and (14), with a continuous derivative."""

from __future__ import annotations

import math

import numpy as np
import pytest

from servoqp.blending import Smoothstep
from servoqp.exceptions import ConfigError


def test_values_at_the_envelopes_and_beyond():
    mu = Smoothstep(d_start=0.7, d_end=0.6)
    assert mu(0.8) == 0.0
    assert mu(0.7) == 0.0
    assert mu(0.65) == pytest.approx(0.5)
    assert mu(0.6) == 1.0
    assert mu(0.1) == 1.0
    assert mu(math.inf) == 0.0
    assert mu.derivative(math.inf) == 0.0


def test_derivative_against_finite_differences_and_continuity():
    mu = Smoothstep(d_start=5.0, d_end=2.0)
    for d in np.linspace(1.5, 5.5, 81):
        fd = (mu(d + 1e-6) - mu(d - 1e-6)) / 2e-6
        assert mu.derivative(d) == pytest.approx(fd, abs=1e-6)
    # mu' vanishes at both ends, so J_mu = mu' J_d is continuous (sec. 5).
    assert mu.derivative(5.0) == 0.0
    assert mu.derivative(2.0) == 0.0
    grid = np.linspace(1.0, 6.0, 5001)
    values = np.array([mu(d) for d in grid])
    assert np.all(np.diff(values) <= 0.0)  # rises as d decreases
    assert np.max(np.abs(np.diff(values))) < 0.002


def test_the_envelopes_must_be_ordered():
    with pytest.raises(ConfigError, match="must be smaller than the first"):
        Smoothstep(d_start=0.6, d_end=0.7)
