"""What ``modkit view`` shows: a compiled design (in memory, or a folder that ``modkit compile``
wrote), or a run folder with its ``replay.npz``. Folders come from strangers: the model must
be the one its ``maps.json`` names, every file it reads (meshes, includes) must lie inside the
folder, and the replay must fit the model; anything else is one :class:`ViewError`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco

from modkit.assembly.limbs import LimbMap
from modkit.errors import ModkitError
from modkit.export.compiler import CompiledRobot
from modkit.io import documents
from modkit.view.replay import Replay
from modkit.view.scene import ViewScene

REPLAY = "replay.npz"
MAPS = "maps.json"


class ViewError(ModkitError):
    """Why a folder cannot be viewed: its path and what is wrong."""

    def __init__(self, path: Path, problem: str, expected: str = ""):
        super().__init__(f"{path}: {problem}" + (f"; expected {expected}" if expected else ""))
        self.path, self.problem, self.expected = path, problem, expected


@dataclass(frozen=True, eq=False)
class ViewTarget:
    """A model to show, its marks, the run to replay (None for a design), its title, and why
    a run folder has no replay (None otherwise)."""

    title: str
    model: mujoco.MjModel
    scene: ViewScene
    limb_map: LimbMap
    replay: Replay | None = None
    no_replay: str | None = None

    @classmethod
    def of_compiled(cls, compiled: CompiledRobot) -> ViewTarget:
        """A design compiled in memory."""
        return cls(compiled.name, compiled.model, ViewScene.of(compiled.model, compiled.limb_map),
                   compiled.limb_map)


def is_folder_target(path: Path) -> bool:
    """Whether ``path`` is a folder to view rather than a design (a file or a shipped name)."""
    return path.is_dir()


def open_folder(folder: Path) -> ViewTarget:
    """A run folder (``model/`` and ``replay.npz``) or a compiled folder (``maps.json`` and the
    MJCF it names) as a :class:`ViewTarget`; ViewError otherwise."""
    model_dir = folder / "model" if (folder / "model" / MAPS).is_file() else folder
    if not (model_dir / MAPS).is_file():
        raise ViewError(folder, "neither a run folder nor a compiled design's folder",
                        "a run folder (model/maps.json and replay.npz, as `modkit run` writes) or a folder "
                        "`modkit compile` wrote (maps.json and <name>.xml)")
    try:
        maps = documents.read(model_dir / MAPS, documents.MAPS)
    except documents.DocumentError as exc:
        raise ViewError(model_dir / MAPS, f"not a limb map this modkit reads ({exc.found})",
                        f"a {documents.MAPS} document") from None
    try:
        limb_map = LimbMap.from_dict(maps)
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise ViewError(model_dir / MAPS, f"its limb map is incomplete ({type(exc).__name__}: {exc})",
                        f"a {documents.MAPS} document as `modkit compile` writes it") from None
    model = _model(model_dir, maps.get("mjcf"))
    try:
        scene = ViewScene.of(model, limb_map)
    except KeyError as exc:
        raise ViewError(model_dir / MAPS, f"the map does not fit the model: {exc.args[0]}") from None
    title = str(maps.get("robot", folder.name))
    if model_dir == folder:  # a compiled design's folder
        return ViewTarget(title, model, scene, limb_map)
    replay_path = folder / REPLAY
    if not replay_path.is_file():
        return ViewTarget(title, model, scene, limb_map, no_replay=f"{replay_path.name} is missing (a run "
                          "made before modkit recorded one, or one that was stopped before its walk ended)")
    try:
        replay = Replay.of(documents.read_replay(replay_path))
    except documents.DocumentError as exc:
        raise ViewError(replay_path, f"not a replay this modkit reads ({exc.found})",
                        f"a {documents.REPLAY} archive as `modkit run` writes it") from None
    if not replay.frames:
        return ViewTarget(title, model, scene, limb_map, no_replay=f"{replay_path.name} holds no frame")
    if replay.qpos.shape[1] != model.nq or replay.servos != tuple(s.name for s in limb_map.servos):
        raise ViewError(replay_path, f"its states do not fit the model in {model_dir.name}/ "
                        f"({replay.qpos.shape[1]} numbers a state, the model has {model.nq})",
                        "the replay of this run's model")
    return ViewTarget(title, model, scene, limb_map, replay)


def _model(folder: Path, mjcf) -> mujoco.MjModel:
    """The MJCF ``mjcf`` (a plain file name) of ``folder``, every file it reads inside the folder."""
    if not isinstance(mjcf, str) or not mjcf or Path(mjcf).name != mjcf or not mjcf.endswith(".xml"):
        raise ViewError(folder / MAPS, f"its 'mjcf' is {mjcf!r}", "the plain name of an .xml file beside it")
    path = folder / mjcf
    if not path.is_file():
        raise ViewError(path, "missing", f"the model that {MAPS} names")
    root = folder.resolve()
    try:
        read = [Path(p) for p in mujoco.mju_getXMLDependencies(str(path))]
    except Exception as exc:  # MuJoCo's parser says what is wrong with the XML
        raise ViewError(path, f"not a model MuJoCo reads ({str(exc).strip()[:300]})") from None
    outside = [p for p in read if not p.resolve().is_relative_to(root)]
    if outside:
        raise ViewError(path, f"it reads {outside[0]}, outside its folder",
                        "meshes and includes inside the folder")
    try:
        return mujoco.MjModel.from_xml_path(str(path))
    except Exception as exc:
        raise ViewError(path, f"not a model MuJoCo compiles ({str(exc).strip()[:300]})") from None
