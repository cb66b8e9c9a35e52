"""The arm as a parameter: any arm of the AL5B's structure (5R; vertical waist, parallel
shoulder, elbow and wrist-pitch axes, then the roll) with other lengths and limits, checked
against roboticstoolbox-python and by round trips; the same arm in other units; views and
broadcasts refused from their shape."""

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose
from roboticstoolbox import DHRobot, RevoluteMDH

from lib import arm_paths, lynxmotion
from lib.dh import wrap
from lib.lynxmotion import AL5B, Arm, IKReason


def _random_arm(rng, scale=1.0):
    """An arm of the AL5B's structure with random lengths [m] and random joint ranges."""
    a3, a4, d5 = scale * rng.uniform(0.05, 0.3, 3)
    d1 = scale * rng.uniform(0.0, 0.2)
    centre = rng.uniform(-np.pi, np.pi, 5)
    half = rng.uniform(0.3, np.pi, 5)
    return Arm(d1=d1, a3=a3, a4=a4, d5=d5, limits=np.stack([centre - half, centre + half], 1))


def _reference(arm):
    """The same arm in roboticstoolbox-python, its table typed from the structure."""
    return DHRobot(
        [
            RevoluteMDH(alpha=0.0, a=0.0, d=arm.d1),
            RevoluteMDH(alpha=np.pi / 2, a=0.0, d=0.0),
            RevoluteMDH(alpha=0.0, a=arm.a3, d=0.0),
            RevoluteMDH(alpha=0.0, a=arm.a4, d=0.0),
            RevoluteMDH(alpha=-np.pi / 2, a=0.0, d=arm.d5),
        ]
    )


def _product_of_dh(arm, q):
    """T_0_5 as the product R_x(alpha) T_x(a) R_z(theta) T_z(d) of each link, written out."""
    T = np.eye(4)
    for alpha, a, theta, d in zip(
        np.radians([0, 90, 0, 0, -90]),
        [0, 0, arm.a3, arm.a4, 0],
        q,
        [arm.d1, 0, 0, 0, arm.d5],
        strict=True,
    ):
        ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
        T = T @ np.array(
            [
                [ct, -st, 0, a],
                [st * ca, ct * ca, -sa, -sa * d],
                [st * sa, ct * sa, ca, ca * d],
                [0, 0, 0, 1],
            ]
        )
    return T


@pytest.mark.parametrize("seed", range(8))
def test_fk_and_frames_of_generated_arms_equal_roboticstoolbox_and_the_dh_product(seed):
    rng = np.random.default_rng(seed)
    arm = _random_arm(rng)
    reference = _reference(arm)
    q = rng.uniform(-2 * np.pi, 2 * np.pi, (200, 5))
    T = arm.fk(q)
    assert_allclose(T, np.array(reference.fkine(q).A), rtol=0, atol=1e-12)
    for k in range(5):
        assert_allclose(T[k], _product_of_dh(arm, q[k]), rtol=0, atol=1e-12)
        frames = arm.frames(q[k])
        assert_allclose(frames[1:], np.array(reference.fkine_all(q[k]).A)[1:], atol=1e-12)
    assert_allclose(arm.position(q), T[:, :3, 3], rtol=0, atol=1e-12)


@pytest.mark.parametrize("seed", range(8))
def test_ik_of_generated_arms_round_trips(seed):
    rng = np.random.default_rng(100 + seed)
    arm = _random_arm(rng)
    q = rng.uniform(-np.pi, np.pi, (300, 5))
    p, psi = arm.position(q), arm.pitch(q)
    sol = arm.ik(p, psi, q[:, 4])
    assert sol.q.shape == (300, 4, 5)
    # every solution reaches the target with the pitch asked for
    filled = np.where(sol.ok[..., None], sol.q, 0.0)
    reached = arm.position(filled)
    err = np.linalg.norm(reached - p[:, None], axis=-1)
    assert np.all(err[sol.ok] < 1e-12 * (1 + arm.reach))
    assert_allclose(np.cos(arm.pitch(filled) - psi[:, None])[sol.ok], 1.0, atol=1e-12)
    # the configuration we started from is among them (away from the degenerate postures)
    gap = np.abs(wrap(filled - q[:, None])).max(axis=-1)
    regular = np.abs(np.sin(q[:, 2])) > 1e-3
    assert np.all(gap[regular].min(axis=1) < 1e-9)
    # within_limits is the arm's own
    assert np.array_equal(
        sol.inside,
        sol.ok
        & np.all(
            (filled >= arm.limits[:, 0] - 1e-12) & (filled <= arm.limits[:, 1] + 1e-12), axis=-1
        ),
    )


@pytest.mark.parametrize("seed", range(4))
def test_the_workspace_of_a_generated_arm_keeps_its_bounds(seed):
    arm = _random_arm(np.random.default_rng(200 + seed))
    q = arm.workspace_configurations(8)
    assert_allclose(q[:, :4].min(axis=0), arm.limits[:4, 0])
    assert_allclose(q[:, :4].max(axis=0), arm.limits[:4, 1])
    p = arm.workspace(8)
    from_shoulder = np.linalg.norm(p - [0.0, 0.0, arm.d1], axis=1)
    assert from_shoulder.max() <= arm.reach * (1 + 1e-12)
    assert np.linalg.norm(p[:, :2], axis=1).max() <= arm.reach * (1 + 1e-12)


def test_a_longer_forearm_is_one_replace_away_and_every_function_honours_it():
    longer = dataclasses.replace(AL5B, a4=0.15)
    assert longer.a4 == 0.15
    assert longer.limits is AL5B.limits or np.array_equal(longer.limits, AL5B.limits)
    upright = np.radians([0, 90, 0, -90, 0])
    assert_allclose(longer.fk(upright)[:3, 3], [0.0, 0.0, 0.45], atol=1e-12)
    assert_allclose(longer.frames(upright)[4, :3, 3], [0.0, 0.0, 0.35], atol=1e-12)
    assert longer.a[3] == 0.15
    # 0.33 m straight ahead at shoulder height, approached horizontally: the wrist is 0.23 m
    # from the shoulder, beyond the AL5B's 0.2 m and within the longer arm's 0.25 m
    target, psi = [0.33, 0.0, 0.1], np.radians(-90)
    assert AL5B.ik(target, psi).reason == IKReason.REACH
    found = longer.ik(target, psi)
    assert found.reason == IKReason.REACHED
    assert_allclose(longer.position(found.solutions), [target] * len(found.solutions), atol=1e-12)
    told = longer.ik_explain(target, psi)
    assert told.reason == IKReason.REACHED
    assert_allclose(told.reach, (0.05, 0.25), rtol=1e-12)
    assert longer.pitch_arcs(target).contains(psi)
    assert not AL5B.pitch_arcs(target).contains(psi)
    # the AL5B's workspace lies within 0.3 m of the shoulder, the longer arm's reaches beyond
    assert np.linalg.norm(AL5B.workspace(6) - [0, 0, 0.1], axis=1).max() <= 0.3 + 1e-12
    assert np.linalg.norm(longer.workspace(6) - [0, 0, 0.1], axis=1).max() > 0.34
    path = arm_paths.line_trajectory(
        [[0.33, 0.0, 0.1], [0.33, 0.05, 0.1]], psi, u=0.1, r=3, arm=longer
    )
    assert_allclose(longer.position(path.q), path.p, atol=1e-12)
    with pytest.raises(arm_paths.NoBranchError):
        arm_paths.line_trajectory([[0.33, 0.0, 0.1], [0.33, 0.05, 0.1]], psi, u=0.1, r=3)


def test_arms_compare_by_value_and_refuse_bad_parameters():
    assert Arm() == AL5B
    assert hash(Arm()) == hash(AL5B)
    assert dataclasses.replace(AL5B, d5=0.2) != AL5B
    assert AL5B.edge_tol == pytest.approx(1e-12)
    assert dataclasses.replace(AL5B, a3=1.0, a4=1.0).edge_tol == pytest.approx(1e-11)
    for kwargs, message in [
        ({"a3": 0.0}, "a3 must be positive"),
        ({"a4": -0.1}, "a4 must be positive"),
        ({"d5": np.nan}, "d5 must be finite"),
        ({"d1": -0.1}, "d1 must be >= 0"),
        ({"limits": np.zeros((4, 2))}, r"limits must have shape \(5, 2\)"),
        ({"limits": np.tile([1.0, 0.0], (5, 1))}, "limits must give each joint a range"),
        ({"limits": np.tile([-4.0, 4.0], (5, 1))}, "limits must give each joint a range"),
        ({"rel_tol": 0.1}, "rel_tol must be below 1e-3"),
    ]:
        with pytest.raises(ValueError, match=message):
            Arm(**kwargs)
    with pytest.raises(dataclasses.FrozenInstanceError):
        AL5B.a4 = 0.2
    with pytest.raises(ValueError, match="read-only"):
        AL5B.limits[0, 0] = 0.0


def test_the_shortcuts_are_the_al5b():
    q = np.random.default_rng(5).uniform(-np.pi, np.pi, (50, 5))
    assert_allclose(lynxmotion.fk(q), AL5B.fk(q), rtol=0, atol=0)
    assert np.array_equal(lynxmotion.LIMITS, AL5B.limits)
    assert (lynxmotion.D1, lynxmotion.A3, lynxmotion.A4, lynxmotion.D5) == (0.1, 0.1, 0.1, 0.1)
    p = lynxmotion.position(q)
    psi = lynxmotion.pitch(q[0])
    assert_allclose(lynxmotion.ik(p[0], psi), AL5B.ik(p[0], psi).solutions, rtol=0, atol=0)


def _urdf_deviation(arm, q):
    """The largest difference between yourdfpy's frames of ``arm.to_urdf()`` and
    ``arm.frames`` over the configurations ``q`` (M, 5)."""
    import io

    import yourdfpy

    robot = yourdfpy.URDF.load(io.StringIO(arm.to_urdf()))
    assert robot.actuated_joint_names == ["q1", "q2", "q3", "q4", "q5"]
    links = ["base_link", "link1", "link2", "link3", "link4", "link5"]
    worst = 0.0
    for qk in q:
        robot.update_cfg(qk)
        ours = arm.frames(qk)
        for i, link in enumerate(links):
            worst = max(worst, np.abs(robot.get_transform(link, "base_link") - ours[i]).max())
    return worst, robot


@pytest.mark.parametrize("seed", range(6))
def test_the_urdf_of_generated_arms_has_lib_s_forward_kinematics_in_yourdfpy(seed):
    rng = np.random.default_rng(300 + seed)
    arm = AL5B if seed == 0 else _random_arm(rng)
    q = rng.uniform(arm.limits[:, 0], arm.limits[:, 1], (40, 5))
    q[0], q[1] = arm.limits[:, 0], arm.limits[:, 1]  # the ends of every range
    worst, robot = _urdf_deviation(arm, q)
    assert worst < 1e-12
    for name, joint in robot.joint_map.items():
        k = int(name[1:]) - 1
        assert joint.type == "revolute"
        assert_allclose([joint.limit.lower, joint.limit.upper], arm.limits[k], rtol=0, atol=0)


def test_to_urdf_refuses_a_bad_name():
    with pytest.raises(ValueError, match="name must be letters"):
        AL5B.to_urdf('a"b')
    with pytest.raises(ValueError, match="name must be letters"):
        AL5B.to_urdf("")
    with pytest.raises(TypeError, match="name must be a string"):
        AL5B.to_urdf(3)


def _targets(rng, n=400):
    """Gripper points and pitches for the AL5B: reached ones, ones beyond reach, ones at full
    stretch (q3 = 0, the wrist on the edge of the links' reach) and on the base axis."""
    q = rng.uniform(-np.pi, np.pi, (n, 5))
    q[: n // 8, 2] = 0.0  # full stretch
    p, psi = AL5B.position(q), AL5B.pitch(q)
    p[n // 8 : n // 4] += rng.normal(0, 0.1, (n // 8, 3))  # some beyond reach
    p[n // 4 : n // 4 + 10, :2] = 0.0  # on the base axis
    return p, psi


@pytest.mark.parametrize("k", range(-6, 7))
def test_the_arm_in_other_units_gives_the_same_verdicts_and_scaled_answers(k):
    # the AL5B with every length times 10^k: the same solutions (angles to 1e-10 rad; at full
    # stretch the elbow angle is a square root of rounding), the same slots filled and within
    # the limits, the same reasons, and positions times 10^k (relative 1e-12)
    rng = np.random.default_rng(77)
    p, psi = _targets(rng)
    f = 10.0**k
    scaled = dataclasses.replace(AL5B, d1=0.1 * f, a3=0.1 * f, a4=0.1 * f, d5=0.1 * f)
    base, other = AL5B.ik(p, psi), scaled.ik(p * f, psi)
    assert np.array_equal(base.ok, other.ok)
    assert np.array_equal(base.inside, other.inside)
    assert list(base.reason) == list(other.reason)
    assert 0 < base.ok.sum() < base.ok.size
    q0, q1 = base.q[base.ok], other.q[other.ok]
    assert np.abs(wrap(q0 - q1)).max() < 1e-10
    reached = scaled.position(q1)
    err = np.linalg.norm(reached - (p * f)[np.nonzero(base.ok)[0]], axis=1)
    assert err.max() < 1e-12 * scaled.reach
    arcs0, arcs1 = AL5B.pitch_arcs(p).ok, scaled.pitch_arcs(p * f).ok
    assert np.array_equal(arcs0, arcs1)
    assert_allclose(scaled.workspace(5), f * AL5B.workspace(5), rtol=1e-12, atol=1e-12 * f)


@pytest.mark.parametrize("exponent", [3, 9, 15, 17, 45])
def test_ik_at_any_finite_pitch_reaches_its_target(exponent):
    # a pitch of 10^15 rad carries a rounding of 0.125 rad; reduced before it meets a length,
    # every solution still reaches the target and has that pitch as an angle
    rng = np.random.default_rng(exponent)
    q = rng.uniform(-np.pi, np.pi, (200, 5))
    p = AL5B.position(q)
    psi = rng.choice([-1.0, 1.0], 200) * 10.0**exponent * rng.uniform(1, 10, 200)
    sol = AL5B.ik(p, psi)
    filled = np.where(sol.ok[..., None], sol.q, 0.0)
    err = np.linalg.norm(AL5B.position(filled) - p[:, None], axis=-1)[sol.ok]
    assert sol.ok.any()
    assert err.max() < 1e-12
    angle = np.arctan2(np.sin(psi), np.cos(psi))
    assert_allclose(np.cos(AL5B.pitch(filled) - angle[:, None])[sol.ok], 1.0, atol=1e-12)


@pytest.mark.parametrize("name", ["fk", "frames", "position", "pitch", "within_limits"])
def test_a_broadcast_view_of_too_many_rows_is_refused_before_any_copy(name):
    import tracemalloc

    view = np.broadcast_to(np.zeros(5), (10**8, 5))  # 4 GB if it were copied
    tracemalloc.start()
    try:
        with pytest.raises(ValueError, match="^q asks for .* values, more than the limit"):
            getattr(AL5B, name)(view)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 10**7
    with pytest.raises(ValueError, match="^positions asks for"):
        AL5B.ik(np.broadcast_to(np.zeros(3), (10**8, 3)), 0.0)
    with pytest.raises(ValueError, match="^positions asks for"):
        AL5B.pitch_arcs(np.broadcast_to(np.zeros(3), (10**4, 10**4, 3)))
