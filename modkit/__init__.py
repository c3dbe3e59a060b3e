"""modkit: author, compile, learn and walk modular legged robots (Bioloid kit).

The public face::

    from modkit import compile_design
    robot = compile_design("designs/hexapod.yaml")
    robot.write("models/hexapod")

Importing modkit loads none of its layers (nor MuJoCo, trimesh or numpy) and changes no
environment variable: each name below is imported from its module when it is first used.
The layers, each importing only those below it (checked by ``tests/test_layers.py``)::

    cli        the command line
    runs       experiments, the walk/run pipeline, the paper's reproduction
    report     figures, gait diagrams, the video
    sim        the MuJoCo runtime, events, learning by twitching, walking
    export     MJCF and URDF writers, the overlap check, the compiler
    build      assembly, inertias, meshes, the limb/sensor map (no simulator)
    design     the design graph and its YAML language
    catalogue  the part catalogue
    controller twitch learner and Tegotae controller (numpy only: no simulator, no modkit layer)
    io         bounded reading of files from strangers, checked fields, output folders
    errors, geometry, shipped, progress, _version
"""

from __future__ import annotations

import importlib

from modkit._version import __version__

_PUBLIC = {  # name -> module that defines it
    "Catalogue": "modkit.catalogue.parts", "PartKind": "modkit.catalogue.parts",
    "PartType": "modkit.catalogue.parts", "Port": "modkit.catalogue.parts",
    "load_catalogue": "modkit.catalogue.parts",
    "CompiledRobot": "modkit.export.compiler", "compile_design": "modkit.export.compiler",
    "validate": "modkit.export.compiler",
    "Design": "modkit.design.graph", "DesignBuilder": "modkit.design.graph",
    "PartInstance": "modkit.design.graph", "Role": "modkit.design.graph",
    "SubAssembly": "modkit.design.graph",
    "design_to_yaml": "modkit.design.dsl", "load_design": "modkit.design.dsl",
    "parse_design": "modkit.design.dsl", "design_parameters": "modkit.design.dsl",
    "CatalogueError": "modkit.errors", "DesignError": "modkit.errors",
    "ModkitError": "modkit.errors", "Problem": "modkit.errors", "SourceLocation": "modkit.errors",
    "Limb": "modkit.assembly.limbs", "LimbMap": "modkit.assembly.limbs",
}

__all__ = sorted(_PUBLIC) + ["__version__"]


def __getattr__(name: str):
    if name in _PUBLIC:
        value = getattr(importlib.import_module(_PUBLIC[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'modkit' has no attribute {name!r}")


def __dir__() -> list[str]:
    return __all__
