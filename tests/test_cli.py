"""The command line's ``check``, ``list`` and ``schema``: exit codes, messages, outputs."""

from __future__ import annotations

import csv
import json
import re

import pytest
import yaml

from test_run_outputs import servoqp

from paper_runs import CONFIGS
from pictures import PADDING_ROWS, blank_rows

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


def test_the_exported_schema_accepts_the_bundled_scenarios_and_refuses_mistakes(tmp_path):
    """What an editor checks with the JSON schema is what the loader checks."""
    import jsonschema

    out = tmp_path / "servoqp.schema.json"
    result = servoqp("schema", "--out", out)
    assert result.returncode == 0, result.stderr
    schema = json.loads(out.read_text())
    validator = jsonschema.Draft202012Validator(schema)
    for path in BUNDLED:
        data = yaml.safe_load(path.read_text())
        assert not list(validator.iter_errors(data)), path.name
    laws = json.dumps(schema["$defs"])
    for law in ("method1", "law15", "law16", "paper15-qp", "paper16-qp", "hqp", "qp"):
        assert f'"{law}"' in laws
    for mistake in (
        {"controller": {"lamda": 0.2}},  # an unknown key of a paper law
        {"simulation": {"dt": -0.01}},  # a value out of range
    ):
        data = yaml.safe_load((CONFIGS / "paper_method2.yaml").read_text())
        for section, values in mistake.items():
            data[section].update(values)
        assert list(validator.iter_errors(data))
    stack = yaml.safe_load((CONFIGS / "qp_task_stack.yaml").read_text())
    stack["controller"]["tasks"][1]["gian"] = 1.0  # an unknown key of a task
    assert list(validator.iter_errors(stack))
    arm = yaml.safe_load((CONFIGS / "panda_camera.yaml").read_text())
    arm["robot"]["locked"] = {}  # an unknown key of any robot
    assert list(validator.iter_errors(arm))


def short(tmp_path, name, **controller):
    data = yaml.safe_load((CONFIGS / "paper_method2.yaml").read_text())
    data["name"] = name
    data["simulation"]["duration"] = 4.0
    data["controller"].update(controller)
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_compare_writes_a_table_figures_and_each_run(tmp_path):
    a = short(tmp_path, "closed_form")
    b = short(tmp_path, "as_a_qp", law="paper15-qp")
    out = tmp_path / "cmp"
    result = servoqp("compare", a, b, "--out", out, "--quiet")
    assert result.returncode == 0, result.stderr
    assert {p.name for p in out.iterdir()} >= {"compare.md", "compare.csv", "figures", "runs"}
    table = (out / "compare.md").read_text()
    assert "| closed_form | `law15` |" in table
    assert "| as_a_qp | `paper15-qp` |" in table
    with (out / "compare.csv").open() as handle:
        rows = {row["scenario"]: row for row in csv.DictReader(handle)}
    for label in ("closed_form", "as_a_qp"):
        summary = json.loads((out / "runs" / label / "summary.json").read_text())
        assert (
            float(rows[label]["final_feature_error"]) == summary["metrics"]["final_feature_error"]
        )
    # law (15) and its QP agree, so the two rows do too
    assert float(rows["closed_form"]["final_feature_error"]) == pytest.approx(
        float(rows["as_a_qp"]["final_feature_error"]), rel=1e-6
    )
    assert {p.name for p in (out / "figures").iterdir()} == {
        "feature_error.png",
        "distance.png",
        "v_cmd.png",
        "omega_cmd.png",
        "paths.png",
        "error_e_prime.png",  # paper15-qp is a task stack: its task e' of (14)
    }
    # a long, flat path at equal scale: no empty band above or below it
    assert blank_rows(out / "figures" / "paths.png") <= PADDING_ROWS


def test_compare_checks_every_config_before_running_any(tmp_path):
    good = short(tmp_path, "good")
    bad = short(tmp_path, "bad", lamda=1.0)
    out = tmp_path / "never"
    result = servoqp("compare", good, bad, "--out", out)
    assert result.returncode == 2
    assert "controller.lamda: unknown key" in result.stderr
    assert "Traceback" not in result.stderr
    assert not out.exists()


# Every output path a verb takes, with what it must be, and a valid call around it.
OUTPUTS = {
    ("run", "--out"): ("directory", lambda p: ["run", str(CONFIGS / "paper_method1.yaml"), "--out", p, "--quiet", "--no-figures"]),
    ("show", "--html"): ("file", lambda p: ["show", "runs/none", "--html", p]),
    ("compare", "--out"): ("directory", lambda p: ["compare", str(CONFIGS / "paper_method1.yaml"), "--out", p, "--quiet", "--no-figures"]),
    ("schema", "--out"): ("file", lambda p: ["schema", "--out", p]),
    ("campaign", "--out"): ("directory", lambda p: ["campaign", str(CONFIGS / "campaigns" / "clutter.yaml"), "--out", p, "--quiet"]),
    ("marker", "--out"): ("file", lambda p: ["marker", "--out", p]),
}  # fmt: skip


def test_every_output_option_of_every_verb_is_in_the_walk():
    from servoqp.cli import cli

    found = {
        (name, f"--{param.name}")
        for name, command in cli.commands.items()
        for param in command.params
        if param.name in {"out", "html"}
    }
    assert found == set(OUTPUTS)


def main_of(args, cwd, monkeypatch, capsys):
    """``servoqp ARGS`` in this process (the entry point, exit code and all): code, out, err."""
    from servoqp.cli import main

    monkeypatch.chdir(cwd)
    monkeypatch.setattr("sys.argv", ["servoqp", *args])
    with pytest.raises(SystemExit) as exited:
        main()
    captured = capsys.readouterr()
    return exited.value.code, captured.out, captured.err


@pytest.mark.parametrize(("verb", "option"), sorted(OUTPUTS))
def test_a_bad_output_path_is_refused_up_front_in_one_line(
    tmp_path, verb, option, monkeypatch, capsys
):
    """A file on the way, or the wrong kind at the path: exit 2, one line naming the option and
    the path, no traceback, nothing written (checked before anything runs)."""
    kind, call = OUTPUTS[(verb, option)]
    afile = tmp_path / "afile"
    afile.write_text("not a directory")
    adir = tmp_path / "adir"
    adir.mkdir()
    bad = [(afile / "sub", "is a file, not a directory"), (afile / "sub" / "deeper", "is a file")]
    bad.append(
        (afile, "a file is there") if kind == "directory" else (adir, "a directory is there")
    )
    for path, reason in bad:
        code, out, err = main_of(call(str(path)), tmp_path, monkeypatch, capsys)
        assert code == 2, (path, err)
        lines = err.strip().splitlines()
        assert len(lines) == 1, err
        assert lines[0].startswith(f"error: {option} {path}: "), lines[0]
        assert reason in lines[0]
        assert "Traceback" not in err + out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["adir", "afile"]  # nothing written
    assert afile.read_text() == "not a directory"


def test_ctrl_c_during_a_run_exits_130_and_leaves_nothing(tmp_path):
    """Ctrl-C is no internal error (exit 1): 128 + SIGINT, no traceback, no output directory."""
    import signal
    import subprocess
    import sys
    import time

    from test_viewer import default_sigint

    out = tmp_path / "run"
    process = subprocess.Popen(
        [sys.executable, "-m", "servoqp", "run", "paper_method2", "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=default_sigint,
    )  # fmt: skip
    deadline = time.monotonic() + 60
    seen = ""
    while "%" not in seen and time.monotonic() < deadline:
        seen = process.stderr.readline()  # the simulation has started (its progress lines)
    process.send_signal(signal.SIGINT)
    code = process.wait(timeout=30)
    err = process.stderr.read()
    assert code == 130, err
    assert "Stopped by SIGINT (Ctrl-C)." in err
    assert "Traceback" not in err
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no staging left


def test_duration_runs_a_short_trial_checked_as_its_key(tmp_path):
    out = tmp_path / "short"
    result = servoqp("run", "paper_method2", "--duration", "1.5", "--out", out, "--quiet",
                     "--no-figures")  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert "completed after 1.5 s simulated" in result.stdout
    resolved = yaml.safe_load((out / "config.resolved.yaml").read_text())
    assert resolved["simulation"]["duration"] == 1.5
    with (out / "log.csv").open() as log:
        assert sum(1 for _ in log) == 1 + 150  # the header and 150 steps of 0.01 s
    too_long = servoqp("run", "paper_method2", "--duration", "1e9", "--out", tmp_path / "long")
    assert too_long.returncode == 2
    assert "(--duration 1e+09): simulation: 1000000000.0 s at dt = 0.01 s is 1e+11 steps" in (
        too_long.stderr
    )
    assert not (tmp_path / "long").exists()


def test_an_out_the_system_refuses_is_found_before_simulating(tmp_path):
    """--out /proc/x passed os.access as root and failed after the whole simulation, naming the
    hidden staging path; it is now tried (a directory made and removed) before anything runs."""
    result = servoqp("run", "paper_method2", "--out", "/proc/servoqp-x")
    assert result.returncode == 2
    assert result.stderr.startswith("error: --out /proc/servoqp-x: /proc cannot be written in (")
    assert "%" not in result.stderr  # no step was simulated
    assert ".servoqp-x." not in result.stderr


def test_info_shows_any_robot_in_tables(tmp_path):
    """`servoqp info ROBOT`: a URDF or an example-robot-data name (it failed on any URDF but
    the paper's, on its locked joints)."""
    ur5 = servoqp("info", "ur5")
    assert ur5.returncode == 0, ur5.stderr
    lines = ur5.stdout.splitlines()
    assert "Postures: neutral" in lines
    assert any(line.split()[:5] == ["shoulder_pan_joint", "revolute", "z", "-6.283", "6.283"]
               for line in lines)  # fmt: skip
    assert "Collision geometry: 8 collision objects (" in ur5.stdout
    assert "/../" not in ur5.stdout  # paths shown normalised
    tool = next(line for line in lines if line.split()[:1] == ["tool0"])
    assert tool.split()[2:5] == ["+0.817", "+0.191", "-0.005"]  # its position at neutral, m
    pioneer = servoqp("info", "robot_description/pioneer_pan.urdf", "--base", "unicycle")
    assert pioneer.returncode == 0, pioneer.stderr
    assert "inputs: 5 (v, omega, qdot_left_wheel_joint, qdot_pan_joint" in pioneer.stdout
    assert "Collision geometry: 3 collision objects (" in pioneer.stdout  # chassis and wheels
    assert (
        "Footprint (the base's outline, m): 4 corners, x -0.250 to +0.190, y -0.190 to +0.190, "
        "within 0.314 of the base's origin" in pioneer.stdout
    )
    paper = servoqp("info", "robot_description/servoqp_mobile_manipulator.urdf")
    assert "Collision geometry: 12 collision objects (0 meshes" in paper.stdout
    bare_urdf = tmp_path / "bare.urdf"
    pioneer_urdf = CONFIGS.parent / "robot_description" / "pioneer_pan.urdf"
    text = re.sub(r"<collision>.*?</collision>", "", pioneer_urdf.read_text(), flags=re.S)
    bare_urdf.write_text(text)
    bare = servoqp("info", bare_urdf)
    assert "Collision geometry: none (" in bare.stdout
    assert "no <collision> element in the URDF); it runs without link constraints." in bare.stdout
    wrong = servoqp("info", "pandas")
    assert wrong.returncode == 2
    assert "Did you mean 'panda'?" in wrong.stderr
    posture = servoqp("info", "panda", "--posture", "home")
    assert posture.returncode == 2
    assert "no posture 'home'. Known: neutral, default." in posture.stderr


def test_a_finished_run_is_kept_unless_force(tmp_path):
    """A finished run's directory was replaced without a word; now refused, --force replaces."""
    out = tmp_path / "run"
    first = servoqp("run", "paper_method2", "--duration", "0.2", "--out", out, "--quiet",
                    "--no-figures")  # fmt: skip
    assert first.returncode == 0, first.stderr
    before = (out / "summary.json").read_text()
    again = servoqp("run", "paper_method2", "--duration", "0.3", "--out", out, "--quiet")
    assert again.returncode == 2
    assert "holds a finished run (summary.json); --force replaces it" in again.stderr
    assert (out / "summary.json").read_text() == before  # kept
    forced = servoqp("run", "paper_method2", "--duration", "0.3", "--out", out, "--quiet",
                     "--no-figures", "--force")  # fmt: skip
    assert forced.returncode == 0, forced.stderr
    assert "completed after 0.3 s simulated" in forced.stdout


def test_a_signal_inside_compiled_code_is_still_a_signal(tmp_path, monkeypatch, capsys):
    """Ctrl-C landing while numba loads a kernel comes out of it as a SystemError caused by the
    KeyboardInterrupt (seen in a fresh clone's suite): still 130 and one line, as is SIGTERM's
    Terminated so wrapped (143); a SystemError of no signal stays an internal error."""
    import signal

    from servoqp import cli as module

    def wrapped(signal_error):
        def main(**_):
            try:
                raise signal_error
            except BaseException as inner:
                raise SystemError("returned a result with an exception set") from inner

        return main

    monkeypatch.setattr(module.cli, "main", wrapped(KeyboardInterrupt()))
    code, _, err = main_of(["info"], tmp_path, monkeypatch, capsys)
    assert (code, err.strip()) == (130, "Stopped by SIGINT (Ctrl-C).")
    monkeypatch.setattr(module.cli, "main", wrapped(module.Terminated(signal.SIGTERM)))
    code, _, err = main_of(["info"], tmp_path, monkeypatch, capsys)
    assert (code, err.strip()) == (143, "Stopped by SIGTERM.")
    monkeypatch.setattr(module.cli, "main", wrapped(ValueError("no signal")))
    with pytest.raises(SystemError):
        main_of(["info"], tmp_path, monkeypatch, capsys)
