"""The figures: each law's set (no empty panel), a hierarchy's levels, active set and commands,
the distance to each obstacle, and one colour and line style per envelope everywhere."""

from __future__ import annotations

import matplotlib
import matplotlib.pyplot
import numpy as np
import pytest

from servoqp.config.schema import SimulationConfig
from servoqp.sim.summary import envelopes
from servoqp.viz import style
from servoqp.viz.figures import active_set, hierarchy_levels, run_figures

from paper_runs import scenario

matplotlib.use("Agg")


@pytest.fixture(scope="module")
def slalom():
    built = scenario("hqp_three_obstacles")
    return built, built.simulator().run(built.q0)


def test_a_hierarchy_gets_its_own_figures_and_no_empty_panel(slalom):
    built, result = slalom
    figures = run_figures(built, result)
    assert {"levels", "active_set", "commands", "distance"} <= set(figures)
    assert not {"fig11_mu", "fig12_det_JT"} & set(figures)  # hqp has neither
    assert hierarchy_levels(built.controller) == (("level 1", ("visual",)), ("level 2", ("q5",)))
    levels = figures["levels"].axes[:2]  # each level's residual axis (its task errors: twins)
    assert [ax.get_ylabel() for ax in levels] == ["level 1\nresidual", "level 2\nresidual"]
    # the residuals are logged. The visual task is met at every step, the damper's rows
    # binding or not (the arm compensates: the camera keeps to its rail); q5's level is met far
    # from the obstacles and gives way on the envelope, where the arm turns
    log = result.log
    assert np.nanmax(log["r_level1"]) < 1e-9
    assert np.nanmax(log["r_level2"][log["d"] > 0.8]) < 1e-9
    assert np.nanmax(log["r_level2"][log["d"] < 0.61]) > 0.1
    commands = figures["commands"].axes
    assert [ax.get_ylabel() for ax in commands] == [
        "v (m/s)", "omega (rad/s)", "q1dot (rad/s)", "q5dot (rad/s)",
    ]  # fmt: skip


def test_law15_keeps_the_paper_figures():
    built = scenario("paper_method2", simulation=SimulationConfig(dt=0.01, duration=5.0))
    figures = run_figures(built, built.simulator().run(built.q0))
    assert {"fig11_mu", "fig12_det_JT"} <= set(figures)
    assert "levels" not in figures
    labels = [line.get_label() for line in figures["fig12_det_JT"].axes[0].get_lines()]
    assert "det(J_T) = 0" in labels


def test_the_damper_binds_where_the_distance_falls_at_its_rate(slalom):
    """Where the active set says the damper's row binds, ``d`` decreases no faster than
    ``xi (d - d_s) / (d_i - d_s)``, and at that rate (the log's own finite difference)."""
    built, result = slalom
    log = result.log
    ctx = _context(built, result)
    rows = active_set(log, ctx)
    binds = rows["damper (closest obstacle)"]
    assert 100 < binds.sum() < len(binds)
    d = log["d"]
    d_i, d_s, xi = ctx.damper
    k = np.flatnonzero(binds[:-1] & binds[1:])
    rate = (d[k + 1] - d[k]) / 0.01
    least = -xi * (d[k] - d_s) / (d_i - d_s)
    assert np.all(d[k] < d_i)
    np.testing.assert_allclose(rate, least, atol=2e-3)
    for name in ("|v| at 0.9", "|omega| at 1", "|q1dot| at 1.4", "|q5dot| at 2"):
        assert name in rows


def _context(built, result):
    """The figure context ``run_figures`` builds for this run."""
    from servoqp.viz import figures as f

    captured = {}
    original = f.paper_figures

    def spy(log, ctx):
        captured["ctx"] = ctx
        return {}

    f.paper_figures = spy
    try:
        f.run_figures(built, result)
    finally:
        f.paper_figures = original
    return captured["ctx"]


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    matplotlib.pyplot.close("all")


def test_each_envelope_has_one_colour_and_style_in_every_figure(slalom):
    built, result = slalom
    figures = run_figures(built, result)
    wanted = {
        f"{name} = {value:g} m": (style.envelope_colour(name), style.envelope_style(name))
        for name, value in envelopes(built).items()
    }
    assert len(wanted) == 2
    for stem in ("distance", "fig09_trajectory"):
        drawn = {
            line.get_label(): (
                matplotlib.colors.to_hex(line.get_color()).upper(),
                line.get_linestyle(),
            )
            for ax in figures[stem].axes
            for line in ax.get_lines()
            if line.get_label() in wanted
        }
        assert {k: (c, s) for k, (c, s) in drawn.items()} == {
            k: (c.upper(), s) for k, (c, s) in wanted.items()
        }, stem
    from servoqp.viz import meshcat_scene

    assert "_ENVELOPES" not in vars(meshcat_scene)  # the viewer reads style's table too
