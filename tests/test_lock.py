"""The development environment's lock (requirements/*.lock, scripts/lock.py) covers pyproject.toml.

``make test`` installs exactly ``requirements/dev.lock`` and ``make run`` exactly
``requirements/run.lock``; a dependency added to pyproject.toml without ``make lock`` fails here,
saying to run it, instead of installing an unpinned version on the day someone clones.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest
from packaging.requirements import Requirement

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "scripts" / "lock.py"


@pytest.fixture
def lock(tmp_path, monkeypatch):
    """scripts/lock.py as a module, its files copied to ``tmp_path`` to be edited there."""
    spec = importlib.util.spec_from_file_location("lock_script", SCRIPT)
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, spec.name, module)  # a dataclass finds its module there
    spec.loader.exec_module(module)
    for name in ("PYPROJECT", "DEV_LOCK", "RUN_LOCK"):
        original = getattr(module, name)
        copy = tmp_path / original.name
        copy.write_text(original.read_text(encoding="utf-8"), encoding="utf-8")
        monkeypatch.setattr(module, name, copy)
    monkeypatch.setattr(module, "ROOT", tmp_path)
    return module


def test_the_locks_cover_pyproject():
    result = subprocess.run(
        [sys.executable, str(SCRIPT), "--check"], capture_output=True, text=True, cwd=ROOT
    )
    assert result.returncode == 0, result.stderr


def test_every_lock_line_is_exact_and_hashed(lock):
    for path in (lock.DEV_LOCK, lock.RUN_LOCK):
        lines = path.read_text(encoding="utf-8").splitlines()
        pins = lock.read_lock(path)
        starts = [i for i, line in enumerate(lines) if line and not line.startswith((" ", "#"))]
        assert len(starts) == sum(len(p) for p in pins.values())  # every requirement is ==
        for i in starts:  # and its hashes follow it
            assert lines[i].endswith("\\"), lines[i]
            assert lines[i + 1].lstrip().startswith("--hash=sha256:"), (path.name, lines[i])


def test_the_run_lock_is_the_runtime_part_of_the_dev_lock(lock):
    dev, run = lock.read_lock(lock.DEV_LOCK), lock.read_lock(lock.RUN_LOCK)
    assert set(run) < set(dev)
    for name in ("pytest", "mypy", "ray", "dask", "pin-pink", "ruff"):  # none of make run's
        assert name not in run, name
    for name in ("pin", "numpy", "qpsolvers", "daqp", "setuptools"):  # the main job's, built
        assert name in run, name


def test_a_dependency_the_lock_does_not_have_fails_and_says_make_lock(lock, capsys, monkeypatch):
    text = lock.PYPROJECT.read_text(encoding="utf-8")
    lock.PYPROJECT.write_text(
        text.replace('"pyyaml>=6.0",', '"pyyaml>=6.0",\n    "sqlalchemy>=2.0",', 1),
        encoding="utf-8",
    )
    problems = lock.check()
    assert "sqlalchemy>=2.0 is not in dev.lock" in problems
    assert "sqlalchemy>=2.0 is not in run.lock" in problems
    monkeypatch.setattr(sys, "argv", ["lock.py", "--check"])
    assert lock.main() == 1
    assert "run `make lock`" in capsys.readouterr().err


def test_a_raised_lower_bound_the_lock_does_not_meet_fails(lock):
    text = lock.PYPROJECT.read_text(encoding="utf-8")
    lock.PYPROJECT.write_text(text.replace('"numpy>=1.24"', '"numpy>=99"', 1), encoding="utf-8")
    problems = lock.check()
    assert any(p.startswith("numpy>=99: dev.lock pins ") for p in problems), problems


def test_an_extra_of_the_dev_environment_reaches_the_check(lock):
    """``servoqp[cluster]`` and ``servoqp[robots]`` inside ``test`` are expanded and checked."""
    names = {Requirement(str(r)).name for r in lock.requirements(lock.DEV_EXTRAS)}
    assert {"ray", "dask", "example-robot-data-loaders", "setuptools", "uv"} <= names
    text = lock.PYPROJECT.read_text(encoding="utf-8")
    lock.PYPROJECT.write_text(text.replace('"ray>=2.9"', '"ray>=2.9", "sqlalchemy"'),
                              encoding="utf-8")  # fmt: skip
    assert "sqlalchemy is not in dev.lock" in lock.check()


def test_run_lock_versions_are_dev_lock_versions(lock):
    text = lock.RUN_LOCK.read_text(encoding="utf-8")
    version = lock.read_lock(lock.RUN_LOCK)["click"][0].version
    lock.RUN_LOCK.write_text(text.replace(f"click=={version}", "click==0.1"), encoding="utf-8")
    assert "click==0.1 is in run.lock, not in dev.lock" in lock.check()
