"""Serve every script a chapter page needs from the book itself, so it renders with no network.

MathJax comes from the sphinx-mathjax-offline package (a locked PyPI package). The book's
panels show their static form in the page (lib.widgets: HTML controls and the panel's data),
never a live widget view, so no page needs the Jupyter widgets manager or require.js: the book
ships neither, and no page names them, not even a CDN address (myst-nb's default). A page that
showed a widget view would draw nothing offline, so the build fails on one instead.

A notebook whose widget state was saved at execution but whose page holds no widget view gets
no widget state either.

The panels' front end (``lib.widgets.front_end_script``: the model and the view of
``lib/panels/``) is written once into the book's ``_static`` folder, and only the pages that
show a panel load it: a page with three panels fetches it once, not three times.
"""

from importlib.metadata import version
from pathlib import Path

from sphinx.errors import ExtensionError

# myst-nb offers no public way to drop a page's scripts: _drop_unused_widget_scripts edits the
# per-page scripts that myst-nb's NbMetadataCollector (myst_nb.sphinx_, not a public module)
# keeps, and matches its HTML for a widget view; both were read from this release
MYST_NB_TESTED = ("1.4.0",)


def check_version(found=None):
    """Refuse a myst-nb release other than the ones this module was read against."""
    found = found or version("myst-nb")
    if found not in MYST_NB_TESTED:
        raise ExtensionError(
            "book/_ext/offline_assets.py edits myst_nb.sphinx_.NbMetadataCollector's per-page "
            f"js_files and matches myst-nb's widget-view HTML, read from myst-nb "
            f"{', '.join(MYST_NB_TESTED)}; this is {found}. If the release offers a setting "
            "that leaves the widget state off a page without widget views, use it and remove "
            "_drop_unused_widget_scripts; else check that tests/test_offline_assets.py passes "
            f"and add {found} to offline_assets.MYST_NB_TESTED."
        )


WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
PANEL = 'class="book-panel"'


class WidgetViewError(Exception):
    """A page renders a live widget view, which needs the widget manager the book lacks."""


def _no_widget_scripts(app, config):
    """No widget-manager script on any page: not the CDN's, and none vendored."""
    config.nb_ipywidgets_js = {}


def _drop_unused_widget_scripts(app, doctree, docname):
    """Forget the widget state of a page that renders no widget view; fail on a page that does.

    Runs once the builder has chosen each output's mime type (myst-nb keeps them all until
    then), before the page's scripts are listed."""
    from docutils import nodes
    from myst_nb.sphinx_ import NbMetadataCollector

    if app.builder.format != "html":  # print shows a panel's widget view as its figure
        return
    if any(WIDGET_VIEW in node.astext() for node in doctree.findall(nodes.raw)):
        raise WidgetViewError(
            f"{docname}: the page renders a live widget view, which needs the Jupyter widgets "
            "manager the book does not ship; show the panel's static form instead"
        )
    pages = NbMetadataCollector.get_doc_data(app.env)
    scripts = pages.get(docname, {}).get("js_files", {})
    for key in [k for k in scripts if k.startswith("ipywidgets")]:
        del scripts[key]


def _write_panel_script(app):
    """The panels' front end, into the HTML build's _static folder."""
    if app.builder.format != "html":
        return
    from lib import widgets

    static = Path(app.outdir) / "_static"
    static.mkdir(parents=True, exist_ok=True)
    (static / widgets.PANEL_SCRIPT).write_text(widgets.front_end_script())


def _load_panel_script(app, pagename, templatename, context, doctree):
    """The panels' script on a page that shows a panel, and on no other page."""
    if PANEL in context.get("body", ""):
        from lib import widgets

        app.add_js_file(widgets.PANEL_SCRIPT, loading_method="defer")


def setup(app):
    check_version()
    app.connect("config-inited", _no_widget_scripts, priority=900)
    app.connect("builder-inited", _write_panel_script)
    app.connect("html-page-context", _load_panel_script)
    app.connect("doctree-resolved", _drop_unused_widget_scripts)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
