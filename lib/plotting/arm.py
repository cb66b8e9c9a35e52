"""Drawing the AL5B arm: its links and frames, configurations, obstacles (spheres), the
sampled workspace, solution-count maps, time profiles and gripper paths, and its animations.

Drawing functions take an axis and return their artists, so an animation or a slider can move
them in place; they never call ``plt.figure`` or ``plt.show``. Every ``*_figure`` helper makes
a whole figure and returns ``(fig, axes)``: its axis, or an array of its axes.

>>> fig, ax = arm_figure(np.radians([0, 90, 0, -90, 0]))
>>> links = ax.lines[0].get_data_3d()  # the chain through the six frame origins
>>> np.round(links[2], 12).tolist()
[0.0, 0.1, 0.1, 0.2, 0.3, 0.4]
>>> plt.close(fig)
"""

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import MaxNLocator, NullFormatter

from lib import lynxmotion
from lib.plotting.player import Animation
from lib.plotting.style import for_phone

AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")  # x, y, z
ARM_COLOUR = "0.25"
REACH = lynxmotion.A3 + lynxmotion.A4 + lynxmotion.D5  # from the shoulder [m]


END_ON = 0.1  # an axis shorter on screen than this share of its length is seen end-on


def end_on_axes(elev, azim, *, share=END_ON):
    """The axes (0 for x, 1 for y, 2 for z) that a 3-D view from ``elev`` and ``azim`` [deg]
    sees end-on: their length on screen is under ``share`` of their length seen side-on, so
    their tick labels and name would be drawn in a heap on one spot.

    >>> end_on_axes(0, -90), end_on_axes(90, 0), end_on_axes(25, -60)
    ([1], [2], [])
    """
    e, a = np.radians([elev, azim])
    towards = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
    return [k for k in range(3) if np.sqrt(max(0.0, 1.0 - towards[k] ** 2)) < share]


def setup_arm_axes(ax, *, reach=None, z_min=0.0, elev=25, azim=-60, zoom=1.15, arm=lynxmotion.AL5B):
    """Fix limits, equal aspect, labels and view of a 3-D axis for the arm (by default the
    AL5B); ``reach`` [m] defaults to the arm's ``a3 + a4 + d5``. An axis the view sees end-on
    (:func:`end_on_axes`, as y from the side at ``elev=0, azim=-90``) keeps its grid but draws
    no tick labels and no name, which would lie in a heap on the others'."""
    reach = arm.reach if reach is None else reach
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_zlim(z_min, arm.d1 + reach)
    ax.set_box_aspect((2 * reach, 2 * reach, arm.d1 + reach - z_min), zoom=zoom)
    for axis, name in zip((ax.xaxis, ax.yaxis, ax.zaxis), "xyz", strict=True):
        # three ticks at most: a 3-D axis seen at a slant has little room for its labels, and
        # the locator stays when a notebook sets closer limits afterwards
        axis.set_major_locator(MaxNLocator(nbins=3, steps=[1, 2, 5, 10]))
        axis.set_label_text(f"{name} [m]")
    _pad_labels(ax, zoom)
    ax.view_init(elev=elev, azim=azim)
    for k in end_on_axes(elev, azim):
        axis = (ax.xaxis, ax.yaxis, ax.zaxis)[k]
        axis.set_major_formatter(NullFormatter())
        axis.set_label_text("")
    return ax


def _pad_labels(ax, zoom):
    """Put a 3-D axis's names clear of its tick labels. mplot3d sets a name's distance from
    the box as ``(labelpad + 21)`` "points" of the box scaled by ``zoom``, and the tick labels
    are as large as the font: the pad that clears them at zoom 1.15 is the font size, and it
    is scaled to keep that distance at any zoom."""
    pad = (plt.rcParams["font.size"] + 21.0) * 1.15 / zoom - 21.0
    ax.xaxis.labelpad = ax.yaxis.labelpad = pad
    ax.zaxis.labelpad = pad / 2  # beside short tick labels, not under long ones


def _display(ax, points):
    """Pixel coordinates (k, 2) of 3-D points (k, 3) in ``ax``'s current view."""
    from mpl_toolkits.mplot3d import proj3d

    x, y, _ = proj3d.proj_transform(*np.asarray(points, dtype=float).T, ax.get_proj())
    return ax.transData.transform(np.column_stack([x, y]))


def _separate_labels(ax, texts, *, gap_px=2.0, tries=12):
    """Lift 3-D labels ``texts`` (``Text3D``) that would cover one another in ``ax``'s current
    view: from the lowest on screen up, each label that meets one already placed is raised
    along z until it clears it. Returns the texts. Labels are moved in 3-D, so they stay with
    their points when the view turns; call it again after a change of view or data."""
    if len(texts) < 2:
        return texts
    renderer = ax.get_figure(root=True).canvas.get_renderer()
    anchors = np.array([t.get_position_3d() for t in texts], dtype=float)
    up = np.array([0.0, 0.0, 0.01 * np.ptp(ax.get_zlim())])
    # a label's box relative to its anchor: the size does not depend on where it is drawn
    offsets = []
    for t in texts:
        box = t.get_window_extent(renderer)
        at = t.get_transform().transform(t.get_unitless_position())
        offsets.append([box.x0 - at[0], box.y0 - at[1], box.x1 - at[0], box.y1 - at[1]])
    offsets = np.array(offsets)
    placed = []
    for k in np.argsort(_display(ax, anchors)[:, 1]):
        p = anchors[k].copy()
        a, b = _display(ax, [p, p + up])
        rate = b[1] - a[1]  # pixels up the screen per step ``up``
        for _ in range(tries):
            x0, y0 = _display(ax, [p])[0]
            box = np.array([x0, y0, x0, y0]) + offsets[k]
            hit = [
                q
                for q in placed
                if min(box[2], q[2]) > max(box[0], q[0]) and min(box[3], q[3]) > max(box[1], q[1])
            ]
            if not hit or rate <= 0.5:
                break
            p = p + up * (max(q[3] for q in hit) + gap_px - box[1]) / rate
        texts[k].set_position_3d(p)
        x0, y0 = _display(ax, [p])[0]
        placed.append(np.array([x0, y0, x0, y0]) + offsets[k])
    return texts


def _triad_segments(T, length):
    origin = T[:3, 3]
    return [(origin, origin + length * T[:3, k]) for k in range(3)]


def draw_frame(ax, T, label=None, *, length=0.04, label_offset=(0.0, 0.0, 0.0)):
    """Draw frame ``T`` (4x4) as an x/y/z triad (red, green, blue) with an optional label.

    Returns the list of artists: three lines, then the label text if any.
    """
    artists = []
    for (p0, p1), colour in zip(_triad_segments(T, length), AXIS_COLOURS, strict=True):
        (line,) = ax.plot(*np.stack([p0, p1]).T, color=colour, lw=1.5)
        artists.append(line)
    if label is not None:
        x, y, z = T[:3, 3] + np.asarray(label_offset)
        artists.append(ax.text(x, y, z, label))
    return artists


def _move_frame(artists, T, length, label_offset):
    for line, (p0, p1) in zip(artists[:3], _triad_segments(T, length), strict=True):
        line.set_data_3d(*np.stack([p0, p1]).T)
    if len(artists) > 3:
        x, y, z = T[:3, 3] + np.asarray(label_offset)
        artists[3].set_position((x, y))
        artists[3].set_3d_properties(z, None)


def _label_offsets(F):
    # frames 1 and 2 share the shoulder: lift the label of frame 2 so both can be read
    offsets = np.zeros((len(F), 3))
    offsets[:, 2] = 0.01
    offsets[2, 2] = 0.035
    return offsets


def draw_arm(
    ax,
    q,
    *,
    show_frames=True,
    frame_length=0.04,
    colour=ARM_COLOUR,
    alpha=1.0,
    arm=lynxmotion.AL5B,
):
    """Draw the arm (by default the AL5B, a :class:`lib.lynxmotion.Arm`) at joint angles
    ``q`` (5,) [rad] on a 3-D axis.

    The links are the segments between consecutive frame origins (base column, upper arm,
    forearm, wrist to gripper point). With ``show_frames`` every frame {0}..{5} is drawn as a
    labelled triad.

    Returns
    -------
    dict
        ``"links"`` (Line3D), ``"frames"`` (list of artist lists, one per frame, or empty),
        ``"frame_length"``; pass it to :func:`update_arm` to move the arm.
    """
    F = arm.frames(q)
    origins = F[:, :3, 3]
    (links,) = ax.plot(
        *origins.T,
        "-o",
        color=colour,
        lw=4,
        ms=6,
        alpha=alpha,
        markerfacecolor="white",
        solid_capstyle="round",
    )
    triads = []
    if show_frames:
        offsets = _label_offsets(F)
        for i, T in enumerate(F):
            triads.append(
                draw_frame(ax, T, f"{{{i}}}", length=frame_length, label_offset=offsets[i])
            )
        _separate_labels(ax, [triad[3] for triad in triads])
    return {"links": links, "frames": triads, "frame_length": frame_length, "arm": arm}


def update_arm(artists, q):
    """Move an arm drawn by :func:`draw_arm` to joint angles ``q`` (5,) [rad], in place."""
    F = artists.get("arm", lynxmotion.AL5B).frames(q)
    artists["links"].set_data_3d(*F[:, :3, 3].T)
    offsets = _label_offsets(F)
    for i, triad in enumerate(artists["frames"]):
        _move_frame(triad, F[i], artists["frame_length"], offsets[i])
    if artists["frames"]:
        _separate_labels(artists["links"].axes, [triad[3] for triad in artists["frames"]])
    return artists


@for_phone
def arm_figure(q, *, show_frames=True, title=None, figsize=(5.5, 5.0), arm=lynxmotion.AL5B, **view):
    """A figure of the arm at ``q`` (5,) [rad], frames drawn; returns ``(fig, ax)``."""
    fig = plt.figure(figsize=figsize)
    ax = setup_arm_axes(fig.add_subplot(projection="3d"), arm=arm, **view)
    draw_arm(ax, q, show_frames=show_frames, arm=arm)
    if title:
        ax.set_title(title)
    return fig, ax


@for_phone
def configurations_figure(
    qs,
    labels,
    *,
    faded=None,
    label_at="tool",
    figsize=(6.0, 5.0),
    title=None,
    arm=lynxmotion.AL5B,
    **view,
):
    """Several arm configurations ``qs`` (k, 5) [rad] overlaid and labelled.

    ``faded`` (k,) bool draws the marked ones dashed and pale (say, outside the joint limits);
    ``label_at`` is ``"tool"`` or ``"elbow"``, where each label is written, or ``"legend"``.
    """
    qs = np.asarray(qs, dtype=float).reshape(-1, lynxmotion.N_JOINTS)
    faded = np.zeros(len(qs), dtype=bool) if faded is None else np.asarray(faded, dtype=bool)
    fig = plt.figure(figsize=figsize)
    ax = setup_arm_axes(fig.add_subplot(projection="3d"), arm=arm, **view)
    colours = plt.cm.viridis(np.linspace(0.0, 0.85, max(len(qs), 1)))
    texts = []
    for q, label, colour, pale in zip(qs, labels, colours, faded, strict=True):
        artists = draw_arm(
            ax, q, show_frames=False, colour=colour, alpha=0.35 if pale else 1.0, arm=arm
        )
        if pale:
            artists["links"].set_linestyle("--")
        if label_at == "legend":
            artists["links"].set_label(label)
            continue
        where = arm.frames(q)[3 if label_at == "elbow" else 5, :3, 3]
        texts.append(ax.text(*where + [0.0, 0.0, 0.015], label, color=colour))
    _separate_labels(ax, texts)
    if label_at == "legend" and len(qs):
        ax.legend(loc="upper left")
    if title:
        ax.set_title(title)
    return fig, ax


def draw_spheres(ax, spheres, *, colour="tab:red", alpha=0.35):
    """Draw spheres (objects with ``centre`` and ``radius``) on a 3-D axis; returns artists."""
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 24), np.linspace(0, np.pi, 12))
    artists = []
    for sp in spheres:
        c, r = np.asarray(sp.centre), sp.radius
        artists.append(
            ax.plot_surface(
                c[0] + r * np.cos(u) * np.sin(v),
                c[1] + r * np.sin(u) * np.sin(v),
                c[2] + r * np.cos(v),
                color=colour,
                alpha=alpha,
                linewidth=0,
            )
        )
    return artists


def animate_arm(
    q_path,
    *,
    show_frames=False,
    trail=True,
    interval=80,
    figsize=(5.4, 5.0),
    dpi=72,
    title=None,
    spheres=(),
    guide=None,
    arm=lynxmotion.AL5B,
    **view,
):
    """Animate the arm (by default the AL5B) along joint vectors ``q_path`` (frames, 5) [rad].

    The tool point leaves a trail when ``trail`` is set; ``spheres`` are drawn as obstacles and
    ``guide`` (k, 3), if given, as a dashed line (say, the planned path). Returns the
    :class:`~lib.plotting.player.Animation` (its frames drawn); show it with
    :func:`~lib.plotting.player.animation_html`.
    """
    q_path = np.asarray(q_path, dtype=float)
    fig = plt.figure(figsize=figsize, dpi=dpi)
    ax = setup_arm_axes(fig.add_subplot(projection="3d"), arm=arm, **view)
    if title:
        ax.set_title(title)
    draw_spheres(ax, spheres)
    if guide is not None:
        ax.plot(*np.asarray(guide).T, "--", color="0.5", lw=1)
    artists = draw_arm(ax, q_path[0], show_frames=show_frames, arm=arm)
    tool = arm.position(q_path)
    (path_line,) = ax.plot([], [], [], color="tab:orange", lw=1.5)

    def step(k):
        update_arm(artists, q_path[k])
        if trail:
            path_line.set_data_3d(*tool[: k + 1].T)
        return [artists["links"], path_line]

    _frame_3d(fig, ax, view.get("zoom", 1.15))
    anim = Animation(fig, step, frames=len(q_path), interval=interval)
    anim.alt = (
        f"Animation of the AL5B arm through {len(q_path)} postures"
        + (f" ({title})" if title else "")
        + (", the gripper point leaving an orange trail" if trail else "")
        + (f", past {len(spheres)} sphere obstacles" if len(spheres) else "")
        + (", the planned path dashed" if guide is not None else "")
    )
    return anim


def _frame_3d(fig, ax, zoom, *, margin_px=4.0):
    """Lay out a figure of one 3-D axis and zoom the axis out from ``zoom`` until every text
    it draws lies inside the figure: an animation's frames are saved whole, so what runs over
    the edge is lost. (Zooming keeps the labels' distance to the box in proportion, which
    shrinking the axis would not: mplot3d sets it in points per size of the axis.)"""
    fig.tight_layout()
    renderer = fig.canvas.get_renderer()
    aspect = [np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim()), np.ptp(ax.get_zlim())]
    for _ in range(12):
        box = ax.get_tightbbox(renderer)
        if min(box.x0, box.y0, fig.bbox.width - box.x1, fig.bbox.height - box.y1) >= margin_px:
            return
        zoom *= 0.95
        ax.set_box_aspect(aspect, zoom=zoom)
        _pad_labels(ax, zoom)


def _arm_plane(points, q1):
    """Signed distance from the base axis within each point's arm plane, and height."""
    rho = np.cos(q1) * points[:, 0] + np.sin(q1) * points[:, 1]
    return rho, points[:, 2]


@for_phone
def workspace_figure(points, q, *, figsize=(6.7, 7.0), s=0.3):
    """The sampled workspace: 3-D scatter, top view (x-y) and side section in the arm plane.

    ``points`` (N, 3) [m] are the tool positions of the configurations ``q`` (N, 5) [rad]; the
    section plots every point in its own arm plane (distance from the base axis along
    ``(cos q1, sin q1)`` against height). The 3-D view and the top view are coloured by q1,
    with their colour key under the top view. The 3-D view and the top view share the first
    row, the section the second: in one row of three, a phone shows their text at a few
    pixels.
    """
    fig = plt.figure(figsize=figsize, layout="constrained")
    # an empty column after the 3-D view: the constrained layout does not see how far the
    # box's z label reaches to the right, toward the top view
    grid = fig.add_gridspec(2, 3, width_ratios=(1.0, 0.08, 1.0), height_ratios=(1.0, 0.85))
    q1 = np.degrees(q[:, 0])
    z_min = min(0.0, points[:, 2].min())
    ax3 = setup_arm_axes(
        fig.add_subplot(grid[0, 0], projection="3d"), z_min=z_min, elev=30, azim=-50
    )
    ax3.scatter(*points[::2].T, c=q1[::2], s=1.0, cmap="coolwarm", alpha=0.5, linewidths=0)
    ax3.set_title("3-D view")
    ax_top = fig.add_subplot(grid[0, 2])
    sc = ax_top.scatter(points[:, 0], points[:, 1], c=q1, s=s, cmap="coolwarm", linewidths=0)
    ax_top.set(aspect="equal", xlabel="x [m]", ylabel="y [m]", title="top view")
    ax_side = fig.add_subplot(grid[1, :])
    rho, z = _arm_plane(points, q[:, 0])
    ax_side.scatter(rho, z, s=s, c="k", alpha=0.3, linewidths=0)
    ax_side.plot([0, 0], [0, lynxmotion.D1], color=ARM_COLOUR, lw=4)
    ax_side.set(
        aspect="equal",
        xlabel="in the arm plane, from the base axis [m]",
        ylabel="z [m]",
        title="section in the arm plane",
    )
    for ax in (ax_top, ax_side):
        ax.xaxis.set_major_locator(MaxNLocator(nbins=4, steps=[1, 2, 5, 10]))
    fig.colorbar(sc, ax=ax_top, label="q1 [deg]", location="bottom", shrink=0.8, aspect=15)
    return fig, np.array([ax3, ax_top, ax_side])


def animate_workspace_sweep(points, q, *, interval=250, figsize=(5.4, 5.0), dpi=72, thin=3):
    """Animate the workspace filling in as q1 sweeps its range: one frame per sampled q1.

    The section at the current q1 is drawn in full (red); of the sections already swept, every
    ``thin``-th point (grey), which keeps the drawing fast and readable.
    """
    q1_values = np.unique(q[:, 0])
    fig = plt.figure(figsize=figsize, dpi=dpi)
    ax = setup_arm_axes(
        fig.add_subplot(projection="3d"), z_min=min(0.0, points[:, 2].min()), elev=30, azim=-50
    )
    # no depth shading: one colour per set, so a frame does not recolour every point
    done = ax.scatter([], [], [], s=1.0, color="0.45", alpha=0.35, linewidths=0, depthshade=False)
    current = ax.scatter([], [], [], s=2.0, color="tab:red", linewidths=0, depthshade=False)
    title = fig.text(0.5, 0.94, "", ha="center")
    every = np.zeros(len(q), dtype=bool)
    every[::thin] = True

    def step(k):
        now = np.isclose(q[:, 0], q1_values[k])
        before = (q[:, 0] < q1_values[k]) & ~now & every
        done._offsets3d = tuple(points[before].T)
        current._offsets3d = tuple(points[now].T)
        title.set_text(f"q1 = {np.degrees(q1_values[k]):6.1f} deg")
        return [done, current, title]

    _frame_3d(fig, ax, 1.15)
    anim = Animation(fig, step, frames=len(q1_values), interval=interval)
    anim.alt = (
        "Animation of the sampled workspace filling in as the waist angle q1 sweeps its "
        f"range in {len(q1_values)} steps: the section at the current q1 in red, the "
        "sections already swept in grey"
    )
    return anim


COUNT_COLOURS = ("0.92", "#fdd49e", "#fc8d59", "#d7301f", "#7f0000")


def count_map(ax, counts, extent, *, title="", xlabel="x [m]", ylabel="z [m]"):
    """Draw a map of solution counts (integers 0..4) over a rectangle ``extent``.

    ``counts`` is (rows, columns) with rows along the vertical axis; returns the image.
    """
    from matplotlib.colors import BoundaryNorm, ListedColormap

    cmap = ListedColormap(COUNT_COLOURS)
    norm = BoundaryNorm(np.arange(-0.5, 5.0), cmap.N)
    image = ax.imshow(
        counts,
        origin="lower",
        extent=extent,
        cmap=cmap,
        norm=norm,
        interpolation="nearest",
        aspect="equal",
    )
    ax.plot([0, 0], [0, lynxmotion.D1], color=ARM_COLOUR, lw=3)  # the base column
    ax.set(title=title, xlabel=xlabel, ylabel=ylabel)
    return image


def count_maps_figure(maps, *, figsize=None):
    """Several :func:`count_map` panels side by side, with one colour key.

    ``maps`` is a list of dicts with keys ``counts``, ``extent``, ``title`` and optionally
    ``xlabel``; a title longer than its panel is wrapped.
    """
    import textwrap

    n = len(maps)
    fig, axes = plt.subplots(1, n, figsize=figsize or (3.3 * n + 1.2, 3.9), layout="constrained")
    axes = np.atleast_1d(axes)
    # characters of a title that fit a panel, at the figure's title size
    panel_pt = 72 * (fig.get_figwidth() - 1.2) / n
    chars = max(12, int(panel_pt / (0.6 * 1.2 * plt.rcParams["font.size"])))
    for ax, m in zip(axes, maps, strict=True):
        image = count_map(
            ax,
            m["counts"],
            m["extent"],
            title=textwrap.fill(m["title"], chars),
            xlabel=m.get("xlabel", "x [m]"),
        )
    fig.colorbar(image, ax=list(axes), ticks=range(5), label="number of solutions", shrink=0.85)
    return fig, axes


@for_phone
def profiles_figure(
    t, q, qd, qdd, *, via_times=(), labels=None, title=None, units="deg", figsize=(8.0, 6.5)
):
    """Position, velocity and acceleration against time, one line per column, stacked.

    ``q``, ``qd``, ``qdd`` are (M, n) in radians (shown in degrees when ``units="deg"``) or
    any unit (``units`` is then its name); dotted lines mark ``via_times``.
    """
    scale = np.degrees(1.0) if units == "deg" else 1.0
    fig, axes = plt.subplots(3, 1, figsize=figsize, sharex=True, layout="constrained")
    names = [f"position [{units}]", f"velocity [{units}/s]", f"acceleration [{units}/s²]"]
    for ax, values, name in zip(axes, (q, qd, qdd), names, strict=True):
        lines = ax.plot(t, np.asarray(values) * scale)
        for tv in via_times:
            ax.axvline(tv, color="0.7", lw=0.8, ls=":")
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    if labels:
        # beside the top panel, where it hides no curve (constrained layout makes the room)
        axes[0].legend(lines, labels, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axes[-1].set_xlabel("t [s]")
    if title:
        axes[0].set_title(title)
    return fig, axes


@for_phone
def paths_figure(paths, corners, *, spheres=(), figsize=(6.5, 5.5), **view):
    """Gripper paths in 3-D: ``paths`` maps a label to an (M, 3) array; ``corners`` (K, 3)
    are marked and joined by dashed straight lines."""
    fig = plt.figure(figsize=figsize)
    ax = setup_arm_axes(fig.add_subplot(projection="3d"), **view)
    corners = np.asarray(corners)
    ax.plot(*corners.T, "k--", lw=0.8, label="straight lines")
    ax.scatter(*corners.T, color="k", s=15)
    for label, p in paths.items():
        ax.plot(*np.asarray(p).T, lw=1.8, label=label)
    draw_spheres(ax, spheres)
    ax.legend(loc="upper left")
    return fig, ax
