"""Flowcharts of algorithms, drawn top-down on an axis, and the Tangent Bug's own."""

import textwrap

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import FancyBboxPatch, Polygon

from lib.plotting.style import COLUMN_PX, DPI, TEXT_PX

FLOW_KINDS = ("terminal", "step", "decision")

# the boxes fit their text when one data unit is this many inches per point of the font size
# (0.62 in at 8.5 pt)
INCHES_PER_UNIT_PT = 0.62 / 8.5


def flowchart(ax, steps, *, wrap=50, fontsize=8.5):
    """Draw a top-down flowchart of ``steps`` on ``ax``; return its artists.

    Each step is a dict with ``"text"`` and an optional ``"kind"``: ``"terminal"`` (rounded
    box), ``"step"`` (box, the default) or ``"decision"`` (diamond). The flow runs from each
    node to the next; a decision's next node is its "yes" branch, and its ``"no"`` entry is
    either a string, the text of an exit box drawn to the right, or the index of an earlier
    step, to which a loop is drawn on the left. Returns a dict with ``"nodes"`` (one patch per
    step, in order), ``"texts"`` and ``"arrows"``. Raises ``ValueError`` for an unknown kind,
    a decision without ``"no"`` or a loop that does not go back.
    """
    # a box is as wide as ``wrap`` characters, an exit box as half as many
    exit_wrap = wrap * 26 // 50
    width, line, gap, exit_width = 0.12 * wrap, 0.22, 0.42, 0.115 * exit_wrap
    artists = {"nodes": [], "texts": [], "arrows": []}

    def text(x, y, label, chars=wrap, **kw):
        t = ax.text(
            x, y, textwrap.fill(label, chars), ha="center", va="center", fontsize=fontsize, **kw
        )
        artists["texts"].append(t)

    def arrow(xy_from, xy_to):
        a = ax.annotate(
            "",
            xy=xy_to,
            xytext=xy_from,
            arrowprops={"arrowstyle": "-|>", "color": "0.2", "lw": 1.0},
        )
        artists["arrows"].append(a)

    for k, step in enumerate(steps):
        kind = step.get("kind", "step")
        if kind not in FLOW_KINDS:
            raise ValueError(f"steps[{k}]['kind'] must be one of {FLOW_KINDS}, got {kind!r}")
        if kind == "decision" and "no" not in step:
            raise ValueError(f"steps[{k}] is a decision and needs a 'no' branch")
        if kind == "decision" and not isinstance(step["no"], str):
            if not 0 <= int(step["no"]) < k:
                raise ValueError(
                    f"steps[{k}]['no'] must loop back to an earlier step, got {step['no']}"
                )
    chars = [wrap * 2 // 3 if s.get("kind") == "decision" else wrap for s in steps]
    heights = []
    for step, c in zip(steps, chars, strict=True):
        h = 0.3 + line * len(textwrap.wrap(step["text"], c))
        heights.append(h * 1.6 if step.get("kind") == "decision" else h)
    tops = -np.concatenate([[0.0], np.cumsum(np.array(heights) + gap)[:-1]])
    centres = tops - np.array(heights) / 2

    loops = 0
    for k, step in enumerate(steps):
        kind, y, h = step.get("kind", "step"), centres[k], heights[k]
        if kind == "decision":
            patch = Polygon(
                [(-width / 2, y), (0, y + h / 2), (width / 2, y), (0, y - h / 2)],
                closed=True,
                facecolor="#fdf1d6",
                edgecolor="0.2",
            )
        else:
            style = "round,pad=0.02,rounding_size=0.2" if kind == "terminal" else "square,pad=0.02"
            patch = FancyBboxPatch(
                (-width / 2, y - h / 2),
                width,
                h,
                boxstyle=style,
                facecolor="#e3eef9" if kind == "terminal" else "white",
                edgecolor="0.2",
            )
        ax.add_patch(patch)
        artists["nodes"].append(patch)
        text(0, y, step["text"], chars[k])
        if k + 1 < len(steps):
            arrow((0, y - h / 2), (0, tops[k + 1]))
            if kind == "decision":
                text(0.35, y - h / 2 - gap / 2, "yes", color="0.3", style="italic")
        if kind != "decision":
            continue
        no = step["no"]
        if isinstance(no, str):
            exit_h = 0.3 + line * len(textwrap.wrap(no, exit_wrap))
            ax.add_patch(
                FancyBboxPatch(
                    (width / 2 + 0.8, y - exit_h / 2),
                    exit_width,
                    exit_h,
                    boxstyle="round,pad=0.02,rounding_size=0.2",
                    facecolor="#f9e0e0",
                    edgecolor="0.2",
                )
            )
            text(width / 2 + 0.8 + exit_width / 2, y, no, exit_wrap)
            arrow((width / 2, y), (width / 2 + 0.8, y))
            text(width / 2 + 0.4, y + 0.15, "no", color="0.3", style="italic")
        else:
            loops += 1  # each loop its own lane, so that lines never overlap
            ty, x_out = centres[int(no)], -width / 2 - 0.35 - 0.3 * loops
            (polyline,) = ax.plot([-width / 2, x_out, x_out], [y, y, ty], color="0.2", lw=1.0)
            artists["arrows"].append(polyline)
            arrow((x_out, ty), (-width / 2, ty))
            text(x_out + 0.25, y + 0.15, "no", color="0.3", style="italic")
    exits = any(isinstance(s.get("no"), str) for s in steps)
    lanes = sum(s.get("kind") == "decision" and not isinstance(s["no"], str) for s in steps)
    ax.set(
        xlim=(-width / 2 - 0.5 - 0.3 * lanes, width / 2 + (0.9 + exit_width if exits else 0.3)),
        ylim=(tops[-1] - heights[-1] - 0.1, 0.1),
    )
    ax.set_aspect("equal")
    ax.axis("off")
    return artists


def flowchart_figure(steps, *, title=None, inches_per_unit=None, wrap=None, **kw):
    """A figure holding :func:`flowchart` of ``steps``, sized so that its text fits the boxes
    and shows at the style's smallest size (``TEXT_PX`` of :mod:`lib.plotting.style`) in the
    page's column; returns ``(fig, ax)``.

    By default the text is wrapped at the most characters a line (50 at most) for which the
    chart fits the column at that size, and ``inches_per_unit`` follows from the font size.
    """
    fig, ax = plt.subplots()
    fontsize = kw.pop("fontsize", TEXT_PX * 72 / DPI)
    ipu = inches_per_unit or INCHES_PER_UNIT_PT * fontsize
    widest = COLUMN_PX / DPI  # the chart fits the column at the figure's dpi
    for chars in [wrap] if wrap else range(50, 19, -2):
        ax.clear()
        flowchart(ax, steps, wrap=chars, fontsize=fontsize, **kw)
        if ipu * np.ptp(ax.get_xlim()) <= widest:
            break
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    fig.set_size_inches(ipu * (x1 - x0), ipu * (y1 - y0) + 0.5)
    fig.subplots_adjust(left=0, right=1, bottom=0, top=1 - 0.5 / fig.get_size_inches()[1])
    if title:
        fig.suptitle(title, fontsize=1.2 * fontsize)
    return fig, ax


#: The Tangent Bug algorithm as the book runs it (report Fig 3.2, corrected: the sensor keeps
#: the first hit along each ray, and the leaving rule is Choset et al.'s).
TANGENT_BUG_FLOW = (
    {"text": "start at q_start in motion to goal", "kind": "terminal"},
    {
        "text": "sense: rho_R(x, theta) along each ray, first hit only; the endpoints O_i of the "
        "intervals of continuity, on the obstacles grown by the safety distance"
    },
    {"text": "short of the goal?", "kind": "decision", "no": "stop: the goal is reached"},
    {
        "text": "motion to goal: step straight for the goal if that way is free, else for the O_i "
        "with the least d(x, O_i) + d(O_i, goal)"
    },
    {
        "text": "d(x, O_i) + d(O_i, goal) stopped decreasing, or blocked with no O_i in view?",
        "kind": "decision",
        "no": 1,
    },
    {
        "text": "boundary following: follow the obstacle's safety band; d_followed = least "
        "distance to the goal seen on it; d_reach = least distance to the goal of what "
        "is in view"
    },
    {"text": "d_reach >= d_followed (nothing closer in view)?", "kind": "decision", "no": 3},
    {"text": "once round the obstacle?", "kind": "decision", "no": 5},
    {"text": "stop: the goal is unreachable", "kind": "terminal"},
)
