"""Sensor faults and actuator limits as scenario options, and what the loop does on each.

On a step without data (a lost camera frame, the target out of the image with
``lose_points_outside``, a non-finite measurement) the controller is not asked: the applied
command decays to zero with ``hold_time_constant_s`` (it holds within its bounds), the ``fault``
column and the summary say why, and the controller is asked again when the data returns. A run
whose data is missing for its last 5 hold time constants (its command decayed below 1 %) is
``sensor_fault`` (exit code 3), not ``completed``.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
import yaml

from servoqp.config.loader import scenario_from_mapping
from servoqp.sensors.suite import FAULTS, LOST_FRAME, OUT_OF_IMAGE
from servoqp.sim.scenario import build_scenario
from servoqp.sim.simulator import PHASES
from servoqp.sim.summary import summarise

from paper_runs import CONFIGS


def run(name: str, duration: float, **sections):
    data = yaml.safe_load((CONFIGS / f"{name}.yaml").read_text())
    data["simulation"]["duration"] = duration
    for section, values in sections.items():
        where = data
        for key in section.split("."):
            where = where.setdefault(key, {})
        where.update(values)
    scenario = build_scenario(scenario_from_mapping(data), CONFIGS)
    return scenario, scenario.simulator().run(scenario.q0)


def cli_run(config, out):
    """``servoqp run CONFIG --out OUT``, without figures."""
    return subprocess.run(
        [sys.executable, "-m", "servoqp", "run", str(config), "--out", str(out), "--quiet",
         "--no-figures"],
        capture_output=True, text=True, check=False, timeout=300,
    )  # fmt: skip


def inputs(scenario, log, suffix=""):
    return np.column_stack([log[f"{n}{suffix}"] for n in scenario.robot.input_names])


def test_lost_frames_hold_and_decay_the_command_then_the_controller_resumes():
    scenario, result = run("paper_method2", 40.0, **{"sensors.camera": {"dropout": 0.3}})
    log = result.log
    assert result.status == "completed"
    lost = log["fault"] == FAULTS.index(LOST_FRAME)
    assert abs(lost.mean() - 0.3) < 0.03  # 4,000 steps: 4.6 standard deviations
    applied, commanded = inputs(scenario, log), inputs(scenario, log, "_cmd")
    assert np.all(np.isfinite(applied))
    assert np.all(np.isnan(log["s0"][lost]))  # nothing measured
    hold = math.exp(-scenario.params.dt / 0.5)
    k = np.flatnonzero(lost[1:]) + 1  # a lost frame after a step: the command before, decayed
    np.testing.assert_array_equal(commanded[k], applied[k - 1] * hold)
    phases = np.array(log.phases())
    assert set(phases[lost]) == {"fault"}
    assert "fault" not in set(phases[~lost])  # with data, the controller is asked again
    error = log["feature_error"][~lost]
    clean = run("paper_method2", 40.0)[1].log["feature_error"]
    assert error[-1] < error[0]  # the task goes on, as far as without faults (0.5223, 0.5210)
    assert error[-1] == pytest.approx(clean[-1], rel=0.01)
    summary = summarise(scenario, result)["metrics"]
    assert summary["fault_steps"] == int(lost.sum())
    assert summary["faults"] == {LOST_FRAME: int(lost.sum())}
    assert f"steps without data ({LOST_FRAME}: {int(lost.sum())})" in result.message


def test_the_same_run_without_faults_has_none():
    scenario, result = run("paper_method2", 5.0)
    assert not np.any(result.log["fault"])
    assert summarise(scenario, result)["metrics"]["fault_steps"] == 0
    assert "fault" not in PHASES[1:-1]  # the label is the last of the codes


@pytest.mark.parametrize(
    ("faults", "status"),
    [
        ({"dropout": 0.3}, "completed"),  # runs keep up to 2 lost beams inside them
        ({"spurious": 0.001}, "completed"),  # a lone echo is no obstacle (min_echoes: 2)
        ({"dropout": 0.3, "spurious": 0.001}, "completed"),  # nor a spike in front of one
        ({"spurious": 0.001, "min_echoes": 1}, "solver_failed"),  # ... taken for one
        ({"spurious": 0.01}, "solver_failed"),  # seven a scan: some pass for a surface
    ],
)
def test_laser_faults_never_give_a_non_finite_command(faults, status):
    """The hqp slalom under laser faults, 40 s: never a NaN, never a contact. A spurious echo
    taken for an obstacle (every one with min_echoes: 1; with 1 % of the beams spurious, some
    that pass the filters) reads closer than d_s: the damper's hard rows are infeasible, and
    the run says so."""
    scenario, result = run("hqp_three_obstacles", 40.0, **{"sensors.laser": faults})
    log = result.log
    assert result.status == status, result.message
    assert np.all(np.isfinite(inputs(scenario, log)))
    assert np.nanmin(log["clearance"]) > 0.0  # never touches an obstacle
    if status == "solver_failed":
        assert "the hard rows cannot all be met within the bounds" in result.message
        assert log["d"][-1] < 0.6 < log["d_true_O0"][-1]  # a phantom inside the envelope
    else:
        clean = run("hqp_three_obstacles", 40.0)[1].log
        assert not np.array_equal(log["d"], clean["d"])  # the faults reached the measurement
        assert np.nanmin(log["d_true_O0"]) >= 0.6 - 1e-3  # the damper held


def test_a_lone_echo_is_no_obstacle():
    from servoqp.sensors.laser import LaserScan, NoObstacle, ObstacleExtractor

    angles = np.linspace(-np.pi, np.pi, 720, endpoint=False)
    ranges = np.full(720, 10.0)
    hit = np.zeros(720, dtype=bool)
    ranges[100], hit[100] = 0.5, True  # one spurious echo
    ranges[400:406], hit[400:406] = 3.0, True  # an obstacle: six echoes
    scan = LaserScan(
        angles, ranges, hit, 10.0, True, np.column_stack((np.cos(angles), np.sin(angles)))
    )
    one, two = ObstacleExtractor(min_echoes=1), ObstacleExtractor(min_echoes=2)
    assert one.measure(scan).d == pytest.approx(0.5)
    assert two.measure(scan).d == pytest.approx(3.0, abs=0.01)
    assert len(one.measure_all(scan)) == 2
    assert len(two.measure_all(scan)) == 1
    ranges[403] = 2.8  # a spike: 0.2 m in front of the obstacle's surface, within its run
    assert one.measure(scan).d == pytest.approx(0.5)
    assert len(two.measure_all(scan)) == 1
    assert two.measure(scan).d == pytest.approx(3.0, abs=0.01)  # the spike is left out
    assert one.measure_all(scan)[1].d < 2.9  # taken for the surface with min_echoes: 1
    hit[400:406] = False
    assert isinstance(two.measure(scan), NoObstacle)


def test_a_latency_of_k_steps_gives_the_controller_the_measurements_of_k_steps_before():
    scenario, result = run("paper_method2", 10.0, simulation={"latency_steps": 5})
    log = result.log
    camera = scenario.sensors.camera
    q = np.column_stack([log[n] for n in scenario.robot.configuration_names])
    for k in (0, 3, 5, 100, len(log) - 1):
        s, _, _ = camera.measure(q[max(k - 5, 0)])
        np.testing.assert_array_equal([log[f"s{i}"][k] for i in range(8)], s)
    assert result.status == "completed"


def test_rate_limits_bound_each_step_of_the_applied_inputs():
    scenario, result = run(
        "paper_method2", 20.0, simulation={"rate_limits": {"v": 0.2, "omega": 0.5}}
    )
    applied = inputs(scenario, result.log)
    steps = np.diff(np.vstack([np.zeros(4), applied]), axis=0)
    dt = scenario.params.dt
    assert np.all(np.abs(steps[:, 0]) <= 0.2 * dt + 1e-12)
    assert np.all(np.abs(steps[:, 1]) <= 0.5 * dt + 1e-12)
    assert np.max(np.abs(steps[:, 0])) == pytest.approx(0.2 * dt)  # the limit binds
    assert result.log["saturated"].any()


def test_a_rate_limit_on_an_unknown_input_is_refused():
    from servoqp.exceptions import ConfigError

    with pytest.raises(
        ConfigError, match=r"simulation\.rate_limits\.vx: no input .*Did you mean 'v'"
    ):
        run("paper_method2", 1.0, simulation={"rate_limits": {"vx": 1.0}})


def test_a_target_that_leaves_the_image_is_a_fault_to_the_end(tmp_path):
    """The camera turned 40 deg away: with lose_points_outside no frame is measured; the robot
    does not move; the run ends sensor_fault, in the summary and the exit code."""
    data = yaml.safe_load((CONFIGS / "paper_method2.yaml").read_text())
    data["simulation"]["duration"] = 4.0  # more than 5 hold time constants (2.5 s)
    data["initial"]["joints_deg"]["q1"] = 130.0
    data.setdefault("sensors", {})["camera"] = {"lose_points_outside": True}
    config = tmp_path / "away.yaml"
    config.write_text(yaml.safe_dump(data))
    result = cli_run(config, tmp_path / "out")
    assert result.returncode == 3, result.stderr
    assert "sensor_fault" in result.stdout
    metrics = json.loads((tmp_path / "out" / "summary.json").read_text())["metrics"]
    assert metrics["status"] == "sensor_fault"
    assert metrics["faults"] == {OUT_OF_IMAGE: metrics["steps"]}
    assert f"t = 0.00 s: {OUT_OF_IMAGE}, to the end" in metrics["message"]
    assert metrics["max_abs_v"] == 0.0  # it held still


def test_a_deadlock_ends_the_run_stalled(tmp_path):
    """The base held on the damper's envelope of an obstacle squarely in its path, its error
    still 0.58 (a campaign's scene): no progress for 20 s, the base still; stalled, exit 3."""
    scene = {
        "target": {"center": [8.187746, -0.015809], "facing_deg": 180.0, "side": 0.5,
                   "desired_distance": 1.0},
        "obstacles": [
            {"type": "circle", "center": [3.176292, 0.074007], "radius": 0.220332},
            {"type": "circle", "center": [2.57775, -0.216879], "radius": 0.193892},
            {"type": "circle", "center": [2.158186, 0.511471], "radius": 0.229981},
            {"type": "circle", "center": [4.158809, -0.483726], "radius": 0.11305},
        ],
    }  # fmt: skip
    data = yaml.safe_load((CONFIGS / "paper_method2.yaml").read_text())
    data.update(scene=scene, controller={"law": "hqp"})
    data["initial"] = {"x": 0.0, "y": 0.0, "theta_deg": -10.721147992,
                       "joints_deg": {"q1": 100.721147992, "q5": 0.0}}  # fmt: skip
    data["simulation"]["duration"] = 140.0
    config = tmp_path / "deadlock.yaml"
    config.write_text(yaml.safe_dump(data))
    result = cli_run(config, tmp_path / "out")
    assert result.returncode == 3, result.stderr
    metrics = json.loads((tmp_path / "out" / "summary.json").read_text())["metrics"]
    assert metrics["status"] == "stalled"
    assert "no progress for 20 s" in metrics["message"]
    assert metrics["simulated_time_s"] < 60.0  # ended at the deadlock, not at 140 s
    assert metrics["final_feature_error"] > 0.5
    data["simulation"]["stall_window_s"] = None  # detection off: the run goes to its end
    config.write_text(yaml.safe_dump(data))
    scenario = build_scenario(scenario_from_mapping(data), tmp_path)
    assert scenario.simulator().run(scenario.q0).status == "completed"


def test_a_log_holds_one_block_in_memory_and_reads_back_what_was_written():
    """No run allocates its whole duration up front (10 million steps allowed, 10,000 written),
    nor holds more than one block: the others are in a file, each finished (its derived
    columns) before it goes, and read back as they were written, by column or whole."""
    import pickle

    from servoqp.sim.simulator import BLOCK_ROWS, _LogWriter

    finished = []

    def finish(block, side):
        block[:, 2] = block[:, 0] + side[:, 0]  # a derived column, from the row and its side row
        finished.append(len(block))

    writer = _LogWriter(3, 1, 10_000_000, finish)
    for k in range(10_000):
        row, side = writer.next()
        row[:2] = (k, 2 * k)
        side[0] = 0.5
    assert writer._block.shape == (BLOCK_ROWS, 3)  # one block, whatever the run's length
    log = writer.log(["k", "twice", "derived"])
    assert finished == [BLOCK_ROWS, BLOCK_ROWS, 10_000 - 2 * BLOCK_ROWS]
    assert len(log) == 10_000
    k = np.arange(10_000.0)
    np.testing.assert_array_equal(log["twice"], 2.0 * k)
    np.testing.assert_array_equal(log["derived"], k + 0.5)
    np.testing.assert_array_equal(log.data, np.column_stack([k, 2.0 * k, k + 0.5]))
    np.testing.assert_array_equal(np.vstack(list(log.blocks())), log.data)
    np.testing.assert_array_equal(log.block(["derived", "k"]), np.column_stack([k + 0.5, k]))
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(log)).data, log.data)  # whole
    small = _LogWriter(2, 1, 10, finish)
    assert small._block.shape == (10, 2)  # a short run: its steps only
