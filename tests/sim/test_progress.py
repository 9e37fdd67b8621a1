"""sim.supervision.progress: the geodesic field against networkx, and Σg's rule."""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.supervision.mapping import OccupancyMap
from sim.supervision.progress import GoalDistance, geodesic_field


def _nx_field(blocked: np.ndarray, goal: tuple[int, int], cell: float) -> np.ndarray:
    ny, nx_ = blocked.shape
    ok = ~blocked
    ok[goal] = True
    g = nx.Graph()
    for i in range(ny):
        for j in range(nx_):
            if not ok[i, j]:
                continue
            g.add_node((i, j))
            for di, dj in ((0, 1), (1, 0), (1, 1), (1, -1)):
                a, b = i + di, j + dj
                if not (0 <= a < ny and 0 <= b < nx_) or not ok[a, b]:
                    continue
                if di and dj and not (ok[i, b] and ok[a, j]):
                    continue
                g.add_edge((i, j), (a, b), weight=cell * math.hypot(di, dj))
    d = nx.single_source_dijkstra_path_length(g, goal)
    out = np.full(blocked.shape, np.inf)
    for (i, j), v in d.items():
        out[i, j] = v
    return out


@settings(max_examples=60, deadline=None)
@given(st.integers(2, 9), st.integers(2, 9), st.floats(0.0, 0.5), st.integers(0, 10**6))
def test_the_field_is_networkx_dijkstra(ny, nx_, density, seed):
    rng = np.random.default_rng(seed)
    blocked = rng.random((ny, nx_)) < density
    goal = (int(rng.integers(ny)), int(rng.integers(nx_)))
    np.testing.assert_allclose(geodesic_field(blocked, goal, 20.0),
                               _nx_field(blocked, goal, 20.0))


def _map_with_u() -> OccupancyMap:
    """A U open to the west around x = 500..800, y = -200..200 (walls seen whole)."""
    g = OccupancyMap.over((0.0, 1500.0, -600.0, 600.0), 10.0)

    def wall(x0: float, y0: float, x1: float, y1: float) -> None:
        for t in np.linspace(0.0, 1.0, 200):
            i, j = g.index(x0 + t * (x1 - x0), y0 + t * (y1 - y0))
            g.logodds[i, j] = 4.0

    wall(800, -200, 800, 200)
    wall(500, 200, 800, 200)
    wall(500, -200, 800, -200)
    return g


def test_the_inside_of_a_seen_u_is_far_and_leaving_it_is_progress():
    g = _map_with_u()
    goal = (1200.0, 0.0)
    gd = GoalDistance(g, goal, start=(700.0, 0.0), step=50.0, wall_reach=0.0)
    inside = gd.distance(0.0, 700.0, 0.0)
    assert inside > math.dist((700.0, 0.0), goal) + 300  # out through the mouth and round
    # towards the mouth: away from the goal as the crow flies, nearer along the map
    assert math.dist((550.0, 0.0), goal) > math.dist((700.0, 0.0), goal)
    assert gd.progress(0.0, 550.0, 0.0)
    assert not gd.progress(0.0, 680.0, 0.0)  # … by more than the step only
    gd.reached(550.0, 0.0)
    assert not gd.progress(0.0, 560.0, 0.0)  # the reference moved with Σg
    assert gd.progress(0.0, 520.0, -260.0)  # round the arm's end


def test_sigma_g_is_bounded_on_a_fixed_map():
    """Each Σg lowers the reference by more than the step: on a fixed map, at most
    distance / step of them along any walk."""
    g = _map_with_u()
    goal = (1200.0, 0.0)
    gd = GoalDistance(g, goal, start=(100.0, 0.0), step=50.0)
    start = gd.distance(0.0, 100.0, 0.0)
    rng = np.random.default_rng(1)
    fired = 0
    x, y = 100.0, 0.0
    for _ in range(3000):
        x = float(np.clip(x + rng.normal(0, 30), 0, 1490))
        y = float(np.clip(y + rng.normal(0, 30), -590, 590))
        gd.visit(x, y)
        if gd.progress(0.0, x, y):
            gd.reached(x, y)
            fired += 1
    assert fired <= start / 50.0 + 1
