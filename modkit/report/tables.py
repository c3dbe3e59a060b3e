"""Tables for people, in one place: plain text for the terminal, markdown for the reports."""

from __future__ import annotations

from collections.abc import Iterable, Sequence


def text_table(rows: Sequence[Sequence[object]], header: Sequence[str]) -> str:
    """``rows`` under ``header`` as plain text: each column left-aligned to its widest cell, the
    header underlined with dashes."""
    cells = [[str(c) for c in r] for r in [*rows, header]]
    widths = [max(len(r[i]) for r in cells) for i in range(len(header))]

    def line(r: Sequence[str]) -> str:
        return "  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip()

    return "\n".join([line(cells[-1]), line(["-" * w for w in widths])] + [line(r) for r in cells[:-1]])


def markdown_row(cells: Iterable[object]) -> str:
    """One row of a markdown table: ``| a | b |`` (an empty cell is ``| |``)."""
    return "|" + "|".join(f" {c} " if str(c) else " " for c in cells) + "|"


def markdown_table(header: Sequence[object], rows: Iterable[Iterable[object]]) -> list[str]:
    """A markdown table's lines: the header, the ``|---|`` rule, the rows."""
    return [markdown_row(header), "|---" * len(header) + "|", *(markdown_row(r) for r in rows)]


def span(low: float, high: float, fmt: str = "{:.0f}", unit: str = "") -> str:
    """A range as a reader writes it: ``62-74 %``, or one value where both ends print alike
    (``99 %``, not ``99-99 %``)."""
    a, b = fmt.format(low), fmt.format(high)
    return (a if a == b else f"{a}-{b}") + (f" {unit}" if unit else "")


def counted(n: int, one: str, many: str | None = None) -> str:
    """``n`` things, the noun agreeing: ``1 motor``, ``2 motors`` (``many``: an irregular plural)."""
    return f"{n} {one if n == 1 else many or one + 's'}"
