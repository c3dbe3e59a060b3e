"""The house in layers: every layer imports only those below it (import-linter contracts in
pyproject.toml), the controller knows no simulator, and importing modkit, or asking the CLI
for help, loads no simulator or mesh library and changes no environment variable."""

from __future__ import annotations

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
