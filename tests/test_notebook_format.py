"""The chapters read in the book's column: no code line, and no line a golden cell prints,
wider than the line length that book/chapters/ruff.toml sets for the notebooks."""

import tomllib
from pathlib import Path

import nbformat
import pytest

CHAPTERS_DIR = Path(__file__).parents[1] / "book" / "chapters"
CHAPTERS = sorted(CHAPTERS_DIR.glob("*.ipynb"))
WIDTH = tomllib.loads((CHAPTERS_DIR / "ruff.toml").read_text())["line-length"]


def long_lines(lines):
    return [(n, line) for n, line in enumerate(lines, 1) if len(line) > WIDTH]


def output_lines(cell):
    for out in cell.get("outputs", []):
        if out.output_type == "stream":
            yield from out.text.splitlines()
        elif out.output_type in ("execute_result", "display_data"):
            yield from out.data.get("text/plain", "").splitlines()


def test_the_width_is_the_column():
    # about 75 characters of a code cell show at 1280 px; the PDF's column holds more
    assert 70 <= WIDTH <= 76


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_no_code_line_is_wider_than_the_column(path):
    nb = nbformat.read(path, as_version=4)
    wide = [
        (k, n, line)
        for k, cell in enumerate(nb.cells)
        if cell.cell_type == "code"
        for n, line in long_lines(cell.source.splitlines())
    ]
    assert not wide, "\n".join(f"cell {k} line {n} ({len(s)}): {s}" for k, n, s in wide)


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_no_golden_output_line_is_wider_than_the_column(path):
    nb = nbformat.read(path, as_version=4)
    wide = [
        (k, line)
        for k, cell in enumerate(nb.cells)
        if cell.cell_type == "code"
        for _, line in long_lines(list(output_lines(cell)))
    ]
    assert not wide, "\n".join(f"cell {k} ({len(s)}): {s}" for k, s in wide)


def test_the_check_sees_a_wide_line():
    assert long_lines(["x" * WIDTH, "y" * (WIDTH + 1)]) == [(2, "y" * (WIDTH + 1))]


def text_tables(lines):
    """Lines that look like a row of a table printed as text: two or more " | "."""
    return [line for line in lines if line.count(" | ") >= 2]


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_no_golden_cell_prints_a_table_as_text(path):
    # a table is a Markdown table (lib.tables), so that the page and the PDF show a table
    nb = nbformat.read(path, as_version=4)
    rows = [
        (k, line)
        for k, cell in enumerate(nb.cells)
        if cell.cell_type == "code"
        for line in text_tables(list(output_lines(cell)))
    ]
    assert not rows, "\n".join(f"cell {k}: {s}" for k, s in rows)


def test_the_table_check_sees_a_printed_table():
    assert text_tables(["a | b | c", "a | b", "x = 1"]) == ["a | b | c"]
