"""The compiler pipeline: design -> validated, assembled robot -> URDF, MJCF, meshes, maps.

Everything is checked and built in memory first (MuJoCo compiles the scene
from the spec with its meshes as in-memory assets); only then is the output
folder written (:mod:`modkit.io.outputs`), each file renamed into place and the
folder removed again if the writing fails, so a failed compile leaves nothing
half-written behind.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import mujoco

from modkit._version import __version__
from modkit.assembly.limbs import Addresses, LimbMap, derive_limb_map, with_addresses
from modkit.assembly.meshes import robot_meshes
from modkit.assembly.robot import Robot, assemble
from modkit.catalogue.parts import Catalogue, load_catalogue
from modkit.design.dsl import load_design
from modkit.design.graph import Design
from modkit.errors import DesignError, Problem, SourceLocation, deduplicated, raise_if_errors
from modkit.export.mjcf import SceneNames, build_spec
from modkit.export.overlap import find_overlaps
from modkit.export.urdf import build_urdf, urdf_xml
from modkit.io import documents
from modkit.io.outputs import OutputFolder

MESH_DIR = "meshes"


@dataclass(frozen=True)
class ModelIndex:
    """Where the elements the MJCF writer made (:class:`~modkit.export.mjcf.SceneNames`) are in
    the compiled model: ids, and addresses in ``qpos`` and ``sensordata``."""

    names: SceneNames
    actuators: dict[str, int]  # servo -> actuator id
    joints: dict[str, int]  # servo -> joint id
    qpos: dict[str, int]  # servo -> qpos address
    forces: dict[str, int]  # load cell part -> force sensor id
    imu: dict[str, int]  # "gyro", "accelerometer", "orientation" -> sensordata address
    feet: dict[str, int]  # foot part -> geom id
    root_body: int
    floor: int

    @classmethod
    def of(cls, model: mujoco.MjModel, names: SceneNames) -> ModelIndex:
        """Look the writer's element names up in the compiled ``model``; raise KeyError if one is missing."""
        joints = {s: model.joint(j).id for s, j in names.joints.items()}
        return cls(names, {s: model.actuator(a).id for s, a in names.actuators.items()}, joints,
                   {s: int(model.jnt_qposadr[j]) for s, j in joints.items()},
                   {c: model.sensor(f).id for c, f in names.forces.items()},
                   {k: int(model.sensor_adr[model.sensor(n).id]) for k, n in names.imu.items()},
                   {f: model.geom(g).id for f, g in names.feet.items()},
                   model.body(names.root_body).id, model.geom(names.floor).id)


@dataclass(frozen=True, eq=False)
class CompiledRobot:
    """The robot, its limb map, its MuJoCo spec and model, where the writer's elements are in
    the model (``index``), its URDF and meshes."""

    robot: Robot
    limb_map: LimbMap
    spec: mujoco.MjSpec
    model: mujoco.MjModel
    index: ModelIndex
    meshes: dict
    warnings: tuple[Problem, ...] = field(default=())

    @cached_property
    def urdf_bytes(self) -> bytes:
        """The URDF document (:mod:`modkit.export.urdf`, written with lxml), built the first time
        it is asked for: 5-10 ms of CPU for the quadruped."""
        return urdf_xml(build_urdf(self.robot, MESH_DIR), MESH_DIR)

    @property
    def name(self) -> str:
        """The design's name, which the MJCF and URDF files are named after."""
        return self.robot.design.name

    def mjcf_xml(self) -> str:
        """The MuJoCo spec as an MJCF document (XML text)."""
        return self.spec.to_xml()

    def write(self, out_dir: str | Path, force: bool = False) -> dict[str, Path]:
        """Write every output into ``out_dir`` (:class:`modkit.io.outputs.OutputFolder`: new, empty
        or an earlier modkit output, whose files are replaced; anything else is refused); return
        the paths. The folder is complete or, if the writing fails, absent."""
        with OutputFolder.claim(out_dir, "compile", force=force, transactional=True,
                                writes=tuple(self.files.values())) as folder:
            return self.write_into(folder)

    @property
    def files(self) -> dict[str, str]:
        """The names of the outputs besides ``meshes/``: the MJCF, the URDF and ``maps.json``."""
        return {"mjcf": f"{self.name}.xml", "urdf": f"{self.name}.urdf", "maps": "maps.json"}

    def write_into(self, folder: OutputFolder, under: str = "") -> dict[str, Path]:
        """Write every output into ``folder``, below its subfolder ``under`` if given."""
        at = (under + "/") if under else ""
        for name, data in self.meshes.items():
            folder.write_bytes(f"{at}{MESH_DIR}/{name}.stl", data)
        names = self.files
        paths = {"mjcf": folder.write_text(at + names["mjcf"], self.mjcf_xml()),
                 "maps": folder.write_json(at + names["maps"], self.maps_document()),
                 "urdf": folder.write_bytes(at + names["urdf"], self.urdf_bytes)}
        return {**paths, "meshes": folder.path / f"{at}{MESH_DIR}"}

    def maps_document(self) -> dict:
        """The content of ``maps.json``: the limb map with its model addresses, the modkit and
        MuJoCo versions, the design and output file names, and the warnings."""
        return {
            "format": documents.MAPS,
            "generator": {"modkit": __version__, "mujoco": mujoco.__version__},
            "design": self.robot.design.file,
            **({"parameters": dict(self.robot.design.parameters)}  # a family member's values
               if self.robot.design.parameters else {}),
            "mjcf": self.files["mjcf"],
            "urdf": self.files["urdf"],
            **self.limb_map.to_dict(),
            "warnings": [str(w) for w in self.warnings],
        }


def _addresses(model: mujoco.MjModel, index: ModelIndex) -> Addresses:
    """The limb map's record of the model's addresses (for maps.json and its readers)."""
    sensors = {model.sensor(i).name: (int(model.sensor_adr[i]), int(model.sensor_dim[i]))
               for i in range(model.nsensor)}
    return Addresses(dict(index.actuators), dict(index.qpos), sensors, dict(index.names.forces),
                     dict(index.names.imu))


def compile_design(design: Design | str | Path, catalogue: Catalogue | None = None) -> CompiledRobot:
    """Validate and compile; raise DesignError with every problem found."""
    if not isinstance(design, Design):
        design = load_design(design)
    catalogue = catalogue or load_catalogue()
    robot = assemble(design, catalogue)
    limb_map, problems = derive_limb_map(robot)
    problems = list(robot.warnings) + problems + find_overlaps(robot)
    raise_if_errors(problems)
    meshes = robot_meshes(robot)
    spec, names = build_spec(robot, meshes)
    try:
        model = spec.compile()
    except ValueError as exc:  # MuJoCo's compiler names the element; its info is our location
        raise DesignError((Problem("mujoco-compile", f"MuJoCo cannot compile the robot: {exc}",
                                   design.location or SourceLocation(design.file)),)) from None
    index = ModelIndex.of(model, names)
    limb_map = with_addresses(limb_map, _addresses(model, index))
    return CompiledRobot(robot, limb_map, spec, model, index, meshes,
                         tuple(p for p in problems if not p.is_error))


def validate(path: str | Path, catalogue: Catalogue | None = None) -> list[Problem]:
    """Every problem of a design file (errors and warnings), without raising."""
    try:
        compiled = compile_design(path, catalogue)
    except DesignError as exc:
        return deduplicated(exc.problems)
    return list(compiled.warnings)
