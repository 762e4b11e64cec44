"""Tasks and constraints in YAML (``law: qp``): built from the registry, equal to the paper's and
the hqp mode's commands when configured like them, and every mistake named by its key path."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from servoqp.config.loader import scenario_from_mapping
from servoqp.config.schema import ScenarioConfig
from servoqp.config.stack import CONSTRAINT_SPECS, PYTHON_ONLY_TASKS, TASK_SPECS
from servoqp.constraints import CONSTRAINTS
from servoqp.exceptions import ConfigError
from servoqp.sim.scenario import build_scenario
from servoqp.tasks import TASKS

from paper_runs import CONFIGS

LAW15_AS_TASKS = {
    "law": "qp",
    "mode": "weighted",
    "damping": 0.0,
    "tasks": [
        {
            "type": "blend",
            "gain": 0.1,
            "d_start": 0.7,
            "d_end": 0.6,
            "a": {
                "type": "stack",
                "tasks": [
                    {"type": "visual_points"},
                    {"type": "joint", "joint": "q5", "target_deg": 0.0},
                ],
            },
            "b": {
                "type": "stack",
                "tasks": [{"type": "visual_points"}, {"type": "distance", "d0": 0.6}],
            },
        }
    ],
}


def load(name):
    return yaml.safe_load((CONFIGS / f"{name}.yaml").read_text())


def build(data):
    return build_scenario(scenario_from_mapping(data, "test.yaml"), base_dir=CONFIGS)


def errors_of(data):
    with pytest.raises(ConfigError) as info:
        build(data)
    return "\n".join(info.value.errors)


def run(data, duration):
    data["simulation"]["duration"] = duration
    built = build(data)
    return built.simulator().run(built.q0)


def test_every_registered_task_and_constraint_has_a_yaml_form():
    assert set(TASK_SPECS) | PYTHON_ONLY_TASKS == set(TASKS.names())
    assert not set(TASK_SPECS) & PYTHON_ONLY_TASKS
    assert set(CONSTRAINT_SPECS) == set(CONSTRAINTS.names())
    for name, spec in CONSTRAINT_SPECS.items():
        assert spec(type=name, **REQUIRED.get(name, {})).constraint_class() is CONSTRAINTS.get(
            name
        )


REQUIRED = {
    "obstacle_damper": {"d_influence": 0.7, "d_security": 0.6},
    "collision_damper": {"d_influence": 0.1, "d_security": 0.03},
    "acceleration_bounds": {"limits": [1.0]},
}


def test_law15_written_as_tasks_is_law15():
    """A blend of two stacks, weighted, in YAML: the closed form of (15), step by step."""
    paper = load("paper_method2")
    mine = load("paper_method2")
    mine["controller"] = LAW15_AS_TASKS
    a, b = run(paper, 45.0), run(mine, 45.0)
    assert np.max(a.log["mu"]) > 0.9  # the avoidance is in the window
    for column in ("v_cmd", "omega_cmd", "q1dot_cmd", "q5dot_cmd", "mu", "det_JT"):
        np.testing.assert_allclose(b.log[column], a.log[column], atol=1e-9)


def test_the_bundled_task_stack_is_the_hqp_mode():
    """configs/qp_task_stack.yaml: the hqp mode's hierarchy written task by task."""
    hqp = load("hqp_three_obstacles")
    hqp["controller"]["field_of_view_margin_px"] = None
    a, b = run(hqp, 30.0), run(load("qp_task_stack"), 30.0)
    assert np.sum(a.log["d"] < 0.7) > 50  # the damper rows were active
    for column in ("v_cmd", "omega_cmd", "q1dot_cmd", "q5dot_cmd", "phase"):
        np.testing.assert_array_equal(b.log[column], a.log[column])  # the same cascade


def test_the_clutter_controller_written_task_by_task():
    """configs/clutter.yaml's hqp with a detour, as a YAML stack: the detour's path, the
    centring below it live only during the detour (``during``), then qp_task_stack.yaml's."""
    hqp, mine = load("clutter"), load("clutter")
    detour = {"type": "detour", **hqp["controller"]["detour"], "priority": 0}
    gain = detour.pop("centring_gain")
    mine["controller"] = load("qp_task_stack")["controller"]
    for task in mine["controller"]["tasks"]:
        task["priority"] += 2
    mine["controller"]["tasks"][:0] = [
        detour,
        {"type": "pan_centring", "gain": gain, "priority": 1, "during": "detour"},
    ]
    a, b = run(hqp, 45.0), run(mine, 45.0)
    assert np.sum(a.log["e_detour"] > 0.0) > 300  # 3 s of detour at least
    assert np.sum(a.log["e_centring"] == 0.0) > 300  # ... and of centring idle, outside it
    for column in ("v_cmd", "omega_cmd", "q1dot_cmd", "q5dot_cmd"):
        np.testing.assert_array_equal(b.log[column], a.log[column])
    np.testing.assert_array_equal(b.log["e_pan_centring"], a.log["e_centring"])


def stack(*tasks, constraints=(), mode="hierarchy"):
    data = load("paper_method2")
    data["controller"] = {"law": "qp", "mode": mode, "tasks": list(tasks),
                          "constraints": list(constraints)}  # fmt: skip
    return data


VISUAL = {"type": "visual_points"}


@pytest.mark.parametrize(
    ("tasks", "expected"),
    [
        ([{"type": "fram", "frame": "x"}], "controller.tasks[0].type = 'fram': unknown."),
        ([{"type": "fram", "frame": "x"}], "Did you mean 'frame'?"),
        ([VISUAL, {"type": "damping", "gain": -1}], "controller.tasks[1].gain = -1"),
        ([VISUAL, {"type": "damping", "gian": 1}], "controller.tasks[1].gian: unknown key. Did you mean 'gain'?"),
        ([{"type": "joint", "joint": "q3", "target_deg": 0}],
         "servoqp_mobile_manipulator.urdf: no joint 'q3' among the inputs. Joints: q1 (arm_joint_1), q5 (arm_joint_5)."),
        ([{"type": "joint", "joint": "q5"}],
         "controller.tasks[0] (joint): give exactly one of target_deg and target."),
        ([{"type": "blend", "d_start": 0.7, "d_end": 0.6, "a": VISUAL, "b": {"type": "distance"}}],
         "controller.tasks[0].b.d0: missing"),
        ([{"type": "stack", "tasks": [VISUAL, {"type": "frame", "frame": "f", "target": {"position": [1, 2]}}]}],
         "controller.tasks[0].tasks[1].target.position"),
        ([{"type": "detour", "centring_gain": 1.0}, VISUAL],
         "centring_gain: the detour task holds the path alone; the target's centring is a level"),
    ],
)  # fmt: skip
def test_schema_errors_name_the_key_path(tasks, expected):
    assert expected in errors_of(stack(*tasks))


@pytest.mark.parametrize(
    ("data", "expected"),
    [
        (stack({"type": "frame", "frame": "camera_optical_fram", "target": "initial"}),
         "controller.tasks[0] (frame): "),
        (stack({"type": "frame", "frame": "camera_optical_fram", "target": "initial"}),
         "Did you mean 'camera_optical_frame'?"),
        (stack({"type": "obstacle_distance", "obstacle": 3, "d0": 0.5, "frame": "arm_link_1"}),
         "controller.tasks[0] (obstacle_distance): obstacle 3: the scene has 1 obstacle(s)"),
        (stack({"type": "posture", "target": "half_sitting"}), "no posture 'half_sitting'"),
        (stack(VISUAL, {"type": "damping", "priority": 1}, mode="weighted"),
         "controller.tasks[1].priority: tasks of different priorities need mode: hierarchy"),
        (stack(VISUAL, constraints=[{"type": "velocity_bounds", "limits": [1, 1]}]),
         "controller.constraints[0] (velocity_bounds): limits: one per input (4), got 2."),
        (stack(VISUAL, constraints=[{"type": "obstacle_damper", "d_influence": 0.5, "d_security": 0.6}]),
         "controller.constraints[0] (obstacle_damper): obstacle damper: need 0 < d_security < d_influence"),
        (stack(VISUAL, constraints=[{"type": "field_of_view", "priority": 0}], mode="weighted"),
         "controller.constraints[0].priority: soft rows need mode: hierarchy"),
        (stack({"type": "blend", "d_start": 0.6, "d_end": 0.7, "a": VISUAL, "b": VISUAL}),
         "controller.tasks[0] (blend): d_end (0.7 m) must be < d_start (0.6 m)."),
        (stack(VISUAL, {"type": "pan_centring", "priority": 1, "during": "detuor"}),
         "controller.tasks[1].during: no other task of the stack is named 'detuor' (the "
         "others: 'visual_points';"),
        (stack(VISUAL, {"type": "pan_centring", "priority": 1, "during": "pan_centring"}),
         "controller.tasks[1].during: no other task of the stack is named 'pan_centring'"),
        (stack({"type": "stack", "tasks": [VISUAL, {**VISUAL, "during": "visual_points"}]}),
         "tasks[1].during: only a task of the stack's own list may be gated on another"),
        (stack({**VISUAL, "name": "a", "during": "b"}, {**VISUAL, "name": "b", "during": "a"}),
         "during: the tasks wait on each other ('a' -> 'b' -> 'a'); break the cycle."),
    ],
)  # fmt: skip
def test_build_errors_name_the_key_path(data, expected):
    assert expected in errors_of(data)


def test_soft_constraints_and_acceleration_bounds_build_and_run():
    data = stack(
        {**VISUAL, "gain": 0.1},
        {"type": "joint", "joint": "q5", "target_deg": 0.0, "priority": 1},
        constraints=[
            {"type": "velocity_bounds"},
            {"type": "field_of_view", "margin_px": 30, "priority": 0},
            {"type": "acceleration_bounds", "limits": [0.5]},
        ],
    )
    result = run(data, 3.0)
    assert result.status == "completed"
    steps = np.diff(np.column_stack([result.log["v_cmd"], result.log["omega_cmd"]]), axis=0)
    assert np.all(np.abs(steps) <= 0.5 * 0.01 + 1e-9)


def test_every_key_of_the_schema_has_a_description_with_its_unit():
    """Every property of every scenario key is documented (the JSON schema editors read)."""
    schema = ScenarioConfig.model_json_schema(by_alias=True)
    missing = []
    for name, definition in schema["$defs"].items():
        for key, prop in definition.get("properties", {}).items():
            if key in ("type", "law"):
                continue  # the tag, documented by the model's own docstring
            if not prop.get("description"):
                missing.append(f"{name}.{key}")
    assert not missing, json.dumps(missing)


def test_the_key_reference_page_is_the_schema():
    """docs/configuration.md is generated from the schema: it must be current."""
    import subprocess
    import sys

    script = CONFIGS.parent / "scripts" / "config_reference.py"
    result = subprocess.run(
        [sys.executable, str(script), "--check"], capture_output=True, text=True, check=False
    )
    assert result.returncode == 0, result.stderr


def test_the_damper_speed_has_one_default():
    """The obstacle damper's ``xi``: 0.05 m/s in the schema, wherever a scenario omits it (the
    ``hqp`` preset, an ``obstacle_damper`` constraint); the Python class has none of its own
    (it had 0.5, ten times the schema's)."""
    import inspect

    from servoqp.config.base import DAMPER_XI
    from servoqp.config.schema import HQPConfig
    from servoqp.config.stack import ObstacleDamperSpec
    from servoqp.constraints import ObstacleDamper

    assert DAMPER_XI == 0.05
    assert HQPConfig().xi == DAMPER_XI
    spec = ObstacleDamperSpec(type="obstacle_damper", d_influence=0.7, d_security=0.6)
    assert spec.xi == DAMPER_XI
    xi = inspect.signature(ObstacleDamper).parameters["xi"]
    assert xi.default is inspect.Parameter.empty
