"""The import graph of the first-party packages: no loops, the car does not stand on the tyre,
and the toolbox stands on nothing of ours.

The graph is read from the source with :mod:`ast` (nothing is imported): an edge for every
``import`` and ``from ... import`` anywhere in a module, in functions too (an import put off to
call time still closes a loop when it runs), but not those under ``if TYPE_CHECKING:``, which
never run. ``from package import name`` is an edge to the submodule where ``name`` is one,
else to the package.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("toolbox", "parrt", "tracks", "vehicle", "wearmaps", "diagnose", "scenarios")


def module_files() -> dict[str, Path]:
    out = {}
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            out[".".join(parts)] = path
    return out


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(tree: ast.AST, module: str, is_package: bool, modules: set[str]) -> set[str]:
    found: set[str] = set()

    def visit(node: ast.AST) -> None:
        if isinstance(node, ast.If) and _is_type_checking(node):
            for child in node.orelse:
                visit(child)
            return
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = module.split(".")
                anchor = anchor[:len(anchor) - node.level + (1 if is_package else 0)]
                base = ".".join([*anchor, *([base] if base else [])])
            for alias in node.names:
                name = f"{base}.{alias.name}"
                found.add(name if name in modules else base)
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(tree)
    return found


def import_graph() -> dict[str, set[str]]:
    """``{module: first-party modules it imports}``."""
    files = module_files()
    graph = {}
    for module, path in files.items():
        names = _imports(ast.parse(path.read_text()), module, path.name == "__init__.py",
                         set(files))
        graph[module] = {name for name in names if name in files and name != module}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def connect(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for other in sorted(graph[node]):
            if other not in index:
                connect(other)
                low[node] = min(low[node], low[other])
            elif other in on_stack:
                low[node] = min(low[node], index[other])
        if low[node] == index[node]:
            component = []
            while True:
                other = stack.pop()
                on_stack.discard(other)
                component.append(other)
                if other == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            connect(node)
    return found


def _package(module: str) -> str:
    return module.split(".")[0]


def test_the_graph_is_read():
    """The reader sees the edges it must (else the tests below would pass on nothing)."""
    graph = import_graph()
    assert "parrt.stepper" in graph["scenarios.coupled"]
    assert "toolbox.parameter" in graph["vehicle.parameters"]
    assert "parrt.kernels" in graph["parrt.stepper"]
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_no_import_loops():
    assert cycles(import_graph()) == []


def test_the_car_does_not_stand_on_the_tyre():
    graph = import_graph()
    offending = {m: sorted(d for d in deps if _package(d) == "parrt")
                 for m, deps in graph.items() if _package(m) == "vehicle"}
    assert {m: d for m, d in offending.items() if d} == {}


def test_the_toolbox_stands_on_nothing_of_ours():
    graph = import_graph()
    offending = {m: sorted(d for d in deps if _package(d) != "toolbox")
                 for m, deps in graph.items() if _package(m) == "toolbox"}
    assert {m: d for m, d in offending.items() if d} == {}
