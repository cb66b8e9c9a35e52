"""Drawing the planar 3-RRR robot: its legs and platform, its working modes, the assembly
modes of one set of angles, its constant-orientation workspaces, its type-2 singular curves,
the circles of poses of the forward kinematics' continuum case, and its animation."""

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import MaxNLocator

from lib import parallel
from lib.plotting.player import Animation
from lib.plotting.style import READ_ON_PHONE_PX, for_phone

LEG_COLOURS = ("tab:blue", "tab:orange", "tab:green")  # legs A, B, C
PLATFORM_COLOUR = "0.55"


def _parallel_segments(robot, pose, mode):
    """Active angles (3,), elbows (3, 2) and platform joints (3, 2) of one pose and mode."""
    legs = robot.ik(pose, mode=mode)
    return legs.theta, legs.elbows, robot.platform(pose)


def draw_parallel(ax, robot, pose, mode=(0, 0, 0), *, labels=False, faded=False):
    """Draw the planar 3-RRR at ``pose`` (x, y [mm], alpha [rad]) in working ``mode``.

    Base triangle (outline), legs (proximal thick, distal thin, one colour per leg), active
    joints (squares), passive joints (circles) and the platform (grey). With ``labels`` the
    joints, link lengths, r and alpha are named as in Fig 2.1. Returns a dict of artists.
    """
    theta, M, P = _parallel_segments(robot, pose, mode)
    B = robot.base
    fade = 0.25 if faded else 1.0
    art = {
        "base": ax.fill(*B.T, facecolor="none", edgecolor="0.3", lw=1.2, ls="--", alpha=fade)[0],
        "platform": ax.fill(
            *P.T, facecolor=PLATFORM_COLOUR, edgecolor="0.2", lw=1.2, alpha=0.6 * fade
        )[0],
        "legs": [],
    }
    for i in range(3):
        (prox,) = ax.plot(
            *np.stack([B[i], M[i]]).T,
            color=LEG_COLOURS[i],
            lw=3.5,
            alpha=fade,
            solid_capstyle="round",
        )
        (dist,) = ax.plot(*np.stack([M[i], P[i]]).T, color=LEG_COLOURS[i], lw=1.8, alpha=fade)
        art["legs"].append((prox, dist))
    art["active"] = ax.scatter(*B.T, marker="s", s=45, color="k", zorder=5, alpha=fade)
    art["passive"] = ax.scatter(
        *np.concatenate([M, P]).T, s=28, facecolor="white", edgecolor="k", zorder=5, alpha=fade
    )
    if labels:
        centre = np.asarray(pose[:2])
        ax.plot(*centre, "k+", ms=9)
        for i, leg in enumerate(parallel.LEGS):
            beside = [(-16, -12), (16, -12), (20, 4)][i]  # below the base, right of the top
            ax.annotate(
                f"$PB_{i + 1}$",
                B[i],
                xytext=beside,
                textcoords="offset points",
                ha="center",
                va="center",
            )
            ax.annotate(f"$M_{i + 1}$", M[i], xytext=(6, 6), textcoords="offset points")
            ax.annotate(
                f"$PP_{i + 1}$",
                P[i],
                xytext=-14 * (P[i] - centre) / robot.r,
                textcoords="offset points",
                ha="center",
                va="center",
            )
            for (a, b), name in (((B[i], M[i]), f"$S_{leg}$"), ((M[i], P[i]), "$L$")):
                u = (b - a) / np.linalg.norm(b - a)
                ax.annotate(
                    name,
                    (a + b) / 2,
                    xytext=11 * np.array([-u[1], u[0]]),
                    textcoords="offset points",
                    color=LEG_COLOURS[i],
                    ha="center",
                    va="center",
                )
            arc = np.linspace(0.0, theta[i], 30) if i == 0 else None
            if arc is not None:  # the active angle of leg A, from the x axis
                ax.plot(*(B[0][:, None] + 45 * np.stack([np.cos(arc), np.sin(arc)])), "k", lw=0.8)
                ax.annotate(
                    r"$\theta_1$",
                    B[0] + 55 * np.array([np.cos(theta[0] / 2), np.sin(theta[0] / 2)]),
                )
        ax.plot(*np.stack([centre, P[0]]).T, "k:", lw=1)
        ax.annotate("$r$", (centre + P[0]) / 2, xytext=(2, 6), textcoords="offset points")
        ax.annotate(
            rf"$\alpha$ = {np.degrees(pose[2]):.0f}$^\circ$",
            centre,
            xytext=(8, -4),
            textcoords="offset points",
        )
    ax.set(aspect="equal", xlabel="x [mm]", ylabel="y [mm]")
    return art


@for_phone(px=READ_ON_PHONE_PX + 1)
def parallel_modes_figure(robot, pose, *, title=None, cols=2, figsize=None):
    """The pose drawn in each of the eight working modes, one panel per mode (Fig 2.3): two
    panels a row by default, in a figure narrow enough that a phone's column shows its text
    at ``READ_ON_PHONE_PX`` or more (:func:`assemblies_figure`)."""
    if int(cols) < 1:
        raise ValueError(f"cols must be 1 or more, got {cols!r}")
    cols = min(int(cols), len(parallel.MODES))
    rows = -(-len(parallel.MODES) // cols)
    fig, axes = plt.subplots(
        rows,
        cols,
        figsize=figsize or (2.2 * cols, 1.85 * rows + 0.5),
        sharex=True,
        sharey=True,
        layout="constrained",
        squeeze=False,
    )
    for ax, mode in zip(axes.flat, parallel.MODES, strict=False):
        draw_parallel(ax, robot, pose, mode)
        ax.set_title(f"mode {parallel.mode_label(mode)}", fontsize="medium")
        ax.set(xlabel="", ylabel="")  # the panels share the limits that hold every elbow
        ax.xaxis.set_major_locator(MaxNLocator(nbins=2, steps=[1, 2, 2.5, 5, 10]))
        ax.yaxis.set_major_locator(MaxNLocator(nbins=2, steps=[1, 2, 2.5, 5, 10]))
    for ax in axes.flat[len(parallel.MODES) :]:
        ax.set_visible(False)
    fig.supxlabel("x [mm]")
    fig.supylabel("y [mm]")
    if title:
        fig.suptitle(title, wrap=True)
    return fig, axes


# the trimmed image is 0.2 in wider than the figure: a pixel more asked of the font keeps the
# text at READ_ON_PHONE_PX on the phone
@for_phone(px=READ_ON_PHONE_PX + 1)
def assemblies_figure(robot, poses, theta, *, cols=2, figsize=None):
    """The assembly modes ``poses`` (k, 3) of one set of actuated angles ``theta`` (3,) [rad]
    (:meth:`lib.parallel.Planar3RRR.fk`), one panel each, titled with its number, its working
    mode and its alpha; returns ``(fig, axes)``.

    Two panels a row by default, in a figure narrow enough (4.4 in) that a phone's column
    hardly shrinks it: its titles and ticks show at ``READ_ON_PHONE_PX`` or more there, as at
    the laptop's column. Raises ``ValueError`` for no poses, poses not (k, 3), or ``cols``
    under 1.
    """
    poses = np.asarray(poses, dtype=float)
    if poses.ndim != 2 or poses.shape[1] != 3 or not len(poses):
        raise ValueError(f"poses must be (k, 3) with k >= 1, got shape {poses.shape}")
    if int(cols) < 1:
        raise ValueError(f"cols must be 1 or more, got {cols!r}")
    cols = min(int(cols), len(poses))
    rows = -(-len(poses) // cols)
    fig, axes = plt.subplots(
        rows,
        cols,
        figsize=figsize or (2.2 * cols, 2.3 * rows),
        sharex=True,
        sharey=True,
        layout="constrained",
        squeeze=False,
    )
    for k, (ax, pose) in enumerate(zip(axes.flat, poses, strict=False), 1):
        mode = robot.working_mode(pose, theta)
        draw_parallel(ax, robot, pose, mode)
        ax.set_title(
            f"#{k}: mode {parallel.mode_label(mode)}\n"
            + rf"$\alpha$ = {np.degrees(pose[2]):.1f}$^\circ$",
            fontsize="medium",
        )
        ax.set(xlabel="", ylabel="")  # the panels share the limits that hold every elbow
        ax.xaxis.set_major_locator(MaxNLocator(nbins=2, steps=[1, 2, 2.5, 5, 10]))
        ax.yaxis.set_major_locator(MaxNLocator(nbins=2, steps=[1, 2, 2.5, 5, 10]))
    for ax in axes.flat[len(poses) :]:
        ax.set_visible(False)
    fig.supxlabel("x [mm]")
    fig.supylabel("y [mm]")
    return fig, axes


def workspaces_figure(robot, workspaces, alphas, *, cols=None, figsize=None):
    """Constant-orientation workspaces side by side (Fig 2.4), the base drawn in each.

    ``workspaces`` are :class:`lib.parallel.Workspace` objects for the orientations
    ``alphas`` [rad]; each panel is titled with alpha and the area. ``cols`` panels a row
    (all in one row up to five).
    """
    n = len(workspaces)
    cols = cols or (n if n <= 5 else 4)
    rows = -(-n // cols)
    fig, axes = plt.subplots(
        rows,
        cols,
        figsize=figsize or (3.0 * cols, 3.0 * rows),
        sharex=True,
        sharey=True,
        layout="constrained",
        squeeze=False,
    )
    B = np.vstack([robot.base, robot.base[:1]])
    for ax, ws, alpha in zip(axes.flat, workspaces, alphas, strict=False):
        ax.imshow(
            np.where(ws.mask, 1.0, np.nan),
            origin="lower",
            extent=ws.extent,
            cmap="Blues",
            vmin=0,
            vmax=1.4,
            interpolation="nearest",
        )
        ax.plot(*B.T, color="0.3", lw=1, ls="--")
        ax.scatter(*robot.base.T, marker="s", s=20, color="k")
        ax.set_title(  # two lines, so that neighbouring panels' titles never meet
            rf"$\alpha$ = {np.degrees(alpha):.0f}$^\circ$" + f"\n{ws.area / 100:.0f} cm$^2$"
        )
        ax.set(aspect="equal", xlim=(-40, robot.R + 40), ylim=(-40, robot.R * 0.866 + 40))
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    for ax in axes[:, 0]:
        ax.set_ylabel("y [mm]")
    for ax in axes[-1]:
        ax.set_xlabel("x [mm]")
    return fig, axes


def singularity_figure(robot, alpha, *, resolution=2.0, figsize=(10.0, 5.6)):
    """det A over the workspace at ``alpha`` for each working mode, the curve det A = 0 in black.

    Blue and red are the two signs of the normalised det A
    (:meth:`lib.parallel.Planar3RRR.singularity_map`); the
    workspace boundary is where det B = 0.
    """
    fig, axes = plt.subplots(2, 4, figsize=figsize, sharex=True, sharey=True, layout="constrained")
    B = np.vstack([robot.base, robot.base[:1]])
    for ax, mode in zip(axes.flat, parallel.MODES, strict=True):
        sm = robot.singularity_map(alpha, mode, resolution)
        ws, det_a = sm.workspace, sm.det_a
        image = ax.imshow(
            det_a,
            origin="lower",
            extent=ws.extent,
            cmap="RdBu",
            vmin=-1,
            vmax=1,
            interpolation="nearest",
        )
        X, Y = np.meshgrid(ws.x, ws.y)
        if np.nanmin(det_a) < 0 < np.nanmax(det_a):
            ax.contour(X, Y, np.ma.masked_invalid(det_a), levels=[0.0], colors="k", linewidths=1.2)
        ax.plot(*B.T, color="0.3", lw=1, ls="--")
        ax.set_title(f"mode {parallel.mode_label(mode)}")
        ax.set(aspect="equal", xlim=(-40, robot.R + 40), ylim=(-40, robot.R * 0.866 + 40))
    fig.colorbar(image, ax=list(axes.flat), label="det A (normalised)", shrink=0.8)
    fig.suptitle(rf"type-2 singularities at $\alpha$ = {np.degrees(alpha):.0f}$^\circ$")
    return fig, axes


def draw_pose_circle(ax, robot, circle, n_poses=4):
    """Draw a continuum of forward-kinematics poses (a :class:`lib.parallel.PoseCircle`):
    the circle of platform centres (dashed) about its centre Q, and the robot at ``n_poses``
    poses evenly round it with the actuators locked at ``circle.theta`` (the first drawn
    solid, the others faded): the platform translates at the fixed orientation alpha, its
    distal links parallel. Returns a dict of artists ("circle", "centre", "poses")."""
    if not isinstance(circle, parallel.PoseCircle):
        raise TypeError(f"circle must be a PoseCircle, got {type(circle).__name__}")
    t = np.linspace(0.0, 2 * np.pi, 181)
    ring = circle.centre + circle.radius * np.stack([np.cos(t), np.sin(t)], axis=-1)
    art = {"circle": ax.plot(*ring.T, color="tab:red", lw=1.2, ls="--", zorder=4)[0]}
    art["centre"] = ax.plot(*circle.centre, "x", color="tab:red", ms=8, zorder=6)[0]
    art["poses"] = []
    for k, pose in enumerate(circle.poses(n_poses)):
        mode = robot.working_mode(pose, circle.theta)
        art["poses"].append(draw_parallel(ax, robot, pose, mode, faded=k > 0))
        ax.plot(*pose[:2], "k+", ms=8, zorder=6)
    ax.set(aspect="equal", xlabel="x [mm]", ylabel="y [mm]")
    return art


def pose_circle_figure(robot, circles=None, *, n_poses=4, figsize=(10.0, 5.0)):
    """One panel per continuum of poses of ``robot`` (``circles``, by default
    ``robot.pose_circles()``), each titled with its locked angles and orientation alpha.
    Returns ``(fig, axes)``."""
    circles = robot.pose_circles() if circles is None else list(circles)
    if not circles:
        raise ValueError("circles must hold at least one PoseCircle: the robot has none")
    fig, axes = plt.subplots(
        1, len(circles), figsize=figsize, sharex=True, sharey=True, layout="constrained"
    )
    for ax, circle in zip(np.atleast_1d(axes), circles, strict=True):
        draw_pose_circle(ax, robot, circle, n_poses)
        angles = ", ".join(f"{a:.2f}" for a in np.degrees(circle.theta))
        ax.set_title(
            f"theta = ({angles}) deg\nalpha = {np.degrees(circle.alpha):.2f} deg, fixed",
            fontsize="medium",
        )
    return fig, np.atleast_1d(axes)


def animate_parallel(robot, poses, mode=(0, 0, 0), *, interval=120, figsize=(4.8, 4.4), dpi=72):
    """Animate the planar 3-RRR through ``poses`` (N, 3) in one working mode, tracing the centre.

    Every pose must be reachable; the title shows the three active angles in degrees.
    """
    poses = np.asarray(poses, dtype=float)
    fig, ax = plt.subplots(figsize=figsize, dpi=dpi)
    art = draw_parallel(ax, robot, poses[0], mode)
    (trace,) = ax.plot([], [], color="k", lw=0.8, ls=":")
    ax.set(xlim=(-40, robot.R + 40), ylim=(-40, robot.R * 0.866 + 40))
    title = ax.set_title("")

    def step(k):
        theta, M, P = _parallel_segments(robot, poses[k], mode)
        for i, (prox, dist) in enumerate(art["legs"]):
            prox.set_data(*np.stack([robot.base[i], M[i]]).T)
            dist.set_data(*np.stack([M[i], P[i]]).T)
        art["platform"].set_xy(P)
        art["passive"].set_offsets(np.concatenate([M, P]))
        trace.set_data(*poses[: k + 1, :2].T)
        title.set_text("theta = (" + ", ".join(f"{a:6.1f}" for a in np.degrees(theta)) + ") deg")
        return [trace, title]

    fig.tight_layout()
    anim = Animation(fig, step, frames=len(poses), interval=interval)
    label = mode if isinstance(mode, str) else parallel.mode_label(mode)
    anim.alt = (
        f"Animation of the planar 3-RRR robot through {len(poses)} poses in working mode "
        f"{label}, the platform centre's trace dotted, the title giving the three active "
        "angles"
    )
    return anim
