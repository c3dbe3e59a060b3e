"""Write ``parts/derived/`` (:mod:`modkit.catalogue.derived`): every shipped part body's mesh and
mass properties, made with trimesh. Run ``python -m modkit.catalogue.derive`` after changing a
part file's shapes or masses; ``tests/catalogue/test_derived.py`` fails until then."""

from __future__ import annotations

import sys
from pathlib import Path

from modkit.catalogue import derived
from modkit.catalogue.parts import Catalogue, load_catalogue
from modkit.catalogue.shapes import computed_mass_properties, computed_mesh, shapes_key


def derived_files(catalogue: Catalogue) -> dict[str, bytes]:
    """The store's files (name -> bytes) for every body of the catalogue's part types."""
    bodies: dict[str, dict] = {}
    files: dict[str, bytes] = {}
    for name in sorted(catalogue.parts):
        for body in catalogue.parts[name].bodies:
            key = shapes_key(body.shapes)
            mesh = f"{name}.{body.name}.stl"
            entry = bodies.setdefault(key, {"part": name, "body": body.name, "mesh": mesh,
                                            "mass_properties": {}})
            files.setdefault(entry["mesh"], computed_mesh(body.shapes))
            mp = computed_mass_properties(body.shapes, float(body.mass.value))
            entry["mass_properties"][repr(mp.mass)] = {"com": list(mp.com),
                                                       "inertia": [list(row) for row in mp.inertia]}
    files[derived.INDEX] = derived.index_document(bodies).encode()
    return files


def write(target: Path) -> list[Path]:
    """Write the store for the shipped catalogue into ``target``; the paths written."""
    target.mkdir(parents=True, exist_ok=True)
    written = []
    for name, data in derived_files(load_catalogue()).items():
        (target / name).write_bytes(data)
        written.append(target / name)
    return written


if __name__ == "__main__":
    for path in write(derived.folder()):
        print(path)
    sys.exit(0)
