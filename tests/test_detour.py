"""The detour task: engaged only by an obstacle in the way, one side chosen and kept, the laser
point driven along the envelope while the arm centres the target; and the clutter controller
through a wall on which the damper alone deadlocks."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from servoqp.config.loader import scenario_from_mapping
from servoqp.exceptions import ConfigError
from servoqp.sim.scenario import build_scenario
from servoqp.tasks import ControlContext, DetourTask, PanCentringTask
from test_tasks import paper_detour

ROOT = Path(__file__).resolve().parents[1]
CLUTTER = ROOT / "configs" / "clutter.yaml"


def scenario(obstacles, *, detour=True, **initial):
    """configs/clutter.yaml with these obstacles and start."""
    data = yaml.safe_load(CLUTTER.read_text())
    data["scene"]["obstacles"] = [
        {"type": "circle", "center": list(c), "radius": r} for c, r in obstacles
    ]
    data["initial"] = {**data["initial"], **initial}
    if not detour:
        data["controller"].pop("detour")
    return build_scenario(scenario_from_mapping(data, "test"), CLUTTER.parent)


def step(sc, q=None):
    """The controller's step at ``q`` (default the start): its detour task and the command."""
    q = sc.q0 if q is None else q
    measurements = sc.sensors.measure(q, 0.0, "O0", True)
    command = sc.controller.step(measurements)
    task = next(t for t in sc.controller.tasks if isinstance(t, DetourTask))
    return task, measurements, command


def o0_velocity(measurements, qdot):
    """The velocity of the laser's reference point O0 in the base frame (the unicycle's)."""
    px, py = measurements.obstacles[0].reference_point
    return np.array([qdot[0] - py * qdot[1], px * qdot[1]])


def campaign_scene(campaign: str, index: int, duration: float | None = None):
    """Scene ``index`` of configs/campaigns/<campaign>.yaml under its clutter controller."""
    from servoqp.campaigns.campaign import plan
    from servoqp.campaigns.spec import load_campaign

    spec, base = load_campaign(ROOT / "configs" / "campaigns" / f"{campaign}.yaml")
    job = next(
        j
        for j in plan(spec, base, scenes=index + 1, controllers=["clutter"]).jobs
        if j.scene == index and not j.obstacle_free
    )
    mapping = copy.deepcopy(job.mapping)
    if duration is not None:
        mapping["simulation"]["duration"] = duration
    return build_scenario(scenario_from_mapping(mapping, f"scene {index}"), Path(job.base_dir))


def test_an_obstacle_beside_the_way_starts_no_detour():
    # O0 at (1.0, 7.0): an obstacle 0.65 m away on its left, a little behind; the target ahead
    sc = scenario([((0.8, 7.0 + 0.62 + 0.2), 0.2)])
    task, m, command = step(sc)
    assert m.obstacles[0].d < task.d_engage
    assert not task.active
    assert task.side == 0
    assert command.diagnostics["e_detour"] == 0.0


def test_an_obstacle_in_the_way_is_passed_on_the_side_towards_the_target():
    # squarely ahead of O0 (1.0, 7.0), a little right of the line to the target: pass left
    sc = scenario([((1.0 + 0.65 + 0.2, 6.95), 0.2)])
    task, m, command = step(sc)
    assert task.active
    n = m.obstacles[0].normal
    u = o0_velocity(m, command.qdot)
    assert math.hypot(*u) == pytest.approx(task.speed, rel=1e-6)
    # along the tangent, pulled out by normal_gain (d_follow - d) per unit of tangent
    tangent = task.side * np.array([-n[1], n[0]])
    pull = task.normal_gain * (task.d_follow - m.obstacles[0].d)
    expected = (tangent + pull * n) / math.hypot(1.0, pull)
    np.testing.assert_allclose(u / task.speed, expected, atol=1e-6)
    assert u[1] > 0.0  # left, where the target is (the obstacle's centre is right of the line)


def test_the_arm_centres_the_target_during_a_detour_one_level_below_its_path():
    sc = scenario([((1.0 + 0.65 + 0.2, 6.95), 0.2)], joints_deg={"q1": 80.0, "q5": 0.0})
    task, m, command = step(sc)
    assert task.active
    centring = centring_task(sc)
    assert (task.priority, centring.priority) == (0, 1)
    assert centring.during is task
    e1 = float(centring.l_vec @ (m.s - centring.interaction.s_star))
    assert abs(e1) > 0.01
    context = ControlContext(sc.robot, m)
    row = centring.l_vec @ centring.interaction.L_red(m.s, m.depths) @ context.camera_jacobian()
    assert float(row @ command.qdot) == pytest.approx(-centring.gain * e1, rel=1e-6)
    u = o0_velocity(m, command.qdot)  # and the path above it met as asked
    assert math.hypot(*u) == pytest.approx(task.speed, rel=1e-6)


def test_outside_a_detour_the_centring_level_is_idle_and_the_stack_is_hqps():
    # no obstacle in the way: the centring contributes nothing, the command is hqp's own
    far = [((1.0, 7.0 + 2.5), 0.2)]
    sc = scenario(far, joints_deg={"q1": 80.0, "q5": 0.0})
    task, m, command = step(sc)
    assert not task.active
    assert not ControlContext(sc.robot, m).value_of(centring_task(sc)).active
    plain = scenario(far, detour=False, joints_deg={"q1": 80.0, "q5": 0.0})
    np.testing.assert_array_equal(command.qdot, plain.controller.step(m).qdot)


def centring_task(sc):
    """The clutter controller's centring level, below its detour."""
    return next(t for t in sc.controller.tasks if isinstance(t, PanCentringTask))


def test_at_a_corner_of_two_envelopes_the_side_is_the_one_that_leads_out():
    # O0 at (1.0, 7.0). Ahead, an obstacle 0.66 m away, centred a hair left of the line (so that
    # its tangent towards the target leads right); a second one down-right, whose envelope
    # that tangent runs into. The side chosen is left, away from both.
    ahead = ((1.0 + 0.66 + 0.2, 7.02), 0.2)
    right = ((1.45, 7.0 - 0.9), 0.2)
    sc = scenario([ahead, right])
    task, m, command = step(sc)
    assert task.active
    assert o0_velocity(m, command.qdot)[1] > 0.0
    alone = scenario([ahead])
    _, m_alone, command_alone = step(alone)
    assert o0_velocity(m_alone, command_alone.qdot)[1] < 0.0  # without the second: right


def test_the_side_is_kept_until_the_detour_ends_and_forgotten_after():
    task = paper_detour(scenario([]))
    task.side, task.active = -1, True
    task.reset()
    assert (task.side, task.active) == (0, False)


def test_a_detour_refuses_what_it_cannot_do():
    with pytest.raises(ConfigError, match="d_follow <= d_engage <= d_release"):
        paper_detour(scenario([]), d_engage=0.7, d_follow=0.8)
    data = yaml.safe_load((ROOT / "configs" / "panda_camera.yaml").read_text())
    data["controller"]["tasks"].append({"type": "detour", "priority": 0})
    with pytest.raises(ConfigError, match=r"controller\.tasks\[\d+\] \(detour\): needs"):
        build_scenario(scenario_from_mapping(data, "panda"), ROOT / "configs")


def test_the_clutter_scene_the_damper_alone_deadlocks_and_the_detour_passes():
    data = yaml.safe_load(CLUTTER.read_text())
    bare = copy.deepcopy(data)
    bare["controller"].pop("detour")
    plain = build_scenario(scenario_from_mapping(bare, "hqp"), CLUTTER.parent)
    stuck = plain.simulator().run(plain.q0)
    assert stuck.status == "stalled"
    assert stuck.log["feature_error"][-1] > 0.5
    sc = build_scenario(scenario_from_mapping(data, "clutter"), CLUTTER.parent)
    result = sc.simulator().run(sc.q0)
    log = result.log
    assert result.status == "completed"
    assert log["feature_error"][-1] < 0.05
    assert np.all(log["visible"] == 1.0)
    assert np.nanmin(log["d_true_O0"]) > 0.6 - 1e-3  # the damper's d_security, from O0
    assert np.nanmin(log["clearance"]) > 0.2
    went_round = log["e_detour"] > 0.0
    assert 0.02 < went_round.mean() < 0.5  # a detour, then the visual task alone


def test_an_obstacle_met_again_at_once_is_passed_on_the_same_side():
    """Scene 74 of the bundled campaign: three obstacles in a cluster. The detour ends past the
    lower one and starts again at once on it; choosing the side afresh there sent the base back
    round the whole cluster, where the pan joint reached its limit and the run stalled. Kept, the
    side takes it past, and the run converges."""
    sc = campaign_scene("clutter", 74)
    task = next(t for t in sc.controller.tasks if isinstance(t, DetourTask))
    sides = []
    original = task.evaluate

    def evaluate(context):
        value = original(context)
        if task.active and (not sides or sides[-1] != task.side):
            sides.append(task.side)
        return value

    task.evaluate = evaluate
    result = sc.simulator().run(sc.q0)
    assert result.status == "completed"
    assert result.log["feature_error"][-1] < 0.05
    assert len(set(sides)) == 1  # one side, through every detour of the run


TIAGO = ROOT / "configs" / "tiago_clutter.yaml"


def tiago(duration: float, **changes):
    """configs/tiago_clutter.yaml run for ``duration`` s, with changes of its controller."""
    data = yaml.safe_load(TIAGO.read_text())
    data["simulation"]["duration"] = duration
    data["controller"].update(changes)
    return build_scenario(scenario_from_mapping(data, "tiago"), TIAGO.parent)


def test_the_detour_takes_any_robot_round_the_wall():
    """TIAGo (a unicycle base, a head camera, a laser on its base) before the wall of
    configs/clutter.yaml: its detour level goes round, the damper keeps d_security, and the
    head camera reaches its desired image (31.8 s); without the level, the base stops on the
    wall (the damper alone: stalled)."""
    built = tiago(45.0)
    result = built.simulator().run(built.q0)
    log = result.log
    assert result.status == "completed", result.message
    assert log["feature_error"][-1] < 0.05
    assert np.nanmin(log["d"]) > 0.6 - 2e-3  # the damper's d_security, from P
    engaged = log["e_detour"] > 0.0
    assert engaged.sum() > 200  # going round for several seconds
    assert np.all(log["visible"] == 1.0)  # the pan kept the target in view
    # the base went round the wall's end, not through it (the obstacles at x = 4.5 m, y
    # 6.45-7.65 m, radius 0.25 m), and on to the far side
    alongside = np.abs(log["x"] - 4.5) < 0.25
    assert alongside.any()
    assert np.all((log["y"][alongside] < 6.45 - 0.25) | (log["y"][alongside] > 7.65 + 0.25))
    assert log["x"][-1] > 9.0
    stack = yaml.safe_load(TIAGO.read_text())["controller"]["tasks"]
    plain = tiago(45.0, tasks=[{**t, "priority": t["priority"] - 1} for t in stack[1:]])
    alone = plain.simulator().run(plain.q0)
    assert alone.status == "stalled"
    assert np.max(alone.log["x"]) < 4.5 - 0.25 - 0.6 + 0.2  # before the wall's envelope


def test_a_detour_point_on_the_wheels_axis_is_refused():
    """P must move sideways with the base, as the paper's O0: on a unicycle's axle it cannot."""
    data = yaml.safe_load(TIAGO.read_text())
    data["sensors"]["laser"]["reference_point"] = [-0.2, 0.0]  # the base's centre
    with pytest.raises(ConfigError, match=r"detour\): .*cannot move sideways .*reference_point"):
        build_scenario(scenario_from_mapping(data, "tiago"), TIAGO.parent)


def run_case(
    name: str, duration: float | None = None, campaign: str = "clutter", reference: str = "O0"
):
    """A reproducer of tests/cases/, run (``duration`` s: default its own), and its row as
    ``campaign`` judges it (``d`` measured from the laser's ``reference``)."""
    from servoqp.campaigns.runs import evaluate
    from servoqp.campaigns.spec import load_campaign
    from servoqp.config.loader import load_scenario

    case = ROOT / "tests" / "cases" / f"{name}.yaml"
    config = load_scenario(case)
    if duration is not None:
        simulation = config.simulation.model_copy(update={"duration": duration})
        config = config.model_copy(update={"simulation": simulation})
    built = build_scenario(config, case.parent, case)
    result = built.simulator().run(built.q0)
    spec, _ = load_campaign(campaign)
    return result, evaluate(result.log, result.status, built.params.dt, spec.success, reference)


def test_an_obstacle_beside_the_goal_starts_no_detour_and_the_run_converges():
    """tests/cases/clutter_obstacle_by_goal_cycle.yaml: the base slides along an obstacle's
    envelope by the goal, the target straight ahead (``g . n`` about 0): no detour engages on
    an obstacle the target only grazes, and the error settles (it cycled, 0.02 to 0.09)."""
    result, row = run_case("clutter_obstacle_by_goal_cycle", duration=130.0)  # of its 240
    assert result.status == "completed", result.message
    assert row["reason"] == "", row
    error = result.log["feature_error"]
    late = result.log["t"] > 90.0
    assert np.nanmax(error[late]) < 0.05  # no saw-tooth
    assert np.nanmin(result.log["d"]) > 0.6 - 1e-3


def test_a_corner_on_the_edge_of_d_engage_is_passed_without_chattering():
    """tests/cases/clutter_narrow_pair_stall.yaml (a scene the project had not seen): the
    followed envelope flipped with an obstacle on the edge of ``d_engage`` at every step and the
    base chattered, stalled; judged as the clutter campaign judges a run, it now succeeds."""
    result, row = run_case("clutter_narrow_pair_stall")
    assert result.status == "completed", result.message
    assert row["reason"] == "", row
    assert row["success"] == 1
    assert np.nanmin(result.log["d"]) > 0.6 - 1e-3  # d_security, from O0


def test_the_side_is_judged_by_the_envelope_the_base_would_follow():
    """O0 at (1.0, 7.0) just below an obstacle that is a little in the way of the target (east),
    a second one beyond it towards the target, their envelopes overlapping (TIAGo's scene 24 of
    its clutter campaign). The first obstacle's tangent towards the target leads into the
    second's envelope, and the base would go on along that one, still towards the target: the
    detour goes east. Judged by the first tangent alone it went back west, round the whole
    cluster, into the corner between it and the obstacle behind (a stall)."""
    sc = scenario([((1.10, 7.85), 0.2), ((1.80, 7.89), 0.2)])
    task, m, command = step(sc)
    assert task.active
    assert m.obstacles[0].d < task.d_engage < m.obstacles[1].d < task.d_release
    u = o0_velocity(m, command.qdot)
    assert math.hypot(*u) == pytest.approx(task.speed, rel=1e-6)
    assert u[0] > 0.9 * task.speed  # east, towards the target


def test_a_head_at_its_limit_leaves_the_detour_its_path():
    """Where TIAGo stalled in its clutter campaign's scene 6: the base turned 79 deg from the
    target, going round a cluster at d_security, its head's pan at its -75 deg limit. The
    detour level's centring row could then only turn the base, and the level's least squares
    traded the path for it: the command was zero. The path alone at its level, the centring
    below it, the path is met: P moves along the envelope, the target still in the image."""
    sc = campaign_scene("tiago_clutter", 6)
    q = sc.q0.copy()
    theta = 1.3823  # rad, the stalled run's pose
    q[:5] = [1.0638, 0.0328, math.cos(theta), math.sin(theta), -1.309]
    assert sc.robot.input_names[2] == "qdot_head_1_joint"
    limits = sc.robot.position_limits()
    assert limits.names == ("head_1_joint",)
    assert q[4] == pytest.approx(limits.lower[0], abs=1e-3)  # -75 deg
    m = sc.sensors.measure(q, 0.0, sc.controller.distance_reference, True)
    task = next(t for t in sc.controller.tasks if isinstance(t, DetourTask))
    task.active, task.side = True, -1  # going round, on the stalled run's side
    command = sc.controller.step(m)
    assert m.visible
    obstacle = m.obstacles[0]
    assert obstacle.d == pytest.approx(0.6, abs=1e-3)  # at d_security
    centring = centring_task(sc)
    e1 = float(centring.l_vec @ (m.s - centring.interaction.s_star))
    assert abs(e1) > 0.05  # not centred, and the pan cannot centre it
    n = obstacle.normal
    u = task.side * np.array([-n[1], n[0]]) + task.normal_gain * (task.d_follow - obstacle.d) * n
    u /= np.linalg.norm(u)
    J_P = sc.robot.planar_point_jacobian(q, task.laser_frame, obstacle.reference_point)
    moved = J_P @ command.qdot
    assert np.linalg.norm(moved) > 0.9 * task.speed  # the stalled run's: 2e-5 m/s
    assert float(moved @ u) > 0.99 * np.linalg.norm(moved)  # along the path
    assert command.qdot[2] >= -1e-9  # the pan not pushed past its limit


def test_the_pioneer_keeps_its_target_in_view_where_the_damper_bends_the_path():
    """Scene 69 of the Pioneer's clutter campaign lost its target for 0.3 s while going round:
    a damper row bent the detour's path (the level's residual up to 0.11), and the centring
    row, in the same level in the path's null space, made up for the motion the path asked,
    not the one the base was given. A level below the path it makes up for the latter: the
    target stays in the image throughout, and the run converges."""
    from servoqp.campaigns.runs import evaluate
    from servoqp.campaigns.spec import load_campaign

    sc = campaign_scene("pioneer_clutter", 69, duration=40.0)
    result = sc.simulator().run(sc.q0)
    log = result.log
    going_round = log["e_detour"] > 0.0
    bent = going_round & (log["active_obstacle_damper"] > 0.0) & (log["r_level1"] > 0.05)
    assert np.sum(bent) > 10  # the case: the path not met, a damper row binding
    assert np.all(log["visible"] == 1.0)
    spec, _ = load_campaign(ROOT / "configs" / "campaigns" / "pioneer_clutter.yaml")
    row = evaluate(log, result.status, sc.params.dt, spec.success, "P")
    assert row["success"] == 1, row


def test_tiago_goes_round_where_its_head_stopped_it():
    """Scene 6 of TIAGo's clutter campaign ran into the deadlock above at 8.7 s and stalled
    (28.7 s); it now goes round the cluster, the target in view throughout."""
    sc = campaign_scene("tiago_clutter", 6, duration=45.0)
    result = sc.simulator().run(sc.q0)
    log = result.log
    assert result.status == "completed", result.message
    assert np.all(log["visible"] == 1.0)
    assert np.nanmin(log["d"]) > 0.6 - 2e-3
    assert log["x"][-1] > 3.63 + 0.11  # past the farthest obstacle


def test_the_detour_goes_through_a_gap_its_envelopes_close():
    """tests/cases/tiago_clutter_slot_stall.yaml, TIAGo's one failure on the first 100 scenes of
    its clutter campaign: past a cluster the laser's point comes between two obstacles whose
    envelopes overlap (their surfaces 1.27 m apart: passable at d_security, 0.6 m, not at
    d_follow, 0.65 m). Their normals at P nearly oppose, and the envelope followed flipped
    between them at every step (a third obstacle on the edge of d_release decided which one's
    tangent led away), the base chattering to a stall at 37.6 s. The detour now keeps to the
    envelope it follows through such a gap: the run converges, judged as the campaign judges
    it, without chattering, the point held beyond d_security."""
    result, row = run_case("tiago_clutter_slot_stall", 60.0, "tiago_clutter", "P")
    assert result.status == "completed", result.message
    assert row["success"] == 1, row
    assert row["chatter_per_s"] == 0.0
    assert np.nanmin(result.log["d"]) > 0.6 - 2e-3  # d_security, from P
    # through the gap: the base crosses the segment between the two obstacles' centres
    a, b = np.array([4.092351, 0.78692]), np.array([4.969257, -0.700303])
    path = np.column_stack([result.log["x"], result.log["y"]])
    side = np.sign((b[0] - a[0]) * (path[:, 1] - a[1]) - (b[1] - a[1]) * (path[:, 0] - a[0]))
    crossing = np.flatnonzero(side[:-1] != side[1:])
    along = [float((path[k] - a) @ (b - a) / ((b - a) @ (b - a))) for k in crossing]
    assert any(0.0 < t < 1.0 for t in along), along
