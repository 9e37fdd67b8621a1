"""The world: obstacles on a seabed, and exact ray casting against them.

Coordinates: x east, y north, z depth (metres, positive down).  Every obstacle stands on
the seabed and reaches up to its ``top`` depth; it is solid for z ≥ top.

* :class:`Prism` — an extruded polygon (the paper's cubes are axis-aligned boxes, walls
  are thin rectangles along a segment, U-shapes and corridors are polygons).  A ray hits
  a side face (ray–segment intersection in plan, then the depth at that range is checked
  against the top) or the top face (the ray meets the plane z = top inside the polygon).
* :class:`Cylinder` — a vertical cylinder: the quadratic in plan, or its top disc.
* Seabeds — :class:`FlatSeabed`, :class:`SlopedSeabed` (a plane: exact), and
  :class:`HeightmapSeabed` (bilinear; found by marching along the ray at a quarter cell
  and refining by bisection).

Rays are cast in batches (``origins`` and unit ``directions`` as (m, 3) arrays) by a
compiled loop over rays and obstacles (:mod:`sim._compiled`); :meth:`World.cast_reference`
is the same in numpy, one expression per obstacle, and the two agree bit for bit.  A ray
that hits nothing within ``max_range`` returns ``max_range``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import _compiled

__all__ = ["Prism", "Cylinder", "FlatSeabed", "SlopedSeabed", "HeightmapSeabed", "World",
           "box", "wall"]

Array = npt.NDArray[np.float64]
INF = np.inf
_NO_GRID = np.zeros((2, 2))  # the kernels' grid and samples when the seabed has none
_NO_SAMPLES = np.zeros(0)


@dataclass(frozen=True)
class Prism:
    """An extruded polygon from depth ``bottom`` (default: down to the seabed) up to
    depth ``top``; a finite bottom makes an overhang the vehicle may pass beneath."""

    vertices: tuple[tuple[float, float], ...]
    top: float
    name: str = ""
    bottom: float = INF

    def __post_init__(self) -> None:
        v = np.asarray(self.vertices, dtype=float)
        object.__setattr__(self, "_a", v)
        object.__setattr__(self, "_e", np.roll(v, -1, axis=0) - v)
        object.__setattr__(self, "_bbox", (v[:, 0].min(), v[:, 0].max(), v[:, 1].min(),
                                           v[:, 1].max()))

    @property
    def xy(self) -> Array:
        return np.asarray(self.vertices, dtype=float)

    def plan_bbox(self) -> tuple[float, float, float, float]:
        """x0, x1, y0, y1 of the footprint."""
        b: tuple[float, float, float, float] = self._bbox  # type: ignore[attr-defined]
        return b

    def contains(self, x: Array, y: Array, z: Array) -> npt.NDArray[np.bool_]:
        x0, x1, y0, y1 = self._bbox  # type: ignore[attr-defined]
        xa, ya, za = np.asarray(x), np.asarray(y), np.asarray(z)
        near: npt.NDArray[np.bool_] = ((xa >= x0) & (xa <= x1) & (ya >= y0) & (ya <= y1)
                                       & (za >= self.top) & (za <= self.bottom))
        if near.any():
            near = near & _inside(self._a, xa, ya)  # type: ignore[attr-defined]
        return near

    def distance(self, x: Array, y: Array, z: Array) -> Array:
        """Exact distance from points to the solid (0 inside): the plan distance to the
        polygon combined with the vertical gap above its top (or below its bottom)."""
        px, py = np.asarray(x, float).ravel(), np.asarray(y, float).ravel()
        pz = np.asarray(z, float).ravel()
        a, e = self._a, self._e  # type: ignore[attr-defined]
        wx, wy = px[:, None] - a[None, :, 0], py[:, None] - a[None, :, 1]
        ee = (e[:, 0] ** 2 + e[:, 1] ** 2)[None, :]
        t = np.clip((wx * e[None, :, 0] + wy * e[None, :, 1]) / np.where(ee > 0, ee, 1.0),
                    0.0, 1.0)
        d_edge = np.hypot(wx - t * e[None, :, 0], wy - t * e[None, :, 1]).min(axis=1)
        plan = np.where(_inside(a, px, py), 0.0, d_edge)
        dz = np.maximum(np.maximum(self.top - pz, pz - self.bottom), 0.0)
        out: Array = np.hypot(plan, dz).reshape(np.shape(x))
        return out

    def hit(self, o: Array, d: Array) -> Array:
        a, e = self._a, self._e  # type: ignore[attr-defined]
        ox, oy, oz = o[:, 0:1], o[:, 1:2], o[:, 2:3]
        dx, dy, dz = d[:, 0:1], d[:, 1:2], d[:, 2:3]
        with np.errstate(divide="ignore", invalid="ignore"):
            denom = dx * e[None, :, 1] - dy * e[None, :, 0]  # (m, k)
            wx, wy = a[None, :, 0] - ox, a[None, :, 1] - oy
            t = (wx * e[None, :, 1] - wy * e[None, :, 0]) / denom
            s = (wx * dy - wy * dx) / denom
            ok = (np.abs(denom) > 1e-12) & (t > 1e-9) & (s >= 0) & (s <= 1)
            zt = oz + t * dz
            ok &= (zt >= self.top) & (zt <= self.bottom)
            t_side = np.where(ok, t, INF).min(axis=1)
            tt = (self.top - o[:, 2]) / d[:, 2]
            px, py = o[:, 0] + tt * d[:, 0], o[:, 1] + tt * d[:, 1]
            x0, x1, y0, y1 = self._bbox  # type: ignore[attr-defined]
            top_ok = (d[:, 2] > 1e-12) & (tt > 1e-9) & (px >= x0) & (px <= x1) & (py >= y0) \
                & (py <= y1)
            if top_ok.any():
                top_ok &= _inside(a, px, py)
            out: Array = np.minimum(t_side, np.where(top_ok, tt, INF))
            if self.bottom < INF:  # the underside, seen from below
                tb = (self.bottom - o[:, 2]) / d[:, 2]
                bx, by = o[:, 0] + tb * d[:, 0], o[:, 1] + tb * d[:, 1]
                bot_ok = (d[:, 2] < -1e-12) & (tb > 1e-9) & (bx >= x0) & (bx <= x1) \
                    & (by >= y0) & (by <= y1)
                if bot_ok.any():
                    bot_ok &= _inside(a, bx, by)
                out = np.minimum(out, np.where(bot_ok, tb, INF))
        return out


def box(xmin: float, xmax: float, ymin: float, ymax: float, top: float,
        name: str = "", bottom: float = INF) -> Prism:
    return Prism(((xmin, ymin), (xmax, ymin), (xmax, ymax), (xmin, ymax)), top, name, bottom)


def wall(x1: float, y1: float, x2: float, y2: float, thickness: float, top: float,
         name: str = "") -> Prism:
    ux, uy = x2 - x1, y2 - y1
    n = math.hypot(ux, uy)
    px, py = -uy / n * thickness / 2, ux / n * thickness / 2
    return Prism(((x1 + px, y1 + py), (x2 + px, y2 + py), (x2 - px, y2 - py),
                  (x1 - px, y1 - py)), top, name)


@dataclass(frozen=True)
class Cylinder:
    cx: float
    cy: float
    radius: float
    top: float
    name: str = ""

    def plan_bbox(self) -> tuple[float, float, float, float]:
        """x0, x1, y0, y1 of the footprint."""
        r = self.radius
        return self.cx - r, self.cx + r, self.cy - r, self.cy + r

    def contains(self, x: Array, y: Array, z: Array) -> npt.NDArray[np.bool_]:
        return ((x - self.cx) ** 2 + (y - self.cy) ** 2 <= self.radius ** 2) & (z >= self.top)

    def distance(self, x: Array, y: Array, z: Array) -> Array:
        """Exact distance from points to the cylinder (0 inside)."""
        plan = np.maximum(np.hypot(np.asarray(x, float) - self.cx,
                                   np.asarray(y, float) - self.cy) - self.radius, 0.0)
        dz = np.maximum(self.top - np.asarray(z, float), 0.0)
        out: Array = np.hypot(plan, dz)
        return out

    def hit(self, o: Array, d: Array) -> Array:
        fx, fy = o[:, 0] - self.cx, o[:, 1] - self.cy
        a = d[:, 0] ** 2 + d[:, 1] ** 2
        b = 2 * (fx * d[:, 0] + fy * d[:, 1])
        c = fx ** 2 + fy ** 2 - self.radius ** 2
        disc = b * b - 4 * a * c
        with np.errstate(divide="ignore", invalid="ignore"):
            sq = np.sqrt(np.maximum(disc, 0))
            t1 = (-b - sq) / (2 * a)
            ok = (a > 1e-12) & (disc >= 0) & (t1 > 1e-9) & (o[:, 2] + t1 * d[:, 2] >= self.top)
            t_side = np.where(ok, t1, INF)
            tt = (self.top - o[:, 2]) / d[:, 2]
            px, py = o[:, 0] + tt * d[:, 0] - self.cx, o[:, 1] + tt * d[:, 1] - self.cy
            top_ok = (d[:, 2] > 1e-12) & (tt > 1e-9) & (px * px + py * py <= self.radius ** 2)
        return np.minimum(t_side, np.where(top_ok, tt, INF))


@dataclass(frozen=True)
class FlatSeabed:
    depth: float

    def depth_at(self, x: Array, y: Array) -> Array:
        return np.full(np.shape(x), self.depth, dtype=float)

    def hit(self, o: Array, d: Array, max_range: float) -> Array:
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (self.depth - o[:, 2]) / d[:, 2]
        return np.where((d[:, 2] > 1e-12) & (t > 0), t, INF)


@dataclass(frozen=True)
class SlopedSeabed:
    """The plane depth = depth0 + gx·x + gy·y (a 15° slope along x: gx = tan 15°)."""

    depth0: float
    gx: float = 0.0
    gy: float = 0.0

    def depth_at(self, x: Array, y: Array) -> Array:
        return self.depth0 + self.gx * np.asarray(x, float) + self.gy * np.asarray(y, float)

    def hit(self, o: Array, d: Array, max_range: float) -> Array:
        num = self.depth0 + self.gx * o[:, 0] + self.gy * o[:, 1] - o[:, 2]
        den = d[:, 2] - self.gx * d[:, 0] - self.gy * d[:, 1]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = num / den
        return np.where((den > 1e-12) & (t > 0), t, INF)


@dataclass(frozen=True)
class HeightmapSeabed:
    """Depths on a regular grid (rows along y, columns along x), bilinear in between;
    beyond the grid the edge values continue."""

    x0: float
    y0: float
    cell: float
    depths: tuple[tuple[float, ...], ...]

    @cached_property
    def _grid(self) -> Array:
        return np.asarray(self.depths, dtype=float)

    def depth_at(self, x: Array, y: Array) -> Array:
        g = self._grid  # converted once: the sonars ask every step
        fx = np.clip((np.asarray(x, float) - self.x0) / self.cell, 0, g.shape[1] - 1.000001)
        fy = np.clip((np.asarray(y, float) - self.y0) / self.cell, 0, g.shape[0] - 1.000001)
        i, j = fy.astype(int), fx.astype(int)
        ty, tx = fy - i, fx - j
        out: Array = ((g[i, j] * (1 - tx) + g[i, j + 1] * tx) * (1 - ty)
                      + (g[i + 1, j] * (1 - tx) + g[i + 1, j + 1] * tx) * ty)
        return out

    def hit(self, o: Array, d: Array, max_range: float) -> Array:
        ds = self.cell / 4
        ts = np.arange(ds, max_range + ds, ds)
        px = o[:, 0:1] + ts[None, :] * d[:, 0:1]
        py = o[:, 1:2] + ts[None, :] * d[:, 1:2]
        pz = o[:, 2:3] + ts[None, :] * d[:, 2:3]
        below = pz >= self.depth_at(px, py)
        first = np.where(below.any(axis=1), below.argmax(axis=1), -1)
        out = np.full(o.shape[0], INF)
        rows = np.flatnonzero(first >= 0)
        if rows.size:
            hi = ts[first[rows]]
            lo = hi - ds
            orr, drr = o[rows], d[rows]
            for _ in range(30):  # bisection to well below a millimetre, all rays at once
                mid = 0.5 * (lo + hi)
                p = orr + mid[:, None] * drr
                below = p[:, 2] >= self.depth_at(p[:, 0], p[:, 1])
                hi = np.where(below, mid, hi)
                lo = np.where(below, lo, mid)
            out[rows] = hi
        return out


Seabed = FlatSeabed | SlopedSeabed | HeightmapSeabed


@dataclass(frozen=True)
class World:
    seabed: Seabed
    obstacles: tuple[Prism | Cylinder, ...] = ()
    bounds: tuple[float, float, float, float] = (-1e9, 1e9, -1e9, 1e9)
    notes: dict[str, str] = field(default_factory=dict)

    def cast(self, origins: Array, directions: Array, max_range: float | Array) -> Array:
        """Range to the first surface along each ray, at most ``max_range`` (compiled:
        :func:`sim._compiled.cast`, the same numbers as :meth:`cast_reference`)."""
        o = np.ascontiguousarray(np.atleast_2d(np.asarray(origins, dtype=float)))
        d = np.ascontiguousarray(np.atleast_2d(np.asarray(directions, dtype=float)))
        rmax = np.ascontiguousarray(np.broadcast_to(np.asarray(max_range, dtype=float),
                                                    (o.shape[0],)))
        out: Array = _compiled.cast(o, d, rmax, *self.packed(float(rmax.max())))
        return out

    def packed(self, reach: float) -> tuple[Any, ...]:
        """The world as the kernels take it: seabed kind, its parameters, heightmap grid,
        the march's samples up to ``reach``, obstacle rows, polygon vertices and edges."""
        got = self._packed.get(reach)
        if got is None:
            got = self._packed.setdefault(reach, self._pack(reach))
        return got

    @cached_property
    def _packed(self) -> dict[float, tuple[Any, ...]]:
        return {}

    def _pack(self, reach: float) -> tuple[Any, ...]:
        sb = self.seabed
        if isinstance(sb, HeightmapSeabed):
            ds = sb.cell / 4
            ts = np.arange(ds, reach + ds, ds)  # HeightmapSeabed.hit's samples
            return (_compiled.HEIGHTMAP, np.array([sb.x0, sb.y0, sb.cell]), sb._grid, ts,
                    *self._shapes)
        if isinstance(sb, SlopedSeabed):
            return (_compiled.SLOPED, np.array([sb.depth0, sb.gx, sb.gy]), _NO_GRID,
                    _NO_SAMPLES, *self._shapes)
        return (_compiled.FLAT, np.array([sb.depth]), _NO_GRID, _NO_SAMPLES, *self._shapes)

    @cached_property
    def _shapes(self) -> tuple[Array, Array, Array]:
        """One row of 12 per obstacle (see sim._compiled), the prisms' vertices and
        edges (vertex k to k + 1, as Prism computes them)."""
        rows = np.zeros((len(self.obstacles), 12))
        verts: list[Array] = []
        edges: list[Array] = []
        first = 0
        for k, ob in enumerate(self.obstacles):
            x0, x1, y0, y1 = ob.plan_bbox()
            rows[k, :6] = (ob.top, INF, x0, x1, y0, y1)
            if isinstance(ob, Prism):
                a, e = ob._a, ob._e  # type: ignore[attr-defined]
                rows[k, 1], rows[k, 6], rows[k, 7] = ob.bottom, first, len(a)
                rows[k, 11] = _compiled.PRISM
                verts.append(a)
                edges.append(e)
                first += len(a)
            else:
                rows[k, 8:11] = (ob.cx, ob.cy, ob.radius)
                rows[k, 11] = _compiled.CYLINDER
        v = np.ascontiguousarray(np.concatenate(verts)) if verts else np.zeros((0, 2))
        e = np.ascontiguousarray(np.concatenate(edges)) if edges else np.zeros((0, 2))
        return rows, v, e

    def cast_reference(self, origins: Array, directions: Array,
                       max_range: float | Array) -> Array:
        """:meth:`cast` in numpy, one expression per obstacle: the reference the kernel
        is tested against."""
        o = np.atleast_2d(np.asarray(origins, dtype=float))
        d = np.atleast_2d(np.asarray(directions, dtype=float))
        rmax = np.asarray(max_range, dtype=float)
        if rmax.shape != (o.shape[0],):
            rmax = np.broadcast_to(rmax, (o.shape[0],))
        reach = float(rmax.max())
        t = self.seabed.hit(o, d, reach)
        # an obstacle whose plan bounding box lies beyond every ray's reach (a unit
        # direction's plan part is at most 1) cannot be hit
        if self.obstacles:
            bb = self._bboxes
            lo_x, hi_x = float(o[:, 0].min()) - reach, float(o[:, 0].max()) + reach
            lo_y, hi_y = float(o[:, 1].min()) - reach, float(o[:, 1].max()) + reach
            near = (bb[:, 1] >= lo_x) & (bb[:, 0] <= hi_x) & (bb[:, 3] >= lo_y) & \
                (bb[:, 2] <= hi_y)
            for k in np.flatnonzero(near).tolist():
                t = np.minimum(t, self.obstacles[k].hit(o, d))
        out: Array = np.minimum(t, rmax)
        return out

    @cached_property
    def _bboxes(self) -> Array:
        return np.array([ob.plan_bbox() for ob in self.obstacles], dtype=float)

    def seabed_depth(self, x: float, y: float) -> float:
        return float(self.seabed.depth_at(np.array(x), np.array(y)))

    def collides(self, x: float, y: float, z: float) -> bool:
        """Inside an obstacle, or below the seabed (compiled: the same answer as
        :meth:`collides_reference`)."""
        kind, sp, grid, _, rows, verts, _ = self.packed(0.0)
        return bool(_compiled.collides(float(x), float(y), float(z), kind, sp, grid, rows,
                                       verts))

    def collides_reference(self, x: float, y: float, z: float) -> bool:
        """:meth:`collides` in numpy."""
        if z >= self.seabed_depth(x, y):
            return True
        X, Y, Z = np.array([x]), np.array([y]), np.array([z])
        for ob in self.obstacles:
            x0, x1, y0, y1 = ob.plan_bbox()
            if x0 <= x <= x1 and y0 <= y <= y1 and bool(ob.contains(X, Y, Z)[0]):
                return True
        return False

    def clearance(self, x: Array | float, y: Array | float, z: Array | float) -> Array:
        """Exact distance from each point to the nearest obstacle (inf without any): the
        clearance metric.  The seabed is the altitude's business, not this."""
        xa, ya, za = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (x, y, z))
        out: Array = np.full(xa.shape, INF)
        for ob in self.obstacles:
            out = np.minimum(out, ob.distance(xa, ya, za))
        return out


def _inside(poly: Array, x: Array, y: Array) -> npt.NDArray[np.bool_]:
    """Point in polygon (crossing number), vectorised over points and edges at once."""
    xa = np.asarray(x, dtype=float)
    ya = np.asarray(y, dtype=float)
    shape = xa.shape
    px, py = xa.reshape(-1, 1), ya.reshape(-1, 1)
    x1, y1 = poly[None, :, 0], poly[None, :, 1]
    nxt = np.roll(poly, -1, axis=0)
    x2, y2 = nxt[None, :, 0], nxt[None, :, 1]
    cond = (y1 > py) != (y2 > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        xc = (x2 - x1) * (py - y1) / (y2 - y1) + x1
    crossings = np.count_nonzero(cond & (px < xc), axis=1)
    out: npt.NDArray[np.bool_] = (crossings % 2 == 1).reshape(shape)
    return out


def polygon_area(vertices: Sequence[tuple[float, float]]) -> float:
    v = np.asarray(vertices, dtype=float)
    return 0.5 * float(np.abs(np.dot(v[:, 0], np.roll(v[:, 1], -1))
                              - np.dot(v[:, 1], np.roll(v[:, 0], -1))))
