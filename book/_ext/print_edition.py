"""The book in print (the LaTeX builder behind ``make pdf``): what cannot move, shown still.

The HTML edition plays animations (the book's player, lib.plotting.player) and draws the interactive
panels (ipywidgets); a page of paper can do neither. myst-nb gives the LaTeX builder the
player's HTML and the widget's view (``nb_mime_priority_overrides`` in ``_config.yml``), which
the LaTeX writer would drop; this extension replaces them with images and a line that says
what the reader is looking at and where it moves:

- an animation becomes a strip of a few key frames, taken from the frames the player carries
  (``lib.plotting.player.player_frames`` reads them, as the player itself stores them);
- a panel becomes its starting figure, as its ``Output`` widget drew it when the notebook ran,
  with the starting value of every control.

The cells that prove the text (tagged ``hide-input``: folded behind a button in the HTML
edition) leave the printed body: their source goes, their outputs (a table, a printed
result) stay, and the numbers they glue into the prose are printed where the prose has them.

It also turns the table of contents' part captions into LaTeX parts without repeating the
word (``Part I: the arm`` would print as "Part I / Part I: the arm") and starts the appendix
with LaTeX's ``\\appendix``, so its chapters are lettered. Every other builder is left alone.
"""

import base64
import io
import json
import os
import re
from importlib.metadata import version
from pathlib import Path

from docutils import nodes
from sphinx import addnodes
from sphinx.errors import ExtensionError
from sphinx.transforms import SphinxTransform
from sphinx.transforms.post_transforms import SphinxPostTransform
from sphinx.util import logging
from sphinx_jupyterbook_latex.nodes import RootHeader

logger = logging.getLogger(__name__)

# What this module reads of myst-nb that is not public, as myst-nb 1.4.0 writes it: a widget
# view's output as a <script type="application/vnd.jupyter.widget-view+json"> in a raw HTML
# node (WIDGET_VIEW), and the notebook's widget state as the body of the "ipywidgets_state"
# entry of env.nb_metadata[docname]["js_files"] (myst_nb.sphinx_.NbMetadataCollector)
MYST_NB_TESTED = ("1.4.0",)


def check_version(found=None):
    """Refuse a myst-nb release other than the ones this module was read against."""
    found = found or version("myst-nb")
    if found not in MYST_NB_TESTED:
        raise ExtensionError(
            "book/_ext/print_edition.py reads a panel's widget state from "
            'env.nb_metadata[docname]["js_files"]["ipywidgets_state"] and its view from '
            f"myst-nb's widget-view HTML, as myst-nb {', '.join(MYST_NB_TESTED)} writes them; "
            f"this is {found}. The fix that removes both: each panel offers its print form "
            "(its starting figure and controls) as a mime output of its own, which the LaTeX "
            "builder picks through nb_mime_priority_overrides. Until then, build make pdf, "
            f"check its panels, and add {found} to print_edition.MYST_NB_TESTED."
        )


WIDGET_VIEW = re.compile(
    r'<script type="application/vnd\.jupyter\.widget-view\+json">(.*?)</script>', re.S
)
ANIMATION = 'class="anim-frames"'  # the script that holds an animation player's frames
PART = re.compile(r"^Part [IVXLC]+:\s*")
KEY_FRAMES = 4  # an animation of at most KEY_FRAMES + 1 frames is shown whole
GAP = 8  # white pixels between the frames of a strip


def key_frames(n, k=KEY_FRAMES):
    """Indices of the frames a strip shows: all of n <= k + 1 frames, else k spread evenly
    from the first to the last."""
    if n < 1:
        raise ValueError(f"an animation needs at least one frame, got n = {n}")
    if n <= k + 1:
        return list(range(n))
    return [round(i * (n - 1) / (k - 1)) for i in range(k)]


def animation_frames(html):
    """The frames (bytes, format) that the book's animation player holds, in order; raises
    ``ValueError`` when ``html`` is no player."""
    from lib.plotting.player import player_frames

    frames = player_frames(html)
    if not frames:
        raise ValueError("the HTML holds no animation player's frames")
    return frames


def frame_strip(frames):
    """The frames side by side, in one JPEG (bytes)."""
    from PIL import Image  # matplotlib's own dependency

    images = [Image.open(io.BytesIO(data)).convert("RGB") for data, _ in frames]
    width = sum(im.width for im in images) + GAP * (len(images) - 1)
    strip = Image.new("RGB", (width, max(im.height for im in images)), "white")
    x = 0
    for im in images:
        strip.paste(im, (x, 0))
        x += im.width + GAP
    out = io.BytesIO()
    strip.save(out, format="JPEG", quality=90)
    return out.getvalue()


def _model(state, ref):
    return state[ref.removeprefix("IPY_MODEL_")]


def widget_figures(state, model_id):
    """The PNG images (bytes) that the Output widgets inside widget ``model_id`` hold."""
    model = state[model_id]
    if model["model_name"] == "OutputModel":
        return [
            base64.b64decode(out["data"]["image/png"])
            for out in model["state"].get("outputs", [])
            if "image/png" in out.get("data", {})
        ]
    return [
        png
        for child in model["state"].get("children", [])
        for png in widget_figures(state, child.removeprefix("IPY_MODEL_"))
    ]


def widget_controls(state, model_id):
    """(description, value as shown) of every control inside widget ``model_id``."""
    model = state[model_id]
    if "children" in model["state"]:
        return [
            c
            for child in model["state"]["children"]
            for c in widget_controls(state, child.removeprefix("IPY_MODEL_"))
        ]
    s = model["state"]
    if "description" not in s or not ("value" in s or "index" in s):
        return []  # a box, an output, a button: nothing the reader sets
    if "_options_labels" in s:  # menus and selection sliders keep the index of the choice
        value = s["_options_labels"][s["index"]]
    else:
        value = s["value"]
        if isinstance(value, float):
            value = format(value, s.get("readout_format", ".2f"))
    return [(s["description"], str(value))]


def _caption(text):
    para = nodes.paragraph(classes=["print-caption"])
    para += nodes.emphasis(text=text)
    return para


def _notebook_path(env, docname):
    """The notebook's path as a reader types it, from the repository's root."""
    return os.path.relpath(env.doc2path(docname), Path(env.srcdir).parent)


class StillOutputs(SphinxTransform):
    """Replace the HTML of animations and widgets in cell outputs by images and a caption."""

    default_priority = 400

    def apply(self, **kwargs):
        raws = [raw for raw in self.document.findall(nodes.raw) if raw.get("format") == "html"]
        if not raws:
            return
        docname = self.env.docname
        folder = Path(self.app.outdir).parent / "jupyter_execute" / "print"
        folder.mkdir(parents=True, exist_ok=True)
        notebook = _notebook_path(self.env, docname)
        for raw in raws:
            text = raw.astext()
            view = WIDGET_VIEW.search(text)
            if text.lstrip().startswith('<div class="book-panel"'):
                # a panel's static form, offered beside its widget view: the LaTeX builder
                # selects the view (nb_mime_priority_overrides), which is printed below
                continue
            if ANIMATION in text:
                new = self._animation(text, folder, docname, notebook)
            elif view:
                new = self._panel(json.loads(view.group(1))["model_id"], folder, docname, notebook)
            else:
                logger.warning(
                    "an HTML output has no print form and is left out of the PDF", location=raw
                )
                continue
            raw.replace_self(new)

    def _image(self, data, name, folder, **options):
        path = folder / name
        path.write_bytes(data)
        # myst-nb's convention: relative to the source folder when prefixed with "/"
        return nodes.image(uri="/" + os.path.relpath(path, self.app.srcdir), **options)

    def _animation(self, html, folder, docname, notebook):
        frames = animation_frames(html)
        picked = key_frames(len(frames))
        strip = frame_strip([frames[i] for i in picked])
        name = f"{docname.replace('/', '-')}-animation-{self._count('anim')}.jpg"
        shown = ", ".join(str(i + 1) for i in picked[:-1]) + f" and {picked[-1] + 1}"
        return [
            self._image(strip, name, folder, width="100%"),
            _caption(
                f"Animation, frames {shown} of {len(frames)}, left to right. It plays in "
                f"the HTML edition, and in JupyterLab when {notebook} runs (make lab)."
            ),
        ]

    def _panel(self, model_id, folder, docname, notebook):
        js_files = getattr(self.env, "nb_metadata", {}).get(docname, {}).get("js_files", {})
        if "ipywidgets_state" not in js_files:
            logger.warning(
                "a panel is shown but the notebook stored no widget state", location=docname
            )
            return [_caption(f"An interactive panel: run {notebook} in JupyterLab (make lab).")]
        state = json.loads(js_files["ipywidgets_state"][1]["body"])["state"]
        figures = widget_figures(state, model_id)
        if not figures:
            logger.warning("an interactive panel drew no figure to print", location=docname)
        controls = "; ".join(f"{d} = {v}" for d, v in widget_controls(state, model_id))
        out = [
            self._image(
                png, f"{docname.replace('/', '-')}-panel-{self._count('panel')}.png", folder
            )
            for png in figures
        ]
        out.append(
            _caption(
                f"Interactive panel, drawn at its starting values ({controls}). "
                f"Its controls redraw the figure in the HTML edition, and in "
                f"JupyterLab when {notebook} runs (make lab)."
            )
        )
        return out

    def _count(self, kind):
        key = f"print_{kind}"
        self.document[key] = self.document.get(key, 0) + 1
        return self.document[key]


class FoldedSources(SphinxTransform):
    """The source of every folded cell out of the printed body (its outputs stay).

    A code cell's tags reach the doctree as its container's classes (``tag_<tag>``, which
    myst-nb documents for styling), its source as the child of class ``cell_input``.
    """

    default_priority = 390  # before StillOutputs, which reads the outputs that stay

    FOLDED = {"tag_hide-input", "tag_hide-cell", "tag_remove-input"}

    def apply(self, **kwargs):
        for cell in list(self.document.findall(nodes.container)):
            if not self.FOLDED & set(cell.get("classes", [])):
                continue
            for child in list(cell.children):
                if "cell_input" in child.get("classes", []):
                    cell.remove(child)
            if not cell.children:
                cell.parent.remove(cell)


class PrintParts(SphinxPostTransform):
    """Part captions without their "Part N:" prefix, ``\\appendix`` for the appendix, and
    the intro's headings kept with what follows them.

    Runs on the assembled book after sphinx-jupyterbook-latex's post-transform (priority 700)
    has made a section of each caption.
    """

    default_priority = 710

    def apply(self, **kwargs):
        for start in list(self.document.findall(addnodes.start_of_file)):
            section = start.next_node(nodes.section)
            if section is None or section.get("docname") != start.get("docname"):
                continue  # not a part made from a caption
            title = section[0]
            caption = title.astext()
            if caption == "Appendix":
                # before the part, not instead of it: its chapters stay chapters
                start.insert(start.index(section), nodes.raw(text="\\appendix\n", format="latex"))
            elif PART.match(caption):
                plain = PART.sub("", caption)
                title.children = [nodes.Text(plain[:1].upper() + plain[1:])]
        # the intro's headings are printed as large lines, which LaTeX would leave alone at
        # the foot of a page: ask for room for a few lines of what follows
        for header in list(self.document.findall(RootHeader)):
            header.parent.insert(
                header.parent.index(header),
                nodes.raw(text="\\needspace{5\\baselineskip}\n", format="latex"),
            )


def _on_builder_inited(app):
    if app.builder.format == "latex":
        app.add_transform(FoldedSources)
        app.add_transform(StillOutputs)
        app.add_post_transform(PrintParts)


def setup(app):
    check_version()
    app.connect("builder-inited", _on_builder_inited)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
