"""Cycles: strongly connected components, elementary cycles and livelocks.

* SCCs: scipy.sparse.csgraph's strongly connected components (Pearce's variant of
  Tarjan's algorithm, Tarjan 1972) on the CSR arrays.
* Elementary cycles: Johnson, "Finding all the elementary circuits of a directed
  graph", SIAM J. Comput. 4(1), 1975 — the iterative formulation networkx uses —
  or, with a ``length_bound``, a depth-bounded search (as networkx's
  ``simple_cycles(G, length_bound)``); :func:`simple_cycles` yields them lazily,
  :func:`elementary_cycles` collects them bounded by a cycle count and a work budget,
  with the bound reported when hit.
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
* The SCC condensation (:func:`condensation`): one state per component, as networkx's
  ``condensation``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt
import scipy.sparse as sp
from scipy.sparse import csgraph

from .. import _accel
from ..automaton import Automaton, BoolArray, Event, IntArray, Progress, State
from ._graph import restricted
from .reach import reachable_mask, shortest_paths

__all__ = [
    "Cycle",
    "CycleEnumeration",
    "Livelock",
    "LivelockReport",
    "strongly_connected_components",
    "nontrivial_sccs",
    "simple_cycles",
    "elementary_cycles",
    "livelocks",
    "progress_masks",
    "condensation",
]

DEFAULT_MAX_CYCLES = 1000
DEFAULT_BUDGET = 100_000  # edge visits in the cycle search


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
    # The transitions are sorted by source, so a mask keeps them grouped.
    return restricted(aut.src, aut.dst, aut.n_states, edge_mask)


def strongly_connected_components(
    aut: Automaton, edge_mask: BoolArray | None = None
) -> list[IntArray]:
    """All SCCs (including single states) as sorted arrays of state indices.

    ``edge_mask`` restricts the transitions considered.  Components are ordered by
    their smallest state.
    """
    if aut.n_states == 0:
        return []
    g = _edge_graph(aut, edge_mask)
    ncomp, labels = csgraph.connected_components(g, directed=True, connection="strong")
    order = np.argsort(labels, kind="stable")
    bounds = np.flatnonzero(np.diff(labels[order])) + 1
    comps = [c.astype(np.int32) for c in np.split(order, bounds)] if order.size else []
    comps.sort(key=lambda c: int(c[0]))
    return comps


def nontrivial_sccs(
    aut: Automaton, edge_mask: BoolArray | None = None, within: BoolArray | None = None
) -> list[IntArray]:
    """SCCs that contain a cycle: more than one state, or one state with a self-loop.

    ``within`` keeps only components inside that state mask.  Only these components
    are materialised, so a large automaton with many trivial components stays cheap.
    """
    if aut.n_states == 0:
        return []
    return _accel.nontrivial_components(aut.indptr, aut.src, aut.dst, edge_mask, within)


class _Neighbours:
    """Lazy successor lists of the graph restricted to ``node_mask`` and ``edge_mask``."""

    # Rows are read from Python lists made once (numpy's cost per call on a row of a few
    # entries is several microseconds; a search visits tens of thousands of rows).
    def __init__(self, aut: Automaton, node_mask: BoolArray, edge_mask: BoolArray | None):
        self.aut = aut
        self.node_mask = node_mask
        self.edge_mask = edge_mask
        self._cache: dict[int, list[int]] = {}
        self._rows: tuple[list[int], list[int], bytes] | None = None

    def __call__(self, v: int) -> list[int]:
        got = self._cache.get(v)
        if got is None:
            if self._rows is None:
                ok = self.node_mask[self.aut.dst]
                if self.edge_mask is not None:
                    ok &= self.edge_mask
                self._rows = (self.aut.indptr.tolist(), self.aut.dst.tolist(), ok.tobytes())
            ip, dst, okb = self._rows
            a, b = ip[v], ip[v + 1]
            got = sorted({w for w, o in zip(dst[a:b], okb[a:b], strict=True) if o})
            self._cache[v] = got
        return got


class _Hops:
    """Transitions sorted by (source, target, controllable, event), for vectorised hops.

    For a cycle's state sequence, one searchsorted finds every hop's first transition —
    an uncontrollable one where the hop has one (False sorts first) — and the number
    of parallel transitions (the hop's event-string variants).
    """

    def __init__(self, aut: Automaton, edge_mask: BoolArray | None) -> None:
        # no sort where each hop can be read off its row, compiled
        self.rows = _accel.hop_rows(aut.indptr, aut.dst, aut.ev, edge_mask,
                                    aut.controllable_mask)
        if self.rows is not None:
            return
        ids = np.flatnonzero(edge_mask) if edge_mask is not None else np.arange(aut.n_transitions)
        n, k = np.int64(aut.n_states), np.int64(max(aut.n_events, 1))
        key = aut.src[ids].astype(np.int64) * n + aut.dst[ids]
        ev = aut.ev[ids]
        # One composite key (pair, controllable, event): a single sort instead of lexsort.
        order = np.argsort((key * 2 + aut.controllable_mask[ev]) * k + ev, kind="stable")
        self.n = n
        self.key = key[order]
        self.ev = ev[order]

    def _row_hops(self, states: Sequence[int]) -> tuple[list[int], list[int]] | None:
        assert self.rows is not None
        return self.rows.hops(states)

    def cycle(self, states: list[int]) -> Cycle:
        if self.rows is not None:
            got = self._row_hops(states)
            if got is None:
                raise ValueError("not a cycle of the graph")
            return Cycle(tuple(states), tuple(got[0]), math.prod(got[1]))
        a = np.asarray(states, dtype=np.int64)
        k = a * self.n + np.roll(a, -1)
        lo = np.searchsorted(self.key, k, "left")
        hi = np.searchsorted(self.key, k, "right")
        if not bool((hi > lo).all()):
            raise ValueError("not a cycle of the graph")
        return Cycle(tuple(states), tuple(self.ev[lo].tolist()), math.prod((hi - lo).tolist()))

    def has_cycle(self, states: tuple[int, ...]) -> bool:
        if self.rows is not None:
            return self._row_hops(states) is not None
        a = np.asarray(states, dtype=np.int64)
        k = a * self.n + np.roll(a, -1)
        lo = np.searchsorted(self.key, k, "left")
        return bool((lo < self.key.size).all() and (self.key[np.minimum(lo, self.key.size - 1)]
                                                    == k).all())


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


def _bounded(
    start: int, nbrs: Callable[[int], list[int]], allowed: set[int],
    rank: npt.NDArray[np.integer[Any]],
    max_length: int, budget: _Budget,
) -> Iterator[list[int] | None]:
    """Elementary cycles of at most ``max_length`` states whose lowest-ranked state is
    ``start``: a depth-bounded DFS that only enters states ranked above ``start``."""
    r0 = int(rank[start])
    path = [start]
    on_path = {start}
    stack = [iter(nbrs(start))]
    while stack:
        advanced = False
        for w in stack[-1]:
            if not budget.spend():
                yield None
                return
            if w == start:
                yield path[:]
            elif (len(path) < max_length and w in allowed and w not in on_path
                  and int(rank[w]) > r0):
                path.append(w)
                on_path.add(w)
                stack.append(iter(nbrs(w)))
                advanced = True
                break
        if not advanced:
            stack.pop()
            on_path.discard(path.pop())


def simple_cycles(
    aut: Automaton,
    *,
    length_bound: int | None = None,
    node_mask: BoolArray | None = None,
    edge_mask: BoolArray | None = None,
) -> Iterator[Cycle]:
    """Each elementary cycle of the automaton's graph once, lazily.

    ``length_bound`` keeps the cycles of at most that many states (a depth-bounded
    search, as networkx's ``simple_cycles(G, length_bound)``); ``node_mask`` and
    ``edge_mask`` restrict the states and transitions considered.  Unbounded: Johnson
    (1975).  Each cycle carries one representative event per hop (an uncontrollable one
    where the hop has one) and the number of event-string variants.

    >>> from des_auv import Automaton
    >>> a = Automaton(["p", "q"], ["x", "y"], [("p", "x", "q"), ("q", "y", "p"),
    ...               ("q", "x", "q")], "p")
    >>> sorted(len(c.states) for c in simple_cycles(a))
    [1, 2]
    >>> [c.states for c in simple_cycles(a, length_bound=1)]
    [(1,)]
    """
    for c in _enumerate(aut, node_mask, edge_mask, length_bound=length_bound,
                        budget=_Budget(1 << 62)):
        assert c is not None
        yield c


def elementary_cycles(
    aut: Automaton,
    *,
    length_bound: int | None = None,
    node_mask: BoolArray | None = None,
    edge_mask: BoolArray | None = None,
    max_cycles: int | None = DEFAULT_MAX_CYCLES,
    budget: int | None = DEFAULT_BUDGET,
) -> CycleEnumeration:
    """The elementary cycles (see :func:`simple_cycles`), collected under bounds.

    ``max_cycles`` and ``budget`` (edge visits) bound the work; the result says whether
    the list is complete and, if not, which bound stopped it.  Cycles come sorted by
    length.
    """
    return _collect(aut, node_mask, edge_mask, length_bound=length_bound,
                    max_cycles=max_cycles, budget=budget)


def _collect(
    aut: Automaton, node_mask: BoolArray | None, edge_mask: BoolArray | None, *,
    length_bound: int | None, max_cycles: int | None, budget: int | None,
    rank: npt.NDArray[np.integer[Any]] | None = None,
    components: list[IntArray] | None = None, hops: _Hops | None = None,
) -> CycleEnumeration:
    bud = _Budget(budget if budget is not None else 1 << 62)
    found: list[Cycle] = []
    bound: str | None = None
    complete = True
    gen = _enumerate(aut, node_mask, edge_mask, length_bound=length_bound, budget=bud,
                     rank=rank, components=components, hops=hops,
                     cap=None if max_cycles is None else max_cycles + 1)
    for c in gen:
        if c is None:
            complete, bound = False, f"work budget of {budget} edge visits"
            break
        found.append(c)
        if max_cycles is not None and len(found) >= max_cycles:
            more = next(gen, _END)
            if more is not _END:
                complete, bound = False, (f"work budget of {budget} edge visits"
                                          if more is None else f"{max_cycles} cycles")
            break
    else:
        if length_bound is not None and length_bound < aut.n_states:
            complete, bound = False, f"cycles of at most {length_bound} states"
    found.sort(key=lambda c: (len(c.states), c.key()))
    return CycleEnumeration(found, complete, bound)


_END = object()


def _enumerate(
    aut: Automaton, node_mask: BoolArray | None, edge_mask: BoolArray | None, *,
    length_bound: int | None, budget: _Budget,
    rank: npt.NDArray[np.integer[Any]] | None = None,
    components: list[IntArray] | None = None, hops: _Hops | None = None,
    cap: int | None = None,
) -> Iterator[Cycle | None]:
    """Elementary cycles of the restricted graph; None once when the budget runs out.

    ``rank`` orders the roots of the bounded search (default: index order);
    ``components`` are the restricted graph's non-trivial SCCs and ``hops`` its
    :class:`_Hops` index, when the caller has them.  ``cap``: the caller takes at most
    this many cycles (a large bounded search then runs compiled, :mod:`des_auv._accel`,
    the same search in the same order).
    """
    n = aut.n_states
    nmask = np.ones(n, dtype=bool) if node_mask is None else node_mask
    emask = nmask[aut.src] & nmask[aut.dst]
    if edge_mask is not None:
        emask &= edge_mask
    nbrs = _Neighbours(aut, nmask, emask)
    if hops is None:
        hops = _Hops(aut, emask)
    comps = nontrivial_sccs(aut, emask) if components is None else components
    if length_bound is not None:
        order = np.arange(n) if rank is None else rank
        got = None if cap is None else _accel.bounded_cycles(
            aut.indptr, aut.dst, emask, comps, order, length_bound, budget.left, cap)
        if got is not None:  # compiled: the same cycles in the same order, the same visits
            found, budget.left, ran_out = got
            for states in found:
                yield hops.cycle(states)
            if ran_out:
                yield None
            return
        for comp_arr in comps:
            comp = set(comp_arr.tolist())
            roots = comp_arr[np.argsort(order[comp_arr], kind="stable")].tolist()
            for root in roots:
                for cyc in _bounded(root, nbrs, comp, order, length_bound, budget):
                    if cyc is None:
                        yield None
                        return
                    yield hops.cycle(cyc)
        return
    pending = [set(c.tolist()) for c in comps]
    while pending:
        comp = pending.pop()
        start = min(comp)
        for cyc in _johnson(start, nbrs, comp, budget):
            if cyc is None:
                yield None
                return
            yield hops.cycle(cyc)
        comp.discard(start)
        subs = _sub_sccs(comp, nbrs, budget)
        if subs is None:
            yield None
            return
        pending.extend(subs)


def _sub_sccs(nodes: set[int], nbrs: Callable[[int], list[int]],
              budget: _Budget) -> list[set[int]] | None:
    """Non-trivial SCCs of the subgraph induced by ``nodes`` (iterative Tarjan).

    The work is charged to ``budget``; None when it runs out.
    """
    if not budget.spend(len(nodes)):
        return None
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
                if not budget.spend():
                    return None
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

    @property
    def holds(self) -> bool:
        """No livelock: no reachable cycle avoids progress."""
        return not self.regions

    def __bool__(self) -> bool:
        return self.holds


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


def _shortest_cycle_through(aut: Automaton, v: int, emask: BoolArray,
                            graph: Callable[[], sp.csr_matrix] | None) -> list[int]:
    """States of a shortest cycle through ``v`` using only transitions in ``emask``.

    A path from v that leaves v's SCC cannot come back, so a search over the whole
    restricted graph stays correct.  Compiled where it applies; else small searches run
    in Python over the CSR rows, and ``graph`` (making the restricted CSR) switches to
    scipy's breadth-first search in C.
    """
    compiled = _accel.shortest_cycle(aut.indptr, aut.dst, emask, v)
    if compiled is not None:
        return compiled
    if graph is None:
        parent = {v: -1}
        frontier = [v]
        while frontier:
            nxt = []
            for u in frontier:
                lo, hi = int(aut.indptr[u]), int(aut.indptr[u + 1])
                for w in aut.dst[lo:hi][emask[lo:hi]].tolist():
                    if w == v:
                        seq = [u]
                        while seq[-1] != v:
                            seq.append(parent[seq[-1]])
                        seq.reverse()
                        return seq
                    if w not in parent:
                        parent[w] = u
                        nxt.append(w)
            frontier = nxt
        raise ValueError("no cycle through the state")
    dist, pred = csgraph.shortest_path(graph(), method="D", unweighted=True, indices=v,
                                       return_predecessors=True)
    # the transitions into v: one comparison over the targets (no reverse index, no
    # source array: a transition's source is the row the pointer puts it in)
    into = np.flatnonzero((aut.dst == v) & emask)
    us = (np.searchsorted(aut.indptr, into, side="right") - 1).astype(np.int64)
    us = us[np.isfinite(dist[us])]
    u = int(us[np.argmin(dist[us])])
    seq = [u]
    while seq[-1] != v:
        seq.append(int(pred[seq[-1]]))
    seq.reverse()
    return seq


AUTO_JOHNSON_LIMIT = 2000  # states in livelock regions up to which Johnson lists all cycles
AUTO_LENGTH_BOUND = 16  # beyond that, cycles of at most this many states are listed
# A region of more states than this gets its shortest witness cycle from scipy's BFS in C
# (building the restricted CSR once) instead of a Python BFS over the CSR rows.
C_SEARCH_ABOVE = 5000


def livelocks(
    aut: Automaton,
    progress: Progress | None = None,
    *,
    reachable_sccs: list[IntArray] | Callable[[], list[IntArray]] | None = None,
    max_cycles: int | None = DEFAULT_MAX_CYCLES,
    budget: int | None = DEFAULT_BUDGET,
    length_bound: int | None = None,
    exhaustive: bool = False,
) -> LivelockReport:
    """Reachable non-progress cycles (livelocks), each as a lasso with its attributes.

    ``progress=None`` uses what the automaton declares; if it declares nothing, visiting
    a marked state counts as progress, and the report counts the reachable cycles that
    were therefore not flagged.  Existence is exact; the listing is bounded by
    ``max_cycles``, ``budget`` and ``length_bound``.  Without a ``length_bound`` every
    elementary cycle is listed when the livelock regions hold at most
    :data:`AUTO_JOHNSON_LIMIT` states (or ``exhaustive``), else the cycles of at most
    :data:`AUTO_LENGTH_BOUND` states, nearest to the initial state first.
    ``reachable_sccs``: the non-trivial SCCs of the reachable part, when known (or a
    function that gives them, called only if they are needed).

    >>> import des_auv
    >>> G = des_auv.load_packaged("G")
    >>> rep = livelocks(G)
    >>> [G.events[e] for e in rep.livelocks[4].cycle.events]
    ['s12', 's24', 's41']
    """
    pstate, pevent, source = progress_masks(aut, progress)
    reach = reachable_mask(aut)
    nodes = reach & ~pstate
    emask = nodes[aut.src] & nodes[aut.dst] & ~pevent[aut.ev]
    regions = nontrivial_sccs(aut, emask, within=nodes)
    paths = shortest_paths(aut)
    rank = paths.rank
    region_states = sum(int(c.size) for c in regions)
    if length_bound is None and not exhaustive and region_states > AUTO_JOHNSON_LIMIT:
        length_bound = AUTO_LENGTH_BOUND

    def lasso(c: Cycle) -> Livelock:
        st = np.asarray(c.states)
        entry = int(st[np.argmin(rank[st])])
        rc = c.rotated_to(entry)
        return Livelock(
            prefix=tuple(paths.event_path(entry)),
            cycle=rc,
            through_marked=bool(aut.marked_mask[st].any()),
            uncontrollable=not bool(aut.controllable_mask[list(rc.events)].any()),
        )

    hops = _Hops(aut, emask)
    found: dict[tuple[int, ...], Livelock] = {}
    graphs: list[sp.csr_matrix] = []

    def graph() -> sp.csr_matrix:  # the restricted CSR, made once, when a search needs it
        if not graphs:
            graphs.append(_edge_graph(aut, emask))
        return graphs[0]

    witness_regions = regions if max_cycles is None else regions[:max_cycles]
    for comp in witness_regions:
        entry = int(comp[np.argmin(rank[comp])])
        big = comp.size > C_SEARCH_ABOVE
        cyc = hops.cycle(_shortest_cycle_through(aut, entry, emask, graph if big else None))
        found.setdefault(cyc.key(), lasso(cyc))
    enum = _collect(aut, nodes, emask, length_bound=length_bound, max_cycles=max_cycles,
                    budget=budget, rank=rank, components=regions, hops=hops)
    for c in enum.cycles:
        found.setdefault(c.key(), lasso(c))
    ordered = sorted(found.values(),
                     key=lambda lv: (len(lv.cycle.states), len(lv.prefix), lv.cycle.key()))
    complete = enum.complete and len(witness_regions) == len(regions)

    # Cycles that were not flagged because they make progress.
    excluded, excl_complete, excl_bound = 0, True, None
    if pstate.any() or pevent.any():
        full = _collect(aut, reach, None, length_bound=length_bound, max_cycles=max_cycles,
                        budget=budget, rank=rank,
                        components=reachable_sccs() if callable(reachable_sccs)
                        else reachable_sccs)
        excluded = sum(1 for c in full.cycles
                       if not (nodes[list(c.states)].all() and hops.has_cycle(c.states)))
        excl_complete, excl_bound = full.complete, full.bound
    return LivelockReport(
        livelocks=ordered,
        regions=regions,
        complete=complete,
        bound=enum.bound,
        progress_source=source,
        excluded_cycles=excluded,
        excluded_complete=excl_complete,
        excluded_bound=excl_bound,
    )


def condensation(aut: Automaton) -> Automaton:
    """The SCC condensation: one state ``C<i>`` per strongly connected component
    (labelled with its size and first state), one arrow per pair of components.

    >>> from des_auv import Automaton
    >>> a = Automaton(["p", "q", "r"], ["x"], [("p", "x", "q"), ("q", "x", "p")], "p")
    >>> condensation(a).states
    ('C0', 'C1')
    """
    comps = strongly_connected_components(aut)
    label = np.empty(aut.n_states, dtype=np.int64)
    for i, c in enumerate(comps):
        label[c] = i
    names = [f"C{i}" for i in range(len(comps))]
    labels = [f"{c.size} state(s): {aut.states[int(c[0])]}" + (" …" if c.size > 1 else "")
              for c in comps]
    # One arrow per pair of components, and (to stay deterministic) per source and event.
    pairs: set[tuple[int, int]] = set()
    by_event: dict[tuple[int, str], tuple[str, str, str]] = {}
    events: dict[str, Event] = {}
    for s, e, d in zip(aut.src.tolist(), aut.ev.tolist(), aut.dst.tolist(), strict=True):
        a, b = int(label[s]), int(label[d])
        ev = aut.event_objects[e]
        if a == b or (a, b) in pairs or (a, ev.name) in by_event:
            continue
        pairs.add((a, b))
        events.setdefault(ev.name, ev)
        by_event[(a, ev.name)] = (names[a], ev.name, names[b])
    marked = sorted({names[int(label[q])] for q in np.flatnonzero(aut.marked_mask).tolist()})
    inits = sorted({names[int(label[q])] for q in aut.initial_states.tolist()})
    return Automaton([State(n, lb) for n, lb in zip(names, labels, strict=True)],
                     list(events.values()), list(by_event.values()),
                     inits[0] if len(inits) == 1 else inits, marked,
                     name=f"{aut.name} (SCC condensation)", deterministic=len(inits) <= 1)
