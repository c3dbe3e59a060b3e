"""The compiler pipeline: design -> validated, assembled robot -> URDF, MJCF, meshes, maps.

Everything is checked and built in memory first (MuJoCo compiles the scene
from the spec with its meshes as in-memory assets); only then is the output
folder written (:mod:`modkit.outputs`), each file renamed into place and the
folder removed again if the writing fails, so a failed compile leaves nothing
half-written behind.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import mujoco

from modkit._version import __version__
from modkit.build.assembly import Robot, assemble
from modkit.build.limbs import Addresses, LimbMap, derive_limb_map, with_addresses
from modkit.build.meshes import robot_meshes
from modkit.catalogue.parts import Catalogue, load_catalogue
from modkit.design.dsl import load_design
from modkit.design.graph import Design
from modkit.errors import DesignError, Problem, SourceLocation, deduplicated, raise_if_errors
from modkit.export.mjcf import build_spec
from modkit.export.overlap import find_overlaps
from modkit.export.urdf import build_urdf, urdf_xml
from modkit.io.outputs import OutputFolder

MESH_DIR = "meshes"


@dataclass(frozen=True, eq=False)
class CompiledRobot:
    robot: Robot
    limb_map: LimbMap
    spec: mujoco.MjSpec
    model: mujoco.MjModel
    urdf_bytes: bytes
    meshes: dict
    warnings: tuple[Problem, ...] = field(default=())

    @property
    def name(self) -> str:
        return self.robot.design.name

    def mjcf_xml(self) -> str:
        return self.spec.to_xml()

    def write(self, out_dir: str | Path, force: bool = False) -> dict[str, Path]:
        """Write every output into ``out_dir`` (:class:`modkit.outputs.OutputFolder`: new, empty
        or an earlier modkit output, whose files are replaced; anything else is refused); return
        the paths. The folder is complete or, if the writing fails, absent."""
        with OutputFolder.claim(out_dir, "compile", force=force, transactional=True) as folder:
            return self.write_into(folder)

    def write_into(self, folder: OutputFolder, under: str = "") -> dict[str, Path]:
        """Write every output into ``folder``, below its subfolder ``under`` if given."""
        at = (under + "/") if under else ""
        for name, data in self.meshes.items():
            folder.write_bytes(f"{at}{MESH_DIR}/{name}.stl", data)
        paths = {"mjcf": folder.write_text(f"{at}{self.name}.xml", self.mjcf_xml()),
                 "urdf": folder.write_bytes(f"{at}{self.name}.urdf", self.urdf_bytes),
                 "maps": folder.write_json(f"{at}maps.json", self.maps_document())}
        return {**paths, "meshes": folder.path / f"{at}{MESH_DIR}"}

    def maps_document(self) -> dict:
        return {
            "format": "modkit-maps/1",
            "generator": {"modkit": __version__, "mujoco": mujoco.__version__},
            "design": self.robot.design.file,
            "mjcf": f"{self.name}.xml",
            "urdf": f"{self.name}.urdf",
            **self.limb_map.to_dict(),
            "warnings": [str(w) for w in self.warnings],
        }


def _addresses(model: mujoco.MjModel, robot: Robot) -> Addresses:
    actuators = {j.name: model.actuator(j.name).id for j in robot.revolute_joints}
    qpos = {j.name: int(model.jnt_qposadr[model.joint(j.name).id]) for j in robot.revolute_joints}
    sensors = {model.sensor(i).name: (int(model.sensor_adr[i]), int(model.sensor_dim[i]))
               for i in range(model.nsensor)}
    return Addresses(actuators, qpos, sensors)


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
    spec = build_spec(robot, meshes)
    try:
        model = spec.compile()
    except ValueError as exc:  # MuJoCo's compiler names the element; its info is our location
        raise DesignError((Problem("mujoco-compile", f"MuJoCo cannot compile the robot: {exc}",
                                   design.location or SourceLocation(design.file)),)) from None
    limb_map = with_addresses(limb_map, _addresses(model, robot))
    urdf = urdf_xml(build_urdf(robot, MESH_DIR), MESH_DIR)
    return CompiledRobot(robot, limb_map, spec, model, urdf, meshes,
                         tuple(p for p in problems if not p.is_error))


def validate(path: str | Path, catalogue: Catalogue | None = None) -> list[Problem]:
    """Every problem of a design file (errors and warnings), without raising."""
    try:
        compiled = compile_design(path, catalogue)
    except DesignError as exc:
        return deduplicated(exc.problems)
    return list(compiled.warnings)
