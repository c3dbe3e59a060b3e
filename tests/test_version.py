"""modkit's version (modkit/_version.py): the package's, the one pyproject.toml declares, the one
every output names, and readable without importing any layer."""

from __future__ import annotations

import re
import subprocess
import sys

from conftest import REPO, compiled

import modkit
from modkit._version import __version__


def test_the_version_is_the_projects_and_the_outputs():
    project = (REPO / "pyproject.toml").read_text().split("[project]\n", 1)[1].split("\n[", 1)[0]
    (declared,) = re.findall(r'^version = "([^"]+)"$', project, re.MULTILINE)  # no tomllib in 3.10
    assert __version__ == declared == modkit.__version__
    assert compiled("quadruped").maps_document()["generator"]["modkit"] == __version__


def test_the_version_is_read_without_importing_any_layer():
    code = ("import sys; from modkit._version import __version__; "
            "print(sorted(m for m in sys.modules if m.startswith('modkit.')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, check=True)
    assert out.stdout.split() == ["['modkit._version']"]
