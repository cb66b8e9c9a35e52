"""The AL5B along paths: straight lines through the IK, whole-arm clearance, detours."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from lib import arm_paths, lynxmotion, obstacles
from lib.dh import wrap

VIA = np.array(
    [[0.2, 0.1, 0.1], [0.2, 0.05, 0.15], [0.2, 0.0, 0.1], [0.2, -0.05, 0.15], [0.2, -0.1, 0.1]]
)  # Table 1.4
PITCH = np.radians(-90)


def test_line_trajectory_stays_on_the_segments_without_flips():
    path = arm_paths.line_trajectory(VIA, PITCH, u=0.1, r=3)
    reached = lynxmotion.position(path.q)
    assert_allclose(reached, path.p, atol=1e-12)
    assert obstacles.path_deviation(reached, VIA, path.via) < 1e-9
    assert_allclose(path.p[path.via], VIA, atol=1e-12)
    assert np.abs(wrap(np.diff(path.q, axis=0))).max() <= arm_paths.MAX_JOINT_STEP
    assert lynxmotion.within_limits(path.q).all()
    assert_allclose(lynxmotion.pitch(path.q), PITCH, atol=1e-12)
    speed = np.linalg.norm(path.pd, axis=1)
    assert speed.max() <= 0.1 + 1e-12
    assert_allclose(speed[path.via], 0.0, atol=1e-12)  # it stops at every corner


def test_line_trajectory_is_read_only_and_compares_by_identity():
    path = arm_paths.line_trajectory(VIA[:2], PITCH, u=0.1, r=3)
    with pytest.raises(ValueError, match="read-only"):
        path.q[0, 0] = 1.0
    assert path == path
    assert path != arm_paths.line_trajectory(VIA[:2], PITCH, u=0.1, r=3)
    assert isinstance(hash(path), int)


def test_line_trajectory_refuses_a_line_out_of_reach():
    with pytest.raises(ValueError, match=r"no IK solution at sample \d+ of \d+, p = .*of reach"):
        arm_paths.line_trajectory([[0.2, 0.0, 0.1], [0.45, 0.0, 0.1]], PITCH, u=0.1, r=3)


def test_a_chosen_branch_is_used_or_refused_by_name():
    path = arm_paths.line_trajectory(VIA, PITCH, u=0.1, r=3, branch=0)
    assert path.branch == 0
    with pytest.raises(ValueError, match="chosen branch forward, elbow down holds no solution"):
        arm_paths.line_trajectory(VIA, PITCH, u=0.1, r=3, branch=1)


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        ({"branch": 7}, ValueError, "branch must be at most 3, got 7"),
        ({"branch": -1}, ValueError, "branch must be at least 0, got -1"),
        ({"branch": 1.0}, TypeError, "branch must be an integer"),
        (
            {"points": [[0.2, 0.0, 0.1], [0.2, 0.0, 0.1]]},
            ValueError,
            "points: consecutive points must differ",
        ),
        ({"points": VIA[:1]}, ValueError, r"points must have shape \(K, 3\) with K >= 2"),
        ({"points": VIA[:, :2]}, ValueError, r"points must have shape \(K, 3\)"),
        ({"pitch": np.nan}, ValueError, "pitch must be finite"),
        ({"pitch": "down"}, TypeError, "pitch must be a real number"),
        ({"u": 0.0}, ValueError, "u must be positive"),
        ({"r": 0.5}, ValueError, "r = t2 / t1 must be at least 1"),
        ({"dt": -0.01}, ValueError, "dt must be positive"),
    ],
)
def test_line_trajectory_rejects_bad_arguments(kwargs, error, message):
    args = {"points": VIA, "pitch": PITCH, "u": 0.1, "r": 3.0, **kwargs}
    with pytest.raises(error, match=message):
        arm_paths.line_trajectory(args.pop("points"), args.pop("pitch"), **args)


def test_clearance_equals_dense_sampling_of_every_link():
    rng = np.random.default_rng(41)
    q = rng.uniform(lynxmotion.LIMITS[:, 0], lynxmotion.LIMITS[:, 1], (200, 5))
    spheres = [obstacles.Sphere((0.15, 0.05, 0.2), 0.03), obstacles.Sphere((-0.1, 0.1, 0.1), 0.05)]
    fast = arm_paths.arm_clearance(q, spheres)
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
    naive = arm_paths.line_trajectory(VIA, PITCH, u=0.1, r=3)
    assert arm_paths.arm_clearance(naive.q, spheres).min() < 0
    plan = arm_paths.plan_around(VIA, spheres, PITCH, u=0.1, r=3, margin=0.005)
    assert plan.status == "detoured"
    assert len(plan.corners) == len(VIA) + 1  # one detour, and only where it is needed
    assert arm_paths.arm_clearance(plan.path.q, spheres).min() >= 0.005
    assert_allclose(plan.path.p[plan.path.via], plan.corners, atol=1e-12)


def test_a_clear_path_needs_no_detour():
    plan = arm_paths.plan_around(VIA, [obstacles.Sphere((-0.2, 0.0, 0.3), 0.02)], PITCH, u=0.1, r=3)
    assert plan.status == "clear"
    assert_allclose(plan.corners, VIA)


def test_impossible_detour_is_an_answer_found_in_bounded_time():
    big = [obstacles.Sphere((0.2, 0.075, 0.125), 0.2)]  # swallows the via points
    plan = arm_paths.plan_around(VIA[:2], big, PITCH, u=0.1, r=3, margin=0.005, max_lift=0.03)
    assert plan.status == "no detour"
    assert not plan.found
    assert plan.blocked == 0
    assert plan.path is None


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        ({"margin": np.nan}, ValueError, "margin must be finite"),
        ({"margin": -0.01}, ValueError, "margin must be >= 0"),
        ({"lift": 1e-9}, ValueError, "lift must be at least max_lift / 100"),
        ({"lift": 0.0}, ValueError, "lift must be positive"),
        ({"max_lift": np.inf}, ValueError, "max_lift must be finite"),
        ({"spheres": [(0.2, 0.0, 0.1)]}, TypeError, "spheres must be a sequence of"),
        ({"spheres": 3}, TypeError, "spheres must be a sequence of"),
        ({"u": -1.0}, ValueError, "u must be positive"),
        ({"u": np.nan}, ValueError, "u must be finite"),
        ({"u": 1e-3}, ValueError, "u = 0.001 .*more than the limit of"),
        (
            {"u": 0.02, "lift": 0.001, "max_lift": 0.1},
            ValueError,
            "u = 0.02 m/s asks for up to .* path samples over 401 trials",
        ),
        ({"r": 0.5}, ValueError, "r = t2 / t1 must be at least 1"),
        ({"r": "3"}, TypeError, "r must be a real number"),
        ({"pitch": np.nan}, ValueError, "pitch must be finite"),
        ({"roll": np.inf}, ValueError, "roll must be finite"),
        ({"roll": None}, TypeError, "roll must be a real number"),
        ({"points": VIA[:1]}, ValueError, "points must have shape"),
    ],
)
def test_plan_around_rejects_bad_arguments_before_searching(kwargs, error, message):
    args = {
        "points": VIA,
        "spheres": [obstacles.Sphere((0.2, 0.075, 0.125), 0.01)],
        "pitch": PITCH,
        "u": 0.1,
        "r": 3,
        **kwargs,
    }
    with pytest.raises(error, match=message):
        arm_paths.plan_around(args.pop("points"), args.pop("spheres"), args.pop("pitch"), **args)


def test_spheres_from_a_generator_are_seen_as_from_a_list():
    centre = tuple((VIA[0] + VIA[1]) / 2)
    listed = arm_paths.plan_around(VIA, [obstacles.Sphere(centre, 0.01)], PITCH, u=0.1, r=3)
    generated = arm_paths.plan_around(
        VIA, (obstacles.Sphere(centre, 0.01) for _ in range(1)), PITCH, u=0.1, r=3
    )
    assert generated.status == listed.status == arm_paths.DETOURED
    assert_allclose(generated.corners, listed.corners)
    clearance = arm_paths.arm_clearance(generated.path.q, [obstacles.Sphere(centre, 0.01)])
    assert clearance.min() >= 0.01


@pytest.mark.parametrize("seed", range(6))
def test_every_returned_path_keeps_the_margin(seed):
    # spheres placed at random near the path: whatever the status, a returned path keeps the
    # margin along its whole length, and "no detour" comes with no path
    rng = np.random.default_rng(seed)
    spheres = [
        obstacles.Sphere(
            tuple(VIA[k] + (VIA[k + 1] - VIA[k]) * rng.uniform(0.2, 0.8) + rng.normal(0, 0.01, 3)),
            rng.uniform(0.005, 0.02),
        )
        for k in range(len(VIA) - 1)
    ]
    plan = arm_paths.plan_around(VIA, spheres, PITCH, u=0.1, r=3, margin=0.005, max_lift=0.06)
    assert plan.status in (arm_paths.CLEAR, arm_paths.DETOURED, arm_paths.NO_DETOUR)
    if plan.status == arm_paths.NO_DETOUR:
        assert plan.path is None
    else:
        assert arm_paths.arm_clearance(plan.path.q, spheres).min() >= 0.005
        assert_allclose(plan.path.p[plan.path.via], plan.corners, atol=1e-12)


def test_a_path_with_too_many_samples_is_refused_by_its_speed():
    with pytest.raises(ValueError, match="u = 4.1e-06 gives .* samples of the path, more than"):
        arm_paths.line_trajectory(VIA, PITCH, u=4.1e-6, r=3)
    with pytest.raises(ValueError, match="dt = 1e-06 gives"):
        arm_paths.line_trajectory(VIA, PITCH, u=0.1, r=3, dt=1e-6)


def test_no_branch_is_its_own_error():
    with pytest.raises(arm_paths.NoBranchError, match="points: no continuous IK solution"):
        arm_paths.line_trajectory([[0.5, 0.0, 0.1], [0.6, 0.0, 0.1]], PITCH, u=0.1, r=3)
    assert issubclass(arm_paths.NoBranchError, ValueError)


# --- lines through u = 0 -------------------------------------------------------------------
# A ground truth of its own: Newton's method on the four equations (gripper point, pitch),
# continued from a generated posture along the line, step by step. Where it stays within the
# limits (with a margin) and away from the postures where the elbows meet, one continuous
# solution within the limits follows the line, and line_trajectory must follow it.


def _residual(q, target, psi):
    full = np.concatenate([q, np.zeros(q.shape[:-1] + (1,))], axis=-1)
    pitch = q[..., 1] + q[..., 2] + q[..., 3] - psi
    return np.concatenate([lynxmotion.position(full) - target, pitch[..., None]], axis=-1)


def _newton(q, target, psi, iterations=3, h=1e-7):
    for _ in range(iterations):
        f = _residual(q, target, psi)
        jacobian = ((_residual(q + h * np.eye(4), target, psi) - f) / h).T
        q = q - np.linalg.solve(jacobian, f)
    return q, np.abs(_residual(q, target, psi)).max()


def _continued(q0, a, b, psi, n=61):
    """q1..q4 at n evenly spaced points of a -> b, continued from q0 at the middle one."""
    s = np.linspace(0.0, 1.0, n)
    middle = n // 2
    out, worst = np.empty((n, 4)), 0.0
    out[middle] = q0
    for order in (range(middle + 1, n), range(middle - 1, -1, -1)):
        q = q0
        for k in order:
            q, residual = _newton(q, a + s[k] * (b - a), psi)
            worst = max(worst, residual)
            out[k] = q
    return out, worst


def _lines_through_u0(seed, per_sign=10, max_draws=2000):
    """Generated straight lines whose continuous solution crosses u = 0 (the wrist passing
    the vertical through the shoulder): ``(a, b, psi, Q)`` with Q the continued joints, half
    of them with the elbow's s3 > 0, half with s3 < 0. With a3 = a4, u = 0 within the limits
    means q3 = pi - 2 q2 with q2 in [67.5, 157.5] deg, so s3 > 0 for q2 < 90 deg."""
    rng = np.random.default_rng(seed)
    lo, hi = lynxmotion.LIMITS[:4, 0], lynxmotion.LIMITS[:4, 1]
    found = {1: [], -1: []}
    for _ in range(max_draws):  # bounded; the test asserts that enough were found
        if min(len(v) for v in found.values()) >= per_sign:
            break
        sign = 1 if len(found[1]) <= len(found[-1]) else -1
        q1 = rng.uniform(*np.radians([-85.0, 85.0]))
        q2 = rng.uniform(*np.radians([68.0, 89.5] if sign > 0 else [90.5, 157.0]))
        q3 = np.pi - 2 * q2
        q4 = wrap(rng.uniform(-np.pi, np.pi) - q2 - q3)
        q4 = q4 - 2 * np.pi if q4 > 0 else q4
        q0 = np.array([q1, q2, q3, q4])
        if not np.all((q0 > lo + 0.02) & (q0 < hi - 0.02)):
            continue
        psi = q2 + q3 + q4
        p0 = lynxmotion.position(np.append(q0, 0.0))
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        half = rng.uniform(0.005, 0.03)
        a, b = p0 - half * direction, p0 + half * direction
        Q, residual = _continued(q0, a, b, psi)
        u = 0.1 * np.cos(Q[:, 1]) + 0.1 * np.cos(Q[:, 1] + Q[:, 2])
        if (
            residual < 1e-12
            and np.all((Q > lo + 1e-3) & (Q < hi - 1e-3))
            and np.abs(np.diff(Q, axis=0)).max() < 0.02
            and np.abs(np.sin(Q[:, 2])).min() > 0.05
            and u.min() < 0 < u.max()
        ):
            found[sign].append((a, b, psi, Q))
    return found


@pytest.mark.parametrize("seed", [1, 2])
def test_every_line_through_u0_that_one_solution_follows_is_followed(seed):
    found = _lines_through_u0(seed)
    assert min(len(v) for v in found.values()) == 10
    pitches = np.degrees([psi for lines in found.values() for _, _, psi, _ in lines])
    # at u = 0 the limits allow pitches from -157.5 to 112.5 deg: the family spans most
    assert pitches.min() < -100
    assert pitches.max() > 60
    for sign, lines in found.items():
        for a, b, psi, Q in lines:
            assert np.all(np.sign(np.sin(Q[:, 2])) == sign)  # one elbow while u changes sign
            sol = lynxmotion.ik_batch(a + np.linspace(0, 1, len(Q))[:, None] * (b - a), psi)
            match = np.abs(wrap(sol.q[:, :, :4] - Q[:, None, :])).max(axis=-1) < 1e-9
            assert match.all(axis=0).sum() == 1  # one slot holds it at every point
            path = arm_paths.line_trajectory([a, b], psi, u=0.1, r=3)
            assert_allclose(lynxmotion.position(path.q), path.p, atol=1e-12)
            assert_allclose(lynxmotion.pitch(path.q), psi, atol=1e-12)
            assert lynxmotion.within_limits(path.q).all()
            assert np.abs(wrap(np.diff(path.q, axis=0))).max() <= arm_paths.MAX_JOINT_STEP


def test_the_line_of_the_old_exercise_is_followed_by_its_one_solution():
    # exactly one solution is within the limits at every point (counted on 1001 samples), and
    # it is continuous: q3 < 0 throughout
    a, b, psi = np.array([0.06, 0.02, 0.33]), np.array([0.06, 0.12, 0.27]), np.radians(-45)
    sol = lynxmotion.ik_batch(a + np.linspace(0, 1, 1001)[:, None] * (b - a), psi)
    assert (sol.counts_inside == 1).all()
    path = arm_paths.line_trajectory([a, b], psi, u=0.1, r=3)
    assert (path.branches == 0).all()
    assert (path.q[:, 2] < 0).all()
    assert np.abs(wrap(np.diff(path.q, axis=0))).max() < np.radians(1.0)


@pytest.mark.parametrize("pitch_deg", [-60.0, -30.0, 0.0])
def test_a_line_through_the_base_axis_is_followed_from_the_back_slot_into_the_forward_one(
    pitch_deg,
):
    # along the x axis through the base axis the waist can stay at q1 = 0 (within its
    # limits): behind the axis that solution is in a back slot (q1 = atan2 + pi), in front
    # in a forward one; the joints themselves move on smoothly
    path = arm_paths.line_trajectory(
        [[-0.03, 0.0, 0.3], [0.03, 0.0, 0.3]], np.radians(pitch_deg), u=0.1, r=3
    )
    assert_allclose(path.q[:, 0], 0.0, atol=1e-12)
    assert path.branches[0] in (2, 3)
    assert path.branches[-1] in (0, 1)
    assert np.abs(wrap(np.diff(path.q, axis=0))).max() <= arm_paths.MAX_JOINT_STEP
    assert_allclose(lynxmotion.position(path.q), path.p, atol=1e-12)


def test_a_line_that_passes_behind_the_base_axis_cannot_be_followed_and_is_refused_where():
    # (-0.05, 0.06, 0.3) -> (0.05, 0.06, 0.3) at pitch -30 deg. Any solution's waist angle is
    # theta(s) + n pi, theta = atan2(y, x) the gripper point's direction, which goes from 129.8
    # to 50.2 deg while the point stays 0.06 m off the base axis; along a continuous joint
    # path n is fixed, and q1 = theta lies within [-90, 90] deg only for x >= 0, q1 =
    # theta - 180 deg only for x <= 0. So no continuous solution within the limits exists,
    # though every point of the line has one.
    a, b, psi = np.array([-0.05, 0.06, 0.3]), np.array([0.05, 0.06, 0.3]), np.radians(-30)
    s = np.linspace(0, 1, 1001)
    theta = np.degrees(np.arctan2(0.06, a[0] + s * (b[0] - a[0])))
    assert np.all((theta > 50) & (theta < 130))
    for n in (0, -1):
        within = (theta + 180 * n >= -90) & (theta + 180 * n <= 90)
        assert within.any()
        assert not within.all()
    sol = lynxmotion.ik_batch(a + s[:, None] * (b - a), psi)
    assert sol.inside.any(axis=1).all()
    with pytest.raises(
        arm_paths.NoBranchError,
        match=r"at sample 67 of 135, p = \[0\.0003 0\.06 +0\.3 +\] the solution followed "
        r"from the start: back, elbow up leaves the limits \(q1 = -1\.57\d\d rad beyond",
    ):
        arm_paths.line_trajectory([a, b], psi, u=0.1, r=3)


def test_plan_around_tries_the_segment_on_every_branch_before_a_detour():
    # a sphere on the elbow of the elbow-up posture, halfway along: elbow up runs into it,
    # elbow down (within the limits too) keeps 3.5 cm; the segment as it is clears
    a, b, psi = [0.07, 0.163, 0.339], [0.081, 0.125, 0.34], np.radians(-44)
    sphere = [obstacles.Sphere((0.01, 0.019, 0.198), 0.01)]
    up = arm_paths.line_trajectory([a, b], psi, u=0.1, r=3, branch=0)
    down = arm_paths.line_trajectory([a, b], psi, u=0.1, r=3, branch=1)
    assert arm_paths.arm_clearance(up.q, sphere).min() < 0
    assert arm_paths.arm_clearance(down.q, sphere).min() > 0.03
    plan = arm_paths.plan_around([a, b], sphere, psi, u=0.1, r=3, margin=0.005)
    assert plan.status == arm_paths.CLEAR
    assert_allclose(plan.corners, [a, b])
    assert (plan.path.branches == 1).all()
    assert arm_paths.arm_clearance(plan.path.q, sphere).min() >= 0.005


def test_statuses_are_one_vocabulary_that_keeps_its_strings():
    import json

    assert arm_paths.CLEAR == "clear"
    assert json.dumps([arm_paths.NO_DETOUR]) == '["no detour"]'
    assert set(arm_paths.DetourStatus) == {arm_paths.CLEAR, arm_paths.DETOURED, arm_paths.NO_DETOUR}
    plan = arm_paths.DetourPlan("detoured", VIA, None)
    assert plan.status is arm_paths.DETOURED
    with pytest.raises(ValueError, match="status must be one of 'clear', 'detoured', 'no detour'"):
        arm_paths.DetourPlan("detour", VIA, None)
    assert json.dumps([lynxmotion.IKReason.REACH]) == '["reach"]'
    assert lynxmotion.ik_explain([0.5, 0.0, 0.1], 0.0).reason is lynxmotion.IKReason.REACH


def test_too_many_spheres_or_rows_are_refused_before_the_work():
    import tracemalloc

    many = [obstacles.Sphere((1.0, 1.0, float(k)), 0.01) for k in range(100_000)]
    with pytest.raises(ValueError, match="^spheres asks for .* values, more than the limit"):
        arm_paths.plan_around(VIA, many, PITCH, u=0.1, r=3)
    view = np.broadcast_to(np.zeros(5), (10**8, 5))
    tracemalloc.start()
    try:
        with pytest.raises(ValueError, match="^q asks for .* values"):
            arm_paths.arm_clearance(view, [obstacles.Sphere((0.2, 0.0, 0.2), 0.05)])
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 10**7
