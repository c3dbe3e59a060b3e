"""Writers: the MuJoCo scene (MjSpec) and the URDF, the overlap check, and the compiler that
returns the compiled robot.

This is the lowest layer that imports MuJoCo, which picks its OpenGL backend when it is first
imported: offscreen EGL (for the walk videos on machines without a display) unless the user
chose another, e.g. ``MUJOCO_GL=osmesa``.
"""

import os as _os

from modkit.signals import signals_held as _signals_held

_os.environ.setdefault("MUJOCO_GL", "egl")
with _signals_held():  # a SIGTERM while its C extension initialises would fail the import
    import mujoco as _mujoco  # noqa: F401
