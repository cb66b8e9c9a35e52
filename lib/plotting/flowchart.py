"""Flowcharts of algorithms, drawn top-down on an axis, and the Tangent Bug's own."""

import textwrap

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import FancyBboxPatch, Polygon

from lib.plotting.style import DPI, TEXT_PX, phone_width

FLOW_KINDS = ("terminal", "step", "decision")

# the boxes fit their text when one data unit is this many inches per point of the font size
# (0.62 in at 8.5 pt)
INCHES_PER_UNIT_PT = 0.62 / 8.5


# the layout in data units, at 0.12 units a character of the font: a line's height, the gap
# between nodes, the gap from a decision to its exit box, the first loop lane's distance from
# the boxes, the distance between lanes and the margin beyond the outermost
CHAR, LINE, GAP, EXIT_GAP, LANE, LANE_STEP, MARGIN = 0.12, 0.23, 0.42, 0.55, 0.32, 0.2, 0.12
POINT = 0.36  # how far a decision's pointed ends reach beyond its text, either side


def _wrapped(text, chars):
    """``text`` in lines of ``chars`` characters at most, a word longer than that kept whole."""
    return textwrap.fill(text, chars, break_long_words=False)


def _lines(text, chars):
    return _wrapped(text, chars).count("\n") + 1


def _longest_word(text):
    return max((len(w) for w in text.split()), default=0)


def _layout(steps, wrap, exit_wrap):
    """Where :func:`flowchart` puts the nodes of ``steps`` (checked) in data units."""
    if wrap < 12 or exit_wrap < 6:
        raise ValueError(
            f"wrap must be 12 or more and exit_wrap 6 or more, got {wrap!r} and {exit_wrap!r}"
        )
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
    width, exit_width = CHAR * wrap, CHAR * exit_wrap + 0.12
    between = wrap - int(np.ceil(2 * POINT / CHAR))  # a decision's characters a line
    chars = [between if s.get("kind") == "decision" else wrap for s in steps]
    heights = np.array(
        [0.3 + LINE * _lines(step["text"], c) for step, c in zip(steps, chars, strict=True)]
    )
    tops = -np.concatenate([[0.0], np.cumsum(heights + GAP)[:-1]])
    exits = [
        0.3 + LINE * _lines(s["no"], exit_wrap) if isinstance(s.get("no"), str) else None
        for s in steps
    ]
    lanes = sum(s.get("kind") == "decision" and not isinstance(s["no"], str) for s in steps)
    left = LANE + LANE_STEP * (lanes - 1) + MARGIN if lanes else MARGIN
    right = EXIT_GAP + exit_width + MARGIN if any(e is not None for e in exits) else MARGIN
    return {
        "width": width,
        "exit_width": exit_width,
        "chars": chars,
        "heights": heights,
        "tops": tops,
        "centres": tops - heights / 2,
        "exits": exits,
        "xlim": (-width / 2 - left, width / 2 + right),
        "ylim": (tops[-1] - heights[-1] - 0.1, 0.1),
    }


def flowchart(ax, steps, *, wrap=50, fontsize=8.5, exit_wrap=None):
    """Draw a top-down flowchart of ``steps`` on ``ax``; return its artists.

    Each step is a dict with ``"text"`` and an optional ``"kind"``: ``"terminal"`` (rounded
    box), ``"step"`` (box, the default) or ``"decision"`` (a diamond flattened to a hexagon,
    pointed at its two branches, so that it holds its text in about a box's height). The flow
    runs from each node to the next; a decision's next node is its "yes" branch, and its
    ``"no"`` entry is either a string, the text of an exit box drawn to the right, or the
    index of an earlier step, to which a loop is drawn on the left, each loop in a lane of its
    own. A box is as wide as ``wrap`` characters, a decision's text is wrapped to fit between
    its points, and an exit box's at ``exit_wrap`` (by default about half of ``wrap``).
    Returns a dict with ``"nodes"`` (one patch per step, in order), ``"texts"`` and
    ``"arrows"``. Raises ``ValueError`` for an unknown kind, a decision without ``"no"``, a
    loop that does not go back, or a ``wrap`` under 12 (``exit_wrap`` under 6) characters.
    """
    exit_wrap = wrap * 26 // 50 if exit_wrap is None else exit_wrap
    layout = _layout(steps, wrap, exit_wrap)
    width, exit_width, tops = layout["width"], layout["exit_width"], layout["tops"]
    artists = {"nodes": [], "texts": [], "arrows": []}

    def text(x, y, label, chars=wrap, **kw):
        t = ax.text(x, y, _wrapped(label, chars), ha="center", va="center", fontsize=fontsize, **kw)
        artists["texts"].append(t)

    def arrow(xy_from, xy_to):
        a = ax.annotate(
            "",
            xy=xy_to,
            xytext=xy_from,
            arrowprops={"arrowstyle": "-|>", "color": "0.2", "lw": 1.0},
        )
        artists["arrows"].append(a)

    loops = 0
    for k, step in enumerate(steps):
        kind, y, h = step.get("kind", "step"), layout["centres"][k], layout["heights"][k]
        if kind == "decision":
            flat = width / 2 - POINT
            patch = Polygon(
                [
                    (-width / 2, y),
                    (-flat, y + h / 2),
                    (flat, y + h / 2),
                    (width / 2, y),
                    (flat, y - h / 2),
                    (-flat, y - h / 2),
                ],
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
        text(0, y, step["text"], layout["chars"][k])
        if k + 1 < len(steps):
            arrow((0, y - h / 2), (0, tops[k + 1]))
            if kind == "decision":
                text(0.3, y - h / 2 - GAP / 2, "yes", color="0.3", style="italic")
        if kind != "decision":
            continue
        no = step["no"]
        if isinstance(no, str):
            exit_h, x_exit = layout["exits"][k], width / 2 + EXIT_GAP
            ax.add_patch(
                FancyBboxPatch(
                    (x_exit, y - exit_h / 2),
                    exit_width,
                    exit_h,
                    boxstyle="round,pad=0.02,rounding_size=0.2",
                    facecolor="#f9e0e0",
                    edgecolor="0.2",
                )
            )
            text(x_exit + exit_width / 2, y, no, exit_wrap)
            arrow((width / 2, y), (x_exit, y))
            text(width / 2 + EXIT_GAP / 2, y + 0.15, "no", color="0.3", style="italic")
        else:
            loops += 1  # each loop its own lane, so that lines never overlap
            ty = layout["centres"][int(no)]
            x_out = -width / 2 - LANE - LANE_STEP * (loops - 1)
            (polyline,) = ax.plot([-width / 2, x_out, x_out], [y, y, ty], color="0.2", lw=1.0)
            artists["arrows"].append(polyline)
            arrow((x_out, ty), (-width / 2, ty))
            # beside the decision's point, inside the innermost lane
            text(-width / 2 - LANE / 2, y + 0.15, "no", color="0.3", style="italic")
    ax.set(xlim=layout["xlim"], ylim=layout["ylim"])
    ax.set_aspect("equal")
    ax.axis("off")
    return artists


def _fitting_wraps(steps, widest):
    """The ``(wrap, exit_wrap)`` whose chart is at most ``widest`` data units wide and the
    least high, an exit box taller than its decision counting its excess too, no word broken
    over two lines; the widest boxes among equals, and the narrowest chart if none fits."""
    best, narrowest = None, None
    exits = [s["no"] for s in steps if isinstance(s.get("no"), str)]
    words = max(_longest_word(s["text"]) for s in steps)  # no word is broken
    exit_words = max([_longest_word(e) for e in exits], default=0)
    for wrap in range(50, 11, -1):
        between = wrap - int(np.ceil(2 * POINT / CHAR))
        if words > between and wrap < 50:
            break
        for exit_wrap in range(max(6, exit_words), wrap + 1) if exits else [wrap * 26 // 50]:
            layout = _layout(steps, wrap, exit_wrap)
            span = np.ptp(layout["xlim"])
            if narrowest is None or span < narrowest[0]:
                narrowest = (span, (wrap, exit_wrap))
            if span > widest:
                continue
            pairs = zip(layout["exits"], layout["heights"], strict=True)
            excess = sum(max(0.0, e - h) for e, h in pairs if e is not None)
            score = np.ptp(layout["ylim"]) + excess
            if best is None or score < best[0] - 1e-9:
                best = (score, (wrap, exit_wrap))
    return (best or narrowest)[1]


def flowchart_figure(steps, *, title=None, inches_per_unit=None, wrap=None, **kw):
    """A figure holding :func:`flowchart` of ``steps``, sized so that its text fits the boxes
    and reads on a phone as on the laptop; returns ``(fig, ax)``.

    The text is set at the style's ``TEXT_PX`` (:mod:`lib.plotting.style`) and the chart is
    made no wider than :func:`lib.plotting.style.phone_width`, so that a phone's column,
    which scales a wider image down, still shows its text at ``READ_ON_PHONE_PX`` or more;
    in the laptop's column it shows at its own size. By default the boxes' and the exit
    boxes' lines are as long as keep the chart that narrow and least high (``wrap`` sets the
    boxes' own), ``inches_per_unit`` follows from the font size, and the title is wrapped to
    the chart's width.
    """
    fig, ax = plt.subplots()
    fontsize = kw.pop("fontsize", TEXT_PX * 72 / DPI)
    ipu = inches_per_unit or INCHES_PER_UNIT_PT * fontsize
    # the trimmed image is the chart and 0.1 in of padding either side
    widest = (phone_width(fontsize * fig.dpi / 72) / fig.dpi - 0.2) / ipu
    if wrap is None and "exit_wrap" not in kw:
        wrap, kw["exit_wrap"] = _fitting_wraps(steps, widest)
    flowchart(ax, steps, wrap=wrap or 50, fontsize=fontsize, **kw)
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    title_in = 0.0
    if title:
        renderer = fig.canvas.get_renderer()
        fig.set_size_inches(ipu * (x1 - x0), ipu * (y1 - y0))
        for chars in range(len(title), 9, -1):  # the longest lines that fit the chart
            heading = fig.suptitle(textwrap.fill(title, chars), fontsize=1.2 * fontsize)
            if heading.get_window_extent(renderer).width <= fig.get_figwidth() * fig.dpi:
                break
        title_in = heading.get_window_extent(renderer).height / fig.dpi + 0.2
    fig.set_size_inches(ipu * (x1 - x0), ipu * (y1 - y0) + title_in)
    fig.subplots_adjust(left=0, right=1, bottom=0, top=1 - title_in / fig.get_size_inches()[1])
    if title:
        heading.set_y(1 - 0.1 / fig.get_size_inches()[1])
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
        "text": "boundary following: follow the obstacle's safety band, sensing; d_followed = "
        "least distance to the goal seen on it; d_reach = least distance to the goal of the "
        "followed ring's points in sight within R, and of T"
    },
    {"text": "short of the goal?", "kind": "decision", "no": "stop: the goal is reached"},
    {
        "text": "d_reach >= d_followed (nothing closer in view)? If not, leave: step straight "
        "for that point until nearer the goal than d_followed",
        "kind": "decision",
        "no": 3,
    },
    {"text": "once round the obstacle?", "kind": "decision", "no": 5},
    {"text": "stop: the goal is unreachable", "kind": "terminal"},
)
