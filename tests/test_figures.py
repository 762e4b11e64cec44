"""The figures: each law's set (no empty panel), a hierarchy's levels, active set and commands,
the distance to each obstacle, and one colour and line style per envelope everywhere."""

from __future__ import annotations

import matplotlib
import matplotlib.pyplot
import numpy as np
import pytest

from servoqp.config.schema import SimulationConfig
from servoqp.constraints import ObstacleDamper
from servoqp.sim.summary import envelopes
from servoqp.viz import style
from servoqp.viz.figures import active_set, hierarchy_levels, run_figures

from paper_runs import CONFIGS, scenario
from pictures import PADDING_ROWS, blank_rows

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
    # each level named by its priority as a scenario file writes it (from 0 at the top), and
    # its residual's column of the log (r_level<k>, k from 1 at the top)
    priorities = [task.priority for task in built.controller.tasks]
    assert priorities == [0, 1]
    assert hierarchy_levels(built.controller) == (
        ("priority 0", ("visual",)), ("priority 1", ("q5",))
    )  # fmt: skip
    levels = figures["levels"].axes[:2]  # each level's residual axis (its task errors: twins)
    assert [ax.get_ylabel() for ax in levels] == [
        "priority 0\nresidual (r_level1)", "priority 1\nresidual (r_level2)"
    ]  # fmt: skip
    # the residuals are logged. The visual task is met at every step, the damper's rows
    # binding or not (the arm compensates: the camera keeps to its rail); q5's level is met far
    # from the obstacles and gives way on the envelope, where the arm turns
    log = result.log
    assert np.nanmax(log["r_level1"]) < 1e-9
    # drawn as met, not as a curve on an axis of 1e-13
    assert any("met at every step" in text.get_text() for text in levels[0].texts)
    assert not any("met at every step" in text.get_text() for text in levels[1].texts)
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
    """Where the logged active set says a damper's row binds, ``d`` decreases at the damper's
    rate ``xi (d - d_s) / (d_i - d_s)`` (the log's own finite difference), as the row says."""
    built, result = slalom
    log = result.log
    rows = active_set(log, built.controller.active_columns, built.robot.input_names)
    binds = rows["obstacle_damper"]
    assert 100 < binds.sum() < len(binds)
    d = log["d"]
    damper = next(s.__self__ for s in built.controller.qp.hard_sources
                  if isinstance(s.__self__, ObstacleDamper))  # fmt: skip
    d_i, d_s, xi = damper.d_influence, damper.d_security, damper.xi
    # the true distance from O0 to each obstacle: where one alone is within reach, the laser's
    # d is its, and a binding row is its row
    Dx = built.shape.parameters.Dx
    o0 = np.column_stack(
        (log["x"] + Dx * np.cos(log["theta"]), log["y"] + Dx * np.sin(log["theta"]))
    )
    true = np.array([obstacle.distances(o0) for obstacle in built.scene.obstacles])
    alone = np.sum(true < d_i + 0.05, axis=0) == 1
    k = np.flatnonzero(binds[:-1] & binds[1:] & alone[:-1])
    assert len(k) > 100
    rate = (d[k + 1] - d[k]) / 0.01
    least = -xi * (d[k] - d_s) / (d_i - d_s)
    assert np.all(d[k] < d_i)
    np.testing.assert_allclose(rate, least, atol=2e-3)
    # and where no row binds, d falls slower than that (or rises)
    free = np.flatnonzero(~binds[:-1] & ~binds[1:] & alone[:-1] & (d[:-1] < d_i - 0.02))
    assert len(free) > 50
    assert np.all((d[free + 1] - d[free]) / 0.01 > -xi * (d[free] - d_s) / (d_i - d_s) - 2e-3)
    # the rows the raster draws: every source's, a bound source's where it never binds too
    assert set(rows) == {"velocity_bounds: never binds", "joint_limits: never binds",
                         "obstacle_damper", "field_of_view"}  # fmt: skip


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


def test_a_bound_is_labelled_with_its_unit(slalom):
    built, result = slalom
    figures = run_figures(built, result)
    labels = {ax.get_ylabel(): [t.get_text() for t in ax.get_legend().get_texts()]
              for ax in figures["commands"].axes}  # fmt: skip
    bounds = built.config.bounds
    assert f"bound \u00b1{bounds['v']:g} m/s" in labels["v (m/s)"]
    assert f"bound \u00b1{bounds['omega']:g} rad/s" in labels["omega (rad/s)"]
    fig13 = [t.get_text() for t in figures["fig13_v"].axes[0].get_legend().get_texts()]
    assert f"bound \u00b1{bounds['v']:g} m/s" in fig13


def test_envelopes_are_named_as_the_scenario_file_names_them_and_drawn_by_role():
    """A damper's ``d_security`` is labelled ``d_security`` (not the paper's ``d0``) on a URDF
    robot's figures, in the colour and line style of the distance kept."""
    built = scenario("pioneer_pan", simulation=SimulationConfig(dt=0.05, duration=2.0))
    result = built.simulator().run(built.q0)
    declared = envelopes(built)
    assert {"d_influence", "d_security"} <= set(declared)
    assert list(declared.values()) == sorted(declared.values(), reverse=True)  # outermost first
    figure = run_figures(built, result)["base"]
    drawn = {line.get_label(): line for ax in figure.axes for line in ax.get_lines()}
    for name in ("d_influence", "d_security"):
        line = drawn[f"{name} = {declared[name]:g} m"]
        assert (
            matplotlib.colors.to_hex(line.get_color()).upper()
            == style.envelope_colour(name).upper()
        )
    assert style.envelope_colour("d_security") == style.envelope_colour("d0")
    assert style.envelope_style("d_influence") == style.envelope_style("d+")
    assert not any(label.startswith(("d0 ", "d+ ")) for label in drawn)


def test_a_plan_at_equal_scale_leaves_no_empty_band(slalom, tmp_path):
    """Figure 9 of a long, flat path is cropped to what it draws (it had a fifth of its
    height blank above the plot)."""
    from servoqp.viz.figures import save_figures

    built, result = slalom
    figures = run_figures(built, result)
    (png,) = save_figures({"fig09_trajectory": figures["fig09_trajectory"]}, tmp_path)
    assert blank_rows(png) <= PADDING_ROWS  # 150 rows untrimmed


def _tiago(without_laser: bool = False):
    """configs/tiago_clutter.yaml for 2 s; without its laser (and what needs one) if asked."""
    import yaml

    from servoqp.config.loader import scenario_from_mapping
    from servoqp.sim.scenario import build_scenario

    path = CONFIGS / "tiago_clutter.yaml"
    data = yaml.safe_load(path.read_text())
    data["simulation"]["duration"] = 2.0
    if without_laser:
        del data["sensors"]["laser"]
        controller = data["controller"]
        controller["tasks"] = [t for t in controller["tasks"] if t["type"] != "detour"]
        controller["constraints"] = [
            c for c in controller["constraints"] if c["type"] != "obstacle_damper"
        ]
    built = build_scenario(scenario_from_mapping(data, str(path)), path.parent, path)
    return built, built.simulator().run(built.q0)


def test_each_panel_appears_where_the_run_has_what_it_draws():
    """TIAGo's head (a pan platform of the paper's shape, no q5) under a task stack: the
    paper's set without q5's panel, with the stack's task errors and joints; without its
    laser, no distance panel and no envelope on the trajectory, the rest kept."""
    pytest.importorskip("example_robot_data")
    built, result = _tiago()
    figures = set(run_figures(built, result))
    assert {"fig09_trajectory", "fig10_features", "fig13_v", "fig14_omega", "fig15_q1",
            "distance", "task_errors", "joints", "levels", "active_set"} <= figures  # fmt: skip
    assert not {"fig16_q5", "fig11_mu", "fig12_det_JT"} & figures  # no q5, no blend, no J_T
    built, result = _tiago(without_laser=True)
    drawn = run_figures(built, result)
    assert "distance" not in drawn
    assert {"fig09_trajectory", "fig10_features", "task_errors"} <= set(drawn)
    labels = [line.get_label() for ax in drawn["fig09_trajectory"].axes for line in ax.get_lines()]
    assert not any(" = " in label and label.endswith(" m") for label in labels)  # no envelope


def test_a_base_figure_draws_the_footprint_the_collisions_are_tested_with():
    built = scenario("pioneer_pan", simulation=SimulationConfig(dt=0.05, duration=2.0))
    result = built.simulator().run(built.q0)
    ax = run_figures(built, result)["base"].axes[0]
    outlines = [p for p in ax.patches if isinstance(p, matplotlib.patches.Polygon)]
    assert len(outlines) == 8
    first = outlines[0].get_xy()[:-1]  # closed: the first corner again at the end
    expected = built.robot.footprint + built.q0[:2]  # at the start, theta = 0
    assert sorted(map(tuple, np.round(first, 9))) == sorted(map(tuple, np.round(expected, 9)))
    assert "footprint" in [t.get_text() for t in ax.get_legend().get_texts()]


def test_what_the_laser_band_sees_is_drawn_hatched_with_its_envelopes():
    """The overhang scene with the laser's band over the arm's heights: its board, which the
    plane's scan does not meet, is drawn in the trajectory and base figures (hatched), and the
    envelopes go round it as round the legs; without the band it is not drawn."""
    import yaml

    from servoqp.config.loader import scenario_from_mapping
    from servoqp.sim.scenario import build_scenario

    path = CONFIGS / "paper_overhang.yaml"
    mapping = yaml.safe_load(path.read_text())
    mapping["simulation"]["duration"] = 1.0

    def hatched(figure):
        return [p for ax in figure.axes for p in ax.patches if p.get_hatch() == "////"]

    def trajectory(band):
        if band is not None:
            mapping["sensors"] = {"laser": {"band_m": band}}
        built = build_scenario(scenario_from_mapping(mapping, "overhang"), path.parent, path)
        # the board and the legs' parts within the band
        assert len(built.scene.above) == (0 if band is None else 3)
        figures = run_figures(built, built.simulator().run(built.q0))
        kept = figures.pop("fig09_trajectory")
        for figure in figures.values():
            matplotlib.pyplot.close(figure)
        return kept

    without, with_band = trajectory(None), trajectory([0.35, 0.55])
    assert not hatched(without)
    seen = hatched(with_band)
    assert len(seen) == 3
    assert [p.get_label() for p in seen].count("seen in the laser's band") == 1  # one entry
    # each envelope's outline about each of them too
    envelopes = [line for line in without.axes[0].get_lines() if line.get_label().startswith("d_")]
    assert envelopes
    assert len(with_band.axes[0].get_lines()) == len(without.axes[0].get_lines()) + 3 * len(
        envelopes
    )
    matplotlib.pyplot.close("all")
