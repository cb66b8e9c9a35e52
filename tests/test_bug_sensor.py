"""The report's sampled range sensor ``bug.sampled_scan`` (lib/bug/sensor.py) over generated
worlds: the eight families of ``bug_worlds`` and the report's random convex polygons
(``bug.random_obstacles``), 40 cases each, 360 in all. A case draws the sensor's position (the
start, a point anywhere in the world, inside an obstacle or not, or one beside a wall), the
spacing (fine, coarse, exactly one edge's length, or longer than every edge), the number of
bins (1, 2, 3, 8, 90, 360 or 1000) and the range (unlimited, a random one, 0, exactly a
vertex's distance, or just below it).

The wall samples are recomputed here, edge by edge, and each sample is placed in its direction
bin by comparing its direction with the bin centres ``2 pi j / n_bins``; a direction within
``ETA`` (in bins) of a border between two bins may belong to either.
"""

import math

import numpy as np
import pytest
from bug_worlds import FAMILIES, world
from shapely.geometry import LineString, Polygon

from lib import bug

SEEDS = range(40)
KINDS = sorted(FAMILIES) + ["random_obstacles"]
N_BINS = (1, 2, 3, 8, 90, 360, 1000)

#: a reading and the recomputed distance of its sample differ by the rounding of the sample's
#: position: one ulp of its place t on the edge (times the edge, at most 20 long here) and a
#: few of its coordinates and of x (at most 20 in size), 2.2e-16 x 100 in all; 1e-12 is far
#: above that and far below any distance between two samples (at least 0.02 apart)
TOL = 1e-12
#: the rounding of a direction, in bins (1000 bins at most: 1e-16 rad is 2e-14 bins)
ETA = 1e-9


def wall_samples(obstacles, spacing):
    """The wall samples as (N, 2) and the direction of the edge each lies on, (N, 2): edge a-b
    of length L holds k = max(floor(L / spacing), 1) samples a + (i / k)(b - a), i < k."""
    points, along = [], []
    for v in obstacles:
        v = np.asarray(v, float)
        for a, b in zip(v, np.roll(v, -1, axis=0), strict=True):
            k = max(int(math.hypot(*(b - a)) / spacing), 1)
            for i in range(k):
                points.append(a + (i / k) * (b - a))
                along.append(b - a)
    return np.array(points), np.array(along)


def bin_pairs(samples, x, n_bins):
    """(sample, bin) pairs: ``maybe`` where the sample's direction is in the bin or within
    ETA of its border, ``surely`` where it is in the bin and more than ETA from its border."""
    d = samples - x
    u = np.arctan2(d[:, 1], d[:, 0]) * n_bins / (2 * np.pi)  # the direction, in bins
    below = np.floor(u)
    frac = u - below  # 0 at the centre of bin `below`, 1 at the centre of the next
    lower, upper = below.astype(int) % n_bins, (below.astype(int) + 1) % n_bins
    index = np.arange(len(samples))

    def pairs(near_lower, near_upper):
        return (
            np.concatenate([index[near_lower], index[near_upper]]),
            np.concatenate([lower[near_lower], upper[near_upper]]),
        )

    maybe = pairs(frac <= 0.5 + ETA, frac >= 0.5 - ETA)
    surely = pairs(frac < 0.5 - ETA, frac > 0.5 + ETA)
    return maybe, surely


def edge_lengths(obstacles):
    return np.concatenate([np.hypot(*(np.roll(v, -1, axis=0) - v).T) for v in obstacles])


def obstacles_of(kind, seed):
    if kind == "random_obstacles":
        n = 1 + seed % 6
        return [np.asarray(v) for v in bug.random_obstacles((0, 0), (10, 8), n, seed=seed)]
    return [np.asarray(v, float) for v in world(kind, seed)[0]]


def case(kind, seed):
    """(obstacles, x, spacing, n_bins, sensor_range) of one generated case."""
    obstacles = obstacles_of(kind, seed)
    rng = np.random.default_rng([seed, sum(map(ord, kind))])
    vertices = np.vstack(obstacles)
    lengths = edge_lengths(obstacles)
    offset = KINDS.index(kind)  # each kind meets the choices in another order
    where = (seed + offset) % 3
    if where == 0:  # the origin: the start of most worlds here, a corner of the random box
        x = np.zeros(2)
    elif where == 1:
        x = rng.uniform(vertices.min(axis=0) - 1, vertices.max(axis=0) + 1)
    else:  # beside a wall: a point of a random edge, moved off it by up to 0.05
        v = obstacles[rng.integers(len(obstacles))]
        i = rng.integers(len(v))
        x = v[i] + rng.uniform(0.1, 0.9) * (v[(i + 1) % len(v)] - v[i])
        x = x + rng.uniform(-0.05, 0.05, 2)
    spacing = (
        np.exp(rng.uniform(np.log(0.02), np.log(0.3))),
        rng.uniform(0.3, 2.0),
        float(rng.choice(lengths)),  # an edge exactly one spacing long
        float(lengths.max()) * rng.choice([1.0, rng.uniform(1.0, 2.0)]),  # beyond every edge
    )[(seed + offset) % 4]
    n_bins = N_BINS[(seed + offset) % len(N_BINS)]
    vertex = np.hypot(*(vertices[rng.integers(len(vertices))] - x))
    sensor_range = (
        np.inf,
        rng.uniform(0.5, 8.0),
        0.0,
        float(vertex),  # exactly a sample's distance
        float(np.nextafter(vertex, 0)),  # just below it
    )[(seed + offset) % 5]
    return obstacles, x, spacing, n_bins, sensor_range


CASES = [(kind, seed) for kind in KINDS for seed in SEEDS]


BOUNDARIES = {
    "spacing beyond every edge",
    "spacing exactly an edge's length",
    "one bin",
    "range 0",
    "range inf",
    "range exactly a vertex's distance",
}


def boundaries(kind):
    """The boundary values the cases of ``kind`` reach."""
    out = set()
    for seed in SEEDS:
        obstacles, x, spacing, n_bins, sensor_range = case(kind, seed)
        lengths = edge_lengths(obstacles)
        dist = np.hypot(*(np.vstack(obstacles) - x).T)
        reached = {
            "spacing beyond every edge": spacing >= lengths.max(),
            "spacing exactly an edge's length": spacing in lengths,
            "one bin": n_bins == 1,
            "range 0": sensor_range == 0,
            "range inf": sensor_range == np.inf,
            "range exactly a vertex's distance": sensor_range in dist,
        }
        out |= {name for name, hit in reached.items() if hit}
    return out


@pytest.mark.parametrize("kind", KINDS)
def test_the_cases_of_each_kind_reach_every_boundary(kind):
    assert boundaries(kind) == BOUNDARIES


def readings(kind):
    """For each seed: the case, its readings, and the wall samples with their edges'
    directions, all of one generated case of ``kind``."""
    for seed in SEEDS:
        obstacles, x, spacing, n_bins, sensor_range = case(kind, seed)
        ranges = bug.sampled_scan(obstacles, x, spacing, n_bins, sensor_range)
        samples, along = wall_samples(obstacles, spacing)
        yield seed, (obstacles, x, spacing, n_bins, sensor_range), ranges, samples, along


@pytest.mark.parametrize("kind", KINDS)
def test_every_finite_reading_is_the_distance_of_a_wall_sample_in_its_bin(kind):
    faults = []
    for seed, (_, x, _, n_bins, _), ranges, samples, _ in readings(kind):
        (i, j), _ = bin_pairs(samples, x, n_bins)
        dist = np.hypot(*(samples - x).T)
        found = np.zeros(n_bins, bool)
        found[j[np.abs(ranges[j] - dist[i]) <= TOL]] = True
        if not found[np.isfinite(ranges)].all():
            faults.append((seed, np.flatnonzero(np.isfinite(ranges) & ~found)[:5]))
    assert not faults, faults


@pytest.mark.parametrize("kind", KINDS)
def test_each_bin_reads_its_nearest_sample_within_range(kind):
    # every sample surely in bin j and surely within range is at least as far as the reading
    # (an empty bin reads inf, so this also says that a bin with such a sample is finite)
    faults = []
    for seed, (_, x, _, n_bins, sensor_range), ranges, samples, _ in readings(kind):
        _, (i, j) = bin_pairs(samples, x, n_bins)
        dist = np.hypot(*(samples - x).T)
        inside = dist[i] <= sensor_range - TOL
        nearer = inside & ~(ranges[j] <= dist[i] + TOL)
        if nearer.any():
            faults.append((seed, j[nearer][:5], dist[i][nearer][:5], ranges[j][nearer][:5]))
    assert not faults, faults


@pytest.mark.parametrize("kind", KINDS)
def test_no_reading_is_nearer_than_the_first_hit_along_its_samples_direction(kind):
    # the sample a bin reports lies on a wall, so the exact ray cast along its direction
    # (``cast_rays``, which ``scan`` calls) meets a wall no farther away than the reading.
    # The ray crosses the sample's edge at the sample's distance in exact arithmetic; in
    # floats the sample lies a few ulps of its coordinates off the edge's line, and the
    # crossing moves along the ray by that over the sine of the angle between ray and edge:
    # the tolerance below, with a factor 64 over the few ulps (the largest shortfall over the
    # 360 cases is 1 % of it; its median is 2e-13).
    faults = []
    eps = np.finfo(float).eps
    for seed, (obstacles, x, _, n_bins, _), ranges, samples, along in readings(kind):
        (i, j), _ = bin_pairs(samples, x, n_bins)
        d = samples - x
        dist = np.hypot(*d.T)
        # the sample of each finite bin whose distance is nearest its reading
        finite = np.isfinite(ranges[j])
        i, j = i[finite], j[finite]
        order = np.lexsort((np.abs(ranges[j] - dist[i]), j))
        _, first = np.unique(j[order], return_index=True)
        i, j = i[order][first], j[order][first]
        if not len(i):
            continue
        direction = np.arctan2(d[i, 1], d[i, 0])
        hit, _ = bug.cast_rays(bug.polygon_edges(obstacles), x, direction)
        e = along[i] / np.hypot(*along[i].T)[:, None]
        sine = np.abs(d[i, 0] * e[:, 1] - d[i, 1] * e[:, 0]) / dist[i]
        scale = np.abs(x).max() + np.abs(samples[i]).max(axis=1) + np.hypot(*along[i].T)
        tol = 64 * eps * scale / np.maximum(sine, 1e-300)
        below = ranges[j] < hit - tol
        if below.any():
            faults.append((seed, j[below][:5], ranges[j][below][:5], hit[below][:5]))
    assert not faults, faults


@pytest.mark.parametrize("kind", KINDS)
def test_no_finite_reading_is_beyond_the_sensor_range(kind):
    beyond = []
    for seed, (*_, sensor_range), ranges, _, _ in readings(kind):
        if np.any(ranges[np.isfinite(ranges)] > sensor_range):
            beyond.append(seed)
    assert not beyond, beyond


def vertex_cases():
    """(obstacles, x, spacing, n_bins, nearest vertex distance) with a spacing longer than
    every edge (the vertices are the only samples) over every kind and seed."""
    for kind, seed in CASES:
        obstacles, x, _, n_bins, _ = case(kind, seed)
        spacing = float(edge_lengths(obstacles).max())
        nearest = float(np.hypot(*(np.vstack(obstacles) - x).T).min())
        yield obstacles, x, spacing, n_bins, nearest


def test_a_sample_at_exactly_the_sensor_range_is_seen():
    missed = [
        (x, nearest)
        for obstacles, x, spacing, n_bins, nearest in vertex_cases()
        if bug.sampled_scan(obstacles, x, spacing, n_bins, nearest).min() != nearest
    ]
    assert not missed, missed[:3]


def test_a_range_just_short_of_the_nearest_sample_sees_nothing():
    seen = [
        (x, nearest)
        for obstacles, x, spacing, n_bins, nearest in vertex_cases()
        if np.isfinite(
            bug.sampled_scan(obstacles, x, spacing, n_bins, np.nextafter(nearest, 0))
        ).any()
    ]
    assert not seen, seen[:3]


def test_with_a_spacing_beyond_every_edge_the_readings_are_vertex_distances():
    # an edge shorter than the spacing keeps one sample, its start vertex
    others = []
    for obstacles, x, spacing, n_bins, _ in vertex_cases():
        ranges = bug.sampled_scan(obstacles, x, spacing * 1.5, n_bins)
        vertex_distances = np.hypot(*(np.vstack(obstacles) - x).T)
        if not np.isin(ranges[np.isfinite(ranges)], vertex_distances).all():
            others.append(x)
    assert not others, others[:3]


def test_one_bin_reads_the_nearest_sample_of_all():
    off = []
    for kind, seed in CASES:
        obstacles, x, spacing, _, _ = case(kind, seed)
        (reading,) = bug.sampled_scan(obstacles, x, spacing, n_bins=1)
        samples, _ = wall_samples(obstacles, spacing)
        nearest = np.hypot(*(samples - x).T).min()
        if not abs(reading - nearest) <= TOL:
            off.append((kind, seed, reading, nearest))
    assert not off, off[:3]


def convex_cases():
    """One convex obstacle (a random hull, or one of the report's random polygons) and a
    point outside it: beyond the boundary, by a distance drawn from 0.2 to 6, along a random
    ray from the obstacle's centroid; the report's settings (spacing 0.1, 360 bins) and an
    unlimited range."""
    for seed in range(100):
        rng = np.random.default_rng([seed, 7])
        if seed % 2:
            (v,) = bug.random_obstacles((0, 0), (10, 8), 1, seed=seed, radius=(0.5, 2.0))
        else:
            v = world("convex_hull", seed)[0][0]
        polygon = Polygon(v)
        centre = np.array(polygon.centroid.coords[0])
        a = rng.uniform(0, 2 * np.pi)
        u = np.array([np.cos(a), np.sin(a)])
        # a convex polygon's boundary meets a ray from inside it once
        (exit_,) = polygon.exterior.intersection(LineString([centre, centre + 100 * u])).coords
        yield np.asarray(v, float), np.array(exit_) + rng.uniform(0.2, 6.0) * u


def hidden_readings(v, x, ranges):
    """The bins whose reported sample lies behind the near wall: the segment from x to it
    runs through the obstacle's interior."""
    polygon = Polygon(v)
    samples, _ = wall_samples([v], 0.1)
    (i, j), _ = bin_pairs(samples, x, 360)
    dist = np.hypot(*(samples - x).T)
    reported = np.abs(ranges[j] - dist[i]) <= TOL
    return {
        int(b)
        for a, b in zip(i[reported], j[reported], strict=True)
        if LineString([x, samples[a]]).intersection(polygon).length > 1e-9
    }


def test_the_sampled_sensor_sees_through_a_convex_obstacle_in_most_cases():
    # a tendency, the stronger the nearer the obstacle: in 88 of the 100 cases some bin
    # reports a point on the far side of the obstacle (the report's fault E13): in all 36
    # cases nearer than 2 to the obstacle, in 18 of the 29 farther than 4
    cases = list(convex_cases())
    through = [bool(hidden_readings(v, x, bug.sampled_scan([v], x, 0.1, 360))) for v, x in cases]
    assert np.mean(through) >= 0.8, np.mean(through)


def test_the_sampled_sensor_often_misses_a_wall_the_exact_one_sees():
    # a bin without a sample reads inf where scan's ray j, the bin's centre, meets a wall; a
    # tendency of near walls, whose samples lie far apart in angle: in 55 of the 100 cases,
    # 35 of the 36 nearer than 2 to the obstacle and none of the 29 farther than 4
    gaps = []
    for v, x in convex_cases():
        _, exact = bug.scan([v], x, n_rays=360)
        ranges = bug.sampled_scan([v], x, 0.1, 360)
        gaps.append(bool(np.any(np.isinf(ranges) & np.isfinite(exact))))
    assert np.mean(gaps) >= 0.4, np.mean(gaps)


def test_the_report_world_gives_the_chapters_counts():
    # chapter 5's erratum E13: at (1.9, 2.6) with R = 2, 19 bins read a point more than 0.05
    # behind the first hit and 56 read nothing where the exact sensor sees a wall
    w = bug.report_world()
    x = np.array([1.9, 2.6])
    _, exact = bug.scan(w.obstacles, x, n_rays=360, sensor_range=2.0)
    ranges = bug.sampled_scan(w.obstacles, x, spacing=0.1, n_bins=360, sensor_range=2.0)
    both = np.isfinite(ranges) & np.isfinite(exact)
    counts = (
        int((both & (ranges > exact + 0.05)).sum()),
        int((np.isinf(ranges) & np.isfinite(exact)).sum()),
    )
    assert counts == (19, 56)


SQUARE = [[(3.0, 3.0), (4.0, 3.0), (4.0, 4.0), (3.0, 4.0)]]
BAD = [
    # (argument, value, error)
    ("spacing", 0, ValueError),
    ("spacing", -0.1, ValueError),
    ("spacing", np.nan, ValueError),
    ("spacing", np.inf, ValueError),
    ("spacing", 1e-12, ValueError),  # 4e12 samples: refused before any is made
    ("spacing", 5e-324, ValueError),
    ("spacing", "0.1", TypeError),
    ("spacing", True, TypeError),
    ("spacing", [0.1, 0.2], TypeError),
    ("n_bins", 0, ValueError),
    ("n_bins", -360, ValueError),
    ("n_bins", 10**6, ValueError),  # beyond the bound on the bins
    ("n_bins", 10**400, ValueError),
    ("n_bins", 360.0, TypeError),
    ("n_bins", "360", TypeError),
    ("n_bins", True, TypeError),
    ("sensor_range", -1.0, ValueError),
    ("sensor_range", -np.inf, ValueError),
    ("sensor_range", np.nan, ValueError),
    ("sensor_range", "far", TypeError),
    ("sensor_range", None, TypeError),
    ("x", (1.0, 2.0, 3.0), ValueError),
    ("x", [[1.0, 2.0]], ValueError),
    ("x", (np.nan, 1.0), ValueError),
    ("x", (np.inf, 1.0), ValueError),
    ("x", "ab", TypeError),
    ("x", (True, False), TypeError),
    ("x", None, TypeError),
    ("obstacles", "square", TypeError),
    ("obstacles", 5, TypeError),
    ("obstacles", np.array(SQUARE[0]), ValueError),  # one polygon, not a sequence of them
    ("obstacles", [[(0.0, 0.0), (1.0, 0.0)]], ValueError),  # two vertices
    ("obstacles", [[(0, 0), (1, 1), (0, 1), (1, 0)]], ValueError),  # self-intersecting
    ("obstacles", [[(0.0, 0.0), (np.nan, 0.0), (0.0, 1.0)]], ValueError),
    ("obstacles", [[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)]], ValueError),  # zero area
]


@pytest.mark.parametrize(
    ("name", "value", "error"), BAD, ids=[f"{n}-{i}" for i, (n, _, _) in enumerate(BAD)]
)
def test_a_bad_argument_is_refused_by_name(name, value, error):
    args = dict(obstacles=SQUARE, x=(1.0, 1.0), spacing=0.1, n_bins=36, sensor_range=2.0)
    args[name] = value
    with pytest.raises(error, match=rf"^{name}\b"):
        bug.sampled_scan(**args)


@pytest.mark.parametrize("m", range(-3, 4))
def test_a_sample_exactly_on_a_bin_border_stays_on_it(m):
    # the wall x = 1 from y = -0.5 to 4.5 in samples 0.5 apart, scaled by 2**m (exact in
    # floating point): the 4th sample, at i / k = 3 / 10, is (1, 1), exactly on the border
    # of bins 0 and 1 at 45 degrees, which a half rounds to bin 0; bin 1's nearest is (1, 1.5)
    s = 2.0**m
    wall = [[(s, -0.5 * s), (s, 4.5 * s), (2 * s, 4.5 * s), (2 * s, -0.5 * s)]]
    ranges = bug.sampled_scan(wall, (0.0, 0.0), spacing=0.5 * s, n_bins=4)
    assert ranges[0] == s
    assert ranges[1] == math.hypot(s, 1.5 * s)


def test_more_edges_than_samples_allowed_are_refused_naming_the_obstacles(monkeypatch):
    # each edge keeps one sample whatever the spacing, so no spacing can help
    from lib.bug import sensor

    # the square's 4 edges cost 4 * (10 + 10) = 80 numbers at the least
    monkeypatch.setattr(sensor, "MAX_VALUES", 79)
    with pytest.raises(ValueError, match=r"^obstacles\b"):
        bug.sampled_scan(SQUARE, (1.0, 1.0), spacing=1e6)
