"""What the shipped part bodies' shapes give, computed once and kept beside the part files in
``parts/derived/``: each body's mesh (binary STL) and its mass properties at its mass. Compiling a
design of kit parts reads them here instead of making them with trimesh, whose import (with
scipy's) is 0.35 s of every run's start (issue 28). Keyed by the shapes themselves
(:func:`modkit.catalogue.shapes.shapes_key`), so that a body whose shapes differ from the shipped
ones (a catalogue of the user's, a printed body) is simply not found here and is made as before.
``python -m modkit.catalogue.derive`` writes the folder; ``tests/catalogue/test_derived.py``
checks that it is current, to the byte."""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path

from modkit.io import documents
from modkit.shipped import data_dir

FOLDER = "derived"  # in the shipped parts/
INDEX = "bodies.json"


def folder() -> Path:
    """``parts/derived/`` of the shipped catalogue."""
    return data_dir("parts") / FOLDER


@cache
def _index() -> dict:
    """The store's index (shapes key -> mesh file and mass properties by mass), or empty when
    there is none or it is not of its format."""
    try:
        doc = documents.read(folder() / INDEX, documents.DERIVED_BODIES)
    except documents.DocumentError:
        return {}
    bodies = doc.get("bodies")
    return bodies if isinstance(bodies, dict) else {}


def stored_mesh(key: str) -> bytes | None:
    """The binary STL kept for the shapes of ``key``, or None."""
    entry = _index().get(key)
    if not isinstance(entry, dict) or not isinstance(entry.get("mesh"), str):
        return None
    try:
        return (folder() / Path(entry["mesh"]).name).read_bytes()
    except OSError:
        return None


def stored_mass_properties(key: str, mass: float):
    """(centre of mass, inertia about it) kept for the shapes of ``key`` at ``mass`` (kg), or
    None."""
    entry = _index().get(key)
    found = entry.get("mass_properties", {}).get(repr(float(mass))) if isinstance(entry, dict) else None
    if not isinstance(found, dict):
        return None
    com, inertia = found.get("com"), found.get("inertia")
    if not (isinstance(com, list) and len(com) == 3 and isinstance(inertia, list) and len(inertia) == 3):
        return None
    return tuple(float(x) for x in com), tuple(tuple(float(x) for x in row) for row in inertia)


def index_document(bodies: dict) -> str:
    """The store's index as it is written: ``bodies`` (shapes key -> {"part", "body", "mesh",
    "mass_properties": {repr(mass): {"com", "inertia"}}}), keys sorted."""
    return json.dumps({"format": documents.DERIVED_BODIES, "made_by": "python -m modkit.catalogue.derive",
                       "bodies": bodies}, indent=1, sort_keys=True) + "\n"
