"""A JSON Schema of the YAML design language, made from what :mod:`modkit.design.dsl` accepts.

Editors with the YAML language server complete and check a design as it is typed when its
first line names the schema::

    # yaml-language-server: $schema=../docs/design.schema.json

The shipped copy is ``docs/design.schema.json``; the tests check that it is what
:func:`design_schema` makes and that every shipped design validates against it. Regenerate it
after changing the language::

    python -m modkit.design.json_schema > docs/design.schema.json

Its keys are the DSL's (``TOP_KEYS``, ``ASSEMBLY_KEYS`` and those its readers of connections
and overrides take), in the same order; the tests compare them with the keys the DSL names as
valid when it refuses an unknown one. The schema checks the form (keys, names, port
references, turns, roles, signs); what needs the catalogue or the geometry (part types and
their ports, a connected tree, one lift and one swing servo per limb) is left to ``modkit
validate``. The shipped part types are offered for completion, but any name is allowed, so that
a design for another catalogue (``--catalogue``) validates too.
"""

from __future__ import annotations

import json
import sys

from modkit.catalogue.parts import PartKind, load_catalogue
from modkit.design.graph import AXES, TURNS, Role
from modkit.io.schema import NAME

DRAFT = "http://json-schema.org/draft-07/schema#"  # the draft the YAML language server knows best
_PIECE = NAME.pattern
NAME_PATTERN = f"^{_PIECE}$"
DOTTED_PATTERN = f"^{_PIECE}(\\.{_PIECE})*$"  # a part inside sub-assemblies: leg_fl.hip
PORT_PATTERN = f"^{_PIECE}(\\.{_PIECE})+$"  # part.port, the part possibly dotted


def _part_types() -> list[dict]:
    """The shipped part types a design can use (every kind but the connector), for completion."""
    catalogue = load_catalogue()
    return [{"const": n, "description": f"{catalogue[n].kind.value}: {catalogue[n].description}; "
             f"ports: {', '.join(catalogue[n].port_names) or 'none'}"}
            for n in catalogue.names if catalogue[n].kind is not PartKind.CONNECTOR]


def design_schema() -> dict:
    """The JSON Schema (draft 7) of a design file, as a JSON-ready dict."""
    ref = lambda name: {"$ref": f"#/definitions/{name}"}
    described = lambda name, text: {"allOf": [ref(name)], "description": text}  # draft 7 ignores
    # the siblings of a $ref, so a described reference wraps it
    parts = {"type": "object", "description": "part instances by name: a part type of the catalogue "
             "(`modkit parts`) or the name of a sub-assembly",
             "propertyNames": ref("dotted_name"), "additionalProperties": ref("part_type")}
    connections = {"type": "array", "description": "each joins two ports by one connector",
                   "items": ref("connection")}
    servos = {"type": "object", "description": "overrides of the derived servo roles and signs, by "
              "servo (a dotted name inside sub-assemblies); marked as overrides in the limb map",
              "propertyNames": ref("dotted_name"), "additionalProperties": ref("override")}
    top = {
        "modkit": {"description": "reserved (not read)"},
        "name": described("name", "the robot's name; the compiled files are named after it"),
        "description": {"description": "free text (not read)"},
        "forward": {"enum": list(AXES), "default": "+x", "description": "the walking direction, "
                    "in the root part's frame"},
        "root": described("dotted_name", "the central body (a part of kind body, which carries the "
                          "IMU); one of `parts`"),
        "assemblies": {"type": "object", "description": "reusable sub-assemblies (a leg), by name; "
                       "a part whose type is one of these names is a copy of it",
                       "propertyNames": ref("name"), "additionalProperties": ref("assembly")},
        "parts": parts,
        "connections": connections,
        "servos": servos,
    }
    assembly = {
        "parts": parts,
        "connections": connections,
        "ports": {"type": "object", "description": "names for the sub-assembly's outer ports, as "
                  "other connections see them: alias -> part.port inside it",
                  "propertyNames": ref("name"), "additionalProperties": ref("port")},
        "servos": servos,
    }
    connection = {
        "from": described("port", "the parent's port, part.port"),
        "to": described("port", "the child's port, part.port"),
        "turn": {"type": "integer", "enum": list(TURNS), "default": 0, "description": "degrees "
                 "counter-clockwise about the outward normal of the `from` port (the connector "
                 "locks in 90 degree steps)"},
    }
    override = {
        "role": {"enum": [r.value for r in Role], "description": "lift (moves the foot mostly "
                 "vertically), swing (mostly forward) or other (held at 0 while walking)"},
        "sign": {"type": "integer", "enum": [1, -1], "description": "+1 or -1: the sign that makes "
                 "a positive lift raise the foot and a positive swing move it forward"},
    }
    return {
        "$schema": DRAFT,
        "title": "modkit design",
        "description": "A legged robot of Robotis Bioloid kit parts for modkit: part instances "
                       "joined port to port (docs/designing.md).",
        "type": "object",
        "required": ["name", "root", "parts"],
        "additionalProperties": False,
        "properties": top,
        "definitions": {
            "name": {"type": "string", "pattern": NAME_PATTERN, "description": "letters, digits, "
                     "'_' and '-', starting with a letter, at most 64 characters"},
            "dotted_name": {"type": "string", "pattern": DOTTED_PATTERN, "description": "a name, or "
                            "names joined by dots for a part inside sub-assemblies (leg_fl.hip)"},
            "port": {"type": "string", "pattern": PORT_PATTERN, "description": "part.port (the part "
                     "may be dotted; a sub-assembly's port by its alias: leg_fl.mount)"},
            "part_type": {"anyOf": [*_part_types(), described("name", "a sub-assembly, or a part type "
                                                               "of another catalogue")]},
            "connection": {"type": "object", "required": ["from", "to"],
                           "additionalProperties": False, "properties": connection},
            "override": {"type": "object", "additionalProperties": False, "properties": override},
            "assembly": {"type": "object", "required": ["parts"], "additionalProperties": False,
                         "properties": assembly},
        },
    }


def schema_text() -> str:
    """:func:`design_schema` as the text of ``docs/design.schema.json``."""
    return json.dumps(design_schema(), indent=2) + "\n"


if __name__ == "__main__":  # pragma: no cover
    sys.stdout.write(schema_text())
