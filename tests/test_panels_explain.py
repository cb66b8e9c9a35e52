"""Every panel answers each of its controls: moving one changes the picture (what it draws),
or the picture says why it cannot (a text artist with gid ``widgets.EXPLAIN``). And the IK panel's
explanation comes from lib (``lynxmotion.ik_explain``, ``pitch_arcs``).

The picture is compared by what it draws (each visible artist's data, colours and text), not
by its pixels: rasterising every state cost minutes. The browser test (``browser_panels.py``,
``make test-browser``) checks the static panels' pixels.
"""

import hashlib
import re

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib import collections, image, lines, patches, text

from lib import lynxmotion, widgets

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
            assert label and label.group(1).strip(), ident
