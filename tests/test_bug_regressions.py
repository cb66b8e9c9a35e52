"""The worlds of the reports against the bug planners, each a named regression test."""

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Polygon

from lib import bug

SAFETY = 0.1
TOL = bug.clearance_tolerance(SAFETY) + 1e-9


def box(x0, y0, x1, y1):
    return np.array([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], dtype=float)


def turned(vertices, degrees, centre):
    a = np.radians(degrees)
    return vertices @ np.array([[np.cos(a), np.sin(a)], [-np.sin(a), np.cos(a)]]) + centre


def clearance(path, obstacles):
    union = shapely.unary_union([Polygon(o) for o in obstacles])
    return min(LineString(path[i : i + 2]).distance(union) for i in range(len(path) - 1))


LIVELOCK = [
    np.array([(1.012, 1.011), (5.209, 1.646), (5.2, 1.706), (1.003, 1.07)]),
    np.array([(6.152, 5.725), (5.51, 6.751), (4.334, 6.014), (4.976, 4.989)]),
]
"""A thin bar below the goal line and a square by the start: Tangent Bug used to cycle at a
local minimum of the bar, 20,000 steps without a recorded switch."""


@pytest.mark.parametrize("name", list(bug.PLANNERS))
def test_the_livelock_world_is_reached_by_every_planner_and_range(name):
    start, goal = (5.341, 4.903), (2.237, 0.125)
    shortest = bug.shortest_path(LIVELOCK, start, goal)
    r = bug.PLANNERS[name](LIVELOCK, start, goal)
    assert r.status == "reached"
    assert r.steps < 1000  # the straight line alone needs 114 steps of 0.05
    assert r.length >= shortest.length - 1e-9
    assert clearance(r.path, LIVELOCK) >= SAFETY - TOL


@pytest.mark.parametrize("gap", [0.21, 0.22, 0.224])
@pytest.mark.parametrize("planner", [bug.bug1, bug.bug2, bug.tangent_bug])
def test_a_passable_gap_next_to_the_leave_point_is_passed(planner, gap):
    # Bug1 and Bug2 leave the first box on its far side, facing the second box across a gap
    # of gap - 0.2 between the grown boxes: shorter than half a step, still free
    obstacles = [box(4, -1, 5, 1), box(5 + gap, -0.5, 5.6 + gap, 0.5)]
    shortest = bug.shortest_path(obstacles, (0, 0), (10, 0))
    assert shortest.length == pytest.approx(10.27, abs=0.01)
    r = planner(obstacles, (0, 0), (10, 0))
    assert r.status == "reached"
    assert r.length >= shortest.length - 1e-9
    assert clearance(r.path, obstacles) >= SAFETY - TOL


@pytest.mark.parametrize("planner", [bug.bug1, bug.bug2, bug.tangent_bug])
def test_a_step_longer_than_the_safety_distance_is_refused_by_name(planner):
    world = bug.report_world()
    with pytest.raises(ValueError, match=r"^step must be at most the safety distance 0\.1"):
        planner(world.obstacles, world.start, world.goal, step=1.0)
    with pytest.raises(ValueError, match=r"^step must be at most the safety distance 0\.1"):
        planner([box(4, -1, 5, 1)], (0, 0), (10, 0), step=7)
    r = planner(world.obstacles, world.start, world.goal, step=0.1)  # the longest allowed
    assert r.reached


def test_a_step_too_short_for_the_budget_is_refused_stating_the_limit():
    world = bug.report_world()
    with pytest.raises(
        ValueError,
        match=r"^step and start and goal clash: step 0\.0001 needs at least 72112 steps .*"
        r"the limit is step >= 0\.000361",
    ):
        bug.tangent_bug(world.obstacles, world.start, world.goal, step=1e-4)
    with pytest.raises(ValueError, match=r"^max_steps 1000000 times the \d+ vertices"):
        bug.bug1(
            [turned(box(-1, -1, 1, 1), a, (4 * i, 9)) for i in range(40) for a in (10, 50)][:80:2]
            + [box(0, -3, 0.5, -2)],
            (0, 0),
            (0.2, 0.5),
            step=1e-5,
            max_steps=1_000_000,
        )


WALL_60 = [turned(box(-4, -0.025, 4, 0.025), 60, (5, 0.3))]
"""A wall 8 long and 0.05 thick, turned 60 deg about (5, 0.3), across the line from (0, 0) to
(10, 0): the heuristic's first choice from the start is its lower end, the shorter way."""


def test_the_turned_thin_wall_is_rounded_by_its_lower_end_within_2_percent():
    # Tangent Bug used to turn back near the lower end (for an endpoint of the other side of
    # the goal line, then the far end of the face it grazed) and walk the whole start-side
    # face: 28.39, 2.33 times the shortest 12.18
    shortest = bug.shortest_path(WALL_60, (0, 0), (10, 0))
    assert shortest.length == pytest.approx(12.18, abs=0.005)
    r = bug.tangent_bug(WALL_60, (0, 0), (10, 0), sensor_range=np.inf)
    assert r.reached
    assert r.length <= 1.02 * shortest.length
    assert r.length >= shortest.length - 1e-9
    assert np.max(r.path[:, 1]) < 0.5  # it never climbs the wall toward its upper end
    assert clearance(r.path, WALL_60) >= SAFETY - TOL


def test_a_grazed_face_has_no_endpoint_at_its_far_end():
    # from a point on the line of the wall's start-side face, below its lower end, the ray
    # along the face meets the face's near end first: the range function jumps there, the
    # far end (the face's upper end) is not where an interval of continuity ends
    geo = bug.Geometry(bug.check_obstacles(WALL_60), SAFETY)
    ring = geo.rings[0].coords[:-1]
    u = np.array([np.cos(np.radians(60)), np.sin(np.radians(60))])
    normal = np.array([-u[1], u[0]])  # the start-side face's outward normal
    offset = ring @ normal
    face = ring[np.abs(offset - offset.max()) < 1e-9]
    near, far = face[np.argmin(face @ u)], face[np.argmax(face @ u)]
    assert np.linalg.norm(far - near) == pytest.approx(8.0, abs=1e-6)
    for back in (0.01, 0.3, 2.0):
        x = near - back * u
        pts, _ = geo.endpoints(x, np.inf)
        assert np.min(np.linalg.norm(pts - far, axis=1)) > 1e-6, back
        assert np.min(np.linalg.norm(pts - near, axis=1)) < 1e-9, back


def test_the_reviewers_convex_hull_120_keeps_to_its_side():
    # the robot used to turn back where it crossed the line of an edge: 9.309 against 8.613
    hull = [
        np.array(
            [
                (5.2122, 3.2318),
                (6.5111, 3.4146),
                (6.0752, 5.9494),
                (3.4027, 7.2871),
                (3.1198, 6.2776),
                (3.8719, 3.4413),
            ]
        )
    ]
    start, goal = (3.19115, 8.45732), (7.52858, 1.44329)
    shortest = bug.shortest_path(hull, start, goal)
    assert shortest.length == pytest.approx(8.613, abs=0.001)
    r = bug.tangent_bug(hull, start, goal, sensor_range=np.inf)
    assert r.reached
    assert r.length <= 1.02 * shortest.length
    assert r.length >= shortest.length - 1e-9


CORNER_BOX = [box(4, -1, 5, 1)]


def test_a_goal_just_outside_a_rounded_corner_is_reached_by_the_tactile_robot():
    # the goal 0.1 + 1e-8 from the corner (5, 1): the ring passes 1e-8 from it between two
    # step ends, and Tangent Bug with R = 0 used to go round and call it unreachable
    goal = (5.070710685189723, 1.0707106851897226)
    shortest = bug.shortest_path(CORNER_BOX, (0, 0), goal)
    assert shortest.length == pytest.approx(5.227, abs=0.001)
    r = bug.tangent_bug(CORNER_BOX, (0, 0), goal, sensor_range=0)
    assert r.status == "reached"
    assert r.length >= shortest.length - 1e-9
    assert clearance(r.path, CORNER_BOX) >= SAFETY - TOL


def corner_goals():
    """Goals round the four corners of the box, at 1e-8 to 1e-2 beyond the band, on the
    quarter of each corner's arc (its ends included)."""
    out = []
    for cx, cy in ((5, 1), (5, -1), (4, 1), (4, -1)):
        base = np.arctan2(np.sign(cy), np.sign(cx - 4.5))  # the corner's outward diagonal
        for gap in (1e-8, 1e-6, 1e-4, 1e-3, 1e-2):
            for a in np.linspace(-np.pi / 4, np.pi / 4, 5):
                r = SAFETY + gap
                out.append((cx + r * np.cos(base + a), cy + r * np.sin(base + a)))
    return out


@pytest.mark.slow
@pytest.mark.parametrize("name", list(bug.PLANNERS))
def test_goals_round_a_corner_just_beyond_the_band_are_reached(name):
    # 100 goals: every planner reaches each one (a safe path always exists), with the
    # longest step allowed
    failed = []
    for goal in corner_goals():
        r = bug.PLANNERS[name](CORNER_BOX, (0, 0), goal, step=0.1)
        if r.status != "reached" or not np.array_equal(r.path[-1], goal):
            failed.append((np.round(goal, 6).tolist(), r.status))
    assert failed == []


@pytest.mark.parametrize("R", [1e-300, 1e-12, 1e-9, 1e-6, 1e-3, 0.049])
def test_a_range_shorter_than_the_step_runs_as_the_tactile_robot(R):
    # such ranges used to give "unreachable" (1e-300, 1e-12) or run out of steps (1e-9, 1e-6)
    # round one box; now they run as R = 0, step for step
    tactile = bug.tangent_bug(CORNER_BOX, (0, 0), (10, 0), sensor_range=0)
    r = bug.tangent_bug(CORNER_BOX, (0, 0), (10, 0), sensor_range=R)
    assert r.status == "reached"
    assert np.array_equal(r.path, tactile.path)
    assert r.steps == tactile.steps


def test_a_range_of_one_step_is_a_range_sensor():
    # at R = step the robot senses by range: it finds a local minimum before the box, the
    # tactile robot is blocked by it
    r = bug.tangent_bug(CORNER_BOX, (0, 0), (10, 0), sensor_range=0.05)
    assert r.reached
    assert r.causes[0] == bug.LOCAL_MINIMUM
    assert bug.tangent_bug(CORNER_BOX, (0, 0), (10, 0), sensor_range=0.0).causes[0] == bug.BLOCKED


def test_causes_are_members_of_the_vocabulary_checked_when_the_result_is_made():
    path = np.array([[0.0, 0], [1, 0], [2, 0]])
    modes = [bug.MOTION_TO_GOAL, bug.BOUNDARY_FOLLOWING]
    r = bug.BugResult(path, modes, "reached", 2, ["local minimum"])
    assert r.causes[0] is bug.Cause.LOCAL_MINIMUM
    assert r.status is bug.Status.REACHED
    assert r.count("local minimum") == 1
    with pytest.raises(ValueError, match=r"^causes\[0\] must be one of"):
        bug.BugResult(path, modes, "reached", 2, ["a cause of thirty-odd characters"])
    with pytest.raises(ValueError, match=r"^modes\[0\] must be one of"):
        bug.BugResult(np.zeros((2, 2)), ["flying"], "reached", 1)
    with pytest.raises(ValueError, match="^status must be one of"):
        bug.BugResult(path, modes, "arrived", 2, ["blocked"])
    with pytest.raises(TypeError, match="^cause must be a Cause"):
        r.count(None)


def test_a_local_minimum_away_from_the_boundary_heads_for_the_endpoint_not_the_goal():
    # with R = 0.5 the wall world's local minimum is 0.5 before the wall: the robot then goes
    # to the boundary toward an endpoint (off the goal line), not straight at the goal
    wall = bug.wall_world()
    r = bug.tangent_bug(wall.obstacles, wall.start, wall.goal, sensor_range=0.5)
    i = r.switches[0]
    assert r.causes[0] == bug.LOCAL_MINIMUM
    assert r.modes[i] == bug.BOUNDARY_FOLLOWING
    approach = r.path[i + 1] - r.path[i]
    assert abs(approach[1]) > 1e-3  # it leaves the goal line at once


def test_leaving_toward_a_visible_point_of_the_followed_obstacle():
    # Tangent Bug at its local minimum by the wall's lower corner sees the whole bottom face
    # of the grown wall: its far end is nearer the goal than any point seen before, so the
    # robot leaves for it (d_reach from a point of the followed obstacle, not from T)
    wall = bug.wall_world()
    r = bug.tangent_bug(wall.obstacles, wall.start, wall.goal, sensor_range=np.inf)
    shortest = bug.shortest_path(wall.obstacles, wall.start, wall.goal)
    assert r.length <= 1.001 * shortest.length
    on_face = np.abs(r.path[:, 1] + 3.1) < 1e-9
    assert on_face.sum() >= 2


def test_corners_are_rounded_in_steps_of_step():
    # every planner walks the grown boundary in steps of `step` (Tangent Bug once took hops
    # of 0.005 round a corner, three times the steps): the steps of a run are its length
    # over the step, up to a few partial steps (a switch, an arrival at an endpoint after
    # which the heuristic no longer decreases, the last step)
    box_world = [box(4, -1, 5, 1)]
    for name, r in bug.run_planners(bug.World(tuple(box_world), (0, 0), (10, 0))).items():
        assert r.reached, name
        assert r.steps <= 1.05 * r.length / 0.05 + len(r.switches) + 2, name
        assert r.steps >= r.length / 0.05 - 1e-9, name


@pytest.mark.parametrize("planner", [bug.bug1, bug.bug2, bug.tangent_bug, bug.shortest_path])
def test_a_clash_of_two_arguments_names_the_one_far_from_its_default(planner):
    # step, safety and max_steps are each valid alone; where two clash, the message starts
    # with the one farther from the defaults (0.05, 0.1, 20000) in orders of magnitude
    square = [np.array([[3.0, 3.0], [4.0, 3.0], [4.0, 4.0], [3.0, 4.0]])]
    budgeted = planner is not bug.shortest_path
    cases = [({"safety": 3.0}, "safety")]  # the start lies within 3 of the square
    if budgeted:
        cases += [
            ({"safety": 1e-3}, "safety"),
            ({"safety": 1e-300}, "safety"),
            ({"step": 0.5}, "step"),
            ({"step": 5e-324}, "step"),
            ({"max_steps": 7}, "max_steps"),
            ({"max_steps": 100}, "max_steps"),
            ({"step": 1e-4, "max_steps": 1000}, "step"),
        ]
    for options, name in cases:
        with pytest.raises(ValueError, match=f"^{name} "):
            planner(square, (1.0, 1.0), (6.0, 6.0), **options)


def test_a_point_along_the_edge_the_robot_stands_on_is_not_in_sight():
    # on the enclosed world, once the robot keeps to its side of the goal line, Tangent Bug
    # (R = inf) met the boundary elsewhere and "saw" the next ring vertex along the edge it
    # stood on, a hair nearer the goal: it left for it (a hop of 0.006), was blocked at once
    # and went round a second time, 30.19 long. The ray along that edge meets the obstacle
    # at the robot itself, so the robot follows one loop and says unreachable
    w = bug.enclosed_world()
    r = bug.tangent_bug(w.obstacles, w.start, w.goal, sensor_range=np.inf)
    assert r.status == "unreachable"
    assert r.count(bug.LEAVE_CONDITION) == 0
    geo = bug.Geometry(bug.check_obstacles(w.obstacles), SAFETY)
    loop = max(ring.length for ring in geo.rings)
    assert r.length <= r.upto(r.switches[0]).length + loop + 1e-6  # then one loop, no more
