"""``${...}`` in a design: a parameter's value, or small arithmetic over parameters and repeat indices.

Inside ``${}`` go names (of parameters and of repeat indices), integer and decimal numbers, the
operators ``+ - * / // %``, unary minus (and plus) and parentheses: ``${legs}``, ``${i * 90}``,
``${(i + 1) % legs}``. The text is parsed with :mod:`ast` and only those node types are
evaluated, by this module; nothing is ever passed to ``eval``. ``/`` divides as Python does
(``7 / 2`` is 3.5), ``//`` and ``%`` give integers of integers.

A scalar that is exactly one ``${expr}`` takes the expression's value with its type
(:func:`substitute` of ``"${t}"`` is the int 90); in a longer string each ``${expr}`` is
written into it, an integer as digits (``leg_${i}`` is ``leg_2``), a float as Python writes
it (``40.0``), a string as it is. ``${`` always starts an expression (there is no escape).

Everything a stranger's file could use to make this slow or large is bounded: an expression
has at most :data:`MAX_EXPRESSION` characters, every number it makes at most
:data:`MAX_MAGNITUDE` in size, and a string after substitution at most :data:`MAX_TEXT`
characters.
"""

from __future__ import annotations

import ast
import keyword
import math
import operator
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from modkit.errors import ModkitError
from modkit.io.schema import choices_text, did_you_mean, excerpt, name_error, quote

Value = int | float | str

OPEN, CLOSE = "${", "}"
MAX_EXPRESSION = 200  # characters inside one ${}
MAX_MAGNITUDE = 10 ** 15  # the largest number an expression may make (a count, a turn, an index)
MAX_TEXT = 1000  # characters of a string once its ${} are written in
ALLOWED = ("names of parameters and repeat indices, numbers, + - * / // %, unary minus and "
           "parentheses")

_BINARY: dict[type, tuple[str, Callable[[Any, Any], Any]]] = {
    ast.Add: ("+", operator.add), ast.Sub: ("-", operator.sub), ast.Mult: ("*", operator.mul),
    ast.Div: ("/", operator.truediv), ast.FloorDiv: ("//", operator.floordiv),
    ast.Mod: ("%", operator.mod)}
_UNARY: dict[type, Callable[[Any], Any]] = {ast.USub: operator.neg, ast.UAdd: operator.pos}
_WHAT = {ast.Call: "a function call", ast.Attribute: "an attribute", ast.Subscript: "an index",
         ast.Compare: "a comparison", ast.BoolOp: "'and'/'or'", ast.IfExp: "'if'-'else'",
         ast.Lambda: "a lambda", ast.Pow: "'**'", ast.Tuple: "a tuple", ast.List: "a list",
         ast.Dict: "a mapping", ast.Set: "a set", ast.JoinedStr: "an f-string",
         ast.Starred: "'*'", ast.NamedExpr: "':='", ast.Not: "'not'", ast.Invert: "'~'",
         ast.BitAnd: "'&'", ast.BitOr: "'|'", ast.BitXor: "'^'", ast.LShift: "'<<'",
         ast.RShift: "'>>'", ast.MatMult: "'@'", ast.GeneratorExp: "a generator",
         ast.ListComp: "a comprehension", ast.Await: "'await'", ast.Slice: "a slice"}


class ExpressionError(ModkitError, ValueError):
    """A ``${}`` that cannot be evaluated: ``code`` (``expression-syntax``, ``undefined-name``,
    ``division-by-zero``, ``expression-not-allowed``, ``not-a-number``, ``expression-too-large``)
    and a message saying what is wrong in it and what would be valid."""

    def __init__(self, code: str, message: str):
        super().__init__(message)
        self.code = code
        self.message = message


@dataclass(frozen=True)
class Piece:
    """One ``${expression}`` of a template: the expression and where it starts in the text."""

    expression: str
    start: int


def has_template(text: object) -> bool:
    """Whether ``text`` is a string with a ``${`` in it (to be substituted)."""
    return isinstance(text, str) and OPEN in text


def index_name_error(name: Any, what: str) -> str | None:
    """Why ``name`` cannot name a parameter or a repeat index, which expressions read, or None:
    a name (:data:`modkit.io.schema.NAME_RULE`) without '-' and not a Python keyword."""
    why = name_error(name, what)
    if why is not None:
        return why
    if "-" in name:
        return (f"{what} {quote(name)} has a '-', which would read as a minus in ${{}}: use '_' "
                "instead")
    if keyword.iskeyword(name):
        return f"{what} {quote(name)} is a reserved word of ${{}} expressions: choose another name"
    return None


def pieces(text: str) -> list[Piece]:
    """The ``${...}`` of ``text``, in order; ExpressionError for one that is not closed."""
    found = []
    at = text.find(OPEN)
    while at >= 0:
        end = text.find(CLOSE, at + len(OPEN))
        if end < 0:
            raise ExpressionError("expression-syntax", f"'${{' at character {at + 1} of "
                                  f"{quote(text)} is not closed by '}}'")
        found.append(Piece(text[at + len(OPEN):end], at))
        at = text.find(OPEN, end + 1)
    return found


def substitute(text: str, names: Mapping[str, Value]) -> Value:
    """``text`` with each ``${expression}`` evaluated over ``names``: the value itself (its
    type kept) when the text is exactly one ``${expression}``, else the string with the values
    written in. ExpressionError for the first expression that cannot be evaluated."""
    if len(text) > MAX_TEXT:  # before any is evaluated: ${} that make nothing would not show it
        raise ExpressionError("expression-too-large", f"{quote(text)} is longer than {MAX_TEXT} "
                              "characters")
    found = pieces(text)
    if len(found) == 1 and found[0].start == 0 and text.endswith(CLOSE) and \
            len(found[0].expression) + len(OPEN) + len(CLOSE) == len(text):
        return evaluate(found[0].expression, names)
    out, last, length = [], 0, 0
    for piece in found:
        out += [text[last:piece.start], _written(evaluate(piece.expression, names))]
        length += len(out[-2]) + len(out[-1])
        last = piece.start + len(OPEN) + len(piece.expression) + len(CLOSE)
        if length > MAX_TEXT:
            break
    out.append(text[last:])
    result = "".join(out)
    if len(result) > MAX_TEXT:
        raise ExpressionError("expression-too-large", f"{quote(text)} makes a string of more than "
                              f"{MAX_TEXT} characters")
    return result


def names_in(text: str) -> list[str]:
    """The names the ``${}`` of ``text`` use, each once, in order (none for one that does not
    parse)."""
    seen: list[str] = []
    for piece in pieces(text):
        try:
            tree = _parsed(piece.expression.strip())
        except ExpressionError:
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.Name) and node.id not in seen:
                seen.append(node.id)
    return seen


def evaluate(expression: str, names: Mapping[str, Value]) -> Value:
    """The value of ``expression`` (the text inside ``${}``) over ``names``; ExpressionError
    when it does not parse, uses what is not allowed or a name not in ``names``, divides by
    zero, computes with a string or makes a number too large."""
    return _value(_parsed(expression.strip()), expression, names)


@lru_cache(maxsize=1024)
def _parsed(expression: str) -> ast.expr:
    """The syntax tree of ``expression``, checked for its length and its syntax only."""
    if not expression:
        raise ExpressionError("expression-syntax", "'${}' is empty: write a parameter's name or an "
                              f"expression inside it ({ALLOWED})")
    if len(expression) > MAX_EXPRESSION:
        raise ExpressionError("expression-too-large", f"the expression {quote(expression)} has "
                              f"{len(expression)} characters; at most {MAX_EXPRESSION} are allowed")
    try:
        return ast.parse(expression, mode="eval").body
    except (SyntaxError, ValueError, MemoryError, RecursionError) as exc:
        why = exc.msg if isinstance(exc, SyntaxError) else "it does not parse"
        raise ExpressionError("expression-syntax", f"'${{{excerpt(expression)}}}' is not an "
                              f"expression ({why}); allowed: {ALLOWED}") from None


def _value(node: ast.expr, expression: str, names: Mapping[str, Value]) -> Value:
    """The value of one node (the tree is at most MAX_EXPRESSION characters deep)."""
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and \
            not isinstance(node.value, bool):
        return _bounded(node.value, expression)
    if isinstance(node, ast.Name):
        if node.id not in names:
            valid = choices_text(names) if names else "(none: the design declares no parameters)"
            raise ExpressionError("undefined-name", f"'${{{excerpt(expression)}}}' uses "
                                  f"{quote(node.id)}, which is not a parameter or a repeat index"
                                  f"{did_you_mean(node.id, names)}; defined: {valid}")
        return names[node.id]
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
        operand = _number(_value(node.operand, expression, names), "-", expression)
        return _UNARY[type(node.op)](operand)
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        symbol, apply = _BINARY[type(node.op)]
        a = _number(_value(node.left, expression, names), symbol, expression)
        b = _number(_value(node.right, expression, names), symbol, expression)
        if symbol in ("/", "//", "%") and b == 0:
            raise ExpressionError("division-by-zero", f"'${{{excerpt(expression)}}}' divides by "
                                  f"zero ({_written(a)} {symbol} 0)")
        return _bounded(apply(a, b), expression)
    what = _WHAT.get(type(getattr(node, "op", node)), _WHAT.get(type(node), None))
    if what is None:
        what = quote(node.value) if isinstance(node, ast.Constant) else type(node).__name__
    raise ExpressionError("expression-not-allowed", f"'${{{excerpt(expression)}}}' uses {what}, "
                          f"which is not allowed in ${{}}; allowed: {ALLOWED}")


def _number(value: Value, symbol: str, expression: str) -> int | float:
    """``value`` when it is a number; ExpressionError when it is a string."""
    if isinstance(value, str):
        raise ExpressionError("not-a-number", f"'${{{excerpt(expression)}}}' computes with the "
                              f"string {quote(value)}, but '{symbol}' needs numbers (a string "
                              "parameter goes in alone, as ${name})")
    return value


def _bounded(value: int | float, expression: str) -> int | float:
    """``value`` when it is finite and at most MAX_MAGNITUDE in size."""
    if (isinstance(value, float) and not math.isfinite(value)) or abs(value) > MAX_MAGNITUDE:
        raise ExpressionError("expression-too-large", f"'${{{excerpt(expression)}}}' makes a number "
                              f"beyond {MAX_MAGNITUDE:.0e} in size")
    return value


def _written(value: Value) -> str:
    """``value`` as it is written into a longer string: an int as digits, a float as Python
    writes it, a string as it is."""
    return value if isinstance(value, str) else repr(value)
