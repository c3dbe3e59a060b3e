"""Tables for people (modkit/report/tables.py): plain text with every column aligned under its
header, and markdown whose every row has as many cells as its header."""

from __future__ import annotations

from modkit.report.tables import markdown_row, markdown_table, text_table


def gfm_cells(line: str) -> list[str]:
    """The cells a GitHub-flavoured markdown renderer reads in a table row: the pipes at either
    end dropped, the rest split at each pipe, each cell stripped."""
    inner = line.strip()
    inner = inner[1:] if inner.startswith("|") else inner
    inner = inner[:-1] if inner.endswith("|") else inner
    return [c.strip() for c in inner.split("|")]


def test_a_text_table_lines_each_column_up_under_its_header():
    text = text_table([["R1", 0.25, "swing"], ["L12", 3, None]], ["limb", "speed", "role"])
    lines = text.splitlines()
    assert lines == ["limb  speed  role",
                     "----  -----  -----",
                     "R1    0.25   swing",
                     "L12   3      None"]
    starts = [lines[0].index(h) for h in ("limb", "speed", "role")]
    for line in lines[2:]:  # each cell begins where its header does, two spaces after the widest
        assert [line[s - 2:s] for s in starts[1:]] == ["  ", "  "]
    assert all(line == line.rstrip() for line in lines)  # no trailing blanks


def test_a_text_table_is_as_wide_as_its_widest_cell_header_or_not():
    lines = text_table([["a-very-long-cell", "x"]], ["a", "b"]).splitlines()
    assert lines[1] == "-" * len("a-very-long-cell") + "  -"
    assert lines[0] == "a".ljust(len("a-very-long-cell")) + "  b"
    assert text_table([], ["only", "header"]).splitlines() == ["only  header", "----  ------"]


def test_a_markdown_row_has_a_cell_per_value_an_empty_one_blank():
    assert markdown_row(["a", 1, 0.5]) == "| a | 1 | 0.5 |"
    assert markdown_row(["a", "", "c"]) == "| a | | c |"
    assert markdown_row([0, None]) == "| 0 | None |"  # falsy values are still shown
    assert gfm_cells(markdown_row(["a", "", "c"])) == ["a", "", "c"]


def test_a_markdown_table_is_its_header_its_rule_and_a_row_each():
    lines = markdown_table(["case", "gait"], ([name, gait] for name, gait in [("push", "(1,3)(2,4)"),
                                                                              ("block", "")]))
    assert lines == ["| case | gait |", "|---|---|", "| push | (1,3)(2,4) |", "| block | |"]
    width = len(gfm_cells(lines[0]))
    assert all(len(gfm_cells(line)) == width for line in lines)
    assert markdown_table(["a"], []) == ["| a |", "|---|"]


def test_a_range_whose_ends_print_alike_is_one_value_and_counts_agree():
    from modkit.report.tables import counted, span

    assert span(62.4, 74.0, unit="%") == "62-74 %" and span(99.2, 98.9, unit="%") == "99 %"
    assert span(0.5, 0.54, "{:.1f}") == "0.5" and span(1, 2, "{:.0f}", "s") == "1-2 s"
    assert counted(1, "motor") == "1 motor" and counted(3, "motor") == "3 motors"
    assert counted(2, "body", "bodies") == "2 bodies"
