"""The build step that makes the references' citations list items (book/_ext/reading.py)."""

import importlib.util
from pathlib import Path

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
