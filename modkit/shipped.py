"""Where the shipped data lives: ``parts/`` and ``designs/`` of a source checkout,
or their copies installed inside the package (``modkit/data/``)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def data_dir(name: str) -> Path:
    """The folder of shipped data ``name`` (``parts`` or ``designs``): a source checkout's own
    when modkit runs from one, else the copy installed in ``modkit/data/``."""
    here = Path(__file__).resolve().parent
    checkout = here.parent / name
    if checkout.is_dir() and (here.parent / "pyproject.toml").is_file():
        return checkout
    return Path(str(resources.files("modkit") / "data" / name))


def shipped_designs() -> dict[str, Path]:
    """Shipped design name -> file."""
    return {p.stem: p for p in sorted(data_dir("designs").glob("*.yaml"))}


def resolve_design(arg: str) -> Path:
    """A design argument: a path, or the name of a shipped design."""
    path = Path(arg)
    if path.exists() or path.suffix in (".yaml", ".yml") or "/" in arg:
        return path
    return shipped_designs().get(arg, path)
