"""The build steps of book/_ext/reading.py: citations as list items, one id per content."""

import importlib.util
from pathlib import Path

import pytest

SPEC = importlib.util.spec_from_file_location(
    "reading", Path(__file__).parents[1] / "book" / "_ext" / "reading.py"
)
reading = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(reading)

# what docutils 0.21 writes for two citations
DOCUTILS = (
    '<div role="list" class="citation-list">\n'
    '<div class="citation" id="id4" role="doc-biblioentry">\n'
    '<span class="label"><span class="fn-bracket">[</span>Cra05<span class="fn-bracket">]'
    "</span></span>\n<p>Craig, J. J.</p>\n</div>\n"
    '<div class="citation" id="id3" role="doc-biblioentry">\n<p>Lumelsky.</p>\n</div>\n'
    "</div>\n"
)


def test_every_citation_becomes_a_list_item_of_its_list():
    fixed = reading.listitem_citations(DOCUTILS)
    assert "doc-biblioentry" not in fixed
    assert fixed.count('role="listitem"') == 2
    assert '<div class="citation" id="id4" role="listitem">' in fixed
    assert fixed.replace('role="listitem"', 'role="doc-biblioentry"') == DOCUTILS


def test_a_page_without_citations_is_left_as_it_is():
    body = '<p role="doc-biblioentry">quoted in prose, not a citation div</p>'
    assert reading.listitem_citations(body) == body


def _book_like(n_exercises, n_solutions, orphans=0):
    """A doctree as sphinx-exercise leaves it: each exercise and solution a node of its own
    with an id, holding a section whose id is shared; ``orphans`` sections of the reader's
    own with that id, outside any exercise."""
    from docutils import nodes
    from docutils.frontend import get_default_settings
    from docutils.parsers.rst import Parser
    from docutils.utils import new_document
    from sphinx_exercise.nodes import exercise_node, solution_node

    doc = new_document("<test>", get_default_settings(Parser))
    for kind, node, n in (
        ("exercise", exercise_node, n_exercises),
        ("solution", solution_node, n_solutions),
    ):
        for k in range(n):
            owner = node(ids=[f"chapter-{kind}-{k}"])
            owner += nodes.section(ids=[f"{kind}-content"])
            doc += owner
    for _ in range(orphans):
        doc += nodes.section(ids=["solution-content"])
    return doc


def _ids(doc):
    from docutils import nodes

    return [i for node in doc.findall(nodes.Element) for i in node.get("ids", [])]


@pytest.mark.parametrize(("n_exercises", "n_solutions"), [(0, 0), (1, 1), (4, 4), (7, 3), (0, 5)])
def test_every_shared_content_id_becomes_one_of_its_own(n_exercises, n_solutions):
    doc = _book_like(n_exercises, n_solutions)
    changed = reading.unique_content_ids(doc)
    ids = _ids(doc)
    assert changed == n_exercises + n_solutions
    assert len(ids) == len(set(ids))
    assert not set(ids) & set(reading.SHARED_IDS)


def test_a_content_section_is_named_after_its_exercise_or_solution():
    doc = _book_like(2, 2)
    reading.unique_content_ids(doc)
    ids = _ids(doc)
    for kind in ("exercise", "solution"):
        for k in range(2):
            assert f"chapter-{kind}-{k}-content" in ids


@pytest.mark.parametrize("taken", [1, 2, 3])
def test_a_new_id_never_takes_one_the_page_has(taken):
    # targets of the reader's own already named chapter-exercise-0-content, -2, ...
    from docutils import nodes

    doc = _book_like(1, 1)
    names = ["chapter-exercise-0-content"] + [
        f"chapter-exercise-0-content-{n}" for n in range(2, taken + 1)
    ]
    for name in names:
        doc += nodes.target(ids=[name])
    reading.unique_content_ids(doc)
    ids = _ids(doc)
    assert len(ids) == len(set(ids))
    assert f"chapter-exercise-0-content-{taken + 1}" in ids


@pytest.mark.parametrize("orphans", [1, 2])
def test_a_section_of_the_readers_own_keeps_its_id(orphans):
    from docutils import nodes

    doc = _book_like(1, 1, orphans)
    assert reading.unique_content_ids(doc) == 2
    own = [s["ids"] for s in doc.findall(nodes.section) if s.parent is doc]
    assert own == [["solution-content"]] * orphans
