"""Your own task and constraint types in scenario files (``type: package.module:Class``, or an
entry point), and the API reference page.

The example of docs/qp.md, "Your own task in YAML", is run as the page gives it: its module and
its scenario are copied from the page, and the run is checked against what the page says.
"""

from __future__ import annotations

import csv
import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import get_args

import numpy as np
import pytest

from servoqp.config import plugins
from servoqp.config.loader import scenario_from_mapping
from servoqp.config.stack import CONSTRAINT_SPECS, TASK_SPECS, ConstraintSpec, TaskSpec
from servoqp.exceptions import ServoqpError
from servoqp.runs.runner import load
from servoqp.sim.scenario import build_scenario

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "qp.md"
EXAMPLE = re.compile(r"<!-- example file: ([\w.]+) -->\n```\w*\n(.*?)```", re.S)
SERVOQP = Path(sys.executable).with_name("servoqp")


def example_files() -> dict[str, str]:
    """The files of the page's example, by name, as the page gives them."""
    return dict(EXAMPLE.findall(PAGE.read_text()))


@pytest.fixture
def example(tmp_path: Path) -> Path:
    """The page's module and scenario, written to a folder of their own."""
    files = example_files()
    assert set(files) == {"my_tasks.py", "reach.yaml"}
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    return tmp_path


def servoqp(folder: Path, *args: str) -> subprocess.CompletedProcess[str]:
    """The CLI, run in ``folder`` with it on PYTHONPATH, as the page says."""
    env = os.environ | {"PYTHONPATH": str(folder)}
    return subprocess.run(
        [str(SERVOQP), *args], cwd=folder, env=env, capture_output=True, text=True, timeout=120
    )


def heights(folder: Path, out: Path) -> tuple[np.ndarray, list[dict[str, str]]]:
    """The tool's world height at every logged step, and the log's rows."""
    rows = list(csv.DictReader((out / "log.csv").open()))
    robot = load(folder / "reach.yaml").robot
    joints = [key for key in rows[0] if key.startswith("q_")]
    z = [robot.point_position(np.array([float(r[j]) for j in joints]), "tool0")[2] for r in rows]
    return np.array(z), rows


def test_the_documented_example_runs_and_does_what_the_page_says(example, monkeypatch):
    result = servoqp(example, "run", "reach.yaml", "--out", "out")
    assert result.returncode == 0, result.stderr + result.stdout
    assert "reach_down: completed" in result.stdout
    monkeypatch.syspath_prepend(str(example))
    z, rows = heights(example, example / "out")
    floor, target = -0.2, -0.3
    assert z[0] > floor + 0.1  # it starts well above the table
    assert z.min() >= floor - 1e-6  # never under it (the hard constraint)
    assert abs(z[-1] - floor) < 0.01  # it ends on it
    final_error = float(rows[-1]["e_HeightTask"])
    assert final_error == pytest.approx(z[-1] - target, abs=1e-9)  # the log's e is the task's
    assert final_error == pytest.approx(0.1, abs=0.01)  # the 0.1 m the table leaves
    assert any(int(r["active_inequality"]) for r in rows[-50:])  # the floor's row holds it


def test_the_entry_point_names_work_once_a_package_declares_them(example):
    info = example / "my_tasks-1.0.dist-info"  # what pip install writes for the page's package
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: my-tasks\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(
        "[servoqp.tasks]\nheight = my_tasks:HeightTask\n\n"
        "[servoqp.constraints]\nfloor = my_tasks:Floor\nframe = my_tasks:Floor\n"
    )
    scenario = (example / "reach.yaml").read_text()
    short = scenario.replace('"my_tasks:HeightTask"', "height").replace(
        '"my_tasks:Floor"', "floor"
    )
    assert short != scenario
    (example / "short.yaml").write_text(short)
    result = servoqp(example, "check", "short.yaml")
    assert result.returncode == 0, result.stderr + result.stdout
    # a built-in name means the built-in type: the entry point 'frame' is never read
    (example / "builtin.yaml").write_text(
        short.replace("- {type: joint_limits}", "- {type: joint_limits, frame: tool0}")
    )
    result = servoqp(example, "check", "builtin.yaml")
    assert result.returncode == 2
    assert "controller.constraints[0].frame: unknown key" in result.stderr + result.stdout


# ------------------------------------------------------------------------------ refusals
MODULE = """
import numpy as np
from servoqp.tasks import Task, TaskValue
from servoqp.terms import Bounds, Inequality


class Shape(Task):
    def __init__(self, rows: int = 1, nan: bool = False, fail: bool = False, **kwargs):
        super().__init__(**kwargs)
        self.rows, self.nan, self.fail = rows, nan, fail

    def evaluate(self, context):
        if self.fail:
            raise ZeroDivisionError("my bug")
        e = np.full(self.rows, np.nan if self.nan else 0.1)
        return TaskValue.of(e, np.zeros((1, context.nu)))


class NeedsLaser(Task):
    needs = ("laser",)

    def evaluate(self, context):
        return TaskValue.of(0.0, np.zeros((1, context.nu)))


class BadNeeds(NeedsLaser):
    needs = ("sonar",)


class OnlyBounds:
    def __init__(self, limit: float):
        self.limit = limit

    def bounds(self, context):
        return Bounds(-np.full(context.nu, self.limit), np.full(context.nu, self.limit))


class Rows:
    def inequality(self, context):
        return Inequality(np.ones((1, context.nu)), np.ones(1))


class NotAConstraint:
    pass
"""


@pytest.fixture
def module(tmp_path, monkeypatch):
    """A module of test types, importable under a name of this test's own."""
    name = f"servoqp_test_types_{os.getpid()}_{abs(hash(tmp_path)) % 10**8}"
    (tmp_path / f"{name}.py").write_text(textwrap.dedent(MODULE))
    (tmp_path / f"{name}_broken.py").write_text("import no_such_dependency_of_servoqp\n")
    (tmp_path / f"{name}_raises.py").write_text("raise RuntimeError('import-time bug')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    return name


def ur5(tasks, constraints=()):
    return {
        "name": "own_types",
        "robot": {"type": "urdf", "example_robot_data": "ur5"},
        "initial": {"posture": "neutral"},
        "controller": {"law": "qp", "tasks": tasks, "constraints": list(constraints)},
    }


def refusal(data):
    with pytest.raises(ServoqpError) as info:
        build_scenario(scenario_from_mapping(data, "own.yaml"), ROOT)
    return str(info.value)


POSTURE = {"type": "posture", "target": "neutral"}


@pytest.mark.parametrize(
    ("task", "said"),
    [
        ({"type": "no_such_package_xyz.tasks:Height"},
         "controller.tasks[0].type = 'no_such_package_xyz.tasks:Height': no module "
         "'no_such_package_xyz' to import. Install the package that holds it, or put its folder "
         "on PYTHONPATH"),
        ({"type": "{m}_broken:X"}, "importing '{m}_broken' failed: No module named "
         "'no_such_dependency_of_servoqp'"),
        ({"type": "{m}_raises:X"}, "importing '{m}_raises' raised RuntimeError: import-time bug"),
        ({"type": "{m}:Missing"}, "module '{m}' has no 'Missing'"),
        ({"type": "{m}:np"}, "'np' is not a class"),
        ({"type": "{m}:Rows"}, "Rows is not a task (a subclass of servoqp.tasks.Task"),
        ({"type": "a b:C"}, "'a b:C': not an import path"),
        ({"type": "{m}:Shape", "rwos": 2}, "controller.tasks[0] ({m}:Shape): rwos: unknown key. "
         "Did you mean 'rows'? Allowed keys here: rows, nan, fail, during, gain, name, priority, weight."),
        ({"type": "{m}:Shape", "rows": "many"}, "rows = 'many': Input should be a valid integer"),
        ({"type": "{m}:Shape", "gain": -1}, "controller.tasks[0].gain = -1: Input should be "
         "greater than 0"),
        ({"type": "{m}:Shape", "rows": 2}, "controller.tasks[0] (Shape): evaluate(context) gave "
         "e of shape (2,) and J of shape (1, 6); a task of k rows gives e (k,) and J (k, 6)"),
        ({"type": "{m}:Shape", "nan": True}, "(Shape): evaluate(context) gave a NaN or an "
         "infinity in e, J or de/dt"),
        ({"type": "{m}:Shape", "fail": True}, "(Shape): its evaluate(context) raised "
         "ZeroDivisionError: my bug"),
        ({"type": "{m}:NeedsLaser"}, "needs a laser"),
        ({"type": "{m}:BadNeeds"}, "unknown needs ['sonar']. Allowed: laser, target, camera"),
    ],
)  # fmt: skip
def test_a_task_of_your_own_that_cannot_be_used_is_refused_with_its_key_path(module, task, said):
    task = {k: v.replace("{m}", module) if isinstance(v, str) else v for k, v in task.items()}
    assert said.replace("{m}", module) in refusal(ur5([task, POSTURE]))


@pytest.mark.parametrize(
    ("constraint", "said"),
    [
        ({"type": "{m}:NotAConstraint"}, "controller.constraints[0].type = '{m}:NotAConstraint':"
         " NotAConstraint is not a constraint: it has neither bounds(context) nor "
         "inequality(context)"),
        ({"type": "{m}:OnlyBounds"}, "controller.constraints[0] ({m}:OnlyBounds): limit: "
         "missing."),
        ({"type": "{m}:OnlyBounds", "limit": 1.0, "priority": 1}, "priority: a level holds rows, "
         "and this constraint has only bounds(context)"),
        ({"type": "{m}:Rows", "extra": 1}, "extra: unknown key. Allowed keys here: priority."),
    ],
)  # fmt: skip
def test_a_constraint_of_your_own_that_cannot_be_used_is_refused(module, constraint, said):
    constraint = {k: v.replace("{m}", module) if isinstance(v, str) else v
                  for k, v in constraint.items()}  # fmt: skip
    assert said.replace("{m}", module) in refusal(ur5([POSTURE], [constraint]))


def test_constraints_of_your_own_bound_the_command_and_add_rows(module):
    data = ur5([POSTURE | {"target": "initial"}, {"type": f"{module}:Shape", "priority": 1}],
               [{"type": f"{module}:OnlyBounds", "limit": 0.5},
                {"type": f"{module}:Rows", "priority": 0}])  # fmt: skip
    scenario = build_scenario(scenario_from_mapping(data, "own.yaml"), ROOT)
    controller = scenario.controller
    assert [type(t).__name__ for t in controller.tasks] == ["PostureTask", "Shape"]
    assert controller.tasks[1].name == "Shape"  # an unregistered class: named by the YAML type


def test_an_unknown_type_lists_the_built_in_ones_once_and_says_how_to_give_your_own():
    message = refusal(ur5([{"type": "postur"}]))
    assert "controller.tasks[0].type = 'postur': unknown. Did you mean 'posture'?" in message
    listed = message.split("Allowed: ")[1]
    assert listed.count("posture") == 1
    assert "Plugin" not in listed
    assert (
        'or your own class, package.module:Class (docs/qp.md, "Your own task in YAML")' in listed
    )
    message = refusal(ur5([POSTURE], [{"type": "joint_limit"}]))
    assert "controller.constraints[0].type = 'joint_limit': unknown. Did you mean" in message


def test_every_built_in_spec_answers_to_its_registry_name():
    """The union's tags are the specs' ``type`` literals (the discriminator picks by them)."""

    def tags(union):
        members = get_args(get_args(union)[0])
        return {get_args(m)[1].tag: get_args(m)[0] for m in members}

    task_tags, constraint_tags = tags(TaskSpec), tags(ConstraintSpec)
    assert task_tags.pop("PluginTaskSpec").__name__ == "PluginTaskSpec"
    assert constraint_tags.pop("PluginConstraintSpec").__name__ == "PluginConstraintSpec"
    assert task_tags == TASK_SPECS
    assert constraint_tags == CONSTRAINT_SPECS


def test_a_plugin_type_is_recognised_by_its_colon_or_an_entry_point():
    assert plugins.is_plugin("pkg.mod:Task", plugins.TASK_GROUP)
    assert not plugins.is_plugin("frame", plugins.TASK_GROUP)  # no package declares it here
    assert not plugins.is_plugin(3, plugins.TASK_GROUP)


# ------------------------------------------------------------------------- the API page
def test_the_api_reference_is_generated_from_the_current_docstrings():
    result = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "api_reference.py"), "--check"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert result.returncode == 0, result.stdout + result.stderr


def test_the_api_reference_lists_each_public_name_of_its_modules():
    page = (ROOT / "docs" / "api.md").read_text()
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import api_reference
    finally:
        sys.path.remove(str(ROOT / "scripts"))
    for module in api_reference.MODULES:
        assert f"## `{module}`" in page
    for name in ("Task", "TaskValue", "ControlContext", "RobotModel", "HierarchicalQP"):
        assert f"### `{name}(" in page
