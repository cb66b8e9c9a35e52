"""Every figure lib draws, drawn as the book's page shows it: no two texts overlap, every text
is at least the size of the page's footnotes once the image is scaled to the column, no
legend covers the data it explains, and no axis label lies on a tick label (3-D axes too, in
the views the chapters ask for). The figures a reader must read on a phone (the chapters'
flowcharts, read from their cells, and chapter 4's panels of modes) show their text at
``READ_ON_PHONE_PX`` or more as a 390 px window draws them.

The figures are built from several inputs each (seeded postures, poses, worlds), since their
labels move with the data. ``python tests/test_figure_style.py DIR`` saves every case as the
page's image (``DIR/<case>.png``) and prints what the checks find, figure by figure.
"""

import ast
import json
import sys
from pathlib import Path
from unittest import mock

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.legend import Legend  # noqa: E402
from matplotlib.text import Text  # noqa: E402

from lib import bug, lynxmotion, parallel, plotting, trajectory, widgets  # noqa: E402
from lib.plotting import style  # noqa: E402

LEGEND_SHARE = 0.02  # of an axis's plotted points, at most, under its legend
TOLERANCE_PX = 1.0  # text boxes are shrunk by this before they are compared
READ_ON_PHONE_PX = 11  # the least a figure read on a phone may show its text at [CSS px]


# ---------------------------------------------------------------------------------------------
# What a draw puts on the canvas


def draw(fig):
    """Draw ``fig`` once and record every text and legend drawn, with its box in pixels.

    Recording inside ``draw`` catches what a plain ``findobj`` would get wrong: the tick labels
    actually drawn (not the spare ticks kept outside the view) and the texts of 3-D axes at
    their projected place, which they hold only while they are drawn.
    """
    texts, legends = {}, {}
    text_draw, legend_draw = Text.draw, Legend.draw

    def record_text(self, renderer):
        text_draw(self, renderer)
        if self.get_visible() and self.get_text().strip():
            texts[id(self)] = (self, self.get_window_extent(renderer))

    def record_legend(self, renderer):
        legend_draw(self, renderer)
        if self.get_visible():
            legends[id(self)] = (self, self.get_window_extent(renderer))

    with (
        mock.patch.object(Text, "draw", record_text),
        mock.patch.object(Legend, "draw", record_legend),
    ):
        fig.canvas.draw()
    return list(texts.values()), list(legends.values())


def displayed_width(fig, animated):
    """The width in pixels of the image the page shows: the inline backend saves a figure
    with ``bbox_inches="tight"`` (0.1 in of padding); an animation's frames are whole."""
    if animated:
        return fig.get_figwidth() * fig.dpi
    bbox = fig.get_tightbbox(fig.canvas.get_renderer())
    return (bbox.width + 0.2) * fig.dpi


def overlaps(texts):
    """Pairs of texts whose boxes, shrunk by the tolerance, intersect."""
    if len(texts) < 2:
        return []
    boxes = np.array([[b.x0, b.y0, b.x1, b.y1] for _, b in texts]) + [
        TOLERANCE_PX,
        TOLERANCE_PX,
        -TOLERANCE_PX,
        -TOLERANCE_PX,
    ]
    wide = np.minimum(boxes[:, None, 2], boxes[None, :, 2]) - np.maximum(
        boxes[:, None, 0], boxes[None, :, 0]
    )
    high = np.minimum(boxes[:, None, 3], boxes[None, :, 3]) - np.maximum(
        boxes[:, None, 1], boxes[None, :, 1]
    )
    i, j = np.nonzero(np.triu((wide > 0) & (high > 0), 1))
    return [(texts[a][0].get_text(), texts[b][0].get_text()) for a, b in zip(i, j, strict=True)]


def over_panels(fig, texts):
    """Texts whose box enters a 2-D axis (a panel or a colour key) other than their own."""
    panels = [ax for ax in fig.axes if ax.get_visible() and ax.name != "3d"]
    found = []
    for text, box in texts:
        for ax in panels:
            if ax is text.axes:
                continue
            b = ax.bbox
            if (
                min(box.x1, b.x1) - max(box.x0, b.x0) > TOLERANCE_PX
                and min(box.y1, b.y1) - max(box.y0, b.y0) > TOLERANCE_PX
            ):
                found.append(text.get_text())
    return found


def cut_off(fig, texts):
    """Texts that run over the figure's edge: an animation's frames are saved whole, not
    trimmed to what they hold, so what lies outside is lost."""
    w, h = fig.get_figwidth() * fig.dpi, fig.get_figheight() * fig.dpi
    t = TOLERANCE_PX
    return [
        text.get_text()
        for text, b in texts
        if b.x0 < -t or b.y0 < -t or b.x1 > w + t or b.y1 > h + t
    ]


def displayed_px(text, fig, width_px, column_px=style.COLUMN_PX):
    """The size of ``text`` on the page, in CSS pixels, once the image fits the column
    (``column_px``: a 1280 px window's, or a phone's)."""
    return text.get_fontsize() * fig.dpi / 72 * min(1.0, column_px / width_px)


def _along(xy, step):
    """Points every ``step`` pixels along a polyline ``xy`` (k, 2), its vertices included."""
    xy = xy[np.isfinite(xy).all(axis=1)]
    if len(xy) < 2:
        return xy
    pieces = [xy[:1]]
    for a, b in zip(xy[:-1], xy[1:], strict=True):
        n = max(int(np.ceil(np.hypot(*(b - a)) / step)), 1)
        pieces.append(a + np.linspace(0, 1, n + 1)[1:, None] * (b - a))
    return np.concatenate(pieces)


def plotted_points(ax, step=2.0):
    """The data an axis shows, in pixels: points every ``step`` pixels along its lines and
    line collections, its markers and scatter points; only those inside the axis. Call it
    after a draw, when the 3-D artists hold their projection."""
    pts = []
    for line in ax.get_lines():
        if not line.get_visible():
            continue
        xy = line.get_transform().transform(np.asarray(line.get_xydata(), dtype=float))
        if line.get_linestyle() not in ("None", "", " ") and len(xy) > 1:
            pts.append(_along(xy, step))
        elif line.get_marker() not in ("None", "", " ", None):
            pts.append(xy[np.isfinite(xy).all(axis=1)])
    for coll in ax.collections:
        if not coll.get_visible():
            continue
        if isinstance(coll, matplotlib.collections.LineCollection):
            transform = coll.get_transform()
            for seg in coll.get_segments():
                if len(seg):
                    pts.append(_along(transform.transform(np.asarray(seg, dtype=float)), step))
        elif isinstance(coll, matplotlib.collections.PathCollection):
            offsets = np.asarray(coll.get_offsets(), dtype=float).reshape(-1, 2)
            if len(offsets):
                pts.append(coll.get_offset_transform().transform(offsets))
    if not pts:
        return np.zeros((0, 2))
    pts = np.concatenate(pts)
    box = ax.bbox
    inside = (
        (pts[:, 0] >= box.x0)
        & (pts[:, 0] <= box.x1)
        & (pts[:, 1] >= box.y0)
        & (pts[:, 1] <= box.y1)
    )
    return pts[inside]


def under_legends(texts, legends):
    """Texts outside a legend (tick labels, titles, notes) that its box covers."""
    found = []
    for legend, box in legends:
        own = {id(t) for t in legend.get_texts()} | {id(legend.get_title())}
        for text, b in texts:
            if id(text) in own:
                continue
            if (
                min(box.x1, b.x1) - max(box.x0, b.x0) > TOLERANCE_PX
                and min(box.y1, b.y1) - max(box.y0, b.y0) > TOLERANCE_PX
            ):
                found.append(text.get_text())
    return found


def legend_shares(fig, legends):
    """For each legend, the share of the plotted points of its axis (of every axis, for a
    figure's legend) that lie under its box."""
    shares = []
    for legend, box in legends:
        axes = [legend.axes] if isinstance(legend.parent, matplotlib.axes.Axes) else fig.axes
        pts = np.concatenate([plotted_points(ax) for ax in axes] + [np.zeros((0, 2))])
        if not len(pts):
            continue
        under = (
            (pts[:, 0] >= box.x0)
            & (pts[:, 0] <= box.x1)
            & (pts[:, 1] >= box.y0)
            & (pts[:, 1] <= box.y1)
        )
        shares.append(float(under.mean()))
    return shares


def check(fig, animated=False):
    """What a reader would find wrong with ``fig``: overlapping text pairs, texts smaller than
    the footnotes (text, px), and legends over more than their share of the data."""
    texts, legends = draw(fig)
    width = displayed_width(fig, animated)
    small = [
        (t.get_text(), round(px, 1))
        for t, _ in texts
        if (px := displayed_px(t, fig, width)) < style.FOOTNOTE_PX - 1e-9
    ]
    on_phone = [
        (t.get_text(), round(px, 1))
        for t, _ in texts
        if (px := displayed_px(t, fig, width, style.PHONE_COLUMN_PX)) < style.PHONE_PX - 1e-9
    ]
    covering = [s for s in legend_shares(fig, legends) if s > LEGEND_SHARE]
    return {
        "overlaps": overlaps(texts),
        "over panels": over_panels(fig, texts),
        "under legends": under_legends(texts, legends),
        "cut off": cut_off(fig, texts) if animated else [],
        "small": small,
        "small on a phone": on_phone,
        "legends": covering,
        "texts": len(texts),
        "width": width,
    }


# ---------------------------------------------------------------------------------------------
# The figures, over several inputs


def _postures(seed, k):
    rng = np.random.default_rng(seed)
    lo, hi = lynxmotion.LIMITS[:, 0], lynxmotion.LIMITS[:, 1]
    return rng.uniform(lo, hi, (k, lynxmotion.N_JOINTS))


def _via(seed):
    """Five via points in front of the arm, jittered by ``seed``, and their postures."""
    rng = np.random.default_rng(seed)
    via = np.array([[0.2, 0.10, 0.10], [0.2, 0.05, 0.15], [0.2, 0.0, 0.10], [0.2, -0.05, 0.15]])
    via = np.vstack([via, [0.2, -0.10, 0.10]])
    if seed:
        via = via + rng.uniform(-0.01, 0.01, via.shape)
    q = []
    for p in via:
        sol = lynxmotion.ik(p, np.radians(-90))
        q.append(sol[lynxmotion.within_limits(sol)][0])
    return via, np.array(q)


def _pose(robot, seed):
    """A reachable pose of the 3-RRR near its centroid, drawn with ``seed``."""
    rng = np.random.default_rng(seed)
    c = robot.centroid
    while True:
        pose = (*(c + rng.uniform(-70, 70, 2)), rng.uniform(-0.4, 0.4))
        if robot.reachable(pose):
            return pose


ROBOT = parallel.Planar3RRR()
SEEDS = (0, 1, 2)


def arm(seed):
    q = np.zeros(5) if seed == 0 else _postures(seed, 1)[0]
    return plotting.arm_figure(q, elev=20, azim=-65)[0]


def configurations(seed):
    where = ("tool", "elbow", "legend")[seed % 3]
    qs = _postures(10 + seed, 4)
    faded = np.array([False, True, False, True])
    labels = [f"set {k}" for k in range(1, 5)]
    return plotting.configurations_figure(qs, labels, faded=faded, label_at=where, azim=-30)[0]


def workspace(seed):
    samples = (8, 10, 12)[seed]
    q = lynxmotion.workspace_configurations(samples=samples)
    return plotting.workspace_figure(lynxmotion.workspace(samples=samples), q)[0]


def count_maps(seed):
    n = 41
    s, z = np.linspace(-0.35, 0.35, n), np.linspace(-0.15, 0.45, n)
    S, Z = np.meshgrid(s, z)
    points = np.stack([S, np.zeros_like(S), Z], axis=-1).reshape(-1, 3)
    sol = lynxmotion.ik_batch(points, np.radians((-90, 0, 30)[seed]))
    maps = [
        {"counts": sol.counts.reshape(n, n), "extent": (-0.35, 0.35, -0.15, 0.45), "title": t}
        for t in ("plane y = 0, pitch -90°: all", "plane y = 0, pitch -90°: within limits")
    ]
    maps.append(dict(maps[0], title="plane x = 0, pitch 0°: within limits", xlabel="y [m]"))
    return plotting.count_maps_figure(maps[: seed + 1])[0]


def profiles(seed):
    _, q = _via(seed)
    traj = trajectory.via_points(q, mode=("rest", "through", "rest")[seed])
    units = "m" if seed == 2 else "deg"
    return plotting.profiles_figure(
        traj.t,
        traj.q[:, :4],
        traj.qd[:, :4],
        traj.qdd[:, :4],
        via_times=traj.t[traj.via],
        labels=["q1", "q2", "q3", "q4"],
        title="free motion, rest to rest",
        units=units,
    )[0]


def paths(seed):
    via, q = _via(seed)
    rest = trajectory.via_points(q, mode="rest")
    through = trajectory.via_points(q, mode="through")
    fig, ax = plotting.paths_figure(
        {"rest to rest": lynxmotion.position(rest.q), "through": lynxmotion.position(through.q)},
        via,
        elev=15,
        azim=-15,
    )
    if seed != 1:  # chapter 3's close-up on the path
        ax.set(xlim=(0.15, 0.25), ylim=(-0.12, 0.12), zlim=(0.08, 0.17))
        ax.set_box_aspect((0.10, 0.24, 0.09))
    return fig


def parallel_labelled(seed):
    pose = (255.0, 150.0, np.radians(10)) if seed == 0 else _pose(ROBOT, seed)
    fig, ax = plt.subplots(figsize=(5.6, 5.0))
    plotting.draw_parallel(ax, ROBOT, pose, labels=True)
    return fig


def parallel_modes(seed):
    pose = [(*ROBOT.centroid, 0.0), (320.0, 200.0, np.radians(25)), None][seed]
    pose = _pose(ROBOT, seed) if pose is None else pose
    return plotting.parallel_modes_figure(ROBOT, pose, title="P1: the base's centroid, alpha = 0")[
        0
    ]


def assemblies(seed):
    """The assembly modes of one set of actuated angles, as chapter 4 draws P2's (+++), or of
    a pose drawn with ``seed`` in a mode drawn with it (two to six modes)."""
    rng = np.random.default_rng(seed)
    pose = (320.0, 200.0, np.radians(25)) if seed == 0 else _pose(ROBOT, seed)
    mode = "+++" if seed == 0 else parallel.MODES[rng.integers(len(parallel.MODES))]
    theta = ROBOT.ik(pose, mode=mode).theta
    return plotting.assemblies_figure(ROBOT, ROBOT.fk(theta), theta)[0]


def workspaces(seed):
    alphas = np.radians([[0, 20, 40, 60, 80], [0, 30], [0, 10, 20, 30, 40, 50, 60]][seed])
    spaces = [ROBOT.workspace(a, resolution=4.0) for a in alphas]
    figsize = (12.0, 3.2) if seed == 0 else None  # chapter 4's size
    return plotting.workspaces_figure(ROBOT, spaces, alphas, figsize=figsize)[0]


def singularities(seed):
    return plotting.singularity_figure(ROBOT, (0.0, 0.3, -0.2)[seed], resolution=6.0)[0]


def pose_circles(seed):
    return plotting.pose_circle_figure(ROBOT, n_poses=(4, 2, 6)[seed])[0]


def _world(seed):
    if seed == 0:
        return bug.report_world()
    if seed == 1:
        return bug.wall_world()
    start, goal = (1.0, 2.0), (7.0, 6.0)
    return bug.World(tuple(bug.random_obstacles(start, goal, 4, seed=seed)), start, goal, "r")


def bug_paths(seed):
    """A world, the shortest safe path, a run and the legend, as chapter 5 draws them."""
    world = _world(seed)
    run = bug.tangent_bug(world.obstacles, world.start, world.goal, sensor_range=np.inf)
    short = bug.shortest_path(world.obstacles, world.start, world.goal)
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    plotting.draw_world(ax, world, safety=0.1)
    plotting.draw_shortest(ax, short, lw=3)
    plotting.draw_path(ax, run, lw=1.2)
    plotting.mode_legend(ax, loc="lower left", shortest=True)
    ax.set_title(f"the {world.name}: Tangent Bug (R = inf) on the shortest safe path")
    return fig


def bug_panels(seed):
    """Two runs side by side, the legend above the first panel, titled in two lines, as
    chapter 5 draws them."""
    world = _world(seed)
    short = bug.shortest_path(world.obstacles, world.start, world.goal)
    fig, axes = plt.subplots(1, 2, figsize=(10.0, 3.8), layout="constrained")
    for ax, name in zip(axes, ("Bug2", "TB R=1"), strict=True):
        run = bug.run_planners(world, [name])[name]
        plotting.draw_world(ax, world, safety=0.1, mline=name == "Bug2")
        plotting.draw_shortest(ax, short)
        plotting.draw_path(ax, run)
        ax.set_title(f"{name} (R = 1),\n{run.length / short.length:.4f} times the shortest")
    plotting.mode_legend(axes[0], loc="upper left", shortest=True)
    return fig


def bug_scan(seed):
    """Chapter 5's scans: a world and the range scan from one point, in two panels."""
    world = _world(seed)
    x = np.asarray(world.start) + (0.5, 0.3)
    angles = np.radians(np.arange(360))
    _, ranges = bug.scan(world.obstacles, x, n_rays=360, sensor_range=2.0)
    pts, _ = bug.endpoints(x, angles, ranges, obstacles=world.obstacles)
    fig, axes = plt.subplots(1, 2, figsize=(10.0, 4.0), sharey=True, layout="constrained")
    for ax, title in zip(
        axes, ("the report's sampled sensor", "the exact first-hit sensor"), strict=True
    ):
        plotting.draw_world(ax, world, mline=False)
        plotting.draw_scan(ax, x, angles, ranges, sensor_range=2.0, endpoints=pts, every=2)
        ax.set_title(title)
    return fig


def paths_grid(seed):
    world = _world(seed)
    ranges = {"R = 0": 0.0, "R = 1": 1.0, "R = inf": np.inf}
    steps = {"step 0.05": 0.05, "step 0.1": 0.1}
    runs = {
        (r, s): bug.tangent_bug(world.obstacles, world.start, world.goal, step=v, sensor_range=u)
        for r, u in ranges.items()
        for s, v in steps.items()
    }
    short = bug.shortest_path(world.obstacles, world.start, world.goal)
    figsize = (9.0, 12.0) if seed == 0 else None  # chapter 5's size (for five ranges)
    return plotting.paths_grid_figure(
        world, runs, list(ranges), list(steps), shortest=short, figsize=figsize
    )[0]


def flowcharts(seed):
    if seed == 0:
        return plotting.flowchart_figure(
            list(plotting.TANGENT_BUG_FLOW),
            title="Tangent Bug as this chapter runs it (report Fig 3.2, corrected)",
        )[0]
    rng = np.random.default_rng(seed)
    words = "the arm joint frame axis step test every leg reaches angle solution".split()
    steps = [{"text": "start: " + " ".join(rng.choice(words, 4)), "kind": "terminal"}]
    for k in range(5):
        steps.append({"text": " ".join(rng.choice(words, int(rng.integers(3, 25))))})
        if k % 2:
            steps.append({"text": "again?", "kind": "decision", "no": len(steps) - 1})
    steps.append(
        {"text": "done?", "kind": "decision", "no": "stop: " + " ".join(rng.choice(words, 6))}
    )
    steps.append({"text": "end", "kind": "terminal"})
    title = "assigning the link frames (report §1.1.1, after Craig)"
    return plotting.flowchart_figure(steps, title=title)[0]


def _animation(anim, frame):
    # closed once its frames were drawn: on a canvas again, at the frame the player shows
    FigureCanvasAgg(anim.figure)
    anim.func(frame)
    return anim.figure


def arm_animation(seed):
    via, q = _via(seed)
    title = "the five via points" if seed != 1 else None
    anim = plotting.animate_arm(
        q, show_frames=seed == 2, guide=via, title=title, elev=20, azim=-20, reach=0.24, zoom=1.3
    )
    return _animation(anim, len(q) - 1)


def workspace_animation(seed):
    q = lynxmotion.workspace_configurations(samples=8)
    anim = plotting.animate_workspace_sweep(lynxmotion.workspace(samples=8), q, thin=4)
    return _animation(anim, seed)


def parallel_animation(seed):
    c = ROBOT.centroid
    t = np.linspace(0, 2 * np.pi, 6)
    poses = np.column_stack([c[0] + 50 * np.cos(t), c[1] + 50 * np.sin(t), np.zeros_like(t)])
    return _animation(plotting.animate_parallel(ROBOT, poses, "+++"), 2 * seed)


def bug_animation(seed):
    world = _world(seed)
    run = bug.tangent_bug(world.obstacles, world.start, world.goal, sensor_range=1.0)
    anim = plotting.animate_bug(world, run, sensor_range=1.0, frames=5)
    return _animation(anim, 2 * seed)


def ik_panel(seed):
    """The IK panel's live figure in one of its three states: reached, every solution
    outside the limits, out of reach (its explanation at the foot)."""
    reason = ("reached", "limits", "reach")[seed % 3]
    rng = np.random.default_rng(seed)
    for _ in range(10_000):
        p = rng.uniform([-0.3, -0.3, -0.1], [0.3, 0.3, 0.4])
        pitch = rng.uniform(-90, 90)
        if lynxmotion.ik_explain(p, np.radians(pitch)).reason == reason:
            return widgets.ik_figure(p, pitch)
    raise AssertionError(f"no IK state with reason {reason} found")


# case -> (builder, animated, the public functions it draws with)
CASES = {
    "arm_figure": (arm, False, {"arm_figure", "setup_arm_axes", "draw_arm", "draw_frame"}),
    "configurations_figure": (configurations, False, {"configurations_figure"}),
    "workspace_figure": (workspace, False, {"workspace_figure"}),
    "count_maps_figure": (count_maps, False, {"count_maps_figure", "count_map"}),
    "profiles_figure": (profiles, False, {"profiles_figure"}),
    "paths_figure": (paths, False, {"paths_figure", "draw_spheres"}),
    "draw_parallel": (parallel_labelled, False, {"draw_parallel"}),
    "parallel_modes_figure": (parallel_modes, False, {"parallel_modes_figure"}),
    "assemblies_figure": (assemblies, False, {"assemblies_figure"}),
    "workspaces_figure": (workspaces, False, {"workspaces_figure"}),
    "singularity_figure": (singularities, False, {"singularity_figure"}),
    "pose_circle_figure": (pose_circles, False, {"pose_circle_figure", "draw_pose_circle"}),
    "bug paths (draw_world, draw_path, mode_legend)": (
        bug_paths,
        False,
        {"draw_world", "draw_path", "draw_shortest", "mode_legend"},
    ),
    "bug panels": (bug_panels, False, set()),
    "draw_scan": (bug_scan, False, {"draw_scan"}),
    "paths_grid_figure": (paths_grid, False, {"paths_grid_figure"}),
    "flowchart_figure": (flowcharts, False, {"flowchart_figure", "flowchart"}),
    "animate_arm": (arm_animation, True, {"animate_arm", "update_arm"}),
    "animate_workspace_sweep": (workspace_animation, True, {"animate_workspace_sweep"}),
    "animate_parallel": (parallel_animation, True, {"animate_parallel"}),
    "animate_bug": (bug_animation, True, {"animate_bug", "update_scan"}),
    "the IK panel (widgets.ik_figure)": (ik_panel, False, set()),
}
NOT_DRAWING = {"Animation", "animation_html"}  # the player: it shows what the others draw
#: figures made for the phone too (``style.for_phone``: one panel, or panels stacked, and the
#: figures read on a phone below), whose text must show at ``style.PHONE_PX`` or more on a
#: phone's column as well; the others (several panels side by side) are shown smaller there
FOR_PHONE = {
    "arm_figure",
    "configurations_figure",
    "workspace_figure",
    "profiles_figure",
    "paths_figure",
    "the IK panel (widgets.ik_figure)",
    "assemblies_figure",
    "parallel_modes_figure",
    "flowchart_figure",
}


def test_every_drawing_function_of_lib_is_drawn_here():
    public = {n for n in plotting.__all__ if callable(getattr(plotting, n))}
    covered = set().union(*(names for _, _, names in CASES.values()))
    assert public - NOT_DRAWING <= covered, sorted(public - NOT_DRAWING - covered)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("case", sorted(CASES))
def test_figure_is_readable_at_the_column_width(case, seed):
    build, animated, _ = CASES[case]
    fig = build(seed)
    try:
        found = check(fig, animated)
    finally:
        plt.close("all")
    assert not found["overlaps"], f"texts overlap: {found['overlaps']}"
    assert not found["over panels"], f"texts over another panel: {found['over panels']}"
    assert not found["under legends"], f"a legend covers texts: {found['under legends']}"
    assert not found["cut off"], f"texts over the frame's edge: {found['cut off']}"
    assert not found["small"], (
        f"texts under {style.FOOTNOTE_PX} px at the column's {style.COLUMN_PX} px: {found['small']}"
    )
    assert not found["legends"], f"a legend covers shares {found['legends']} of the data"
    if case in FOR_PHONE:
        assert not found["small on a phone"], (
            f"texts under {style.PHONE_PX} px on a phone's {style.PHONE_COLUMN_PX} px column:"
            f" {found['small on a phone']}"
        )


def test_the_figures_made_for_the_phone_are_figures_drawn_here():
    assert FOR_PHONE <= set(CASES), sorted(FOR_PHONE - set(CASES))


# ---------------------------------------------------------------------------------------------
# The panels' live figures, in states their controls reach

LIVE_PANELS = {
    "arm": lambda: widgets.arm_panel(),
    "ik": lambda: widgets.ik_panel(),
    "blend": lambda: widgets.blend_panel(),
    "parallel": lambda: widgets.parallel_panel(),
    "bug": None,  # the session's bug_panel (conftest), its runs shared
}
RANDOM_LIVE_STATES = {"arm": 6, "ik": 8, "blend": 6, "parallel": 8, "bug": 4}


def _control_values(control):
    """A control's every option, or a slider's every value on its grid."""
    if control.kind in ("select", "choice"):
        return list(control.options)
    n = round((control.hi - control.lo) / control.step)
    return [round(control.lo + k * control.step, 10) for k in range(n + 1)]


def live_states(panel, rng, n):
    """The panel's first state, each control at each option or at its ends (the others at
    their first values), and ``n`` states drawn at random on the controls' grids."""
    first = {c.name: c.value for c in panel.controls}
    states = [first]
    for c in panel.controls:
        values = _control_values(c)
        ends = values if c.kind in ("select", "choice") else [values[0], values[-1]]
        states += [{**first, c.name: v} for v in ends if v != first[c.name]]
    for _ in range(n):
        states.append(
            {c.name: (vs := _control_values(c))[rng.integers(len(vs))] for c in panel.controls}
        )
    return states


@pytest.mark.parametrize("name", sorted(LIVE_PANELS))
def test_live_panel_figure_is_readable_in_every_state_sampled(name, bug_panel):
    panel = bug_panel if name == "bug" else LIVE_PANELS[name]()
    plt.close("all")
    rng = np.random.default_rng(3)
    problems = []
    for state in live_states(panel, rng, RANDOM_LIVE_STATES[name]):
        fig = panel.draw(**state)
        found = check(fig)
        plt.close("all")
        wrong = {k: v for k, v in found.items() if k not in ("texts", "width") and v}
        if wrong:
            problems.append((state, wrong))
    assert not problems, f"{len(problems)} states: {problems[:3]}"


# ---------------------------------------------------------------------------------------------
# The book's own calls, read from its chapters

CHAPTERS = sorted((Path(__file__).parents[1] / "book" / "chapters").glob("*.ipynb"))


def _cells(path):
    """The code cells of a notebook, parsed (IPython's ``%`` and ``!`` lines left out)."""
    cells = json.loads(path.read_text())["cells"]
    for k, cell in enumerate(cells):
        if cell["cell_type"] != "code":
            continue
        lines = "".join(cell["source"]).splitlines()
        code = "\n".join(ln for ln in lines if not ln.lstrip().startswith(("%", "!")))
        yield k, ast.parse(code)


def _value(node, names):
    """The value of an argument written as a literal, a name assigned a literal earlier in
    the notebook, ``plotting.NAME``, or ``list(...)`` of one of those; ``None`` otherwise."""
    if isinstance(node, ast.Name):
        return names.get(node.id)
    if isinstance(node, ast.Attribute) and getattr(node.value, "id", None) == "plotting":
        return getattr(plotting, node.attr)
    if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "list" and node.args:
        found = _value(node.args[0], names)
        return None if found is None else list(found)
    try:
        return ast.literal_eval(node)
    except ValueError:
        return None


def book_calls(function):
    """Every call ``plotting.<function>(...)`` in the chapters, in order: ``(where, args,
    kwargs)``, where is ``"<notebook> cell <k>"``, args the positional values (``None`` for
    one not written as a literal) and kwargs the keywords written as literals, a ``**NAME``
    of a literal dict spread among them."""
    found = []
    for path in CHAPTERS:
        names = {}
        for k, tree in _cells(path):
            for node in ast.walk(tree):
                if isinstance(node, ast.Assign) and len(node.targets) == 1:
                    target = node.targets[0]
                    if isinstance(target, ast.Name):
                        value = _value(node.value, names)
                        if value is not None:
                            names[target.id] = value
            for node in ast.walk(tree):
                f = getattr(node, "func", None)
                if not (
                    isinstance(node, ast.Call)
                    and isinstance(f, ast.Attribute)
                    and f.attr == function
                    and getattr(f.value, "id", None) == "plotting"
                ):
                    continue
                kwargs = {}
                for kw in node.keywords:
                    value = _value(kw.value, names)
                    if kw.arg is None and isinstance(value, dict):
                        kwargs.update(value)
                    elif kw.arg is not None and value is not None:
                        kwargs[kw.arg] = value
                args = [_value(a, names) for a in node.args]
                found.append((f"{path.stem} cell {k}", args, kwargs))
    return found


def test_the_book_calls_are_found():
    flows = {where.split()[0] for where, _, _ in book_calls("flowchart_figure")}
    assert {"01_forward_kinematics", "04_parallel_robot", "05_tangent_bug"} <= flows
    views = book_calls("configurations_figure")
    assert {"elev", "azim"} <= set().union(*(kw for _, _, kw in views))


# ---------------------------------------------------------------------------------------------
# Figures read on a phone: the flowcharts and the six-assembly figure, laid out so narrow that
# a 390 px window hardly shrinks them


def phone_text_px(fig):
    """The smallest text of ``fig`` as a 390 px window draws it [CSS px]: its font size in
    pixels (pt x dpi / 72) times the scale of the page's image, the phone's column over the
    image's width (1 when the image is narrower)."""
    texts, _ = draw(fig)
    width = displayed_width(fig, animated=False)
    return min(displayed_px(t, fig, width, style.PHONE_COLUMN_PX) for t, _ in texts)


BOOK_FLOWCHARTS = [(where, args, kw) for where, args, kw in book_calls("flowchart_figure")]


@pytest.mark.parametrize(
    "where, args, kwargs", BOOK_FLOWCHARTS, ids=[c[0] for c in BOOK_FLOWCHARTS]
)
def test_the_book_flowcharts_read_on_a_phone(where, args, kwargs):
    (steps,) = args
    assert steps is not None, f"{where}: the steps are not written as a literal"
    fig, _ = plotting.flowchart_figure(steps, **kwargs)
    try:
        found, at_column = phone_text_px(fig), check(fig)
    finally:
        plt.close("all")
    assert found >= READ_ON_PHONE_PX, f"{where}: text at {found:.1f} px on a phone"
    assert not at_column["small"], f"{where}: small at the column: {at_column['small']}"
    assert not at_column["overlaps"], f"{where}: texts overlap: {at_column['overlaps']}"


def _random_flow(rng):
    """Steps of a flowchart drawn with ``rng``: one to twelve steps of 1 to 60 words, up to
    four loops back and up to two exits, the words from a mix of short and long ones."""
    words = "a the arm joint frame axis step test every leg reaches angle solution".split()
    words += ["d_followed", "atan2(PP_i - PB_i)", "(eqs 2.11-2.13, corrected: E10)"]
    steps = [{"text": "start: " + " ".join(rng.choice(words, 3)), "kind": "terminal"}]
    for _ in range(int(rng.integers(1, 12))):
        text = " ".join(rng.choice(words, int(rng.integers(1, 61))))
        kind = rng.choice(["step", "step", "decision", "exit"])
        if kind == "step" or len(steps) < 2:
            steps.append({"text": text})
        elif kind == "decision":
            steps.append(
                {"text": text + "?", "kind": "decision", "no": int(rng.integers(1, len(steps)))}
            )
        else:
            no = "stop: " + " ".join(rng.choice(words, int(rng.integers(1, 15))))
            steps.append({"text": text + "?", "kind": "decision", "no": no})
    steps.append({"text": "end", "kind": "terminal"})
    return steps


@pytest.mark.parametrize("seed", range(12))
def test_generated_flowcharts_read_on_a_phone(seed):
    rng = np.random.default_rng(seed)
    steps = _random_flow(rng)
    title = " ".join(rng.choice(["flowchart", "of", "the", "procedure", "(report §1.1.1)"], 12))
    fig, _ = plotting.flowchart_figure(steps, title=title)
    try:
        found = phone_text_px(fig)
    finally:
        plt.close("all")
    assert found >= READ_ON_PHONE_PX, f"text at {found:.1f} px on a phone"


#: the multi-panel figures read on a phone (chapter 4's working and assembly modes)
READ_ON_PHONE = {"assemblies_figure": assemblies, "parallel_modes_figure": parallel_modes}


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("case", sorted(READ_ON_PHONE))
def test_the_panels_read_on_a_phone(case, seed):
    fig = READ_ON_PHONE[case](seed)
    try:
        found = phone_text_px(fig)
    finally:
        plt.close("all")
    assert found >= READ_ON_PHONE_PX, f"text at {found:.1f} px on a phone"


# ---------------------------------------------------------------------------------------------
# No axis label over a tick label


def labels_on_ticks(fig):
    """Pairs (axis label, tick label) of ``fig`` whose boxes as drawn meet (each shrunk by the
    tolerance): every axis's name against every tick label drawn in the figure, 3-D axes
    included (their texts measured while they are drawn, at their projected place)."""
    texts, _ = draw(fig)
    drawn = {id(t): (t, b) for t, b in texts}
    labels, ticks = [], []
    for ax in fig.axes:
        axes = [ax.xaxis, ax.yaxis] + ([ax.zaxis] if ax.name == "3d" else [])
        for axis in axes:
            if id(axis.label) in drawn:
                labels.append(drawn[id(axis.label)])
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                ticks += [drawn[id(t)] for t in (tick.label1, tick.label2) if id(t) in drawn]
    t = TOLERANCE_PX
    return [
        (label.get_text(), tick.get_text())
        for label, a in labels
        for tick, b in ticks
        if min(a.x1, b.x1) - max(a.x0, b.x0) > 2 * t and min(a.y1, b.y1) - max(a.y0, b.y0) > 2 * t
    ]


def _views():
    """The 3-D figures as the chapters call them (their views and sizes), drawn with this
    module's postures and paths."""
    cases = []
    for where, _, kw in book_calls("configurations_figure"):
        kw = {k: v for k, v in kw.items() if k not in ("faded",)}
        for seed in SEEDS:
            qs = _postures(20 + seed, 2 + seed)
            labels = [f"set {k}" for k in range(1, len(qs) + 1)]
            cases.append(
                (
                    f"{where}, seed {seed}",
                    lambda qs=qs, labels=labels, kw=kw: plotting.configurations_figure(
                        qs, labels, **kw
                    )[0],
                )
            )
    for where, _, kw in book_calls("arm_figure"):
        for seed in SEEDS:
            q = _postures(30 + seed, 1)[0]
            cases.append(
                (f"{where}, seed {seed}", lambda q=q, kw=kw: plotting.arm_figure(q, **kw)[0])
            )
    for where, _, kw in book_calls("paths_figure"):
        for seed in SEEDS:
            via, q = _via(seed)
            paths = {"rest to rest": lynxmotion.position(trajectory.via_points(q, mode="rest").q)}
            cases.append(
                (
                    f"{where}, seed {seed}",
                    lambda p=paths, v=via, kw=kw: plotting.paths_figure(p, v, **kw)[0],
                )
            )
    return cases


VIEWS = _views()


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("case", sorted(CASES))
def test_no_axis_label_over_a_tick_label(case, seed):
    build, _, _ = CASES[case]
    fig = build(seed)
    try:
        found = labels_on_ticks(fig)
    finally:
        plt.close("all")
    assert not found, f"axis labels over tick labels: {found}"


@pytest.mark.parametrize("where, build", VIEWS, ids=[w for w, _ in VIEWS])
def test_no_axis_label_over_a_tick_label_in_the_book_views(where, build):
    fig = build()
    try:
        found = labels_on_ticks(fig)
    finally:
        plt.close("all")
    assert not found, f"{where}: axis labels over tick labels: {found}"


def main(out):
    """Save every case as the page's image and print what the checks find."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for case in sys.argv[2:] or CASES:
        build, animated, _ = CASES[case]
        rows = []
        for seed in SEEDS:
            fig = build(seed)
            found = check(fig, animated)
            name = case.split(" (")[0].replace(" ", "_")
            fig.savefig(out / f"{name}-{seed}.png", bbox_inches=None if animated else "tight")
            plt.close("all")
            rows.append(
                f"{len(found['overlaps'])} overlaps, {len(found['over panels'])} over panels, "
                f"{len(found['cut off'])} cut off, "
                f"{len(found['small'])} of "
                f"{found['texts']} texts small, legends over {found['legends'] or 0}"
            )
            if found["overlaps"] or found["over panels"] or found["cut off"]:
                rows[-1] += f" {found['overlaps'][:4]} {found['over panels'][:4]}"
                rows[-1] += f" {found['cut off'][:4]}"
        print(f"{case}:\n    " + "\n    ".join(rows), flush=True)


if __name__ == "__main__":
    main(sys.argv[1])
