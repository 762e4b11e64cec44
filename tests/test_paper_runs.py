"""Closed-loop runs of the paper's scenarios, against what section 6 states.

The runs are the bundled ``configs/paper_*.yaml``, simulated with the sensors in the loop.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from servoqp.config.loader import load_scenario
from servoqp.config.schema import CameraConfig, SimulationConfig
from servoqp.runs.runner import run_scenario

from equations import interaction_rows, smoothstep
from paper_runs import CONFIGS, paper_run, scenario


class TestMethod1:
    @pytest.fixture(scope="class")
    @classmethod
    def run(cls):
        return paper_run("paper_method1")

    def test_no_collision(self, run):
        _, output = run
        assert output.result.status == "completed"
        assert output.summary["metrics"]["min_clearance"] > 1.0

    def test_velocities_within_the_paper_bounds_without_saturating(self, run):
        log = run[1].result.log
        assert np.max(log["v_cmd"]) <= 0.9 + 1e-12
        assert np.max(np.abs(log["omega_cmd"])) <= 1.0
        assert np.max(np.abs(log["q1dot_cmd"])) <= 2.0
        assert np.all(log["q5dot_cmd"] == 0.0)
        assert np.all(log["saturated"] == 0.0)

    def test_v_reaches_v_sec_on_xi_minus(self, run):
        log = run[1].result.log
        closest = int(np.nanargmin(log["d"]))
        assert log["d"][closest] == pytest.approx(2.0, abs=0.05)  # the robot follows xi_-
        assert log["v"][closest] == pytest.approx(0.5, abs=0.005)
        assert np.nanmin(log["d"]) > 2.0 - 0.05

    def test_avoidance_ends_at_q1_half_pi(self, run):
        log = run[1].result.log
        phases = np.array(log.phases())
        avoiding = np.flatnonzero(np.isin(phases, ["blend", "avoidance"]))
        assert len(avoiding) > 100
        end = avoiding[-1]
        assert phases[end + 1] == "after_avoidance"
        assert log["q1"][end] == pytest.approx(math.pi / 2, abs=0.01)
        # The arm did turn during the avoidance.
        assert np.max(np.abs(log["q1"][avoiding] - math.pi / 2)) > 0.5

    def test_the_target_is_reached(self, run):
        metrics = run[1].summary["metrics"]
        assert metrics["final_feature_error"] < 1e-4
        assert metrics["target_always_visible"]

    def test_phases_in_the_order_of_section_4(self, run):
        phases = run[1].result.log.phases()
        order = [p for i, p in enumerate(phases) if i == 0 or p != phases[i - 1]]
        assert order == ["visual", "blend", "after_avoidance", "visual", "final"]


class TestMethod2:
    @pytest.fixture(scope="class")
    @classmethod
    def run(cls):
        return paper_run("paper_method2")

    def test_q5dot_is_zero_while_mu_is_zero_and_q5_at_q5_star(self, run):
        log = run[1].result.log
        first = int(np.argmax(log["mu"] > 0.0))
        assert first > 100
        assert np.all(log["q5dot_cmd"][:first] == 0.0)
        assert np.all(log["q5"][:first] == 0.0)

    def test_distance_stays_above_d0_after_entering_xi_plus(self, run):
        log = run[1].result.log
        entered = int(np.argmax(log["d"] <= 0.7))
        assert np.nanmin(log["d"][entered:]) >= 0.6 - 1e-3
        assert np.nanmin(log["d_true_O0"][entered:]) >= 0.6 - 1e-3  # ground truth agrees

    def test_mu_rises_towards_one_and_the_arm_compensates(self, run):
        log = run[1].result.log
        assert np.nanmax(log["mu"]) > 0.95
        assert np.max(np.abs(log["q5"])) > math.radians(10)
        blend = log["mu"] > 0.5
        # The camera keeps on its rail while the base swerves.
        assert np.max(np.abs(log["y"][blend] - 7.0)) > 0.2

    def test_det_JT_bounded_away_from_zero(self, run):
        assert run[1].summary["metrics"]["min_abs_det_JT"] > 0.1

    def test_no_bound_is_active(self, run):
        assert run[1].summary["metrics"]["saturated_fraction"] == 0.0

    def test_every_logged_command_satisfies_law_15(self, run, robot, shape):
        """J_T qdot = -lambda e', J_T and e' rebuilt here from the log and the printed equations."""
        _, output = run
        log = output.result.log
        s_star = np.array(output.summary["parameters"]["s_star"])
        Z_star = np.array(output.summary["parameters"]["Z_star"])
        L = interaction_rows(s_star, Z_star)
        C = np.linalg.pinv(L)
        Dx = shape.parameters.Dx
        worst = 0.0
        states = log.block(shape.robot.configuration_names)
        features = log.block([f"s{i}" for i in range(8)])
        commands = log.block(("v_cmd", "omega_cmd", "q1dot_cmd", "q5dot_cmd"))
        q5s, ds, alphas, sides = log["q5"], log["d"], log["alpha"], log["side"]
        for k in range(len(log)):
            q, s, qdot = states[k], features[k], commands[k]
            CLJ = C @ L @ shape.paper_jacobian(q)
            e = C @ (s - s_star)
            e_VS = np.append(e, q5s[k])
            J_VS = np.vstack((CLJ, [0, 0, 0, 1]))
            d, alpha, side = ds[k], alphas[k], sides[k]
            if math.isfinite(d):
                J_d = side * np.array([math.sin(alpha), -Dx * math.cos(alpha), 0, 0])
                mu, dmu = smoothstep(d, 0.7, 0.6)
                e_AV = np.append(e, d - 0.6)
                J_T = (
                    (1 - mu) * J_VS + mu * np.vstack((CLJ, J_d)) + np.outer(e_AV - e_VS, dmu * J_d)
                )
                e_prime = (1 - mu) * e_VS + mu * e_AV
            else:
                J_T, e_prime = J_VS, e_VS
            worst = max(worst, float(np.max(np.abs(J_T @ qdot + 0.1 * e_prime))))
        assert worst < 1e-9

    def test_with_current_interaction_e_decays_like_exp_minus_lambda_t(self):
        """With L_red(s, Z) (true depths) and mu constant (0 here: the scene of method 2 without
        its obstacle), e = C (s - s*) decays at exactly lambda. No bounds: far from the target
        this matrix asks for more than 0.9 m/s (docs/reproduction.md)."""
        built = scenario(
            "paper_method2",
            camera=CameraConfig(interaction="current"),
            bounds={},
            scene=load_scenario(CONFIGS / "paper_method2.yaml").scene.model_copy(
                update={"obstacles": []}
            ),
            simulation=SimulationConfig(dt=0.01, duration=30.0),
        )
        log = run_scenario(built).result.log
        assert np.all(log["mu"] == 0.0)
        e = log.block(("e0", "e1", "e2"))
        predicted = e[0] * np.exp(-0.1 * log["t"])[:, None]
        assert np.max(np.abs(e - predicted)) < 1e-3 * np.linalg.norm(e[0])

    def test_with_the_constant_matrix_the_rate_far_from_the_target_is_slower(self, run):
        """The paper's L_red(s*): ||e|| decays several times slower than lambda at the start."""
        log = run[1].result.log
        norm = np.linalg.norm(log.block(("e0", "e1", "e2")), axis=1)
        early_rate = -math.log(norm[1000] / norm[0]) / log["t"][1000]
        assert early_rate < 0.1 / 2


class TestMirrorOfMethod2:
    def test_law_15_runs_through_the_singularity(self):
        """The mirror scene drives det(J_T) through 0 and the velocities explode.

        docs/reproduction.md, the mirror image of method 2.
        """
        _, output = paper_run("paper_method2_mirror")
        metrics = output.summary["metrics"]
        assert metrics["min_abs_det_JT"] < 0.01
        assert metrics["max_abs_omega_cmd"] > 10.0  # commanded, before the bounds clip it
        assert metrics["saturated_fraction"] > 0.0


class TestLaw16:
    @pytest.fixture(scope="class")
    @classmethod
    def run(cls):
        return paper_run("paper_law16")

    def test_the_distance_constraint_is_never_violated(self, run):
        log = run[1].result.log
        assert run[1].result.status == "completed"
        assert np.nanmin(log["d"]) > 0.5  # d_minus: mu reaches 1 there and e_d is primary
        assert np.nanmin(log["d_true_O0"]) > 0.5

    def test_the_robot_slows_down_near_the_envelope(self, run):
        """What the paper reports: the avoidance takes speed away from the base."""
        log = run[1].result.log
        blend = log["mu"] > 0.05
        before = (log["t"] > 5.0) & (log["t"] < log["t"][np.argmax(blend)])
        assert np.mean(np.abs(log["v"][blend])) < np.mean(np.abs(log["v"][before]))


def _reproduction_script():
    import importlib.util

    path = CONFIGS.parent / "scripts" / "reproduce_paper.py"
    spec = importlib.util.spec_from_file_location("reproduce_paper", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _row(name: str, metrics: dict, columns) -> str:
    cells = ["n/a" if metrics.get(key) is None else fmt.format(metrics[key])
             for _, key, fmt in columns]  # fmt: skip
    return f"| {name} | " + " | ".join(cells) + " |"


def test_the_reproduction_table_is_what_the_runs_give():
    """docs/reproduction.md's table is docs/figures/metrics.json's, and that is what the bundled
    scenarios give today (the table once said ``completed`` where the run stalls)."""
    import json

    script = _reproduction_script()
    docs = CONFIGS.parent / "docs"
    table = (docs / "reproduction.md").read_text()
    stored = json.loads((docs / "figures" / "metrics.json").read_text())
    assert list(stored) == [name for name, _, _ in script.variants()]
    for name, metrics in stored.items():
        assert _row(name, metrics, script.COLUMNS) in table, name
    for name in ("paper_method1", "paper_method2", "paper_law16"):  # as bundled, run again
        assert _row(name, paper_run(name)[1].summary["metrics"], script.COLUMNS) == _row(
            name, stored[name], script.COLUMNS
        )
