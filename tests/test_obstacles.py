import numpy as np
import pytest
from numpy.testing import assert_allclose

from lib import lynxmotion, obstacles

VIA = np.array([[0.2, 0.1, 0.1], [0.2, 0.05, 0.15], [0.2, 0.0, 0.1], [0.2, -0.05, 0.15],
                [0.2, -0.1, 0.1]])  # Table 1.4
PITCH = np.radians(-90)


def test_line_trajectory_stays_on_the_segments_without_flips():
    path = lynxmotion.line_trajectory(VIA, PITCH, u=0.1, r=3)
    reached = lynxmotion.position(path.q)
    assert_allclose(reached, path.p, atol=1e-12)
    # every sample lies on its segment
    segment = np.searchsorted(path.via, np.arange(len(path.t)), side="right") - 1
    segment = np.minimum(segment, len(VIA) - 2)
    d = obstacles.segment_distance(VIA[segment], VIA[segment + 1], reached)
    assert d.max() < 1e-9
    assert_allclose(path.p[path.via], VIA, atol=1e-12)
    assert np.abs(lynxmotion.wrap(np.diff(path.q, axis=0))).max() <= lynxmotion.MAX_JOINT_STEP
    assert lynxmotion.within_limits(path.q).all()
    assert_allclose(lynxmotion.pitch(path.q), PITCH, atol=1e-12)
    speed = np.linalg.norm(path.pd, axis=1)
    assert speed.max() <= 0.1 + 1e-12
    assert_allclose(speed[path.via], 0.0, atol=1e-12)  # it stops at every corner


def test_path_deviation_measures_the_distance_from_each_samples_own_segment():
    corners = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]])
    points = np.array([[0.0, 0.0, 0.0], [0.5, 0.01, 0.0], [1.0, 0.0, 0.0], [1.03, 0.5, 0.0],
                       [1.0, 1.0, 0.0]])
    assert obstacles.path_deviation(points, corners, [0, 2, 4]) == pytest.approx(0.03)
    # measured against its own segment, (0.5, 0.01) is 0.01 off, not its distance to segment 2
    assert obstacles.path_deviation(points[:3], corners[:2], [0, 2]) == pytest.approx(0.01)
    with pytest.raises(ValueError, match="corner_index"):
        obstacles.path_deviation(points, corners, [0, 4])


def test_line_trajectory_refuses_a_line_out_of_reach():
    with pytest.raises(ValueError, match="no IK branch follows"):
        lynxmotion.line_trajectory([[0.2, 0.0, 0.1], [0.45, 0.0, 0.1]], PITCH, u=0.1, r=3)
    with pytest.raises(ValueError, match="consecutive points must differ"):
        lynxmotion.line_trajectory([[0.2, 0.0, 0.1], [0.2, 0.0, 0.1]], PITCH, u=0.1, r=3)


def test_clearance_equals_dense_sampling_of_every_link():
    rng = np.random.default_rng(41)
    q = rng.uniform(lynxmotion.LIMITS[:, 0], lynxmotion.LIMITS[:, 1], (200, 5))
    spheres = [obstacles.Sphere((0.15, 0.05, 0.2), 0.03), obstacles.Sphere((-0.1, 0.1, 0.1), 0.05)]
    fast = obstacles.arm_clearance(q, spheres)
    joints = lynxmotion.frames(q)[..., :3, 3]
    s = np.linspace(0, 1, 2001)[:, None]
    dense = np.full(len(q), np.inf)
    for j in range(joints.shape[1] - 1):
        pts = joints[:, j, None] + s * (joints[:, j + 1] - joints[:, j])[:, None]  # (M, S, 3)
        for sp in spheres:
            gap = np.linalg.norm(pts - np.array(sp.centre), axis=-1).min(axis=1) - sp.radius
            dense = np.minimum(dense, gap)
    assert np.all(fast <= dense + 1e-15)
    assert np.abs(fast - dense).max() < 0.3 / 2000  # within the sampling step


def test_a_path_through_a_sphere_collides_and_the_planned_one_keeps_the_margin():
    spheres = [obstacles.Sphere(tuple((VIA[0] + VIA[1]) / 2), 0.01)]
    naive = lynxmotion.line_trajectory(VIA, PITCH, u=0.1, r=3)
    assert obstacles.arm_clearance(naive.q, spheres).min() < 0
    corners = obstacles.plan_around(VIA, spheres, PITCH, u=0.1, r=3, margin=0.005)
    assert len(corners) == len(VIA) + 1  # one detour, and only where it is needed
    planned = lynxmotion.line_trajectory(corners, PITCH, u=0.1, r=3)
    assert obstacles.arm_clearance(planned.q, spheres).min() >= 0.005


def test_impossible_detour_is_refused_in_bounded_time():
    big = [obstacles.Sphere((0.2, 0.075, 0.125), 0.2)]  # swallows the via points
    with pytest.raises(ValueError, match="no detour"):
        obstacles.plan_around(VIA[:2], big, PITCH, u=0.1, r=3, margin=0.005, max_lift=0.03)


@pytest.mark.parametrize("centre, radius, message", [
    ((0, 0), 0.1, r"centre must have shape \(3,\)"),
    ((0, 0, 0), 0.0, "radius must be positive"),
    ((0, np.nan, 0), 0.1, "centre must be finite"),
])
def test_sphere_rejects_bad_geometry(centre, radius, message):
    with pytest.raises(ValueError, match=message):
        obstacles.Sphere(centre, radius)
