"""The house in layers: every layer imports only those below it (import-linter contracts in
pyproject.toml), the controller knows no simulator, and importing modkit, or asking the CLI
for help, loads no simulator or mesh library and changes no environment variable; and every
module of modkit and the controller is imported by a test."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def test_the_import_contracts_are_kept():
    from importlinter.cli import lint_imports

    assert lint_imports(config_filename=str(REPO / "pyproject.toml"), no_cache=True) == 0


def _fresh(code: str) -> dict:
    """Run ``code`` in a new interpreter with the checkout first on the path; it prints JSON."""
    out = subprocess.run([sys.executable, "-c", f"import sys; sys.path.insert(0, {str(REPO)!r}); "
                          + code], capture_output=True, text=True, cwd=REPO, check=True)
    return json.loads(out.stdout)


HEAVY = ("mujoco", "trimesh", "numpy", "matplotlib", "yourdfpy", "networkx")
LOADED = ("print(json.dumps({'heavy': sorted(m for m in sys.modules if m.split('.')[0] in "
          f"{HEAVY!r}), 'env': dict(os.environ)}}))")


def test_importing_modkit_loads_no_layer_and_sets_nothing():
    before = _fresh("import json, os; " + LOADED)
    after = _fresh("import json, os, modkit; modkit.__version__; " + LOADED)
    assert after["heavy"] == []
    assert after["env"] == before["env"]


def test_the_cli_parser_loads_no_simulator():
    loaded = _fresh("import json, os, contextlib, io\nfrom modkit.cli import commands\n"
                    "with contextlib.redirect_stdout(io.StringIO()):\n"
                    "    try: commands.main(['--help'])\n"
                    "    except SystemExit: pass\n" + LOADED)
    assert loaded["heavy"] == []


def test_the_public_names_resolve_lazily():
    import modkit

    for name in modkit.__all__:
        assert getattr(modkit, name) is not None


def test_ruff_finds_nothing():
    """The linter configured in pyproject.toml ([tool.ruff]) passes over the whole tree."""
    ruff = Path(sys.executable).with_name("ruff")
    found = subprocess.run([str(ruff), "check", "--no-cache", "modkit", "controller", "tests",
                            "benchmarks"], capture_output=True, text=True, cwd=REPO)
    assert found.returncode == 0, found.stdout + found.stderr


def test_mypy_finds_nothing():
    """The type checker configured in pyproject.toml ([tool.mypy]) passes over modkit and the
    controller."""
    mypy = Path(sys.executable).with_name("mypy")
    found = subprocess.run([str(mypy), "modkit", "controller"], capture_output=True, text=True,
                           cwd=REPO)
    assert found.returncode == 0, found.stdout + found.stderr


def source_modules() -> set[str]:
    """The dotted name of every module of modkit and the controller (as modkit.controller)."""
    names = set()
    for root in ("modkit", "controller"):
        for path in (REPO / root).rglob("*.py"):
            parts = list(path.relative_to(REPO).with_suffix("").parts)
            if parts[:2] == ["modkit", "controller"]:
                continue  # the link to controller/, named below as it is installed
            if parts[0] == "controller":
                parts.insert(0, "modkit")
            if parts[-1] == "__init__":
                parts.pop()
            names.add(".".join(parts))
    return names


def modules_imported_by_tests(folder: Path) -> set[str]:
    """Every module a file under ``folder`` names in an import statement (``import modkit.x``,
    ``from modkit.x import y``: modkit.x, and modkit.x.y in case it is a module); controller.x as
    modkit.controller.x."""
    names = set()
    for path in folder.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                named = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                named = [node.module, *(f"{node.module}.{alias.name}" for alias in node.names)]
            else:
                continue
            names |= {"modkit." + n if n.split(".")[0] == "controller" else n for n in named}
    return names


def layer_tests(module: str) -> Path:
    """Where the tests of ``module``'s layer live: tests/<layer>/ for modkit.<layer>.x (the
    controller's in tests/controller/), tests/ for the small shared modules."""
    parts = module.split(".")
    return REPO / "tests" / parts[1] if len(parts) > 2 else REPO / "tests"


def untested_modules() -> set[str]:
    """The modules no test of their own layer imports; a package counts as imported with any
    module in it."""
    untested = set()
    for m in source_modules():
        imported = modules_imported_by_tests(layer_tests(m))
        if m not in imported and not any(i.startswith(m + ".") for i in imported):
            untested.add(m)
    return untested


def test_every_module_is_imported_by_a_test_of_its_layer():
    assert untested_modules() == set()


def test_every_layer_has_its_folder_of_tests():
    layers = {m.split(".")[1] for m in source_modules() if m.count(".") >= 2}
    assert {l for l in layers if not (REPO / "tests" / l).is_dir()} == set()
