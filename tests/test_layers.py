"""The package's layers: no import cycle between its packages, and a simulation that draws nothing.

Every ``import`` of a module of the package is read from the source (those inside functions
too), and each is an edge from the importing package (``servoqp.tasks``, or a top-level module
such as ``servoqp.terms``) to the imported one.
"""

from __future__ import annotations

import ast
from collections import defaultdict
from itertools import pairwise
from pathlib import Path

import servoqp

ROOT = Path(servoqp.__file__).parent


def _unit(module: str) -> str | None:
    """The package (or top-level module) a ``servoqp.*`` module belongs to."""
    parts = module.split(".")
    if parts[0] != "servoqp" or len(parts) < 2:
        return None
    return parts[1]


def _imports(path: Path) -> list[str]:
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.append(node.module)
        elif isinstance(node, ast.Import):
            found.extend(alias.name for alias in node.names)
    return found


def _graph() -> tuple[dict[str, set[str]], dict[tuple[str, str], list[str]]]:
    edges: dict[str, set[str]] = defaultdict(set)
    where: dict[tuple[str, str], list[str]] = defaultdict(list)
    for path in ROOT.rglob("*.py"):
        rel = path.relative_to(ROOT)
        if rel == Path("__init__.py"):
            continue  # the package's facade re-exports from every layer
        unit = rel.parts[0] if len(rel.parts) > 1 else rel.stem
        for module in _imports(path):
            target = _unit(module)
            if target is not None and target != unit:
                edges[unit].add(target)
                where[(unit, target)].append(f"{rel} imports {module}")
    return edges, where


def _cycle(edges: dict[str, set[str]]) -> list[str] | None:
    """One cycle of the graph, as the list of its nodes, or ``None``."""
    state: dict[str, int] = {}  # 1: on the path, 2: done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(edges.get(node, ())):
            if state.get(nxt) == 1:
                return path[path.index(nxt) :] + [nxt]
            if nxt not in state and (found := visit(nxt)) is not None:
                return found
        path.pop()
        state[node] = 2
        return None

    for node in sorted(edges):
        if node not in state and (found := visit(node)) is not None:
            return found
    return None


def test_the_graph_is_read() -> None:
    """The reader sees the layering it is meant to judge (tasks above the terms, ...)."""
    edges, _ = _graph()
    assert "terms" in edges["tasks"]
    assert "tasks" in edges["qp"]
    assert "sim" in edges["viz"]


def test_the_cycle_finder_finds_a_cycle() -> None:
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": {"c"}}) is None


def test_no_import_cycle_between_packages() -> None:
    edges, where = _graph()
    cycle = _cycle(edges)
    if cycle is not None:
        steps = [f"{a} -> {b}: {where[(a, b)][0]}" for a, b in pairwise(cycle)]
        raise AssertionError("import cycle:\n" + "\n".join(steps))


def test_the_simulation_draws_nothing() -> None:
    """``servoqp.sim`` imports no plotting or viewer (``servoqp.viz``, matplotlib, meshcat)."""
    drawing = ("servoqp.viz", "matplotlib", "meshcat")
    offenders = [
        f"{path.relative_to(ROOT)} imports {module}"
        for path in (ROOT / "sim").rglob("*.py")
        for module in _imports(path)
        if module.startswith(drawing)
    ]
    assert not offenders, offenders
