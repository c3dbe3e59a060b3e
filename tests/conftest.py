"""Shared fixtures: the catalogue and every shipped design, compiled once per session."""

from __future__ import annotations

import os
from functools import cache
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco: offscreen rendering

import pytest

import modkit
from modkit.shipped import shipped_designs

REPO = Path(__file__).resolve().parent.parent
DESIGNS = sorted(shipped_designs())


@cache
def compiled(name: str) -> modkit.CompiledRobot:
    return modkit.compile_design(shipped_designs()[name])


@pytest.fixture(scope="session")
def catalogue() -> modkit.Catalogue:
    return modkit.load_catalogue()


@pytest.fixture(params=DESIGNS)
def design_name(request) -> str:
    return request.param
