"""The command line's ``check``, ``list`` and ``schema``: exit codes, messages, outputs."""

from __future__ import annotations

import json

import yaml

from test_run_outputs import servoqp

from paper_runs import CONFIGS

BUNDLED = sorted(CONFIGS.glob("*.yaml"))


def test_check_accepts_every_bundled_scenario():
    result = servoqp("check", *BUNDLED)
    assert result.returncode == 0, result.stderr
    assert result.stdout.count(": ok (") == len(BUNDLED)


def test_check_names_the_file_and_key_path_and_exits_2(tmp_path):
    data = yaml.safe_load((CONFIGS / "paper_method2.yaml").read_text())
    data["controller"]["lamda"] = 1.0
    data["simulation"]["dt"] = -0.01
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(data))
    result = servoqp("check", CONFIGS / "paper_method1.yaml", bad)
    assert result.returncode == 2
    assert "paper_method1.yaml: ok" in result.stdout  # the good one is still checked
    assert f"{bad}: invalid" in result.stderr
    assert "controller.lamda: unknown key. Did you mean 'lambda'?" in result.stderr
    assert "simulation.dt" in result.stderr
    assert "Traceback" not in result.stderr


def test_list_shows_the_bundled_scenarios_and_their_laws():
    result = servoqp("list")
    assert result.returncode == 0, result.stderr
    for path in BUNDLED:
        law = yaml.safe_load(path.read_text())["controller"]["law"]
        line = next(line for line in result.stdout.splitlines() if line.startswith(path.stem))
        assert law in line


def test_schema_describes_every_key_of_the_bundled_scenarios(tmp_path):
    out = tmp_path / "servoqp.schema.json"
    result = servoqp("schema", "--out", out)
    assert result.returncode == 0, result.stderr
    schema = json.loads(out.read_text())
    assert schema["additionalProperties"] is False  # unknown keys are refused
    for path in BUNDLED:
        for key in yaml.safe_load(path.read_text()):
            assert key in schema["properties"], f"{path.name}: {key}"
    laws = json.dumps(schema["$defs"])
    for law in ("method1", "law15", "law16", "paper15-qp", "paper16-qp", "hqp"):
        assert f'"{law}"' in laws
