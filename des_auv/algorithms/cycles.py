"""Cycles: strongly connected components, elementary cycles and livelocks.

* SCCs: scipy.sparse.csgraph's strongly connected components (Pearce's variant of
  Tarjan's algorithm, Tarjan 1972) on the CSR arrays.
* Elementary cycles: Johnson, "Finding all the elementary circuits of a directed
  graph", SIAM J. Comput. 4(1), 1975 — the iterative formulation networkx uses —
  bounded by a cycle count and a work budget, with the bound reported when hit.
  Cycles are cycles of *states*; where parallel transitions join two states the
  cycle carries one representative event per hop (an uncontrollable one if any,
  since that decides whether a disabling supervisor could break it) and the number
  of event-string variants.
* Livelocks: non-progress cycles in the manner of SPIN (Holzmann, *The SPIN Model
  Checker*, 2004, ch. 8): remove progress transitions and progress states; every
  reachable cycle left is a livelock.  Existence is decided exactly (a non-trivial SCC
  of what is left); each such SCC gets a shortest cycle through the state nearest the
  initial state as a witness, and the elementary cycles of what is left are listed up
  to the enumeration bound.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from scipy.sparse import csgraph

from ..automaton import Automaton, BoolArray, IntArray, Progress
from .reach import reachable_mask, shortest_paths

__all__ = [
    "Cycle",
    "CycleEnumeration",
    "Livelock",
    "LivelockReport",
    "strongly_connected_components",
    "nontrivial_sccs",
    "elementary_cycles",
    "livelocks",
    "progress_masks",
]

DEFAULT_MAX_CYCLES = 1000
DEFAULT_BUDGET = 200_000  # edge visits in the cycle search


@dataclass(frozen=True)
class Cycle:
    """An elementary cycle: ``states[i] --events[i]--> states[i+1]``, closing on states[0]."""

    states: tuple[int, ...]
    events: tuple[int, ...]
    variants: int = 1

    def key(self) -> tuple[int, ...]:
        """Rotation-independent identity: the state sequence from its smallest state."""
        i = self.states.index(min(self.states))
        return self.states[i:] + self.states[:i]

    def rotated_to(self, state: int) -> Cycle:
        i = self.states.index(state)
        return Cycle(self.states[i:] + self.states[:i], self.events[i:] + self.events[:i],
                     self.variants)


@dataclass(frozen=True)
class CycleEnumeration:
    cycles: list[Cycle]
    complete: bool
    bound: str | None = None  # which bound stopped the enumeration, when not complete


def _edge_graph(aut: Automaton, edge_mask: BoolArray | None) -> sp.csr_matrix:
    n = aut.n_states
    if edge_mask is None:
        src, dst = aut.src, aut.dst
    else:
        src, dst = aut.src[edge_mask], aut.dst[edge_mask]
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(src, minlength=n), out=indptr[1:])
    return sp.csr_matrix((np.ones(dst.size, dtype=np.int8), dst, indptr), shape=(n, n))


def strongly_connected_components(
    aut: Automaton, edge_mask: BoolArray | None = None
) -> list[IntArray]:
    """All SCCs (including single states) as sorted arrays of state indices.

    ``edge_mask`` restricts the transitions considered.  Components are ordered by
    their smallest state.
    """
    g = _edge_graph(aut, edge_mask)
    ncomp, labels = csgraph.connected_components(g, directed=True, connection="strong")
    order = np.argsort(labels, kind="stable")
    bounds = np.flatnonzero(np.diff(labels[order])) + 1
    comps = [c.astype(np.int32) for c in np.split(order, bounds)] if order.size else []
    comps.sort(key=lambda c: int(c[0]))
    return comps


def _self_loop_states(aut: Automaton, edge_mask: BoolArray | None) -> BoolArray:
    loops = aut.src == aut.dst
    if edge_mask is not None:
        loops &= edge_mask
    mask = np.zeros(aut.n_states, dtype=bool)
    mask[aut.src[loops]] = True
    return mask


def nontrivial_sccs(
    aut: Automaton, edge_mask: BoolArray | None = None, within: BoolArray | None = None
) -> list[IntArray]:
    """SCCs that contain a cycle: more than one state, or one state with a self-loop.

    ``within`` keeps only components inside that state mask.
    """
    loops = _self_loop_states(aut, edge_mask)
    out = []
    for c in strongly_connected_components(aut, edge_mask):
        if within is not None and not within[c[0]]:
            continue
        if c.size > 1 or loops[c[0]]:
            out.append(c)
    return out


class _Neighbours:
    """Lazy successor lists of the graph restricted to ``node_mask`` and ``edge_mask``."""

    def __init__(self, aut: Automaton, node_mask: BoolArray, edge_mask: BoolArray | None):
        self.aut = aut
        self.node_mask = node_mask
        self.edge_mask = edge_mask
        self._cache: dict[int, list[int]] = {}

    def __call__(self, v: int) -> list[int]:
        got = self._cache.get(v)
        if got is None:
            a, b = int(self.aut.indptr[v]), int(self.aut.indptr[v + 1])
            d = self.aut.dst[a:b]
            ok = self.node_mask[d]
            if self.edge_mask is not None:
                ok &= self.edge_mask[a:b]
            got = sorted(set(d[ok].tolist()))
            self._cache[v] = got
        return got


def _hop_event(aut: Automaton, a: int, b: int, edge_mask: BoolArray | None) -> tuple[int, int]:
    """(representative event, number of parallel events) for the hop a → b."""
    lo, hi = int(aut.indptr[a]), int(aut.indptr[a + 1])
    ok = aut.dst[lo:hi] == b
    if edge_mask is not None:
        ok &= edge_mask[lo:hi]
    evs = aut.ev[lo:hi][ok]
    unc = evs[~aut.controllable_mask[evs]]
    rep = int(unc[0]) if unc.size else int(evs[0])
    return rep, int(evs.size)


def _make_cycle(aut: Automaton, states: list[int], edge_mask: BoolArray | None) -> Cycle:
    events, variants = [], 1
    for i, a in enumerate(states):
        e, k = _hop_event(aut, a, states[(i + 1) % len(states)], edge_mask)
        events.append(e)
        variants *= k
    return Cycle(tuple(states), tuple(events), variants)


class _Budget:
    def __init__(self, limit: int) -> None:
        self.left = limit

    def spend(self, k: int = 1) -> bool:
        self.left -= k
        return self.left >= 0


def _johnson(
    start: int, nbrs: Callable[[int], list[int]], allowed: set[int], budget: _Budget
) -> Iterator[list[int] | None]:
    """Elementary cycles through ``start`` in the subgraph induced by ``allowed``.

    Yields each cycle as a state list beginning at ``start``; yields None once if the
    budget runs out.
    """
    path = [start]
    blocked = {start}
    bmap: dict[int, set[int]] = {}
    stack = [iter([w for w in nbrs(start) if w in allowed])]
    closed = [False]
    while stack:
        it = stack[-1]
        advanced = False
        for w in it:
            if not budget.spend():
                yield None
                return
            if w == start:
                yield path[:]
                closed[-1] = True
            elif w not in blocked:
                path.append(w)
                closed.append(False)
                blocked.add(w)
                stack.append(iter([x for x in nbrs(w) if x in allowed]))
                advanced = True
                break
        if advanced:
            continue
        stack.pop()
        v = path.pop()
        if closed.pop():
            if closed:
                closed[-1] = True
            todo = {v}
            while todo:
                u = todo.pop()
                if u in blocked:
                    blocked.discard(u)
                    todo.update(bmap.pop(u, ()))
        else:
            for w in nbrs(v):
                if w in allowed:
                    bmap.setdefault(w, set()).add(v)


def elementary_cycles(
    aut: Automaton,
    *,
    node_mask: BoolArray | None = None,
    edge_mask: BoolArray | None = None,
    max_cycles: int | None = DEFAULT_MAX_CYCLES,
    budget: int | None = DEFAULT_BUDGET,
) -> CycleEnumeration:
    """Elementary cycles (Johnson 1975) of the automaton's graph.

    ``node_mask``/``edge_mask`` restrict the states and transitions considered;
    ``max_cycles`` and ``budget`` (edge visits) bound the enumeration — the result says
    whether it is complete and, if not, which bound stopped it.  Each cycle is listed
    once, beginning at its smallest state.
    """
    n = aut.n_states
    nmask = np.ones(n, dtype=bool) if node_mask is None else node_mask
    emask = nmask[aut.src] & nmask[aut.dst]
    if edge_mask is not None:
        emask &= edge_mask
    nbrs = _Neighbours(aut, nmask, emask)
    bud = _Budget(budget if budget is not None else 1 << 62)
    found: list[Cycle] = []
    pending = [set(c.tolist()) for c in nontrivial_sccs(aut, emask)]
    while pending:
        comp = pending.pop()
        start = min(comp)
        for cyc in _johnson(start, nbrs, comp, bud):
            if cyc is None:
                found.sort(key=lambda c: (len(c.states), c.key()))
                return CycleEnumeration(found, False, f"work budget of {budget} edge visits")
            found.append(_make_cycle(aut, cyc, emask))
            if max_cycles is not None and len(found) >= max_cycles:
                more = _has_more(pending, comp, start, nbrs)
                found.sort(key=lambda c: (len(c.states), c.key()))
                return CycleEnumeration(found, not more,
                                        f"{max_cycles} cycles" if more else None)
        comp.discard(start)
        pending.extend(_sub_sccs(comp, nbrs))
    found.sort(key=lambda c: (len(c.states), c.key()))
    return CycleEnumeration(found, True)


def _has_more(pending: list[set[int]], comp: set[int], start: int,
              nbrs: Callable[[int], list[int]]) -> bool:
    # Conservative: anything left to search may hold more cycles.
    rest = set(comp) - {start}
    return bool(pending) or bool(_sub_sccs(rest, nbrs))


def _sub_sccs(nodes: set[int], nbrs: Callable[[int], list[int]]) -> list[set[int]]:
    """Non-trivial SCCs of the subgraph induced by ``nodes`` (iterative Tarjan)."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    on_stack: set[int] = set()
    stack: list[int] = []
    out: list[set[int]] = []
    counter = 0
    for root in sorted(nodes):
        if root in index:
            continue
        work = [(root, iter([w for w in nbrs(root) if w in nodes]))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            v, it = work[-1]
            pushed = False
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter([x for x in nbrs(w) if x in nodes])))
                    pushed = True
                    break
                if w in on_stack:
                    low[v] = min(low[v], index[w])
            if pushed:
                continue
            work.pop()
            if work:
                u = work[-1][0]
                low[u] = min(low[u], low[v])
            if low[v] == index[v]:
                comp = set()
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.add(w)
                    if w == v:
                        break
                if len(comp) > 1 or v in nbrs(v):
                    out.append(comp)
    return out


# ---------------------------------------------------------------------------- livelocks
@dataclass(frozen=True)
class Livelock:
    """A lasso: a shortest prefix from q0, then a cycle that can repeat for ever."""

    prefix: tuple[int, ...]  # event indices
    cycle: Cycle  # rotated to begin at the state the prefix reaches
    through_marked: bool
    uncontrollable: bool  # every hop has only-uncontrollable choice: no disabling breaks it

    def to_json(self, aut: Automaton) -> dict[str, object]:
        en, sn = aut.events, aut.states
        states = [sn[q] for q in self.cycle.states] + [sn[self.cycle.states[0]]]
        out: dict[str, object] = {
            "prefix": [en[e] for e in self.prefix],
            "cycle": [en[e] for e in self.cycle.events],
            "states": states,
            "through_marked": self.through_marked,
            "uncontrollable": self.uncontrollable,
        }
        if self.cycle.variants > 1:
            out["variants"] = self.cycle.variants
        return out


@dataclass(frozen=True)
class LivelockReport:
    livelocks: list[Livelock]
    regions: list[IntArray]  # non-trivial SCCs of the non-progress reachable graph
    complete: bool  # every elementary non-progress cycle is listed
    bound: str | None
    progress_source: str  # "declared", "argument" or "marked states (default)"
    excluded_cycles: int  # reachable elementary cycles not counted: they make progress
    excluded_complete: bool
    excluded_bound: str | None = None
    notes: list[str] = field(default_factory=list)

    @property
    def found(self) -> bool:
        return bool(self.regions)


def progress_masks(aut: Automaton, progress: Progress | None) -> tuple[BoolArray, BoolArray, str]:
    """(progress-state mask, progress-event mask, where the declaration came from)."""
    pstate = np.zeros(aut.n_states, dtype=bool)
    pevent = np.zeros(aut.n_events, dtype=bool)
    if progress is None and aut.progress is None:
        return aut.marked_mask.copy(), pevent, "marked states (default)"
    source = "declared in the spec" if progress is None else "given as argument"
    p = progress if progress is not None else aut.progress
    assert p is not None
    for s in p.states:
        pstate[aut.state_index(s)] = True
    for e in p.events:
        pevent[aut.event_index(e)] = True
    return pstate, pevent, source


def _shortest_cycle_through(aut: Automaton, v: int, comp: IntArray,
                            emask: BoolArray) -> list[int]:
    """States of a shortest cycle through ``v`` inside the component ``comp``."""
    inside = np.zeros(aut.n_states, dtype=bool)
    inside[comp] = True
    m = emask & inside[aut.src] & inside[aut.dst]
    g = _edge_graph(aut, m)
    dist, pred = csgraph.shortest_path(g, method="D", unweighted=True, indices=v,
                                       return_predecessors=True)
    depth = np.where(np.isfinite(dist), dist, -1).astype(np.int64)
    # Closing transitions u -> v with u reached; pick the shallowest u.
    closers = np.flatnonzero(m & (aut.dst == v))
    us = aut.src[closers]
    us = us[depth[us] >= 0]
    u = int(us[np.argmin(depth[us])])
    seq = [u]
    while seq[-1] != v:
        seq.append(int(pred[seq[-1]]))
    seq.reverse()
    return seq


def livelocks(
    aut: Automaton,
    progress: Progress | None = None,
    *,
    max_cycles: int | None = DEFAULT_MAX_CYCLES,
    budget: int | None = DEFAULT_BUDGET,
) -> LivelockReport:
    """Reachable non-progress cycles (livelocks), each as a lasso with its attributes.

    ``progress=None`` uses what the automaton declares; if it declares nothing, visiting
    a marked state counts as progress, and the report counts the reachable cycles that
    were therefore not flagged.
    """
    pstate, pevent, source = progress_masks(aut, progress)
    reach = reachable_mask(aut)
    nodes = reach & ~pstate
    emask = nodes[aut.src] & nodes[aut.dst] & ~pevent[aut.ev]
    regions = nontrivial_sccs(aut, emask, within=nodes)
    paths = shortest_paths(aut)
    rank = paths.rank

    def lasso(c: Cycle) -> Livelock:
        entry = min(c.states, key=lambda q: int(rank[q]))
        rc = c.rotated_to(entry)
        unc = all(not aut.controllable_mask[e] for e in rc.events)
        return Livelock(
            prefix=tuple(paths.event_path(entry)),
            cycle=rc,
            through_marked=bool(aut.marked_mask[list(rc.states)].any()),
            uncontrollable=unc,
        )

    found: dict[tuple[int, ...], Livelock] = {}
    for comp in regions:
        entry = int(comp[np.argmin(rank[comp])])
        cyc = _make_cycle(aut, _shortest_cycle_through(aut, entry, comp, emask), emask)
        found.setdefault(cyc.key(), lasso(cyc))
    enum = elementary_cycles(aut, node_mask=nodes, edge_mask=emask,
                             max_cycles=max_cycles, budget=budget)
    for c in enum.cycles:
        found.setdefault(c.key(), lasso(c))
    ordered = sorted(found.values(),
                     key=lambda lv: (len(lv.cycle.states), len(lv.prefix), lv.cycle.key()))

    # Cycles that were not flagged because they make progress.
    excluded, excl_complete, excl_bound = 0, True, None
    if pstate.any() or pevent.any():
        full = elementary_cycles(aut, node_mask=reach, max_cycles=max_cycles, budget=budget)
        excluded = sum(1 for c in full.cycles if c.key() not in found and
                       not _is_non_progress(aut, c, nodes, emask))
        excl_complete, excl_bound = full.complete, full.bound
    return LivelockReport(
        livelocks=ordered,
        regions=regions,
        complete=enum.complete,
        bound=enum.bound,
        progress_source=source,
        excluded_cycles=excluded,
        excluded_complete=excl_complete,
        excluded_bound=excl_bound,
    )


def _is_non_progress(aut: Automaton, c: Cycle, nodes: BoolArray, emask: BoolArray) -> bool:
    if not nodes[list(c.states)].all():
        return False
    for i, a in enumerate(c.states):
        b = c.states[(i + 1) % len(c.states)]
        lo, hi = int(aut.indptr[a]), int(aut.indptr[a + 1])
        if not (emask[lo:hi] & (aut.dst[lo:hi] == b)).any():
            return False
    return True


def scc_names(aut: Automaton, comps: list[IntArray]) -> list[list[str]]:
    sn = aut.states
    return [[sn[q] for q in c.tolist()] for c in comps]

