"""Whether this machine has the offscreen OpenGL library that ``MUJOCO_GL`` names, asked before
MuJoCo makes a context: a context made without it fails half-built, and its destructor then
prints a traceback when it is collected (``MUJOCO_GL=osmesa`` without libosmesa6)."""

from __future__ import annotations

import ctypes.util
import os

LIBRARIES = {"egl": ("EGL", "libegl1"), "osmesa": ("OSMesa", "libosmesa6")}  # backend: (library, Debian)


def missing_backend() -> str | None:
    """Why the backend ``MUJOCO_GL`` names cannot work here (its library is not installed), or
    None when it may (or it is one this check does not know, such as glfw)."""
    backend = os.environ.get("MUJOCO_GL", "").strip().lower()
    if backend not in LIBRARIES:
        return None
    library, package = LIBRARIES[backend]
    if ctypes.util.find_library(library):
        return None
    other = "osmesa" if backend == "egl" else "egl"
    return (f"no offscreen OpenGL: MUJOCO_GL={backend}, but the {library} library is not installed "
            f"(Debian: apt-get install {package}); install it, or set MUJOCO_GL={other}")
