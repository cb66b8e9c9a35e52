"""The lib reference (book/appendix/lib_reference.md, book/_ext/lib_reference.py): it builds
with Sphinx's -W -n from lib's docstrings, and every public name of every module of lib is in
it, and the theme gives every page a first tab stop that skips to its content.

The page is built alone, in a small Sphinx project with the book's own autodoc and numpydoc
settings (read from book/_config.yml) and the book's extension, so that no notebook runs; the
book's build (make book) builds the same page among the others. A module's public names are
its ``__all__`` where it has one, else every name it defines at its top level (def, class,
assignment) that does not start with ``_``. A name a package re-exports is described where it
is defined, once.
"""

import ast
import importlib
import importlib.util
import inspect
import os
import pkgutil
import subprocess
import sys
import types
from html.parser import HTMLParser
from pathlib import Path

import pytest
import yaml
from docutils.core import publish_doctree
from sphinx.util.inventory import InventoryFile

import lib

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"
PAGE = BOOK / "appendix" / "lib_reference.md"

sys.path.insert(0, str(BOOK / "_ext"))
import lib_reference  # noqa: E402


def modules():
    """Every module of lib, the package first."""
    names = ["lib"] + sorted(m.name for m in pkgutil.walk_packages(lib.__path__, "lib."))
    return [importlib.import_module(n) for n in names]


def defined(module):
    """The names ``module``'s source defines at its top level."""
    found = set()
    for node in ast.parse(inspect.getsource(module)).body:
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            found.add(node.name)
        elif isinstance(node, ast.Assign | ast.AnnAssign | ast.AugAssign):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            found |= {n.id for t in targets for n in ast.walk(t) if isinstance(n, ast.Name)}
    return found


def public_names(module):
    if hasattr(module, "__all__"):
        return set(module.__all__)
    return {n for n in defined(module) if not n.startswith("_")}


def documented_as(module, name, everything):
    """The full names under which the reference may describe ``module.name``: its own, and
    where it is imported, the name in each module that defines the same object."""
    obj = getattr(module, name)
    if isinstance(obj, types.ModuleType):
        return {obj.__name__}
    if name in defined(module):
        return {f"{module.__name__}.{name}"}
    return {
        f"{other.__name__}.{name}"
        for other in everything
        if name in defined(other) and getattr(other, name, None) is obj
    }


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """(the build's return code, its warnings, the set of names in its objects.inv, the
    page's HTML)."""
    base = tmp_path_factory.mktemp("reference")
    src = base / "src"
    src.mkdir()
    (src / "index.md").write_text(PAGE.read_text(encoding="utf-8"), encoding="utf-8")
    config = yaml.safe_load((BOOK / "_config.yml").read_text(encoding="utf-8"))
    settings = {
        k: v
        for k, v in config["sphinx"]["config"].items()
        if k.startswith(("autodoc_", "numpydoc_", "toc_object_"))
    }
    settings["myst_enable_extensions"] = config["parse"]["myst_enable_extensions"]
    # the book's theme (jupyter-book's default) with its templates, for the page's frame
    settings["html_theme"] = "sphinx_book_theme"
    settings["html_context"] = config["sphinx"]["config"]["html_context"]
    settings["templates_path"] = [
        str(BOOK / t) for t in config["sphinx"]["config"]["templates_path"]
    ]
    settings["extensions"] = ["myst_parser", "sphinx.ext.mathjax", "lib_reference"]
    conf = [f"import sys\nsys.path.insert(0, {str(BOOK / '_ext')!r})"]
    conf += [f"{k} = {v!r}" for k, v in settings.items()]
    (src / "conf.py").write_text("\n".join(conf) + "\n")
    out = base / "html"
    run = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "-n", "--keep-going", "-q", "-b", "html"]
        + ["-d", str(base / "doctrees"), str(src), str(out)],
        capture_output=True,
        text=True,
        env=dict(os.environ, MPLBACKEND="Agg"),
        timeout=600,
    )
    with open(out / "objects.inv", "rb") as f:
        inventory = InventoryFile.load(f, "", lambda a, b: b)
    names = {name for objects in inventory.values() for name in objects}
    page = (out / "index.html").read_text(encoding="utf-8")
    return run.returncode, run.stderr, names, page


def test_the_reference_builds_with_no_warning(built):
    returncode, warnings, _, _ = built
    assert warnings == ""
    assert returncode == 0


@pytest.mark.parametrize("module", modules(), ids=lambda m: m.__name__)
def test_every_public_name_of_the_module_is_in_the_reference(built, module):
    _, _, names, _ = built
    everything = modules()
    missing = sorted(
        n for n in public_names(module) if not documented_as(module, n, everything) & names
    )
    assert missing == []


def test_every_module_of_lib_has_a_section_of_its_own(built):
    _, _, names, _ = built
    assert {m.__name__ for m in modules()} <= names


def test_the_reference_is_in_the_books_appendix():
    toc = yaml.safe_load((BOOK / "_toc.yml").read_text(encoding="utf-8"))
    (appendix,) = [p for p in toc["parts"] if p["caption"] == "Appendix"]
    assert {"file": "appendix/lib_reference"} in appendix["chapters"]


def test_the_book_loads_the_reference_extension():
    sphinx = yaml.safe_load((BOOK / "_config.yml").read_text(encoding="utf-8"))["sphinx"]
    assert "lib_reference" in sphinx["config"]["extensions"]
    assert sphinx["local_extensions"]["lib_reference"] == "_ext"


def load(tmp_path, source):
    path = tmp_path / "sample_module.py"
    path.write_text(source)
    spec = importlib.util.spec_from_file_location("sample_module", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


SAMPLE = '''
from math import pi, sqrt

SIZE = 3  # the side [m]
_HIDDEN = 4
A, (B, C) = 1, (2, 3)
T: int = 5


def f():
    """A function."""


class K:
    """A class."""
'''


def test_the_name_finder_takes_definitions_and_leaves_imports(tmp_path):
    module = load(tmp_path, SAMPLE)
    assert public_names(module) == {"SIZE", "A", "B", "C", "T", "f", "K"}


def test_the_name_finder_takes_all_where_it_is_given(tmp_path):
    module = load(tmp_path, SAMPLE + '\n__all__ = ["f", "pi"]\n')
    assert public_names(module) == {"f", "pi"}


def test_an_imported_name_is_looked_for_where_it_is_defined():
    import lib.bug
    import lib.bug.tangent

    assert documented_as(lib.bug, "tangent_bug", modules()) == {"lib.bug.tangent.tangent_bug"}


def test_the_extension_reads_each_assignment_and_its_trailing_comment(tmp_path):
    module = load(tmp_path, SAMPLE)
    sys.modules["sample_module"] = module
    try:
        found = lib_reference.assigned("sample_module")
    finally:
        del sys.modules["sample_module"]
    assert found == {"SIZE": "the side [m]", "_HIDDEN": "", "A": "", "B": "", "C": "", "T": ""}


@pytest.mark.parametrize("text", ["a *b* `c` |d| e_ [1]_ **x", "x -> y <z> ::", "plain words"])
def test_a_comment_reads_as_written(text):
    doctree = publish_doctree(lib_reference.literal(text), settings_overrides={"report_level": 1})
    assert doctree.astext() == text


class TabStops(HTMLParser):
    """The elements of a page that Tab reaches, in document order: (tag, attributes, text)."""

    FOCUSABLE = {"button", "select", "textarea", "summary", "iframe"}

    def __init__(self):
        super().__init__()
        self.stops, self.ids, self._open = [], set(), None

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if "id" in attrs:
            self.ids.add(attrs["id"])
        tabindex = attrs.get("tabindex")
        if tabindex is not None and int(tabindex) < 0:
            return
        if (
            (tag == "a" and "href" in attrs)
            or tag in self.FOCUSABLE
            or (tag == "input" and attrs.get("type") != "hidden")
            or tabindex is not None
        ):
            self.stops.append([tag, attrs, ""])
            self._open = tag

    def handle_endtag(self, tag):
        if tag == self._open:
            self._open = None

    def handle_data(self, data):
        if self._open:
            self.stops[-1][2] += data


def tab_stops(page):
    parser = TabStops()
    parser.feed(page)
    return parser


def test_the_first_tab_stop_of_a_page_skips_to_its_content(built):
    # the theme (pydata-sphinx-theme, under sphinx-book-theme) opens every page with a
    # "Skip to main content" link, shown when it has the focus
    _, _, _, page = built
    stops = tab_stops(page)
    tag, attrs, text = stops.stops[0]
    assert (tag, attrs.get("href"), text.strip()) == ("a", "#main-content", "Skip to main content")
    assert "main-content" in stops.ids


def test_the_tab_stop_finder_sees_a_control_before_the_link():
    page = (
        '<body><div id="x" tabindex="-1">no stop</div><input type="hidden">'
        '<button>first</button><a href="#main-content">Skip</a><main id="main-content"></body>'
    )
    stops = tab_stops(page)
    assert [s[0] for s in stops.stops] == ["button", "a"]
    assert stops.ids == {"x", "main-content"}
