"""Every panel answers each of its controls: moving one changes the picture (what it draws),
or the picture says why it cannot (a text artist with gid ``widgets.EXPLAIN``). And the IK panel's
explanation comes from lib (``lynxmotion.ik_explain``, ``pitch_arcs``).

The picture is compared by what it draws (each visible artist's data, colours and text), not
by its pixels: rasterising every state cost minutes. The browser test (``browser_panels.py``,
``make test-browser``) checks the static panels' pixels.
"""

import hashlib
import json
import os
import re
import shutil
import subprocess

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib import collections, image, lines, patches, text

from lib import lynxmotion, widgets
from lib.plotting import style

#: the drawing's data is compared on a grid of this fraction of each axes' span: finer than a
#: pixel of the book's figures (about 500 px wide), coarser than the rounding of float noise
RESOLUTION = 1e-3


def _grid(values, unit):
    return np.round(np.asarray(values, dtype=float) / unit).astype(np.int64).tobytes()


def _axes_unit(ax):
    limits = [ax.get_xlim(), ax.get_ylim()] + ([ax.get_zlim()] if ax.name == "3d" else [])
    return RESOLUTION * max(abs(hi - lo) for lo, hi in limits), limits


def _artist_data(artist, unit):
    """What an artist puts on the page: its kind, geometry (on the grid), colours and text."""
    out = [type(artist).__name__]
    if isinstance(artist, lines.Line2D):
        xyz = artist.get_data_3d() if hasattr(artist, "get_data_3d") else artist.get_xydata()
        out += [
            _grid(np.ma.filled(np.asarray(xyz, float), np.nan), unit),
            artist.get_color(),
            artist.get_linestyle(),
            artist.get_linewidth(),
            artist.get_marker(),
        ]
    elif isinstance(artist, text.Text):
        where = artist.get_position_3d() if hasattr(artist, "get_position_3d") else None
        out += [
            artist.get_text(),
            _grid(artist.get_position() if where is None else where, unit),
            artist.get_color(),
            artist.get_fontsize(),
        ]
    elif isinstance(artist, patches.Patch):
        xy = artist.get_patch_transform().transform(artist.get_path().vertices)
        out += [_grid(xy, unit), artist.get_facecolor(), artist.get_edgecolor()]
    elif isinstance(artist, collections.Collection):
        for name in ("_offsets3d", "_segments3d", "_vec"):  # a 3-D collection's own data
            if getattr(artist, name, None) is not None:
                out.append(_grid(np.ma.filled(np.asarray(getattr(artist, name), float)), unit))
        out += [_grid(np.ma.filled(artist.get_offsets()), unit)]
        out += [_grid(path.vertices, unit) for path in artist.get_paths()]
        out += [_grid(artist.get_facecolor(), 1e-3), _grid(artist.get_edgecolor(), 1e-3)]
    elif isinstance(artist, image.AxesImage):
        out.append(np.ma.filled(artist.get_array()).tobytes())
    return repr(out)


def _picture(fig):
    """A digest of everything the figure draws (the visible artists' data on the grid of
    ``RESOLUTION``, the axes' limits and views), without rasterising it, and whether it
    carries an explanation (a visible text with gid ``widgets.EXPLAIN``)."""
    digest = hashlib.sha1()
    for ax in fig.axes:
        unit, limits = _axes_unit(ax)
        digest.update(_grid(limits, unit))
        if ax.name == "3d":
            digest.update(repr((ax.elev, ax.azim, ax.roll)).encode())
        for artist in _visible(ax):
            digest.update(_artist_data(artist, unit).encode())
    for artist in fig.texts + fig.lines + fig.patches:
        if artist.get_visible():
            digest.update(_artist_data(artist, RESOLUTION).encode())
    explained = any(
        t.get_gid() == widgets.EXPLAIN and t.get_visible() and t.get_text().strip()
        for t in fig.texts
    )
    plt.close(fig)
    return digest.hexdigest(), explained


def _visible(artist):
    """The visible artists below ``artist``, leaving out what an invisible one holds."""
    for child in artist.get_children():
        if child.get_visible():
            yield child
            yield from _visible(child)


def _values(control):
    """Every value of a menu, or a slider's ends, middle and the steps next to its ends."""
    if control.kind in ("select", "choice"):
        return list(control.options)
    lo, hi, step = control.lo, control.hi, control.step
    mid = lo + step * round((hi - lo) / (2 * step))
    return sorted({lo, lo + step, mid, hi - step, hi})


def _neighbour(control, value):
    if control.kind in ("select", "choice"):
        options = list(control.options)
        return options[(options.index(value) + 1) % len(options)]
    return (
        value + control.step if value + control.step <= control.hi + 1e-9 else value - control.step
    )


def _states(panel, rng, n):
    """The panel's first state, and n random states on the controls' grids."""
    first = {c.name: c.value for c in panel.controls}
    out = [first]
    for _ in range(n):
        state = {}
        for c in panel.controls:
            values = _values(c) if c.kind != "slider" else None
            if values is not None:
                state[c.name] = values[rng.integers(len(values))]
            else:
                k = rng.integers(0, round((c.hi - c.lo) / c.step) + 1)
                state[c.name] = round(c.lo + k * c.step, 10)
        out.append(state)
    return out


PANELS = {
    "arm": lambda: widgets.arm_panel(),
    "ik": lambda: widgets.ik_panel(target=(0.1, 0.0, 0.35), pitch_deg=10),
    "blend": lambda: widgets.blend_panel(),
    "parallel": lambda: widgets.parallel_panel(),
    "bug": None,  # the session's bug_panel (conftest), its runs shared
}
#: random states per panel besides the first (the bug panel runs a planner per drawing)
RANDOM_STATES = {"arm": 2, "ik": 3, "blend": 3, "parallel": 3, "bug": 0}


@pytest.mark.parametrize("name", sorted(PANELS))
def test_every_control_changes_the_picture_or_the_picture_says_why(name, bug_panel):
    panel = bug_panel if name == "bug" else PANELS[name]()
    plt.close("all")
    rng = np.random.default_rng(7)
    seen = {}

    def picture(state):
        key = tuple(sorted(state.items()))
        if key not in seen:
            seen[key] = _picture(panel.draw(**state))
        return seen[key]

    silent, moves = [], 0
    for state in _states(panel, rng, RANDOM_STATES[name]):
        for c in panel.controls:
            values = _values(c) if c.kind != "slider" else [c.lo, state[c.name], c.hi]
            for value in dict.fromkeys(values):
                here = {**state, c.name: value}
                there = {**here, c.name: _neighbour(c, value)}
                (a, why_a), (b, why_b) = picture(here), picture(there)
                moves += 1
                if a == b and not (why_a and why_b):
                    silent.append((c.name, here, there[c.name]))
    assert moves >= 2 * len(panel.controls)
    assert not silent, f"{len(silent)} moves changed nothing unexplained: {silent[:3]}"


def test_ik_panel_out_of_reach_draws_the_reason_and_moves_with_the_pitch():
    panel = PANELS["ik"]()
    far = {"x": 0.3, "y": 0.0, "z": 0.4}
    pictures = {_picture(panel.draw(**far, pitch=p))[0] for p in (-90, -45, 0, 45)}
    assert len(pictures) == 4  # the approach arrow and the wrist centres follow the pitch
    fig = panel.draw(**far, pitch=0)
    text = " ".join(t.get_text() for t in fig.texts if t.get_gid() == widgets.EXPLAIN)
    explained = lynxmotion.ik_explain([0.3, 0.0, 0.4], 0.0)
    assert explained.reason == "reach"
    assert f"{explained.wrist_distance[0]:.3f} m (forward)" in text
    assert "the links reach 0.200 m" in text
    plt.close("all")


def test_bug_panel_says_the_range_does_nothing_for_planners_that_touch(bug_panel):
    panel = bug_panel
    # Bug2 does not use the range: the picture says so in both states
    for r in ("1", "inf"):
        _, explained = _picture(panel.draw(world="trap", planner="Bug2", sensor_range=r, step=0.05))
        assert explained
    a, _ = _picture(panel.draw(world="trap", planner="Tangent Bug", sensor_range="1", step=0.05))
    b, _ = _picture(panel.draw(world="trap", planner="Tangent Bug", sensor_range="2", step=0.05))
    assert a != b
    assert "senses by touch" in panel.static_html
    # in a world with nothing in the way every planner draws the same path, and says why
    for planner in widgets.PLANNER_MENU:
        fig = panel.draw(world="empty", planner=planner, sensor_range="1", step=0.05)
        text = " ".join(t.get_text() for t in fig.texts if t.get_gid() == widgets.EXPLAIN)
        assert "every planner takes it" in text
        plt.close(fig)


def test_every_live_and_static_control_has_a_visible_label(bug_panel):
    for name, make in PANELS.items():
        panel = bug_panel if name == "bug" else make()
        plt.close("all")
        assert all(c.description.strip() for c in panel.children[0].children)
        idents = re.findall(r'<(?:input|select)[^>]* id="([^"]+)"', panel.static_html)
        assert len(idents) == len(panel.controls)
        for ident in idents:
            label = re.search(
                rf'<label for="{re.escape(ident)}">([^<]+)</label>', panel.static_html
            )
            assert label, ident
            assert label.group(1).strip(), ident


# ---------------------------------------------------------------------------------------------
# The static panels' SVG, drawn by the page's own script (lib/panels) in node on a stand-in
# for the few DOM calls it makes: the texts it writes and the shapes it draws, state by state

DOM = r"""
// reads {script, panels: [{html_data, controls, states}]} on stdin; prints the SVG's texts
// and shapes for every state
const input = JSON.parse(require("fs").readFileSync(0, "utf8"));
class Node_ {
  constructor(tag) { this.tag = tag; this.attrs = {}; this.children = []; this.textContent = ""; }
  setAttribute(k, v) { this.attrs[k] = String(v); }
  getAttribute(k) { return this.attrs[k]; }
  appendChild(c) { this.children.push(c); c.parent = this; return c; }
  removeChild(c) { this.children.splice(this.children.indexOf(c), 1); }
  get firstChild() { return this.children[0] || null; }
  addEventListener() {}
  setPointerCapture() {}
}
const out = [];
for (const p of input.panels) {
  const svg = new Node_("svg");
  svg.attrs = { ...p.svg };
  const readout = { innerHTML: "" };
  const inputs = {}, listeners = [];
  for (const c of p.controls) {
    inputs[c.name] = { value: "", id: c.name, addEventListener: (e, f) => listeners.push(f) };
  }
  const root = {
    dataset: {},
    querySelector(sel) {
      if (sel === "script.panel-data") return { textContent: p.data };
      if (sel === "svg") return svg;
      if (sel === ".panel-readout") return readout;
      const m = sel.match(/^\[name="(.+)"\]$/);
      if (m) return inputs[m[1]];
      return null;  // output[for=...]
    },
    querySelectorAll() { return Object.values(inputs); },
  };
  const states = [];
  const document = { createElementNS: (ns, tag) => new Node_(tag), querySelectorAll: () => [root] };
  for (const [k, v] of Object.entries(p.states[0])) inputs[k].value = String(v);
  new Function("document", "window", input.script)(document, {});
  for (const state of p.states) {
    for (const [k, v] of Object.entries(state)) inputs[k].value = String(v);
    listeners[0]();
    const texts = [], shapes = [];
    const walk = n => {
      for (const c of n.children) {
        if (c.tag === "text") texts.push({ ...c.attrs, text: c.textContent });
        else if (c.tag !== "g") shapes.push({ tag: c.tag, ...c.attrs });
        walk(c);
      }
    };
    walk(svg);
    states.push({ viewBox: svg.attrs.viewBox, height: svg.attrs.height, width: svg.attrs.width,
                  texts, shapes });
  }
  out.push(states);
}
process.stdout.write(JSON.stringify(out));
"""
#: a character of the SVG's sans-serif text is at most this share of its size wide, on average
#: over a line (DejaVu Sans, the book's, averages about 0.55 over English text)
CHAR = 0.6


def _static_controls(static_html):
    """The static panel's controls from its HTML: name -> the values its element can hold."""
    out = {}
    for name, lo, hi, step in re.findall(
        r'<input type="range" id="[^"]+" name="([^"]+)" min="([^"]+)" max="([^"]+)" '
        r'step="([^"]+)"',
        static_html,
    ):
        n = round((float(hi) - float(lo)) / float(step))
        out[name] = [repr(round(float(lo) + k * float(step), 10)) for k in range(n + 1)]
    for name, options in re.findall(
        r'<select id="[^"]+" name="([^"]+)">(.*?)</select>', static_html
    ):
        out[name] = re.findall(r"<option[^>]*>([^<]*)</option>", options)
    return out


def _first_state(static_html):
    state = dict(
        re.findall(r'<input type="range" [^>]*name="([^"]+)"[^>]* value="([^"]+)"', static_html)
    )
    for name, options in re.findall(
        r'<select id="[^"]+" name="([^"]+)">(.*?)</select>', static_html
    ):
        chosen = re.findall(r"<option selected>([^<]*)</option>", options)
        state[name] = (
            chosen[0] if chosen else re.findall(r"<option[^>]*>([^<]*)</option>", options)[0]
        )
    return state


def _svg_states(static_html, rng, n):
    """The first state, every control at its ends, and ``n`` random states."""
    values = _static_controls(static_html)
    first = _first_state(static_html)
    states = [first]
    for name, vs in values.items():
        states += [{**first, name: vs[0]}, {**first, name: vs[-1]}]
    states += [{k: vs[rng.integers(len(vs))] for k, vs in values.items()} for _ in range(n)]
    return states


def _draw_static(static_html, states, tmp_path):
    """Run the page's script on the panel for each state: [{viewBox, texts, shapes}]."""
    data = re.search(
        r'<script type="application/json" class="panel-data">(.*?)</script>', static_html
    ).group(1)
    svg = dict(
        re.findall(
            r'(viewBox|width|height)="([^"]+)"', re.search(r"<svg [^>]*>", static_html).group(0)
        )
    )
    harness = tmp_path / "dom.js"
    harness.write_text(DOM)
    job = {
        "script": widgets.front_end_script(),
        "panels": [
            {
                "data": data.replace("<\\/", "</"),
                "svg": svg,
                "controls": [{"name": k} for k in _static_controls(static_html)],
                "states": states,
            }
        ],
    }
    done = subprocess.run(
        ["node", str(harness)], input=json.dumps(job), capture_output=True, text=True, check=True
    )
    return json.loads(done.stdout)[0], svg


def _text_box(t):
    """A text's box [x0, y0, x1, y1] in the SVG's units (y down): the font's ascent above
    the baseline, its descent below; as wide as its characters."""
    size = float(t["font-size"])
    x, y, width = float(t["x"]), float(t["y"]), CHAR * size * len(t["text"])
    anchor = t.get("text-anchor", "start")
    x0 = x - width if anchor == "end" else x - width / 2 if anchor == "middle" else x
    return np.array([x0, y - 0.8 * size, x0 + width, y + 0.25 * size])


#: the page's script runs in node; a reader without node skips these, but CI (which fetches
#: axe-core with npm, so has node) must run them: there a missing node fails them
NEEDS_NODE = pytest.mark.skipif(
    not shutil.which("node") and not os.environ.get("CI"), reason="the page's script runs in node"
)


STATIC_PANELS = {
    "arm": lambda: widgets.arm_panel().static_html,
    "ik": lambda: widgets.ik_panel(target=(0.3, 0.0, 0.4), pitch_deg=0).static_html,
    "blend": lambda: widgets.blend_panel().static_html,
    "parallel": lambda: widgets.parallel_panel().static_html,
}


@NEEDS_NODE
@pytest.mark.parametrize("name", [*sorted(STATIC_PANELS), "bug"])
def test_static_panel_texts_show_at_the_book_s_size_apart_and_inside(name, bug_panel, tmp_path):
    static_html = bug_panel.static_html if name == "bug" else STATIC_PANELS[name]()
    plt.close("all")
    rng = np.random.default_rng(11)
    states = _svg_states(static_html, rng, 6)
    drawn, svg = _draw_static(static_html, states, tmp_path)
    # the SVG is shown at its width, or the column's if narrower: a unit is this many pixels
    shown = min(float(svg["width"]), style.COLUMN_PX)
    for state, picture in zip(states, drawn, strict=True):
        _, _, width, height = map(float, picture["viewBox"].split())
        scale = shown / width
        if not picture["texts"]:  # a pose of the 3-RRR within reach writes nothing
            continue
        for t in picture["texts"]:
            assert float(t["font-size"]) * scale >= style.TEXT_PX, (t, state)
        boxes = np.array([_text_box(t) for t in picture["texts"]])
        assert (boxes[:, 0] >= 0).all(), (state, picture["texts"])
        assert (boxes[:, 2] <= width).all(), (state, picture["texts"])
        assert (boxes[:, 1] >= 0).all(), (state, picture["texts"])
        assert (boxes[:, 3] <= height).all(), (state, picture["texts"])
        wide = np.minimum(boxes[:, None, 2], boxes[None, :, 2]) - np.maximum(
            boxes[:, None, 0], boxes[None, :, 0]
        )
        high = np.minimum(boxes[:, None, 3], boxes[None, :, 3]) - np.maximum(
            boxes[:, None, 1], boxes[None, :, 1]
        )
        i, j = np.nonzero(np.triu((wide > 0) & (high > 0), 1))
        assert not len(i), [
            (picture["texts"][a]["text"], picture["texts"][b]["text"])
            for a, b in zip(i, j, strict=True)
        ]


def _shape_points(shape):
    """A shape's points in the SVG's units: a polyline's or polygon's vertices, a circle's
    four extreme points."""
    if shape["tag"] in ("polyline", "polygon"):
        return np.array([[float(v) for v in p.split(",")] for p in shape["points"].split()])
    if shape["tag"] == "circle":
        cx, cy, r = (float(shape[k]) for k in ("cx", "cy", "r"))
        return np.array([[cx - r, cy], [cx + r, cy], [cx, cy - r], [cx, cy + r]])
    return np.zeros((0, 2))


@NEEDS_NODE
def test_static_planner_panel_draws_every_state_whole_above_its_text(bug_panel, tmp_path):
    """The sensing circle, the worlds and the paths lie inside the drawing, in every state,
    and the explanation's band below them: nothing is cut off at the SVG's edge."""
    values = _static_controls(bug_panel.static_html)
    first = _first_state(bug_panel.static_html)
    # every world with Tangent Bug at every range, and every planner in every world
    states = [
        {**first, "world": world, "planner": "Tangent Bug", "sensor_range": r}
        for world in values["world"]
        for r in values["sensor_range"]
    ] + [
        {**first, "world": world, "planner": p}
        for world in values["world"]
        for p in values["planner"]
    ]
    drawn, _ = _draw_static(bug_panel.static_html, states, tmp_path)
    for state, picture in zip(states, drawn, strict=True):
        _, _, width, height = map(float, picture["viewBox"].split())
        top = min(_text_box(t)[1] for t in picture["texts"])
        pts = np.concatenate([_shape_points(s) for s in picture["shapes"] if s["tag"] != "rect"])
        assert (pts[:, 0] >= 0).all(), state
        assert (pts[:, 0] <= width).all(), state
        assert (pts[:, 1] >= 0).all(), state
        assert (pts[:, 1] <= top).all(), state
    # the circle of each finite range is drawn (R = 2, the largest, included)
    ranges = drawn[: len(values["world"]) * len(values["sensor_range"])]
    dotted = [any(s.get("stroke-dasharray") == "2 3" for s in p["shapes"]) for p in ranges]
    assert sum(dotted) == len(values["world"]) * 3


def test_the_panels_script_sets_every_text_at_the_book_s_size():
    """Without node: every text size of the page's script is its FONT, which at the SVG's
    shown scale is at least the book's smallest figure text."""
    code = (widgets.FRONT_END / "view.js").read_text()
    font = float(re.search(r"\bFONT = (\d+(?:\.\d+)?)", code).group(1))
    width = float(re.search(r"\bW = (\d+)", code).group(1))
    svg = re.search(
        r'<svg viewBox="0 0 (\d+) \d+" width="(\d+)"', widgets.static_panel("arm", [], "t")
    )
    assert float(svg.group(1)) == width
    shown = min(float(svg.group(2)), style.COLUMN_PX)
    assert font * shown / width >= style.TEXT_PX
    sizes = re.findall(r'"font-size":\s*([^,}\s]+)', code)
    assert sizes
    assert set(sizes) == {"FONT"}


def test_every_planner_scene_lies_inside_its_own_extent(bug_panel):
    """The worlds, the paths and the sensing circles of the static planner panel, in every
    state, inside the extent the page fits to its drawing."""
    data = json.loads(
        re.search(
            r'<script type="application/json" class="panel-data">(.*?)</script>',
            bug_panel.static_html,
        )
        .group(1)
        .replace("<\\/", "</")
    )["panel"]
    circles = 0
    for key, scene in data["scenes"].items():
        x0, x1, y0, y1 = scene["extent"]
        for layer in scene["layers"]:
            for shape in data["layers"][layer]:
                pts = np.asarray(shape["points"], dtype=float)
                assert (pts[:, 0] >= x0).all(), key
                assert (pts[:, 0] <= x1).all(), key
                assert (pts[:, 1] >= y0).all(), key
                assert (pts[:, 1] <= y1).all(), key
                circles += shape.get("dash") == "2 3"
    assert circles == len(data["controls"][0]["options"]) * 3 * 3  # worlds, finite R, steps
