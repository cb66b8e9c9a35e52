"""Inverse kinematics of the AL5B: round trips, counts, conventions, the reference library."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from numpy.testing import assert_allclose

from lib import lynxmotion
from lib.dh import wrap
from tests.reference import REFERENCE

joint_vectors = arrays(float, 5, elements=st.floats(-np.pi, np.pi))


def joint_distance(a, b):
    return np.abs(wrap(np.asarray(a) - np.asarray(b))).max(axis=-1)


def degenerate(q, tol=1e-6):
    """Postures whose joint angles the gripper point pins down poorly or not at all.

    Gripper point near the base axis (q1 free), wrist near the shoulder (q2 free), or elbow
    nearly straight or folded: there the two elbows nearly coincide, the position moves only
    to second order in q3, and IK recovers q3 only to about the square root of the tolerance.
    The position round trip is checked for these too; the joint-space one is not.
    """
    F = lynxmotion.frames(q)
    on_axis = np.hypot(*F[..., 5, :2, 3].T) < tol
    folded = np.linalg.norm(F[..., 4, :3, 3] - F[..., 2, :3, 3], axis=-1) < tol
    straight_or_folded = np.abs(np.sin(np.asarray(q)[..., 2])) < 1e-4
    return on_axis | folded | straight_or_folded


def assert_solutions_reach(q, position, pitch, roll, tol=1e-9):
    assert q.ndim == 2
    assert q.shape[1] == 5
    assert np.all(np.abs(lynxmotion.position(q) - position) < tol)
    assert np.all(np.abs(wrap(lynxmotion.pitch(q) - pitch)) < tol)
    assert np.all(np.abs(wrap(q[:, 4] - roll)) < tol)
    # wrapped to (-pi, pi], or turned by 2 pi into the joint's limits (-pi for q4, say)
    wrapped = (q > -np.pi) & (q <= np.pi)
    limits = (q >= lynxmotion.LIMITS[:, 0] - 1e-12) & (q <= lynxmotion.LIMITS[:, 1] + 1e-12)
    assert np.all(wrapped | limits)


@settings(max_examples=200)
@given(joint_vectors)
def test_round_trip_single(q):
    p, psi = lynxmotion.position(q), lynxmotion.pitch(q)
    solutions = lynxmotion.ik(p, psi, q[4])
    assert 1 <= len(solutions) <= 4
    assert_solutions_reach(solutions, p, psi, q[4])
    if not degenerate(q):
        assert joint_distance(solutions, q).min() < 1e-9


def test_round_trip_batch_10000():
    q = np.random.default_rng(21).uniform(-np.pi, np.pi, (10_000, 5))
    p, psi = lynxmotion.position(q), lynxmotion.pitch(q)
    sol = lynxmotion.ik_batch(p, psi, q[:, 4])
    solutions, ok = sol.q, sol.ok
    assert solutions.shape == (10_000, 4, 5)
    assert ok.shape == (10_000, 4)
    assert np.isnan(solutions[~ok]).all()
    assert not np.isnan(solutions[ok]).any()
    reached = lynxmotion.position(np.where(ok[..., None], solutions, 0.0))
    assert np.abs(reached - p[:, None])[ok].max() < 1e-9
    pitch_error = wrap(lynxmotion.pitch(np.where(ok[..., None], solutions, 0.0)) - psi[:, None])
    assert np.abs(pitch_error[ok]).max() < 1e-9
    distance = np.where(ok, joint_distance(solutions, q[:, None, :]), np.inf).min(axis=1)
    assert distance.max() < 1e-9


@pytest.mark.parametrize(
    "q",
    [
        [0.0, 0.0, 0.0, 1.5703125, 0.0],  # found by hypothesis: back family's wrist 1e-8 m
        [0.3, 1.0, np.pi - 1e-9, -0.5, 0.0],  # from the shoulder, arm all but folded
        [0.3, 1.0, np.pi - 1e-6, -0.5, 0.0],
        [0.3, 1.0, 1e-9, -0.5, 0.0],  # all but straight
        [0.3, 1.0, 1e-6, -0.5, 0.0],
    ],
)
def test_nearly_folded_or_straight_arms_keep_their_precision(q):
    q = np.array(q)
    p, psi = lynxmotion.position(q), lynxmotion.pitch(q)
    solutions = lynxmotion.ik(p, psi, q[4])
    assert_solutions_reach(solutions, p, psi, q[4], tol=1e-12)


def test_batch_equals_single_row_by_row():
    rng = np.random.default_rng(22)
    q = rng.uniform(-np.pi, np.pi, (300, 5))
    p = lynxmotion.position(q) + rng.normal(0, 0.05, (300, 3))  # some out of reach
    psi = rng.uniform(-np.pi, np.pi, 300)
    sol = lynxmotion.ik_batch(p, psi, 0.3)
    counts = set()
    for k in range(300):
        single = lynxmotion.ik(p[k], psi[k], 0.3)
        assert_allclose(single, sol.of(k)[0], rtol=0, atol=0)
        counts.add(len(single))
    assert {0, 2, 4} <= counts


def test_slots_follow_the_documented_order():
    q = np.radians([30, 110, -110, -30, 10])  # near the base axis: both families reach it
    sol = lynxmotion.ik_batch(lynxmotion.position(q)[None], lynxmotion.pitch(q), q[4])
    assert sol.ok[0].all()
    assert sol.of(0)[1] == list(lynxmotion.IK_BRANCHES)
    forward, back = sol.q[0, :2], sol.q[0, 2:]
    assert_allclose(forward[:, 0], q[0])
    assert_allclose(back[:, 0], wrap(q[0] + np.pi))
    # elbow up is sin q3 <= 0; the elbow is then higher than the straight line from shoulder
    # to wrist where the wrist lies in front of the shoulder (u > 0 along the arm's facing),
    # lower where it lies behind (u < 0)
    for pair in (forward, back):
        assert np.sin(pair[0, 2]) < 0 < np.sin(pair[1, 2])
        F = lynxmotion.frames(pair)
        shoulder, elbow, wrist = F[:, 2, :3, 3], F[:, 3, :3, 3], F[:, 4, :3, 3]
        t = np.sum((elbow - shoulder) * (wrist - shoulder), 1) / np.sum((wrist - shoulder) ** 2, 1)
        line_height = shoulder[:, 2] + t * (wrist[:, 2] - shoulder[:, 2])
        facing = np.stack([np.cos(pair[:, 0]), np.sin(pair[:, 0])], axis=1)
        u = np.sum((wrist - shoulder)[:, :2] * facing, axis=1)
        assert abs(u[0]) > 1e-3
        assert np.sign(elbow[0, 2] - line_height[0]) == np.sign(u[0])
        assert np.sign(elbow[1, 2] - line_height[1]) == -np.sign(u[1])
    assert lynxmotion.IK_BRANCHES[0] == "forward, elbow up"


def test_beyond_reach_gives_no_solution():
    assert lynxmotion.ik([0.5, 0.0, 0.1], 0.0).shape == (0, 5)
    assert lynxmotion.ik([0.0, 0.0, 0.51], 0.0).shape == (0, 5)
    sol = lynxmotion.ik_batch([[1.0, 1.0, 1.0]], 0.0)
    assert not sol.ok.any()
    assert np.isnan(sol.q).all()
    assert sol.counts.tolist() == [0]


def test_edge_of_reach_gives_one_solution_from_that_family():
    # arm stretched straight out, horizontal: the forward wrist is exactly a3 + a4 away
    q = lynxmotion.ik([0.3, 0.0, 0.1], np.radians(-90))
    assert len(q) == 1
    assert_allclose(q[0], np.radians([0, 0, 0, -90, 0]), atol=1e-12)
    # the back family at the edge of its reach (straight elbow); the forward one cannot reach
    q_back = np.radians([-90, 120, 0, -30, 0])
    p = lynxmotion.position(q_back)
    assert_allclose(p[:2], [0.0, 0.2], atol=1e-15)  # in front along +y: forward q1 is +90
    sol = lynxmotion.ik_batch(p[None], lynxmotion.pitch(q_back))
    assert sol.ok[0].tolist() == [False, False, True, False]
    assert joint_distance(sol.q[0, 2], q_back) < 1e-12


def test_gripper_point_on_the_base_axis_takes_q1_zero():
    q = lynxmotion.ik([0.0, 0.0, 0.25], np.radians(-90))
    assert len(q) == 4
    assert_allclose(q[:2, 0], 0.0)
    assert_allclose(q[2:, 0], np.pi)
    assert_solutions_reach(q, [0, 0, 0.25], np.radians(-90), 0.0)
    # any other waist angle reaches the same point: the convention picks one
    turned = q[0].copy()
    turned[0] = 1.0
    assert_allclose(lynxmotion.position(turned), [0, 0, 0.25], atol=1e-15)


def test_wrist_point_on_the_base_axis_is_not_special():
    # the report's m = (p_x - a_x d5) / c1 divides 0 by 0 here; the projection does not
    wrist = np.array([0.0, 0.0, 0.25])
    target = wrist + lynxmotion.D5 * np.array([0.0, 1.0, 0.0])  # pitch -90, reaching along +y
    q = lynxmotion.ik(target, np.radians(-90))
    assert len(q) == 2
    assert_solutions_reach(q, target, np.radians(-90), 0.0)
    assert_allclose(lynxmotion.frames(q)[:, 4, :3, 3], [wrist, wrist], atol=1e-12)


def test_wrist_at_the_shoulder_takes_q2_zero():
    # folded double: possible because a3 = a4; any q2 works, the convention gives 0
    target = [lynxmotion.D5, 0.0, lynxmotion.D1]  # wrist at the shoulder, gripper horizontal
    q = lynxmotion.ik(target, np.radians(-90))
    assert len(q) >= 1
    assert_allclose(q[0, 1], 0.0, atol=1e-12)
    assert_allclose(abs(q[0, 2]), np.pi)
    assert_solutions_reach(q, target, np.radians(-90), 0.0)


@pytest.mark.parametrize(
    "args, message",
    [
        (([0.1, 0.2], 0.0), r"position must have shape \(3,\)"),
        (([0.1, np.nan, 0.2], 0.0), "position must be finite"),
        (([0.1, 0.0, 0.2], np.inf), "pitch must be finite"),
        (([0.1, 0.0, 0.2], 0.0, np.nan), "roll must be finite"),
        (([0.1, 0.0, 0.2], np.array([0.0, 1.0])), "pitch must be one number"),
    ],
)
def test_ik_rejects_bad_input(args, message):
    with pytest.raises(ValueError, match=message):
        lynxmotion.ik(*args)


@pytest.mark.parametrize(
    "args, message",
    [
        (("here", 0.0), "position must be an array of real numbers"),
        (([0.1, 0.0, 0.2], "flat"), "pitch must be a real number"),
        (([0.1, 0.0, 0.2], 0.0, None), "roll must be a real number"),
    ],
)
def test_ik_rejects_the_wrong_type(args, message):
    with pytest.raises(TypeError, match=message):
        lynxmotion.ik(*args)


@pytest.mark.parametrize(
    "args, message",
    [
        ((np.zeros(3), 0.0), r"positions must have shape \(N, 3\)"),
        ((np.zeros((2, 2)), 0.0), r"positions must have shape \(\.\.\., 3\)"),
        ((np.zeros((2, 3)), np.zeros(3)), r"pitch must be a scalar or have shape \(2,\)"),
        ((np.zeros((2, 3)), 0.0, np.zeros((2, 1))), "roll must be a scalar"),
        ((np.full((2, 3), np.nan), 0.0), "positions must be finite"),
    ],
)
def test_ik_batch_rejects_bad_input(args, message):
    with pytest.raises(ValueError, match=message):
        lynxmotion.ik_batch(*args)


@settings(max_examples=150)
@given(joint_vectors)
def test_ik_pose_round_trip(q):
    T = lynxmotion.fk(q)
    solutions = lynxmotion.ik_pose(T)
    assert 1 <= len(solutions) <= 4
    assert_allclose(lynxmotion.fk(solutions), np.broadcast_to(T, (len(solutions), 4, 4)), atol=1e-9)
    if not degenerate(q):
        assert joint_distance(solutions, q).min() < 1e-9


def test_ik_pose_back_family_has_mirrored_pitch():
    q = np.radians([20, 70, -80, -40, 30])
    solutions = lynxmotion.ik_pose(lynxmotion.fk(q))
    back = solutions[np.isclose(solutions[:, 0], wrap(q[0] + np.pi))]
    assert len(back) >= 1
    assert_allclose(wrap(lynxmotion.pitch(back)), -lynxmotion.pitch(q))


def test_ik_pose_rejects_unreachable_orientation():
    T = lynxmotion.fk(np.radians([30, 60, -60, -45, 0]))
    twist = np.array([[1, 0, 0], [0, np.cos(0.3), -np.sin(0.3)], [0, np.sin(0.3), np.cos(0.3)]])
    T_bad = T.copy()
    T_bad[:3, :3] = T[:3, :3] @ twist  # tilt the approach axis sideways
    with pytest.raises(ValueError, match="orientation the 5-joint arm cannot take"):
        lynxmotion.ik_pose(T_bad)
    not_rigid = T.copy()
    not_rigid[0, 0] = 2.0
    with pytest.raises(ValueError, match="rigid transform"):
        lynxmotion.ik_pose(not_rigid)
    with pytest.raises(ValueError, match=r"T must have shape \(4, 4\)"):
        lynxmotion.ik_pose(np.eye(3))


def test_numerical_ik_of_the_toolbox_finds_one_of_ours():
    rng = np.random.default_rng(23)
    found = 0
    for _ in range(40):
        q = rng.uniform(-np.pi, np.pi, 5)
        T = lynxmotion.fk(q)
        solution = REFERENCE.ik_LM(
            T, q0=rng.uniform(-np.pi, np.pi, 5), joint_limits=False, tol=1e-20, ilimit=200
        )
        if not solution.success:
            continue
        found += 1
        assert joint_distance(lynxmotion.ik_pose(T), solution.q).min() < 1e-6
    assert found >= 30


def test_the_reported_solution_on_q4s_lower_limit_counts_inside():
    q = np.array([0.0, np.pi / 2, -np.pi / 4, -np.pi, 0.0])
    assert lynxmotion.within_limits(q)
    sol = lynxmotion.ik_batch(lynxmotion.position(q)[None], -3 * np.pi / 4)
    assert sol.counts_inside[0] >= 1


@pytest.mark.parametrize("joint", range(5))
@pytest.mark.parametrize("end", [0, 1])
def test_a_solution_on_any_joint_limit_counts_inside(joint, end):
    # 200 configurations within the limits with one joint exactly at one end of its range:
    # the IK of their gripper point finds each of them again, within the limits
    rng = np.random.default_rng(100 + 2 * joint + end)
    lo, hi = lynxmotion.LIMITS[:, 0], lynxmotion.LIMITS[:, 1]
    q = lo + (hi - lo) * rng.uniform(0.05, 0.95, (200, 5))
    q[:, joint] = lynxmotion.LIMITS[joint, end]
    assert lynxmotion.within_limits(q).all()
    sol = lynxmotion.ik_batch(lynxmotion.position(q), lynxmotion.pitch(q), q[:, 4])
    same = np.abs(wrap(sol.q - q[:, None, :])).max(axis=-1) < 1e-9  # (200, 4)
    assert np.all(np.any(same & sol.ok, axis=1))  # each configuration is one of the answers
    assert np.all(np.any(same & sol.inside, axis=1))  # and counts within the limits
    assert np.all(sol.counts_inside >= 1)
