"""Supervisor reduction: a smaller supervisor with the same closed loop.

Su & Wonham, "Supervisor reduction for discrete-event systems", Discrete Event Dynamic
Systems 14(1), 2004.  Each state x of the supervisor S carries its control data, read off
the reachable part of plant ‖ S: E(x), the events S enables at x; D(x), the events the
plant could take at a state paired with x that S refuses; and whether S must mark x (a
marked plant state is paired with x and S marks x) or must not (one is paired with x and
S does not mark it).  Two states are *control consistent* when neither enables what the
other disables and they do not disagree on a marking they must have.  The reduction
merges states greedily, in the order of S's states: a pair (i, j) is merged when the
pair and every pair of successors it forces (same event from both) are consistent —
tried on a scratch copy of the partition, kept only when the whole closure succeeds, as
in Su & Wonham's procedure (including its rule that a forced pair whose cell starts
below i fails).  The cells form a control congruence, so the quotient is deterministic
and plant ‖ quotient = plant ‖ S, in the marked and in the closed language.

Class data are kept as bit masks (Python integers over the events), so the consistency of
two cells is four integer operations however many states they hold.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..automaton import Automaton, require_deterministic
from ..errors import DesError
from .compose import component_states, parallel
from .reach import accessible

__all__ = ["Reduction", "reduce_supervisor", "reduce"]


@dataclass
class Reduction:
    supervisor: Automaton  # the reduced supervisor
    original_states: int
    cells: list[list[str]]  # the states of the original supervisor merged into each state

    @property
    def reason(self) -> str:
        return (f"reduced supervisor with {self.supervisor.n_states} states "
                f"(from {self.original_states})")


def _control_data(plant: Automaton, sup: Automaton
                  ) -> tuple[list[int], list[int], list[bool], list[bool]]:
    """Per supervisor state: enabled and disabled events (bit masks) and whether it must
    be marked / must not be."""
    loop = parallel(plant, sup, name="loop")
    n, k = sup.n_states, sup.n_events
    if set(sup.events) != set(plant.events):
        raise DesError(f"the supervisor {sup.name!r} must have the plant's alphabet "
                       f"(self-loop what it does not constrain)")
    cols = np.array([sup.event_index(e) for e in plant.events], dtype=np.int64)
    _, comp = component_states(loop)
    g, x = comp[:, 0].astype(np.int64), comp[:, 1].astype(np.int64)
    weights = np.array([1 << j for j in range(k)], dtype=object)
    stab = sup.delta_table()
    enabled = (stab >= 0)[:, :k]
    pt = plant.delta_table()[:, :plant.n_events] >= 0  # plant events, plant order
    plant_on = np.zeros((loop.n_states, k), dtype=bool)
    plant_on[:, cols] = pt[g]
    refused = np.zeros((n, k), dtype=bool)
    np.logical_or.at(refused, x, plant_on & ~enabled[x])
    pm = plant.marked_mask[g]
    sm = sup.marked_mask[x]
    must = np.zeros(n, dtype=bool)
    must_not = np.zeros(n, dtype=bool)
    np.logical_or.at(must, x, pm & sm)
    np.logical_or.at(must_not, x, pm & ~sm)
    e_mask = [int(v) for v in (enabled.astype(object) * weights).sum(axis=1)] if k else [0] * n
    d_mask = [int(v) for v in (refused.astype(object) * weights).sum(axis=1)] if k else [0] * n
    return e_mask, d_mask, must.tolist(), must_not.tolist()


def reduce_supervisor(supervisor: Automaton, plant: Automaton) -> Reduction:
    """A supervisor with (usually far) fewer states and the same closed loop with
    ``plant`` (Su & Wonham 2004); see the module docstring."""
    require_deterministic(supervisor, "reduce a supervisor")
    require_deterministic(plant, "reduce a supervisor")
    sup = accessible(supervisor)
    n = sup.n_states
    if n == 0:
        return Reduction(sup, 0, [])
    e_mask, d_mask, must, must_not = _control_data(plant, sup)
    succ: list[dict[int, int]] = [dict() for _ in range(n)]
    for s, e, d in zip(sup.src.tolist(), sup.ev.tolist(), sup.dst.tolist(), strict=True):
        succ[s][e] = d
    parent = list(range(n))

    def find(a: int) -> int:
        root = a
        while parent[root] != root:
            root = parent[root]
        while parent[a] != root:
            parent[a], a = root, parent[a]
        return root

    for i in range(n):
        if parent[i] != i:  # a root is its own parent; anything else was merged away
            continue
        for j in range(i + 1, n):
            if parent[j] != j:
                continue
            # the pair itself first: most pairs fail here, before any scratch state
            if e_mask[i] & d_mask[j] or e_mask[j] & d_mask[i] or \
                    (must[i] and must_not[j]) or (must_not[i] and must[j]):
                continue
            merged = _try_merge(i, j, parent, e_mask, d_mask, must, must_not, succ)
            if merged is not None:
                for a, b in merged:
                    ra, rb = find(a), find(b)
                    if ra != rb:
                        lo, hi = min(ra, rb), max(ra, rb)
                        parent[hi] = lo
                        e_mask[lo] |= e_mask[hi]
                        d_mask[lo] |= d_mask[hi]
                        must[lo] = must[lo] or must[hi]
                        must_not[lo] = must_not[lo] or must_not[hi]
                        for ev, t in succ[hi].items():
                            succ[lo].setdefault(ev, t)
    return _quotient(sup, [find(q) for q in range(n)], must)


def _try_merge(i: int, j: int, parent: list[int], e_mask: list[int],
               d_mask: list[int], must: list[bool], must_not: list[bool],
               succ: list[dict[int, int]]) -> list[tuple[int, int]] | None:
    """The cell merges that merging i and j forces, or None when one is inconsistent.
    Works on a scratch overlay of the partition (``parent`` is only read); the caller
    applies the merges.  A merged cell's successors are the chain of its parts' tables
    (no copying: most attempts fail within a few steps)."""
    over: dict[int, int] = {}  # scratch parent links between cell representatives
    agg: dict[int, tuple[int, int, bool, bool, list[dict[int, int]]]] = {}
    done: list[tuple[int, int]] = []
    stack = [(i, j)]
    while stack:
        a, b = stack.pop()
        ra = a
        while parent[ra] != ra:
            ra = parent[ra]
        while ra in over:
            ra = over[ra]
        rb = b
        while parent[rb] != rb:
            rb = parent[rb]
        while rb in over:
            rb = over[rb]
        if ra == rb:
            continue
        if ra < i or rb < i:  # a cell already settled in an earlier round
            return None
        A = agg.get(ra)
        ea, da, ma, na, ca = A if A is not None else (e_mask[ra], d_mask[ra], must[ra],
                                                      must_not[ra], [succ[ra]])
        B = agg.get(rb)
        eb, db, mb, nb, cb = B if B is not None else (e_mask[rb], d_mask[rb], must[rb],
                                                      must_not[rb], [succ[rb]])
        if ea & db or eb & da or (ma and nb) or (na and mb):
            return None
        lo, hi = (ra, rb) if ra < rb else (rb, ra)
        over[hi] = lo
        for table in cb:
            for ev, t in table.items():
                for other in ca:
                    u = other.get(ev)
                    if u is not None:
                        if u != t:
                            stack.append((u, t))
                        break
        agg[lo] = (ea | eb, da | db, ma or mb, na or nb, ca + cb)
        done.append((a, b))
    return done


def _quotient(sup: Automaton, cell: list[int], must: list[bool]) -> Reduction:
    reps = sorted(set(cell))
    index = {r: k for k, r in enumerate(reps)}
    members: list[list[str]] = [[] for _ in reps]
    for q, r in enumerate(cell):
        members[index[r]].append(sup.states[q])
    edges = {}
    for s, e, d in zip(sup.src.tolist(), sup.ev.tolist(), sup.dst.tolist(), strict=True):
        edges[(index[cell[s]], e)] = index[cell[d]]
    keys = sorted(edges)
    src = np.array([a for a, _ in keys], dtype=np.int64)
    ev = np.array([e for _, e in keys], dtype=np.int64)
    dst = np.array([edges[kk] for kk in keys], dtype=np.int64)
    marked = np.array([must[r] for r in reps], dtype=bool)
    names = [f"r{k}" for k in range(len(reps))]
    red = Automaton.trusted(names, list(sup.event_objects), src, ev, dst,
                            index[cell[sup.initial_index]], marked,
                            name=f"reduce({sup.name})")
    return Reduction(red, sup.n_states, members)


def reduce(supervisor: Automaton, plant: Automaton) -> Automaton:
    """See :func:`reduce_supervisor`."""
    return reduce_supervisor(supervisor, plant).supervisor
