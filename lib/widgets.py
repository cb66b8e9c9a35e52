"""Interactive panels for the notebooks, built on :mod:`lib.plotting`.

Each panel is an ipywidgets box that redraws live in a kernel, and carries a second, static
form for the built book: an HTML block with its own sliders, an SVG drawing and the panel's
data, which the book's front end (:func:`front_end_script`: ``lib/panels/model.js`` and
``view.js``, served once from the book's ``_static`` folder to every page with a panel) reads
to recompute the drawing in the browser. The data's numbers (DH table, limits, tolerances, the
3-RRR geometry) are written from lib when the notebook runs, never typed twice. Jupyter front
ends show the live widget; the book's HTML builder prefers the static form
(``nb_mime_priority_overrides``).
Where the computation is too heavy for the page (the planners), :func:`scene_panel` runs it
over every slider state at build time and the page picks among the results.

Sliders are in whole degrees, with limits that are multiples of the step so the browser's
snapping never moves a value. A panel redraws through ``interactive_output``; the first
drawing is made when the panel is built, so the static book shows it.

Every control changes the picture in every state it can reach, or the picture says why not:
a text at its foot (:func:`explain` in the live figure, the ``.explain`` group of the SVG)
says why a target or a pose is out of reach, or that a planner does not use the range.
"""

import html
import itertools
import json
import textwrap
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path

import ipywidgets as w
import matplotlib.colors as mcolors
import matplotlib.pyplot as plt
import numpy as np
import shapely

from lib import bug, lynxmotion, parallel, plotting, trajectory
from lib._checks import choice, finite_array, point
from lib.bug.result import vocabulary

# room for the description on the left and the value read out on the right
SLIDER_STYLE = {"description_width": "90px"}
SLIDER_LAYOUT = {"width": "440px"}
FRONT_END = Path(__file__).with_name("panels")
#: the front end's file name in the book's _static folder (book/_ext/offline_assets.py)
PANEL_SCRIPT = "book-panels.js"


def front_end_script():
    """The static panels' front end as one classic script: the model (``model.js``) and the
    view (``view.js``), which mounts every ``.book-panel`` of the page when it runs. Load it
    with ``defer`` (a module script would be refused from ``file://`` pages)."""
    parts = [(FRONT_END / name).read_text() for name in ("model.js", "view.js")]
    return '(() => {\n"use strict";\n' + "\n".join(parts) + "})();\n"


class ControlKind(StrEnum):
    """The kinds of a panel's control (the panels' JSON keeps the strings)."""

    SLIDER = "slider"
    """Numbers from ``lo`` to ``hi`` by ``step``, shown with ``digits`` decimals."""
    SELECT = "select"
    """A menu of ``options``."""
    CHOICE = "choice"
    """A slider over ``options``."""


@dataclass(frozen=True)
class Control:
    """One control of a panel, in both forms: ``kind`` is a ``ControlKind`` (or its string),
    ``SLIDER`` (numbers from ``lo`` to ``hi`` by ``step``, shown with ``digits`` decimals),
    ``SELECT`` (a menu of ``options``) or ``CHOICE`` (a slider over ``options``); an unknown
    kind raises ``ValueError`` naming ``kind``."""

    name: str
    label: str
    value: object
    lo: float = 0
    hi: float = 0
    step: float = 1
    digits: int = 0
    kind: ControlKind = ControlKind.SLIDER
    options: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "kind", vocabulary(self.kind, ControlKind, "kind"))

    def widget(self):
        """The ipywidgets control."""
        common = {"description": self.label, "style": SLIDER_STYLE}
        if self.kind == ControlKind.SELECT:
            return w.Dropdown(options=list(self.options), value=self.value, **common)
        common.update(continuous_update=False, layout=w.Layout(**SLIDER_LAYOUT))
        if self.kind == ControlKind.CHOICE:
            return w.SelectionSlider(options=list(self.options), value=self.value, **common)
        if self.digits == 0:
            return w.IntSlider(
                value=int(round(self.value)),
                min=int(self.lo),
                max=int(self.hi),
                step=int(self.step),
                **common,
            )
        return w.FloatSlider(
            value=self.value,
            min=self.lo,
            max=self.hi,
            step=self.step,
            readout_format=f".{self.digits}f",
            **common,
        )

    def html(self, prefix):
        """The labelled, keyboard-operable HTML control and its read-out value."""
        ident = f"{prefix}-{self.name}"
        label = f'<label for="{ident}">{html.escape(self.label)}</label>'
        if self.kind == ControlKind.SELECT:
            options = "".join(
                f"<option{' selected' if o == self.value else ''}>{html.escape(str(o))}</option>"
                for o in self.options
            )
            return (
                f'<div class="panel-control">{label}<select id="{ident}" '
                f'name="{self.name}">{options}</select></div>'
            )
        if self.kind == ControlKind.CHOICE:
            limits = (
                f'min="0" max="{len(self.options) - 1}" step="1" '
                f'value="{list(self.options).index(self.value)}"'
            )
        else:
            limits = f'min="{self.lo}" max="{self.hi}" step="{self.step}" value="{self.value}"'
        return (
            f'<div class="panel-control">{label}<input type="range" id="{ident}" '
            f'name="{self.name}" {limits}><output for="{ident}"></output></div>'
        )

    def spec(self):
        """What the front end needs to read this control."""
        return {
            "name": self.name,
            "kind": self.kind,
            "digits": self.digits,
            "options": [str(o) for o in self.options],
        }


class Panel(w.VBox):
    """A panel's live box that also offers its static form as ``text/html``."""

    def __init__(self, children, static_html, controls=(), draw=None):
        super().__init__(children)
        self.static_html = static_html
        #: the live controls, and ``draw(**values)``: the figure the panel shows for them
        self.controls = tuple(controls)
        self.draw = draw

    def _repr_mimebundle_(self, **kwargs):
        data = super()._repr_mimebundle_(**kwargs)
        if data is not None:
            data["text/html"] = self.static_html
        return data


def model_data(robot=None):
    """lib's numbers the front-end model needs: the AL5B's DH table, limits, IK constants
    and branch names (lib.lynxmotion), and a planar 3-RRR (lib.parallel; Table 2.1's by
    default)."""
    robot = robot or parallel.Planar3RRR()
    return {
        "arm": {
            "alpha": lynxmotion.ALPHA.tolist(),
            "a": lynxmotion.A.tolist(),
            "d": lynxmotion.D.tolist(),
            "limits": lynxmotion.LIMITS.tolist(),
            "a3": lynxmotion.A3,
            "a4": lynxmotion.A4,
            "d1": lynxmotion.D1,
            "d5": lynxmotion.D5,
            "edgeTol": lynxmotion.EDGE_TOL,
            "axisTol": lynxmotion.AXIS_TOL,
            "branches": list(lynxmotion.IK_BRANCHES),
        },
        "rrr": {
            "S": list(robot.S),
            "L": robot.L,
            "r": robot.r,
            "base": robot.base.tolist(),
            "phiOffsets": parallel.PHI_OFFSETS.tolist(),
            "legs": list(parallel.LEGS),
        },
    }


_COUNT = itertools.count()


def static_panel(kind, controls, title, robot=None, **data):
    """The static form of a panel: labelled HTML controls, an SVG drawing, a read-out, and
    the panel's data (lib's tables and the panel's own) for the front end that redraws them
    in the page (:func:`front_end_script`, which the book serves once per page)."""
    ident = f"book-panel-{kind}-{next(_COUNT)}"
    spec = {"kind": kind, "controls": [c.spec() for c in controls], **data}
    payload = {**model_data(robot), "panel": spec}
    # "</" never closes the script early
    blob = json.dumps(payload, separators=(",", ":")).replace("</", "<\\/")
    rows = "".join(c.html(ident) for c in controls)
    return (
        f'<div class="book-panel" id="{ident}" data-kind="{kind}" role="group" '
        f'aria-label="{html.escape(title)}">'
        "<style>.book-panel .panel-control{display:flex;gap:.6em;align-items:center}"
        ".book-panel label{width:7em}.book-panel input[type=range]{width:300px}"
        ".book-panel svg{touch-action:none;max-width:100%;height:auto}</style>"
        f'<div class="panel-controls">{rows}</div>'
        f'<svg viewBox="0 0 440 400" width="440" height="400" role="img" '
        f'aria-label="{html.escape(title)}"></svg>'
        '<div class="panel-readout" aria-live="polite"></div>'
        f'<script type="application/json" class="panel-data">{blob}</script></div>'
    )


def _panel(kind, controls, draw, title, **data):
    return _live(controls, draw, static_panel(kind, controls, title, **data))


def _live(controls, draw, static_html):
    """The live panel: ``draw(**values)`` makes the figure for the controls' values."""
    widgets = {c.name: c.widget() for c in controls}

    def show(**values):
        draw(**values)
        plt.show()

    out = w.interactive_output(show, widgets)
    return Panel([w.VBox(list(widgets.values())), out], static_html, controls, draw)


#: the gid of a text a panel writes on its figure to say why a control changes nothing there
EXPLAIN = "explain"


def explain(fig, lines, *, colour="#b00000"):
    """Write the lines of an explanation at the foot of a panel's figure, in room added
    below its axes (the figure grows; the axes keep their size). The text artist has gid
    :data:`EXPLAIN`; returns it, or None when there are no lines."""
    width, height = fig.get_size_inches()
    # the book's text size for this figure (lib.plotting.style), wrapped to the figure's
    # width (a character is about 0.6 of the size wide), a line and a quarter a line
    size = plotting.style.fontsize(width, fig.dpi, phone_px=plotting.style.PHONE_TEXT_PX)
    chars = max(20, int(0.98 * width * 72 / (0.6 * size)))
    lines = [
        piece
        for line in lines
        for piece in textwrap.wrap(line, chars, subsequent_indent="  ", break_long_words=False)
    ]
    if not lines:
        return None
    extra = 1.25 * size / 72 * len(lines) + 0.08
    fig.set_size_inches(width, height + extra)
    grown = height + extra
    for ax in fig.axes:
        box = ax.get_position()
        ax.set_position(
            [box.x0, (box.y0 * height + extra) / grown, box.width, box.height * height / grown]
        )
    return fig.text(
        0.01, 0.04 / grown, "\n".join(lines), size=size, color=colour, va="bottom", gid=EXPLAIN
    )


def joint_controls(q0_deg=(0, 90, -90, -45, 0), step=1):
    """One integer slider per joint, in degrees, over :data:`lib.lynxmotion.LIMITS`."""
    q0_deg = np.asarray(q0_deg, dtype=float)
    if q0_deg.shape != (lynxmotion.N_JOINTS,):
        raise ValueError(f"q0_deg must have shape (5,), got shape {q0_deg.shape}")
    limits = np.round(np.degrees(lynxmotion.LIMITS)).astype(int)
    controls = []
    for i, ((lo, hi), value) in enumerate(zip(limits, q0_deg, strict=True)):
        if not lo <= value <= hi:
            raise ValueError(f"q0_deg[{i}] = {value} lies outside the range [{lo}, {hi}] deg")
        controls.append(
            Control(f"q{i + 1}", f"q{i + 1} [deg]", int(round(value)), int(lo), int(hi), step)
        )
    return controls


#: how far the static 3-D view reaches from the base axis [m]: the arm's full length
REACH = lynxmotion.A3 + lynxmotion.A4 + lynxmotion.D5


def arm_panel(q0_deg=(0, 90, -90, -45, 0)):
    """Joint sliders q1..q5 that redraw the AL5B with its frames and print the tool pose.

    Returns the :class:`Panel` to display: the sliders above the drawing. In the static
    page, dragging the drawing turns the view.
    """

    @plotting.style.for_phone
    def draw(**q_deg):
        q = np.radians([q_deg[f"q{i + 1}"] for i in range(lynxmotion.N_JOINTS)])
        p = lynxmotion.position(q)
        psi = np.degrees(lynxmotion.pitch(q))
        fig, _ = plotting.arm_figure(q, figsize=(5.0, 4.6))
        fig.suptitle(f"p = ({p[0]:.4f}, {p[1]:.4f}, {p[2]:.4f}) m,  pitch = {psi:.0f} deg")
        return fig

    return _panel(
        "arm",
        joint_controls(q0_deg),
        draw,
        "The AL5B arm at the chosen joint angles; drag to turn the view",
        reach=REACH,
    )


def ik_panel(target=(0.2, 0.0, 0.1), pitch_deg=-90):
    """Sliders for a target point (x, y, z) [m] and pitch [deg] that draw every IK solution.

    Solutions within the joint limits are drawn solid, the others dashed and pale; the
    commanded approach is an arrow at the target in every state. Where no solution is
    within the limits the picture says why (:func:`ik_figure`, from
    :func:`lib.lynxmotion.ik_explain`): out of reach, the wrist centres and the circle the
    links reach, with the pitches that would reach the point; else the joints whose limits
    exclude each solution; and the slider's pitches that reach it within the limits.
    Returns the :class:`Panel`.
    """
    controls = [
        Control("x", "x [m]", target[0], -0.3, 0.3, 0.005, digits=3),
        Control("y", "y [m]", target[1], -0.3, 0.3, 0.005, digits=3),
        Control("z", "z [m]", target[2], -0.1, 0.4, 0.005, digits=3),
        Control("pitch", "pitch [deg]", pitch_deg, -180, 180, 5),
    ]

    @plotting.style.for_phone
    def draw(x, y, z, pitch):
        return ik_figure([x, y, z], pitch, pitch_step=controls[3].step)

    return _panel(
        "ik",
        controls,
        draw,
        "Every inverse-kinematics solution for the target; drag to turn the view",
        reach=REACH,
        pitchGrid=[float(v) for v in pitch_grid(controls[3])],
    )


def pitch_grid(control):
    """The pitches [deg] a pitch slider offers, from ``lo`` to ``hi`` by ``step``."""
    n = int(round((control.hi - control.lo) / control.step))
    return control.lo + control.step * np.arange(n + 1)


def pitches_within_limits(position, pitches_deg):
    """The pitches of ``pitches_deg`` [deg] at which ``position`` [m] has an IK solution
    within the joint limits, as runs of consecutive grid values ``[(first, last), ...]``."""
    pitches_deg = np.asarray(pitches_deg, dtype=float)
    found = lynxmotion.ik_batch(
        np.broadcast_to(np.asarray(position, dtype=float), (len(pitches_deg), 3)),
        np.radians(pitches_deg),
    ).inside.any(axis=1)
    runs, k = [], 0
    while k < len(found):
        if found[k]:
            j = k
            while j + 1 < len(found) and found[j + 1]:
                j += 1
            runs.append((float(pitches_deg[k]), float(pitches_deg[j])))
            k = j + 1
        else:
            k += 1
    return runs


def format_arcs(arcs):
    """Arcs of pitch (m, 2) [rad] as text in whole degrees: ``"-120 to 30 deg"``, arcs
    through 180 deg written with their end turned back (``"150 to -150 deg via 180"``).

    ``arcs`` are as :func:`lib.lynxmotion.merge_arcs` returns them: ``start`` in [-pi, pi],
    each arc running forward by at most a whole turn; anything else raises ``ValueError``
    (a NaN or inf too).

    >>> format_arcs(np.radians([[-120.0, 30.0]]))
    '-120 to 30 deg'
    """
    arcs = finite_array(arcs, "arcs", last=2)
    if arcs.ndim != 2:
        raise ValueError(f"arcs must have shape (k, 2), got shape {arcs.shape}")
    length = arcs[:, 1] - arcs[:, 0]
    if np.any(length < 0) or np.any(length > 2 * np.pi + 1e-9):
        raise ValueError(
            "arcs must each run forward by at most a whole turn (0 <= end - start <= 2 pi)"
        )
    if np.any(np.abs(arcs[:, 0]) > np.pi + 1e-9):
        raise ValueError("arcs must start within [-pi, pi] (as merge_arcs gives them)")
    if len(arcs) == 1 and arcs[0, 1] - arcs[0, 0] >= 2 * np.pi - 1e-12:
        return "every pitch"
    parts = []
    for s, e in np.degrees(arcs):
        if e > 180:
            parts.append(f"{s:.0f} to {e - 360:.0f} deg via 180")
        else:
            parts.append(f"{s:.0f} to {e:.0f} deg")
    return "; ".join(parts) if parts else "no pitch"


def ik_explanation_lines(explained):
    """The explanation of :func:`lib.lynxmotion.ik_explain` in short lines of text (degrees
    and metres), for the IK panel's figure: nothing when a solution is within the limits."""
    deg = np.degrees
    if explained.reason == lynxmotion.IKReason.REACH:
        far = " and ".join(
            f"{d:.3f} m ({name})"
            for d, name in zip(explained.wrist_distance, lynxmotion.FAMILIES, strict=True)
        )
        lo, hi = explained.reach
        span = f"{hi:.3f} m" if lo == 0 else f"{lo:.3f} to {hi:.3f} m"
        out = [
            f"out of reach: wrist centre {far} from the shoulder;",
            f"the links reach {span}",
        ]
        if np.isnan(explained.nearest_pitch):
            out.append("no pitch reaches this point")
        else:
            out.append(
                f"nearest pitch that reaches it: {deg(explained.nearest_pitch):.0f} deg"
                f" (of {format_arcs(explained.arcs)})"
            )
        return out
    if explained.reason == lynxmotion.IKReason.LIMITS:
        limits = explained.limits
        out = ["every solution breaks a joint limit:"]
        for branch, q, bad in zip(explained.branches, explained.q, explained.outside, strict=True):
            joints = ", ".join(
                f"q{j + 1} = {deg(q[j]):.0f} deg (range {deg(limits[j, 0]):.0f}"
                f" to {deg(limits[j, 1]):.0f})"
                for j in np.flatnonzero(bad)
            )
            out.append(f"{branch}: {joints}")
        return out
    return []


def ik_lines(explained, runs):
    """The lines the IK panel writes on its picture: the explanation
    (:func:`ik_explanation_lines`) and, when no solution is within the joint limits, the
    slider's pitches that have one (``runs``, from :func:`pitches_within_limits`).
    """
    lines = ik_explanation_lines(explained)
    if explained.reason != "reached":
        where = "; ".join(f"{a:.0f}" if a == b else f"{a:.0f} to {b:.0f}" for a, b in runs)
        lines.append(
            f"within the joint limits at pitch {where} deg"
            if runs
            else "no pitch of the slider reaches it within the joint limits"
        )
    return lines


def _arm_plane(position):
    """The horizontal unit vector of the arm's plane through ``position`` (q1 = 0 on the axis)."""
    rho = np.hypot(position[0], position[1])
    q1 = np.arctan2(position[1], position[0]) if rho > lynxmotion.AXIS_TOL else 0.0
    return np.array([np.cos(q1), np.sin(q1), 0.0])


@plotting.style.for_phone
def ik_figure(position, pitch_deg, *, pitch_step=5, figsize=(5.0, 4.6)):
    """The IK panel's picture: every solution (dashed and pale outside the joint limits),
    the target with its commanded approach (an arrow of length d5 from the facing family's
    wrist centre to the target), and where no solution is within the limits, why: the
    wrist centres and the circle the links reach in the arm's plane, or the joints whose
    limits exclude each solution, and the pitches that would reach the target. Returns the
    figure. (A drawing helper of the panel; it may move to lib.plotting.)"""
    position = np.asarray(position, dtype=float)
    explained = lynxmotion.ik_explain(position, np.radians(pitch_deg))
    q, labels = explained.q, list(explained.branches)
    inside = ~explained.outside.any(axis=1)
    if len(q):
        title = f"{len(q)} solution(s), {inside.sum()} within the joint limits"
    else:
        title = "out of reach: no solution"
    if len(q):
        fig, ax = plotting.configurations_figure(
            q, labels, faded=~inside, label_at="legend", figsize=figsize, title=title
        )
    else:  # configurations_figure wants at least one configuration
        fig = plt.figure(figsize=figsize)
        ax = plotting.setup_arm_axes(fig.add_subplot(projection="3d"))
        ax.set_title(title)
    ax.scatter(*position, color="tab:red", marker="x", s=60)
    # the pitch is measured in each family's own facing: facing the target (dark) and
    # reaching back over the base (pale) approach it from mirrored sides
    for wrist, alpha in zip(explained.wrist, (1.0, 0.4), strict=True):
        ax.quiver(
            *wrist,
            *(position - wrist),
            color="#b00000",
            arrow_length_ratio=0.3,
            lw=1.5,
            alpha=alpha,
            gid="approach",
        )
    if explained.reason == "reach":
        along = _arm_plane(position)
        t = np.linspace(0, 2 * np.pi, 181)[:, None]
        shoulder = np.array([0.0, 0.0, lynxmotion.D1])
        for radius in sorted(set(explained.reach) - {0.0}):
            ring = shoulder + radius * (np.cos(t) * along + np.sin(t) * [0.0, 0.0, 1.0])
            ax.plot(*ring.T, color="#b00000", ls=":", lw=1)
        for k, (marker, face) in enumerate((("o", "#b00000"), ("o", "white"))):
            ax.plot(*np.stack([shoulder, explained.wrist[k]]).T, color="#b00000", ls="--", lw=0.8)
            ax.scatter(*explained.wrist[k], marker=marker, s=25, color=face, edgecolors="#b00000")
    grid = np.arange(-180, 180 + pitch_step / 2, pitch_step)
    runs = pitches_within_limits(position, grid) if explained.reason != "reached" else []
    explain(fig, ik_lines(explained, runs))
    return fig


def blend_panel(distance=0.0707, u=0.1, r=3.0):
    """Sliders for the cruise speed ``u`` [m/s] and the ratio ``r = t2 / t1`` that redraw the
    blend profile s(t), its speed and acceleration for one segment of ``distance`` [m].

    Returns the :class:`Panel` to display.
    """
    controls = [
        Control("u", "u [m/s]", u, 0.02, 0.3, 0.01, digits=2),
        Control("r", "r = t2/t1", r, 1.0, 10.0, 0.5, digits=1),
    ]

    @plotting.style.for_phone
    def draw(u, r):
        prof = trajectory.blend_profile(distance, u, r)
        fig, _ = plotting.profiles_figure(
            prof.t,
            prof.q,
            prof.qd,
            prof.qdd,
            units="m",
            title=f"one segment of {distance:.4f} m: T = {prof.t[-1]:.2f} s",
            # made at its size, so that its text is sized for it (lib.plotting.style)
            figsize=(7.0, 6.5),
        )
        return fig

    return _panel(
        "blend",
        controls,
        draw,
        "Path length, speed and acceleration of one blended straight segment",
        distance=float(distance),
        speedMax=controls[0].hi,
    )


def parallel_lines(robot, pose):
    """Why a pose of the 3-RRR is out of reach, one line per leg that cannot reach it: its
    platform joint's distance from its base joint against the leg's span ``[|S - L|, S + L]``
    (lib.parallel's reach condition); and that the working mode then changes nothing."""
    reach = robot.legs_reach(pose)
    e = np.hypot(*(robot.platform(pose) - robot.base).T)
    lines = [
        f"leg {parallel.LEGS[i]}: platform joint {e[i]:.0f} mm from its base joint;"
        f" the leg reaches {abs(robot.S[i] - robot.L):.0f} to {robot.S[i] + robot.L:.0f} mm"
        for i in np.flatnonzero(~reach)
    ]
    return (
        lines + ["(the working mode chooses among solutions: here there are none)"] if lines else []
    )


def parallel_panel(robot=None, pose0=(250, 145, 0), mode="+++"):
    """Sliders x, y [mm], alpha [deg] and a working-mode menu that redraw the planar 3-RRR.

    A pose out of reach draws the base and the platform's joints, and for each leg that
    cannot reach, the ring its base joint reaches and why (:func:`parallel_lines`).
    Returns the :class:`Panel` to display.
    """
    robot = robot or parallel.Planar3RRR()
    x0, y0, alpha0 = point(pose0, "pose0")
    choice(mode, "mode", tuple(parallel.mode_label(m) for m in parallel.MODES))
    if not robot.reachable([x0, y0, np.radians(alpha0)]):
        raise ValueError(f"pose0 = {pose0} is out of reach of the robot")
    top = int(np.ceil(robot.R * np.sqrt(3) / 2))
    controls = [
        Control("x", "x [mm]", int(pose0[0]), 0, int(np.ceil(robot.R))),
        Control("y", "y [mm]", int(pose0[1]), 0, top),
        Control("alpha", "alpha [deg]", int(pose0[2]), -90, 90),
        Control(
            "mode",
            "mode",
            mode,
            kind=ControlKind.SELECT,
            options=tuple(parallel.mode_label(m) for m in parallel.MODES),
        ),
    ]

    @plotting.style.for_phone
    def draw(x, y, alpha, mode):
        fig, ax = plt.subplots(figsize=(5.0, 4.6))
        pose = (float(x), float(y), np.radians(alpha))
        reach = robot.legs_reach(pose)
        if not reach.all():
            base = np.vstack([robot.base, robot.base[:1]])
            ax.plot(*base.T, color="0.3", ls="--")
            ax.plot(x, y, "rx", ms=10)
            joints = robot.platform(pose)
            ax.plot(*np.vstack([joints, joints[:1]]).T, color="0.5", ls=":", marker="o", ms=3)
            t = np.linspace(0, 2 * np.pi, 181)
            for i in np.flatnonzero(~reach):
                for radius in {abs(robot.S[i] - robot.L), robot.S[i] + robot.L} - {0.0}:
                    ax.plot(
                        *(robot.base[i][:, None] + radius * np.stack([np.cos(t), np.sin(t)])),
                        color="#b00000",
                        ls=":",
                        lw=1,
                    )
                ax.plot(*np.stack([robot.base[i], joints[i]]).T, color="#b00000", ls="--", lw=0.8)
                ax.plot(*joints[i], "o", color="#b00000", ms=5)
            missing = ", ".join(parallel.LEGS[i] for i in np.flatnonzero(~reach))
            ax.set(aspect="equal", title=f"out of reach of leg(s) {missing}")
            explain(fig, parallel_lines(robot, pose))
        else:
            plotting.draw_parallel(ax, robot, pose, mode)
            angles = np.degrees(robot.ik(pose, mode=mode).theta)
            ax.set_title("theta = (" + ", ".join(f"{a:.1f}" for a in angles) + ") deg")
        return fig

    margin = robot.L
    extent = (-margin, robot.R + margin, -margin, top + margin)
    return _panel(
        "parallel",
        controls,
        draw,
        "The planar 3-RRR robot at the chosen pose and working mode",
        robot=robot,
        extent=[float(v) for v in extent],
    )


def scene_panel(controls, scene, title, extent):
    """A static panel whose drawings are computed at build time for every combination of the
    ``controls`` (``select`` or ``choice`` kinds), for a computation too heavy for the page.

    ``scene(**values)`` returns ``(layers, readout)``: ``layers`` a list of layers, each a
    list of shapes ``{"kind": "polygon" | "line" | "points", "points": [[x, y], ...],
    "fill", "stroke", "width", "dash", "size"}`` in the units of ``extent`` = (x_min, x_max,
    y_min, y_max); ``readout`` the HTML read out beside the drawing. ``scene`` may return a
    third item, lines of text the drawing writes at its foot (its title, or why a control
    changes nothing in that state). A layer that several states share (a world's obstacles)
    is stored once. ``extent`` may also be a function of the controls' values that returns a
    state's own extent (the front end then fits each drawing to its own). Returns the HTML
    of the panel.
    """
    for c in controls:
        if c.kind not in (ControlKind.SELECT, ControlKind.CHOICE):
            raise ValueError(f"control {c.name!r} must be a select or a choice, got {c.kind!r}")
    layers, index, scenes = [], {}, {}
    for combo in itertools.product(*(c.options for c in controls)):
        found, readout, *lines = scene(**dict(zip((c.name for c in controls), combo, strict=True)))
        ids = []
        for layer in found:
            key = json.dumps(layer, sort_keys=True)
            if key not in index:
                index[key] = len(layers)
                layers.append(layer)
            ids.append(index[key])
        key = "|".join(str(v) for v in combo)
        scenes[key] = {"layers": ids, "readout": readout}
        if lines and lines[0]:
            scenes[key]["lines"] = list(lines[0])
        if callable(extent):
            own = extent(**dict(zip((c.name for c in controls), combo, strict=True)))
            scenes[key]["extent"] = [float(v) for v in own]
    whole = [float(v) for v in extent] if not callable(extent) else None
    return static_panel("scenes", controls, title, layers=layers, scenes=scenes, extent=whole)


#: the sensing ranges of the panel: the registry's (``bug.SENSING_RANGES``), as menu labels
RANGES = tuple(f"{r:g}" for r in bug.SENSING_RANGES)
#: the steps the static page holds a run for (the live panel's slider is continuous)
STATIC_STEPS = ("0.02", "0.05", "0.1")
_TANGENT_NAMES = {bug.tb_name(r) for r in bug.SENSING_RANGES}
#: the planner menu: Tangent Bug (its range chosen apart) and the registry's other planners
PLANNER_MENU = ("Tangent Bug", *(name for name in bug.PLANNERS if name not in _TANGENT_NAMES))


def _run(world, planner, sensor_range, step):
    scene = bug.WORLDS[world]()
    name = bug.tb_name(float(sensor_range)) if planner == "Tangent Bug" else planner
    return scene, bug.run_planners(scene, [name], step=float(step))[name]


def _title(planner, result):
    return f"{planner}: {result.status}, length {result.length:.2f} in {result.steps} steps"


def _hex(colour):
    return mcolors.to_hex(colour)


#: a path's points in the static planner panel: to DIGITS decimals, and without the points
#: that lie within THIN of the line through their neighbours (a straight run keeps its two
#: ends). The panel draws a world of about 12 units on 440 pixels, 0.03 units a pixel, so
#: neither shows, and two runs that differ anywhere by more than the page's 0.005 px still
#: draw apart; the page carries a few times fewer points than it did.
DIGITS, THIN = 4, 1e-4


def _thin(points):
    if len(points) > 2:
        points = shapely.LineString(points).simplify(THIN, preserve_topology=False).coords
    return np.round(np.asarray(points), DIGITS).tolist()


def _bug_scene(scene, result, safety=0.1):
    """The layers of one run for :func:`scene_panel`: the world (shared by every run on it)
    and the path, one polyline per stretch of one mode, with the mode switches."""
    world = [
        {
            "kind": "polygon",
            "points": np.asarray(v).tolist(),
            "fill": _hex(plotting.OBSTACLE_COLOUR),
            "stroke": "#4d4d4d",
            "width": 0.8,
        }
        for v in scene.obstacles
    ]
    world += [
        {"kind": "line", "points": ring.tolist(), "stroke": "#595959", "width": 0.6, "dash": "2 2"}
        for ring in bug.safety_rings(scene.obstacles, safety)
    ]
    world += [
        {
            "kind": "line",
            "points": [list(scene.start), list(scene.goal)],
            "stroke": "#808080",
            "dash": "5 4",
        },
        {"kind": "points", "points": [list(scene.start)], "fill": _hex("tab:green"), "size": 5},
        {"kind": "points", "points": [list(scene.goal)], "fill": _hex("tab:red"), "size": 6},
    ]
    path = np.asarray(result.path)
    modes = list(result.modes)
    stretches, lo = [], 0
    for k in range(1, len(modes) + 1):
        if k == len(modes) or modes[k] != modes[lo]:
            stretches.append(
                {
                    "kind": "line",
                    "points": _thin(path[lo : k + 1]),
                    "stroke": _hex(plotting.MODE_COLOURS[modes[lo]]),
                    "width": 2,
                }
            )
            lo = k
    if len(result.switches):
        stretches.append(
            {
                "kind": "points",
                "points": np.round(path[result.switches], DIGITS).tolist(),
                "fill": "#000000",
                "size": 2.5,
            }
        )
    return [world, stretches]


def _bug_notes(planner, sensor_range, scene, result):
    """What the bug panel writes on its picture about the controls that may change nothing:
    the range R (its circle about the start for Tangent Bug; Bug1 and Bug2 do not use it),
    and, when the straight segment to the goal is free, that every planner takes it."""
    radius = float(sensor_range)
    if planner != "Tangent Bug":
        notes = [f"{planner} senses by touch: the range R changes nothing"]
    elif radius == 0:
        notes = ["range R = 0: Tangent Bug senses by touch"]
    elif np.isfinite(radius):
        notes = [f"dotted: the sensing range R = {sensor_range} about the start"]
    else:
        notes = ["range R = inf: the sensor sees every obstacle in its line of sight"]
    straight = np.linalg.norm(np.subtract(scene.goal, scene.start))
    if result.status == "reached" and abs(result.length - straight) <= 1e-9 * max(straight, 1):
        notes.append("the segment to the goal is free: every planner takes it")
    return notes


#: the live planner panel's figure [in]: the column's width (lib.plotting.style.COLUMN_PX),
#: the room left and right of the world (the tick labels; the legend), below and above it
#: (the tick labels; the title), and the least and most height of the world's axes
LIVE_BUG_WIDTH, LIVE_BUG_SIDES, LIVE_BUG_ENDS = 6.7, (0.6, 2.9), (0.36, 0.45)
LIVE_BUG_MIN_HEIGHT, LIVE_BUG_MAX_HEIGHT = 1.6, 4.0
#: room about a world's obstacles, start and goal in the static planner panel [world units]
MARGIN = 0.6


def world_extent(scene, margin=MARGIN):
    """The static planner panel's extent for the world ``scene``: its start, goal and
    obstacles with ``margin`` about them, and the whole of the largest finite sensing circle
    of :data:`lib.bug.registry.SENSING_RANGES` about the start (with a tenth of the margin), so that
    every state of the world is drawn whole and at one scale."""
    points = np.vstack([scene.start, scene.goal, *scene.obstacles])
    lo, hi = points.min(axis=0) - margin, points.max(axis=0) + margin
    finite = [r for r in bug.SENSING_RANGES if np.isfinite(r)]
    reach = max(finite, default=0.0) + 0.1 * margin
    lo = np.minimum(lo, np.asarray(scene.start) - reach)
    hi = np.maximum(hi, np.asarray(scene.start) + reach)
    return (lo[0], hi[0], lo[1], hi[1])


def bug_panel(world="report", sensor_range="1", step=0.05, planner="Tangent Bug"):
    """Menus for the world and the planner and sliders for the sensing range and the step;
    every change re-runs the planner and redraws its path, coloured by mode.

    The static form holds a run for every world, planner, range of :data:`RANGES` and step
    of :data:`STATIC_STEPS`, computed when the panel is built. Returns the :class:`Panel`.
    """
    if world not in bug.WORLDS:
        raise ValueError(f"world must be one of {sorted(bug.WORLDS)}, got {world!r}")
    if sensor_range not in RANGES:
        raise ValueError(f"sensor_range must be one of {RANGES}, got {sensor_range!r}")
    if planner not in PLANNER_MENU:
        raise ValueError(f"planner must be one of {PLANNER_MENU}, got {planner!r}")
    menus = [
        Control("world", "world", world, kind=ControlKind.SELECT, options=tuple(bug.WORLDS)),
        Control("planner", "planner", planner, kind=ControlKind.SELECT, options=PLANNER_MENU),
    ]
    live = menus + [
        Control("sensor_range", "range R", sensor_range, kind=ControlKind.CHOICE, options=RANGES),
        # the planners need a step of at most the safety distance (0.1) the panel draws
        Control("step", "step", step, 0.02, 0.1, 0.01, digits=2),
    ]
    near = min(STATIC_STEPS, key=lambda s: abs(float(s) - step))
    static = menus + [
        live[2],
        Control("step", "step", near, kind=ControlKind.CHOICE, options=STATIC_STEPS),
    ]

    @plotting.style.for_phone
    def draw(world, planner, sensor_range, step):
        scene, result = _run(world, planner, sensor_range, step)
        # the column's width: the world on the left, at the static panel's extent (the
        # sensing circle of every range whole) and as high as its aspect asks, and its
        # legend in the room on the right
        x0, x1, y0, y1 = world_extent(scene)
        width, (left, right), (below, above) = LIVE_BUG_WIDTH, LIVE_BUG_SIDES, LIVE_BUG_ENDS
        high = min((width - left - right) * (y1 - y0) / (x1 - x0), LIVE_BUG_MAX_HEIGHT)
        high = max(high, LIVE_BUG_MIN_HEIGHT)
        fig, ax = plt.subplots(figsize=(width, high + below + above))
        fig.subplots_adjust(
            left=left / width,
            right=1 - right / width,
            bottom=below / (high + below + above),
            top=1 - above / (high + below + above),
        )
        plotting.draw_world(ax, scene, safety=0.1)
        ax.set(xlim=(x0, x1), ylim=(y0, y1))
        ax.set_anchor("W")
        plotting.draw_path(ax, result)
        plotting.mode_legend(ax, loc="beside")
        ax.set_title(_title(planner, result))
        if planner == "Tangent Bug" and 0 < float(sensor_range) < np.inf:
            t = np.linspace(0, 2 * np.pi, 121)
            ax.plot(
                *(
                    np.asarray(scene.start)[:, None]
                    + float(sensor_range) * np.stack([np.cos(t), np.sin(t)])
                ),
                color="#1f77b4",
                ls=":",
                lw=1,
            )
        explain(fig, _bug_notes(planner, sensor_range, scene, result))
        return fig

    runs = {}

    def scene(world, planner, sensor_range, step):
        if planner != "Tangent Bug":
            sensor_range = "inf"  # Bug1 and Bug2 sense by touch: the range changes nothing
        key = (world, planner, sensor_range, step)
        if key not in runs:
            runs[key] = _run(*key)
        found, result = runs[key]
        layers = _bug_scene(found, result)
        if planner == "Tangent Bug" and 0 < float(sensor_range) < np.inf:
            t = np.linspace(0, 2 * np.pi, 61)
            ring = np.asarray(found.start)[None, :] + float(sensor_range) * np.stack(
                [np.cos(t), np.sin(t)], axis=1
            )
            layers.append(
                [
                    {
                        "kind": "line",
                        "points": np.round(ring, 4).tolist(),
                        "stroke": "#1f77b4",
                        "dash": "2 3",
                    }
                ]
            )
        title = _title(planner, result)
        return (
            layers,
            html.escape(title),
            [title, *_bug_notes(planner, sensor_range, found, result)],
        )

    static_html = scene_panel(
        static,
        scene,
        "The planner's path in the chosen world",
        lambda world, **_: world_extent(bug.WORLDS[world]()),
    )
    return _live(live, draw, static_html)
