"""Σg, the supervisor's only progress: "nearer the goal than at the last progress, by
``step`` metres" — nearer *by the shortest way the map allows*, not as the crow flies.

Getting out of a U-shaped trap means first going away from the goal: measured in a
straight line, the way out earns no progress until the vehicle is nearly round the
arm, and the intervention budget runs out on the way.  Measured along the shortest
path on the current map (a geodesic distance field from the goal: Dijkstra, 1959, on the
8-connected grid of cells not known occupied — unseen water counts as free, as for the
planner), the inside of a closed U is far from the goal once the map has seen its walls,
and leaving it is progress as soon as the vehicle is past the places it had already
been.

Boundedness (what ``des-auv verify``'s *interventions_bounded* assumes of Σg): the
reference is the least distance, on the current map, of every place visited up to the
last Σg; each Σg lowers it by more than ``step``.  And Σg needs the vehicle's place to
be the best it has visited (on the current map): in a trap whose walls were just
learnt, the turn nearest the mouth is not, since the way in was better.  On a map that
no longer changes the distance is a fixed function ≥ 0, so Σg can fire only finitely
often — the map has finitely many cells, so it settles.

The field lives on a grid ``factor`` times coarser than the map (a coarse cell is
blocked when any of its map cells is occupied, or lies on a seen wall's continuation —
the planner's own belief, :meth:`OccupancyMap.continued_walls`: a thin wall seen in
pieces is no way through; gaps narrower than a coarse cell are no way for the vehicle
anyway; where the walls' continuations leave the vehicle no way to the goal, the field
without them) and is recomputed only when the map's occupied cells have changed,
at most every ``every`` seconds; ``tests/sim/test_progress.py`` checks it against
networkx on random grids.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np
import numpy.typing as npt
import scipy.sparse as sp
from scipy.sparse import csgraph

from .. import _compiled
from .mapping import OCC, OccupancyMap

__all__ = ["GoalDistance", "geodesic_field", "geodesic_field_reference"]

_MOVES = ((0, 1, 1.0), (1, 0, 1.0), (1, 1, math.sqrt(2.0)), (1, -1, math.sqrt(2.0)))


@functools.lru_cache(maxsize=8)
def _edges(ny: int, nx: int) -> tuple[npt.NDArray[np.int64], ...]:
    """The 8-connected grid's edges once per shape: ends a, b, the two cells beside a
    diagonal (a and b themselves for a straight step) and the step's length in cells."""
    idx = np.arange(ny * nx).reshape(ny, nx)
    parts: list[list[npt.NDArray[Any]]] = [[], [], [], [], []]
    for di, dj, length in _MOVES:
        sa = (slice(0, ny - di), slice(max(0, -dj), nx - max(0, dj)))
        sb = (slice(di, ny), slice(max(0, dj), nx + min(0, dj)))
        ea, eb = idx[sa].reshape(-1), idx[sb].reshape(-1)
        if di and dj:
            e1 = idx[(slice(0, ny - di), slice(max(0, dj), nx + min(0, dj)))].reshape(-1)
            e2 = idx[(slice(di, ny), slice(max(0, -dj), nx - max(0, dj)))].reshape(-1)
        else:
            e1, e2 = ea, eb
        for k, arr in enumerate((ea, eb, e1, e2, np.full(ea.size, length))):
            parts[k].append(arr)
    return tuple(np.concatenate(p) for p in parts)


def geodesic_field(blocked: npt.NDArray[np.bool_], goal: tuple[int, int], cell: float
                   ) -> npt.NDArray[np.float64]:
    """Shortest 8-connected path length (m) from every cell to ``goal`` through cells not
    ``blocked`` (a diagonal step needs both cells beside it free: no corner cutting);
    inf where there is none.  A blocked goal cell counts as free (the goal may lie next
    to what is seen).  Compiled (:func:`sim._compiled.grid_dijkstra`): the same numbers
    as :func:`geodesic_field_reference`."""
    ny, nx = blocked.shape
    ok = np.ascontiguousarray(~blocked).reshape(-1)
    ok[goal[0] * nx + goal[1]] = True
    d = _compiled.grid_dijkstra(ok, ny, nx, goal[0] * nx + goal[1], float(cell))
    out: npt.NDArray[np.float64] = d.reshape(ny, nx)
    return out


def geodesic_field_reference(blocked: npt.NDArray[np.bool_], goal: tuple[int, int],
                             cell: float) -> npt.NDArray[np.float64]:
    """:func:`geodesic_field` by scipy's Dijkstra on the grid's edges as a sparse
    matrix."""
    ny, nx = blocked.shape
    ok = (~blocked).reshape(-1)
    ok[goal[0] * nx + goal[1]] = True
    a, b, s1, s2, length = _edges(ny, nx)
    m = ok[a] & ok[b] & ok[s1] & ok[s2]  # s1, s2: the cells beside a diagonal (else a, b)
    r, q, w = a[m], b[m], length[m] * cell
    g = sp.csr_matrix((np.concatenate([w, w]), (np.concatenate([r, q]),
                                                np.concatenate([q, r]))),
                      shape=(ny * nx, ny * nx))
    d = csgraph.dijkstra(g, directed=True, indices=goal[0] * nx + goal[1])
    out: npt.NDArray[np.float64] = np.asarray(d, dtype=np.float64).reshape(ny, nx)
    return out


class GoalDistance:
    """The distance to the goal along the map, and Σg's test."""

    def __init__(self, grid: OccupancyMap, goal: tuple[float, float],
                 start: tuple[float, float], step: float, factor: int = 2,
                 every: float = 10.0, wall_reach: float = 250.0) -> None:
        self.grid, self.goal, self.step = grid, goal, step
        self.factor, self.every, self.wall_reach = max(1, factor), every, wall_reach
        self._plain: npt.NDArray[np.float64] | None = None  # without the continuations
        self._walls: npt.NDArray[np.bool_] | None = None
        self._visited_arr: npt.NDArray[np.int64] | None = None
        self.cny = -(-grid.ny // self.factor)
        self.cnx = -(-grid.nx // self.factor)
        self._goal_cell = self._coarse(*goal)
        self._field: npt.NDArray[np.float64] | None = None
        self._occupied = -1
        self._computed_at = -math.inf
        self._visited: set[tuple[int, int]] = {self._coarse(*start)}
        self._anchor = np.array([self._coarse(*start)], dtype=np.int64).reshape(-1, 2)
        self.recomputed = 0

    def _coarse(self, x: float, y: float) -> tuple[int, int]:
        i, j = self.grid.index(x, y)
        return min(i // self.factor, self.cny - 1), min(j // self.factor, self.cnx - 1)

    def _blocked(self, walls: bool = True) -> npt.NDArray[np.bool_]:
        occ = self.grid.occupied
        if walls and self.wall_reach > 0:
            # the continuations (six convolutions of the map) change slowly: renewed at
            # every third recomputation of the field
            if self._walls is None or self.recomputed % 3 == 0:
                self._walls = self.grid.continued_walls(self.wall_reach)
            occ = np.logical_or(occ, self._walls)
        f = self.factor
        pad = np.zeros((self.cny * f, self.cnx * f), dtype=bool)
        pad[:occ.shape[0], :occ.shape[1]] = occ
        out = np.asarray(pad.reshape(self.cny, f, self.cnx, f).any(axis=(1, 3)), dtype=bool)
        return out

    def field(self, t: float) -> npt.NDArray[np.float64]:
        if self._field is not None and t - self._computed_at < self.every:
            return self._field  # not due yet: no need to look at the map
        n = int(np.count_nonzero(self.grid.logodds > OCC))
        if self._field is not None and n == self._occupied:
            self._computed_at = t  # looked: unchanged
            return self._field
        self._field = geodesic_field(self._blocked(), self._goal_cell,
                                     self.grid.cell * self.factor)
        self._occupied, self._computed_at = n, t
        self._plain = None
        self.recomputed += 1
        return self._field

    def distance(self, t: float, x: float, y: float) -> float:
        """From (x, y): its coarse cell's distance; when that cell is blocked (the vehicle
        beside a wall), the nearest free neighbour's plus the step to it."""
        d = self._at(self.field(t), x, y)
        if math.isfinite(d) or self.wall_reach <= 0:
            return d
        if self._plain is None:
            self._plain = geodesic_field(self._blocked(walls=False), self._goal_cell,
                                         self.grid.cell * self.factor)
        return self._at(self._plain, x, y)

    def _at(self, f: npt.NDArray[np.float64], x: float, y: float) -> float:
        i, j = self._coarse(x, y)
        d = float(f[i, j])
        if math.isfinite(d):
            return d
        i0, i1, j0, j1 = max(0, i - 1), min(self.cny, i + 2), max(0, j - 1), \
            min(self.cnx, j + 2)
        return float(f[i0:i1, j0:j1].min()) + self.grid.cell * self.factor

    def reference(self, t: float) -> float:
        """The least distance, on the current map, of every place visited up to the last
        Σg."""
        f = self.field(t)
        vals = f[self._anchor[:, 0], self._anchor[:, 1]]
        return float(vals.min()) if vals.size else math.inf

    def visit(self, x: float, y: float) -> None:
        self._visited.add(self._coarse(x, y))

    def progress(self, t: float, x: float, y: float) -> bool:
        """Nearer the goal than the reference by more than ``step`` — and nearer than
        every place visited since: circling in a trap whose walls the map has just
        learnt, the turn nearest the mouth may be well below a deeper reference, but it
        is not the best place the vehicle has been (the way in was better), so no Σg
        breaks the trap's history (Σ12 Σ24 Σ41 must repeat as it does)."""
        d = self.distance(t, x, y)
        if d >= self.reference(t) - self.step:
            return False
        f = self.field(t)
        if self._visited_arr is None or self._visited_arr.shape[0] != len(self._visited):
            self._visited_arr = np.array(sorted(self._visited), dtype=np.int64).reshape(-1, 2)
        best = float(f[self._visited_arr[:, 0], self._visited_arr[:, 1]].min())
        return d <= best + 1e-9

    def reached(self, x: float, y: float) -> None:
        """Σg fired here: every place visited so far becomes the reference."""
        self.visit(x, y)
        self._anchor = np.array(sorted(self._visited), dtype=np.int64).reshape(-1, 2)
