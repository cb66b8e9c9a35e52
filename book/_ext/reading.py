"""Markup fixes that make every page readable by assistive technology, done at build time.

The citation list: docutils writes the references page's citations as
``<div role="list" class="citation-list">`` around ``<div role="doc-biblioentry">`` entries.
ARIA 1.2 deprecated doc-biblioentry, and a list whose children are not list items is
announced as an empty list (axe: aria-required-children, critical). Each entry becomes a
``role="listitem"``; the list, its classes, ids and look stay as they were. Neither docutils
nor sphinxcontrib-bibtex offers a setting for that role, so the HTML builders write a citation
through a visitor of the book's own (Sphinx's ``add_node``, the public way to change how a
node is written): docutils' own ``visit_citation`` with that one attribute changed.

The exercises' and solutions' content: sphinx-exercise gives every exercise's content the id
``exercise-content`` and every solution's ``solution-content``, so a chapter with four of each
repeats both ids four times (an id names one element; a fragment link or a label pointing at
it reaches only the first). Each such section takes the id of its exercise or solution with
``-content`` added (and a number after it where the page already has that id), once the
doctree is resolved.

The theme's search and colour-mode buttons are corrected by template overrides in
book/_templates, and the layout on a narrow screen by book/_static/reading.css.
"""

from docutils import nodes


def visit_citation(self, node):
    """docutils' HTML for a citation (docutils 0.21, ``_html_base``), the entry a list item of
    its citation list (``role="listitem"``, not the deprecated ``doc-biblioentry``)."""
    if not isinstance(node.previous_sibling(), type(node)):
        self.body.append('<div role="list" class="citation-list">\n')
    self.body.append(self.starttag(node, "div", classes=[node.tagname], role="listitem"))


SHARED_IDS = ("exercise-content", "solution-content")


def unique_content_ids(doctree):
    """Give each content section that sphinx-exercise made (a section holding one of
    ``SHARED_IDS``, directly inside a node of sphinx_exercise) the id of that node with
    ``-content`` added, or with ``-content-2``, ``-3``... where the page already has that id;
    a section of the reader's own with such an id is left as it is. In place; returns how
    many ids were changed."""
    taken = {i for node in doctree.findall(nodes.Element) for i in node.get("ids", [])}
    changed = 0
    for section in doctree.findall(nodes.section):
        owner = section.parent
        if owner is None or not type(owner).__module__.startswith("sphinx_exercise"):
            continue
        for shared in [i for i in section["ids"] if i in SHARED_IDS]:
            base = f"{owner['ids'][0]}-content" if owner.get("ids") else shared
            new, n = base, 1
            while new in taken:
                n += 1
                new = f"{base}-{n}"
            taken.add(new)
            section["ids"] = [new if i == shared else i for i in section["ids"]]
            changed += 1
    return changed


def _resolved(app, doctree, docname):
    unique_content_ids(doctree)


def setup(app):
    app.connect("doctree-resolved", _resolved)
    # docutils' own depart_citation closes the entry and the list
    app.add_node(nodes.citation, override=True, html=(visit_citation, None))
    return {"parallel_read_safe": True, "parallel_write_safe": True}
