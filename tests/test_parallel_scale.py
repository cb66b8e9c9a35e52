"""A scale-free 3-RRR: the same robot in other units (every length, S, L, r, R and the pose's
x, y, times 10^k for k = -6 .. 6) gives the same angles, the same number of assembly modes,
the poses scaled by 10^k and the workspace's area by 10^2k, to a relative tolerance RTOL."""

import numpy as np
import pytest

from lib import dh
from lib.parallel import FK_RTOL, MODES, Planar3RRR

RTOL = 1e-9
"""Relative tolerance of the scaled answers (lengths of L, angles in radians); the largest
deviation seen is 3.9e-15."""

SCALES = list(range(-6, 7))
ROBOT = Planar3RRR()
rng = np.random.default_rng(36)
draws = np.stack(
    [rng.uniform(0, ROBOT.R, 4000), rng.uniform(-50, 450, 4000), rng.uniform(-1.5, 1.5, 4000)],
    axis=-1,
)
POSES = draws[ROBOT.reachable(draws)][:12]


def scaled(robot, f):
    return Planar3RRR(S=tuple(s * f for s in robot.S), L=robot.L * f, r=robot.r * f, R=robot.R * f)


def scale_pose(pose, f):
    return np.concatenate([pose[..., :2] * f, pose[..., 2:]], axis=-1)


@pytest.mark.parametrize("k", SCALES)
def test_the_scaled_robot_gives_the_same_angles_and_the_scaled_poses(k):
    f = 10.0**k
    big = scaled(ROBOT, f)
    assert big.fk_tol == pytest.approx(FK_RTOL * ROBOT.L * f, rel=1e-15)
    theta = ROBOT.ik(POSES).theta
    theta_k = big.ik(scale_pose(POSES, f)).theta
    assert np.abs(dh.wrap(theta_k - theta)).max() <= RTOL
    for mode in MODES[::3]:  # three working modes a scale keep it quick
        t = ROBOT.mode_angles(theta, mode)
        ref = ROBOT.fk_batch(t)
        got = big.fk_batch(t)
        assert np.array_equal(got.counts, ref.counts), (k, mode)
        assert np.array_equal(got.ok, ref.ok)
        xy = np.where(ref.ok[..., None], got.poses[..., :2] / f - ref.poses[..., :2], 0.0)
        assert np.abs(xy).max() <= RTOL * ROBOT.L
        da = dh.wrap(np.where(ref.ok, got.poses[..., 2] - ref.poses[..., 2], 0.0))
        assert np.abs(da).max() <= RTOL
        # every pose found closes the scaled robot's loops within its own tolerance
        closes = big.loop_residuals(np.where(got.ok[..., None], got.poses, 0.0), t[:, None])
        assert closes[got.ok].max() < big.fk_tol


@pytest.mark.parametrize("k", [-6, -3, 3, 6])
def test_the_scaled_robot_has_the_scaled_workspace_and_singularities(k):
    f = 10.0**k
    big = scaled(ROBOT, f)
    ws, ws_k = ROBOT.workspace(0.3, 10.0), big.workspace(0.3, 10.0 * f)
    assert np.array_equal(ws.mask, ws_k.mask)
    assert ws_k.area / f**2 == pytest.approx(ws.area, rel=RTOL)
    sm, sm_k = ROBOT.singularity_map(0.3, "+-+", 20.0), big.singularity_map(0.3, "+-+", 20.0 * f)
    inside = sm.workspace.mask
    assert np.array_equal(np.sign(sm.det_a[inside]), np.sign(sm_k.det_a[inside]))
    assert np.abs(sm_k.det_a[inside] - sm.det_a[inside]).max() <= 1e-6
