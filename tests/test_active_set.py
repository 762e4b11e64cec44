"""The logged active set: what it says binds is what shapes the command.

A source binds if and only if the command changes without it (a source that does not bind
at the optimum can be dropped without moving it). In closed loop, each source's binding rows
are checked against the motion they impose: the command at a velocity bound or at a joint
limit's ``gain (q_max - q)``, an image point approaching its edge at the field of view's rate,
``d`` falling at the damper's (tests/test_figures.py).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from servoqp.config.loader import scenario_from_mapping
from servoqp.config.schema import SimulationConfig
from servoqp.constraints import FieldOfView, JointPositionLimits
from servoqp.qp.hierarchy import HierarchicalQP, StackedHierarchy, StackedLevel
from servoqp.qp.sources import HardLayout, source_name, source_names
from servoqp.sim.scenario import build_scenario
from servoqp.terms import Bounds, Inequality

from paper_runs import CONFIGS, scenario


def _problem(rng: np.random.Generator, n: int = 4):
    """One full-rank level pulling ``x`` out of two bound sources and two row sources."""
    target = rng.normal(size=n) * 2.0
    bounds = [
        ("velocity_bounds", Bounds(-np.full(n, 1.0), np.full(n, 1.0))),
        ("joint_limits", Bounds(rng.uniform(-2.0, -0.2, n), rng.uniform(0.2, 2.0, n))),
    ]
    rows = [
        ("obstacle_damper", Inequality(rng.normal(size=(2, n)), rng.uniform(0.0, 0.5, 2))),
        ("field_of_view", Inequality(rng.normal(size=(3, n)), rng.uniform(0.0, 0.5, 3))),
    ]
    return target, bounds, rows


def _solve(target, bounds, rows) -> tuple[np.ndarray, dict[str, float]]:
    n = len(target)
    lb = np.max([b.lb for _, b in bounds], axis=0) if bounds else np.full(n, -np.inf)
    ub = np.min([b.ub for _, b in bounds], axis=0) if bounds else np.full(n, np.inf)
    G = np.vstack([r.G for _, r in rows]) if rows else np.zeros((0, n))
    h = np.concatenate([r.h for _, r in rows]) if rows else np.zeros(0)
    layout = HardLayout(tuple(bounds), tuple((name, len(r.h)) for name, r in rows))
    level = StackedLevel("level 0", np.eye(n), -target, Inequality(np.zeros((0, n)), np.zeros(0)))
    stacked = StackedHierarchy(lb, ub, Inequality(G, h), [level], layout)
    result = HierarchicalQP([]).solve_stacked(stacked)
    assert result.ok, result.status
    return result.qdot, result.active()


@pytest.mark.parametrize("seed", range(40))
def test_a_source_binds_exactly_where_dropping_it_moves_the_command(seed):
    rng = np.random.default_rng(seed)
    target, bounds, rows = _problem(rng)
    x, active = _solve(target, bounds, rows)
    assert set(active) == {"velocity_bounds", "joint_limits", "obstacle_damper", "field_of_view"}
    for k, (name, _) in enumerate(bounds):
        without = [part for j, part in enumerate(bounds) if j != k]
        moved = not np.allclose(_solve(target, without, rows)[0], x, atol=1e-7)
        assert moved == (active[name] != 0), (name, active)
        for i in range(len(target)):  # and input by input: bit i is input i at the bound
            lb, ub = bounds[k][1]
            loose = Bounds(np.where(np.arange(len(x)) == i, -np.inf, lb),
                           np.where(np.arange(len(x)) == i, np.inf, ub))  # fmt: skip
            one = [*without[:k], (name, loose), *without[k:]]
            moved = not np.allclose(_solve(target, one, rows)[0], x, atol=1e-7)
            assert moved == bool(int(active[name]) >> i & 1), (name, i, active)
    for k, (name, row) in enumerate(rows):
        without = [part for j, part in enumerate(rows) if j != k]
        moved = not np.allclose(_solve(target, bounds, without)[0], x, atol=1e-7)
        assert moved == (active[name] > 0), (name, active)
        assert active[name] == np.count_nonzero(np.isclose(row.G @ x, row.h, atol=1e-7))


def test_beyond_53_inputs_a_bound_source_counts_its_inputs_at_a_bound():
    """A float holds 53 bits exactly: a bigger robot's bound sources log how many bind."""
    n = 60
    x = np.zeros(n)
    bounds = Bounds(np.full(n, -1.0), np.where(np.arange(n) % 7 == 0, 0.0, 1.0))  # 9 at 0
    layout = HardLayout((("joint_limits", bounds),), ())
    assert layout.active(x, Inequality(np.zeros((0, n)), np.zeros(0))) == {"joint_limits": 9.0}
    small = HardLayout((("joint_limits", Bounds(bounds.lb[:8], bounds.ub[:8])),), ())
    assert small.active(x[:8], Inequality(np.zeros((0, 8)), np.zeros(0))) == {
        "joint_limits": float(1 | 1 << 7)
    }


def python_active(layout: HardLayout, x: np.ndarray, hard: Inequality) -> dict[str, float]:
    """The active set in plain Python floats, written from its docstring."""
    tolerance, masks, found = 1e-7, len(x) <= 53, {}
    for name, bounds in layout.bounds:
        mask = 0
        if bounds is not None:
            for i, (v, lo, up) in enumerate(
                zip(x.tolist(), bounds.lb.tolist(), bounds.ub.tolist(), strict=True)
            ):
                if up - v <= tolerance * (1.0 + abs(v)) or v - lo <= tolerance * (1.0 + abs(v)):
                    mask += (1 << i) if masks else 1
        found[name] = float(mask)
    start = 0
    for name, count in layout.rows:
        values = (hard.G @ x).tolist()[start : start + count]
        limits = hard.h.tolist()[start : start + count]
        found[name] = float(
            sum(h - g <= tolerance * (1.0 + abs(g)) for g, h in zip(values, limits, strict=True))
        )
        start += count
    return found


@pytest.mark.parametrize("n", [1, 4, 53, 54, 70])
def test_the_compiled_active_set_is_the_python_loop(n):
    """Bit masks up to 53 inputs, counts beyond; commands at, near and off their bounds and rows,
    NaN included: the same figures as the plain loop."""
    rng = np.random.default_rng(n)
    for _ in range(200):
        lb, ub = rng.uniform(-2.0, -0.1, n), rng.uniform(0.1, 2.0, n)
        x = rng.uniform(-2.5, 2.5, n)
        at = rng.random(n) < 0.3
        x[at] = np.where(rng.random(int(at.sum())) < 0.5, lb[at], ub[at]) * (1 + 1e-9)
        if rng.random() < 0.1:
            x[int(rng.integers(n))] = np.nan
        G = rng.normal(size=(5, n))
        h = G @ np.nan_to_num(x) + rng.choice([0.0, 1e-9, 1e-3, -1e-3], 5)
        layout = HardLayout(
            (
                ("velocity_bounds", Bounds(lb, ub)),
                ("none", None),
                ("joint_limits", Bounds(lb * 2, ub)),
            ),
            (("obstacle_damper", 2), ("field_of_view", 3)),
        )
        hard = Inequality(G, h)
        assert layout.active(x, hard) == python_active(layout, x, hard)


def test_sources_are_named_by_their_constraint_type_and_made_unique():
    limits = JointPositionLimits.__new__(JointPositionLimits)
    view = FieldOfView.__new__(FieldOfView)

    def shelf(context):
        return None

    names = source_names([limits.bounds, view.inequality, limits.bounds, shelf, lambda c: None])
    assert names == ["joint_limits", "field_of_view", "joint_limits_2", "shelf", "bounds"]
    assert source_name(view.inequality) == "field_of_view"


def test_an_infeasible_hierarchy_names_the_source_of_the_row_in_conflict():
    n = 2
    rows = Inequality(
        np.array([[1.0, 0.0], [-1.0, 0.0]]), np.array([-1.0, -1.0])
    )  # x0 <= -1, x0 >= 1
    layout = HardLayout((), (("obstacle_damper", 1), ("field_of_view", 1)))
    level = StackedLevel(
        "level 0", np.eye(n), np.zeros(n), Inequality(np.zeros((0, n)), np.zeros(0))
    )
    stacked = StackedHierarchy(np.full(n, -np.inf), np.full(n, np.inf), rows, [level], layout)
    result = HierarchicalQP([]).solve_stacked(stacked)
    assert not result.ok
    assert (
        "(obstacle_damper's row 0)" in result.status or "(field_of_view's row 0)" in result.status
    )


# --------------------------------------------------------------------------- closed loop
@pytest.fixture(scope="module")
def crowded():
    """The slalom under hqp with a fast visual task, a 200 px margin and q5 pulled away: the
    velocity bounds, the damper and the field of view all bind (30 s)."""
    base = scenario("hqp_three_obstacles")
    controller = base.config.controller.model_copy(
        update={"field_of_view_margin_px": 200.0, "lam": 1.0}
    )
    built = scenario("hqp_three_obstacles", controller=controller,
                     simulation=SimulationConfig(dt=0.01, duration=30.0))  # fmt: skip
    return built, built.simulator().run(built.q0)


def _bits(log, column, i):
    values = log[column]
    return np.isfinite(values) & ((np.nan_to_num(values).astype(np.int64) >> i) & 1 == 1)


def test_a_velocity_bound_binds_where_the_command_is_at_it(crowded):
    built, result = crowded
    log = result.log
    limits = built.params.bounds.limits
    held = 0
    for i, name in enumerate(built.robot.input_names):
        at = _bits(log, "active_velocity_bounds", i)
        held += at.sum()
        command = np.abs(log[f"{name}_cmd"])
        np.testing.assert_allclose(command[at], limits[i], rtol=1e-6)
        assert np.all(command[~at] < limits[i] * (1 - 1e-7))
    assert held > 100


def test_the_field_of_view_binds_where_a_point_nears_its_edge_at_the_rows_rate(crowded):
    """Each binding row is a coordinate ``c`` with ``cdot = gain (c_edge - c)``: as many
    coordinates move at that rate (the log's finite difference) as the log says bind."""
    built, result = crowded
    log = result.log
    view = next(s.__self__ for s in built.controller.qp.hard_sources
                if isinstance(s.__self__, FieldOfView))  # fmt: skip
    s = np.column_stack([log[f"s{i}"] for i in range(8)])
    edges_high = np.tile([view.x_range[1], view.y_range[1]], 4)
    edges_low = np.tile([view.x_range[0], view.y_range[0]], 4)
    rate = np.diff(s, axis=0) / 0.01
    # a binding row's coordinate moves at its rate within 1.1e-5 (the rows are those of the
    # linearised step); a point near its edge whose row does not bind, 2e-4 or more off it
    to_high = np.abs(rate - view.gain * (edges_high - s[:-1])) < 5e-5
    to_low = np.abs(rate - view.gain * (edges_low - s[:-1])) < 5e-5
    near = (edges_high - s[:-1] < 0.05) & to_high | (s[:-1] - edges_low < 0.05) & to_low
    counted = log["active_field_of_view"][:-1]
    binding = counted > 0
    assert 500 < binding.sum() < len(binding)
    moving = near.sum(axis=1)
    assert np.all(moving[binding] >= counted[binding])  # each binding row moves its coordinate
    # and as many move as bind, but within five steps of a change of the count (a row about to
    # bind already moves its coordinate within the rate's resolution)
    padded = np.pad(counted, 5, mode="edge")
    steady = np.all([padded[j : j + len(counted)] == counted for j in range(11)], axis=0)
    assert (binding & ~steady).sum() < 40
    np.testing.assert_array_equal(moving[binding & steady], counted[binding & steady])
    # where none binds, no point near an edge moves at the rows' rate
    settled = ~binding & (log["active_field_of_view"][1:] == 0)
    assert near[settled].sum() == 0


def test_a_joint_limit_binds_where_the_joint_meets_its_velocity_limit():
    """The clutter scene's first 40 s: q5 reaches its limit's damped approach,
    ``q5dot = gain (q5_max - q5)``, where and only where the log says the limit binds."""
    built = scenario("clutter", simulation=SimulationConfig(dt=0.01, duration=40.0))
    result = built.simulator().run(built.q0)
    log = result.log
    limits = built.robot.position_limits()
    gain = built.config.controller.joint_limit_gain
    checked = 0
    for column, i in zip(limits.configuration_indices, limits.input_indices, strict=True):
        joint = result.configuration_names[column]
        name = built.robot.input_names[i]
        at = _bits(log, "active_joint_limits", int(i))
        checked += at.sum()
        q = log[joint]
        command = log[f"{name}_cmd"]
        upper = gain * (limits.upper[list(limits.input_indices).index(i)] - q)
        lower = gain * (limits.lower[list(limits.input_indices).index(i)] - q)
        at_limit = np.isclose(command, upper, atol=1e-7) | np.isclose(command, lower, atol=1e-7)
        np.testing.assert_array_equal(at_limit, at)
    assert checked > 50


def test_a_weighted_stack_logs_its_active_set_too():
    """``mode: weighted`` (one cost): the same columns, the same meaning."""
    data = yaml.safe_load((CONFIGS / "qp_task_stack.yaml").read_text())
    data["controller"] = {
        "law": "qp",
        "mode": "weighted",
        "tasks": [{"type": "visual_points", "gain": 1.0}],
        "constraints": [
            {"type": "velocity_bounds"},
            {"type": "obstacle_damper", "d_influence": 0.7, "d_security": 0.6, "xi": 0.05},
        ],
    }
    data["simulation"]["duration"] = 20.0
    built = build_scenario(scenario_from_mapping(data, "weighted.yaml"), base_dir=CONFIGS)
    assert built.controller.active_columns == {
        "active_velocity_bounds": "bounds",
        "active_obstacle_damper": "rows",
    }
    log = built.simulator().run(built.q0).log
    limits = built.params.bounds.limits
    at = _bits(log, "active_velocity_bounds", 0)
    assert at.sum() > 10
    np.testing.assert_allclose(np.abs(log["v_cmd"][at]), limits[0], rtol=1e-6)
    assert np.all(np.abs(log["v_cmd"][~at]) < limits[0] * (1 - 1e-7))
    assert (log["active_obstacle_damper"] > 0).sum() > 10
    assert math.isfinite(float(np.max(log["active_obstacle_damper"])))
