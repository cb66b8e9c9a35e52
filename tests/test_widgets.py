"""The panels' two forms: the live widget and the static page's HTML with its module's data."""

import json
import re

import matplotlib.pyplot as plt
import numpy as np
import pytest
from numpy.testing import assert_allclose

from lib import lynxmotion, parallel, widgets


def _data(static_html):
    blob = re.search(
        r'<script type="application/json" class="panel-data">(.*?)</script>', static_html
    ).group(1)
    return json.loads(blob.replace("<\\/", "</"))


def test_panel_offers_the_widget_and_its_static_form():
    panel = widgets.arm_panel()
    bundle = panel._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle
    assert bundle["text/html"] == panel.static_html
    # the panel carries its data, not the front end, which the book serves once per page
    assert panel.static_html.count("<script") == 1
    assert "function bookModel" not in panel.static_html
    plt.close("all")


def test_the_front_end_is_one_classic_script_that_mounts_every_panel(tmp_path):
    import shutil
    import subprocess

    code = widgets.front_end_script()
    for part in ("model.js", "view.js"):
        assert (widgets.FRONT_END / part).read_text() in code
    assert "export " not in code and "import " not in code  # a module is refused on file://
    assert 'querySelectorAll(".book-panel")' in code
    if shutil.which("node"):  # the script parses
        (tmp_path / "panels.js").write_text(code)
        subprocess.run(["node", "--check", str(tmp_path / "panels.js")], check=True)


def test_static_model_data_is_lib_s_own_tables():
    data = _data(widgets.ik_panel().static_html)
    arm = data["arm"]
    assert_allclose(arm["alpha"], lynxmotion.ALPHA)
    assert_allclose(arm["a"], lynxmotion.A)
    assert_allclose(arm["d"], lynxmotion.D)
    assert_allclose(arm["limits"], lynxmotion.LIMITS)
    assert arm["branches"] == list(lynxmotion.IK_BRANCHES)
    robot = parallel.Planar3RRR(S=(160.0, 170.0, 180.0))
    rrr = _data(widgets.parallel_panel(robot).static_html)["rrr"]
    assert rrr["S"] == [160.0, 170.0, 180.0]
    assert_allclose(rrr["base"], robot.base)
    assert_allclose(rrr["phiOffsets"], parallel.PHI_OFFSETS)
    plt.close("all")


def test_every_static_control_is_labelled_and_matches_the_live_slider():
    panel = widgets.arm_panel(q0_deg=(30, 90, -60, -60, 0))
    live = panel.children[0].children
    inputs = re.findall(
        r'<input type="range" id="([^"]+)" name="(q\d)" min="(-?\d+)" '
        r'max="(-?\d+)" step="1" value="(-?\d+)">',
        panel.static_html,
    )
    assert [(int(lo), int(hi), int(v)) for _, _, lo, hi, v in inputs] == [
        (s.min, s.max, s.value) for s in live
    ]
    for ident, _, _, _, _ in inputs:
        assert f'<label for="{ident}">' in panel.static_html
    plt.close("all")


def test_scene_panel_stores_a_shared_layer_once_and_refuses_sliders():
    controls = [widgets.Control("k", "k", "a", kind="select", options=("a", "b", "c"))]
    shared = [{"kind": "polygon", "points": [[0, 0], [1, 0], [0, 1]]}]

    def scene(k):
        return [shared, [{"kind": "points", "points": [[0.5, 0.5]], "size": len(k)}]], k

    data = _data(widgets.scene_panel(controls, scene, "t", (0, 1, 0, 1)))["panel"]
    assert len(data["layers"]) == 2  # the shared layer once, the three point layers equal
    assert data["scenes"]["b"] == {"layers": [0, 1], "readout": "b"}
    with pytest.raises(ValueError, match="'x' must be a select or a choice"):
        widgets.scene_panel([widgets.Control("x", "x", 0, 0, 1)], scene, "t", (0, 1, 0, 1))


def test_bug_panel_holds_a_run_for_every_static_state(bug_panel):
    panel = bug_panel
    data = _data(panel.static_html)["panel"]
    n_states = len(data["controls"][0]["options"]) * 3 * len(widgets.RANGES) * 3
    assert len(data["scenes"]) == n_states
    scene, result = widgets._run("trap", "Bug2", "inf", "0.05")
    key = "trap|Bug2|0.5|0.05"  # Bug2 ignores the range
    assert data["scenes"][key]["readout"] == widgets._title("Bug2", result)
    plt.close("all")
    assert np.isfinite(result.length)


def test_the_planner_panel_thins_a_path_only_where_no_pixel_shows_it():
    import shapely

    scene, result = widgets._run("report", "Tangent Bug", "1", "0.02")
    world, stretches = widgets._bug_scene(scene, result)
    lines = [s["points"] for s in stretches if s["kind"] == "line"]
    assert sum(map(len, lines)) < len(result.path) / 3  # straight runs keep their two ends
    drawn = shapely.MultiLineString(lines)
    rounding = 0.5 * 10**-widgets.DIGITS * np.sqrt(2)
    gap = shapely.hausdorff_distance(drawn, shapely.LineString(result.path))
    assert gap <= widgets.THIN + rounding
    # each stretch starts where the one before ends, as the path does at a mode switch
    for before, after in zip(lines, lines[1:], strict=False):
        assert before[-1] == after[0]


def _text_sizes(fig):
    from matplotlib.text import Text

    fig.canvas.draw()
    return {
        t.get_text(): t.get_fontsize()
        for t in fig.findobj(Text)
        if t.get_visible() and t.get_text().strip()
    }


@pytest.mark.parametrize("name", ["arm", "ik", "blend", "parallel", "bug"])
def test_every_text_of_a_live_figure_takes_its_size_from_the_book_s_style(name, bug_panel):
    """Scale the style's text size: every text of the panel's live figure scales with it,
    none keeps a size of its own (the title, a note, the legend, the ticks)."""
    from unittest import mock

    from lib.plotting import style

    panel = {
        "arm": lambda: widgets.arm_panel(),
        "ik": lambda: widgets.ik_panel(target=(0.3, 0.0, 0.4), pitch_deg=0),
        "blend": lambda: widgets.blend_panel(),
        "parallel": lambda: widgets.parallel_panel(),
        "bug": lambda: bug_panel,
    }[name]()
    plt.close("all")
    states = [{c.name: c.value for c in panel.controls}]
    if name == "parallel":  # and out of reach, where it explains why
        states.append({**states[0], "x": 0})
    fontsize, factor = style.fontsize, 1.5
    for state in states:
        plain = _text_sizes(panel.draw(**state))
        with mock.patch.object(style, "fontsize", lambda *a, **k: factor * fontsize(*a, **k)):
            scaled = _text_sizes(panel.draw(**state))
        plt.close("all")
        shared = plain.keys() & scaled.keys()
        assert len(shared) >= 5, (plain, scaled)
        wrong = {
            t: (plain[t], scaled[t]) for t in shared if abs(scaled[t] / plain[t] - factor) > 1e-6
        }
        assert not wrong, wrong
