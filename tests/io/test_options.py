"""Numeric command-line options (modkit/io/options.py): a value outside its documented range, or
no number at all, is refused with a message that states the range, its unit and the count."""

from __future__ import annotations

import argparse

import pytest

from modkit.io.options import AMPLITUDE, DURATION, SEED, WAYPOINT, number, numbers


@pytest.mark.parametrize("kind, valid, text, message", [
    (float, DURATION, "nan", "'nan' must be a number from 1 to 3600 (s)"),
    (float, DURATION, "inf", "'inf' must be a number from 1 to 3600 (s)"),
    (float, DURATION, "1e400", "'1e400' must be a number from 1 to 3600 (s)"),
    (float, DURATION, "0.5", "'0.5' must be a number from 1 to 3600 (s)"),
    (int, SEED, "1.5", "'1.5' must be an integer from 0 to 4294967295"),
    (int, SEED, "-1", "'-1' must be an integer from 0 to 4294967295"),
    (float, AMPLITUDE, "0", "'0' must be a number from more than 0 to 45 (degrees)"),  # open below
])
def test_a_number_outside_its_range_is_refused_with_the_range(kind, valid, text, message):
    with pytest.raises(argparse.ArgumentTypeError) as info:
        number(kind, valid)(text)
    assert str(info.value) == message


def test_a_number_inside_its_range_is_read_as_its_kind():
    assert number(float, DURATION)("3600") == 3600.0 and number(float, DURATION)("1") == 1.0
    assert number(int, SEED)(str(2 ** 32 - 1)) == 2 ** 32 - 1
    assert type(number(int, SEED)("7")) is int and type(number(float, AMPLITUDE)("10")) is float


def test_argparse_names_the_option_and_the_range():
    parser = argparse.ArgumentParser(prog="modkit walk", exit_on_error=False)
    parser.add_argument("--duration", type=number(float, DURATION))
    parser.add_argument("--seed", type=number(int, SEED))
    assert parser.parse_args(["--duration", "20", "--seed", "3"]) == argparse.Namespace(duration=20.0, seed=3)
    with pytest.raises(argparse.ArgumentError) as info:
        parser.parse_args(["--duration", "nan"])
    assert str(info.value) == "argument --duration: 'nan' must be a number from 1 to 3600 (s)"


def test_comma_separated_numbers_are_checked_each_and_counted():
    assert numbers("1,-2.5,100", WAYPOINT, "--to") == [1.0, -2.5, 100.0]
    assert numbers("0,0", WAYPOINT, "--to", count=2) == [0.0, 0.0]
    each = "each number from -100 to 100 (m)"
    for text, count, message in [("1,2", 3, f"--to '1,2': expected 3 comma-separated numbers, {each}"),
                                 ("1,200", None, f"--to '1,200': expected comma-separated numbers, {each}"),
                                 ("1,x", None, f"--to '1,x': expected comma-separated numbers, {each}"),
                                 ("1,nan", None, f"--to '1,nan': expected comma-separated numbers, {each}")]:
        with pytest.raises(ValueError) as info:
            numbers(text, WAYPOINT, "--to", count)
        assert str(info.value) == message
