"""The build step that keeps the widget manager's scripts off every page, local or CDN."""

import importlib.util
from pathlib import Path
from types import SimpleNamespace

import pytest
from myst_nb.core.config import NbParserConfig

SPEC = importlib.util.spec_from_file_location(
    "offline_assets", Path(__file__).parents[1] / "book" / "_ext" / "offline_assets.py"
)
offline_assets = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(offline_assets)


def test_no_page_is_given_a_widget_script_not_even_the_cdn_default():
    default = NbParserConfig().ipywidgets_js
    assert any(url.startswith("https://") for url in default)  # what myst-nb would add
    config = SimpleNamespace(nb_ipywidgets_js=dict(default))
    offline_assets._no_widget_scripts(SimpleNamespace(), config)
    assert config.nb_ipywidgets_js == {}


def _page(raw_html):
    from docutils import nodes
    from docutils.frontend import get_default_settings
    from docutils.parsers.rst import Parser
    from docutils.utils import new_document

    doctree = new_document("page", get_default_settings(Parser))
    doctree += nodes.raw("", raw_html, format="html")
    return doctree


def _app(fmt="html"):
    return SimpleNamespace(env=None, builder=SimpleNamespace(format=fmt))


@pytest.fixture
def pages(monkeypatch):
    from myst_nb.sphinx_ import NbMetadataCollector

    scripts = {
        "ipywidgets_state": (None, {}),
        "ipywidgets_0": ("require.js", {}),
        "other": ("x.js", {}),
    }
    data = {name: {"js_files": dict(scripts)} for name in ("panel", "widget")}
    monkeypatch.setattr(NbMetadataCollector, "get_doc_data", classmethod(lambda cls, env: data))
    return data


VIEW = f'<script type="{offline_assets.WIDGET_VIEW}">{{}}</script>'


def test_a_page_without_widget_views_keeps_no_widget_state(pages):
    offline_assets._drop_unused_widget_scripts(
        _app(), _page('<div class="book-panel"></div>'), "panel"
    )
    assert list(pages["panel"]["js_files"]) == ["other"]


def test_a_page_with_a_widget_view_fails_the_html_build_naming_the_page(pages):
    with pytest.raises(offline_assets.WidgetViewError, match="^widget: .*widget view"):
        offline_assets._drop_unused_widget_scripts(_app(), _page(VIEW), "widget")


def test_print_takes_widget_views_as_figures_and_is_left_alone(pages):
    before = dict(pages["widget"]["js_files"])
    offline_assets._drop_unused_widget_scripts(_app("latex"), _page(VIEW), "widget")
    assert pages["widget"]["js_files"] == before


def test_the_panels_script_is_written_once_into_static(tmp_path):
    from lib import widgets

    app = SimpleNamespace(builder=SimpleNamespace(format="html"), outdir=str(tmp_path))
    offline_assets._write_panel_script(app)
    written = tmp_path / "_static" / widgets.PANEL_SCRIPT
    assert written.read_text() == widgets.front_end_script()
    latex = SimpleNamespace(builder=SimpleNamespace(format="latex"), outdir=str(tmp_path / "l"))
    offline_assets._write_panel_script(latex)
    assert not (tmp_path / "l").exists()


def test_only_a_page_with_a_panel_loads_the_panels_script():
    from lib import widgets

    added = []
    app = SimpleNamespace(add_js_file=lambda name, **kw: added.append((name, kw)))
    panel = '<div class="book-panel" id="p"><script type="application/json"></script></div>'
    offline_assets._load_panel_script(app, "with", "page.html", {"body": panel}, None)
    offline_assets._load_panel_script(app, "without", "page.html", {"body": "<p>text</p>"}, None)
    assert added == [(widgets.PANEL_SCRIPT, {"loading_method": "defer"})]


def locked(name):
    """The version requirements.lock pins for ``name``."""
    lock = (Path(__file__).parents[1] / "requirements.lock").read_text()
    (line,) = [x for x in lock.splitlines() if x.startswith(f"{name}==")]
    return line.split("==")[1].split()[0]


def test_the_locked_myst_nb_is_the_release_the_module_was_read_against():
    assert locked("myst-nb") in offline_assets.MYST_NB_TESTED


def test_the_installed_myst_nb_passes_the_version_check():
    offline_assets.check_version()  # raises on a release not in MYST_NB_TESTED


def test_another_myst_nb_is_refused_naming_the_internal_and_the_fix():
    from sphinx.errors import ExtensionError

    with pytest.raises(ExtensionError) as caught:
        offline_assets.check_version("1.5.0")
    message = str(caught.value)
    assert "1.5.0" in message
    assert "NbMetadataCollector" in message
    assert "remove _drop_unused_widget_scripts" in message
