"""The design DSL: sub-assemblies, the builder API, and the YAML round trip."""

from __future__ import annotations

import networkx as nx
from conftest import DESIGNS, REPO

import modkit
from modkit.design.dsl import design_to_yaml, load_design, parse_design
from modkit.design.graph import AssemblyConnection, DesignBuilder, PartInstance, SubAssembly
from modkit.shipped import shipped_designs


def test_every_shipped_design_survives_a_yaml_round_trip():
    for name in DESIGNS:
        design = load_design(shipped_designs()[name])
        again = parse_design(design_to_yaml(design), "<round-trip>")
        assert again == design
        assert again.graph().number_of_edges() == len(design.connections)


def test_sub_assemblies_expand_with_prefixed_names():
    # the yaw-hip hexapod: the names and connections of its lower_leg sub-assemblies
    design = load_design(REPO / "designs/hexapod_yaw_hip.yaml")
    names = {p.name for p in design.parts}
    for leg in ("fl", "fr", "ml", "mr", "rl", "rr"):
        assert {f"leg_{leg}.knee", f"leg_{leg}.cell", f"leg_{leg}.foot", f"hip_{leg}"} <= names
    assert sum(p.part_type == "ax12a" for p in design.parts) == 12
    assert sum(p.part_type == "load_cell" for p in design.parts) == 6
    g = design.graph()
    assert nx.is_tree(nx.Graph(g)) and g.number_of_nodes() == len(design.parts)
    # the port alias 'mount' of the sub-assembly resolves to the knee's own port
    c = next(c for c in design.connections if c.a.part == "hip_fl" and c.a.port == "horn")
    assert (c.b.part, c.b.port, c.turn) == ("leg_fl.knee", "left", 90)


def test_the_builder_makes_the_same_design_as_yaml():
    yaml_design = load_design(REPO / "designs/quadruped_yaw_hip.yaml")  # built below part by part
    inner = (("knee.horn", "knee_hub.nx"), ("knee_hub.pz", "femur.end_a"),
             ("femur.end_b", "ankle_hub.ny"))
    parts = tuple(PartInstance(n, t) for n, t in (
        ("knee", "ax12a"), ("knee_hub", "hub"), ("femur", "beam_40"), ("ankle_hub", "hub"),
        ("cell", "load_cell"), ("foot", "foot")))
    def lower_leg(shank_face: str, mount: str) -> SubAssembly:
        connections = tuple(AssemblyConnection(a, b) for a, b in inner) + (
            AssemblyConnection(f"ankle_hub.{shank_face}", "cell.top"),
            AssemblyConnection("cell.bottom", "foot.mount"))
        return SubAssembly("lower_leg", parts, connections, (("mount", mount),))
    b = DesignBuilder("quadruped_yaw_hip", root="body", root_type="spine", forward="+x")
    for leg in ("fl", "fr", "rl", "rr"):
        b.add(f"hip_{leg}", "ax12a")
    for leg in ("fl", "fr", "rl", "rr"):
        mirrored = leg in ("fr", "rl")
        b.use(f"leg_{leg}", lower_leg("nx" if mirrored else "px", "knee.right" if mirrored else "knee.left"))
    for leg, port in (("fl", "left_front"), ("fr", "right_front"), ("rl", "left_rear"),
                      ("rr", "right_rear")):
        b.connect(f"body.{port}", f"hip_{leg}.bottom", 180)
    for leg in ("fl", "fr", "rl", "rr"):
        b.connect(f"hip_{leg}.horn", f"leg_{leg}.mount", 270 if leg in ("fr", "rl") else 90)
    built = b.build()
    assert sorted(built.parts, key=lambda p: p.name) == sorted(yaml_design.parts, key=lambda p: p.name)
    key = lambda c: (str(c.a), str(c.b), c.turn)
    assert sorted(map(key, built.connections)) == sorted(map(key, yaml_design.connections))
    a = modkit.compile_design(built).limb_map
    y = modkit.compile_design(yaml_design).limb_map
    assert [(l.label, l.lift, l.swing) for l in a.limbs] == [(l.label, l.lift, l.swing) for l in y.limbs]


def test_overrides_are_applied_and_marked():
    text = (REPO / "designs/quadruped_yaw_hip.yaml").read_text() + (  # its servo names
        "servos:\n  hip_fl: {sign: -1}\n  leg_fl.knee: {role: other}\n")
    m = modkit.compile_design(parse_design(text, "q.yaml")).limb_map
    hip, knee = m.servo("hip_fl"), m.servo("leg_fl.knee")
    assert hip.overridden and hip.sign == -1 and hip.role is modkit.Role.SWING
    assert knee.overridden and knee.role is modkit.Role.OTHER
    assert m.limb("L1").lift is None
    assert not m.servo("hip_fr").overridden
