"""The two kinds of code cell (DESIGN.md, Notebooks): what a reader sees and what is folded.

A teaching cell is shown and holds no assert and no glue; a proof cell is folded
(``hide-input``), opens with a comment that names its claim, and its fold's button
(myst-nb's per-cell ``code_prompt_show``) reads that same claim. The shown cells read in
order: a name a shown cell uses is defined by an earlier shown cell or named by the claim of
an earlier fold that defines it. Each chapter shows at most 150 lines of code.
"""

import ast
import builtins
import re
from pathlib import Path

import nbformat
import pytest

CHAPTERS = sorted((Path(__file__).parents[1] / "book" / "chapters").glob("*.ipynb"))
FOLDED = {"hide-input", "remove-input", "hide-cell", "remove-cell"}
KINDS = ("Check:", "Set-up:", "Table:", "Figure:", "Solution:")
MOST_SHOWN_LINES = 150


def folded(cell):
    return bool(FOLDED & set(cell.get("metadata", {}).get("tags", [])))


def code_cells(path):
    return [c for c in nbformat.read(path, as_version=4).cells if c.cell_type == "code"]


def claim_of(source):
    """The comment lines that open a cell, joined: its claim ('' when it opens with code)."""
    words = []
    for line in source.splitlines():
        if not line.startswith("#"):
            break
        words.append(line.lstrip("#").strip())
    return " ".join(words)


def names(source):
    """(defined, used): the names a cell binds and the names it reads."""
    tree = ast.parse(source)
    defined, used = set(), set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name):
            (defined if isinstance(node.ctx, ast.Store | ast.Del) else used).add(node.id)
        elif isinstance(node, ast.alias):
            defined.add((node.asname or node.name).split(".")[0])
        elif isinstance(node, ast.FunctionDef | ast.ClassDef):
            defined.add(node.name)
        elif isinstance(node, ast.arg):
            defined.add(node.arg)
    return defined, used


def unexplained_names(cells):
    """Names shown cells use that no earlier shown cell defines and no earlier fold names."""
    shown, claims, missing = set(dir(builtins)), "", []
    for k, cell in enumerate(cells):
        defined, used = names(cell.source)
        if folded(cell):
            claims += " " + claim_of(cell.source)
            continue
        for name in sorted(used - defined - shown):
            if not re.search(rf"(?<![\w.]){re.escape(name)}(?!\w)", claims):
                missing.append((k, name))
        shown |= defined
    return missing


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_a_chapter_shows_at_most_150_lines_of_code(path):
    shown = sum(len(c.source.splitlines()) for c in code_cells(path) if not folded(c))
    assert shown <= MOST_SHOWN_LINES, f"{path.name} shows {shown} lines of code"


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_no_shown_cell_asserts_or_glues(path):
    proof = [
        c.source.splitlines()[0]
        for c in code_cells(path)
        if not folded(c) and re.search(r"\bassert\b|\bglue\(", c.source)
    ]
    assert not proof, f"shown cells that prove: {proof}"


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_every_fold_names_its_claim_on_its_button(path):
    for cell in code_cells(path):
        if not folded(cell):
            continue
        claim = claim_of(cell.source)
        assert claim.startswith(KINDS), f"a fold without its claim: {cell.source[:80]}"
        button = cell.metadata.get("mystnb", {}).get("code_prompt_show")
        assert button == claim, f"the button says {button!r}, the cell {claim!r}"


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_the_shown_cells_read_in_order(path):
    assert not unexplained_names(code_cells(path))


def cell(source, fold=False):
    tags = ["hide-input"] if fold else []
    return nbformat.v4.new_code_cell(source, metadata={"tags": tags})


def test_the_reading_check_sees_a_name_the_page_never_introduces():
    cells = [
        cell("# Set-up: the seeded rng\nrng = 1\nsecret = 2", fold=True),
        cell("x = rng + secret"),
    ]
    assert unexplained_names(cells) == [(1, "secret")]


def test_the_reading_check_takes_a_name_from_an_earlier_shown_cell():
    cells = [cell("import numpy as np\nq = np.zeros(3)"), cell("for k in q:\n    print(k)")]
    assert unexplained_names(cells) == []


def test_a_claim_spans_its_opening_comment_lines():
    assert claim_of("# Check: a long\n# claim\nx = 1\n# not this") == "Check: a long claim"
