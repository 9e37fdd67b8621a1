"""Metrics of a closed-loop run, and the check of a scenario's expected outcome.

Per run (issue 6): success, time to goal, path-length ratio to the planner's path on the
true map, minimum clearance, minimum altitude, number of state changes, supervisor
interventions and time trapped.

* *Path on the true map*: the true obstacles at the mission depth rasterised on the
  planner's grid, then the same A* and minimum-radius smoothing the supervisor uses
  (:func:`sim.planner.plan`) — the path an omniscient planner would fly.
* *Minimum altitude*: the distance to whatever lies below the vehicle (seabed or an
  obstacle's top), by ray casting straight down.
* *Time trapped*: the time spent in runs of the livelock pattern (Σ12 Σ24 Σ41) repeated
  at least twice in a row, from the run's first event to the next event after it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..supervision.closed_loop import AutomatonRun
from ..supervision.planner import OccupancyGrid, plan
from .scenario import Scenario

__all__ = ["run_metrics", "check_expectation", "max_repeats", "time_trapped",
           "reference_path", "clearances", "LIVELOCK"]

LIVELOCK = ("s12", "s24", "s41")
SAMPLE = 2  # metrics look at every second control step (1 s)


def max_repeats(events: Sequence[str], pattern: Sequence[str]) -> int:
    """The largest m such that pattern^m occurs as a contiguous run of events."""
    L, best = len(pattern), 0
    if L == 0:
        return 0
    ev = list(events)
    for i in range(len(ev)):
        m = 0
        while ev[i + m * L:i + (m + 1) * L] == list(pattern):
            m += 1
        best = max(best, m)
    return best


def time_trapped(times: Sequence[float], events: Sequence[str], end: float,
                 pattern: Sequence[str] = LIVELOCK) -> float:
    """Seconds spent inside runs of ``pattern`` repeated at least twice in a row."""
    L, ev, total, i = len(pattern), list(events), 0.0, 0
    while i < len(ev):
        m = 0
        while ev[i + m * L:i + (m + 1) * L] == list(pattern):
            m += 1
        if m >= 2:
            j = i + m * L
            total += (times[j] if j < len(times) else end) - times[i]
            i = j
        else:
            i += 1
    return total


def clearances(sc: Scenario, x: np.ndarray, y: np.ndarray, z: np.ndarray,
                rays: int = 24) -> np.ndarray:
    """Horizontal distance to the nearest obstacle at each point (a ring of rays)."""
    if not sc.world.obstacles:
        return np.full(x.shape, math.inf)
    ang = np.linspace(0, 2 * np.pi, rays, endpoint=False)
    d = np.tile(np.column_stack([np.sin(ang), np.cos(ang), np.zeros(rays)]), (x.size, 1))
    o = np.repeat(np.column_stack([x, y, z]), rays, axis=0)
    t = np.full(o.shape[0], math.inf)
    for ob in sc.world.obstacles:
        t = np.minimum(t, ob.hit(o, d))
    out: np.ndarray = t.reshape(x.size, rays).min(axis=1)
    return out


def _altitudes(sc: Scenario, x: np.ndarray, y: np.ndarray, z: np.ndarray) -> np.ndarray:
    o = np.column_stack([x, y, z])
    d = np.tile([0.0, 0.0, 1.0], (x.size, 1))
    out: np.ndarray = sc.world.cast(o, d, 5000.0)
    return out


_REFERENCE: dict[tuple[Any, ...], tuple[tuple[float, float], ...] | None] = {}


def _reference(sc: Scenario, cell: float, safety: float, min_radius: float
               ) -> tuple[tuple[float, float], ...] | None:
    key = (sc.name, sc.world.obstacles, sc.start, sc.goal, cell, safety, min_radius)
    if key not in _REFERENCE:
        _REFERENCE[key] = _plan_true_map(sc, cell, safety, min_radius)
    return _REFERENCE[key]


def _plan_true_map(sc: Scenario, cell: float, safety: float, min_radius: float
                   ) -> tuple[tuple[float, float], ...] | None:
    grid = OccupancyGrid.over(sc.world.bounds, cell)
    jj, ii = np.meshgrid(np.arange(grid.nx), np.arange(grid.ny))
    cx = (grid.x0 + (jj + 0.5) * cell).astype(np.float64)
    cy = (grid.y0 + (ii + 0.5) * cell).astype(np.float64)
    cz = np.full(cx.shape, sc.goal[2])
    for ob in sc.world.obstacles:
        grid.hits[ob.contains(cx, cy, cz)] = 1
    start = (sc.start[0], sc.start[1])
    path = plan(grid, start, (sc.goal[0], sc.goal[1]), safety, min_radius)
    return None if path is None else tuple(path)


def reference_path(sc: Scenario, cell: float = 10.0, safety: float = 30.0,
                   min_radius: float = 20.0) -> list[tuple[float, float]] | None:
    """The planner's path on the true map at the mission depth (None: no way through)."""
    p = _reference(sc, cell, safety, min_radius)
    return None if p is None else list(p)


def _length(pts: Sequence[tuple[float, float]]) -> float:
    a = np.asarray(pts, dtype=float)
    return float(np.hypot(*np.diff(a, axis=0).T).sum()) if len(a) > 1 else 0.0


def run_metrics(run: AutomatonRun, sc: Scenario) -> dict[str, Any]:
    tr = run.trace
    k = slice(None, None, SAMPLE)
    x, y, z = tr.x[k], tr.y[k], tr.depth[k]
    travelled = float(np.hypot(np.diff(tr.x), np.diff(tr.y)).sum())
    ref = reference_path(sc)
    ref_len = _length(ref) if ref is not None else None
    ev = [e.event for e in run.plant_log]
    times = [e.time for e in run.plant_log]
    end = float(tr.t[-1])
    clear = clearances(sc, x, y, z)
    return {
        "scenario": sc.name,
        "supervised": run.supervised,
        "outcome": tr.outcome,
        "success": tr.outcome == "goal",
        "time": end,
        "time_to_goal": end if tr.outcome == "goal" else None,
        "path_length": travelled,
        "reference_length": ref_len,
        "path_ratio": (travelled / ref_len) if ref_len and tr.outcome == "goal" else None,
        "min_clearance": float(clear.min()) if clear.size else math.inf,
        "min_altitude": float(_altitudes(sc, x, y, z).min()),
        "state_changes": len(run.plant_log),
        "interventions": len(run.interventions),
        "plans": len(run.plans),
        "time_trapped": time_trapped(times, ev, end),
        "livelock_repeats": max_repeats(ev, LIVELOCK),
        "states_visited": sorted(set(tr.state)),
    }


def _subsequence(want: Sequence[str], seq: Sequence[str]) -> bool:
    it = iter(seq)
    return all(any(s == w for s in it) for w in want)


def check_expectation(m: dict[str, Any], exp: dict[str, Any], states: Sequence[str],
                      events: Sequence[str]) -> list[str]:
    """What the run missed of its expected outcome (empty: it met it)."""
    out: list[str] = []
    want = exp.get("outcome")
    got = m["outcome"]
    if want == "goal" and got != "goal":
        out.append(f"outcome {got}, expected the goal")
    elif want == "time" and got != "time":
        out.append(f"outcome {got}, expected the time limit (no goal, no collision)")
    elif want == "safe" and got == "collision":
        out.append("collided, expected a safe run")
    if "visits" in exp:
        changes = [s for i, s in enumerate(states) if i == 0 or s != states[i - 1]]
        if not _subsequence(exp["visits"], changes):
            out.append(f"did not visit {' → '.join(exp['visits'])} in this order")
    if "min_clearance" in exp and m["min_clearance"] < exp["min_clearance"]:
        out.append(f"min clearance {m['min_clearance']:.1f} m < {exp['min_clearance']} m")
    if "min_altitude" in exp and m["min_altitude"] < exp["min_altitude"]:
        out.append(f"min altitude {m['min_altitude']:.1f} m < {exp['min_altitude']} m")
    if "interventions" in exp and m["interventions"] < exp["interventions"]:
        out.append(f"{m['interventions']} interventions, expected at least "
                   f"{exp['interventions']}")
    if "max_time" in exp and (got != "goal" or m["time"] > exp["max_time"]):
        out.append(f"goal not reached within {exp['max_time']} s")
    if "repeats" in exp:
        pat, n = exp["repeats"]["pattern"], exp["repeats"]["at_least"]
        r = max_repeats(events, pat)
        if r < n:
            out.append(f"{' '.join(pat)} repeats {r}× in a row, expected at least {n}")
    return out
