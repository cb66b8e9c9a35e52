"""Drawing the bug worlds: obstacles, start, goal and m-line, range scans, planners' paths
coloured by mode with their switches, the shortest safe path, grids of runs, and the animation
of a run."""

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection

from lib import bug
from lib.plotting.player import Animation

MODE_COLOURS = {bug.MOTION_TO_GOAL: "tab:blue", bug.BOUNDARY_FOLLOWING: "tab:orange"}
CAUSE_MARKERS = {
    bug.LOCAL_MINIMUM: "v",
    bug.BLOCKED: "s",
    bug.LEAVE_CONDITION: "o",
    bug.LOOP_CLOSED: "D",
}
OBSTACLE_COLOUR = "0.6"
SHORTEST_COLOUR = "tab:green"
LEGEND_PAD = 0.08  # the constrained layout's padding about a legend outside the panels [in]


def draw_world(ax, world, *, safety=None, mline=True, margin=0.6):
    """The obstacles (grey), start (green circle), goal (red star) and the m-line (dashed).

    With ``safety`` the boundary of the grown obstacles is drawn as a thin dotted line.

    Returns
    -------
    dict
        ``"obstacles"`` (list of Polygon patches), ``"rings"`` (list of Line2D), ``"mline"``
        (Line2D or None), ``"start"``, ``"goal"`` (Line2D).
    """
    out = {"obstacles": [], "rings": [], "mline": None}
    for vertices in world.obstacles:
        out["obstacles"] += ax.fill(
            *np.asarray(vertices).T, facecolor=OBSTACLE_COLOUR, edgecolor="0.3", lw=0.8
        )
    if safety:
        for ring in bug.safety_rings(world.obstacles, safety):
            out["rings"] += ax.plot(*ring.T, color="0.35", lw=0.6, ls=":")
    if mline:
        (out["mline"],) = ax.plot(
            *np.stack([world.start, world.goal]).T, color="0.5", lw=0.8, ls="--"
        )
    (out["start"],) = ax.plot(*world.start, "o", color="tab:green", ms=7, zorder=6)
    (out["goal"],) = ax.plot(*world.goal, "*", color="tab:red", ms=12, zorder=6)
    points = np.vstack([world.start, world.goal, *world.obstacles])
    lo, hi = points.min(axis=0) - margin, points.max(axis=0) + margin
    ax.set(aspect="equal", xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]))
    return out


def _scan_geometry(x, angles, ranges, sensor_range, every):
    x = np.asarray(x, dtype=float)
    directions = np.column_stack([np.cos(angles), np.sin(angles)])
    hit = np.isfinite(ranges)
    reach = np.where(hit, ranges, sensor_range if np.isfinite(sensor_range) else 0.0)
    ends = x + reach[:, None] * directions
    rays = np.stack([np.broadcast_to(x, ends.shape), ends], axis=1)[::every]
    t = np.linspace(0, 2 * np.pi, 120)
    radius = sensor_range if np.isfinite(sensor_range) else 0.0
    circle = x + radius * np.column_stack([np.cos(t), np.sin(t)])
    return x, rays, ends[hit], circle


def draw_scan(
    ax, x, angles, ranges, *, sensor_range=np.inf, endpoints=None, every=1, colour="tab:cyan"
):
    """One scan from ``x``: rays to their hits (and to the range circle where they see
    nothing), the hits, the endpoints O_i of the intervals (diamonds) and the range circle.

    Returns
    -------
    dict
        ``"rays"`` (LineCollection), ``"hits"``, ``"circle"``, ``"endpoints"``, ``"robot"``
        (Line2D); pass it to :func:`update_scan` to move the scan.
    """
    x, rays, hits, circle = _scan_geometry(x, angles, ranges, sensor_range, every)
    out = {
        "rays": ax.add_collection(LineCollection(rays, colors=colour, linewidths=0.4, alpha=0.5))
    }
    (out["hits"],) = ax.plot(*hits.T, ".", color="tab:purple", ms=2.5)
    (out["circle"],) = ax.plot(*circle.T, color=colour, lw=0.8)
    ends = np.zeros((0, 2)) if endpoints is None else np.asarray(endpoints).reshape(-1, 2)
    (out["endpoints"],) = ax.plot(*ends.T, "D", color="k", mfc="yellow", ms=6, zorder=7)
    (out["robot"],) = ax.plot(*x, "o", color="k", ms=5, zorder=7)
    out["every"] = every
    return out


def update_scan(artists, x, angles, ranges, *, sensor_range=np.inf, endpoints=None):
    """Move a scan drawn by :func:`draw_scan` to a new position and scan, in place."""
    x, rays, hits, circle = _scan_geometry(x, angles, ranges, sensor_range, artists["every"])
    artists["rays"].set_segments(rays)
    artists["hits"].set_data(*hits.T)
    artists["circle"].set_data(*circle.T)
    ends = np.zeros((0, 2)) if endpoints is None else np.asarray(endpoints).reshape(-1, 2)
    artists["endpoints"].set_data(*ends.T)
    artists["robot"].set_data([x[0]], [x[1]])


def draw_path(ax, result, *, lw=1.8, switches=True, label=None):
    """A planner's path, each segment coloured by its mode; with ``switches`` each mode
    switch is marked in black, its marker telling the cause (``CAUSE_MARKERS``).

    Returns
    -------
    dict
        ``"segments"`` (LineCollection), ``"switches"`` (cause -> Line2D of hollow markers)
        and ``"all switches"`` (Line2D of black dots, when there are switches).
    """
    segments = np.stack([result.path[:-1], result.path[1:]], axis=1)
    colours = [MODE_COLOURS[m] for m in result.modes]
    out = {
        "segments": ax.add_collection(
            LineCollection(segments, colors=colours, linewidths=lw, label=label)
        ),
        "switches": {},
    }
    if switches and len(result.switches):
        for cause, marker in CAUSE_MARKERS.items():
            at = result.switches[result.causes == cause]
            if len(at):
                (out["switches"][cause],) = ax.plot(
                    *result.path[at].T, marker, color="k", mfc="white", ms=6, mew=1.0, zorder=6
                )
        (out["all switches"],) = ax.plot(
            *result.path[result.switches].T, ".", color="k", ms=3, zorder=7
        )
    return out


def draw_shortest(ax, shortest, *, lw=1.2):
    """The shortest safe path (``bug.shortest_path``) as a thin green line; returns it."""
    (line,) = ax.plot(
        *np.asarray(shortest.path).reshape(-1, 2).T,
        color=SHORTEST_COLOUR,
        lw=lw,
        ls="-",
        alpha=0.9,
        zorder=5,
    )
    return line


def _mode_handles(*, shortest=False):
    """The legend's entries: the mode colours, the switch markers by cause and, with
    ``shortest``, the shortest safe path."""
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=c, lw=2, label=m) for m, c in MODE_COLOURS.items()]
    handles += [
        Line2D([], [], marker=m, color="k", mfc="white", ls="", ms=6, label=f"switch: {cause}")
        for cause, m in CAUSE_MARKERS.items()
    ]
    if shortest:
        handles.append(Line2D([], [], color=SHORTEST_COLOUR, lw=1.2, label="shortest safe path"))
    return handles


def mode_legend(ax, *, shortest=False, loc="lower left", **kwargs):
    """A legend for the mode colours and the switch markers by cause, outside the panels so
    that it covers no path: a legend of ``ax``'s figure, in its corner ``loc`` ("lower left",
    "upper right", ...: below or above the panels, at that side), in as many columns as the
    figure's width holds. Other keywords go to ``Figure.legend``. The figure takes the
    constrained layout when it has none, which makes room for the legend; returns it.

    With ``loc="beside"`` it is instead ``ax``'s own legend, in one column to the right of
    its box, its top at the box's top, for a figure that leaves room there itself (no layout
    engine: the live planner panel, whose explanation moves the axes)."""
    handles = _mode_handles(shortest=shortest)
    if loc == "beside":
        return ax.legend(
            handles=handles, loc="upper left", bbox_to_anchor=(1.03, 1.0), borderaxespad=0.0
        )
    fig = ax.get_figure(root=True)
    if fig.get_layout_engine() is None:
        fig.set_layout_engine("constrained")
    # the layout's padding about the legend: its default (0.04 in) lets the legend's frame
    # touch the titles of the panels next to it
    engine = fig.get_layout_engine()
    if "h_pad" in engine.get():
        engine.set(h_pad=max(engine.get()["h_pad"], LEGEND_PAD))
    # a column is about 18 characters of the legend's text wide, plus its handle
    column = 13 * plt.rcParams["font.size"] / 72 + 0.6
    kwargs.setdefault("ncols", max(1, min(len(handles), int(fig.get_figwidth() / column))))
    return fig.legend(handles=handles, loc=f"outside {loc}", **kwargs)


def paths_grid_figure(world, results, rows, cols, *, safety=None, shortest=None, figsize=None):
    """Runs on one world in a grid of panels: ``results[(row, col)]`` is a ``BugResult``,
    ``rows`` and ``cols`` the labels; each panel is titled with status, length and steps,
    and shows the ``shortest`` safe path when given. Returns ``(fig, axes)``."""
    fig, axes = plt.subplots(
        len(rows),
        len(cols),
        figsize=figsize or (3.0 * len(cols), 2.6 * len(rows)),
        sharex=True,
        sharey=True,
        layout="constrained",
        squeeze=False,
    )
    for i, row in enumerate(rows):
        for j, col in enumerate(cols):
            ax = axes[i, j]
            draw_world(ax, world, safety=safety)
            if shortest is not None:
                draw_shortest(ax, shortest)
            r = results[(row, col)]
            draw_path(ax, r, lw=1.4)
            ax.set_title(f"{row}, {col}\n{r.status}: {r.length:.2f} in {r.steps} steps")
    mode_legend(axes[0, 0], loc="upper left", shortest=shortest is not None)
    return fig, axes


def animate_bug(
    world,
    result,
    *,
    sensor_range=np.inf,
    n_rays=90,
    frames=30,
    interval=180,
    figsize=(5.0, 4.2),
    dpi=72,
):
    """Animate a Tangent Bug run: the path so far coloured by mode with its switches, and
    the scan, with its endpoints, from the current position. ``frames`` positions evenly
    along the path. The world is drawn once; each frame moves the scan and the path."""
    fig, ax = plt.subplots(figsize=figsize, dpi=dpi)
    draw_world(ax, world)
    picks = np.unique(np.linspace(0, len(result.path) - 1, frames).round().astype(int))
    angles = 2 * np.pi * np.arange(n_rays) / n_rays
    scan = draw_scan(ax, result.path[0], angles, np.full(n_rays, np.inf), sensor_range=sensor_range)
    path = draw_path(ax, result.upto(0))
    marks = {
        cause: ax.plot([], [], m, color="k", mfc="white", ms=4.5, mew=1.2, zorder=6)[0]
        for cause, m in CAUSE_MARKERS.items()
    }
    title = ax.set_title("")

    def step(k):
        i = picks[k]
        x = result.path[i]
        _, ranges = bug.scan(world.obstacles, x, n_rays=n_rays, sensor_range=sensor_range)
        pts, _ = bug.endpoints(x, angles, ranges, obstacles=world.obstacles)
        update_scan(scan, x, angles, ranges, sensor_range=sensor_range, endpoints=pts)
        so_far = result.upto(i)
        path["segments"].set_segments(np.stack([so_far.path[:-1], so_far.path[1:]], axis=1))
        path["segments"].set_color([MODE_COLOURS[m] for m in so_far.modes])
        for cause, line in marks.items():
            line.set_data(*so_far.path[so_far.switches[so_far.causes == cause]].T)
        mode = result.modes[min(i, len(result.modes) - 1)]
        title.set_text(f"point {i} of {len(result.path) - 1}: {mode}")
        title.set_color(MODE_COLOURS[mode])
        return []

    fig.tight_layout()
    anim = Animation(fig, step, frames=len(picks), interval=interval)
    anim.alt = (
        f"Animation of a planner's run ({result.status}, length {result.length:.2f}) at "
        f"{len(picks)} points along its path: the scan from the current point with its "
        "endpoints, and the path so far coloured by mode"
    )
    return anim
