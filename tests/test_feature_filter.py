"""The image features' low-pass (``sensors.camera.feature_filter_hz``): its response is that of
two exponential smoothings in series, exactly; on the camera it takes the pixels' noise down by
the factor it should; and it leaves a run without it unchanged."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
import yaml

from servoqp.config.loader import scenario_from_mapping
from servoqp.exceptions import ConfigError
from servoqp.sensors.measurements import FeatureFilter
from servoqp.sim.scenario import build_scenario

from paper_runs import CONFIGS


def test_the_step_response_is_that_of_two_smoothings_in_series():
    """After ``n`` steps of ``dt`` on a unit step: ``1 - b^n - n a b^n``, ``a = 1 - b``,
    ``b = exp(-dt / tau)``, ``tau = 1 / (2 pi f)``."""
    f, dt = 1.0, 0.01
    flt = FeatureFilter(f)
    assert flt.tau == pytest.approx(1.0 / (2.0 * math.pi))
    assert np.array_equal(flt.update(np.zeros(8), 0.0), np.zeros(8))  # starts at the first
    b = math.exp(-dt / flt.tau)
    a = 1.0 - b
    for n in range(1, 400):
        y = flt.update(np.ones(8), n * dt)
        np.testing.assert_allclose(y, 1.0 - b**n - n * a * b**n, rtol=0, atol=1e-14)
    # the delay at low frequency: a ramp is followed 2 dt b / a behind (each stage's), which
    # is 2 tau = 1 / (pi f) but for a step: 0.308 s at 1 Hz and 100 Hz
    flt.reset()
    times = np.arange(0.0, 20.0, dt)
    out = np.array([flt.update(np.array([t]), t)[0] for t in times])
    assert times[-1] - out[-1] == pytest.approx(2.0 * dt * b / a, rel=1e-9)
    assert 2.0 * dt * b / a == pytest.approx(1.0 / (math.pi * f) - dt, abs=2e-4)


def test_a_gap_of_lost_frames_counts_as_time():
    """After a gap, the filter's gain is that of the time since its last update."""
    flt = FeatureFilter(1.0)
    flt.update(np.zeros(2), 0.0)
    y = flt.update(np.ones(2), 5.0)  # 5 s later: 31 time constants
    np.testing.assert_allclose(y, 1.0, atol=1e-12)


@pytest.mark.parametrize("cutoff", [0.0, -1.0, math.inf, math.nan])
def test_a_cutoff_must_be_positive_and_finite(cutoff):
    with pytest.raises(ConfigError, match="cut-off must be > 0 Hz"):
        FeatureFilter(cutoff)


def _method2(**camera):
    data = yaml.safe_load((CONFIGS / "paper_method2.yaml").read_text())
    data["simulation"]["image_noise_px"] = 0.5
    data["simulation"]["duration"] = 30.0
    if camera:
        data["sensors"]["camera"] = camera
    return build_scenario(scenario_from_mapping(copy.deepcopy(data), "noisy.yaml"), CONFIGS)


def test_on_the_camera_the_noise_falls_by_the_filter_s_gain():
    """At rest, 0.5 px of noise through a 1 Hz filter at 100 Hz: the features' standard
    deviation is ``sigma a^2 sqrt((1 + b^2) / (1 - b^2)^3)``, 0.13 of the noise's."""
    built = _method2(feature_filter_hz=1.0)
    sensors, q0 = built.sensors, built.q0
    dt = built.params.dt
    s = np.array([sensors.measure(q0, k * dt).s for k in range(4000)])[500:]  # past the start
    b = math.exp(-dt * 2.0 * math.pi * 1.0)
    a = 1.0 - b
    gain = a**2 * math.sqrt((1.0 + b**2) / (1.0 - b**2) ** 3)
    assert 0.12 < gain < 0.14
    sigma = 0.5 / built.sensors.camera.intrinsics.fx  # normalised
    np.testing.assert_allclose(s.std(axis=0), gain * sigma, rtol=0.3)
    raw = _method2().sensors
    unfiltered = np.array([raw.measure(q0, k * dt).s for k in range(2000)])
    np.testing.assert_allclose(unfiltered.std(axis=0), sigma, rtol=0.1)


def test_without_the_filter_a_run_is_unchanged_and_with_it_the_command_is_smoother():
    """``feature_filter_hz: null`` is the run it was; 1 Hz gives the same path within a few
    centimetres, with a command whose step-to-step changes are several times smaller."""
    plain = _method2()
    same = _method2(feature_filter_hz=None)
    smooth = _method2(feature_filter_hz=1.0)
    a = plain.simulator().run(plain.q0)
    b = same.simulator().run(same.q0)
    c = smooth.simulator().run(smooth.q0)
    np.testing.assert_array_equal(a.log["v_cmd"], b.log["v_cmd"])
    assert np.max(np.abs(a.states[:, :2] - c.states[:, :2])) < 0.05
    jitter_a = np.std(np.diff(a.log["omega_cmd"]))
    jitter_c = np.std(np.diff(c.log["omega_cmd"]))
    assert jitter_c < jitter_a / 5
