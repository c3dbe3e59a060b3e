"""Where the shipped data lives: ``parts/`` and ``designs/`` of a source checkout,
or their copies installed inside the package (``modkit/data/``)."""

from __future__ import annotations

import difflib
from importlib import resources
from pathlib import Path

from modkit.errors import DesignError, Problem, SourceLocation

MAX_SUGGESTED = 100  # characters of a design argument worth a did-you-mean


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
    """A design argument: a path, or the name of a shipped design. Raise DesignError
    (``unknown-design``) when it is neither, with the closest shipped name or design file
    beside it as a suggestion and the shipped names as the valid choices."""
    path = Path(arg)
    try:
        path.lstat()
    except FileNotFoundError:
        pass
    except (OSError, ValueError):  # e.g. a folder on the way that may not be read: said when read
        return path
    else:
        return path  # it is there: reading it tells what is wrong with it, if anything
    shipped = shipped_designs()
    looks_like_a_path = path.suffix in (".yaml", ".yml") or "/" in arg
    if not looks_like_a_path and arg in shipped:
        return shipped[arg]
    raise DesignError((_unknown_design(arg, path, shipped, looks_like_a_path),))


def _unknown_design(arg: str, path: Path, shipped: dict[str, Path], looks_like_a_path: bool) -> Problem:
    """The one problem of a design argument that names no file and no shipped design."""
    names = sorted(shipped)
    suggestion = None
    if len(arg) <= MAX_SUGGESTED:
        if looks_like_a_path:
            beside = _design_files(path.parent)
            close = difflib.get_close_matches(path.name, beside, n=1)
            suggestion = str(path.with_name(close[0])) if close else None
            if suggestion is None:  # `designs/hexapd.yaml` while the designs are shipped
                close = difflib.get_close_matches(path.stem, names, n=1)
                suggestion = close[0] if close else None
        else:
            close = difflib.get_close_matches(arg, names, n=1)
            suggestion = close[0] if close else None
    hint = f" (did you mean '{suggestion}'?)" if suggestion else ""
    what = "cannot read a design: No such file or directory" + \
        ("" if looks_like_a_path else ", and no shipped design has this name")
    return Problem("unknown-design", f"{what}{hint}; shipped designs: {', '.join(names) or '(none)'}"
                   " (`modkit designs`), or give the path of a design file",
                   SourceLocation(arg), subject=arg, valid=tuple(names))


def _design_files(folder: Path) -> list[str]:
    """The names of the YAML files in ``folder`` (at most a few hundred looked at), or none."""
    try:
        found = []
        for p in folder.iterdir():
            if p.suffix in (".yaml", ".yml"):
                found.append(p.name)
            if len(found) >= 500:
                break
        return found
    except OSError:
        return []
