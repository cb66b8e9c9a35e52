"""The planar 3-RRR robot: closure of every leg, workspace, forward kinematics, Jacobians."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.optimize import least_squares

from lib.dh import wrap
from lib.parallel import FK_TOL, MODES, Planar3RRR, mode_label

ROBOT = Planar3RRR()
S, L, r, R = 170.0, 130.0, 130.0, 290.0 * np.sqrt(3.0)


def random_reachable(n, seed=0):
    """n reachable poses drawn uniformly from the box around the workspaces, |alpha| < 80 deg."""
    rng = np.random.default_rng(seed)
    poses = []
    while len(poses) < n:  # bounded: about a third of the draws are reachable
        x, y = rng.uniform(0, R, 2000), rng.uniform(-50, 450, 2000)
        a = rng.uniform(-np.radians(80), np.radians(80), 2000)
        candidates = np.stack([x, y, a], axis=-1)
        poses.extend(candidates[ROBOT.reachable(candidates)].tolist())
    return np.array(poses[:n])


def test_table_2_1_geometry():
    assert ROBOT.S == (S, S, S)
    assert ROBOT.L == L
    assert ROBOT.r == r
    assert_allclose(ROBOT.R, 502.2947, atol=1e-4)
    base = ROBOT.base
    # an equilateral triangle of side R with PB1 at the origin and PB2 on the x axis
    sides = np.linalg.norm(base - np.roll(base, 1, axis=0), axis=1)
    assert_allclose(sides, R, rtol=1e-15)
    assert_allclose(base[:2], [[0, 0], [R, 0]])


def test_platform_is_equilateral_of_circumradius_r_and_turns_with_alpha():
    pose = (200.0, 120.0, 0.3)
    P = ROBOT.platform(pose)
    assert_allclose(np.linalg.norm(P - pose[:2], axis=1), r, rtol=1e-14)
    assert_allclose(np.linalg.norm(P - np.roll(P, 1, axis=0), axis=1), r * np.sqrt(3), rtol=1e-14)
    # eqs 2.4-2.6 as printed in the report, each in its own form
    x, y, a = pose
    phi = a + np.array([np.pi / 6, 5 * np.pi / 6, 3 * np.pi / 2])
    printed = [
        [x - r * np.cos(phi[0]), y - r * np.sin(phi[0])],
        [x + r * np.cos(phi[1] - np.pi), y + r * np.sin(phi[1] - np.pi)],
        [x - r * np.cos(2 * np.pi - phi[2]), y + r * np.sin(2 * np.pi - phi[2])],
    ]
    assert_allclose(P, printed, atol=1e-12)
    # at alpha = 0 each platform joint points at its own base joint from the centroid
    P0 = ROBOT.platform([*ROBOT.centroid, 0.0])
    toward = ROBOT.base - ROBOT.centroid
    cos = np.sum((P0 - ROBOT.centroid) * toward, axis=1) / (r * np.linalg.norm(toward, axis=1))
    assert_allclose(cos, 1.0, atol=1e-14)


def test_symmetric_pose_by_hand():
    # centroid, alpha = 0: every leg spans e = 290 - 130 = 160 mm along its base direction
    theta = ROBOT.ik([*ROBOT.centroid, 0.0]).theta
    d = np.degrees(np.arccos((S**2 + 160**2 - L**2) / (2 * S * 160)))
    c = np.array([30.0, 150.0, -90.0])
    assert_allclose(np.degrees(theta), np.stack([c + d, c - d], axis=-1), atol=1e-12)


def test_closure_both_branches_random_poses():
    poses = random_reachable(300)  # one batched call
    legs = ROBOT.ik(poses)
    assert legs.theta.shape == (300, 3, 2)
    P = ROBOT.platform(poses)
    base = ROBOT.base[:, None]
    assert_allclose(np.linalg.norm(legs.elbows - base, axis=-1), S, atol=1e-9)
    assert_allclose(np.linalg.norm(legs.elbows - P[:, :, None], axis=-1), L, atol=1e-9)
    for mode in MODES:
        one = ROBOT.ik(poses, mode=mode)
        assert one.theta.shape == (300, 3)
        assert_allclose(np.linalg.norm(one.elbows - P, axis=-1), L, atol=1e-9)


def circle_elbows(pb, pp, s, ell):
    """Both intersections of circle(pb, s) and circle(pp, ell): an independent elbow formula."""
    d = np.linalg.norm(pp - pb)
    a = (s**2 - ell**2 + d**2) / (2 * d)
    h = np.sqrt(s**2 - a**2)
    u = (pp - pb) / d
    n = np.array([-u[1], u[0]])
    return pb + a * u + h * n, pb + a * u - h * n  # left of PB->PP first


@given(st.integers(0, 10_000))
def test_ik_matches_circle_intersection(seed):
    pose = random_reachable(1, seed)[0]
    elbows = ROBOT.ik(pose).elbows
    P = ROBOT.platform(pose)
    for i in range(3):
        left, right = circle_elbows(ROBOT.base[i], P[i], S, L)
        assert_allclose(elbows[i], [left, right], atol=1e-8)


def test_working_mode_is_the_branch_choice():
    pose = (260.0, 150.0, 0.2)
    for mode in MODES:
        assert ROBOT.working_mode(pose, ROBOT.ik(pose, mode=mode).theta) == mode
        assert ROBOT.working_mode(pose, ROBOT.ik(pose, mode=mode_label(mode)).theta) == mode


def test_reachable_equals_ik_success():
    rng = np.random.default_rng(1)
    poses = np.stack(
        [
            rng.uniform(-100, 600, 3000),
            rng.uniform(-150, 500, 3000),
            rng.uniform(-np.pi, np.pi, 3000),
        ],
        axis=-1,
    )
    mask = ROBOT.reachable(poses)
    assert 50 < mask.sum() < 2950  # both answers occur
    for pose, ok in zip(poses, mask, strict=True):
        try:
            ROBOT.ik(pose)
            succeeded = True
        except ValueError:
            succeeded = False
        assert succeeded == ok


def test_unreachable_pose_names_the_legs():
    # far to the right of PB2: legs A and C are too short, B can reach
    x, y = ROBOT.base[1] + [150.0, 0.0]
    with pytest.raises(ValueError, match=r"leg\(s\) A .*C ") as err:
        ROBOT.ik([x, y, 0.0])
    assert " B " not in str(err.value)
    assert ROBOT.legs_reach([x, y, 0.0]).tolist() == [False, True, False]


def test_workspace_mask_equals_reachable_on_its_grid_and_covers_it():
    ws = ROBOT.workspace(0.4, resolution=4.0)
    X, Y = np.meshgrid(ws.x, ws.y)
    assert_allclose(ws.mask, ROBOT.reachable(np.stack([X, Y, np.full_like(X, 0.4)], -1)))
    assert ws.mask.sum() > 100
    # the bounding box is not too small: nothing reachable just outside it
    rng = np.random.default_rng(2)
    x0, x1, y0, y1 = ws.extent
    px, py = rng.uniform(x0 - 200, x1 + 200, 20000), rng.uniform(y0 - 200, y1 + 200, 20000)
    outside = (px < x0) | (px > x1) | (py < y0) | (py > y1)
    assert not ROBOT.reachable(np.stack([px, py, np.full_like(px, 0.4)], -1)[outside]).any()


def test_workspace_area_converges():
    areas = [ROBOT.workspace(0.3, res).area for res in (8.0, 4.0, 2.0, 1.0, 0.5)]
    diffs = np.abs(np.diff(areas))
    assert diffs[-1] < diffs[0]
    assert abs(areas[-1] - areas[-2]) / areas[-1] < 2e-3
    # Monte Carlo over the box, 200k samples: agrees within 4 standard errors
    ws = ROBOT.workspace(0.3, 0.5)
    x0, x1, y0, y1 = ws.extent
    rng = np.random.default_rng(3)
    n = 200_000
    hit = ROBOT.reachable(
        np.stack([rng.uniform(x0, x1, n), rng.uniform(y0, y1, n), np.full(n, 0.3)], -1)
    )
    box = (x1 - x0) * (y1 - y0)
    p = hit.mean()
    assert abs(box * p - areas[-1]) < 4 * box * np.sqrt(p * (1 - p) / n)


def test_workspace_symmetries():
    # reflection in x = R/2 swaps legs A and B and maps alpha to -alpha
    for alpha in (0.2, 0.7):
        ws = ROBOT.workspace(alpha, 2.0)
        X, Y = np.meshgrid(ws.x, ws.y)
        assert_allclose(ROBOT.reachable(np.stack([R - X, Y, np.full_like(X, -alpha)], -1)), ws.mask)
    # turning the whole robot by 120 deg about the centroid maps it to itself (same alpha)
    ws = ROBOT.workspace(0.2, 2.0)
    X, Y = np.meshgrid(ws.x, ws.y)
    c = ROBOT.centroid
    rot = np.array(
        [
            [np.cos(2 * np.pi / 3), -np.sin(2 * np.pi / 3)],
            [np.sin(2 * np.pi / 3), np.cos(2 * np.pi / 3)],
        ]
    )
    P = (np.stack([X, Y], axis=-1) - c) @ rot.T + c
    assert_allclose(
        ROBOT.reachable(np.concatenate([P, np.full_like(X, 0.2)[..., None]], -1)), ws.mask
    )


def test_fk_recovers_the_ik_pose_in_every_mode():
    for k, pose in enumerate(random_reachable(12, seed=4)):
        for mode in MODES:
            t = ROBOT.ik(pose, mode=mode).theta
            poses = ROBOT.fk(t)
            assert 1 <= len(poses) <= 6, (k, mode)
            err = np.abs(poses - pose)
            err[:, 2] = np.abs(wrap(poses[:, 2] - pose[2]))
            assert err.max(axis=1).min() < 1e-7, (k, mode)
            assert ROBOT.loop_residuals(poses, t).max() < FK_TOL
            only = ROBOT.fk(t, mode)
            assert len(only) >= 1
            assert all(ROBOT.working_mode(p, t) == mode for p in only)


def poses_everywhere(n, seed):
    """n reachable poses drawn uniformly from the box around the workspaces, any alpha."""
    rng = np.random.default_rng(seed)
    poses = np.empty((0, 3))
    for _ in range(100):  # bounded: about one draw in six is reachable
        x, y = rng.uniform(0, R, 4 * n), rng.uniform(-50, 450, 4 * n)
        a = rng.uniform(-np.pi, np.pi, 4 * n)
        candidates = np.stack([x, y, a], axis=-1)
        poses = np.concatenate([poses, candidates[ROBOT.reachable(candidates)]])
        if len(poses) >= n:
            return poses[:n]
    raise AssertionError("too few reachable draws")


def distance_to_nearest(found, ok, pose):
    """(N,) the largest coordinate error of the found pose nearest to each row's pose."""
    d = np.abs(found - pose[:, None])
    d[..., 2] = np.abs(wrap(np.where(ok, found[..., 2] - pose[:, None, 2], 0.0)))
    return np.where(ok, d.max(axis=-1), np.inf).min(axis=1)


@pytest.mark.parametrize("seed", [11, 12])
def test_fk_batch_finds_the_pose_of_every_mode_on_5000_random_poses(seed):
    # 2 x 5000 poses over the whole orientation range, in each of the 8 working modes
    poses = poses_everywhere(5000, seed)
    both = ROBOT.ik(poses).theta
    for mode in MODES:
        theta = ROBOT.mode_angles(both, mode)
        found = ROBOT.fk_batch(theta)
        assert found.counts.max() <= 6
        # 1e-5 mm: near a type-2 singularity (det A = 0) the loops fix the pose only to
        # about 1e-7 mm on these draws; elsewhere the error is at rounding level
        assert distance_to_nearest(found.poses, found.ok, poses).max() < 1e-5
        closes = ROBOT.loop_residuals(
            np.where(found.ok[..., None], found.poses, 0.0), theta[:, None]
        )
        assert closes[found.ok].max() < FK_TOL


def test_fk_finds_the_pose_of_the_reported_miss():
    pose = np.array([298.852, 206.013, 0.328])
    found = ROBOT.fk(ROBOT.ik(pose, mode="+-+").theta)
    assert distance_to_nearest(found[None], np.ones((1, len(found)), bool), pose[None])[0] < 1e-9


@pytest.mark.parametrize("theta_c", np.linspace(-np.pi, np.pi, 25))
def test_fk_where_the_circles_of_legs_a_and_b_coincide(theta_c):
    # at these angles the circles of legs A and B are one circle at alpha = 0 (mirror images
    # about x = R / 2); the poses there are where leg C's circle meets it, found by hand here
    theta_a = np.arccos((R / 2 - r * np.sqrt(3) / 2) / S)
    theta = np.array([theta_a, np.pi - theta_a, theta_c])
    elbows = ROBOT.base + S * np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    offsets = np.array([np.pi / 6, 5 * np.pi / 6, 3 * np.pi / 2])
    q = elbows + r * np.stack([np.cos(offsets), np.sin(offsets)], axis=-1)
    assert_allclose(q[0], q[1], atol=1e-9)
    d = np.linalg.norm(q[2] - q[0])
    found = ROBOT.fk(theta)
    assert len(found) <= 6
    if d > 2 * L:
        assert not np.any(np.abs(found[:, 2]) < 1e-9)
        return
    mid, h = (q[0] + q[2]) / 2, np.sqrt(L**2 - (d / 2) ** 2)
    normal = np.array([q[0][1] - q[2][1], q[2][0] - q[0][0]]) / d
    for centre in (mid + h * normal, mid - h * normal):
        pose = np.array([[*centre, 0.0]])
        assert distance_to_nearest(found[None], np.ones((1, len(found)), bool), pose)[0] < 1e-7


@given(
    S_=st.lists(st.floats(50, 300), min_size=3, max_size=3),
    L_=st.floats(50, 300),
    r_=st.floats(20, 200),
    R_=st.floats(200, 800),
    theta=st.lists(st.floats(-np.pi, np.pi), min_size=3, max_size=3),
)
def test_the_eliminant_is_a_trigonometric_polynomial_of_order_3(S_, L_, r_, R_, theta):
    # Gosselin's sextic: sampled 32 times, F(alpha) has no Fourier term beyond order 3, so the
    # eight samples the forward kinematics takes determine it exactly
    robot = Planar3RRR(S=S_, L=L_, r=r_, R=R_)
    c = np.abs(robot.eliminant_terms(np.array([theta]), samples=32))[0]
    assert c[4:].max() <= 1e-11 * c.max()


def test_fk_on_another_robot_recovers_every_mode():
    robot = Planar3RRR(S=(150.0, 190.0, 170.0), L=110.0, r=90.0, R=480.0)
    rng = np.random.default_rng(13)
    c = robot.centroid
    candidates = np.stack(
        [
            c[0] + rng.uniform(-150, 150, 12000),
            c[1] + rng.uniform(-150, 150, 12000),
            rng.uniform(-np.pi, np.pi, 12000),
        ],
        axis=-1,
    )
    poses = candidates[robot.reachable(candidates)][:1000]
    assert len(poses) == 1000
    both = robot.ik(poses).theta
    for mode in MODES:
        found = robot.fk_batch(robot.mode_angles(both, mode))
        assert found.counts.max() <= 6
        assert distance_to_nearest(found.poses, found.ok, poses).max() < 1e-5


@pytest.mark.parametrize(("seed", "mode"), [(6, (0, 1, 0)), (7, (0, 0, 0)), (8, (1, 1, 0))])
def test_fk_finds_every_root_that_newton_finds(seed, mode):
    # seed 6 has a root where the circles of legs A and B are within 0.1 mm of tangency
    rng = np.random.default_rng(seed)
    t = ROBOT.ik(random_reachable(1, seed=seed)[0], mode=mode).theta
    found = ROBOT.fk(t)
    assert len(found) <= 6  # the forward problem of a 3-RPR loop is a sextic
    c = ROBOT.centroid
    for _ in range(100):
        start = [
            c[0] + rng.uniform(-250, 250),
            c[1] + rng.uniform(-250, 250),
            rng.uniform(-np.pi, np.pi),
        ]
        sol = least_squares(
            lambda p: ROBOT.loop_residuals(p, t), start, xtol=1e-15, ftol=1e-15, gtol=1e-15
        )
        if ROBOT.loop_residuals(sol.x, t).max() < 1e-7:
            d = np.abs(found - sol.x)
            d[:, 2] = np.abs(wrap(found[:, 2] - sol.x[2]))
            assert d.max(axis=1).min() < 1e-5, sol.x


def test_jacobian_matches_finite_differences():
    pose = np.array([*ROBOT.centroid, 0.0]) + [20.0, -10.0, 0.1]
    for mode in [(0, 0, 0), (1, 0, 1)]:
        t = ROBOT.ik(pose, mode=mode).theta
        A, B = ROBOT.jacobians(pose, t)
        J = np.linalg.solve(A, B)  # pose rates per unit joint rate
        h = 1e-5
        for k in range(3):
            step = np.eye(3)[k] * h
            ends = []
            for tt in (t + step, t - step):
                p = ROBOT.fk(tt)
                ends.append(p[np.argmin(np.linalg.norm(p - pose, axis=1))])
            assert_allclose((ends[0] - ends[1]) / (2 * h), J[:, k], rtol=1e-6, atol=1e-6)


def test_jacobian_singularities_have_their_meaning():
    # det B = 0 on the workspace boundary: leg A stretched (e = S + L)
    c = ROBOT.centroid
    direction = (ROBOT.platform([*c, 0.0])[0] - ROBOT.base[0]) / 160.0
    pose = np.array([*(c + direction * (S + L - 160.0)), 0.0])
    _, B = ROBOT.jacobians(pose, ROBOT.ik(pose, mode=(0, 0, 0)).theta)
    assert abs(B[0, 0]) < 1e-6 * S * L
    # det A = 0 where the three distal lines meet in a point: check the geometry directly
    sm = ROBOT.singularity_map(0.0, (0, 0, 0), resolution=2.0)
    ws, detA = sm.workspace, sm.det_a
    assert np.nanmin(detA) < 0 < np.nanmax(detA)  # the singular curve crosses this workspace
    X, Y = np.meshgrid(ws.x, ws.y)

    def miss(j, i):
        """Distance [mm] of distal line C from the meeting point of distal lines A and B."""
        pose = [X[j, i], Y[j, i], 0.0]
        M = ROBOT.ik(pose, mode="+++").elbows
        w = ROBOT.platform(pose) - M
        q = M[0] + w[0] * np.linalg.solve(np.stack([w[0], -w[1]], axis=1), M[1] - M[0])[0]
        d = q - M[2]
        return abs(w[2, 0] * d[1] - w[2, 1] * d[0]) / L

    near = np.unravel_index(np.nanargmin(np.abs(detA)), detA.shape)
    far = np.unravel_index(np.nanargmax(np.abs(detA)), detA.shape)
    assert miss(*near) < 1.0
    assert miss(*far) > 50.0


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"S": -1}, ValueError, r"S must be positive, got \[-1.0, -1.0, -1.0\]"),
        ({"S": (1, 2)}, ValueError, r"S must be one length or three, got shape \(2,\)"),
        ({"L": 0}, ValueError, "L must be one positive length, got 0"),
        ({"r": np.nan}, ValueError, "r must be finite"),
        ({"R": "wide"}, TypeError, "R must be an array of real numbers"),
    ],
)
def test_bad_geometry_raises(kwargs, error, match):
    with pytest.raises(error, match=match):
        Planar3RRR(**kwargs)


P1 = [250.0, 145.0, 0.0]


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (lambda: ROBOT.ik([250.0, 145.0, np.nan]), ValueError, "pose must be finite"),
        (lambda: ROBOT.ik([250.0, 145.0]), ValueError, r"pose must have shape \(\.\.\., 3\)"),
        (lambda: ROBOT.ik(P1, mode="+*+"), ValueError, "mode must be three signs such as"),
        (lambda: ROBOT.ik(P1, mode=7), TypeError, "mode must be a string such as"),
        (
            lambda: ROBOT.mode_angles(np.array([1.0, 2.0, 3.0]), "+++"),
            ValueError,
            r"theta must have at least 2 dimension",
        ),
        (
            lambda: ROBOT.mode_angles(np.zeros((3, 3)), "+++"),
            ValueError,
            r"theta must have shape \(\.\.\., 3, 2\)",
        ),
        (
            lambda: ROBOT.mode_angles(np.zeros((3, 2)), (0, 2, 0)),
            ValueError,
            "mode must be three branches 0 or 1",
        ),
        (
            lambda: ROBOT.mode_angles(np.zeros((3, 2)), (True, 0, 0)),
            ValueError,
            "mode must be three branches 0 or 1",
        ),
        (lambda: ROBOT.workspace(0.0, 0.0), ValueError, "resolution must be positive"),
        (
            lambda: ROBOT.workspace(0.0, 1e-4),
            ValueError,
            "resolution asks for .* values .*resolution = 0.0001 mm gives",
        ),
        (lambda: ROBOT.workspace(0.0, 1e40), ValueError, "resolution must be at most 932.295 mm"),
        (lambda: ROBOT.workspace(0.0, 1e154), ValueError, r"resolution must lie within \+-1e\+50"),
        (lambda: ROBOT.workspace([0.0, 1.0]), ValueError, r"alpha must have shape \(\)"),
        (lambda: ROBOT.fk([0.1, 0.2, 0.3], mode="+*+"), ValueError, "mode must be three signs"),
        (lambda: ROBOT.fk([0.1, 0.2]), ValueError, r"theta must have shape \(3,\)"),
        (lambda: ROBOT.fk_batch([0.1, 0.2, 0.3]), ValueError, r"theta must have shape \(N, 3\)"),
        (lambda: ROBOT.fk_batch(np.zeros((10**5, 3))), ValueError, "theta asks for 1e"),
        (lambda: ROBOT.singularity_map(0.0, (0, 2, 0)), ValueError, "mode must be three branches"),
        (
            lambda: ROBOT.working_mode([1.0, 2.0], [0.0, 0.0, 0.0]),
            ValueError,
            r"pose must have shape \(3,\)",
        ),
        (
            lambda: ROBOT.elbows(np.zeros((3, 2))),
            ValueError,
            r"theta must have shape \(\.\.\., 3\)",
        ),
    ],
)
def test_bad_arguments_raise(call, error, match):
    with pytest.raises(error, match=match):
        call()


BOOK_POSES = [(*ROBOT.centroid, 0.0), (320.0, 200.0, np.radians(25))]  # chapter 4's P1, P2


@pytest.mark.parametrize("pose", BOOK_POSES)
def test_book_poses_match_circle_intersection(pose):
    theta = ROBOT.ik(pose).theta
    P = ROBOT.platform(pose)
    for i in range(3):
        for branch, m in enumerate(circle_elbows(ROBOT.base[i], P[i], S, L)):
            angle = np.arctan2(*(m - ROBOT.base[i])[::-1])
            assert abs(wrap(theta[i, branch] - angle)) < 1e-12


def test_book_assemblies_are_all_that_newton_finds():
    # the chapter's six assembly modes of P2's "+++" angles, found again by Newton from 300
    # random starts, with no other pose and none of the six missed
    t = ROBOT.ik(BOOK_POSES[1], mode="+++").theta
    rng = np.random.default_rng(9)
    roots = []
    for _ in range(300):
        start = [rng.uniform(0, R), rng.uniform(-50, 450), rng.uniform(-np.pi, np.pi)]
        sol = least_squares(
            lambda p: ROBOT.loop_residuals(p, t), start, xtol=1e-15, ftol=1e-15, gtol=1e-15
        )
        p = sol.x.copy()
        p[2] = wrap(p[2])
        if ROBOT.loop_residuals(p, t).max() < 1e-7 and not any(
            np.abs(p - q).max() < 1e-5 for q in roots
        ):
            roots.append(p)
    found = ROBOT.fk(t)
    assert len(roots) == 6
    assert len(found) == 6
    for p in roots:
        assert np.abs(found - p).max(axis=1).min() < 1e-5


def test_table_2_1_is_rendered_from_the_robot():
    from lib.parallel import table_2_1

    lines = table_2_1(ROBOT).splitlines()
    assert lines[2].endswith("| 170, 170, 170 mm |")
    assert lines[3].endswith("| 130 mm |") and lines[4].endswith("| 130 mm |")
    assert r"290\sqrt{3} \approx 502.3" in lines[5]
    other = table_2_1(Planar3RRR(S=(150.0, 160.0, 170.0), L=120.0, r=100.0, R=500.0))
    assert "150, 160, 170 mm" in other and "| 120 mm |" in other and "| 100 mm |" in other
    assert other.splitlines()[5].endswith("| 500.0 mm |") and "sqrt" not in other
    with pytest.raises(TypeError, match="robot"):
        table_2_1((170.0, 130.0, 130.0, R))


@pytest.mark.parametrize(
    "kwargs, name",
    [({"S": 1e200}, "S"), ({"L": 10**400}, "L"), ({"r": 1e60}, "r"), ({"R": -1.0}, "R")],
)
def test_a_huge_or_bad_length_is_refused_by_name(kwargs, name):
    with pytest.raises(ValueError, match=f"{name} must"):
        Planar3RRR(**kwargs)


@pytest.mark.parametrize("samples", [8, 9, 33, 4096])
def test_the_eliminant_terms_do_not_depend_on_how_often_it_is_sampled(samples):
    # an order-3 trigonometric polynomial is fixed by any 7 or more samples: every sample
    # count from the smallest allowed to the largest gives the same c_0 .. c_3 and nothing more
    robot = Planar3RRR()
    theta = np.random.default_rng(samples).uniform(-np.pi, np.pi, (20, 3))
    exact = robot.eliminant_terms(theta, samples=64)
    c = robot.eliminant_terms(theta, samples=samples)
    np.testing.assert_allclose(c[:, :4], exact[:, :4], atol=1e-12 * np.abs(exact).max())
    assert np.abs(c[:, 4:]).max(initial=0.0) <= 1e-11 * np.abs(exact).max()


@pytest.mark.parametrize("samples", [7, 4097])
def test_the_eliminant_terms_refuse_a_sample_count_out_of_range(samples):
    with pytest.raises(ValueError, match="^samples"):
        Planar3RRR().eliminant_terms([[0.1, 0.2, 0.3]], samples=samples)


@pytest.mark.parametrize("seed", range(4))
def test_the_eliminant_from_its_terms_vanishes_at_every_assembly_mode(seed):
    # F(alpha) = c_0 + 2 Re sum_k c_k e^{ik alpha}, built from eliminant_terms alone, is zero
    # at the platform angle of every pose the forward kinematics finds (poses drawn in the
    # workspace, their active angles from the inverse kinematics), and not zero elsewhere
    robot = Planar3RRR()
    rng = np.random.default_rng(300 + seed)
    draws = np.stack(
        [
            rng.uniform(0, robot.R, 4000),
            rng.uniform(-50, 450, 4000),
            rng.uniform(-np.pi, np.pi, 4000),
        ],
        axis=-1,
    )
    poses = draws[robot.reachable(draws)][:100]
    theta = robot.mode_angles(robot.ik(poses).theta, (0, 0, 0))
    c = robot.eliminant_terms(theta, samples=16)
    k = np.arange(1, c.shape[1])

    def F(alpha):  # (N, m) angles, each row its own robot pose's eliminant
        waves = np.exp(1j * k[None, None, :] * alpha[..., None])
        return c[:, :1].real + 2 * np.real(np.sum(c[:, None, 1:] * waves, axis=-1))

    scale = np.abs(c).max(axis=1, keepdims=True)
    found = robot.fk_batch(theta)
    at_poses = np.abs(F(np.where(found.ok, found.poses[..., 2], 0.0))) / scale
    assert len(poses) == 100
    assert found.ok[:, 0].all()
    assert at_poses[found.ok].max() < 1e-8
    # away from the roots F is not small: the test could tell a wrong scaling of the terms
    elsewhere = np.abs(F(rng.uniform(-np.pi, np.pi, (len(poses), 50)))) / scale
    assert np.median(elsewhere) > 1e-3
