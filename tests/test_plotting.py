import base64
import io
import re

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest
from numpy.testing import assert_allclose
from PIL import Image

from lib import bug, lynxmotion, parallel, plotting, widgets


def player_images(anim):
    """The player's HTML and the frames it holds, decoded; each has the animation's size."""
    html = plotting.animation_html(anim).data
    frames = plotting.player.player_frames(html)
    assert [data for data, _ in frames] == anim.frames
    images = [Image.open(io.BytesIO(data)) for data, _ in frames]
    assert {im.format for im in images} == {anim.format.upper()}
    assert {im.size for im in images} == {anim.size}
    return html, [np.asarray(im.convert("RGB")) for im in images]


def test_draw_arm_puts_the_links_through_the_frame_origins():
    fig = plt.figure()
    ax = plotting.setup_arm_axes(fig.add_subplot(projection="3d"))
    artists = plotting.draw_arm(ax, np.radians([30, 60, -40, -50, 10]))
    q = np.radians([-20, 120, -90, -30, 0])
    plotting.update_arm(artists, q)
    xs, ys, zs = artists["links"].get_data_3d()
    assert_allclose(np.stack([xs, ys, zs], -1), lynxmotion.frames(q)[:, :3, 3])
    assert len(artists["frames"]) == 6
    assert [t[3].get_text() for t in artists["frames"]] == [f"{{{i}}}" for i in range(6)]
    # the z axis triad of the tool frame points along the approach vector
    z5 = np.stack(artists["frames"][5][2].get_data_3d(), -1)
    assert_allclose(z5[1] - z5[0], 0.04 * lynxmotion.fk(q)[:3, 2], atol=1e-12)
    plt.close(fig)


def test_animation_has_one_frame_per_configuration_and_moves_the_arm():
    path = np.radians(np.linspace([0, 90, -90, -45, 0], [60, 45, -30, -60, 0], 4))
    anim = plotting.animate_arm(path, dpi=72, figsize=(5.4, 5.0))
    assert not plt.get_fignums()  # the figure is closed, so no stray still is shown
    assert anim.size == (int(5.4 * 72), 360)  # matplotlib rounds pixels down
    html, images = player_images(anim)
    assert len(images) == 4
    # every step draws something new, and the arm moves more than the lossy coding blurs
    for a, b in zip(images, images[1:], strict=False):
        assert np.abs(a.astype(int) - b.astype(int)).max() > 100
    assert 'alt="Animation of the AL5B arm through 4 postures, the gripper point' in html
    # the first frame is the image the page shows before any script runs
    first = re.search(r'<img src="data:image/\w+;base64,([^"]+)"', html).group(1)
    assert plotting.player.player_frames(html)[0][0] == base64.b64decode(first)


def test_the_player_names_every_control_and_labels_every_slider():
    fig, ax = plt.subplots(figsize=(1.0, 1.0), dpi=30)
    anim = plotting.Animation(fig, lambda k: ax.set_xlim(0, k + 1), frames=7, interval=90)
    html = plotting.animation_html(anim).data
    buttons = re.findall(
        r'<button type="button" data-act="(\w+)" title="([^"]+)" '
        r'aria-label="([^"]+)">',
        html,
    )
    assert [act for act, _, _ in buttons] == ["first", "previous", "play", "next", "last"]
    assert all(title == name for _, title, name in buttons)
    ranges = re.findall(
        r'<input type="range" class="anim-(\w+)" id="([^"]+)" min="0" '
        r'max="(\d+)"',
        html,
    )
    assert [(kind, int(top)) for kind, _, top in ranges] == [
        ("frame", 6),
        ("speed", len(plotting.player.SPEEDS) - 1),
    ]
    for _, ident, _ in ranges:
        assert re.search(f'<label for="{ident}">\\w+</label>', html)
    assert len(set(re.findall(r'id="(book-anim-\d+)"', html))) == 1  # one player, one id
    assert html.count("<script") == 2  # the frames and the player, nothing fetched


def test_animation_refuses_no_frames_and_unknown_formats():
    fig, _ = plt.subplots()
    with pytest.raises(ValueError, match="frames must be at least 1"):
        plotting.Animation(fig, lambda k: None, frames=0)
    with pytest.raises(ValueError, match="format must be one of"):
        plotting.Animation(fig, lambda k: None, frames=1, format="gif")
    plt.close(fig)


def test_arm_panel_rejects_start_outside_the_limits():
    with pytest.raises(ValueError, match=r"q0_deg\[1\]"):
        widgets.arm_panel((0, -30, 0, -45, 0))
    panel = widgets.arm_panel((30, 90, -60, -60, 0))
    assert [s.value for s in panel.children[0].children] == [30, 90, -60, -60, 0]
    plt.close("all")


def test_ik_panel_builds_with_snapped_sliders():
    panel = widgets.ik_panel(target=(0.1, 0.0, 0.35), pitch_deg=10)
    x, y, z, pitch = panel.children[0].children
    assert (x.value, y.value, z.value, pitch.value) == (0.1, 0.0, 0.35, 10)
    for s in (x, y, z):  # limits are multiples of the step, so nothing snaps
        assert abs(round(s.min / s.step) * s.step - s.min) < 1e-12
        assert abs(round(s.max / s.step) * s.step - s.max) < 1e-12
    plt.close("all")


def test_count_map_colours_each_count():
    counts = np.array([[0, 1], [2, 4]])
    fig, axes = plotting.count_maps_figure(
        [{"counts": counts, "extent": (0, 1, 0, 1), "title": "t"}]
    )
    image = axes[0].images[0]
    colours = image.to_rgba(image.get_array())
    assert len({tuple(c) for c in colours.reshape(-1, 4)}) == 4  # four counts, four colours
    plt.close(fig)


def test_draw_parallel_joins_base_elbow_and_platform_in_the_chosen_mode():
    robot = parallel.Planar3RRR()
    pose = (300.0, 180.0, np.radians(15))
    elbows = robot.ik(pose).elbows
    fig, ax = plt.subplots()
    art = plotting.draw_parallel(ax, robot, pose, "+-+", labels=True)
    P = robot.platform(pose)
    for i, (prox, dist) in enumerate(art["legs"]):
        m = elbows[i, 1 if i == 1 else 0]
        assert_allclose(np.stack(prox.get_data(), -1), [robot.base[i], m])
        assert_allclose(np.stack(dist.get_data(), -1), [m, P[i]])
    assert_allclose(art["platform"].get_xy()[:3], P)
    plt.close(fig)


def test_parallel_animation_moves_the_legs_and_panel_names_unreachable_legs():
    robot = parallel.Planar3RRR()
    c = robot.centroid
    poses = np.array([[c[0], c[1], 0.0], [c[0] + 30, c[1], 0.0], [c[0], c[1] + 30, 0.1]])
    _, images = player_images(plotting.animate_parallel(robot, poses))
    assert len({im.tobytes() for im in images}) == 3
    with pytest.raises(ValueError, match=r"pose0 = \(0, 0, 0\) is out of reach"):
        widgets.parallel_panel(robot, pose0=(0, 0, 0))
    panel = widgets.parallel_panel(robot)
    x, y, alpha, mode = panel.children[0].children
    assert (x.value, y.value, alpha.value, mode.value) == (250, 145, 0, "+++")
    assert len(mode.options) == 8
    plt.close("all")


def test_draw_path_colours_each_segment_by_its_mode_and_marks_switches():
    world = bug.trap_world()
    result = bug.tangent_bug(world.obstacles, world.start, world.goal, sensor_range=1.0)
    fig, ax = plt.subplots()
    plotting.draw_world(ax, world, safety=0.1)
    plotting.draw_path(ax, result)
    lines = ax.collections[-1]
    assert len(lines.get_segments()) == len(result.modes)
    colours = [tuple(c) for c in lines.get_colors()]
    expected = [matplotlib.colors.to_rgba(plotting.MODE_COLOURS[m]) for m in result.modes]
    assert colours == expected
    assert len(set(colours)) == 2  # both modes occur in the trap
    switch_marks = ax.lines[-1].get_xydata()
    assert_allclose(switch_marks, result.path[result.switches])
    plt.close(fig)


def test_bug_animation_and_panel(bug_runs):  # the panel's runs shared (conftest)
    world = bug.report_world()
    result = bug.tangent_bug(world.obstacles, world.start, world.goal, sensor_range=1.0)
    _, images = player_images(plotting.animate_bug(world, result, sensor_range=1.0, frames=4))
    assert len({im.tobytes() for im in images}) == 4
    with pytest.raises(ValueError, match="sensor_range must be one of"):
        widgets.bug_panel(sensor_range="7")
    panel = widgets.bug_panel(world="trap", planner="Bug2")
    world_menu, planner, sensor_range, step = panel.children[0].children
    assert (world_menu.value, planner.value, sensor_range.value, step.value) == (
        "trap",
        "Bug2",
        "1",
        0.05,
    )
    plt.close("all")


def test_flowchart_draws_one_node_per_step_and_checks_its_steps():
    from matplotlib.patches import Polygon

    steps = [
        {"text": "start", "kind": "terminal"},
        {"text": "a step"},
        {"text": "reach?", "kind": "decision", "no": "stop"},
        {"text": "more?", "kind": "decision", "no": 1},
        {"text": "end", "kind": "terminal"},
    ]
    fig, ax = plt.subplots()
    artists = plotting.flowchart(ax, steps)
    assert len(artists["nodes"]) == 5
    assert [isinstance(n, Polygon) for n in artists["nodes"]] == [False, False, True, True, False]
    labels = [t.get_text() for t in artists["texts"]]
    names = {s["text"] for s in steps}
    assert [s["text"] for s in steps] == [lab for lab in labels if lab in names]
    assert "stop" in labels
    assert labels.count("no") == 2
    assert labels.count("yes") == 2
    for bad, match in [
        ([{"text": "x", "kind": "oval"}], "kind"),
        ([{"text": "x", "kind": "decision"}], "no"),
        ([{"text": "x", "kind": "decision", "no": 0}], "earlier"),
    ]:
        with pytest.raises(ValueError, match=match):
            plotting.flowchart(ax, bad)
    plt.close(fig)


def test_tangent_bug_flowchart_draws_with_separate_loop_lanes():
    fig, ax = plt.subplots()
    artists = plotting.flowchart(ax, plotting.TANGENT_BUG_FLOW)
    assert len(artists["nodes"]) == len(plotting.TANGENT_BUG_FLOW)
    lanes = [line.get_xdata()[1] for line in artists["arrows"] if hasattr(line, "get_xdata")]
    assert len(lanes) == 3
    assert len(set(lanes)) == 3  # three loops back, none drawn over another
    plt.close(fig)


def test_the_arm_drawing_draws_the_arm_it_is_given():
    import dataclasses

    longer = dataclasses.replace(lynxmotion.AL5B, a4=0.15)
    q = np.radians([20, 70, -40, -60, 0])
    fig = plt.figure()
    ax = plotting.setup_arm_axes(fig.add_subplot(projection="3d"), arm=longer)
    assert ax.get_zlim()[1] == pytest.approx(0.1 + 0.35)
    artists = plotting.draw_arm(ax, q, show_frames=False, arm=longer)
    drawn = np.array(artists["links"].get_data_3d()).T
    np.testing.assert_allclose(drawn, longer.frames(q)[:, :3, 3], atol=1e-12)
    plotting.update_arm(artists, q + 0.1)
    drawn = np.array(artists["links"].get_data_3d()).T
    np.testing.assert_allclose(drawn, longer.frames(q + 0.1)[:, :3, 3], atol=1e-12)
    plt.close(fig)
