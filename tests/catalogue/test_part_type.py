"""What a part type is (modkit/catalogue/part_type.py): a number read with its source as
``{value, source}``, refused with one located problem when it is not one or out of its range;
a part type's ports, bodies and mass; and its name spelt for files."""

from __future__ import annotations

import numpy as np
import pytest

from modkit.catalogue.part_type import MASS, SIZE, PartKind, Sourced, file_stem, read_sourced
from modkit.io.schema import Reader
from modkit.io.yamlsource import load_yaml

NUMBERS = """\
mass: {value: 0.055, source: datasheet}
heavy: {value: 20, source: guess}
point: {value: [0.01, 0.02, 0.03], source: drawing}
short: {value: [0.01, 0.02], source: drawing}
unsourced: {value: 0.1}
valueless: {source: x}
extra: {value: 0.1, source: x, unit: kg}
"""


def read(key: str, n: int | None, valid):
    data, source = load_yaml(NUMBERS, "part.yaml")
    problems: list = []
    return read_sourced(Reader(source, problems), data, (), key, n, valid), [str(p) for p in problems]


@pytest.mark.parametrize("key, n, valid, value, problems", [
    ("mass", None, MASS, Sourced(0.055, "datasheet"), []),
    ("point", 3, SIZE, Sourced((0.01, 0.02, 0.03), "drawing"), []),
    ("heavy", None, MASS, None, ["part.yaml:2:16: 'heavy' is 20; valid: 0.0001 <= x <= 10 kg"]),
    ("short", 3, SIZE, None, ["part.yaml:4:16: 'short' value must be a list of 3 numbers"]),
    ("unsourced", None, MASS, Sourced(0.1, ""), ["part.yaml:5:12: missing required field 'source'"]),
    ("valueless", None, MASS, None, ["part.yaml:6:12: 'valueless' needs a 'value'"]),
    ("extra", None, MASS, Sourced(0.1, "x"),
     ["part.yaml:7:32: 'extra' has no field 'unit'; valid: source, value"]),
    ("absent", None, MASS, None, ["part.yaml:1:1: missing required field 'absent'"]),
])
def test_a_number_is_read_with_its_source_or_refused_where_it_is(key, n, valid, value, problems):
    assert read(key, n, valid) == (value, problems)


def test_a_servo_part_type_has_its_ports_bodies_and_mass(catalogue):
    servo = catalogue.parts["ax12a"]
    assert servo.kind is PartKind.SERVO and servo.servo is not None
    assert [b.name for b in servo.bodies] == ["case", "horn"]
    assert servo.mass == pytest.approx(sum(b.mass.value for b in servo.bodies))
    for body in servo.bodies:
        assert body.mass_properties.mass == pytest.approx(body.mass.value)
    horn = servo.port("horn")
    frame = horn.frame()
    np.testing.assert_allclose(frame[:3, 2], horn.normal)  # z: out of the port
    np.testing.assert_allclose(frame[:3, 0], horn.ref)  # x: its reference direction
    np.testing.assert_allclose(frame[:3, 3], horn.pos)
    assert servo.port_names[0] == "horn"
    with pytest.raises(KeyError):
        servo.port("hron")
    with pytest.raises(KeyError):
        servo.body("shaft")


def test_a_name_is_spelt_for_files_in_letters_digits_underscores_and_dashes(catalogue):
    assert file_stem("ax12a") == "ax12a"
    assert file_stem("printed_ring(ports=6, radius=0.072)") == "printed_ring--ports-6--radius-0p072"
    assert file_stem("printed_bar(pairs=3, offset=-0.01)") == "printed_bar--pairs-3--offset-m0p01"
    assert all(t.file_stem == t.name for t in catalogue.parts.values())  # a fixed part's name as it is
