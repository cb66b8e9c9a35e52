"""The yardstick: the shortest path that keeps the safety distance.

The shortest path from start to goal outside the obstacles grown by ``safety`` runs along
straight segments tangent to the grown obstacles and along their boundary, so it lies on the
*visibility graph* of the grown boundary's convex vertices: an edge joins two of them (or the
start or goal) when the segment between them is tangent to the boundary at both ends and
enters no grown obstacle (``Geometry.visible``, the test every planner's sight uses).
Dijkstra's algorithm (``scipy.sparse.csgraph``) finds the shortest route on it. Every
planner's path lies outside the same grown obstacles, so none can be shorter.
"""

from dataclasses import dataclass

import numpy as np

from lib._checks import frozen
from lib.bug.checks import world_positive
from lib.bug.geometry import setup
from lib.bug.result import Status, vocabulary
from lib.bug.sensor import CHUNK


@dataclass(frozen=True, eq=False)
class ShortestPath:
    """The shortest safe path: ``path`` (N, 2), read-only, and ``status``, a ``Status``
    (``REACHED``, or ``UNREACHABLE`` with an empty path when no safe path exists), checked
    when the result is made."""

    path: np.ndarray
    status: Status

    def __post_init__(self):
        object.__setattr__(self, "path", frozen(np.asarray(self.path, dtype=float)))
        status = vocabulary(self.status, Status, "status")
        if status == Status.STEP_LIMIT:
            raise ValueError("status must be reached or unreachable: the search has no step limit")
        object.__setattr__(self, "status", status)
        if self.path.ndim != 2 or self.path.shape[1] != 2:
            raise ValueError(f"path must have shape (N, 2), got shape {self.path.shape}")
        if (len(self.path) >= 2) != (status == Status.REACHED):
            raise ValueError(
                f"path must hold at least two points when the goal is reached and none "
                f"otherwise, got {len(self.path)} for {status}"
            )

    @property
    def reached(self):
        """True when a safe path exists."""
        return self.status == Status.REACHED

    @property
    def length(self):
        """Its length (``inf`` when unreachable)."""
        if not self.reached:
            return float("inf")
        return float(np.linalg.norm(np.diff(self.path, axis=0), axis=1).sum())


def _tangent_at(v, p, q, w):
    """(n, m) mask: the line from vertex v[i] to w[j] leaves both ring neighbours p[i], q[i]
    on one side (it touches the grown obstacle at v[i] without entering it).

    The side of r[i] is the cross product (w[j] - v[i]) x (r[i] - v[i]), linear in w[j]:
    w[j, 0] d[i, 1] - w[j, 1] d[i, 0] - v[i] x d[i], two products and a sum per entry."""

    # worked in place (the same operations in the same order as the formula): the (n, m)
    # temporaries are the cost, not the arithmetic
    shape = (len(v), len(w))
    tmp = np.empty(shape)

    def side(r):
        d = r - v
        c = v[:, 0] * d[:, 1] - v[:, 1] * d[:, 0]
        out = np.multiply(d[:, 1:2], w[:, 0], out=np.empty(shape))
        out -= np.multiply(d[:, 0:1], w[:, 1], out=tmp)
        out -= c[:, None]
        return out

    product = side(p)
    product *= side(q)
    return product >= -1e-15


def _graph_edges(geo, ends):
    """Index pairs of the visibility graph over the convex vertices and the two ends, worked
    in row chunks of at most ``CHUNK`` vertex pairs (bounded memory)."""
    v, p, q = geo.vertices, geo.before, geo.after
    n = len(v)
    pairs = [np.array([[n, n + 1]])]
    rows = max(1, CHUNK // max(n, 1))
    for lo in range(0, n, rows):
        hi = min(n, lo + rows)
        out = _tangent_at(v[lo:hi], p[lo:hi], q[lo:hi], v[lo:])  # columns lo .. n - 1
        # the same test from the other end: within the chunk's own square block it is the
        # transpose of what was just computed; only the columns beyond it are new
        back = np.empty_like(out)
        back[:, : hi - lo] = out[:, : hi - lo].T
        back[:, hi - lo :] = _tangent_at(v[hi:], p[hi:], q[hi:], v[lo:hi]).T
        i, j = np.nonzero(out & back)
        upper = i < j
        pairs.append(np.column_stack([lo + i[upper], lo + j[upper]]))
    i, j = np.nonzero(_tangent_at(v, p, q, ends))
    pairs.append(np.column_stack([i, n + j]))
    nodes = np.vstack([v, ends])
    kept = []
    for block in pairs:
        for lo in range(0, len(block), 4096):
            b = block[lo : lo + 4096]
            seen = geo.segments_free(nodes[b[:, 0]], nodes[b[:, 1]])
            kept.append(b[seen])
    same = geo.vertex_ring[1:] == geo.vertex_ring[:-1]
    length = np.array([len(r.seg) for r in geo.rings])[geo.vertex_ring[:-1]] if n else []
    step = np.mod(geo.vertex_pos[1:] - geo.vertex_pos[:-1], np.maximum(length, 1)) == 1
    k = np.flatnonzero(same & step)
    kept.append(np.column_stack([k, k + 1]))
    first = np.flatnonzero(np.r_[True, geo.vertex_ring[1:] != geo.vertex_ring[:-1]])
    last = np.r_[first[1:] - 1, n - 1] if n else np.zeros(0, int)
    sizes = np.array([len(r.seg) for r in geo.rings])
    wrap = [
        (a, b)
        for a, b in zip(first, last, strict=True)
        if a != b and np.mod(geo.vertex_pos[a] - geo.vertex_pos[b], sizes[geo.vertex_ring[a]]) == 1
    ]
    kept.append(np.array(wrap, dtype=int).reshape(-1, 2))
    return nodes, np.unique(np.sort(np.vstack(kept), axis=1), axis=0)


def shortest_path(obstacles, start, goal, *, safety=0.1):
    """Shortest path from ``start`` to ``goal`` keeping ``safety`` from every obstacle.

    The reference length of chapter 5's comparisons: a visibility graph over the obstacles
    grown by ``safety`` (the same grown polygons the planners walk round), searched with
    Dijkstra. Arguments as for ``bug1``. Memory is bounded (the graph is built in chunks);
    the work grows as the square of the number V of convex grown vertices.

    Returns
    -------
    ShortestPath

    >>> wall = [[(4, -3), (5, -3), (5, 3), (4, 3)]]
    >>> r = shortest_path(wall, (0, 0), (10, 0), safety=0.1)
    >>> str(r.status), round(r.length, 2)
    ('reached', 11.95)
    """
    safety = world_positive(safety, "safety")
    run = setup(obstacles, start, goal, safety, safety, 1, budget=False)
    geo = run.geometry
    ends = np.stack([run.start, run.goal])
    n = len(geo.vertices)
    if n == 0:
        return ShortestPath(frozen(np.stack([run.world_start, run.world_goal])), Status.REACHED)
    # scipy's graphs cost more to import than all of the rest of lib: only the search needs them
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    nodes, pairs = _graph_edges(geo, ends)
    weight = np.linalg.norm(nodes[pairs[:, 0]] - nodes[pairs[:, 1]], axis=1)
    graph = coo_matrix((weight, (pairs[:, 0], pairs[:, 1])), shape=(n + 2, n + 2)).tocsr()
    dist, pred = dijkstra(graph, directed=False, indices=n, return_predecessors=True)
    if not np.isfinite(dist[n + 1]):
        return ShortestPath(frozen(np.zeros((0, 2))), Status.UNREACHABLE)
    route = [n + 1]
    while route[-1] != n:
        route.append(int(pred[route[-1]]))
    path = run.world(nodes[route[::-1]])
    path[0], path[-1] = run.world_start, run.world_goal
    return ShortestPath(frozen(path), Status.REACHED)
