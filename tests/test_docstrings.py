"""Every public module, class, function and method of modkit and the controller says what it
is (a docstring), so that ``help()`` and a reader of the code get the domain's words."""

from __future__ import annotations

import ast
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
SOURCES = sorted(p for root in ("modkit", "controller") for p in (REPO / root).rglob("*.py")
                 if "modkit/controller" not in str(p.relative_to(REPO)))


def undocumented(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(), str(path))
    missing = [] if ast.get_docstring(tree) or path.name == "__main__.py" else ["(module)"]

    def visit(node, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                if child.name.startswith("_"):
                    continue
                if ast.get_docstring(child) is None:
                    missing.append(f"{prefix}{child.name} (line {child.lineno})")
                if isinstance(child, ast.ClassDef):
                    visit(child, f"{prefix}{child.name}.")

    visit(tree, "")
    return missing


def test_every_public_name_has_a_docstring():
    missing = {str(p.relative_to(REPO)): m for p in SOURCES if (m := undocumented(p))}
    assert not missing, "\n".join(f"{f}: {', '.join(m)}" for f, m in missing.items())
