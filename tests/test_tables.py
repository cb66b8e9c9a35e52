"""lib.tables: the Markdown a chapter shows for a table of results."""

import pytest

from lib import tables


def test_a_table_has_its_header_alignment_and_rows():
    md = tables.table(["x [m]", "n"], [["0.100", 3], ["a|b", 4]]).data
    assert md.splitlines() == [
        "| x [m] | n |",
        "| :-- | --: |",
        "| 0.100 | 3 |",
        r"| a\|b | 4 |",
    ]


def test_alignment_by_column():
    md = tables.table(["a", "b", "c"], [[1, 2, 3]], align="rcl").data
    assert md.splitlines()[1] == "| --: | :-: | :-- |"


@pytest.mark.parametrize("align", ["lr", "lrrr", "lrx"])
def test_bad_alignment_names_align(align):
    with pytest.raises(ValueError, match="^align"):
        tables.table(["a", "b", "c"], [], align=align)


def test_a_short_row_names_its_index():
    with pytest.raises(ValueError, match=r"^rows\[1\]"):
        tables.table(["a", "b"], [[1, 2], [3]])


def test_no_header_names_header():
    with pytest.raises(ValueError, match="^header"):
        tables.table([], [])


@pytest.mark.parametrize("brk", ["\n", "\r", "\r\n"])
def test_a_line_break_in_a_cell_keeps_the_row_whole(brk):
    text = tables.table(["a", "b"], [[f"one{brk}two", "x|y"]]).data
    lines = text.split("\n")
    assert len(lines) == 3
    assert "\r" not in text
    assert lines[2] == r"| one two | x\|y |"
