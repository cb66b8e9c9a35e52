"""The build steps of book/_ext/reading.py: citations as list items, one id per content."""

import importlib.util
from pathlib import Path

import pytest

SPEC = importlib.util.spec_from_file_location(
    "reading", Path(__file__).parents[1] / "book" / "_ext" / "reading.py"
)
reading = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(reading)

CITATIONS = """\
See [Cra05]_ and [Lum87]_.

.. [Cra05] Craig, J. J.
.. [Lum87] Lumelsky.

A paragraph.

.. [Cho05] Choset.
"""


def html(translator=None):
    """The body docutils' HTML5 writer makes of CITATIONS, with ``translator`` if given."""
    from docutils.core import publish_parts
    from docutils.writers.html5_polyglot import Writer

    writer = Writer()
    if translator is not None:
        writer.translator_class = translator
    return publish_parts(CITATIONS, writer=writer)["body"]


def book_translator():
    """docutils' translator with the citation visitor the book's HTML builders use."""
    from docutils.writers.html5_polyglot import HTMLTranslator

    return type("Book", (HTMLTranslator,), {"visit_citation": reading.visit_citation})


def test_every_citation_becomes_a_list_item_of_its_list():
    fixed = html(book_translator())
    assert "doc-biblioentry" not in fixed
    assert fixed.count('role="listitem"') == 3


def test_the_citations_are_written_as_docutils_writes_them_but_for_the_role():
    # docutils' own output for the same text, with the one attribute changed (so that the
    # lists, their classes and ids and the entries' text stay as they were)
    own = html()
    assert own.count('role="doc-biblioentry"') == 3
    assert html(book_translator()) == own.replace('role="doc-biblioentry"', 'role="listitem"')


def test_each_run_of_citations_is_one_list():
    fixed = html(book_translator())
    assert fixed.count('<div role="list" class="citation-list">') == 2


def test_the_book_writes_citations_through_its_visitor():
    from types import SimpleNamespace

    calls = []
    app = SimpleNamespace(
        connect=lambda *args, **kwargs: None,
        add_node=lambda node, **kwargs: calls.append((node, kwargs)),
    )
    reading.setup(app)
    from docutils import nodes

    assert calls == [(nodes.citation, {"override": True, "html": (reading.visit_citation, None)})]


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
