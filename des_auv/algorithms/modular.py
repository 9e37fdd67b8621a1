"""Nonblocking of a composition G1 ‖ … ‖ Gn without building the whole product.

Compositional verification after Flordal & Malik, "Compositional verification in
supervisory control", SIAM J. Control Optim. 48(3), 2009: the product is nonblocking
exactly when a *conflict-equivalent* abstraction of it is.  Repeatedly

1. hide (relabel τ) the events that only one component uses — nothing else can
   synchronise on them;
2. abstract each component: the states from which it can never reach a marked state
   become one dead state (certain conflicts), cycles of τ collapse (τ-loop removal), and
   the rest is reduced by observation equivalence (weak bisimulation, Milner 1989) with
   the marking as an event ω looped on marked states, so that equivalent states agree on
   reaching a marked state silently — a congruence for ‖ that preserves conflicts;
3. compose the two components that share the largest part of their alphabets (fewest
   states on a tie) and go on,

and decide nonblocking of the last one (every reachable state reaches a marked state).
Components are small labelled transition systems with τ, kept here (never exported);
the answer is the monolithic one — the tests compare with ``parallel`` + trim and with
libFAUDES's ``IsNonblocking`` on a vector.  When the answer is "blocking", a witness
string is searched for monolithically if the product is not too large.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.sparse import csgraph

from ..automaton import Automaton, require_deterministic
from ..errors import DesError
from ._graph import restricted, search_from

__all__ = ["ModularVerdict", "modular_nonblocking", "is_nonblocking_modular"]

TAU = -1
OMEGA = -2
WITNESS_LIMIT = 2_000_000  # product states up to which a blocking witness is searched


@dataclass
class _LTS:
    """States 0..n-1, initial 0; transitions (src, event, dst), event TAU for silent;
    events are global indices."""

    n: int
    src: np.ndarray
    ev: np.ndarray
    dst: np.ndarray
    marked: np.ndarray
    alphabet: frozenset[int]
    name: str

    def succ_lists(self) -> list[list[tuple[int, int]]]:
        out: list[list[tuple[int, int]]] = [[] for _ in range(self.n)]
        for s, e, d in zip(self.src.tolist(), self.ev.tolist(), self.dst.tolist(),
                           strict=True):
            out[s].append((e, d))
        return out


@dataclass
class ModularVerdict:
    holds: bool
    steps: list[str] = field(default_factory=list)  # what was composed and abstracted
    largest: int = 0  # the most states any intermediate composition had
    witness: tuple[str, ...] | None = None  # a string to a blocking state, when found
    notes: list[str] = field(default_factory=list)

    def __bool__(self) -> bool:
        return self.holds

    def to_json(self) -> dict[str, object]:
        return {"holds": self.holds, "largest_intermediate": self.largest,
                "steps": self.steps,
                "witness": list(self.witness) if self.witness is not None else None,
                "notes": self.notes}


def _from_automaton(a: Automaton, gindex: dict[str, int]) -> _LTS:
    require_deterministic(a, "check nonblocking")
    if a.initial_index < 0:
        return _LTS(0, *(np.zeros(0, np.int64),) * 3, np.zeros(0, bool),
                    frozenset(gindex[e] for e in a.events), a.name)
    glob = np.array([gindex[e] for e in a.events], dtype=np.int64)
    # renumber so that the initial state is 0
    order = np.arange(a.n_states)
    i0 = a.initial_index
    order[[0, i0]] = order[[i0, 0]]
    inv = np.empty_like(order)
    inv[order] = np.arange(a.n_states)
    return _LTS(a.n_states, inv[a.src], glob[a.ev.astype(np.int64)], inv[a.dst],
                a.marked_mask[order].copy(), frozenset(glob.tolist()), a.name)


def _hide(t: _LTS, events: set[int]) -> _LTS:
    if not events:
        return t
    ev = t.ev.copy()
    ev[np.isin(ev, list(events))] = TAU
    return _LTS(t.n, t.src, ev, t.dst, t.marked, t.alphabet - events, t.name)


def _accessible(t: _LTS) -> _LTS:
    if t.n == 0:
        return t
    g = restricted(t.src, t.dst, t.n)
    order = csgraph.breadth_first_order(g, 0, directed=True, return_predecessors=False)
    keep = np.zeros(t.n, dtype=bool)
    keep[order] = True
    if keep.all():
        return t
    new = np.full(t.n, -1, dtype=np.int64)
    kept = np.flatnonzero(keep)
    new[kept] = np.arange(kept.size)
    e = keep[t.src]
    return _LTS(kept.size, new[t.src[e]], t.ev[e], new[t.dst[e]], t.marked[kept],
                t.alphabet, t.name)


def _quotient(t: _LTS, block: np.ndarray, marked: np.ndarray, name: str) -> _LTS:
    """Merge states by ``block`` (block[0] may be any number: renumbered so the initial
    state's block is 0); τ self-loops and duplicate transitions go."""
    uniq, inv = np.unique(block, return_inverse=True)
    first = inv[0]
    perm = np.arange(uniq.size)
    perm[[0, first]] = perm[[first, 0]]
    b = perm[inv]
    s, d, e = b[t.src], b[t.dst], t.ev
    keep = ~((e == TAU) & (s == d))
    key = np.unique(np.stack([s[keep], e[keep], d[keep]], axis=1), axis=0)
    mk = np.zeros(uniq.size, dtype=bool)
    np.logical_or.at(mk, b, marked)
    return _LTS(uniq.size, key[:, 0], key[:, 1], key[:, 2], mk, t.alphabet, name)


def _tau_loops(t: _LTS) -> _LTS:
    """Merge each strongly connected set of τ transitions into one state."""
    tau = t.ev == TAU
    if not tau.any():
        return t
    g = restricted(t.src, t.dst, t.n, tau)
    ncomp, label = csgraph.connected_components(g, directed=True, connection="strong")
    if ncomp == t.n:
        return t
    return _quotient(t, label, t.marked, t.name)


def _observation_equivalence(t: _LTS) -> _LTS:
    """The quotient by weak bisimulation, marking as an ω event (signature refinement on
    the saturated transitions =a=> = τ* a τ* and =ε=> = τ*)."""
    n = t.n
    if n <= 1:
        return t
    succ = t.succ_lists()
    # τ-closures
    closure: list[list[int]] = []
    for q in range(n):
        seen = {q}
        stack = [q]
        while stack:
            u = stack.pop()
            for e, v in succ[u]:
                if e == TAU and v not in seen:
                    seen.add(v)
                    stack.append(v)
        closure.append(sorted(seen))
    # saturated moves: (event, target) with event TAU standing for ε, OMEGA for marking
    weak: list[list[tuple[int, int]]] = []
    for q in range(n):
        moves: set[tuple[int, int]] = set()
        for u in closure[q]:
            moves.add((TAU, u))
            if t.marked[u]:
                moves.add((OMEGA, u))
            for e, v in succ[u]:
                if e != TAU:
                    for w in closure[v]:
                        moves.add((e, w))
        weak.append(list(moves))
    block = np.zeros(n, dtype=np.int64)
    count = 1
    while True:
        sigs: dict[frozenset[tuple[int, int]], int] = {}
        new = np.empty(n, dtype=np.int64)
        for q in range(n):
            sig = frozenset((e, int(block[w])) for e, w in weak[q])
            key = (int(block[q]), sig)
            new[q] = sigs.setdefault(key, len(sigs))  # type: ignore[arg-type]
        if len(sigs) == count:
            break
        block, count = new, len(sigs)
    if count == n:
        return t
    return _quotient(t, block, t.marked, t.name)


def _certain_conflicts(t: _LTS) -> _LTS:
    """States from which the component itself can never reach a marked state block the
    product wherever it reaches them, whatever the others do: one dead state stands for
    all of them (their own transitions dropped) — a conflict-preserving simplification
    (Malik, "Conflicts and certain conflicts", 2011)."""
    if t.n == 0:
        return t
    back = restricted(t.src, t.dst, t.n, reverse=True)
    co = search_from(back, np.flatnonzero(t.marked).astype(np.int32), t.n)
    if co.all():
        return t
    dead = ~co
    block = np.where(dead, t.n, np.arange(t.n))
    keep = ~dead[t.src]
    cut = _LTS(t.n, t.src[keep], t.ev[keep], t.dst[keep], t.marked, t.alphabet, t.name)
    return _quotient(cut, block, t.marked, t.name)


def _abstract(t: _LTS) -> _LTS:
    return _observation_equivalence(_tau_loops(_certain_conflicts(_accessible(t))))


def _compose(a: _LTS, b: _LTS) -> _LTS:
    shared = a.alphabet & b.alphabet
    sa, sb = a.succ_lists(), b.succ_lists()
    index = {(0, 0): 0}
    order = [(0, 0)]
    src: list[int] = []
    ev: list[int] = []
    dst: list[int] = []
    i = 0
    while i < len(order):
        x, y = order[i]
        moves: list[tuple[int, tuple[int, int]]] = []
        by_b: dict[int, list[int]] = {}
        for e, v in sb[y]:
            if e in shared:
                by_b.setdefault(e, []).append(v)
            else:
                moves.append((e, (x, v)))
        for e, u in sa[x]:
            if e in shared:
                for v in by_b.get(e, ()):
                    moves.append((e, (u, v)))
            else:
                moves.append((e, (u, y)))
        for e, q in moves:
            j = index.get(q)
            if j is None:
                j = index[q] = len(order)
                order.append(q)
            src.append(i)
            ev.append(e)
            dst.append(j)
        i += 1
    pairs = np.array(order, dtype=np.int64).reshape(len(order), 2)
    marked = a.marked[pairs[:, 0]] & b.marked[pairs[:, 1]]
    return _LTS(len(order), np.array(src, np.int64), np.array(ev, np.int64),
                np.array(dst, np.int64), marked, a.alphabet | b.alphabet,
                f"({a.name}||{b.name})")


def _nonblocking(t: _LTS) -> bool:
    if t.n == 0:
        return True
    g = restricted(t.src, t.dst, t.n)
    reach = np.zeros(t.n, dtype=bool)
    reach[csgraph.breadth_first_order(g, 0, directed=True, return_predecessors=False)] = True
    back = restricted(t.src, t.dst, t.n, reverse=True)
    co = search_from(back, np.flatnonzero(t.marked).astype(np.int32), t.n)
    return bool((co | ~reach).all())


def modular_nonblocking(automata: Sequence[Automaton], *, witness: bool = True
                        ) -> ModularVerdict:
    """Is G1 ‖ … ‖ Gn nonblocking?  Decided compositionally (module docstring)."""
    if not automata:
        raise DesError("modular nonblocking needs at least one automaton")
    names: list[str] = []
    for a in automata:
        for e in a.events:
            if e not in names:
                names.append(e)
    gindex = {e: i for i, e in enumerate(names)}
    comps = [_from_automaton(a, gindex) for a in automata]
    verdict = ModularVerdict(True)
    if any(c.n == 0 for c in comps):
        verdict.notes.append("a component has no initial state: the product is empty")
        return verdict
    largest = max(c.n for c in comps)

    def users(e: int) -> int:
        return sum(e in c.alphabet for c in comps)

    def simplify(c: _LTS) -> _LTS:
        local = {e for e in c.alphabet if users(e) == 1}
        before = c.n
        c = _abstract(_hide(c, local))
        if c.n < before or local:
            verdict.steps.append(f"{c.name}: {len(local)} local event(s) hidden, "
                                 f"{before} → {c.n} states")
        return c

    comps = [simplify(c) for c in comps]
    for k in range(len(comps)):
        comps[k] = simplify(comps[k])
    while len(comps) > 1:
        best: tuple[float, int, int, int] | None = None
        for i in range(len(comps)):
            for j in range(i + 1, len(comps)):
                x, y = comps[i], comps[j]
                union = len(x.alphabet | y.alphabet) or 1
                share = len(x.alphabet & y.alphabet) / union
                key = (-share, x.n * y.n, i, j)
                if best is None or key < best:
                    best = key
        assert best is not None
        _, _, i, j = best
        merged = _compose(comps[i], comps[j])
        largest = max(largest, merged.n)
        comps = [c for k, c in enumerate(comps) if k not in (i, j)]
        comps.append(merged)
        comps[-1] = simplify(merged)
    verdict.largest = largest
    verdict.holds = _nonblocking(comps[0])
    if not verdict.holds and witness:
        verdict.witness, note = _witness(automata)
        if note:
            verdict.notes.append(note)
    return verdict


def _witness(automata: Sequence[Automaton]) -> tuple[tuple[str, ...] | None, str]:
    from .compose import _merge_alphabets, build_composition, explore
    from .reach import blocking_states

    events = _merge_alphabets(automata)
    try:
        ex = explore(list(automata), events)
    except DesError:
        ex = None
    if ex is None or ex.n_states > WITNESS_LIMIT:
        return None, ("no witness string: the product is too large to search for one "
                      f"(more than {WITNESS_LIMIT:,} states)")
    h = build_composition(list(automata), ex, "product", events)
    _, found = blocking_states(h, 1)
    return (tuple(found[0].path) if found else None), ""


def is_nonblocking_modular(automata: Sequence[Automaton]) -> bool:
    return modular_nonblocking(automata, witness=False).holds
