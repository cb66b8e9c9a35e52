"""The PDF edition's build step (book/_ext/print_edition.py) and its checker (check_pdf.py)."""

import base64
import importlib.util
import io
import json
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest
from docutils import nodes
from docutils.frontend import get_default_settings
from docutils.parsers.rst import Parser
from docutils.utils import new_document
from PIL import Image

from lib import plotting

ROOT = Path(__file__).parents[1]


def load(name, path):
    spec = importlib.util.spec_from_file_location(name, ROOT / path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


print_edition = load("print_edition", "book/_ext/print_edition.py")
check_pdf = load("check_pdf", "tests/check_pdf.py")


def test_the_locked_myst_nb_is_the_release_the_module_was_read_against():
    lock = (ROOT / "requirements.lock").read_text()
    (line,) = [x for x in lock.splitlines() if x.startswith("myst-nb==")]
    assert line.split("==")[1].split()[0] in print_edition.MYST_NB_TESTED


def test_the_installed_myst_nb_passes_the_version_check():
    print_edition.check_version()  # raises on a release not in MYST_NB_TESTED


def test_another_myst_nb_is_refused_naming_the_internals_and_the_fix():
    from sphinx.errors import ExtensionError

    with pytest.raises(ExtensionError) as caught:
        print_edition.check_version("1.5.0")
    message = str(caught.value)
    assert "1.5.0" in message
    assert '["js_files"]["ipywidgets_state"]' in message
    assert "nb_mime_priority_overrides" in message


def test_key_frames_show_a_short_animation_whole():
    assert print_edition.key_frames(5) == [0, 1, 2, 3, 4]


def test_key_frames_spread_from_first_to_last():
    assert print_edition.key_frames(25) == [0, 8, 16, 24]


def test_key_frames_of_an_uneven_count_are_distinct_and_in_range():
    picked = print_edition.key_frames(18)
    assert picked == sorted(set(picked))
    assert (picked[0], picked[-1], len(picked)) == (0, 17, 4)


def test_key_frames_refuse_an_empty_animation():
    with pytest.raises(ValueError, match="at least one frame"):
        print_edition.key_frames(0)


def small_player(n_frames):
    """The book's own player (lib.plotting.animation_html) of a dot that moves right."""
    fig, ax = plt.subplots(figsize=(1.0, 1.0), dpi=40)
    ax.set(xlim=(0, n_frames), ylim=(-1, 1))
    (dot,) = ax.plot([0], [0], "ks", ms=6)

    def step(k):
        dot.set_data([k + 0.5], [0])
        return [dot]

    return plotting.animation_html(plotting.Animation(fig, step, frames=n_frames)).data


def test_animation_frames_are_the_players_frames_in_order():
    frames = print_edition.animation_frames(small_player(6))
    assert len(frames) == 6
    assert {fmt for _, fmt in frames} == {plotting.player.FRAME_FORMAT}
    # the dot moves right: the dark pixels' mean column grows from frame to frame
    centres = []
    for data, _ in frames:
        grey = np.asarray(Image.open(io.BytesIO(data)).convert("L"), dtype=float)
        dark = grey < 100
        centres.append(np.nonzero(dark)[1].mean())
    assert np.all(np.diff(centres) > 0)


def test_animation_frames_refuse_html_that_is_no_player():
    with pytest.raises(ValueError, match="no animation player"):
        print_edition.animation_frames('<div class="animation"><img src="x.png"></div>')


def test_frame_strip_puts_the_frames_side_by_side():
    frames = print_edition.animation_frames(small_player(3))
    sizes = [Image.open(io.BytesIO(data)).size for data, _ in frames]
    strip = Image.open(io.BytesIO(print_edition.frame_strip(frames)))
    assert strip.size == (
        sum(w for w, _ in sizes) + 2 * print_edition.GAP,
        max(h for _, h in sizes),
    )


def png(colour):
    out = io.BytesIO()
    Image.new("RGB", (4, 3), colour).save(out, format="PNG")
    return out.getvalue()


def panel_state():
    """A widget state as nbclient stores it: a VBox of (a VBox of controls, an Output)."""
    b64 = base64.b64encode(png("red")).decode()
    return {
        "box": {
            "model_name": "VBoxModel",
            "state": {"children": ["IPY_MODEL_controls", "IPY_MODEL_out"]},
        },
        "controls": {
            "model_name": "VBoxModel",
            "state": {"children": ["IPY_MODEL_x", "IPY_MODEL_mode", "IPY_MODEL_go", "IPY_MODEL_u"]},
        },
        "x": {"model_name": "IntSliderModel", "state": {"description": "x [mm]", "value": 250}},
        "mode": {
            "model_name": "DropdownModel",
            "state": {"description": "mode", "index": 1, "_options_labels": ["+++", "++-", "+-+"]},
        },
        "go": {"model_name": "ButtonModel", "state": {"description": "run"}},
        "u": {
            "model_name": "FloatSliderModel",
            "state": {"description": "u [m/s]", "value": 0.1, "readout_format": ".3f"},
        },
        "out": {
            "model_name": "OutputModel",
            "state": {
                "outputs": [
                    {"output_type": "stream", "text": "hello"},
                    {
                        "output_type": "display_data",
                        "data": {"image/png": b64, "text/plain": "<Figure>"},
                    },
                ]
            },
        },
    }


def test_widget_figures_are_the_output_widgets_images():
    assert print_edition.widget_figures(panel_state(), "box") == [png("red")]


def test_widget_controls_read_values_as_the_panel_shows_them_and_skip_buttons():
    assert print_edition.widget_controls(panel_state(), "box") == [
        ("x [mm]", "250"),
        ("mode", "++-"),
        ("u [m/s]", "0.100"),
    ]


def test_normal_text_ignores_line_breaks_and_typographic_quotes():
    assert check_pdf.normal("The AL5B\u2019s\n  DH   table") == "The AL5B's DH table"


def test_title_of_a_notebook_is_its_first_level_one_heading(tmp_path):
    notebook = tmp_path / "n.ipynb"
    notebook.write_text(
        json.dumps(
            {
                "cells": [
                    {"cell_type": "code", "source": ["# a comment, not a title"]},
                    {"cell_type": "markdown", "source": ["## not this\n", "# The *real* title\n"]},
                ]
            }
        )
    )
    assert check_pdf.title_of(notebook) == "The real title"


def test_title_of_a_page_without_one_is_an_error(tmp_path):
    page = tmp_path / "p.md"
    page.write_text("no heading here\n")
    with pytest.raises(ValueError, match="no level-one heading"):
        check_pdf.title_of(page)


def test_latex_log_problems_are_found_and_boxes_that_fit_are_not():
    log = "\n".join(
        [
            "Overfull \\hbox (2.20514pt too wide) in paragraph at lines 213--213",
            "Overfull \\vbox (0.94766pt too high) detected at line 2499",
            "Underfull \\hbox (badness 10000) in paragraph at lines 5--6",
            "Missing character: There is no \u2c7c (U+2C7C) in font [FreeMono.otf]",
            "LaTeX Warning: Reference `chapters/x:y' on page 3 undefined on input line 9.",
            "LaTeX Warning: There were undefined references.",
        ]
    )
    problems = check_pdf.latex_log_problems(log)
    assert [p.split()[0] for p in problems] == ["Overfull", "Missing", "LaTeX", "LaTeX"]


def test_figure_counts_tell_figures_animations_and_panels_apart(tmp_path):
    image = {"output_type": "display_data", "data": {"image/png": "AA==", "text/plain": "F"}}
    player = {
        "output_type": "display_data",
        "data": {
            "text/html": ['<div class="animation">\n', '<script class="anim-frames">'],
            "text/plain": "H",
        },
    }
    panel = {
        "output_type": "display_data",
        "data": {
            "application/vnd.jupyter.widget-view+json": {"model_id": "m"},
            "text/plain": "VBox",
        },
    }
    cells = [
        {
            "cell_type": "code",
            "metadata": {"mystnb": {"figure": {"caption": "c"}}},
            "outputs": [image],
        },
        {"cell_type": "code", "metadata": {}, "outputs": [image, player]},
        {
            "cell_type": "code",
            "metadata": {"mystnb": {"figure": {"caption": "c"}}},
            "outputs": [panel],
        },
        {"cell_type": "markdown", "metadata": {}, "source": ""},
    ]
    notebook = tmp_path / "n.ipynb"
    notebook.write_text(json.dumps({"cells": cells}))
    assert check_pdf.figure_counts(notebook) == (1, 2, 1, 1)


def _cell(tags, output=True):
    cell = nodes.container(classes=["cell"] + [f"tag_{t}" for t in tags])
    cell += nodes.container("", nodes.literal_block("", "assert x"), classes=["cell_input"])
    if output:
        cell += nodes.container("", nodes.paragraph("", "a result"), classes=["cell_output"])
    return cell


def _printed(*cells):
    document = new_document("test", get_default_settings(Parser))
    for cell in cells:
        document += cell
    print_edition.FoldedSources(document).apply()
    return document


def test_a_folded_cell_prints_its_output_without_its_source():
    document = _printed(_cell(["hide-input"]))
    assert "assert x" not in document.astext()
    assert "a result" in document.astext()


def test_a_shown_cell_prints_its_source():
    document = _printed(_cell(["keep_output"]))
    assert "assert x" in document.astext()


def test_a_folded_cell_with_no_output_leaves_no_empty_box():
    document = _printed(_cell(["hide-input"], output=False), _cell([]))
    assert len(list(document.findall(nodes.container))) == 3  # the shown cell and its two parts


@pytest.mark.parametrize(
    ("text", "found"),
    [
        ("assert np.allclose(x, y)", True),
        ("assert worst < 1e-14", True),
        ("assert not ok.any()", True),
        ("every claim ends in an assert that would stop the build", False),
        ("an assert over enough cases", False),
    ],
)
def test_the_pdf_check_tells_an_assert_statement_from_the_word(text, found):
    assert bool(check_pdf.ASSERT_STATEMENT.search(text)) is found
