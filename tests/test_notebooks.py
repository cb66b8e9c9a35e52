"""The notebooks themselves: golden cells present and stored, no error outputs, small files.

nbval (run by pytest over book/chapters) compares the golden cells; these tests make sure
there is something to compare, since lax mode passes a golden cell with no stored output.
"""

from pathlib import Path

import nbformat
import pytest

CHAPTERS = sorted((Path(__file__).parents[1] / "book" / "chapters").glob("*.ipynb"))
GOLDEN_TAGS = {"keep_output", "nbval-check-output"}


def tags(cell):
    return set(cell.get("metadata", {}).get("tags", []))


def test_there_are_chapters():
    assert CHAPTERS, "no chapter notebooks found"


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_chapter_has_stored_golden_cells(path):
    nb = nbformat.read(path, as_version=4)
    golden = [c for c in nb.cells if c.cell_type == "code" and tags(c) & GOLDEN_TAGS]
    assert golden, f"{path.name} has no golden cell"
    for cell in golden:
        assert tags(cell) >= GOLDEN_TAGS, f"golden cell needs both tags: {cell.source}"
        assert cell.execution_count is not None, f"golden cell has no count: {cell.source}"
        # printed text, or a table glued as Markdown (nbval compares its text/markdown)
        text = [
            o
            for o in cell.outputs
            if o.output_type in ("stream", "execute_result")
            or (o.output_type == "display_data" and "text/markdown" in o.data)
        ]
        assert text, f"golden cell has no stored text output: {cell.source}"


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_chapter_holds_no_error_and_only_golden_outputs(path):
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        assert all(o.output_type != "error" for o in cell.outputs), cell.source
        if not tags(cell) & GOLDEN_TAGS:
            assert not cell.outputs, f"output stored outside a golden cell: {cell.source[:60]}"


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_chapter_is_small(path):
    assert path.stat().st_size < 100 * 1024


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_first_code_cell_imports_without_path_edits(path):
    nb = nbformat.read(path, as_version=4)
    code = [c.source for c in nb.cells if c.cell_type == "code"]
    assert code
    assert "import" in code[0]
    assert all("sys.path" not in src for src in code)
