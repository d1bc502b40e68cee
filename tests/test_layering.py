"""The package is layered one way: the machinery (coercion and checks, block evaluation,
the kernels' shared helpers, numerical helpers) imports no representation module, and
no module imports one that imports it back, at the top of the file or inside a
function."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "rot3d"
MACHINERY = {"_checks", "_dtypes", "_blocks", "_kernels", "_numerics"}


def _imports(module: str) -> set[str]:
    """The rot3d modules that ``module`` imports anywhere in its source."""
    tree = ast.parse((PACKAGE / f"{module}.py").read_text())
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module:
            if node.module == "rot3d":
                found.update(alias.name for alias in node.names)
            elif node.module.startswith("rot3d."):
                found.add(node.module.split(".")[1])
        elif isinstance(node, ast.Import):
            found.update(a.name.split(".")[1] for a in node.names
                         if a.name.startswith("rot3d."))
    modules = {p.stem for p in PACKAGE.glob("*.py")}
    return (found & modules) - {module}


MODULES = sorted(p.stem for p in PACKAGE.glob("*.py") if p.stem != "__init__")
GRAPH = {m: _imports(m) for m in MODULES}


@pytest.mark.parametrize("module", sorted(MACHINERY))
def test_machinery_imports_only_machinery(module):
    assert GRAPH[module] <= MACHINERY, GRAPH[module] - MACHINERY


def test_no_import_cycle():
    order: list[str] = []
    state: dict[str, str] = {}

    def visit(m: str, path: list[str]) -> None:
        if state.get(m) == "done":
            return
        assert state.get(m) != "open", " -> ".join(path + [m])
        state[m] = "open"
        for dep in sorted(GRAPH.get(m, ())):
            visit(dep, path + [m])
        state[m] = "done"
        order.append(m)

    for m in MODULES:
        visit(m, [])
    assert len(order) == len(MODULES)


def test_the_graph_is_read():
    # the test reads real imports: quaternion uses the kernels' helpers and the matrix
    # checks; axis_angle builds on quaternion
    assert {"_kernels", "matrix"} <= GRAPH["quaternion"]
    assert "quaternion" in GRAPH["axis_angle"]
