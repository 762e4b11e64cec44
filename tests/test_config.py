"""Scenario YAML: every bundled file validates; every mistake is reported with its key path."""

from __future__ import annotations

import pytest
import yaml

from servoqp.config.loader import load_scenario, scenario_from_mapping
from servoqp.exceptions import ConfigError

from paper_runs import CONFIGS

BUNDLED = sorted(CONFIGS.glob("*.yaml"))


@pytest.mark.parametrize("path", BUNDLED, ids=[p.stem for p in BUNDLED])
def test_bundled_scenarios_validate(path):
    config = load_scenario(path)
    assert config.name == path.stem


def base():
    return yaml.safe_load((CONFIGS / "paper_method2.yaml").read_text())


def errors_of(data):
    with pytest.raises(ConfigError) as info:
        scenario_from_mapping(data, "test.yaml")
    return info.value.errors


def test_unknown_key_with_a_suggestion():
    data = base()
    data["controller"]["lamda"] = 0.2
    (error,) = errors_of(data)
    assert error.startswith("test.yaml: controller.lamda: unknown key. Did you mean 'lambda'?")
    assert "Allowed keys here:" in error


def test_unknown_top_level_key():
    data = base()
    data["simulaton"] = {}
    (error,) = errors_of(data)
    assert "simulaton: unknown key. Did you mean 'simulation'?" in error


def test_wrong_value_names_path_value_and_unit():
    data = base()
    data["scene"]["obstacles"][0]["radius"] = -0.2
    (error,) = errors_of(data)
    assert "scene.obstacles[0].radius = -0.2: Input should be greater than 0" in error
    assert "[Radius, m.]" in error


def test_unknown_law_lists_the_allowed_ones():
    data = base()
    data["controller"]["law"] = "law17"
    (error,) = errors_of(data)
    assert "controller:" in error
    assert "'method1', 'law15', 'law16', 'paper15-qp', 'paper16-qp', 'hqp'" in error


def test_missing_required_key():
    data = base()
    del data["scene"]["target"]["center"]
    (error,) = errors_of(data)
    assert (
        "scene.target.center: missing (Centre of the square in the world plane (x, y), m.)"
        in error
    )


def test_all_errors_are_reported_at_once():
    data = base()
    data["simulation"]["dt"] = 0
    data["bounds"]["v"] = "fast"
    assert len(errors_of(data)) == 2


def test_file_errors(tmp_path):
    with pytest.raises(ConfigError, match="Scenario file not found"):
        load_scenario(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nscene: [1, 2\n")
    with pytest.raises(ConfigError, match=r"bad\.yaml: not valid YAML at line 3"):
        load_scenario(bad)
    listed = tmp_path / "list.yaml"
    listed.write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError, match="a scenario is a mapping of keys"):
        load_scenario(listed)
