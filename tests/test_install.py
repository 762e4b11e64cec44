"""The install story: a wheel built from the repository's files (``python -m build``) installs in
a fresh virtual environment and runs a bundled scenario by its name, from any directory."""

from __future__ import annotations

import shutil
import site
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def run(*args, cwd=None, timeout=600):
    return subprocess.run(
        [str(a) for a in args], capture_output=True, text=True, cwd=cwd, check=False,
        timeout=timeout,
    )  # fmt: skip


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """A fresh venv with the wheel installed (its dependencies are this environment's, seen
    through a path file, so that nothing is downloaded but the build's own backend)."""
    tmp = tmp_path_factory.mktemp("install")
    listed = run("git", "ls-files", cwd=ROOT)
    if listed.returncode != 0:
        pytest.skip("not a git clone: the wheel is built from the tracked files")
    source = tmp / "source"
    for name in listed.stdout.split():
        target = source / name
        target.parent.mkdir(parents=True, exist_ok=True)
        if (ROOT / name).is_symlink():
            target.symlink_to((ROOT / name).readlink())
        elif (ROOT / name).is_file():
            shutil.copy2(ROOT / name, target)
    built = run(sys.executable, "-m", "build", "--wheel", "--outdir", tmp / "dist", source)
    assert built.returncode == 0, built.stderr[-2000:]
    (wheel,) = (tmp / "dist").glob("servoqp-*.whl")
    venv = tmp / "venv"
    made = run(sys.executable, "-m", "venv", venv)
    assert made.returncode == 0, made.stderr
    python = venv / "bin" / "python"
    purelib = run(python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])")
    here = [p for p in site.getsitepackages() if Path(p).is_dir()]
    lines = [f"import site; site.addsitedir({p!r})" for p in here]  # their own .pth files too
    (Path(purelib.stdout.strip()) / "dependencies.pth").write_text("\n".join(lines) + "\n")
    installed = run(python, "-m", "pip", "install", "--no-deps", "--no-index", wheel)
    assert installed.returncode == 0, installed.stderr
    return venv, wheel


def test_the_wheel_holds_the_bundled_files(installed):
    import zipfile

    _, wheel = installed
    names = set(zipfile.ZipFile(wheel).namelist())
    for bundled in ("servoqp/configs/paper_method2.yaml", "servoqp/configs/clutter.yaml",
                    "servoqp/configs/campaigns/clutter.yaml",
                    "servoqp/robot_description/servoqp_mobile_manipulator.urdf"):  # fmt: skip
        assert bundled in names
    assert any(n.endswith("licenses/LICENSE") or n.endswith("/LICENSE") for n in names)


def test_a_bundled_scenario_runs_by_its_name_from_any_directory(installed, tmp_path):
    venv, _ = installed
    python, servoqp = venv / "bin" / "python", venv / "bin" / "servoqp"
    where = run(python, "-c", "import servoqp; print(servoqp.__file__)", cwd=tmp_path)
    assert Path(where.stdout.strip()).is_relative_to(venv), where  # the wheel's, not the clone's
    listed = run(servoqp, "list", cwd=tmp_path)
    assert listed.returncode == 0, listed.stderr
    assert "paper_method1" in listed.stdout
    result = run(servoqp, "run", "paper_method1", "--out", "out", "--quiet", "--no-figures",
                 cwd=tmp_path)  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "out" / "summary.json").is_file()
    checked = run(servoqp, "check", "clutter", "hqp_three_obstacles.yaml", cwd=tmp_path)
    assert checked.returncode == 0, checked.stderr
    wrong = run(servoqp, "run", "paper_methd1", cwd=tmp_path)
    assert wrong.returncode == 2
    assert "Did you mean 'paper_method1'?" in wrong.stderr
    campaign = run(python, "-c", "from servoqp.campaigns.spec import load_campaign; "
                   "print(load_campaign('clutter')[0].scenes)", cwd=tmp_path)  # fmt: skip
    assert campaign.stdout.strip() == "1000", campaign.stderr
