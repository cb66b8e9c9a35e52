"""Markup fixes that make every page readable by assistive technology, done at build time.

The citation list: docutils writes the references page's citations as
``<div role="list" class="citation-list">`` around ``<div role="doc-biblioentry">`` entries.
ARIA 1.2 deprecated doc-biblioentry, and a list whose children are not list items is
announced as an empty list (axe: aria-required-children, critical). Each entry becomes a
``role="listitem"``; the list, its classes, ids and look stay as they were. Neither docutils
nor sphinxcontrib-bibtex offers a setting for that role, so the page's body is corrected as it
is written (html-page-context), and only that attribute.

The theme's search and colour-mode buttons are corrected by template overrides in
book/_templates, and the layout on a narrow screen by book/_static/reading.css.
"""

import re

BIBLIOENTRY = re.compile(r'(<div\b[^>]*\bclass="citation"[^>]*?)\srole="doc-biblioentry"')


def listitem_citations(body):
    """The body with every citation entry a list item of its citation list."""
    return BIBLIOENTRY.sub(r'\1 role="listitem"', body)


def _fix_page(app, pagename, templatename, context, doctree):
    body = context.get("body")
    if body and "doc-biblioentry" in body:
        context["body"] = listitem_citations(body)


def setup(app):
    app.connect("html-page-context", _fix_page)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
