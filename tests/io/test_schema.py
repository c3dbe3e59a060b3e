"""Typed reading of YAML mappings (modkit/io/schema.py): values quoted short and plain in
messages, names and ranges checked as documented, did-you-mean hints from the closest choice,
and a Reader that records each problem located at the line and column it was written."""

from __future__ import annotations

import math

import pytest

from modkit.io.schema import (
    EXCERPT,
    MAX_CHOICES_TEXT,
    NAME_RULE,
    SHORTLIST,
    Range,
    Reader,
    choices_text,
    did_you_mean,
    excerpt,
    name_error,
    quote,
)
from modkit.io.yamlsource import load_yaml


@pytest.mark.parametrize("value, text", [
    ("abc", "'abc'"), (3, "3"), (-7, "-7"), (2.5, "2.5"), (0.1 + 0.2, "0.3"), (1e300, "1e+300"),
    (math.nan, "nan"), (True, "True"), (None, "None"), (10 ** 15, "1000000000000000"),
    (10 ** 15 + 1, "an integer of 16 digits"), (-10 ** 20, "an integer of 21 digits"),
])
def test_a_value_is_quoted_as_its_repr_numbers_plainly(value, text):
    assert quote(value) == text


def test_a_long_value_is_clipped_to_the_limit_and_a_long_string_says_how_long_it_was():
    assert quote("x" * (EXCERPT - 2)) == "'" + "x" * (EXCERPT - 2) + "'"  # its repr just fits
    long = quote("x" * 50)
    assert long == "'" + "x" * (EXCERPT - 4) + "... (50 characters)"
    assert quote(["a"] * 30) == "['a', 'a', 'a', 'a', 'a', 'a', 'a', '..."  # no length for a list
    assert len(quote(["a"] * 30)) == EXCERPT
    assert quote("x" * 50, limit=10) == "'xxxxxx... (50 characters)"


def test_an_integer_too_long_for_python_to_print_is_quoted_by_its_digits():
    """A turn of 10**5000 in a design built in Python: check_references quotes it in its
    bad-turn message; Python refuses to print integers of more than 4300 digits."""
    assert quote(10 ** 5000) == "an integer of 5001 digits"


def test_an_excerpt_is_one_printable_line_at_most_the_limit():
    assert excerpt("a\nb\tc") == "a\\nb\\tc"
    assert excerpt(12) == "12"
    assert excerpt("y" * 50) == "y" * (EXCERPT - 3) + "..." and len(excerpt("y" * 50)) == EXCERPT
    assert excerpt("\x00" * 30, 10) == "\\x00\\x0..."  # escaped first, then clipped


@pytest.mark.parametrize("value", ["leg", "leg_r1", "L-2", "a" * 64, "A0"])
def test_a_name_is_letters_digits_underscore_and_dash_from_a_letter_up_to_64(value):
    assert name_error(value, "part") is None


@pytest.mark.parametrize("value, quoted", [
    ("1leg", "'1leg'"), ("leg r1", "'leg r1'"), ("a.b", "'a.b'"), ("", "''"), ("_x", "'_x'"),
    ("a" * 65, quote("a" * 65)), (3, "3"), (None, "None"), ("leg\n", "'leg\\n'"),
])
def test_anything_else_is_refused_saying_what_a_name_is(value, quoted):
    assert name_error(value, "part name") == f"part name {quoted} is not {NAME_RULE}"


def test_a_hint_names_the_closest_choice_or_nothing():
    assert did_you_mean("hron", ["horn", "back", "bottom"]) == " (did you mean 'horn'?)"
    assert did_you_mean("zzzz", ["horn", "back"]) == ""
    assert did_you_mean("h" * 101, ["h" * 101]) == ""  # too long to compare
    many = [f"servo_{w}" for w in ("alpha", "bravo", "charlie", "delta", "echo", "foxtrot", "golf",
                                   "hotel", "india", "juliet", "kilo", "lima", "mike", "november",
                                   "oscar", "papa", "quebec", "romeo", "sierra", "tango")]
    assert len(many) > SHORTLIST  # the shortlist by shared letter pairs still finds it
    assert did_you_mean("servo_sierre", many) == " (did you mean 'servo_sierra'?)"
    assert did_you_mean(7, ["7", "8"]) == " (did you mean '7'?)"


def test_choices_are_listed_sorted_as_many_as_fit():
    assert choices_text(["right", "left", "horn"]) == "horn, left, right"
    assert choices_text([100, 9, 10]) == "9, 10, 100"  # numbers by value
    assert choices_text([]) == "(none)"
    names = [f"{c}" * 30 for c in "abcdefghijklmnopqrst"]
    text = choices_text(names)
    shown = text.rsplit(" and ", 1)[0].split(", ")
    assert shown == sorted(names)[:len(shown)] and text.endswith(f" and {20 - len(shown)} more")
    assert len(text.rsplit(" and ", 1)[0]) <= MAX_CHOICES_TEXT
    assert choices_text(["x" * 300]) == "x" * 37 + "..."  # each choice an excerpt, one shown always


def test_a_range_holds_numbers_between_its_bounds_and_nothing_else():
    metres = Range(0.0, 1.0, "m")
    assert str(metres) == "0 <= x <= 1 m"
    assert [x in metres for x in (0, 0.0, 0.5, 1, 1.0)] == [True] * 5
    assert [x in metres for x in (-1e-12, 1.0000001, math.nan, math.inf, True, False, "0.5", None)] == \
        [False] * 8
    open_low = Range(0.0, 45.0, "degrees", closed_low=False)
    assert str(open_low) == "0 < x <= 45 degrees" and 0.0 not in open_low and 1e-9 in open_low
    assert str(Range(-2 * math.pi, 2 * math.pi, "rad")) == "-6.28319 <= x <= 6.28319 rad"
    assert str(Range(1e-4, 10.0)) == "0.0001 <= x <= 10"


DOC = """\
mass: 1e-3
size: [0.1, 2e-2, 0.3]
count: 7
kind: sevro
flag: true
colour: {r: 1}
nmae: x
name: 1abc
"""


@pytest.fixture()
def read():
    data, source = load_yaml(DOC, "part.yaml")
    problems: list = []
    return data, Reader(source, problems), problems


def test_the_reader_returns_good_values_and_none_with_a_located_problem_for_bad_ones(read):
    data, r, problems = read
    assert r.field(data, (), "count", "int") == 7
    assert r.field(data, (), "colour", "mapping") == {"r": 1}
    assert r.field(data, (), "absent", "str", default="none") == "none"  # optional: no problem
    assert problems == []
    assert r.field(data, (), "mass", "number") is None
    assert r.field(data, (), "size", "vec3") is None
    assert r.field(data, (), "flag", "number") is None  # true is no number
    assert r.field(data, (), "kind", "str", choices=("servo", "foot")) is None
    assert r.field(data, (), "absent", "str") is None
    assert [(p.code, str(p.location)) for p in problems] == [
        ("wrong-type", "part.yaml:1:7"), ("wrong-type", "part.yaml:2:7"), ("wrong-type", "part.yaml:5:7"),
        ("invalid-choice", "part.yaml:4:7"), ("missing-field", "part.yaml:1:1")]
    mass, size, flag, kind, absent = (p.message for p in problems)
    # PyYAML reads 1e-3 (no '.') as text: the message says so and how to write it
    assert mass == ("'mass' must be a number, not '1e-3' (YAML 1.1 reads 1e-3 as text, an exponent "
                    "without a '.': write 1.0e-3)")
    assert size.endswith("(YAML 1.1 reads 2e-2 as text, an exponent without a '.': write 2.0e-2)")
    assert flag == "'flag' must be a number, not True"
    assert kind == "'kind' is 'sevro' (did you mean 'servo'?); valid: foot, servo"
    assert problems[3].valid == ("foot", "servo") and problems[3].subject == "'sevro'"
    assert absent == "missing required field 'absent'"


def test_unknown_keys_are_located_at_the_key_with_a_hint_and_the_valid_keys(read):
    data, r, problems = read
    r.only_keys(data, (), ("mass", "size", "count", "kind", "flag", "colour", "name"), "part 'x'")
    [p] = problems
    assert (p.code, str(p.location), p.subject) == ("unknown-field", "part.yaml:7:1", "'nmae'")
    assert p.message == ("part 'x' has no field 'nmae' (did you mean 'name'?); valid: colour, count, "
                         "flag, kind, mass, name, size")


def test_names_and_ranges_are_checked_where_they_were_written(read):
    data, r, problems = read
    assert r.check_name(data["name"], ("name",), "the part's name") is False
    assert r.check_name("servo", ("kind",), "a kind") is True
    assert r.check_range(data["count"], Range(0, 5, "legs"), ("count",), "'count'") is False
    assert r.check_range(3, Range(0, 5, "legs"), ("count",), "'count'") is True
    assert [(p.code, str(p.location), p.message) for p in problems] == [
        ("bad-name", "part.yaml:8:7", f"the part's name '1abc' is not {NAME_RULE}"),
        ("out-of-range", "part.yaml:3:8", "'count' is 7; valid: 0 <= x <= 5 legs")]
    assert problems[1].valid == ("0 <= x <= 5 legs",)
    r.check_name(data["name"], ("name",), "the name", at_key=True)
    assert str(problems[-1].location) == "part.yaml:8:1"  # at the key this time
