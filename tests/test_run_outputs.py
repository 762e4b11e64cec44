"""servoqp run: the output directory, its files and their content."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import pytest
import yaml

from paper_runs import CONFIGS

REQUIRED_COLUMNS = [
    "t",
    "x",
    "y",
    "theta",
    "q1",
    "q5",
    "v",
    "omega",
    "q1dot",
    "q5dot",
    "d",
    "alpha",
    "chi",
    "mu",
    "det_JT",
    "e0",
    "e1",
    "e2",
    "s0",
    "s1",
    "s2",
    "s3",
    "s4",
    "s5",
    "s6",
    "s7",
]
REQUIRED_PARAMETERS = (
    "law",
    "controller",
    "envelopes",
    "Dx",
    "dt",
    "s_star",
    "Z_star",
)
REQUIRED_METRICS = (
    "min_distance", "final_feature_error", "max_abs_v", "max_abs_omega", "max_abs_q1dot",
    "max_abs_q5dot", "min_abs_det_JT", "steps", "wall_time_s", "collided",
)  # fmt: skip


@pytest.fixture(scope="module")
def short_config(tmp_path_factory):
    data = yaml.safe_load((CONFIGS / "paper_method2.yaml").read_text())
    data["simulation"]["duration"] = 25.0
    path = tmp_path_factory.mktemp("config") / "short.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def servoqp(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "servoqp", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        check=False,
    )


def test_run_writes_every_output(short_config, tmp_path):
    out = tmp_path / "run"
    result = servoqp("run", short_config, "--out", out, "--quiet")
    assert result.returncode == 0, result.stderr
    assert "outputs in" in result.stdout
    assert {p.name for p in out.iterdir()} == {
        "config.resolved.yaml",
        "log.csv",
        "summary.json",
        "figures",
    }
    figures = {p.name for p in (out / "figures").iterdir()}
    for n in range(9, 17):
        assert any(name.startswith(f"fig{n:02d}_") for name in figures)
    with (out / "log.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 2500
    assert set(REQUIRED_COLUMNS) <= set(rows[0])
    summary = json.loads((out / "summary.json").read_text())
    assert set(REQUIRED_PARAMETERS) <= set(summary["parameters"])
    assert set(REQUIRED_METRICS) <= set(summary["metrics"])
    assert len(summary["parameters"]["s_star"]) == 8
    assert len(summary["parameters"]["Z_star"]) == 4
    assert summary["metrics"]["steps"] == 2500
    resolved = yaml.safe_load((out / "config.resolved.yaml").read_text())
    assert resolved["simulation"]["duration"] == 25.0
    assert resolved["robot"]["urdf"].endswith(".urdf")
    assert float(rows[0]["mu"]) == 0.0
    assert rows[0]["phase"] == "visual"


def test_a_bad_config_exits_2_and_writes_nothing(short_config, tmp_path):
    data = yaml.safe_load(short_config.read_text())
    data["controller"]["lamda"] = 1.0
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(data))
    out = tmp_path / "never"
    result = servoqp("run", bad, "--out", out)
    assert result.returncode == 2
    assert "controller.lamda: unknown key. Did you mean 'lambda'?" in result.stderr
    assert "Traceback" not in result.stderr
    assert not out.exists()


def test_run_refuses_to_overwrite_a_foreign_directory(short_config, tmp_path):
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("keep me")
    result = servoqp("run", short_config, "--out", foreign, "--quiet")
    assert result.returncode == 2
    assert "does not hold a servoqp run" in result.stderr
    assert (foreign / "notes.txt").read_text() == "keep me"


def test_the_same_scenario_and_seed_give_the_same_log_bytes(tmp_path):
    """Two processes, one noisy scenario (image, laser and joint noise), one seed: one log.csv."""
    data = yaml.safe_load((CONFIGS / "hqp_three_obstacles.yaml").read_text())
    data["simulation"].update(
        {"duration": 8.0, "image_noise_px": 0.5, "joint_noise_std": 1e-4, "seed": 7}
    )
    data.setdefault("sensors", {}).setdefault("laser", {})["noise_std"] = 0.01
    config = tmp_path / "noisy.yaml"
    config.write_text(yaml.safe_dump(data))
    logs = []
    for run in ("a", "b"):
        result = servoqp("run", config, "--out", tmp_path / run, "--quiet", "--no-figures")
        assert result.returncode == 0, result.stderr
        logs.append((tmp_path / run / "log.csv").read_bytes())
    assert logs[0] == logs[1]
    data["simulation"]["seed"] = 8  # another seed: other noise
    config.write_text(yaml.safe_dump(data))
    result = servoqp("run", config, "--out", tmp_path / "c", "--quiet", "--no-figures")
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "c" / "log.csv").read_bytes() != logs[0]
