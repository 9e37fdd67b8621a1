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

Class data are kept as bit masks (Python integers over the events, the marking as one
more bit), so the consistency of two cells is two integer operations however many states
they hold.  Most closures fail at once, at a pair of successors the first pair forces; a
numpy look-ahead (:class:`_LookAhead`) rules those out for all j of a round together, and
only the rest get a closure — a necessary condition, so the result is the same.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from ..automaton import Automaton, require_deterministic
from ..errors import DesError
from .compose import component_states, parallel
from .reach import accessible

__all__ = ["Reduction", "reduction_report", "reduce", "reduce_supervisor"]


@dataclass
class Reduction:
    supervisor: Automaton  # the reduced supervisor
    original_states: int
    cells: list[list[str]]  # the states of the original supervisor merged into each state

    @property
    def reason(self) -> str:
        return (f"reduced supervisor with {self.supervisor.n_states} states "
                f"(from {self.original_states})")


def _control_data(plant: Automaton, sup: Automaton) -> tuple[list[int], list[int]]:
    """Per supervisor state, as bit masks over the events and one more bit for the
    marking: what it enables (and "must be marked": a marked plant state is paired with
    it and it is marked), and what it disables (and "must not be": a marked plant state
    is paired with it and it is not) — so consistency is two ANDs, Su & Wonham's four
    tests."""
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
    mark_bit = 1 << k
    enab = [e | mark_bit if m else e for e, m in zip(e_mask, must.tolist(), strict=True)]
    dis = [d | mark_bit if m else d for d, m in zip(d_mask, must_not.tolist(), strict=True)]
    return enab, dis


def reduction_report(plant: Automaton, supervisor: Automaton) -> Reduction:
    """A supervisor with (usually far) fewer states and the same closed loop with
    ``plant`` (Su & Wonham 2004), with the cells it merged; see the module docstring.
    Plant first, as everywhere (libFAUDES's ``SupReduce(plant, supervisor, result)``)."""
    require_deterministic(supervisor, "reduce a supervisor")
    require_deterministic(plant, "reduce a supervisor")
    sup = accessible(supervisor)
    n = sup.n_states
    if n == 0:
        return Reduction(sup, 0, [])
    enab, dis = _control_data(plant, sup)
    mark_bit = 1 << sup.n_events
    succ: list[dict[int, int]] = [dict() for _ in range(n)]
    for s, e, d in zip(sup.src.tolist(), sup.ev.tolist(), sup.dst.tolist(), strict=True):
        succ[s][e] = d
    root = list(range(n))  # each state's cell, by its least state (kept flat)
    members: list[list[int]] = [[q] for q in range(n)]
    look = _LookAhead(sup, root, enab, dis) if sup.n_events < 62 else None

    for i in range(n):
        if root[i] != i:  # merged into an earlier cell
            continue
        cands = look.candidates(i) if look is not None else range(i + 1, n)
        ei, di = enab[i], dis[i]
        for j in cands:
            # the pair itself first: most pairs fail here, before any scratch state
            if root[j] != j or ei & dis[j] or enab[j] & di:
                continue
            merged = _try_merge(i, j, root, enab, dis, succ)
            if merged is None:
                continue
            for lo, hi in merged:  # cell roots, in the order the closure joined them
                lo, hi = root[lo], root[hi]
                if lo == hi:
                    continue
                if hi < lo:
                    lo, hi = hi, lo
                for q in members[hi]:
                    root[q] = lo
                members[lo].extend(members[hi])
                enab[lo] |= enab[hi]
                dis[lo] |= dis[hi]
                for ev, t in succ[hi].items():
                    succ[lo].setdefault(ev, t)
                if look is not None:
                    look.merged(lo, hi, members[hi])
                members[hi] = []
            ei, di = enab[i], dis[i]
    return _quotient(sup, root, [bool(e & mark_bit) for e in enab])


class _LookAhead:
    """The pairs (i, j) worth a closure, found for all j at once in numpy: the pair
    itself consistent and each pair of successors it forces at once, (δ(i,σ), δ(j,σ)),
    the same cell or two cells that are consistent and not settled.  A necessary
    condition only (deeper pairs are the closure's), and it stays one while round i
    merges: a merge only joins cells, so masks only grow and a conflict stays one.  On
    random supervisors it spares ~85 % of the closures."""

    def __init__(self, sup: Automaton, root: list[int], enab: list[int],
                 dis: list[int]) -> None:
        n, k = sup.n_states, sup.n_events
        self.n = n
        self.root = np.array(root, dtype=np.int64)
        self.enab = np.array(enab, dtype=np.int64)
        self.dis = np.array(dis, dtype=np.int64)
        self.succ = np.full((n, k), -1, dtype=np.int64)
        self.succ[sup.src, sup.ev] = sup.dst
        self.ids = np.arange(n, dtype=np.int64)

    def merged(self, lo: int, hi: int, moved: list[int]) -> None:
        self.root[moved] = lo
        self.enab[lo] |= self.enab[hi]
        self.dis[lo] |= self.dis[hi]
        s_lo, s_hi = self.succ[lo], self.succ[hi]
        np.copyto(s_lo, s_hi, where=s_lo < 0)

    def candidates(self, i: int) -> list[int]:
        root, enab, dis = self.root, self.enab, self.dis
        tail = self.ids[i + 1:]
        c = tail[root[i + 1:] == tail]  # the cells above i
        c = c[((enab[i] & dis[c]) == 0) & ((enab[c] & dis[i]) == 0)]
        si = self.succ[i]
        evs = np.flatnonzero(si >= 0)
        if c.size == 0 or evs.size == 0:
            few: list[int] = c.tolist()
            return few
        u = root[si[evs]][None, :]  # i's successors' cells, one column per event
        t = self.succ[c[:, None], evs[None, :]]
        has = t >= 0
        rt = root[t]  # (t = -1: some cell, masked by ``has``)
        cj = c[:, None]
        rt = np.where(rt == cj, i, rt)  # j is i now
        uu = np.where(u == cj, i, u)
        bad = has & (uu != rt) & ((uu < i) | (rt < i) | ((enab[uu] & dis[rt]) != 0)
                                  | ((enab[rt] & dis[uu]) != 0))
        out: list[int] = c[~bad.any(axis=1)].tolist()
        return out


def _try_merge(i: int, j: int, root: list[int], enab: list[int], dis: list[int],
               succ: list[dict[int, int]]) -> list[tuple[int, int]] | None:
    """The cell merges (pairs of roots) that merging i and j forces, or None when one is
    inconsistent.  Works on a scratch overlay of the partition (``root`` is only read);
    the caller applies the merges.  A merged cell's successors are the chain of its
    parts' tables (no copying: most attempts fail within a few steps)."""
    over: dict[int, int] = {}  # scratch parent links between cell roots
    agg: dict[int, tuple[int, int, list[dict[int, int]]]] = {}
    done: list[tuple[int, int]] = []
    stack = [(i, j)]
    pop, push = stack.pop, stack.append
    while stack:
        a, b = pop()
        ra = root[a]
        while ra in over:
            ra = over[ra]
        rb = root[b]
        while rb in over:
            rb = over[rb]
        if ra == rb:
            continue
        if ra < i or rb < i:  # a cell already settled in an earlier round
            return None
        A = agg.get(ra)
        if A is None:
            ea, da, ca = enab[ra], dis[ra], [succ[ra]]
        else:
            ea, da, ca = A
        B = agg.get(rb)
        if B is None:
            eb, db, cb = enab[rb], dis[rb], [succ[rb]]
        else:
            eb, db, cb = B
        if ea & db or eb & da:
            return None
        if ra < rb:
            over[rb] = ra
            lo = ra
        else:
            over[ra] = rb
            lo = rb
        for table in cb:
            for ev, t in table.items():
                for other in ca:  # the first of A's tables that has ev: A's successor
                    u = other.get(ev)
                    if u is not None:
                        if u != t and root[u] != root[t]:
                            push((u, t))
                        break
        agg[lo] = (ea | eb, da | db, ca + cb)
        done.append((ra, rb))
    return done


def _quotient(sup: Automaton, cell: list[int], must: list[bool]) -> Reduction:
    """The quotient of ``sup`` by the cells (``cell[q]``: the least state of q's cell;
    ``must[r]``: cell r must be marked)."""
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


def reduce(plant: Automaton, supervisor: Automaton) -> Automaton:
    """The reduced supervisor of :func:`reduction_report` (plant first).

    >>> from des_auv import Automaton, Event, parallel, language_equal
    >>> a = Event("a", controllable=True)
    >>> plant = Automaton(["p"], [a, "b"], [("p", "a", "p"), ("p", "b", "p")], "p", ["p"])
    >>> sup = Automaton(["x", "y"], [a, "b"],  # a, then b before the next a
    ...                 [("x", "a", "y"), ("y", "b", "x"), ("x", "b", "x")], "x", ["x", "y"])
    >>> red = reduce(plant, sup)
    >>> red.n_states <= sup.n_states
    True
    >>> bool(language_equal(parallel(plant, sup), parallel(plant, red)))
    True
    """
    return reduction_report(plant, supervisor).supervisor


def reduce_supervisor(supervisor: Automaton, plant: Automaton) -> Reduction:
    """Deprecated (one release): :func:`reduction_report` with the plant first (this
    old spelling took the supervisor first, the reverse of libFAUDES's SupReduce)."""
    warnings.warn("reduce_supervisor(supervisor, plant) is deprecated: use "
                  "reduction_report(plant, supervisor) — plant first — or "
                  "reduce(plant, supervisor) for the automaton", DeprecationWarning,
                  stacklevel=2)
    return reduction_report(plant, supervisor)
