"""An MP4 of a walk, rendered offscreen with MuJoCo (EGL or OSMesa) and encoded by imageio-ffmpeg.

Without a working GL backend the caller gets :class:`NoVideo` with the reason,
and the run goes on without a video.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from modkit.export.compiler import CompiledRobot
from modkit.io.outputs import atomic_path

FPS = 25


class NoVideo(Exception):
    """Why no video could be made."""


def render_walk(compiled: CompiledRobot, qpos: np.ndarray, control_dt: float, path: Path,
                width: int = 640, height: int = 480, fps: int = FPS) -> Path:
    """An MP4 at ``path`` of a walk's ``qpos`` (one row per control tick of ``control_dt`` s),
    seen from the ``track`` camera at ``fps`` frames/s, about real time.

    Raises NoVideo when imageio, offscreen OpenGL or the encoder fails; then no file is left."""
    try:
        import imageio.v2 as imageio
    except ImportError as exc:  # pragma: no cover - a declared dependency
        raise NoVideo(f"imageio is not installed ({exc}); pip install imageio imageio-ffmpeg") from None
    model = compiled.model
    data = mujoco.MjData(model)
    try:
        renderer = mujoco.Renderer(model, height, width)
    except Exception as exc:  # GL backends fail with many types; the message is what matters
        raise NoVideo(f"no offscreen OpenGL ({type(exc).__name__}: {exc}); set MUJOCO_GL=egl or "
                      "MUJOCO_GL=osmesa (Debian libosmesa6)") from None
    every = max(1, round(1.0 / (fps * control_dt)))
    try:
        with atomic_path(path) as tmp, imageio.get_writer(
                tmp, fps=fps, codec="libx264", quality=7, macro_block_size=8,
                ffmpeg_log_level="error") as writer:
            for q in qpos[::every]:
                data.qpos[:] = q
                mujoco.mj_forward(model, data)
                renderer.update_scene(data, camera="track")
                # imageio's stub types Writer.__enter__ as returning the base class; it returns self
                writer.append_data(renderer.render())  # type: ignore[attr-defined]
    except (OSError, RuntimeError, ValueError) as exc:  # the encoder failed: no half a video
        raise NoVideo(f"the video encoder failed ({type(exc).__name__}: {exc})") from None
    finally:
        renderer.close()
    return path
