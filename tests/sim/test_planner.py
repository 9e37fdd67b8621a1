"""The real-time planner: the occupancy grid, A* against networkx, and smoothing."""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.experiment.scenario import SCENARIO_DIR, load_scenario
from sim.physics.sonar import PAPER_SONARS
from sim.supervision.planner import OccupancyGrid, astar, plan, smooth


def _graph(blocked: np.ndarray) -> nx.Graph:
    g = nx.Graph()
    ny, nx_ = blocked.shape
    for i in range(ny):
        for j in range(nx_):
            if blocked[i, j]:
                continue
            g.add_node((i, j))
            for di, dj in ((0, 1), (1, 0), (1, 1), (1, -1)):
                a, b = i + di, j + dj
                if 0 <= a < ny and 0 <= b < nx_ and not blocked[a, b]:
                    if di and dj and (blocked[i, b] or blocked[a, j]):
                        continue
                    g.add_edge((i, j), (a, b), weight=math.hypot(di, dj))
    return g


def _length(path: list[tuple[int, int]]) -> float:
    return sum(math.dist(p, q) for p, q in zip(path, path[1:], strict=False))


@given(st.integers(0, 10_000), st.floats(0.0, 0.35))
@settings(max_examples=60)
def test_astar_is_shortest_as_networkx_says(seed, density):
    rng = np.random.default_rng(seed)
    blocked = rng.random((14, 17)) < density
    s, g = (0, 0), (13, 16)
    blocked[s] = blocked[g] = False
    ours = astar(blocked, s, g)
    graph = _graph(blocked)
    try:
        ref = nx.astar_path_length(graph, s, g, weight="weight")
    except nx.NetworkXNoPath:
        assert ours is None
        return
    assert ours is not None and ours[0] == s and ours[-1] == g
    assert all(not blocked[c] for c in ours)
    assert abs(_length(ours) - ref) < 1e-9


def test_grid_marks_sonar_returns():
    grid = OccupancyGrid.over((0, 1000, 0, 1000), 10.0)
    grid.add_returns(500, 500, 0.0, [50.0, 100.0, 100.0], [s.yaw_deg for s in PAPER_SONARS[:3]],
                     [100.0] * 3)
    assert grid.hits.sum() == 1
    hx, hy = 500 + 50 * math.sin(math.radians(-30)), 500 + 50 * math.cos(math.radians(-30))
    assert grid.hits[grid.index(hx, hy)] == 1


def test_smoothed_path_flies_with_the_minimum_radius_and_stays_clear():
    sc = load_scenario(SCENARIO_DIR / "paper_semi_closed.yaml")
    grid = OccupancyGrid.over(sc.world.bounds, 10.0)
    # Mark the true obstacles as if every face had been seen (the planner's map).
    for ob in sc.world.obstacles:
        x0, x1 = ob.xy[:, 0].min(), ob.xy[:, 0].max()
        y0, y1 = ob.xy[:, 1].min(), ob.xy[:, 1].max()
        for x in np.arange(x0, x1 + 1, 5.0):
            for y in np.arange(y0, y1 + 1, 5.0):
                grid.mark(x, y)
    start, goal = (1000.0, 1100.0), (1800.0, 1100.0)  # inside the U, goal beyond its bottom
    path = plan(grid, start, goal, safety=30.0, min_radius=20.0)
    assert path is not None and path[0] == start and path[-1] == goal
    # it leaves the U through its open side (the arms end at x = 700) before the goal
    assert min(x for x, _ in path) < 700
    for p, q in zip(path, path[1:], strict=False):
        for t in np.linspace(0, 1, 8):
            x, y = p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])
            assert sc.world.clearance(x, y, 100.0) > 15.0
    # consecutive headings change no faster than the minimum radius allows
    for a, b, c in zip(path, path[1:], path[2:], strict=False):
        h1 = math.atan2(b[0] - a[0], b[1] - a[1])
        h2 = math.atan2(c[0] - b[0], c[1] - b[1])
        dh = abs(math.atan2(math.sin(h2 - h1), math.cos(h2 - h1)))
        step = min(math.dist(a, b), math.dist(b, c))
        assert dh <= step / 20.0 + 1e-6 or dh < 1e-6


def test_smooth_keeps_a_straight_line():
    grid = OccupancyGrid.over((0, 100, 0, 100), 10.0)
    blocked = grid.blocked(0.0)
    assert smooth([(5, 5), (50, 50), (95, 95)], blocked, grid, 20.0) == [(5, 5), (95, 95)]
