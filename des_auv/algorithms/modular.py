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
   states on a tie; candidates are only pairs that share an event, kept in a heap, so a
   ring of 2,000 components costs thousands of pair scores, not millions) and go on,

and decide nonblocking of the last one (every reachable state reaches a marked state).
Components are small labelled transition systems with τ, kept here (never exported);
the answer is the monolithic one — the tests compare with ``parallel`` + trim and with
libFAUDES's ``IsNonblocking`` on a vector.

When the answer is "blocking", the counterexample is found without the product by
*trace expansion* (after Malik & Flordal's counterexample reconstruction for
compositional verification): every step keeps how it was made — which states each
abstraction merged, which pair each composed state is — and a string to a blocking state
of the last automaton is expanded back through them.  An abstract step of a class c to
c' by event e becomes a path τ* e τ* in the automaton before the abstraction from the
current state to any state of c' (each state of a class can make it: they are weakly
bisimilar, or mutually τ-reachable, or all unable to reach a marked state); a composed
step is split between its two parts; hidden events come back as themselves.  The result
is a string of the real product, checked against it in the tests.
"""

from __future__ import annotations

import heapq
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


# Each simplification returns the new LTS and where every old state went (-1: dropped).
Mapped = tuple[_LTS, np.ndarray]


def _identity(t: _LTS) -> Mapped:
    return t, np.arange(t.n, dtype=np.int64)


def _accessible(t: _LTS) -> Mapped:
    if t.n == 0:
        return _identity(t)
    g = restricted(t.src, t.dst, t.n)
    order = csgraph.breadth_first_order(g, 0, directed=True, return_predecessors=False)
    keep = np.zeros(t.n, dtype=bool)
    keep[order] = True
    if keep.all():
        return _identity(t)
    new = np.full(t.n, -1, dtype=np.int64)
    kept = np.flatnonzero(keep)
    new[kept] = np.arange(kept.size)
    e = keep[t.src]
    return _LTS(kept.size, new[t.src[e]], t.ev[e], new[t.dst[e]], t.marked[kept],
                t.alphabet, t.name), new


def _quotient(t: _LTS, block: np.ndarray, marked: np.ndarray, name: str) -> Mapped:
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
    key = key.reshape(-1, 3)
    return _LTS(uniq.size, key[:, 0], key[:, 1], key[:, 2], mk, t.alphabet, name), b


def _tau_loops(t: _LTS) -> Mapped:
    """Merge each strongly connected set of τ transitions into one state."""
    tau = t.ev == TAU
    if not tau.any():
        return _identity(t)
    g = restricted(t.src, t.dst, t.n, tau)
    ncomp, label = csgraph.connected_components(g, directed=True, connection="strong")
    if ncomp == t.n:
        return _identity(t)
    return _quotient(t, label, t.marked, t.name)


def _observation_equivalence(t: _LTS) -> Mapped:
    """The quotient by weak bisimulation, marking as an ω event (signature refinement on
    the saturated transitions =a=> = τ* a τ* and =ε=> = τ*)."""
    n = t.n
    if n <= 1:
        return _identity(t)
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
        return _identity(t)
    return _quotient(t, block, t.marked, t.name)


def _certain_conflicts(t: _LTS) -> Mapped:
    """States from which the component itself can never reach a marked state block the
    product wherever it reaches them, whatever the others do: one dead state stands for
    all of them (their own transitions dropped) — a conflict-preserving simplification
    (Malik, "Conflicts and certain conflicts", 2011)."""
    if t.n == 0:
        return _identity(t)
    back = restricted(t.src, t.dst, t.n, reverse=True)
    co = search_from(back, np.flatnonzero(t.marked).astype(np.int32), t.n)
    if co.all():
        return _identity(t)
    dead = ~co
    block = np.where(dead, t.n, np.arange(t.n))
    keep = ~dead[t.src]
    cut = _LTS(t.n, t.src[keep], t.ev[keep], t.dst[keep], t.marked, t.alphabet, t.name)
    return _quotient(cut, block, t.marked, t.name)


def _abstract(t: _LTS) -> Mapped:
    cls = np.arange(t.n, dtype=np.int64)
    for step in (_accessible, _certain_conflicts, _tau_loops, _observation_equivalence):
        t, m = step(t)
        cls = np.where(cls >= 0, m[np.maximum(cls, 0)], -1)
    return t, cls


def _compose(a: _LTS, b: _LTS) -> tuple[_LTS, np.ndarray]:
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
                f"({a.name}||{b.name})"), pairs


def _blocking_path(t: _LTS) -> list[tuple[int, int]] | None:
    """A shortest path (event, state) from the initial state to a reachable state that
    cannot reach a marked one; None when every reachable state can."""
    if t.n == 0:
        return None
    back = restricted(t.src, t.dst, t.n, reverse=True)
    co = search_from(back, np.flatnonzero(t.marked).astype(np.int32), t.n)
    if co.all():
        return None
    succ = t.succ_lists()
    parent: dict[int, tuple[int, int]] = {0: (-1, -1)}
    queue = [0]
    for q in queue:
        if not co[q]:
            path: list[tuple[int, int]] = []
            while q != 0:
                p, e = parent[q]
                path.append((e, q))
                q = p
            return path[::-1]
        for e, v in succ[q]:
            if v not in parent:
                parent[v] = (q, e)
                queue.append(v)
    return None


# --------------------------------------------------------------------------- provenance
# How each automaton of the run was made, for trace expansion.  A segment is what one
# step of an automaton becomes in the real product: the events before its own event,
# the event itself (None for τ), the events after.
Segment = tuple[list[int], int | None, list[int]]


def _flat(seg: Segment) -> list[int]:
    pre, e, post = seg
    return pre + ([e] if e is not None else []) + post


@dataclass
class _Leaf:
    lts: _LTS

    def expand(self, steps: list[tuple[int, int]]) -> list[Segment]:
        return [([], e, []) for e, _ in steps] + [([], None, [])]


@dataclass
class _Abstracted:
    child: _Node
    hidden: frozenset[int]
    lts: _LTS  # the abstraction of child.lts
    cls: np.ndarray  # child state -> state of lts (-1: dropped as unreachable)

    def expand(self, steps: list[tuple[int, int]]) -> list[Segment]:
        """Each abstract step (e, c') becomes τ* e τ* (τ*: hidden or silent events) in
        the child from the current state to a state of class c'."""
        before = self.child.lts
        succ = before.succ_lists()
        silent = self.hidden | {TAU}
        cls = self.cls
        q = 0
        child_steps: list[tuple[int, int]] = []
        spans: list[tuple[int, int, int | None]] = []  # child steps [a, b), visible one
        for e, target in steps:
            visible = e != TAU
            parent: dict[tuple[int, int], tuple[tuple[int, int], int]] = {}
            start = (q, 0)
            queue = [start]
            seen = {start}
            goal = None
            for node in queue:
                x, phase = node
                if (phase == 1 or not visible) and cls[x] == target and node != start:
                    goal = node
                    break
                for ev, y in succ[x]:
                    if ev in silent:
                        nxt = (y, phase)
                    elif visible and phase == 0 and ev == e:
                        nxt = (y, 1)
                    else:
                        continue
                    if nxt not in seen:
                        seen.add(nxt)
                        parent[nxt] = (node, ev)
                        queue.append(nxt)
            if goal is None:
                raise DesError("internal: trace expansion found no path in "
                               f"{before.name} for an abstract step")
            path: list[tuple[int, int]] = []
            node = goal
            vis_at: int | None = None
            while node != start:
                prev, ev = parent[node]
                path.append((ev, node[0]))
                node = prev
            path.reverse()
            a = len(child_steps)
            if visible:
                vis_at = a + next(k for k, (ev, _) in enumerate(path)
                                  if ev == e and ev not in silent)
            child_steps += path
            spans.append((a, len(child_steps), vis_at))
            q = goal[0]
        segs = self.child.expand(child_steps)
        out: list[Segment] = []
        for a, b, v in spans:
            if v is None:
                out.append(([x for k in range(a, b) for x in _flat(segs[k])], None, []))
            else:
                pre_v, ev_v, post_v = segs[v]
                out.append(([x for k in range(a, v) for x in _flat(segs[k])] + pre_v, ev_v,
                            post_v + [x for k in range(v + 1, b) for x in _flat(segs[k])]))
        out.append((_flat(segs[-1]), None, []))
        return out


@dataclass
class _Composed:
    left: _Node
    right: _Node
    lts: _LTS
    pairs: np.ndarray  # state -> (left state, right state)

    def expand(self, steps: list[tuple[int, int]]) -> list[Segment]:
        la, ra = self.left.lts.alphabet, self.right.lts.alphabet
        x, y = 0, 0
        ls: list[tuple[int, int]] = []
        rs: list[tuple[int, int]] = []
        parts: list[tuple[int | None, int | None]] = []
        for e, q in steps:
            nx, ny = (int(v) for v in self.pairs[q])
            use_l = (nx != x) if e == TAU else e in la
            use_r = (ny != y) if e == TAU else e in ra
            parts.append((len(ls) if use_l else None, len(rs) if use_r else None))
            if use_l:
                ls.append((e, nx))
            if use_r:
                rs.append((e, ny))
            x, y = nx, ny
        lseg, rseg = self.left.expand(ls), self.right.expand(rs)
        out: list[Segment] = []
        for (e, _), (i, j) in zip(steps, parts, strict=True):
            segs = ([lseg[i]] if i is not None else []) + ([rseg[j]] if j is not None else [])
            if e == TAU:  # one part moved silently: all of it comes before the next step
                out.append(([v for g in segs for v in _flat(g)], None, []))
            else:  # the shared event once, each part's own events around it
                out.append(([v for g in segs for v in g[0]], e,
                            [v for g in segs for v in g[2]]))
        out.append((_flat(lseg[-1]) + _flat(rseg[-1]), None, []))
        return out


_Node = _Leaf | _Abstracted | _Composed


def modular_nonblocking(automata: Sequence[Automaton], *, witness: bool = True
                        ) -> ModularVerdict:
    """Is G1 ‖ … ‖ Gn nonblocking?  Decided compositionally (module docstring); when it
    is not, ``witness`` is a string of the product to a blocking state."""
    if not automata:
        raise DesError("modular nonblocking needs at least one automaton")
    names: list[str] = []
    for a in automata:
        for e in a.events:
            if e not in names:
                names.append(e)
    gindex = {e: i for i, e in enumerate(names)}
    leaves = [_from_automaton(a, gindex) for a in automata]
    verdict = ModularVerdict(True)
    if any(c.n == 0 for c in leaves):
        verdict.notes.append("a component has no initial state: the product is empty")
        return verdict
    largest = max(c.n for c in leaves)
    users: dict[int, set[int]] = {}
    for k, c in enumerate(leaves):
        for ev in c.alphabet:
            users.setdefault(ev, set()).add(k)

    def simplify(k: int, node: _Node) -> _Node:
        c = node.lts
        local = frozenset(e for e in c.alphabet if users.get(e) == {k})
        before = c.n
        abstract, cls = _abstract(_hide(c, set(local)))
        if abstract.n == before and not local:
            return node
        verdict.steps.append(f"{c.name}: {len(local)} local event(s) hidden, "
                             f"{before} → {abstract.n} states")
        return _Abstracted(node, local, abstract, cls)

    alive: dict[int, _Node] = {k: simplify(k, _Leaf(c)) for k, c in enumerate(leaves)}
    heap: list[tuple[float, int, int, int]] = []

    def push_pairs(k: int) -> None:
        mine = alive[k].lts.alphabet
        for other in {o for e in mine for o in users.get(e, ()) if o != k and o in alive}:
            theirs = alive[other].lts.alphabet
            share = len(mine & theirs) / (len(mine | theirs) or 1)
            i, j = min(k, other), max(k, other)
            heapq.heappush(heap, (-share, alive[i].lts.n * alive[j].lts.n, i, j))

    for k in list(alive):
        push_pairs(k)
    fresh = len(leaves)
    while len(alive) > 1:
        pair = None
        while heap:
            _, _, i, j = heapq.heappop(heap)
            if i in alive and j in alive:
                pair = (i, j)
                break
        if pair is None:  # nothing shares an event: compose the two smallest
            i, j = sorted(alive, key=lambda k: (alive[k].lts.n, k))[:2]
            pair = (i, j)
        i, j = pair
        lts, pairs = _compose(alive[i].lts, alive[j].lts)
        largest = max(largest, lts.n)
        node = _Composed(alive.pop(i), alive.pop(j), lts, pairs)
        k = fresh
        fresh += 1
        for ev in lts.alphabet:
            u = users[ev]
            u.discard(i)
            u.discard(j)
            u.add(k)
        alive[k] = simplify(k, node)
        push_pairs(k)
    (root,) = alive.values()
    verdict.largest = largest
    path = _blocking_path(root.lts)
    verdict.holds = path is None
    if path is not None and witness:
        verdict.witness = tuple(names[e] for seg in root.expand(path) for e in _flat(seg))
    return verdict


def is_nonblocking_modular(automata: Sequence[Automaton]) -> bool:
    return modular_nonblocking(automata, witness=False).holds
