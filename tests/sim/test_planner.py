"""The real-time planner: Dijkstra on the cost grid against networkx, and smoothing."""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.experiment.scenario import SCENARIO_DIR, load_scenario
from sim.supervision.mapping import L_MAX, OccupancyMap
from sim.supervision.planner import grid_shortest_path, plan, smooth


def _graph(cost: np.ndarray) -> nx.Graph:
    """The same grid graph, built cell by cell: 8 neighbours, no corner cutting, a move
    costing its length times the mean of the two cells' costs."""
    g = nx.Graph()
    ny, nx_ = cost.shape
    ok = np.isfinite(cost)
    for i in range(ny):
        for j in range(nx_):
            if not ok[i, j]:
                continue
            g.add_node((i, j))
            for di, dj in ((0, 1), (1, 0), (1, 1), (1, -1)):
                a, b = i + di, j + dj
                if 0 <= a < ny and 0 <= b < nx_ and ok[a, b]:
                    if di and dj and not (ok[i, b] and ok[a, j]):
                        continue
                    w = math.hypot(di, dj) * 0.5 * (cost[i, j] + cost[a, b])
                    g.add_edge((i, j), (a, b), weight=w)
    return g


def _cost_of(path: list[tuple[int, int]], cost: np.ndarray) -> float:
    return sum(math.dist(p, q) * 0.5 * (cost[p] + cost[q])
               for p, q in zip(path, path[1:], strict=False))


def _valid_steps(path: list[tuple[int, int]], cost: np.ndarray) -> bool:
    ok = np.isfinite(cost)
    for (i, j), (a, b) in zip(path, path[1:], strict=False):
        if max(abs(a - i), abs(b - j)) != 1 or not ok[a, b]:
            return False
        if a != i and b != j and not (ok[i, b] and ok[a, j]):
            return False
    return True


@given(st.integers(0, 10_000), st.floats(0.0, 0.4), st.booleans())
@settings(max_examples=80, deadline=None)
def test_grid_path_is_as_cheap_as_networkx_says(seed, density, weighted):
    rng = np.random.default_rng(seed)
    shape = (int(rng.integers(2, 16)), int(rng.integers(2, 19)))
    cost = rng.uniform(1.0, 6.0, shape) if weighted else np.ones(shape)
    cost[rng.random(shape) < density] = np.inf
    s, g = (0, 0), (shape[0] - 1, shape[1] - 1)
    cost[s] = cost[g] = 1.0
    ours = grid_shortest_path(cost, s, g)
    try:
        ref = nx.dijkstra_path_length(_graph(cost), s, g, weight="weight")
    except nx.NetworkXNoPath:
        assert ours is None
        return
    assert ours is not None and ours[0] == s and ours[-1] == g
    assert _valid_steps(ours, cost)
    assert abs(_cost_of(ours, cost) - ref) < 1e-9 * max(1.0, ref)


def test_boolean_grid_is_a_map_of_blocked_cells():
    blocked = np.zeros((5, 5), dtype=bool)
    blocked[1:4, 2] = True
    path = grid_shortest_path(blocked, (2, 0), (2, 4))
    assert path is not None and all(not blocked[c] for c in path)
    blocked[:, 2] = True
    assert grid_shortest_path(blocked, (2, 0), (2, 4)) is None
    assert grid_shortest_path(blocked, (2, 2), (2, 4)) is None  # starts on a wall


def _seen(m: OccupancyMap, world, depth: float) -> None:
    """Mark the map as if every obstacle face had been seen and all else seen free."""
    xs = m.x0 + (np.arange(m.nx) + 0.5) * m.cell
    ys = m.y0 + (np.arange(m.ny) + 0.5) * m.cell
    gx, gy = np.meshgrid(xs, ys)
    d = world.clearance(gx.ravel(), gy.ravel(), np.full(gx.size, depth)).reshape(gx.shape)
    m.logodds[:] = np.where(d < m.cell * 0.75, L_MAX, -L_MAX)


def test_smoothed_path_flies_with_the_minimum_radius_and_stays_clear():
    sc = load_scenario(SCENARIO_DIR / "paper_semi_closed.yaml")
    m = OccupancyMap.over(sc.world.bounds, 10.0)
    _seen(m, sc.world, 100.0)
    start, goal = (1000.0, 1100.0), (1800.0, 1100.0)  # inside the U, goal beyond its bottom
    path = plan(m, start, goal, safety_radius=10.0, safety=30.0, min_radius=20.0)
    assert path is not None and path[0] == start and path[-1] == goal
    # it leaves the U through its open side (the arms end at x = 700) before the goal
    assert min(x for x, _ in path) < 700
    for p, q in zip(path, path[1:], strict=False):
        for t in np.linspace(0, 1, 8):
            x, y = p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])
            assert float(sc.world.clearance(x, y, 100.0).min()) > 10.0
    # consecutive headings change no faster than the minimum radius allows
    for a, b, c in zip(path, path[1:], path[2:], strict=False):
        h1 = math.atan2(b[0] - a[0], b[1] - a[1])
        h2 = math.atan2(c[0] - b[0], c[1] - b[1])
        dh = abs(math.atan2(math.sin(h2 - h1), math.cos(h2 - h1)))
        step = min(math.dist(a, b), math.dist(b, c))
        assert dh <= step / 20.0 + 1e-6 or dh < 1e-6


def test_no_path_when_the_known_walls_close_every_way():
    m = OccupancyMap.over((0, 200, 0, 200), 10.0)
    m.logodds[:, 10] = L_MAX  # a wall across the whole map
    assert plan(m, (50.0, 100.0), (150.0, 100.0), 10.0, 30.0, 20.0) is None


def test_unknown_water_costs_more_than_seen_water():
    m = OccupancyMap.over((0, 300, 0, 300), 10.0)
    m.logodds[:, :] = 0.0
    m.logodds[:, 20:] = -L_MAX  # the right part seen free
    cg = m.costs(10.0, 30.0, unknown_cost=3.0)
    assert cg.cost[5, 25] == 1.0 and cg.cost[5, 5] == 3.0


def test_smooth_keeps_a_straight_line():
    m = OccupancyMap.over((0, 100, 0, 100), 10.0)
    cost = m.costs(10.0, 30.0).cost
    assert smooth([(5, 5), (50, 50), (95, 95)], cost, m, 20.0) == [(5, 5), (95, 95)]


def _nearest_approach(path: list[tuple[float, float]], c: tuple[float, float]) -> float:
    best = math.inf
    for p, q in zip(path, path[1:], strict=False):
        for t in np.linspace(0, 1, 50):
            best = min(best, math.dist((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])), c))
    return best


def test_a_vehicle_inside_a_thin_obstacles_zone_leaves_it_away_from_it():
    """The vehicle stands inside the inflated zone of a one-cell obstacle (a pillar) that
    lies between it and the goal: the way out goes away from the pillar and round it at
    the zone's distance, never past it nearer than the vehicle already is (the cells
    seen free around the pillar used to be a short cut through its safety zone)."""
    m = OccupancyMap.over((0, 400, -200, 200), 10.0)
    m.logodds[:, :] = -L_MAX  # all seen free ...
    pillar = m.index(205.0, 5.0)
    m.logodds[pillar] = L_MAX  # ... but the pillar's cell
    centre = m.centre(*pillar)
    for start in [(190.0, 1.0), (188.0, 10.0), (193.0, -4.0), (196.0, -8.0), (200.0, -10.0)]:
        here = math.dist(start, centre)
        assert here < m.core(10.0)  # inside the impassable zone
        path = plan(m, start, (390.0, 0.0), safety_radius=10.0, safety=30.0,
                    min_radius=20.0)
        assert path is not None and path[0] == start
        # within a metre: the fillets' arcs, and a start off its cell's centre (the old
        # short cut came to 7.6 m of the pillar's cell from 15.5 m)
        assert _nearest_approach(path, centre) >= here - 1.0, start
