"""modkit: author, compile, learn and walk modular legged robots (Bioloid kit).

The public face::

    from modkit import load_design, compile_design, load_catalogue
    robot = compile_design("designs/hexapod.yaml")
    robot.write("build/hexapod")
"""

__version__ = "0.1.0"

import os as _os

# Offscreen rendering (the walk videos) on machines without a display: MuJoCo picks its GL
# backend when it is first imported. EGL unless the user chose another (e.g. osmesa).
_os.environ.setdefault("MUJOCO_GL", "egl")

from .catalogue import Catalogue, PartKind, PartType, Port, load_catalogue  # noqa: E402
from .compiler import CompiledRobot, compile_design, validate  # noqa: E402
from .design import Design, DesignBuilder, PartInstance, Role, SubAssembly  # noqa: E402
from .dsl import design_to_yaml, load_design, parse_design  # noqa: E402
from .errors import CatalogueError, DesignError, ModkitError, Problem, SourceLocation  # noqa: E402
from .limbs import Limb, LimbMap  # noqa: E402

__all__ = [
    "Catalogue", "CatalogueError", "CompiledRobot", "Design", "DesignBuilder", "DesignError",
    "Limb", "LimbMap", "ModkitError", "PartInstance", "PartKind", "PartType", "Port", "Problem",
    "Role", "SourceLocation", "SubAssembly", "compile_design", "design_to_yaml",
    "load_catalogue", "load_design", "parse_design", "validate",
]
