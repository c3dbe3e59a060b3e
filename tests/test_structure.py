"""The house is easy to live in (issue 25): no import cycle among modkit's and the controller's
modules, counting the imports inside functions and under TYPE_CHECKING; no function longer than
80 lines; no module that imports another's private names."""

from __future__ import annotations

import ast
from functools import cache
from pathlib import Path

import networkx as nx

REPO = Path(__file__).resolve().parent.parent
LONGEST = 80  # lines of a function, its docstring included


@cache
def modules() -> dict[str, Path]:
    """Every module of modkit/ and controller/ by its dotted name (modkit/controller is a link
    to controller/, which is read as itself)."""
    found = {}
    for package in ("modkit", "controller"):
        for path in sorted((REPO / package).rglob("*.py")):
            rel = path.relative_to(REPO)
            if rel.parts[:2] == ("modkit", "controller"):
                continue
            name = ".".join(rel.with_suffix("").parts)
            found[name.removesuffix(".__init__")] = path
    return found


def _module_of(name: str) -> str | None:
    """The module of ours that the dotted ``name`` (a module, or a name in one) lies in."""
    if name.startswith("modkit.controller"):
        name = name.replace("modkit.controller", "controller", 1)
    while name and name not in modules():
        name = name.rpartition(".")[0]
    return name or None


def _imported(name: str, path: Path):
    """(module imported, names taken from it) for every import in the module ``name``."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, ()
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package
                for _ in range(node.level - 1):
                    up = up.rpartition(".")[0]
                base = f"{up}.{base}" if base else up
            yield base, tuple(a.name for a in node.names)


def import_graph() -> nx.DiGraph:
    """Module -> the modules of ours it imports (a name imported from a package that is one of
    its submodules counts as that submodule)."""
    graph = nx.DiGraph()
    for name, path in modules().items():
        graph.add_node(name)
        for base, names in _imported(name, path):
            targets = [_module_of(f"{base}.{n}") or _module_of(base) for n in names] or [_module_of(base)]
            graph.add_edges_from((name, t) for t in targets if t and t != name)
    return graph


def test_no_module_imports_one_that_imports_it_back():
    cycles = sorted(" -> ".join(c) for c in nx.simple_cycles(import_graph()))
    assert cycles == []


def test_the_import_graph_sees_imports_inside_functions():
    graph = import_graph()
    # the commands import the pipeline only when they run
    assert graph.has_edge("modkit.cli.run_commands", "modkit.runs.pipeline")
    assert graph.has_edge("modkit.runs.pipeline", "modkit.sim.learning")


def test_no_function_is_longer_than_80_lines():
    long = []
    for path in modules().values():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                lines = node.end_lineno - node.lineno + 1
                if lines > LONGEST:
                    long.append(f"{path.relative_to(REPO)}:{node.lineno} {node.name} ({lines} lines)")
    assert long == []


def test_no_module_imports_another_modules_private_names():
    private = []
    for name, path in modules().items():
        for base, names in _imported(name, path):
            if _module_of(base) not in (None, name):
                private += [f"{name}: {base}.{n}" for n in names
                            if n.startswith("_") and not n.startswith("__")]
    assert private == []
