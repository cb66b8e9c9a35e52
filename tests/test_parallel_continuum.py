"""The forward kinematics' continuum case: actuated angles at which the three circles that
hold the platform's centre coincide, so the platform translates on a circle of radius L at a
fixed orientation. Checked on Table 2.1's robot against a closed form, on seeded generated
robots, and in other units; drawn by lib.plotting.pose_circle_figure."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from lib import dh, plotting  # noqa: E402
from lib.parallel import Planar3RRR, PoseCircle  # noqa: E402

ROBOT = Planar3RRR()


def closed_form_alphas(robot):
    """Table 2.1's robot is symmetric: the circles coincide at the base's centroid G, where
    |(PB_i - G) + r u_i| = S with |PB_i - G| = R / sqrt(3) and the angle between them
    alpha + 180 deg: cos(alpha) = (d^2 + r^2 - S^2) / (2 d r)."""
    d, r, S = robot.R / np.sqrt(3.0), robot.r, robot.S[0]
    a = np.arccos((d * d + r * r - S * S) / (2 * d * r))
    return np.array([-a, a])


def robots(n, seed=33):
    """Seeded generated robots: three proximal lengths, L, r and R of various sizes."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield Planar3RRR(
            S=tuple(rng.uniform(80, 260, 3)),
            L=rng.uniform(60, 200),
            r=rng.uniform(40, 200),
            R=rng.uniform(250, 700),
        )


def check_circle(robot, circle, n=48):
    poses = circle.poses(n)
    assert np.all(poses[:, 2] == circle.alpha)  # a fixed orientation: it translates
    assert circle.radius == robot.L
    # every pose on the circle closes the three loops
    assert robot.loop_residuals(poses, circle.theta).max() < robot.fk_tol
    # the distal links are parallel: the same vector on every leg, the centre minus Q
    links = robot.platform(poses) - robot.elbows(circle.theta)
    assert np.abs(links - links[:, :1]).max() < 1e-9 * robot.L
    # the forward kinematics refuses these angles by name
    with pytest.raises(ValueError, match="admits a continuum of poses"):
        robot.fk(circle.theta)


def test_table_2_1s_robot_has_the_two_circles_of_the_closed_form():
    circles = ROBOT.pose_circles()
    alphas = np.array([c.alpha for c in circles])
    assert np.abs(alphas - closed_form_alphas(ROBOT)).max() < 1e-12
    assert np.degrees(alphas).round(2).tolist() == [-17.01, 17.01]
    for c in circles:
        assert np.abs(c.centre - ROBOT.centroid).max() < 1e-9 * ROBOT.L
        check_circle(ROBOT, c)


def test_angles_near_the_continuum_have_at_most_six_assembly_modes():
    # the bound "at most six" holds off the continuum, however near
    rng = np.random.default_rng(4)
    for c in ROBOT.pose_circles():
        for size in (1e-6, 1e-3, 1e-1):
            theta = c.theta + rng.uniform(-size, size, 3)
            assert len(ROBOT.fk(theta)) <= 6


def test_generated_robots_close_every_pose_of_every_circle_they_have():
    with_circles = 0
    for robot in robots(30):
        circles = robot.pose_circles()
        with_circles += bool(circles)
        for c in circles:
            check_circle(robot, c)
    assert with_circles >= 5  # the family holds robots that have the continuum


@pytest.mark.parametrize("k", [-6, -2, 3, 6])
def test_the_scaled_robot_has_the_scaled_circles(k):
    f = 10.0**k
    big = Planar3RRR(S=tuple(s * f for s in ROBOT.S), L=ROBOT.L * f, r=ROBOT.r * f, R=ROBOT.R * f)
    ref, got = ROBOT.pose_circles(), big.pose_circles()
    assert len(got) == len(ref)
    for a, b in zip(ref, got, strict=True):
        assert abs(dh.wrap(a.alpha - b.alpha)) < 1e-12
        assert np.abs(dh.wrap(a.theta - b.theta)).max() < 1e-12
        assert np.abs(b.centre / f - a.centre).max() < 1e-9 * ROBOT.L
        check_circle(big, b)


def test_pose_circles_checks_its_samples_and_poses_their_count():
    with pytest.raises(TypeError, match="^samples must be an integer"):
        ROBOT.pose_circles(36.0)
    with pytest.raises(ValueError, match="^samples must be at least 36"):
        ROBOT.pose_circles(10)
    c = ROBOT.pose_circles()[0]
    assert isinstance(c, PoseCircle)
    with pytest.raises(ValueError, match="^n must be at least 1"):
        c.poses(0)


def test_the_figure_draws_each_circle_with_its_poses():
    fig, axes = plotting.pose_circle_figure(ROBOT, n_poses=3)
    assert len(axes) == 2
    for ax, c in zip(axes, ROBOT.pose_circles(), strict=True):
        assert "alpha = " in ax.get_title()
        dashed = [line for line in ax.lines if line.get_linestyle() == "--"]
        xy = dashed[0].get_xydata()
        assert np.abs(np.hypot(*(xy - c.centre).T) - ROBOT.L).max() < 1e-9
    plt.close(fig)
    with pytest.raises(TypeError, match="^circle must be a PoseCircle"):
        plotting.draw_pose_circle(plt.gca(), ROBOT, (0, 0))
    plt.close("all")
