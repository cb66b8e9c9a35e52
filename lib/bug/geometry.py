"""Geometry of the robot's world: the obstacles grown by the safety distance.

The robot is a point that keeps a safety distance ``safety`` from every obstacle, so it moves
in the plane minus the obstacles grown by ``safety`` (the *grown obstacles*, a shapely buffer
with ``QUAD_SEGS`` segments per quarter circle). Overlapping obstacles grow into one. Every
planner plans on the grown obstacles: ``Geometry`` holds them, their boundary rings (``Ring``)
and the exact questions the planners ask of them (how far a straight move is free, what is in
sight, where the range function of the grown obstacles jumps). ``setup`` checks a planner's
arguments and its work budget and returns them as a ``Setup``.
"""

from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.polygon import orient

from lib._checks import blame, within_budget
from lib.bug.checks import (
    LIMIT,
    array,
    check_obstacles,
    count,
    fast_array,
    fast_number,
    fast_point,
    fast_positive,
    points,
    positive,
    world_array,
    world_obstacles,
    world_point,
    world_positive,
    world_range,
)
from lib.bug.checks import sensor_range as check_range
from lib.bug.sensor import polygon_edges
from lib.obstacles import segment_projection

QUAD_SEGS = 32
"""Segments per quarter circle of the buffer that makes the grown obstacles."""

EPS = 1e-9
"""A length below which two points are the same, in world units."""

USUAL = {"step": 0.05, "safety": 0.1, "max_steps": 20000}
"""The planners' default step, safety and max_steps: when two of them clash, the message
names the one farthest from its usual value (in orders of magnitude), the likelier fault."""


WORK_LIMIT = 2 * 10**9
"""Largest work a planner accepts, in vertex visits: its step budget (``max_steps``, or
fewer when the world needs fewer) times the number of grown boundary vertices."""


def clearance_tolerance(safety):
    """Largest amount by which a path may come closer than ``safety`` to an obstacle.

    The grown obstacles are polygons whose arcs are made of chords of circles of radius
    ``safety``. GEOS splits an arc of angle a into ``round(a / q)`` chords, q = pi / (2
    QUAD_SEGS), so a chord spans at most 1.5 q and its midpoint lies ``safety (1 - cos(0.75
    q))`` inside the circle: 6.8e-4 safety for ``QUAD_SEGS = 32``.

    >>> round(clearance_tolerance(0.1) / 0.1, 6)
    0.000678
    """
    safety = positive(safety, "safety")
    return float(safety * (1.0 - np.cos(0.75 * np.pi / (2 * QUAD_SEGS))))


def _row_norms(p):
    """``np.linalg.norm(p, axis=1)`` of a float (k, 2) array, the same numbers (the root of
    the sum of the two squares), column by column."""
    p0, p1 = p[:, 0], p[:, 1]
    return np.sqrt(p0 * p0 + p1 * p1)


def _is_scalar(value):
    """Whether ``value`` is one number's worth (a ragged sequence is not: the array check
    then names it)."""
    try:
        return np.ndim(value) == 0
    except ValueError:
        return False


class Ring:
    """A closed boundary ring of the grown obstacles, parametrised by arc length ``s``.

    ``coords`` (m + 1, 2) is closed (first point repeated last) and oriented with the grown
    obstacle on its left; ``component`` is the index of the grown polygon it bounds.
    """

    def __init__(self, coords, component):
        c = array(coords, "coords")
        if c.ndim != 2 or c.shape[1] != 2 or len(c) < 3:
            raise ValueError(f"coords must have shape (m + 1, 2) with m >= 2, got shape {c.shape}")
        component = count(component, "component", minimum=0)
        keep = np.r_[True, np.linalg.norm(np.diff(c, axis=0), axis=1) > 1e-12]
        c = c[keep]
        if np.linalg.norm(c[0] - c[-1]) > 1e-12:
            c = np.vstack([c, c[:1]])
        if len(c) < 4 or np.linalg.norm(c.max(axis=0) - c.min(axis=0)) <= 1e-9:
            raise ValueError(
                "coords must hold at least three distinct points, a ring of non-zero length"
            )
        self.coords = c
        self.seg = np.linalg.norm(np.diff(c, axis=0), axis=1)
        self.cum = np.r_[0.0, np.cumsum(self.seg)]
        self.length = float(self.cum[-1])
        self.component = component
        for a in (self.coords, self.seg, self.cum):
            a.setflags(write=False)

    def point(self, s):
        """The ring point at arc length ``s`` (any real, taken modulo the length)."""
        return self._at(fast_number(s, "s") if _is_scalar(s) else fast_array(s, "s"))

    def _at(self, s):
        """``point`` without its check, for arc lengths this class has computed."""
        s = np.mod(s, self.length)
        last = len(self.seg) - 1
        c = self.coords
        if np.ndim(s) == 0:  # one point (most calls): the same numbers without array overhead
            j = min(max(int(np.searchsorted(self.cum, s, side="right")) - 1, 0), last)
            return c[j] + (s - self.cum[j]) / self.seg[j] * (c[j + 1] - c[j])
        j = np.minimum(np.maximum(np.searchsorted(self.cum, s, side="right") - 1, 0), last)
        t = ((s - self.cum[j]) / self.seg[j])[..., None]
        return c[j] + t * (c[j + 1] - c[j])

    def project(self, p):
        """Arc length of the ring point nearest to ``p``, and the distance to it."""
        p = fast_point(p, "p")
        t, dist = segment_projection(self.coords[:-1], self.coords[1:], p)
        j = _first_nearest(dist, self.length)
        return float(np.mod(self.cum[j] + t[j] * self.seg[j], self.length)), float(dist[j])

    def walk(self, s, ds):
        """Points passed walking arc ``ds`` (signed) from ``s``: ring vertices, then the end,
        and the arc length of the end."""
        s, ds = fast_number(s, "s"), fast_number(ds, "ds")
        vertex_arcs = self.cum[:-1]
        turns = np.floor(min(s, s + ds) / self.length) - 1
        span = int(np.ceil(abs(ds) / self.length)) + 3
        within_budget(span * len(vertex_arcs), "ds", "ring arcs")
        arcs = (vertex_arcs[None, :] + self.length * (turns + np.arange(span))[:, None]).ravel()
        lo, hi = (s, s + ds) if ds >= 0 else (s + ds, s)
        inside = np.sort(arcs[(arcs > lo + 1e-12) & (arcs < hi - 1e-12)])
        if ds < 0:
            inside = inside[::-1]
        # the arc lengths are computed here from the checked s and ds: no check per point
        pts = np.concatenate((self._at(inside).reshape(-1, 2), self._at(s + ds)[None]))
        return pts, float(np.mod(s + ds, self.length))

    def tangent(self, s, h):
        """Unit tangent (direction of increasing ``s``) over the arc ``[s - h, s + h]``."""
        s, h = fast_number(s, "s"), fast_positive(h, "h")
        t = self._at(s + h) - self._at(s - h)
        return t / max(np.linalg.norm(t), 1e-300)


class Geometry:
    """The obstacles, their union, the grown obstacles and their boundary rings.

    Its tolerances (``EPS`` and the like) are lengths tuned for a safety distance near
    ``USUAL["safety"]``: the planners build it through ``setup``, which scales the world to
    units of ``safety / 0.1`` first.

    Attributes
    ----------
    obstacles : tuple of (k, 2) arrays
    safety : float
    union : shapely geometry of the real obstacles
    region : shapely (Multi)Polygon of the grown obstacles, prepared
    rings : list of Ring
    ring_edges : ndarray (E, 2, 2), with ``edge_ring`` (E,) the ring of each edge,
        ``edge_start`` and ``edge_offset`` (E, 2) each edge's start and its offset to its end,
        and ``ring_slices`` the slice of the edges of each ring (they are consecutive)
    span : float, the diagonal of the grown obstacles' bounding box (0 without any)
    vertices : ndarray (V, 2), the convex vertices of the rings (they bulge into free space),
        with ``before``, ``after`` (V, 2) their ring neighbours, ``vertex_ring`` (V,) and
        ``vertex_pos`` (V,) their ring and their place in it
    """

    def __init__(self, obstacles, safety):
        obstacles = check_obstacles(obstacles)
        safety = positive(safety, "safety")
        extent = max((float(np.abs(o).max()) for o in obstacles), default=0.0)
        if extent + safety > LIMIT:  # the grown obstacles must stay within the coordinates' bound
            raise ValueError(
                f"safety {safety:g} grows the obstacles beyond +-{LIMIT:g} (their "
                f"vertices reach {extent:g})"
            )
        self.obstacles = obstacles
        self.edges = polygon_edges(obstacles)
        self.safety = safety
        polygons = [Polygon(v) for v in obstacles]
        self.union = shapely.unary_union(polygons) if polygons else Polygon()
        region = self.union.buffer(safety, quad_segs=QUAD_SEGS) if polygons else Polygon()
        parts = [] if region.is_empty else list(getattr(region, "geoms", [region]))
        self.components = [orient(p, 1.0) for p in parts]
        self.rings = []
        for i, comp in enumerate(self.components):
            # float arrays, not shapely's coordinate sequences, which the check walks point
            # by point
            self.rings.append(Ring(np.asarray(comp.exterior.coords), i))
            self.rings.extend(Ring(np.asarray(hole.coords), i) for hole in comp.interiors)
        self.floor = safety - clearance_tolerance(safety) - 1e-12
        lo, hi = (region.bounds[:2], region.bounds[2:]) if parts else ((0, 0), (0, 0))
        self.span = float(np.hypot(hi[0] - lo[0], hi[1] - lo[1]))  # the grown obstacles' size
        sizes = [len(r.seg) for r in self.rings]
        if self.rings:
            self.ring_edges = np.concatenate(
                [np.stack([r.coords[:-1], r.coords[1:]], axis=1) for r in self.rings]
            )
        else:
            self.ring_edges = np.zeros((0, 2, 2))
        # what the hot queries use, computed once: each edge's start and its offset to the end
        self.edge_start = self.ring_edges[:, 0]
        self.edge_offset = self.ring_edges[:, 1] - self.edge_start
        # the same numbers as contiguous columns: the hot queries work column by column
        self._a0, self._a1 = (np.ascontiguousarray(c) for c in self.edge_start.T)
        self._e0, self._e1 = (np.ascontiguousarray(c) for c in self.edge_offset.T)
        self.edge_ring = np.repeat(np.arange(len(self.rings)), sizes).astype(int)
        bounds = np.r_[0, np.cumsum(sizes)].astype(int)
        self.ring_slices = [
            slice(int(lo), int(hi)) for lo, hi in zip(bounds[:-1], bounds[1:], strict=True)
        ]
        self.edge_pos = np.concatenate([np.arange(k) for k in sizes]) if sizes else np.zeros(0, int)
        pts, before, after, ring_of, pos = [], [], [], [], []
        for i, ring in enumerate(self.rings):
            v = ring.coords[:-1]
            p, q = np.roll(v, 1, axis=0), np.roll(v, -1, axis=0)
            a, b = v - p, q - v
            convex = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0] > 1e-15  # obstacle on the left
            pts.append(v[convex])
            before.append(p[convex])
            after.append(q[convex])
            ring_of.append(np.full(int(convex.sum()), i))
            pos.append(np.flatnonzero(convex))
        empty = np.zeros((0, 2))
        self.vertices = np.vstack(pts) if pts else empty
        self.before = np.vstack(before) if pts else empty
        self.after = np.vstack(after) if pts else empty
        self.vertex_ring = np.concatenate(ring_of).astype(int) if pts else np.zeros(0, int)
        self.vertex_pos = np.concatenate(pos).astype(int) if pts else np.zeros(0, int)
        # the offsets to each convex vertex's ring neighbours and their lengths (for endpoints)
        self._bp, self._ap = self.before - self.vertices, self.after - self.vertices
        self._bp_len, self._ap_len = np.hypot(*self._bp.T), np.hypot(*self._ap.T)
        self._v0, self._v1 = (np.ascontiguousarray(c) for c in self.vertices.T)
        self._bp0, self._bp1 = (np.ascontiguousarray(c) for c in self._bp.T)
        self._ap0, self._ap1 = (np.ascontiguousarray(c) for c in self._ap.T)
        self._qa = np.sum(self.edge_offset * self.edge_offset, axis=1)  # |edge|^2
        self.region = shapely.MultiPolygon(self.components) if self.components else Polygon()
        shapely.prepare(self.region)
        shapely.prepare(self.union)
        self._core = None
        for value in vars(self).values():  # never changed once built (``setup`` keeps some)
            if isinstance(value, np.ndarray):
                value.setflags(write=False)

    @property
    def size(self):
        """Number of boundary vertices of the grown obstacles (the unit of work per step)."""
        return len(self.ring_edges)

    @property
    def core(self):
        """The grown obstacles shrunk by 1e-7: a segment that meets it enters them, one that
        only touches their boundary does not."""
        if self._core is None:
            self._core = self.region.buffer(-1e-7) if self.components else Polygon()
            shapely.prepare(self._core)
        return self._core

    def free_length(self, x, target, length):
        """How far the robot can go from ``x`` toward ``target`` (up to ``length``) before it
        enters the grown obstacles (sliding along their boundary is allowed).

        Exact and vectorised: the segment is cut where it crosses ring edges, and the first
        piece whose midpoint lies inside the grown obstacles (shrunk by 1e-7) is where it
        enters."""
        x, target = fast_point(x, "x"), fast_point(target, "target")
        length = fast_number(length, "length")
        v = target - x
        dist = float(np.hypot(v[0], v[1]))
        if dist < EPS or length <= 0:
            return 0.0
        length = min(float(length), dist)
        if not self.components:
            return length
        u0, u1 = v / dist
        e0, e1 = self._e0, self._e1
        w0, w1 = self._a0 - x[0], self._a1 - x[1]  # w = edge start - x, by columns
        den = u0 * e1 - u1 * e0
        ok = np.abs(den) > 1e-15
        safe = np.where(ok, den, 1.0)
        t = (w0 * e1 - w1 * e0) / safe
        s = (w0 * u1 - w1 * u0) / safe
        hit = ok & (s >= -1e-12) & (s <= 1 + 1e-12) & (t > 1e-12) & (t < length - 1e-12)
        u = (u0, u1)
        if not hit.any():  # one piece, the whole segment
            mid = 0.5 * (0.0 + length)
            inside = shapely.contains_xy(self.core, x[0] + u[0] * mid, x[1] + u[1] * mid)
            return 0.0 if inside else length
        cuts = np.unique(np.concatenate(([0.0], t[hit], [length])))
        mids = 0.5 * (cuts[:-1] + cuts[1:])
        inside = shapely.contains_xy(self.core, x[0] + u[0] * mids, x[1] + u[1] * mids)
        first = np.flatnonzero(inside)
        return float(cuts[first[0]]) if len(first) else length

    def visible(self, x, pts):
        """For each point of ``pts`` (k, 2): is the segment from ``x`` to it free (it may
        touch the grown boundary, it does not enter a grown obstacle)?"""
        x, pts = fast_point(x, "x"), points(pts, "pts")
        return self.segments_free(np.broadcast_to(x, pts.shape), pts)

    def segments_free(self, a, b):
        """For each segment from ``a[k]`` to ``b[k]`` (k, 2): does it stay out of the grown
        obstacles (touching their boundary allowed)? The one sight test of every planner and
        of ``shortest_path``."""
        a, b = points(a, "a"), points(b, "b")
        if a.shape != b.shape:
            if len(a) != 1 and len(b) != 1:
                raise ValueError(
                    f"b must have the shape of a {a.shape} (or one point), got shape {b.shape}"
                )
            a, b = np.broadcast_arrays(a, b)
        if not self.components or len(a) == 0:
            return np.ones(len(a), bool)
        return ~shapely.intersects(self.core, shapely.linestrings(np.stack([a, b], axis=1)))

    def clear(self, a, b):
        """Is the segment from ``a`` to ``b`` at least ``safety`` from every obstacle, up to
        the buffer's chord error (the clearance every path keeps)?"""
        a, b = fast_point(a, "a"), fast_point(b, "b")
        if not self.obstacles:
            return True
        return self.union.distance(LineString([a, b])) >= self.floor

    def nearest_ring(self, p):
        """The index of the ring nearest to ``p``, the arc length of its point nearest to
        ``p`` and the distance to it."""
        p = fast_point(p, "p")
        if not self.rings:
            raise ValueError("p has no nearest ring: the world has no obstacles")
        a, b = self.ring_edges[:, 0], self.ring_edges[:, 1]
        t, dist = segment_projection(a, b, p)
        k = _first_nearest(dist, self.span)
        i = int(self.edge_ring[k])
        ring = self.rings[i]
        j = int(self.edge_pos[k])
        return i, float(np.mod(ring.cum[j] + t[k] * ring.seg[j], ring.length)), float(dist[k])

    def endpoints(self, x, sensor_range):
        """The endpoints O_i seen from ``x``: where the range function of the grown obstacles
        (range ``sensor_range``) is discontinuous, computed from the grown polygons.

        They are the convex ring vertices v in clear sight within the range whose line of
        sight from ``x`` touches the grown obstacle at v (both ring neighbours on one side
        of it: the range jumps past v), except the far end of an edge the line of sight
        grazes (the ray meets the edge's near end first, and the range jumps there; when x
        stands on the near end the far end is kept, the next boundary point), and, for a
        finite range, the boundary points in clear
        sight at distance exactly ``sensor_range`` (the range jumps to infinity there). The
        far side of a jump (where the grazing ray lands) is never nearer the goal by the
        heuristic than the vertex it passes, so it is not listed.

        Returns
        -------
        points : ndarray (m, 2)
        rings : ndarray of int (m,)
            The ring each endpoint lies on. The points are not yet checked for clear sight:
            ``visible`` does that, lazily, for the candidates a planner considers.
        """
        x = fast_point(x, "x")
        if not (
            type(sensor_range) is float and (0 <= sensor_range <= LIMIT or sensor_range == np.inf)
        ):
            sensor_range = check_range(sensor_range)
        # by columns (the offsets to the ring neighbours too: ``_bp0`` is ``_bp[:, 0]``)
        d0, d1 = self._v0 - x[0], self._v1 - x[1]  # d = vertex - x
        dist = np.hypot(d0, d1)
        safe = np.maximum(dist, 1e-300)
        sin_b = (d0 * self._bp1 - d1 * self._bp0) / (safe * self._bp_len)
        sin_a = (d0 * self._ap1 - d1 * self._ap0) / (safe * self._ap_len)
        split = ((sin_b < -1e-10) & (sin_a > 1e-10)) | ((sin_b > 1e-10) & (sin_a < -1e-10))
        # a ray grazing a straight edge meets its near end first: the range function jumps
        # there, so the far end of a grazed edge is no endpoint (unless x stands on the near
        # end, where the far end is the next boundary point the robot slides to)
        far_b = self._far_end(d0, d1, dist, self._bp0, self._bp1, sin_b, self._bp_len)
        far_a = self._far_end(d0, d1, dist, self._ap0, self._ap1, sin_a, self._ap_len)
        tangent = ~split & ~far_b & ~far_a & (dist > EPS) & (dist <= sensor_range)
        pts, rings = [self.vertices[tangent]], [self.vertex_ring[tangent]]
        if np.isfinite(sensor_range) and sensor_range > 0 and len(self.ring_edges):
            hit, which = self.circle_crossings(x, sensor_range)
            pts.append(hit)
            rings.append(self.edge_ring[which])
        return np.concatenate(pts), np.concatenate(rings).astype(int)  # (k, 2) blocks

    @staticmethod
    def _far_end(d0, d1, dist, nb0, nb1, sin_nb, nb_len):
        """For vertices seen along ``(d0, d1)`` (from x, lengths ``dist``) with a ring
        neighbour at offset ``(nb0, nb1)`` (of length ``nb_len``): is the neighbour on the
        line of sight, between x and the vertex, and not where x stands?"""
        along = -(d0 * nb0 + d1 * nb1)  # > 0: the neighbour is nearer x
        gap = dist - nb_len  # distance from x to the neighbour
        return (np.abs(sin_nb) <= 1e-10) & (along > 0) & (gap > EPS)

    def circle_crossings(self, x, radius, edges=None):
        """Points where the circle of ``radius`` about ``x`` crosses ring edges (all of them,
        or the indices ``edges``), and the edge index of each."""
        x, radius = fast_point(x, "x"), fast_positive(radius, "radius", allow_zero=True)
        if edges is None:  # all of them: the arrays computed once
            index = np.arange(len(self.ring_edges))
            a, e, qa = self.edge_start, self.edge_offset, self._qa
        else:
            index = _edge_index(edges, len(self.ring_edges))
            a, e, qa = self.edge_start[index], self.edge_offset[index], self._qa[index]
        w0, w1 = a[:, 0] - x[0], a[:, 1] - x[1]  # w = a - x, by columns
        qb = 2 * (w0 * e[:, 0] + w1 * e[:, 1])
        qc = (w0 * w0 + w1 * w1) - radius * radius
        disc = qb * qb - 4 * qa * qc
        ok = disc >= 0
        root = np.sqrt(np.where(ok, disc, 0.0))
        out, which = [], []
        for sign in (-1.0, 1.0):
            t = (-qb + sign * root) / (2 * qa)
            keep = ok & (t >= 0) & (t <= 1) & ((root > 0) | (sign < 0))
            out.append(a[keep] + t[keep, None] * e[keep])
            which.append(index[keep])
        return np.concatenate(out), np.concatenate(which)  # (k, 2) blocks

    def boundary_distance(self, pts):
        """Distance from each point of ``pts`` (k, 2) to the grown boundary (inf without
        obstacles), vectorised over points and ring edges."""
        pts = points(pts, "pts")
        if not len(self.ring_edges):
            return np.full(len(pts), np.inf)
        a, b = self.ring_edges[None, :, 0], self.ring_edges[None, :, 1]
        _, dist = segment_projection(a, b, pts[:, None])
        return dist.min(axis=1)

    def on_boundary(self, p, tol=1e-9):
        """Is ``p`` on the grown boundary (within ``tol``)?"""
        p, tol = fast_point(p, "p"), fast_positive(tol, "tol", allow_zero=True)
        return bool(self.rings) and self.nearest_ring(p)[2] <= tol


def _first_nearest(dist, length):
    """The last index of the smallest of ``dist``, counting as equal the distances within
    1e-12 ``length`` of it: a tie (a symmetric world's two nearest points) is broken by the
    order of the edges, never by the rounding of the coordinates, so a world in other units
    picks the same point (the last, as the rounding happened to pick in the book's worlds:
    their runs are unchanged)."""
    return int(np.flatnonzero(dist <= dist.min() + 1e-12 * length)[-1])


def _edge_index(edges, n):
    """``edges`` as a 1-D array of edge indices within ``[0, n)``."""
    try:
        arr = np.asarray(None if isinstance(edges, str | bytes) else edges)
    except ValueError:  # ragged
        arr = np.asarray(None)
    if arr.ndim == 1 and arr.size == 0:
        return np.zeros(0, int)
    if arr.dtype.kind not in "iu" or arr.ndim != 1:
        raise TypeError(f"edges must be a 1-D sequence of edge indices, got {edges!r:.80}")
    if arr.size and (arr.min() < 0 or arr.max() >= n):
        raise ValueError(f"edges must be indices within [0, {n}), got {arr.min()} to {arr.max()}")
    return arr


def nearest_on_polyline(path, x):
    """The point of the polyline ``path`` (n >= 2, 2) nearest to ``x`` (the first such along
    it), its distance to ``x`` and the arc length along the polyline up to it.

    >>> q, d, arc = nearest_on_polyline(np.array([(0.0, 0), (1, 0), (1, 1)]), (2, 0.5))
    >>> q.tolist(), float(d), float(arc)
    ([1.0, 0.5], 1.0, 1.5)
    """
    # the quick checks: a planner calls this on its own float arrays every boundary step
    path, x = fast_array(path, "path"), fast_point(x, "x")
    if path.ndim != 2 or path.shape[1] != 2 or len(path) < 2:
        raise ValueError(f"path must have shape (n, 2) with n >= 2, got shape {path.shape}")
    a, b = path[:-1], path[1:]
    t, dist = segment_projection(a, b, x)
    k = int(np.argmin(dist))
    seg = _row_norms(b - a)
    return a[k] + t[k] * (b[k] - a[k]), float(dist[k]), float(seg[:k].sum() + t[k] * seg[k])


def safety_rings(obstacles, safety):
    """The boundary rings of the obstacles grown by ``safety``: the curves boundary following
    walks, each a closed ``(m, 2)`` array (first point repeated last).

    >>> [r.shape[1] for r in safety_rings([[(0, 0), (1, 0), (0, 1)]], 0.1)]
    [2]
    """
    obstacles = world_obstacles(obstacles)
    safety = world_positive(safety, "safety")
    run = setup(obstacles, np.zeros(2), np.zeros(2), safety, safety, 1, budget=False, ends=False)
    return [run.world(ring.coords) for ring in run.geometry.rings]


def clearance(path, obstacles):
    """Smallest distance from a polyline ``path`` (N, 2) to the obstacles (inf without any),
    for lengths of any size within lib's ``MAX_MAGNITUDE`` (shapely's exact distance).

    >>> clearance([(0, 0), (2, 0)], [[(0.5, 1), (1.5, 1), (1, 2)]])
    1.0
    """
    path = world_array(path, "path")
    obstacles = world_obstacles(obstacles)
    if path.ndim != 2 or path.shape[1] != 2 or len(path) < 1:
        raise ValueError(f"path must have shape (N, 2) with N >= 1, got shape {path.shape}")
    if not obstacles:
        return float("inf")
    union = shapely.unary_union([Polygon(v) for v in obstacles])
    line = LineString(path) if len(path) > 1 else Point(path[0])
    return float(union.distance(line))


@dataclass(frozen=True, eq=False)
class Setup:
    """A planner's checked arguments, in units of ``unit`` world units (the safety distance
    over ``USUAL["safety"]``, so that the planners' own tolerances are relative to it): the
    ``geometry`` of the scaled obstacles, ``start`` and ``goal`` (2,), ``step``, ``safety``,
    ``max_steps`` and ``sensor_range``; ``world_start`` and ``world_goal`` are start and goal
    as given (the ends of every path). With the usual safety 0.1, ``unit`` is exactly 1."""

    geometry: Geometry
    start: np.ndarray
    goal: np.ndarray
    step: float
    safety: float
    max_steps: int
    unit: float = 1.0
    sensor_range: float = np.inf
    world_start: np.ndarray = None
    world_goal: np.ndarray = None

    def world(self, pts):
        """Points ``pts`` (k, 2) of the scaled problem in world units."""
        return points(pts, "pts") * self.unit


SPAN = 2e6
"""A planner's world (the obstacles' vertices, start and goal) lies within +-``SPAN`` safety
distances of the origin: its lengths are then scaled to units of ``safety / 0.1`` and stay
within the geometry's ``LIMIT``, where the planners' tolerances (1e-9 and so on, 1e-8
safety) are far above the rounding of the coordinates."""


GEOMETRIES = 8
"""How many of the geometries ``setup`` built last it keeps, to hand out again to a planner
asked about the same obstacles and safety (a world's planners and its shortest path share one:
building it costs as much as a short run)."""

_built = {}  # (safety, the obstacles' shapes and bytes) -> Geometry, the newest last


def _geometry(obstacles, safety):
    """``Geometry(obstacles, safety)`` for checked obstacles, from the last ``GEOMETRIES``
    built when the same obstacles and safety come again. A Geometry is never changed once
    built (its arrays are read-only), so a kept one answers as a new one would."""
    key = (safety, tuple((v.shape, v.tobytes()) for v in obstacles))
    geo = _built.pop(key, None)
    if geo is None:
        geo = Geometry(obstacles, safety)
    _built[key] = geo
    while len(_built) > GEOMETRIES:
        del _built[next(iter(_built))]
    return geo


def setup(
    obstacles,
    start,
    goal,
    step,
    safety,
    max_steps,
    *,
    budget=True,
    sensor_range=np.inf,
    ends=True,
):
    """Check a planner's arguments and its work budget; return them as a ``Setup`` in units
    of ``safety / 0.1``.

    Every length (coordinates, ``step``, ``safety``, ``sensor_range``) may have any size
    within lib's ``MAX_MAGNITUDE``: the problem is scaled to units of ``safety / 0.1``, so
    the same world in other units gives the same verdicts and the answers in those units.
    Its coordinates must lie within +-``SPAN`` safety distances (the ``ValueError`` names
    the argument that reaches farthest and ``safety``, and gives the smallest safety
    distance the world allows).

    ``step`` may not exceed ``safety``: a longer step could walk past the boundary points
    where a planner's leaving rule holds, and no planner here can honour it. The straight
    distance from start to goal must fit in ``max_steps`` steps (no run could reach the goal
    otherwise), and ``max_steps`` times the number of grown boundary vertices must stay within
    ``WORK_LIMIT`` (``budget=False`` skips these step checks, for ``shortest_path``). Each
    fault raises a ``ValueError`` whose message starts with the name of the argument to
    change; where two clash (a step longer than the safety distance, a step too short for
    ``max_steps``), it names the one farther from the planners' defaults (``USUAL``).
    ``ends=False`` skips the check that start and goal keep the safety distance (for
    ``safety_rings``, which has neither).
    """
    if not isinstance(ends, bool | np.bool_):
        raise TypeError(f"ends must be True or False, got {ends!r:.80}")
    if not isinstance(budget, bool | np.bool_):
        raise TypeError(f"budget must be True or False, got {budget!r:.80}")
    obstacles = world_obstacles(obstacles)
    start, goal = world_point(start, "start"), world_point(goal, "goal")
    step = world_positive(step, "step")
    safety = world_positive(safety, "safety")
    sensor_range = world_range(sensor_range)
    max_steps = count(max_steps, "max_steps", minimum=1, maximum=1_000_000)
    if budget and step > safety and blame({"step": step, "safety": safety}, USUAL) == "safety":
        raise ValueError(f"safety must be at least the step {step}, got {safety}")
    if budget and step > safety:
        raise ValueError(f"step must be at most the safety distance {safety}, got {step}")
    straight = float(np.linalg.norm(goal - start))
    needed = straight / step  # inf for a step too small for a float quotient
    if (
        budget
        and needed > max_steps
        and blame({"step": step, "max_steps": max_steps}, USUAL) == "max_steps"
    ):
        raise ValueError(
            f"max_steps and start and goal clash: the {needed:.0f} steps of length {step} "
            f"from start to goal are more than max_steps={max_steps}: the limit is "
            f"max_steps >= {np.ceil(needed):.0f}"
        )
    if budget and needed > max_steps:
        raise ValueError(
            f"step and start and goal clash: step {step} needs at least {np.ceil(needed):.0f} "
            f"steps from start to goal, more than max_steps={max_steps}: the limit is "
            f"step >= {straight / max_steps:.3g}"
        )
    reaches = {"start": float(np.abs(start).max()), "goal": float(np.abs(goal).max())}
    reaches["obstacles"] = max((float(np.abs(v).max()) for v in obstacles), default=0.0)
    who = max(reaches, key=reaches.get)
    if reaches[who] > SPAN * safety:
        raise ValueError(
            f"{who} and safety clash: {who} reaches {reaches[who]:.3g}, more than {SPAN:g} "
            f"safety distances from the origin: the limit is safety >= "
            f"{reaches[who] / SPAN:.3g}, got {safety:g}"
        )
    unit = safety / USUAL["safety"]  # exactly 1.0 for the usual safety
    scaled = tuple(v / unit for v in obstacles) if unit != 1.0 else obstacles
    s_start, s_goal, s_step, s_safety = start / unit, goal / unit, step / unit, safety / unit
    # a range beyond LIMIT scaled units is longer than any distance in the world (at most
    # 2 sqrt(2) SPAN safety distances, 5.7e5 units): unlimited
    s_range = sensor_range / unit if sensor_range / unit <= LIMIT else np.inf
    geo = _geometry(scaled, s_safety)
    if budget and max_steps * max(geo.size, 1) > WORK_LIMIT:
        raise ValueError(
            f"max_steps {max_steps} times the {geo.size} vertices of the grown "
            f"obstacles exceeds the work limit {WORK_LIMIT}: the limit is "
            f"max_steps <= {WORK_LIMIT // max(geo.size, 1)}"
        )
    for name, p, q in (("start", start, s_start), ("goal", goal, s_goal))[: 2 if ends else 0]:
        gap = geo.union.distance(Point(q)) * unit if obstacles else np.inf
        if 0 < gap < safety and safety > USUAL["safety"]:
            raise ValueError(
                f"safety {safety} must be less than the distance {gap:.3g} of "
                f"{name} {p.tolist()} from the obstacles"
            )
        if gap < safety:
            raise ValueError(
                f"{name} {p.tolist()} lies inside an obstacle or closer than the "
                f"safety distance {safety} to one"
            )
    for v in (start, goal):
        v.setflags(write=False)
    return Setup(geo, s_start, s_goal, s_step, s_safety, max_steps, unit, s_range, start, goal)
