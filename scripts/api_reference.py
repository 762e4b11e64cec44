"""Write docs/api.md: the Python API, every public class and function with its signature and
docstring, generated from the package itself.

Run: ``.venv/bin/python scripts/api_reference.py [--check]``. ``--check`` exits 1 if the
committed page is not what the docstrings give (the tests run it), so the page cannot drift
from the code. The page lists the names of each module's ``__all__`` (or, for a module without
one, the public names it defines); a class shows its own public methods and properties, with the
first paragraph of each docstring.
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import re
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
PAGE = ROOT / "docs" / "api.md"

MODULES = (
    "servoqp",
    "servoqp.robot",
    "servoqp.tasks",
    "servoqp.constraints",
    "servoqp.terms",
    "servoqp.qp",
    "servoqp.sensors",
    "servoqp.controllers.base",
    "servoqp.controllers.stack",
    "servoqp.controllers.law15",
    "servoqp.controllers.method1",
    "servoqp.controllers.law16",
    "servoqp.sim.simulator",
    "servoqp.sim.scenario",
    "servoqp.runs.runner",
    "servoqp.config.plugins",
    "servoqp.exceptions",
)
"""The modules a program that uses servoqp imports, in the order the page gives them."""

HEADER = """# Python API

Generated from the docstrings by `scripts/api_reference.py` (the tests check that it is
current). Each module lists what it exports; a class, its own public methods and properties,
with the first paragraph of their docstrings (`help(servoqp.tasks.Task)` in Python gives the
whole). Units: m, rad, s unless a name ends in `_deg` or `_px`. How the pieces fit:
[architecture.md](architecture.md); tasks and QPs: [qp.md](qp.md); scenario files:
[configuration.md](configuration.md).
"""


def _names(module: ModuleType) -> list[str]:
    exported = getattr(module, "__all__", None)
    if exported is not None:
        return [name for name in exported if not name.startswith("_")]
    return [
        name
        for name, value in vars(module).items()
        if not name.startswith("_")
        and (inspect.isclass(value) or inspect.isfunction(value))
        and value.__module__ == module.__name__
    ]


SECTIONS = ("Args", "Attributes", "Returns", "Raises", "Yields", "Example", "Examples", "Note")
"""The docstrings' sections (Google style), made a bold title and a list on the page."""

ROLE = re.compile(r":(?:class|func|meth|attr|data|mod|exc):`~?([\w.]+)`")
QUOTED = re.compile(r"(: |-> )'([^']*)'")  # annotations of ``from __future__ import annotations``
FORWARD = re.compile(r"ForwardRef\('([^']*)'\)")  # a NamedTuple's


def _markdown(doc: str) -> str:
    """A docstring on the page: roles as code, each section a title and a list of its entries."""
    doc = ROLE.sub(lambda m: f"`{m.group(1).rsplit('.', 1)[-1]}`", doc)
    out: list[str] = []
    in_section = False
    for line in doc.splitlines():
        if line.rstrip(":") in SECTIONS and line.endswith(":"):
            out += ["", f"**{line[:-1]}:**", ""]
            in_section = True
        elif in_section and line.startswith("        "):
            out[-1] += " " + line.strip()  # an entry's continuation
        elif in_section and line.startswith("    "):
            name, colon, text = line.strip().partition(": ")
            entry = f"`{name}`: {text}" if colon and " " not in name else line.strip()
            out.append(f"- {entry}")
        else:
            in_section = in_section and not line.strip()  # text at the margin ends a section
            out.append(line)
    return "\n".join(out)


def _doc(value: Any, whole: bool) -> str:
    doc = inspect.getdoc(value) or ""
    if not whole:
        doc = " ".join(doc.split("\n\n", 1)[0].split())
    return _markdown(doc).strip()


def _signature(value: Any) -> str:
    if inspect.isclass(value) and issubclass(value, BaseException):
        return ""
    try:
        text = str(inspect.signature(value))
    except (TypeError, ValueError):
        return "(...)"
    text = FORWARD.sub(r"\1", QUOTED.sub(r"\1\2", text))
    return text.replace("(self, ", "(").replace("(self)", "()").replace("(cls, ", "(")


def _members(cls: type) -> list[tuple[str, Any]]:
    members = []
    for name, value in vars(cls).items():
        if name.startswith("_") or name in getattr(cls, "_fields", ()):
            continue
        if isinstance(value, (staticmethod, classmethod)):
            value = value.__func__
        if inspect.isfunction(value) or isinstance(value, property):
            members.append((name, value))
    return members


def _class(name: str, cls: type) -> list[str]:
    lines = [
        f"### `{name}{_signature(cls).removesuffix(' -> None')}`",
        "",
        _doc(cls, whole=True),
        "",
    ]
    if _members(cls):
        lines += ["**Methods and properties:**", ""]
    for member, value in _members(cls):
        if isinstance(value, property):
            lines.append(f"- `{member}` (property): {_doc(value.fget, whole=False)}")
        else:
            lines.append(f"- `{member}{_signature(value)}`: {_doc(value, whole=False)}")
    return [*lines, ""] if _members(cls) else lines


def _entry(name: str, value: Any) -> list[str]:
    if inspect.isclass(value):
        return _class(name, value)
    if inspect.isfunction(value):
        return [f"### `{name}{_signature(value)}`", "", _doc(value, whole=True), ""]
    return [f"### `{name}`", "", f"A constant: `{type(value).__name__}`.", ""]


def _slug(heading: str) -> str:
    """GitHub's anchor of a heading."""
    return re.sub(r"[^\w\- ]", "", heading.lower().replace("`", "")).replace(" ", "-")


def _nearness(module: str, value: Any) -> int:
    defined = getattr(value, "__module__", "") or ""
    return len(module) if defined == module or defined.startswith(module + ".") else -1


def render() -> str:
    """The page: the modules' list, then each module's names (each object once, where it is
    defined or first exported; a name exported again points there)."""
    lines = [HEADER, *(f"- [`{m}`](#{_slug(m)})" for m in MODULES), ""]
    exported = [(m, n, getattr(importlib.import_module(m), n))
                for m in MODULES for n in _names(importlib.import_module(m))]  # fmt: skip
    home: dict[int, str] = {}  # an object's home: the listed module nearest where it is defined
    for module_name, _, value in exported:
        if _nearness(module_name, value) > _nearness(home.get(id(value), ""), value):
            home[id(value)] = module_name
    for module_name, name, value in exported:
        if name == _names(importlib.import_module(module_name))[0]:
            module = importlib.import_module(module_name)
            lines += [f"## `{module_name}`", "", _doc(module, whole=True), ""]
        if not (inspect.isclass(value) or inspect.isfunction(value)):
            lines += _entry(name, value)
            continue
        owner = home.setdefault(id(value), module_name)  # exported, defined elsewhere: first
        if owner != module_name:
            lines += [f"- `{name}`: see [`{owner}`](#{_slug(owner)}).", ""]
        else:
            lines += _entry(name, value)
    text = "\n".join(line.rstrip() for line in "\n".join(lines).splitlines())
    while "\n\n\n" in text:
        text = text.replace("\n\n\n", "\n\n")
    return text.strip() + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if docs/api.md is stale")
    args = parser.parse_args()
    text = render()
    if args.check:
        if PAGE.read_text() != text:
            print(f"{PAGE.relative_to(ROOT)} is stale: run scripts/api_reference.py")
            return 1
        return 0
    PAGE.write_text(text)
    print(f"wrote {PAGE.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
