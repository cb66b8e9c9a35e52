"""The pitches at which a point is reachable (lynxmotion.pitch_arcs, merge_arcs) and the
explanation of an IK answer (ik_explain), over generated targets with their boundaries."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from lib import lynxmotion as L
from lib import widgets

RNG_SEEDS = range(5)


def _targets(rng, n):
    """Points near and beyond the arm's reach, some on the base axis and at the shoulder."""
    p = rng.uniform([-0.35, -0.35, -0.25], [0.35, 0.35, 0.45], (n, 3))
    p[: n // 10, :2] = 0.0  # on the base axis
    p[n // 10] = [0.0, 0.0, L.D1]  # the shoulder itself
    reached = L.position(rng.uniform(-np.pi, np.pi, (n // 4, 5)))
    return np.vstack([p, reached])


def _solvable(p, psi):
    return L.ik_batch(p, psi).counts > 0


@pytest.mark.parametrize("seed", RNG_SEEDS)
def test_a_pitch_on_the_arcs_has_a_solution_and_one_off_them_has_none(seed):
    rng = np.random.default_rng(seed)
    p = _targets(rng, 2000)
    found = L.pitch_arcs(p)
    arcs = found.arcs
    psi = rng.uniform(-np.pi, np.pi, len(p))
    on = found.contains(psi)
    assert np.array_equal(found.ok, ~np.isnan(arcs[..., 0]))
    assert np.array_equal(on, _solvable(p, psi))
    # the ends of every arc: solvable there, and not just beyond (unless another arc goes on)
    for end, beyond in ((0, -1e-6), (1, 1e-6)):
        edge = arcs[..., end]
        has = ~np.isnan(edge)
        rows, slots = np.nonzero(has)
        at = edge[rows, slots]
        assert _solvable(p[rows], at).all()
        past = at + beyond
        full = arcs[rows, slots, 1] - arcs[rows, slots, 0] >= 2 * np.pi - 1e-9
        outside = ~L._on_arcs(arcs[rows], past) & ~full
        assert not _solvable(p[rows][outside], past[outside]).any()
        assert outside.sum() > 100  # the boundaries were tried


def test_arcs_of_known_points():
    # straight ahead at shoulder height, 0.2 m out: the forward wrist (0.2 + d5 sin psi,
    # -d5 cos psi) stays within 0.2 m for sin psi <= -1/4, the back one for sin psi >= 1/4
    arcs = L.merge_arcs(L.pitch_arcs([0.2, 0.0, L.D1]).arcs)
    a = np.arcsin(0.25)
    assert_allclose(arcs, [[-np.pi + a, -a], [a, np.pi - a]], atol=1e-12)
    # beyond a3 + a4 + d5 no pitch reaches
    assert not L.pitch_arcs([0.31, 0.0, L.D1]).ok.any()
    # at the shoulder every pitch reaches (the wrist is d5 <= a3 + a4 away)
    assert_allclose(L.merge_arcs(L.pitch_arcs([0.0, 0.0, L.D1]).arcs), [[-np.pi, np.pi]])


@pytest.mark.parametrize("seed", RNG_SEEDS)
def test_merged_arcs_are_the_same_set(seed):
    rng = np.random.default_rng(100 + seed)
    p = _targets(rng, 300)
    psi = rng.uniform(-np.pi, np.pi, 50)
    for arcs in L.pitch_arcs(p).arcs:
        merged = L.merge_arcs(arcs)
        assert np.all(np.diff(merged[:, 0]) > 0)
        assert np.array_equal(
            L._on_arcs(np.broadcast_to(merged, (50, *merged.shape)), psi),
            L._on_arcs(np.broadcast_to(arcs, (50, 4, 2)), psi),
        )


@pytest.mark.parametrize("huge", [False, True])
@pytest.mark.parametrize("seed", RNG_SEEDS)
def test_ik_explain_agrees_with_ik(seed, huge):
    # pitches within a turn, and pitches of 1e3 to 1e50 rad (which ik takes through their
    # sine and cosine: the explanation must read them the same way)
    rng = np.random.default_rng(200 + seed)
    p = _targets(rng, 200)
    psi = rng.uniform(-np.pi, np.pi, len(p))
    psi[:20] = np.repeat([-np.pi, np.pi], 10)  # the ends of the pitch slider's range
    if huge:
        psi = rng.choice([-1, 1], len(p)) * 10.0 ** rng.uniform(3, 50, len(p))
    for point, pitch in zip(p, psi, strict=True):
        e = L.ik_explain(point, pitch)
        q = L.ik(point, pitch)
        assert_allclose(e.q, q)
        inside = L.within_limits(q)
        assert e.reason == ("reach" if not len(q) else "reached" if inside.any() else "limits")
        assert np.array_equal(~e.outside.any(axis=1), inside)
        # the wrist is d5 behind the gripper point along the approach, d(shoulder) as stated
        assert_allclose(np.linalg.norm(e.wrist - point, axis=1), L.D5)
        assert_allclose(np.linalg.norm(e.wrist - [0, 0, L.D1], axis=1), e.wrist_distance)
        if e.reason == "reach":
            assert (e.wrist_distance > L.A3 + L.A4).all()
            assert widgets.ik_explanation_lines(e)
        if np.isfinite(e.nearest_pitch):
            assert len(L.ik(point, e.nearest_pitch))
            assert -np.pi < e.nearest_pitch <= np.pi  # lib's one convention (dh.wrap)
            if len(q):  # solved at the pitch asked for: the nearest pitch is that pitch
                angle = np.arctan2(np.sin(pitch), np.cos(pitch))
                assert_allclose(np.cos(e.nearest_pitch - angle), 1.0)
        else:
            assert not len(q) and not len(e.arcs)
        if e.reason == "limits":
            assert len(widgets.ik_explanation_lines(e)) == 1 + len(q)


def test_bad_input_names_the_argument():
    for bad in ([0.1, 0.2], [np.nan, 0, 0], "x"):
        with pytest.raises((ValueError, TypeError), match="position"):
            L.ik_explain(bad, 0.0)
    with pytest.raises(ValueError, match="pitch"):
        L.ik_explain([0.2, 0, 0.1], np.inf)
    with pytest.raises(ValueError, match="positions"):
        L.pitch_arcs([[0.1, 0.2]])
    with pytest.raises(ValueError, match="pitch"):
        L.pitch_arcs([[0.1, 0.2, 0.3]] * 2).contains([0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="arcs"):
        L.merge_arcs([[1.0, 0.0]])
    with pytest.raises(ValueError, match="arcs"):
        widgets.format_arcs([1.0, 2.0])


@pytest.mark.parametrize("seed", RNG_SEEDS)
def test_points_at_full_reach_have_their_window_of_pitch(seed):
    # a point a3 + a4 + d5 from the shoulder (and within ik's EDGE_TOL of it) is reached by
    # the stretched arm alone: its arcs are windows of microradians that ik solves, and a
    # point beyond the tolerance has none
    rng = np.random.default_rng(100 + seed)
    n = 400
    az = rng.uniform(-np.pi, np.pi, n)
    el = rng.uniform(-np.pi / 2, np.pi / 2, n)
    el[:20] = np.pi / 2  # straight up and down the base axis
    el[20:40] = -np.pi / 2
    direction = np.column_stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    full = L.A3 + L.A4 + L.D5
    shoulder = np.array([0.0, 0.0, L.D1])
    for extra, reached in ((0.0, True), (3e-13, True), (-3e-13, True), (1e-9, False)):
        p = shoulder + (full + extra) * direction
        found = L.pitch_arcs(p)
        assert np.array_equal(found.ok.any(axis=-1), np.full(n, reached))
        rows, slots = np.nonzero(found.ok)
        arcs = found.arcs[rows, slots]
        middle = arcs.mean(axis=-1)
        assert _solvable(p[rows], middle).all()
        for end, beyond in ((0, -1e-5), (1, 1e-5)):
            past = arcs[:, end] + beyond
            assert not _solvable(p[rows], past).any()


def test_the_explanation_at_full_reach_names_the_pitch_that_reaches():
    # straight above the shoulder at full reach: only the pitch along the arm reaches
    p = [0.0, 0.0, L.D1 + L.A3 + L.A4 + L.D5]
    assert _solvable(np.array([p]), np.array([0.0])).all()
    told = L.ik_explain(p, np.radians(5))
    assert told.reason == "reach"
    assert abs(told.nearest_pitch) < 1e-5


@pytest.mark.parametrize("seed", RNG_SEEDS)
def test_a_huge_pitch_is_on_the_arcs_exactly_when_ik_solves_it(seed):
    # ik takes a pitch through its sine and cosine; far from zero (1e3 rad up to the 1e50 that
    # lib accepts, both signs) the arcs must still agree with ik point by point
    rng = np.random.default_rng(200 + seed)
    p = _targets(rng, 1500)
    psi = rng.choice([-1, 1], len(p)) * 10.0 ** rng.uniform(3, 50, len(p))
    psi[:20] = np.float64(2**53) * np.arange(1, 21)  # integers too big to hold a fraction
    on = L.pitch_arcs(p).contains(psi)
    assert np.array_equal(on, _solvable(p, psi))
    assert 0.1 < on.mean() < 0.9  # both answers were tried


@pytest.mark.parametrize(
    "arcs",
    [[[1.0, 0.5]], [[-1.0, 2 * np.pi]], [[4.0, 4.5]], [[-3.5, -3.0]], [[0.0, np.nan]]],
)
def test_format_arcs_refuses_arcs_merge_arcs_never_gives(arcs):
    with pytest.raises(ValueError, match="^arcs"):
        widgets.format_arcs(arcs)


def test_format_arcs_takes_the_ends_of_its_range():
    assert widgets.format_arcs(np.empty((0, 2))) == "no pitch"
    assert widgets.format_arcs([[-np.pi, np.pi]]) == "every pitch"
    assert widgets.format_arcs([[np.pi, np.pi + 0.5]]) == "180 to -151 deg via 180"
