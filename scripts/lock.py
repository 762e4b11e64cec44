"""The development environment's lock: ``make lock`` writes it, ``make test`` checks it.

Two lock files in ``requirements/``, made by uv from ``pyproject.toml``, each with exact versions
and the sha256 of every file of every release they pin, universal (every Python the package
supports, ``requires-python``, on every platform: a version that differs between Pythons is one
line each, with its marker):

- ``dev.lock``: what ``make test`` installs: the package's dependencies, the extras of
  :data:`DEV_EXTRAS`, and the build backend (``[build-system] requires``);
- ``run.lock``: what ``make run`` installs: the dependencies and the build backend alone, at the
  versions of ``dev.lock`` (resolved under it as constraints).

The package's own ``dependencies`` stay lower bounds: a user who installs servoqp into an
environment of their own is pinned to nothing.

Run:
    python scripts/lock.py           write both locks (``make lock``; needs uv, in the dev extra)
    python scripts/lock.py --check   exit 1 naming every requirement of pyproject.toml that a
                                     lock does not pin at a version it allows, or a version of
                                     run.lock that is not dev.lock's (``make test`` runs it)
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10: tomli, which the dev lock installs there (pytest and mypy need it)
    import tomli as tomllib

ROOT = Path(__file__).resolve().parent.parent
PYPROJECT = ROOT / "pyproject.toml"
DEV_LOCK = ROOT / "requirements" / "dev.lock"
RUN_LOCK = ROOT / "requirements" / "run.lock"
DEV_EXTRAS = ("test", "dev", "bench")
"""The extras ``make test`` installs (``cluster`` and ``robots`` come in through ``test``)."""

_PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([^\s;\\]+)\s*(?:;\s*([^\\]*?))?\s*\\?$")


@dataclass(frozen=True)
class Pin:
    """One line of a lock: ``name==version`` for the Pythons and platforms ``marker`` selects."""

    name: str
    version: str
    marker: str


def read_lock(path: Path) -> dict[str, list[Pin]]:
    """The pins of a lock file, by canonical name."""
    pins: dict[str, list[Pin]] = {}
    for line in path.read_text(encoding="utf-8").splitlines():
        match = _PIN.match(line)
        if match:
            name = canonicalize_name(match.group(1))
            pins.setdefault(name, []).append(Pin(name, match.group(2), match.group(3) or ""))
    return pins


def requirements(extras: tuple[str, ...]) -> list[Requirement]:
    """pyproject.toml's requirements for ``extras``: the dependencies, those extras (a
    ``servoqp[...]`` among them expanded in place) and the build backend."""
    project = tomllib.loads(PYPROJECT.read_text(encoding="utf-8"))
    name = canonicalize_name(project["project"]["name"])
    optional = project["project"].get("optional-dependencies", {})
    found: list[Requirement] = [Requirement(r) for r in project["build-system"]["requires"]]
    pending = list(project["project"]["dependencies"])
    seen: set[str] = set()
    todo = list(extras)
    while todo:
        extra = todo.pop()
        if extra not in seen:
            seen.add(extra)
            pending += optional[extra]
    for text in pending:
        requirement = Requirement(text)
        if canonicalize_name(requirement.name) == name:
            for extra in sorted(requirement.extras - seen):
                seen.add(extra)
                pending += optional[extra]  # the loop reaches them
            continue
        found.append(requirement)
    return found


def uncovered(lock: Path, extras: tuple[str, ...]) -> list[str]:
    """Each requirement for ``extras`` that ``lock`` does not pin, or pins at a version the
    requirement does not allow (on some Python), as a sentence."""
    if not lock.is_file():
        return [f"{lock.relative_to(ROOT)} does not exist"]
    pins = read_lock(lock)
    problems = []
    for requirement in requirements(extras):
        name = canonicalize_name(requirement.name)
        if name not in pins:
            problems.append(f"{requirement} is not in {lock.name}")
            continue
        for pin in pins[name]:
            if not requirement.specifier.contains(pin.version, prereleases=True):
                where = f" (for {pin.marker})" if pin.marker else ""
                problems.append(f"{requirement}: {lock.name} pins {pin.version}{where}")
    return problems


def check() -> list[str]:
    """Every way the locks do not cover pyproject.toml, or disagree with each other."""
    problems = uncovered(DEV_LOCK, DEV_EXTRAS) + uncovered(RUN_LOCK, ())
    if DEV_LOCK.is_file() and RUN_LOCK.is_file():
        dev = read_lock(DEV_LOCK)
        for name, pins in read_lock(RUN_LOCK).items():
            for pin in pins:
                if pin.version not in {other.version for other in dev.get(name, [])}:
                    problems.append(f"{name}=={pin.version} is in run.lock, not in dev.lock")
    return problems


def compile_locks(uv: str) -> None:
    """Write dev.lock, then run.lock under dev.lock's versions."""
    project = tomllib.loads(PYPROJECT.read_text(encoding="utf-8"))
    python = re.sub(r"^>=\s*", "", project["project"]["requires-python"])
    DEV_LOCK.parent.mkdir(exist_ok=True)
    with tempfile.TemporaryDirectory() as scratch:
        build = Path(scratch) / "build-system.in"
        build.write_text("\n".join(project["build-system"]["requires"]) + "\n", encoding="utf-8")
        common = [uv, "pip", "compile", "--quiet", "--universal", "--generate-hashes",
                  "--python-version", python, "--no-header", "pyproject.toml", str(build)]  # fmt: skip
        extras = [f"--extra={extra}" for extra in DEV_EXTRAS]
        for command, lock in (
            ([*common, *extras], DEV_LOCK),
            ([*common, "--constraint", str(DEV_LOCK.relative_to(ROOT))], RUN_LOCK),
        ):
            subprocess.run([*command, "--output-file", str(lock)], cwd=ROOT, check=True)
            body = lock.read_text(encoding="utf-8").replace(str(build), "build-system")
            lock.write_text(_header(lock) + body, encoding="utf-8")


def _header(lock: Path) -> str:
    what = "make test's environment" if lock == DEV_LOCK else "make run's environment"
    return (
        f"# {what}, locked: written by `make lock` (scripts/lock.py), do not edit.\n"
        "# Exact versions with their hashes, for every Python of requires-python; install with\n"
        f"#   pip install --require-hashes --no-deps -r requirements/{lock.name}\n"
    )


def main() -> int:
    """``make lock`` and ``make test``'s check."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="check, do not write")
    args = parser.parse_args()
    if args.check:
        problems = check()
        for problem in problems:
            print(f"lock: {problem}", file=sys.stderr)
        if problems:
            print("lock: pyproject.toml has changed since the lock: run `make lock`.",
                  file=sys.stderr)  # fmt: skip
            return 1
        return 0
    uv = shutil.which("uv") or str(Path(sys.executable).parent / "uv")
    if not Path(uv).exists():
        print("lock: uv is not installed (it is in the dev extra: `make install`).",
              file=sys.stderr)  # fmt: skip
        return 2
    compile_locks(uv)
    print(f"wrote {DEV_LOCK.relative_to(ROOT)} and {RUN_LOCK.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
