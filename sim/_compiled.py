"""Compiled kernels of the simulator's control step (numba, through des-auv's accelerator
layer :mod:`des_auv._accel`; without numba they run as the Python they are): the parts of
a step that were
many small numpy expressions — the vehicle's integration, the sonars' ray casts, the
occupancy grid's beam update, the wall continuations, Σg's field — as one loop each.

Each kernel does the arithmetic of the numpy (or plain Python) reference it stands in
for, operation by operation and in the same order, so its results are the same bit for
bit (no fast-math: LLVM contracts nothing); the references stay in
:mod:`sim.physics.vehicle`, :mod:`sim.physics.world`, :mod:`sim.supervision.mapping` and
:mod:`sim.supervision.progress`, and tests/sim/test_compiled.py compares the two on random
inputs.

- :func:`vehicle_steps` — the autopilot and the 6-state kinematics of
  :func:`sim.physics.vehicle.step_reference` over ``n`` sub-steps.
- :func:`cast` — the range to the first surface along each ray: the seabed (flat, a
  plane, or a bilinear heightmap marched at a quarter cell and refined by 30 bisections),
  extruded polygons (ray–segment in plan, top and underside by crossing number) and
  vertical cylinders (the quadratic, and the top disc), as :meth:`World.cast_reference`;
  :func:`sonar_ranges` turns the sonars' axes into the world and keeps each beam's
  nearest return; :func:`collides` is :meth:`World.collides_reference`.
- :func:`map_update` — :meth:`OccupancyMap.update_reference`: free evidence along each
  beam, an echo's cell occupied, every test on the values from before the step.
- :func:`wall_moments` — the six neighbourhood sums :meth:`OccupancyMap.continued_walls`
  reads, only at the occupied cells.
- :func:`grid_dijkstra` — Σg's geodesic field (:func:`geodesic_field_reference` is
  scipy's Dijkstra on the same edges).
"""

from __future__ import annotations

import math

import numpy as np

from des_auv._accel import compiled, entry

INF = math.inf

# seabed kinds (World.packed)
FLAT, SLOPED, HEIGHTMAP = 0, 1, 2
# obstacle kinds; a prism's row: top, bottom, x0, x1, y0, y1, first vertex, vertex count;
# a cylinder's: top, -, cx - r, cx + r, cy - r, cy + r, -, - and cx, cy, r in the extra
# columns
PRISM, CYLINDER = 0, 1


@entry
@compiled()
def vehicle_steps(n: int, h: float, x: float, y: float, z: float, psi: float, th: float,
                  u: float, r: float, cmd_psi: float, zd: float, uc: float, dmax: float,
                  tmax: float, kh: float, rmin: float, kz: float, kp: float, t_u: float,
                  t_r: float, t_th: float, cx: float, cy: float, cz: float
                  ) -> tuple[float, float, float, float, float, float, float, float, float]:
    rudder = 0.0
    planes = 0.0
    for _ in range(n):
        a = cmd_psi - psi
        rudder = kh * math.atan2(math.sin(a), math.cos(a))
        rudder = -dmax if rudder < -dmax else (dmax if rudder > dmax else rudder)
        rc = (rudder / dmax) * u / rmin
        sign = 1.0 if u >= 0 else -1.0
        thc = sign * kz * (z - zd)
        thc = -tmax if thc < -tmax else (tmax if thc > tmax else thc)
        planes = kp * (thc - th)
        planes = -dmax if planes < -dmax else (dmax if planes > dmax else planes)
        u += (uc - u) / t_u * h
        r += (rc - r) / t_r * h
        rmax = abs(u) / rmin
        r = -rmax if r < -rmax else (rmax if r > rmax else r)
        th += (thc - th) / t_th * h
        th = -tmax if th < -tmax else (tmax if th > tmax else th)
        a = psi + r * h
        psi = math.atan2(math.sin(a), math.cos(a))
        ch = math.cos(th)
        x += (u * ch * math.sin(psi) + cx) * h
        y += (u * ch * math.cos(psi) + cy) * h
        z += (-u * math.sin(th) + cz) * h
    return x, y, z, psi, th, u, r, rudder, planes


# ------------------------------------------------------------------------ ray casting
@compiled()
def _grid_depth(g: np.ndarray, x0: float, y0: float, cell: float, x: float,
                y: float) -> float:
    """HeightmapSeabed.depth_at at one point (np.clip as minimum of maximum)."""
    fx = min(max((x - x0) / cell, 0.0), g.shape[1] - 1.000001)
    fy = min(max((y - y0) / cell, 0.0), g.shape[0] - 1.000001)
    i, j = int(fy), int(fx)
    ty, tx = fy - i, fx - j
    return float((g[i, j] * (1 - tx) + g[i, j + 1] * tx) * (1 - ty)
                 + (g[i + 1, j] * (1 - tx) + g[i + 1, j + 1] * tx) * ty)


@compiled()
def _seabed_hit(kind: int, sp: np.ndarray, grid: np.ndarray, ts: np.ndarray, ox: float,
                oy: float, oz: float, dx: float, dy: float, dz: float) -> float:
    if kind == FLAT:
        if dz > 1e-12:
            t = (sp[0] - oz) / dz
            if t > 0:
                return float(t)
        return INF
    if kind == SLOPED:
        num = sp[0] + sp[1] * ox + sp[2] * oy - oz
        den = dz - sp[1] * dx - sp[2] * dy
        if den > 1e-12:
            t = num / den
            if t > 0:
                return float(t)
        return INF
    x0, y0, cell = sp[0], sp[1], sp[2]
    for k in range(ts.size):
        tk = ts[k]
        if oz + tk * dz >= _grid_depth(grid, x0, y0, cell, ox + tk * dx, oy + tk * dy):
            hi = tk
            lo = hi - cell / 4
            for _ in range(30):
                mid = 0.5 * (lo + hi)
                if oz + mid * dz >= _grid_depth(grid, x0, y0, cell, ox + mid * dx,
                                                oy + mid * dy):
                    hi = mid
                else:
                    lo = mid
            return float(hi)
    return INF


@compiled()
def _inside(verts: np.ndarray, first: int, count: int, px: float, py: float) -> bool:
    """Crossing number, as world._inside (edge k from vertex k to vertex k + 1)."""
    crossings = 0
    for k in range(count):
        x1, y1 = verts[first + k, 0], verts[first + k, 1]
        m = first + (k + 1) % count
        x2, y2 = verts[m, 0], verts[m, 1]
        if (y1 > py) != (y2 > py):
            xc = (x2 - x1) * (py - y1) / (y2 - y1) + x1
            if px < xc:
                crossings += 1
    return crossings % 2 == 1


@compiled()
def _prism_hit(row: np.ndarray, verts: np.ndarray, edges: np.ndarray, ox: float, oy: float,
               oz: float, dx: float, dy: float, dz: float) -> float:
    top, bottom = row[0], row[1]
    x0, x1, y0, y1 = row[2], row[3], row[4], row[5]
    first, count = int(row[6]), int(row[7])
    best = INF
    for k in range(first, first + count):
        ex, ey = edges[k, 0], edges[k, 1]
        denom = dx * ey - dy * ex
        if not abs(denom) > 1e-12:
            continue
        wx, wy = verts[k, 0] - ox, verts[k, 1] - oy
        t = (wx * ey - wy * ex) / denom
        s = (wx * dy - wy * dx) / denom
        if t > 1e-9 and s >= 0 and s <= 1:
            zt = oz + t * dz
            if zt >= top and zt <= bottom and t < best:
                best = t
    if dz > 1e-12:
        tt = (top - oz) / dz
        px, py = ox + tt * dx, oy + tt * dy
        if tt > 1e-9 and px >= x0 and px <= x1 and py >= y0 and py <= y1 and tt < best \
                and _inside(verts, first, count, px, py):
            best = tt
    if bottom < INF and dz < -1e-12:
        tb = (bottom - oz) / dz
        bx, by = ox + tb * dx, oy + tb * dy
        if tb > 1e-9 and bx >= x0 and bx <= x1 and by >= y0 and by <= y1 and tb < best \
                and _inside(verts, first, count, bx, by):
            best = tb
    return best


@compiled()
def _cylinder_hit(row: np.ndarray, ox: float, oy: float, oz: float, dx: float, dy: float,
                  dz: float) -> float:
    top, cx, cy, rad = row[0], row[8], row[9], row[10]
    fx, fy = ox - cx, oy - cy
    a = dx * dx + dy * dy
    b = 2 * (fx * dx + fy * dy)
    c = fx * fx + fy * fy - rad * rad
    disc = b * b - 4 * a * c
    best = INF
    if a > 1e-12 and disc >= 0:
        t1 = (-b - math.sqrt(max(disc, 0.0))) / (2 * a)
        if t1 > 1e-9 and oz + t1 * dz >= top:
            best = t1
    if dz > 1e-12:
        tt = (top - oz) / dz
        px, py = ox + tt * dx - cx, oy + tt * dy - cy
        if tt > 1e-9 and px * px + py * py <= rad * rad and tt < best:
            best = tt
    return best


@compiled()
def _cast_one(ox: float, oy: float, oz: float, dx: float, dy: float, dz: float,
              rmax: float, kind: int, sp: np.ndarray, grid: np.ndarray, ts: np.ndarray,
              rows: np.ndarray, verts: np.ndarray, edges: np.ndarray) -> float:
    t = _seabed_hit(kind, sp, grid, ts, ox, oy, oz, dx, dy, dz)
    for k in range(rows.shape[0]):
        row = rows[k]
        # a footprint beyond the ray's reach in plan cannot be hit (nor change the result)
        if row[3] < ox - rmax or row[2] > ox + rmax or row[5] < oy - rmax \
                or row[4] > oy + rmax:
            continue
        if row[11] == PRISM:
            tk = _prism_hit(row, verts, edges, ox, oy, oz, dx, dy, dz)
        else:
            tk = _cylinder_hit(row, ox, oy, oz, dx, dy, dz)
        if tk < t:
            t = tk
    return t if t < rmax else rmax


@entry
@compiled()
def cast(o: np.ndarray, d: np.ndarray, rmax: np.ndarray, kind: int, sp: np.ndarray,
         grid: np.ndarray, ts: np.ndarray, rows: np.ndarray, verts: np.ndarray,
         edges: np.ndarray) -> np.ndarray:
    out = np.empty(o.shape[0])
    for i in range(o.shape[0]):
        out[i] = _cast_one(o[i, 0], o[i, 1], o[i, 2], d[i, 0], d[i, 1], d[i, 2], rmax[i],
                           kind, sp, grid, ts, rows, verts, edges)
    return out


@entry
@compiled()
def sonar_ranges(x: float, y: float, depth: float, heading: float, pitch: float,
                 yaws: np.ndarray, tilts: np.ndarray, rmax: np.ndarray, starts: np.ndarray,
                 kind: int, sp: np.ndarray, grid: np.ndarray, ts: np.ndarray,
                 rows: np.ndarray, verts: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """The nearest return of each beam: beam ``b`` is rays ``starts[b]`` to
    ``starts[b + 1]`` (a ray sonar has one, a cone five)."""
    beams = starts.size - 1
    out = np.empty(beams)
    for b in range(beams):
        best = INF
        for q in range(starts[b], starts[b + 1]):
            h, el = heading + yaws[q], pitch + tilts[q]
            ce = math.cos(el)
            r = _cast_one(x, y, depth, ce * math.sin(h), ce * math.cos(h), -math.sin(el),
                          rmax[q], kind, sp, grid, ts, rows, verts, edges)
            if r < best:
                best = r
        out[b] = best
    return out


# ------------------------------------------------------------------------ the online map
@compiled()
def _cell_of(x0: float, y0: float, cell: float, nx: int, ny: int, x: float,
             y: float) -> int:
    """OccupancyMap.index as one flat index (row-major)."""
    i = min(max(int((y - y0) // cell), 0), ny - 1)
    j = min(max(int((x - x0) // cell), 0), nx - 1)
    return i * nx + j


@compiled()
def _occupied_neighbour(lo: np.ndarray, nx: int, ny: int, c: int, occ: np.float32) -> bool:
    i, j = c // nx, c % nx
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di or dj:
                a, b = i + di, j + dj
                if a >= 0 and a < ny and b >= 0 and b < nx and lo[a * nx + b] > occ:
                    return True
    return False


@entry
@compiled()
def map_update(lo: np.ndarray, x0: float, y0: float, cell: float, nx: int, ny: int,
               vertical_clearance: float, x: float, y: float, depth: float, heading: float,
               pitch: float, ranges: np.ndarray, yaws: np.ndarray, tilts: np.ndarray,
               max_ranges: np.ndarray, base: np.ndarray, l_occ: np.float32,
               l_free: np.float32, l_max: np.float32, occ: np.float32,
               confirmed: np.float32, l_free_confirmed: np.float32) -> int:
    """OccupancyMap.update on the flat float32 log-odds ``lo`` (angles in radians;
    ``base`` the samples cell, cell + cell/2, …).  Every test reads the values from
    before this step, as the numpy reference does.  Returns the samples a beam needed:
    more than ``base`` holds, and nothing was changed (call again with more)."""
    step = cell / 2
    nb = ranges.size
    hits = np.empty(nb, np.int64)
    n_hits = 0
    counts = np.zeros(nb, np.int64)
    ux = np.zeros(nb)
    uy = np.zeros(nb)
    total = 0
    longest = 0
    for b in range(nb):
        r, rmax = ranges[b], max_ranges[b]
        el = pitch + tilts[b]
        horiz = math.cos(el)
        if horiz < 0.2:
            continue
        h = heading + yaws[b]
        ux[b], uy[b] = math.sin(h) * horiz, math.cos(h) * horiz
        echo = r < rmax - 1e-6
        reach = (r - cell) if echo else r
        if reach > cell:
            counts[b] = math.ceil((reach - cell) / step)
            total += counts[b]
            longest = max(longest, counts[b])
        if echo:
            z_hit = depth - r * math.sin(el)
            if z_hit <= depth + vertical_clearance:
                c = _cell_of(x0, y0, cell, nx, ny, x + r * ux[b], y + r * uy[b])
                seen = False
                for q in range(n_hits):
                    seen = seen or hits[q] == c
                if not seen:
                    hits[n_hits] = c
                    n_hits += 1
    if longest > base.size:
        return longest
    cells = np.empty(total, np.int64)
    new = np.empty(total, np.float32)
    m = 0
    for b in range(nb):
        for k in range(counts[b]):
            s = base[k]
            c = _cell_of(x0, y0, cell, nx, ny, x + s * ux[b], y + s * uy[b])
            keep = True
            for q in range(n_hits):
                keep = keep and c != hits[q]
            if keep and lo[c] > occ and _occupied_neighbour(lo, nx, ny, c, occ):
                keep = False  # a cell of a seen outline takes no free evidence
            if keep:
                cells[m] = c
                v = lo[c] + (l_free_confirmed if lo[c] > confirmed else l_free)
                new[m] = v if v > -l_max else -l_max
                m += 1
    for k in range(m):
        lo[cells[k]] = new[k]
    for q in range(n_hits):
        v = lo[hits[q]] + l_occ
        lo[hits[q]] = v if v < l_max else l_max
    return longest


@entry
@compiled()
def collides(x: float, y: float, z: float, kind: int, sp: np.ndarray, grid: np.ndarray,
             rows: np.ndarray, verts: np.ndarray) -> bool:
    """World.collides: below the seabed, or inside an obstacle (a prism: its footprint
    by crossing number between its top and bottom; a cylinder: the disc, from its top
    down)."""
    if kind == FLAT:
        floor = sp[0]
    elif kind == SLOPED:
        floor = sp[0] + sp[1] * x + sp[2] * y
    else:
        floor = _grid_depth(grid, sp[0], sp[1], sp[2], x, y)
    if z >= floor:
        return True
    for k in range(rows.shape[0]):
        row = rows[k]
        if not (row[2] <= x <= row[3] and row[4] <= y <= row[5]):
            continue
        if row[11] == PRISM:
            if z >= row[0] and z <= row[1] and _inside(verts, int(row[6]), int(row[7]), x, y):
                return True
        else:
            fx, fy, rad = x - row[8], y - row[9], row[10]
            if fx * fx + fy * fy <= rad * rad and z >= row[0]:
                return True
    return False


# ------------------------------------------------------------------------ geodesic field
@entry
@compiled()
def grid_dijkstra(ok: np.ndarray, ny: int, nx: int, goal: int, cell: float) -> np.ndarray:
    """Shortest 8-connected path length from ``goal`` to every cell through ``ok`` cells,
    a diagonal step only when both cells beside it are ok (Dijkstra 1959, a binary heap
    with lazy deletion).  Each distance is the least of d[u] + w over its neighbours —
    the same sums, so the same numbers, as scipy's Dijkstra on the same edges."""
    n = ny * nx
    d = np.full(n, INF)
    done = np.zeros(n, np.bool_)
    cap = 8 * n + 1
    hv = np.empty(cap)
    hk = np.empty(cap, np.int64)
    size = 0
    straight, diagonal = 1.0 * cell, math.sqrt(2.0) * cell
    d[goal] = 0.0
    hv[0], hk[0], size = 0.0, goal, 1
    while size:
        val, u = hv[0], hk[0]
        size -= 1
        if size:  # sift the last entry down from the root
            lv, lk = hv[size], hk[size]
            i = 0
            while True:
                c = 2 * i + 1
                if c >= size:
                    break
                if c + 1 < size and hv[c + 1] < hv[c]:
                    c += 1
                if hv[c] < lv:
                    hv[i], hk[i] = hv[c], hk[c]
                    i = c
                else:
                    break
            hv[i], hk[i] = lv, lk
        if done[u] or val > d[u]:
            continue
        done[u] = True
        ui, uj = u // nx, u % nx
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                if di == 0 and dj == 0:
                    continue
                vi, vj = ui + di, uj + dj
                if vi < 0 or vi >= ny or vj < 0 or vj >= nx:
                    continue
                v = vi * nx + vj
                if not ok[v] or done[v]:
                    continue
                if di != 0 and dj != 0:
                    if not (ok[ui * nx + vj] and ok[vi * nx + uj]):
                        continue
                    nv = val + diagonal
                else:
                    nv = val + straight
                if nv < d[v]:
                    d[v] = nv
                    i = size  # sift up
                    size += 1
                    while i > 0:
                        parent = (i - 1) // 2
                        if hv[parent] > nv:
                            hv[i], hk[i] = hv[parent], hk[parent]
                            i = parent
                        else:
                            break
                    hv[i], hk[i] = nv, v
    return d


@entry
@compiled()
def wall_moments(occ: np.ndarray, r: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For every occupied cell with at least 3 occupied cells in the disk of radius r
    around it (itself included), in row-major order: its row and column, and the disk's
    occupied cells' count and first and second moments of their offsets (n, Σx, Σy,
    Σx², Σy², Σxy) — OccupancyMap.continued_walls' six correlations, only where it reads
    them.  Integer sums, so exact in any order."""
    ny, nx = occ.shape
    m = 0
    for i in range(ny):
        for j in range(nx):
            m += occ[i, j]
    cells = np.empty((m, 2), np.int64)
    mom = np.empty((m, 6))
    k = 0
    rr = r * r
    for i in range(ny):
        for j in range(nx):
            if not occ[i, j]:
                continue
            n = sx = sy = sxx = syy = sxy = 0
            for dy in range(-r, r + 1):
                a = i + dy
                if a < 0 or a >= ny:
                    continue
                for dx in range(-r, r + 1):
                    b = j + dx
                    if b < 0 or b >= nx or dx * dx + dy * dy > rr or not occ[a, b]:
                        continue
                    n += 1
                    sx += dx
                    sy += dy
                    sxx += dx * dx
                    syy += dy * dy
                    sxy += dx * dy
            if n >= 3:
                cells[k, 0], cells[k, 1] = i, j
                mom[k, 0], mom[k, 1], mom[k, 2] = n, sx, sy
                mom[k, 3], mom[k, 4], mom[k, 5] = sxx, syy, sxy
                k += 1
    return cells[:k, 0].copy(), cells[:k, 1].copy(), mom[:k].copy()
