"""Budgets that hold against array views: every public array argument of the 3-RRR robot and
of the bug package, given as ``np.broadcast_to`` of a valid value to a huge shape (a view that
costs nothing), is refused with a ValueError naming the argument before any conversion or
broadcast allocates: the peak of traced memory stays below PEAK."""

import tracemalloc

import numpy as np
import pytest

from lib import bug, parallel
from lib.bug.geometry import nearest_on_polyline

PEAK = 50 * 2**20
"""The most memory (bytes) a refused call may take: 50 MiB, against the 0.8-2.4 GB its
argument's shape would need."""

HUGE = 10**8
ROBOT = parallel.Planar3RRR()
POSE = np.array([320.0, 200.0, np.radians(25)])
THETA = ROBOT.ik(POSE, mode="+++").theta
BOTH = ROBOT.ik(POSE).theta
SETUP = bug.setup([np.array([[3.0, 3], [4, 3], [4, 4], [3, 4]])], (1, 1), (6, 6), 0.05, 0.1, 2000)
GEO = SETUP.geometry
SQUARE = np.array([[3.0, 3], [4, 3], [4, 4], [3, 4]])
EDGES = bug.polygon_edges([SQUARE])


def view(value, *lead):
    value = np.asarray(value, dtype=float)
    return np.broadcast_to(value, (*lead, *value.shape) if lead else (HUGE, *value.shape))


PROBES = {
    # the 3-RRR robot: (argument name, call)
    "platform": ("pose", lambda: ROBOT.platform(view(POSE))),
    "legs_reach": ("pose", lambda: ROBOT.legs_reach(view(POSE))),
    "reachable": ("pose", lambda: ROBOT.reachable(view(POSE))),
    "ik": ("pose", lambda: ROBOT.ik(view(POSE))),
    "elbows": ("theta", lambda: ROBOT.elbows(view(THETA))),
    "mode_angles": ("theta", lambda: ROBOT.mode_angles(view(BOTH), "+++")),
    "working_mode pose": ("pose", lambda: ROBOT.working_mode(view(POSE), THETA)),
    "working_mode theta": ("theta", lambda: ROBOT.working_mode(POSE, view(THETA))),
    "jacobians pose": ("pose", lambda: ROBOT.jacobians(view(POSE), THETA)),
    "jacobians theta": ("theta", lambda: ROBOT.jacobians(POSE, view(THETA))),
    "fk": ("theta", lambda: ROBOT.fk(view(THETA))),
    "fk_batch": ("theta", lambda: ROBOT.fk_batch(view(THETA))),
    "eliminant_terms": ("theta", lambda: ROBOT.eliminant_terms(view(THETA))),
    "loop_residuals poses": ("poses", lambda: ROBOT.loop_residuals(view(POSE), THETA)),
    "loop_residuals theta": ("theta", lambda: ROBOT.loop_residuals(POSE, view(THETA))),
    "workspace": ("alpha", lambda: ROBOT.workspace(view(0.0))),
    "singularity_map": ("alpha", lambda: ROBOT.singularity_map(view(0.0), "+++")),
    # the bug package
    "check_obstacles": ("obstacles", lambda: bug.check_obstacles([view((1.0, 2.0))])),
    "polygon_edges": ("obstacles", lambda: bug.polygon_edges([view((1.0, 2.0))])),
    "tangent_bug obstacles": (
        "obstacles",
        lambda: bug.tangent_bug([view((1.0, 2.0))], (0, 0), (1, 1)),
    ),
    "tangent_bug start": ("start", lambda: bug.tangent_bug([SQUARE], view((1.0, 1.0)), (6, 6))),
    "shortest_path goal": ("goal", lambda: bug.shortest_path([SQUARE], (1, 1), view((6.0, 6)))),
    "bug1 goal": ("goal", lambda: bug.bug1([SQUARE], (1, 1), view((6.0, 6)))),
    "scan x": ("x", lambda: bug.scan([SQUARE], view((1.0, 1.0)))),
    "cast_rays x": ("x", lambda: bug.cast_rays(EDGES, view((1.0, 1.0)), np.zeros(4))),
    "cast_rays angles": ("angles", lambda: bug.cast_rays(EDGES, (1.0, 1.0), view(0.0))),
    "cast_rays edges": ("edges", lambda: bug.cast_rays(view(EDGES[0]), (1.0, 1.0), [0.0])),
    "ray_hits origins": ("origins", lambda: bug.ray_hits(EDGES, view((1.0, 1)), [[1.0, 0]])),
    "ray_hits directions": (
        "directions",
        lambda: bug.ray_hits(EDGES, [[1.0, 1]], view((1.0, 0))),
    ),
    "endpoints angles": (
        "angles",
        lambda: bug.endpoints((0, 0), view(0.0), np.ones(4)),
    ),
    "endpoints ranges": (
        "ranges",
        lambda: bug.endpoints((0, 0), np.zeros(4), view(1.0)),
    ),
    "clearance": ("path", lambda: bug.clearance(view((1.0, 1.0)), [SQUARE])),
    "Geometry.visible": ("pts", lambda: GEO.visible(np.array([1.0, 1]), view((2.0, 2)))),
    "Geometry.segments_free": ("a", lambda: GEO.segments_free(view((1.0, 1)), [[2.0, 2]])),
    "Geometry.boundary_distance": ("pts", lambda: GEO.boundary_distance(view((2.0, 2)))),
    "Ring.point": ("s", lambda: GEO.rings[0].point(view(0.5))),
    "nearest_on_polyline": ("path", lambda: nearest_on_polyline(view((1.0, 1)), (2.0, 2))),
    "random_obstacles": (
        "radius",
        lambda: bug.random_obstacles((0, 0), (9, 9), 2, 1, radius=view(0.5)),
    ),
}


@pytest.mark.parametrize("probe", list(PROBES))
def test_a_huge_view_is_refused_before_it_allocates(probe):
    name, call = PROBES[probe]
    tracemalloc.start()
    try:
        with pytest.raises(ValueError) as info:
            call()
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert str(info.value).startswith(name), str(info.value)
    assert peak < PEAK, f"{probe}: {peak / 2**20:.0f} MiB"


def test_a_view_within_the_budget_is_answered():
    # the same views, small: answered as the copies would be
    poses = np.broadcast_to(POSE, (1000, 3))
    assert np.array_equal(ROBOT.ik(poses).theta, ROBOT.ik(np.array(poses)).theta)
    pts = np.broadcast_to(np.array([2.0, 2.0]), (1000, 2))
    assert np.array_equal(GEO.boundary_distance(pts), GEO.boundary_distance(np.array(pts)))
