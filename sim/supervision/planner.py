"""Real-time path planning for state S0 (Xu & Feng 2009, §IV, Fig. 15): an online
occupancy grid of the cells where sonar returns hit, A* on it, and a smoothing pass so
the new path can be flown with the vehicle's minimum turning radius.

* :class:`OccupancyGrid` — cells of ``cell`` metres over the scene's bounds; every sonar
  return shorter than its maximum range marks the cell it hit.  Planning inflates the
  occupied cells by the safety distance (a disc of cells).
* :func:`astar` — A* (Hart, Nilsson & Raphael 1968) on the 8-connected grid with the
  octile distance as heuristic (admissible and consistent, so the path is shortest);
  ``tests/sim/test_planner.py`` checks it against networkx's ``astar_path``.
* :func:`smooth` — line-of-sight shortcutting over free cells, then fillets: at every
  corner of turn angle θ a circular arc of radius R_min replaces the corner, which needs
  R_min·tan(θ/2) of straight line on each side; corners that lack it are dropped (the
  neighbours are joined) until every corner can be flown.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from des_auv.errors import DesError
from des_auv.limits import MAX_GRID_CELLS

__all__ = ["OccupancyGrid", "grid_shape", "astar", "smooth", "plan"]

SQRT2 = math.sqrt(2.0)


def grid_shape(bounds: tuple[float, float, float, float], cell: float) -> tuple[int, int]:
    """Columns and rows of a grid of ``cell``-metre cells over ``bounds``."""
    x0, x1, y0, y1 = bounds
    return int(math.ceil((x1 - x0) / cell)) + 1, int(math.ceil((y1 - y0) / cell)) + 1


@dataclass
class OccupancyGrid:
    x0: float
    y0: float
    cell: float
    nx: int
    ny: int
    hits: npt.NDArray[np.int32] = field(init=False)

    def __post_init__(self) -> None:
        self.hits = np.zeros((self.ny, self.nx), dtype=np.int32)

    @classmethod
    def over(cls, bounds: tuple[float, float, float, float], cell: float = 10.0
             ) -> OccupancyGrid:
        x0, x1, y0, y1 = bounds
        nx, ny = grid_shape(bounds, cell)
        if nx * ny > MAX_GRID_CELLS:
            raise DesError(f"the occupancy grid over bounds {list(bounds)} with {cell:g} m "
                           f"cells would have {nx * ny:,} cells (limit {MAX_GRID_CELLS:,})")
        return cls(x0, y0, cell, nx, ny)

    def index(self, x: float, y: float) -> tuple[int, int]:
        i = int(np.clip((y - self.y0) // self.cell, 0, self.ny - 1))
        j = int(np.clip((x - self.x0) // self.cell, 0, self.nx - 1))
        return i, j

    def centre(self, i: int, j: int) -> tuple[float, float]:
        return self.x0 + (j + 0.5) * self.cell, self.y0 + (i + 0.5) * self.cell

    def mark(self, x: float, y: float) -> None:
        i, j = self.index(x, y)
        self.hits[i, j] += 1

    def add_returns(self, x: float, y: float, heading: float, ranges: Sequence[float],
                    yaws_deg: Sequence[float], max_ranges: Sequence[float]) -> None:
        """Mark the cells hit by the horizontal sonars' returns (shorter than R_max)."""
        for r, yaw, rmax in zip(ranges, yaws_deg, max_ranges, strict=True):
            if r < rmax:
                h = heading + math.radians(yaw)
                self.mark(x + r * math.sin(h), y + r * math.cos(h))

    def blocked(self, inflate: float) -> npt.NDArray[np.bool_]:
        """Occupied cells grown by ``inflate`` metres (a disc)."""
        occ: npt.NDArray[np.bool_] = self.hits > 0
        k = int(math.ceil(inflate / self.cell))
        if k <= 0 or not occ.any():
            return occ
        out: npt.NDArray[np.bool_] = occ.copy()
        ii, jj = np.nonzero(occ)
        for di in range(-k, k + 1):
            for dj in range(-k, k + 1):
                if di * di + dj * dj <= k * k:
                    a = np.clip(ii + di, 0, self.ny - 1)
                    b = np.clip(jj + dj, 0, self.nx - 1)
                    out[a, b] = True
        return out


def astar(blocked: npt.NDArray[np.bool_], start: tuple[int, int], goal: tuple[int, int]
          ) -> list[tuple[int, int]] | None:
    """Shortest 8-connected path of free cells (no corner cutting), or None."""
    ny, nx = blocked.shape
    if blocked[start] or blocked[goal]:
        return None
    gi, gj = goal

    def h(i: int, j: int) -> float:
        di, dj = abs(i - gi), abs(j - gj)
        return (SQRT2 - 1.0) * min(di, dj) + max(di, dj)

    best = np.full((ny, nx), np.inf)
    parent = np.full((ny, nx, 2), -1, dtype=np.int64)
    best[start] = 0.0
    heap = [(h(*start), 0.0, start)]
    steps = [(-1, -1, SQRT2), (-1, 0, 1.0), (-1, 1, SQRT2), (0, -1, 1.0), (0, 1, 1.0),
             (1, -1, SQRT2), (1, 0, 1.0), (1, 1, SQRT2)]
    while heap:
        _, g, (i, j) = heapq.heappop(heap)
        if (i, j) == goal:
            path = [goal]
            while path[-1] != start:
                pi, pj = parent[path[-1]]
                path.append((int(pi), int(pj)))
            return path[::-1]
        if g > best[i, j]:
            continue
        for di, dj, c in steps:
            a, b = i + di, j + dj
            if not (0 <= a < ny and 0 <= b < nx) or blocked[a, b]:
                continue
            if di and dj and (blocked[i, b] or blocked[a, j]):
                continue  # no squeezing diagonally between two blocked cells
            ng = g + c
            if ng < best[a, b]:
                best[a, b] = ng
                parent[a, b] = (i, j)
                heapq.heappush(heap, (ng + h(a, b), ng, (a, b)))
    return None


def _line_free(blocked: npt.NDArray[np.bool_], grid: OccupancyGrid,
               p: tuple[float, float], q: tuple[float, float]) -> bool:
    n = int(math.ceil(math.hypot(q[0] - p[0], q[1] - p[1]) / (grid.cell / 3))) + 1
    for t in np.linspace(0.0, 1.0, n):
        i, j = grid.index(p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]))
        if blocked[i, j]:
            return False
    return True


def _turn(a: tuple[float, float], b: tuple[float, float], c: tuple[float, float]) -> float:
    h1 = math.atan2(b[0] - a[0], b[1] - a[1])
    h2 = math.atan2(c[0] - b[0], c[1] - b[1])
    return abs(math.atan2(math.sin(h2 - h1), math.cos(h2 - h1)))


def smooth(points: list[tuple[float, float]], blocked: npt.NDArray[np.bool_],
           grid: OccupancyGrid, min_radius: float, arc_step: float = 5.0
           ) -> list[tuple[float, float]]:
    """Shortcut, then fillet every corner with an arc of ``min_radius``."""
    if len(points) <= 2:
        return list(points)
    pts = [points[0]]
    k = 0
    while k < len(points) - 1:  # line-of-sight shortcutting
        far = len(points) - 1
        while far > k + 1 and not _line_free(blocked, grid, points[k], points[far]):
            far -= 1
        pts.append(points[far])
        k = far
    changed = True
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
            if need > min(lim1, lim2) and _line_free(blocked, grid, pts[m - 1], pts[m + 1]):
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


def plan(grid: OccupancyGrid, start: tuple[float, float], goal: tuple[float, float],
         safety: float, min_radius: float) -> list[tuple[float, float]] | None:
    """A smoothed path from start to goal around the inflated obstacles, or None."""
    blocked = grid.blocked(safety)
    s, g = grid.index(*start), grid.index(*goal)
    blocked[s] = False  # the vehicle is where it is
    cells = astar(blocked, s, g)
    if cells is None:
        return None
    pts = [start] + [grid.centre(i, j) for i, j in cells[1:-1]] + [goal]
    return smooth(pts, blocked, grid, min_radius)
