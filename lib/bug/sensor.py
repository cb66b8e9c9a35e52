"""The range sensor rho_R(x, theta) of eqs 3.1-3.2, the report's sampled sensor (§3.3) and
the intervals of continuity (§3.1)."""

import numpy as np

from lib._checks import MAX_VALUES
from lib.bug.checks import (
    LIMIT,
    array,
    check_obstacles,
    count,
    entries,
    fast_array,
    point,
    positive,
)
from lib.bug.checks import sensor_range as check_range
from lib.obstacles import segment_projection

CHUNK = 1 << 20
"""Largest number of ray-edge pairs one vectorised pass of ``cast_rays`` holds in memory;
more rays, positions or edges are cast in chunks of this size (bounded memory)."""

SAMPLE_COST, EDGE_COST = 10, 10
"""Numbers of working memory ``sampled_scan`` holds at its peak per wall sample and per edge
(measured with tracemalloc: 9.0 and 10.0, so one more per sample is a margin): it refuses a
call whose ``SAMPLE_COST * samples + EDGE_COST * edges`` exceeds lib's budget
``MAX_VALUES``, before making the samples (and, for too many edges, before making the
edges)."""


def polygon_edges(obstacles):
    """All polygon edges as (E, 2, 2): start and end vertex of each edge."""
    return _polygon_edges(check_obstacles(obstacles))


def _polygon_edges(obstacles):
    """``polygon_edges`` of checked obstacles."""
    if not obstacles:
        return np.zeros((0, 2, 2))
    return np.concatenate([np.stack([v, np.roll(v, -1, axis=0)], axis=1) for v in obstacles])


def _edge_table(obstacles):
    """For each edge of ``polygon_edges``: its polygon, its position in it, the polygon's k."""
    sizes = [len(v) for v in obstacles]
    poly = np.repeat(np.arange(len(sizes)), sizes)
    pos = np.concatenate([np.arange(k) for k in sizes]) if sizes else np.zeros(0, int)
    return poly, pos, np.repeat(sizes, sizes)


def _neighbour_edges(a, b, table):
    """True where edges ``a`` and ``b`` are the same edge or meet at a vertex of a polygon."""
    poly, pos, k = table
    ok = (a >= 0) & (b >= 0)
    a, b = np.where(ok, a, 0), np.where(ok, b, 0)
    gap = np.mod(pos[a] - pos[b], k[a])
    return ok & (poly[a] == poly[b]) & ((gap == 0) | (gap == 1) | (gap == k[a] - 1))


def ray_hits(edges, origins, directions):
    """First hits of rays against segments: ray k leaves ``origins[k]`` along the unit vector
    ``directions[k]`` (the two broadcast, shape (..., 2)); edges (E, 2, 2).

    Worked in chunks of at most ``CHUNK`` ray-edge pairs (bounded memory). No checks.

    Returns
    -------
    ranges : ndarray, shape (...)
        Distance to the first edge crossed, ``inf`` for none.
    which : ndarray of int, shape (...)
        The index of that edge, -1 for none.
    """
    edges = _edges(edges)
    origins = fast_array(origins, "origins", last=2)
    directions = fast_array(directions, "directions", last=2)
    try:
        origins, directions = np.broadcast_arrays(origins, directions)
    except ValueError as exc:
        raise ValueError(
            f"directions must broadcast with origins {origins.shape}, got shape {directions.shape}"
        ) from exc
    shape = origins.shape[:-1]
    o, d = origins.reshape(-1, 2), directions.reshape(-1, 2)
    ranges, which = np.full(len(o), np.inf), np.full(len(o), -1)
    if len(edges) == 0:
        return ranges.reshape(shape), which.reshape(shape)
    a = edges[:, 0]
    e = edges[:, 1] - a
    # by columns: a0 is a[:, 0], and so on (the same arithmetic, on contiguous rows)
    a0, a1, e0, e1 = (np.ascontiguousarray(c) for c in (a[:, 0], a[:, 1], e[:, 0], e[:, 1]))
    rows = max(1, CHUNK // len(edges))
    for lo in range(0, len(o), rows):
        ok, dk = o[lo : lo + rows], d[lo : lo + rows]
        w0, w1 = a0 - ok[:, 0, None], a1 - ok[:, 1, None]  # w = a - o, (k, E) each
        d0, d1 = dk[:, 0, None], dk[:, 1, None]  # (k, 1)
        den = d0 * e1 - d1 * e0  # (k, E)
        crossing = np.abs(den) > 1e-15  # a parallel ray meets the edge at a vertex, if at all
        safe = np.where(crossing, den, 1.0)
        t = (w0 * e1 - w1 * e0) / safe
        u = (w0 * d1 - w1 * d0) / safe
        t = np.where(crossing & (t >= 0) & (u >= -1e-12) & (u <= 1 + 1e-12), t, np.inf)
        k = np.argmin(t, axis=1)
        best = t[np.arange(len(t)), k]
        ranges[lo : lo + rows] = best
        which[lo : lo + rows] = np.where(np.isfinite(best), k, -1)
    return ranges.reshape(shape), which.reshape(shape)


def cast_rays(edges, x, angles, sensor_range=np.inf):
    """The exact range function of a set of edges: rays from the points ``x`` (..., 2) at
    ``angles`` (n,), each reporting the distance to its first crossing of an edge of
    ``edges`` (E, 2, 2), ``inf`` when that is farther than ``sensor_range`` or there is none.
    Edges wholly beyond the range of every point are dropped first; the rest is worked in
    chunks (``ray_hits``). No checks: ``scan`` checks its arguments and calls this.

    Returns
    -------
    ranges : ndarray, shape (..., n)
    which : ndarray of int, shape (..., n)
        The index of the edge each ray meets first, -1 for none.
    """
    edges = _edges(edges)
    x = fast_array(x, "x", last=2)
    angles = fast_array(angles, "angles", shape=(None,))
    if not (type(sensor_range) is float and (0 <= sensor_range <= LIMIT or sensor_range == np.inf)):
        sensor_range = check_range(sensor_range)
    shape = x.shape[:-1] + (len(angles),)
    if len(edges) == 0 or len(angles) == 0:
        return np.full(shape, np.inf), np.full(shape, -1)
    index = np.arange(len(edges))
    if np.isfinite(sensor_range):  # edges wholly beyond the range of every point are unseen
        xs = x.reshape(-1, 2)
        near = np.zeros(len(edges), bool)
        rows = max(1, CHUNK // len(edges))
        for lo in range(0, len(xs), rows):
            _, dist = segment_projection(
                edges[None, :, 0], edges[None, :, 1], xs[lo : lo + rows, None]
            )
            near |= (dist <= sensor_range + 1e-12).any(axis=0)
        index = np.flatnonzero(near)
    d = np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    ranges, which = ray_hits(edges[index], x[..., None, :], d)
    seen = ranges <= sensor_range
    which = np.where(seen, index[np.maximum(which, 0)] if len(index) else -1, -1)
    return np.where(seen, ranges, np.inf), which


def scan(obstacles, x, n_rays=360, sensor_range=np.inf):
    """The range sensor rho_R(x, theta) of eqs 3.1-3.2 by exact ray casting.

    Rays leave ``x`` at ``theta_j = 2 pi j / n_rays``; each reports the distance to its first
    crossing of an obstacle edge (so nothing behind a nearer edge is seen, unlike the report's
    sampled sensor), or ``inf`` when that is farther than ``sensor_range``. ``x`` is meant to
    be outside the obstacles; ``sensor_range=0`` sees only what touches ``x``.

    Parameters
    ----------
    obstacles : sequence of (k, 2) arrays
    x : array_like, shape (..., 2)
    n_rays : int
    sensor_range : float, >= 0, may be inf

    Returns
    -------
    angles : ndarray, shape (n_rays,) [rad]
    ranges : ndarray, shape (..., n_rays)

    >>> wall = [[(2, -1), (3, -1), (3, 1), (2, 1)]]
    >>> angles, ranges = scan(wall, (0, 0), n_rays=4)
    >>> ranges.tolist()
    [2.0, inf, inf, inf]
    """
    obstacles = check_obstacles(obstacles)
    x = array(x, "x", last=2)
    n_rays = count(n_rays, "n_rays", minimum=1, maximum=100_000)
    if x.size // 2 * n_rays > 10_000_000:
        raise ValueError(
            f"x and n_rays ask for {x.size // 2} x {n_rays} ranges, more than the "
            "limit of 10000000 (fewer positions or rays)"
        )
    sensor_range = check_range(sensor_range)
    angles = 2 * np.pi * np.arange(n_rays) / n_rays
    return angles, cast_rays(_polygon_edges(obstacles), x, angles, sensor_range)[0]


def sampled_scan(obstacles, x, spacing=0.1, n_bins=360, sensor_range=np.inf):
    """The report's range sensor (§3.3, erratum E13): the nearest wall sample per direction
    bin, a sensor that sees through walls.

    Each polygon edge from vertex ``a`` to vertex ``b`` of length ``L`` holds
    ``k = max(floor(L / spacing), 1)`` samples ``a + (i / k) (b - a)``, ``i = 0 ... k - 1``
    (its start vertex, then every ``L / k >= spacing``; an edge shorter than ``spacing`` keeps
    only its start vertex). Bin ``j`` is centred on ``2 pi j / n_bins``, the angle of
    ``scan``'s ray ``j`` when ``n_rays = n_bins``, and is ``2 pi / n_bins`` wide: a sample
    falls into the bin whose centre is nearest its direction from ``x`` (a direction exactly
    on a border goes where ``numpy.round`` rounds a half, to even; a sample at ``x`` itself
    falls into bin 0). Each bin reports the distance from ``x`` to its nearest sample within
    ``sensor_range`` (inclusive), ``inf`` for none.

    Unlike ``scan``, a sample counts whether or not a nearer wall stands between it and ``x``:
    where the near wall has no sample in a bin the sensor reports a point on a wall behind
    it, and a bin that holds no sample reports ``inf`` though a wall crosses it. A reading is
    the distance to a point on a wall, so for ``x`` off the walls it is never nearer than the
    first hit along that point's own direction. (``scan`` can disagree: with ``x`` on a wall
    it passes the edges that run along its ray, and a ray cast in the rounded direction of a
    vertex can pass beside the vertex and see nothing.)

    Parameters
    ----------
    obstacles : sequence of (k, 2) arrays
    x : array_like, shape (2,)
    spacing : float, > 0
        The least distance between samples along an edge (world units).
    n_bins : int, 1 ... 100000
    sensor_range : float, >= 0, may be inf

    Returns
    -------
    ranges : ndarray, shape (n_bins,)

    Raises
    ------
    ValueError, TypeError
        For a bad argument (a wrong type gives ``TypeError``), named; ``ValueError`` naming
        ``spacing`` when its samples would not fit lib's memory budget (see ``SAMPLE_COST``),
        naming ``obstacles`` when their edges alone would not.

    Bin 0 sees the far corners (3, +-1) of a wall through its near face, where ``scan``'s
    ray 0 stops at 2:

    >>> wall = [[(2, -1), (3, -1), (3, 1), (2, 1)]]
    >>> np.round(sampled_scan(wall, (0, 0), spacing=5.0, n_bins=8), 3).tolist()
    [3.162, 2.236, inf, inf, inf, inf, inf, 2.236]
    """
    obstacles = check_obstacles(obstacles)
    x = point(x, "x")
    spacing = positive(spacing, "spacing")
    n_bins = count(n_bins, "n_bins", minimum=1, maximum=100_000)
    sensor_range = check_range(sensor_range)
    n_edges = sum(len(v) for v in obstacles)
    if (SAMPLE_COST + EDGE_COST) * n_edges > MAX_VALUES:  # one sample per edge at the least
        raise ValueError(
            f"obstacles: {n_edges} edges, each with one wall sample at the least, more than "
            f"lib's memory budget of {MAX_VALUES} numbers holds"
        )
    d = _wall_samples(_polygon_edges(obstacles), spacing) - x
    dist = np.hypot(d[:, 0], d[:, 1])
    turns = np.arctan2(d[:, 1], d[:, 0]) / (2 * np.pi)  # the direction in turns, [-1/2, 1/2]
    bins = np.round(turns * n_bins).astype(int) % n_bins
    seen = dist <= sensor_range
    ranges = np.full(n_bins, np.inf)
    np.minimum.at(ranges, bins[seen], dist[seen])
    return ranges


def _wall_samples(edges, spacing):
    """The samples of ``sampled_scan`` on edges (E, 2, 2), as (N, 2), edge by edge."""
    a = edges[:, 0]
    e = edges[:, 1] - a
    with np.errstate(over="ignore"):  # a tiny spacing asks for inf samples, refused below
        per_edge = np.maximum(np.floor(np.hypot(e[:, 0], e[:, 1]) / spacing), 1.0)
    if not SAMPLE_COST * per_edge.sum() + EDGE_COST * len(edges) <= MAX_VALUES:
        raise ValueError(
            f"spacing {spacing:g} asks for {per_edge.sum():.3g} wall samples, more than "
            f"lib's memory budget of {MAX_VALUES} numbers holds (a larger spacing)"
        )
    k = per_edge.astype(int)
    edge = np.repeat(np.arange(len(k)), k)
    i = np.arange(k.sum()) - np.repeat(np.cumsum(k) - k, k)  # the sample's place on its edge
    t = i / k[edge]  # exactly i / k: a sample on a bin's border stays on it
    return a[edge] + t[:, None] * e[edge]


def endpoints(x, angles, ranges, *, jump=0.2, obstacles=None):
    """The intervals of continuity of a scan and their endpoints O_i (report §3.1, Fig 3.1).

    Neighbouring rays (cyclically) are continuous when both ranges are finite and differ by at
    most ``jump`` (world units). A discontinuity is a switch between finite and infinite
    range, or a larger jump. An interval is a maximal run of continuous finite rays.
    A wall seen at a grazing angle makes large jumps between rays that hit the same edge;
    given the ``obstacles`` the scan was taken in, two rays that hit one edge, or two edges
    meeting at a polygon vertex, are continuous whatever the jump (``tangent_bug`` does this).

    Parameters
    ----------
    x : array_like, shape (2,)
        The sensor's position.
    angles, ranges : array_like, shape (n,)
        A scan, as from ``scan``.
    jump : float, > 0
    obstacles : sequence of (k, 2) arrays, optional
        The world of the scan, to recognise grazing walls.

    Returns
    -------
    points : ndarray, shape (m, 2)
        The hit points of each interval's first and last ray: rows ``2 j`` and ``2 j + 1``
        belong to interval ``j``. When every ray is finite and continuous (the robot is
        enclosed and sees all of it) there is one interval and no endpoint (m = 0).
    intervals : ndarray of int, shape (k, 2)
        ``(first, last)`` ray indices with ``first <= last < first + n``; the rays are
        ``first, ..., last`` taken modulo n.

    >>> angles = np.radians([0.0, 90.0, 180.0, 270.0])
    >>> pts, iv = endpoints((0, 0), angles, [1.0, 1.0, np.inf, np.inf])
    >>> np.round(pts, 6) + 0.0, iv
    (array([[1., 0.],
           [0., 1.]]), array([[0, 1]]))
    """
    x = point(x, "x")
    angles = array(angles, "angles", shape=(None,))
    ranges = _ranges(ranges, len(angles))
    jump = positive(jump, "jump")
    same = None
    if obstacles is not None and len(obstacles := check_obstacles(obstacles)):
        _, hit = cast_rays(_polygon_edges(obstacles), x, angles)
        same = _neighbour_edges(hit, np.roll(hit, -1), _edge_table(obstacles))
    return _endpoints(x, angles, ranges, jump, same)


def _edges(value):
    """Edges as a finite (E, 2, 2) float array (as ``polygon_edges`` makes them)."""
    arr = fast_array(value, "edges")
    if arr.ndim != 3 or arr.shape[1:] != (2, 2):
        raise ValueError(f"edges must have shape (E, 2, 2), got shape {arr.shape}")
    return arr


def _ranges(value, n):
    """A scan's ranges: n numbers >= 0, inf allowed (no echo), NaN not."""
    entries(value, "ranges")
    try:
        r = np.asarray(value)
    except ValueError as exc:
        raise ValueError(f"ranges must be a regular array of numbers, got {value!r}") from exc
    if r.dtype.kind not in "biuf":
        raise TypeError(f"ranges must be an array of real numbers, got {value!r}")
    r = r.astype(float)
    if r.shape != (n,):
        raise ValueError(
            f"ranges and angles disagree: ranges must have shape ({n},) like"
            f" angles, got shape {r.shape}"
        )
    if np.any(np.isnan(r)) or np.any(r < 0):
        raise ValueError("ranges must be >= 0 or inf, got NaN or a negative range")
    return r


def _endpoints(x, angles, ranges, jump, same=None):
    n = len(ranges)
    finite = np.isfinite(ranges)
    if not finite.any():
        return np.zeros((0, 2)), np.zeros((0, 2), dtype=int)
    nxt = np.roll(ranges, -1)
    with np.errstate(invalid="ignore"):
        big = np.abs(nxt - ranges) > jump
    if same is not None:
        big &= ~same
    cut = (finite != np.roll(finite, -1)) | (finite & big)
    if not cut.any():
        return np.zeros((0, 2)), np.array([[0, n - 1]])
    starts = np.flatnonzero(finite & np.roll(cut, 1))
    ends = np.flatnonzero(finite & cut)
    idx = np.searchsorted(ends, starts) % len(ends)
    last = np.where(ends[idx] >= starts, ends[idx], ends[idx] + n)
    intervals = np.column_stack([starts, last])
    rays = intervals.ravel() % n
    points = x + ranges[rays, None] * np.column_stack([np.cos(angles[rays]), np.sin(angles[rays])])
    return points, intervals
