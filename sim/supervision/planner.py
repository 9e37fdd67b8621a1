"""Real-time path planning for state S0 (Xu & Feng 2009, §IV, Fig. 15): the cheapest path
on the online map's cost grid (:mod:`sim.supervision.mapping`), and a smoothing pass so
it can be flown with the vehicle's minimum turning radius.

* :func:`grid_shortest_path` — the cheapest 8-connected path of passable cells (no
  corner cutting past an impassable cell): Dijkstra's algorithm (1959) on the grid graph
  in scipy's C code (``scipy.sparse.csgraph.dijkstra``); a move costs its length times
  the mean of the two cells' costs.  ``tests/sim/test_planner.py`` checks the length
  against networkx's ``astar_path_length`` on random grids.
* :func:`smooth` — line-of-sight shortcutting over cells no dearer than the ones the
  path went through, then fillets: at every corner of turn angle θ a circular arc of
  radius R_min replaces the corner, which needs R_min·tan(θ/2) of straight line on each
  side; corners that lack it are dropped (the neighbours are joined) until every corner
  can be flown.
* :func:`plan` — both, from the vehicle's position to the goal.  The vehicle may stand
  inside the inflated zone of something it has just seen; the cells around it that the
  sonars saw free and that it can reach straight without coming nearer an obstacle are
  passable (dearly) for the start — not unknown ones, which may be the inside of what it
  is next to, nor ones past the obstacle, which would lead it by inside the safety zone.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
import scipy.sparse as sp
from scipy.sparse import csgraph

from .mapping import CostGrid, OccupancyMap

__all__ = ["grid_shortest_path", "smooth", "plan"]

SQRT2 = math.sqrt(2.0)
Cell = tuple[int, int]
_MOVES = ((0, 1, 1.0), (1, 0, 1.0), (1, 1, SQRT2), (1, -1, SQRT2))


def grid_shortest_path(cost: npt.NDArray[np.float64] | npt.NDArray[np.bool_], start: Cell,
                       goal: Cell) -> list[Cell] | None:
    """The cheapest path of cells from ``start`` to ``goal`` (inclusive), or None.

    ``cost`` is per cell (inf: impassable); a boolean array is a map of blocked cells,
    every other cell costing 1."""
    c = np.where(cost, np.inf, 1.0) if cost.dtype == bool else np.asarray(cost, dtype=float)
    ny, nx = c.shape
    if not (np.isfinite(c[start]) and np.isfinite(c[goal])):
        return None
    ok = np.isfinite(c)
    idx = np.arange(ny * nx).reshape(ny, nx)
    rows, cols, weights = [], [], []
    for di, dj, length in _MOVES:
        a = (slice(0, ny - di), slice(max(0, -dj), nx - max(0, dj)))
        b = (slice(di, ny), slice(max(0, dj), nx + min(0, dj)))
        m = ok[a] & ok[b]
        if di and dj:  # a diagonal needs both cells beside it passable
            side1 = ok[(slice(0, ny - di), slice(max(0, dj), nx + min(0, dj)))]
            side2 = ok[(slice(di, ny), slice(max(0, -dj), nx - max(0, dj)))]
            m &= side1 & side2
        w = length * 0.5 * (c[a] + c[b])
        rows.append(idx[a][m])
        cols.append(idx[b][m])
        weights.append(w[m])
    r, q, w = np.concatenate(rows), np.concatenate(cols), np.concatenate(weights)
    graph = sp.csr_matrix((np.concatenate([w, w]), (np.concatenate([r, q]),
                                                    np.concatenate([q, r]))),
                          shape=(ny * nx, ny * nx))
    s, g = int(idx[start]), int(idx[goal])
    dist, pred = csgraph.dijkstra(graph, directed=True, indices=s, return_predecessors=True)
    if not np.isfinite(dist[g]):
        return None
    path = [g]
    while path[-1] != s:
        path.append(int(pred[path[-1]]))
    return [(k // nx, k % nx) for k in reversed(path)]


def _line_cost_ok(cost: npt.NDArray[np.float64], grid: OccupancyMap, p: tuple[float, float],
                  q: tuple[float, float], limit: float) -> bool:
    n = int(math.ceil(math.hypot(q[0] - p[0], q[1] - p[1]) / (grid.cell / 3))) + 1
    t = np.linspace(0.0, 1.0, n)
    i, j = grid._cells(p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]))
    vals = cost[i, j]
    return bool(np.isfinite(vals).all() and (vals <= limit + 1e-9).all())


def _turn(a: tuple[float, float], b: tuple[float, float], c: tuple[float, float]) -> float:
    h1 = math.atan2(b[0] - a[0], b[1] - a[1])
    h2 = math.atan2(c[0] - b[0], c[1] - b[1])
    return abs(math.atan2(math.sin(h2 - h1), math.cos(h2 - h1)))


def smooth(points: list[tuple[float, float]], cost: npt.NDArray[np.float64],
           grid: OccupancyMap, min_radius: float, arc_step: float = 5.0,
           path_costs: Sequence[float] | None = None) -> list[tuple[float, float]]:
    """Shortcut, then fillet every corner with an arc of ``min_radius``.  A shortcut
    between two points of the path may cross only cells no dearer than the dearest the
    path went through between them (``path_costs``: the cost at each point; without
    it, any passable cell)."""
    if len(points) <= 2:
        return list(points)
    pc = list(path_costs) if path_costs is not None else [math.inf] * len(points)
    pts = [points[0]]
    k = 0
    while k < len(points) - 1:  # line-of-sight shortcutting
        far = len(points) - 1
        while far > k + 1 and not _line_cost_ok(cost, grid, points[k], points[far],
                                                max(pc[k:far + 1])):
            far -= 1
        pts.append(points[far])
        k = far
    changed = True
    top = max(pc)
    while changed and len(pts) > 2:  # drop corners too tight for a fillet
        changed = False
        for m in range(1, len(pts) - 1):
            th = _turn(pts[m - 1], pts[m], pts[m + 1])
            need = min_radius * math.tan(th / 2)
            seg1 = math.dist(pts[m - 1], pts[m])
            seg2 = math.dist(pts[m], pts[m + 1])
            # each straight segment is shared by two fillets: half of it for each
            lim1 = seg1 if m == 1 else seg1 / 2
            lim2 = seg2 if m == len(pts) - 2 else seg2 / 2
            if need > min(lim1, lim2) and _line_cost_ok(cost, grid, pts[m - 1], pts[m + 1],
                                                        top):
                del pts[m]
                changed = True
                break
    out = [pts[0]]
    for m in range(1, len(pts) - 1):
        a, b, c = pts[m - 1], pts[m], pts[m + 1]
        th = _turn(a, b, c)
        if th < 1e-6:
            out.append(b)
            continue
        d = min_radius * math.tan(th / 2)
        u1 = ((b[0] - a[0]) / math.dist(a, b), (b[1] - a[1]) / math.dist(a, b))
        u2 = ((c[0] - b[0]) / math.dist(b, c), (c[1] - b[1]) / math.dist(b, c))
        p1 = (b[0] - d * u1[0], b[1] - d * u1[1])
        n = max(2, int(math.ceil(min_radius * th / arc_step)))
        # the arc from p1 to p2 = b + d·u2, sampled by rotating the heading uniformly
        h1 = math.atan2(u1[0], u1[1])
        turn_sign = 1.0 if (u1[0] * u2[1] - u1[1] * u2[0]) < 0 else -1.0  # clockwise +
        x, y = p1
        out.append(p1)
        seg = min_radius * th / n
        for s in range(n):
            h = h1 + turn_sign * th * (s + 0.5) / n
            x += seg * math.sin(h)
            y += seg * math.cos(h)
            out.append((x, y))
    out.append(pts[-1])
    return out


def _away(grid: OccupancyMap, occ: npt.NDArray[np.bool_], start: tuple[float, float],
          window: tuple[int, int, int, int], reach: float) -> npt.NDArray[np.bool_]:
    """The cells of ``window`` the vehicle at ``start`` can go to in a straight line
    without coming nearer any occupied cell (centres within ``reach`` of the window)
    than it is now: the ways out of an inflated zone that lead away from what inflated
    it, not past it (a thin obstacle's zone is a few cells; crossing it would pass the
    obstacle inside the safety radius)."""
    i0, i1, j0, j1 = window
    pad = int(math.ceil(reach / grid.cell)) + 1
    a0, a1 = max(0, i0 - pad), min(grid.ny, i1 + pad)
    b0, b1 = max(0, j0 - pad), min(grid.nx, j1 + pad)
    oi, oj = np.nonzero(occ[a0:a1, b0:b1])
    if oi.size == 0:
        return np.ones((i1 - i0, j1 - j0), dtype=bool)
    ox = grid.x0 + (oj + b0 + 0.5) * grid.cell - start[0]  # obstacles, from the start
    oy = grid.y0 + (oi + a0 + 0.5) * grid.cell - start[1]
    here = float(np.hypot(ox, oy).min())
    ci, cj = np.mgrid[i0:i1, j0:j1]
    cx = (grid.x0 + (cj + 0.5) * grid.cell - start[0]).reshape(-1, 1)  # cells, likewise
    cy = (grid.y0 + (ci + 0.5) * grid.cell - start[1]).reshape(-1, 1)
    cc = np.maximum(cx * cx + cy * cy, 1e-12)
    t = np.clip((ox[None, :] * cx + oy[None, :] * cy) / cc, 0.0, 1.0)  # nearest point
    d = np.hypot(t * cx - ox[None, :], t * cy - oy[None, :]).min(axis=1)
    out: npt.NDArray[np.bool_] = (d >= here - 1e-6).reshape(i1 - i0, j1 - j0)
    return out


def plan(grid: OccupancyMap, start: tuple[float, float], goal: tuple[float, float],
         safety_radius: float, safety: float, min_radius: float, unknown_cost: float = 2.0,
         costs: CostGrid | None = None) -> list[tuple[float, float]] | None:
    """A smoothed path from start to goal on the map's cost grid, or None (no way
    through: the known obstacles close every way)."""
    cg = costs or grid.costs(safety_radius, safety, unknown_cost)
    cost = cg.cost.copy()
    s, g = grid.index(*start), grid.index(*goal)
    occ = grid.solid()
    # The vehicle may stand inside the inflated zone of what it has just seen: the cells
    # around it seen free may be used to leave it.
    r = int(math.ceil((grid.core(safety_radius) + grid.cell) / grid.cell))
    i0, i1 = max(0, s[0] - r), min(grid.ny, s[0] + r + 1)
    j0, j1 = max(0, s[1] - r), min(grid.nx, s[1] + r + 1)
    sub = cost[i0:i1, j0:j1]
    escape = ~np.isfinite(sub) & ~occ[i0:i1, j0:j1] & grid.free[i0:i1, j0:j1]
    escape &= _away(grid, occ, start, (i0, i1, j0, j1), grid.core(safety_radius))
    sub[escape] = 10.0 * max(unknown_cost, 1.0)
    if not np.isfinite(cost[s]):
        cost[s] = 10.0 * max(unknown_cost, 1.0)  # the vehicle is there: it can leave
    if not np.isfinite(cost[g]) and not occ[g]:
        cost[g] = 10.0 * max(unknown_cost, 1.0)  # a goal near an obstacle is still the goal
    cells = grid_shortest_path(cost, s, g)
    if cells is None:
        return None
    pts = [start] + [grid.centre(i, j) for i, j in cells[1:-1]] + [goal]
    path_costs = [float(cost[i, j]) for i, j in cells]
    return smooth(pts, cost, grid, min_radius, path_costs=path_costs)
