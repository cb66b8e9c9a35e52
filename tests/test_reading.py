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
    """A doctree as sphinx-exercise leaves it: each exercise and solution a node with an id
    of its own holding a section whose id is shared; ``orphans`` such sections outside any."""
    from docutils import nodes
    from docutils.frontend import get_default_settings
    from docutils.parsers.rst import Parser
    from docutils.utils import new_document

    doc = new_document("<test>", get_default_settings(Parser))
    for kind, n in (("exercise", n_exercises), ("solution", n_solutions)):
        for k in range(n):
            owner = nodes.container(ids=[f"chapter-{kind}-{k}"])
            owner += nodes.section(ids=[f"{kind}-content"])
            doc += owner
    for _ in range(orphans):
        doc += nodes.section(ids=["solution-content"])
    return doc


def _ids(doc):
    from docutils import nodes

    return [i for node in doc.findall(nodes.Element) for i in node.get("ids", [])]


@pytest.mark.parametrize(
    ("n_exercises", "n_solutions", "orphans"),
    [
        (0, 0, 0),
        (1, 1, 0),
        (4, 4, 0),
        (7, 3, 0),
        (4, 4, 2),
        (0, 0, 3),
    ],
)
def test_every_shared_content_id_becomes_one_of_its_own(n_exercises, n_solutions, orphans):
    doc = _book_like(n_exercises, n_solutions, orphans)
    changed = reading.unique_content_ids(doc)
    ids = _ids(doc)
    assert changed == n_exercises + n_solutions + orphans
    assert len(ids) == len(set(ids))
    assert not set(ids) & set(reading.SHARED_IDS)


def test_a_content_section_is_named_after_its_exercise_or_solution():
    doc = _book_like(2, 2)
    reading.unique_content_ids(doc)
    ids = _ids(doc)
    for kind in ("exercise", "solution"):
        for k in range(2):
            assert f"chapter-{kind}-{k}-content" in ids


def test_other_ids_are_left_as_they_are():
    from docutils import nodes

    doc = _book_like(1, 1)
    doc += nodes.section(ids=["results", "solution-contents"])
    before = [i for i in _ids(doc) if i not in reading.SHARED_IDS]
    reading.unique_content_ids(doc)
    assert [i for i in _ids(doc) if not i.endswith("-content")] == [
        i for i in before if not i.endswith("-content")
    ]
    assert ["results", "solution-contents"] in [s["ids"] for s in doc.findall(nodes.section)]
