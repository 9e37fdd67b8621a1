"""Language operations: inclusion and equality with counterexamples, natural projection
with determinisation, and minimisation.

* Inclusion Lm(A) ⊆ Lm(B) (or of the generated, prefix-closed languages): a
  breadth-first search of A × B̄, where B̄ is B completed with a dead state; the first
  product state that refutes inclusion gives a shortest counterexample string.
* Natural projection P: Σ* → Σo* (Cassandras & Lafortune §2.5.2 and §3.3): ε-closure over
  the erased events and the subset construction.
* Minimisation: Hopcroft, "An n log n algorithm for minimizing states in a finite
  automaton" (1971), on the accessible part completed with a dead state; the initial
  partition separates marked, unmarked and dead, so both the marked and the generated
  language are preserved (as libFAUDES's StateMin does).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..automaton import Automaton, require_deterministic
from ..errors import DesError
from .reach import accessible

__all__ = ["Inclusion", "language_included", "language_equal", "project", "minimize",
           "determinize"]


@dataclass(frozen=True)
class Inclusion:
    """Whether one language is included in another; if not, a shortest string of the
    first that the second lacks."""

    holds: bool
    counterexample: tuple[str, ...] | None = None

    def __bool__(self) -> bool:
        return self.holds


def _completed_table(b: Automaton, events: list[str]) -> tuple[np.ndarray, int]:
    """Dense (n_B + 1, |events|) table of B with a dead state n_B for what B lacks."""
    dead = b.n_states
    table = np.full((b.n_states + 1, len(events)), dead, dtype=np.int64)
    col = {e: i for i, e in enumerate(events)}
    # B's events that A lacks never occur in A's strings: their column is -1, dropped.
    bcols = np.array([col.get(e, -1) for e in b.events] or [-1], dtype=np.int64)
    c = bcols[b.ev]
    use = c >= 0
    table[b.src[use], c[use]] = b.dst[use]
    return table, dead


def language_included(a: Automaton, b: Automaton, *, marked: bool = True) -> Inclusion:
    """Lm(a) ⊆ Lm(b) (``marked=False``: L(a) ⊆ L(b)), with a shortest counterexample.

    >>> from des_auv import Automaton
    >>> one = Automaton(["p", "q"], ["x"], [("p", "x", "q")], "p", ["q"])
    >>> two = Automaton(["p", "q", "r"], ["x"], [("p", "x", "q"), ("q", "x", "r")], "p",
    ...                 ["q", "r"])
    >>> language_included(one, two).holds, language_included(two, one).counterexample
    (True, ('x', 'x'))
    """
    require_deterministic(a, "compare languages")
    require_deterministic(b, "compare languages")
    events = list(a.events)
    table, dead = _completed_table(b, events)
    bmarked = np.concatenate((b.marked_mask, [False]))
    if a.initial_index < 0:
        return Inclusion(True)  # the empty language is in every language
    start = (a.initial_index, b.initial_index if b.initial_index >= 0 else dead)
    parent: dict[tuple[int, int], tuple[tuple[int, int], int] | None] = {start: None}
    queue = deque([start])

    def refutes(p: tuple[int, int]) -> bool:
        qa, qb = p
        if not marked:
            return qb == dead
        return bool(a.marked_mask[qa]) and not bool(bmarked[qb])

    while queue:
        p = queue.popleft()
        if refutes(p):
            string: list[str] = []
            cur: tuple[int, int] | None = p
            while parent[cur] is not None:  # type: ignore[index]
                prev, e = parent[cur]  # type: ignore[index,misc]
                string.append(events[e])
                cur = prev
            return Inclusion(False, tuple(reversed(string)))
        qa, qb = p
        for e, qa2 in a.successors(qa):
            q = (qa2, int(table[qb, e]))
            if q not in parent:
                parent[q] = (p, e)
                queue.append(q)
    return Inclusion(True)


def language_equal(a: Automaton, b: Automaton, *, marked: bool = True) -> Inclusion:
    """Equality of the marked (or generated) languages; the counterexample is a shortest
    string in one language and not the other."""
    ab = language_included(a, b, marked=marked)
    ba = language_included(b, a, marked=marked)
    if ab and ba:
        return Inclusion(True)
    options = [x.counterexample for x in (ab, ba) if not x and x.counterexample is not None]
    return Inclusion(False, min(options, key=len))


def project(aut: Automaton, keep: Iterable[str], name: str | None = None) -> Automaton:
    """Natural projection onto the events ``keep``, determinised (subset construction).

    States of the result are sets of states of ``aut`` (named ``{q1,q3}``); a set is
    marked when one of its states is.

    >>> from des_auv import Automaton
    >>> a = Automaton(["p", "q", "r"], ["u", "x"], [("p", "u", "q"), ("q", "x", "r")],
    ...               "p", ["r"])
    >>> pa = project(a, ["x"])
    >>> pa.states, pa.events, sorted(pa.marked)
    (('{p,q}', '{r}'), ('x',), ['{r}'])
    """
    keep_set = set(keep)
    unknown = keep_set - set(aut.events)
    if unknown:
        raise DesError(f"project: {sorted(unknown)} are not events of {aut.name}")
    kept_idx = [i for i, e in enumerate(aut.events) if e in keep_set]
    events = [aut.event_objects[j] for j in kept_idx]
    if aut.initial_states.size == 0:
        return Automaton.empty(events, name or f"P({aut.name})")
    order, src, ev, dst, marked = subset_construction(aut, keep_set)
    names = ["{" + ",".join(aut.states[q] for q in sorted(s)) + "}" for s in order]
    return Automaton.trusted(names, events, src, ev, dst, 0, marked,
                             name=name or f"P({aut.name})")


def subset_construction(aut: Automaton, keep: set[str]
                        ) -> tuple[list[frozenset[int]], list[int], list[int], list[int],
                                   npt.NDArray[np.bool_]]:
    """The reachable subsets of the projection onto ``keep`` (ε-closures over the other
    events), their transitions (events numbered among the kept ones) and marking.

    Each state's ε-closure is computed once; a subset's successor on an event is the
    union of the closures of its members' targets."""
    n = aut.n_states
    erased = np.array([e not in keep for e in aut.events], dtype=bool)
    new_event = np.cumsum(~erased) - 1
    ev_all = aut.ev.astype(np.int64)
    er = erased[ev_all]
    indptr = aut.indptr.tolist()
    dst_all = aut.dst.tolist()
    er_l = er.tolist()
    ev_l = ev_all.tolist()
    silent: list[list[int]] = [[] for _ in range(n)]
    moves_of: list[list[tuple[int, int]]] = [[] for _ in range(n)]
    for q in range(n):
        for k in range(indptr[q], indptr[q + 1]):
            if er_l[k]:
                silent[q].append(dst_all[k])
            else:
                moves_of[q].append((ev_l[k], dst_all[k]))
    clo: list[frozenset[int] | None] = [None] * n

    def closure_of(q: int) -> frozenset[int]:
        c = clo[q]
        if c is None:
            seen = {q}
            stack = [q]
            while stack:
                u = stack.pop()
                for d in silent[u]:
                    if d not in seen:
                        seen.add(d)
                        stack.append(d)
            c = clo[q] = frozenset(seen)
        return c

    start = frozenset().union(*(closure_of(q) for q in aut.initial_states.tolist()))
    index = {start: 0}
    order = [start]
    src: list[int] = []
    ev: list[int] = []
    dst: list[int] = []
    mk = aut.marked_mask
    i = 0
    while i < len(order):
        moves: dict[int, set[int]] = {}
        for q in order[i]:
            for e, d in moves_of[q]:
                moves.setdefault(e, set()).add(d)
        for e in sorted(moves):
            targets = moves[e]
            nxt = frozenset().union(*(closure_of(d) for d in targets))
            j = index.get(nxt)
            if j is None:
                j = index[nxt] = len(order)
                order.append(nxt)
            src.append(i)
            ev.append(int(new_event[e]))
            dst.append(j)
        i += 1
    marked = np.array([bool(mk[list(s)].any()) for s in order], dtype=bool)
    return order, src, ev, dst, marked


def determinize(aut: Automaton, name: str | None = None) -> Automaton:
    """A deterministic automaton with the same generated and marked languages (the
    subset construction from all initial states; a set is marked when one of its states
    is) — the projection onto every event.

    >>> from des_auv import Automaton
    >>> n = Automaton(["p", "q", "r"], ["a"], [("p", "a", "q"), ("p", "a", "r")], "p",
    ...               ["r"], deterministic=False)
    >>> d = determinize(n)
    >>> d.deterministic, d.states, sorted(d.marked)
    (True, ('{p}', '{q,r}'), ['{q,r}'])
    """
    return project(aut, aut.events, name=name or aut.name)


def minimize(aut: Automaton, name: str | None = None) -> Automaton:
    """The minimal deterministic automaton with the same marked and generated languages.

    Each state of the result is named after the first state of its class.

    >>> from des_auv import Automaton
    >>> a = Automaton(["p", "q", "r"], ["x"], [("p", "x", "q"), ("q", "x", "r"),
    ...               ("r", "x", "q")], "p", ["q", "r"])
    >>> minimize(a).states
    ('p', 'q')
    """
    require_deterministic(aut, "minimise")
    a = accessible(aut)
    if a.initial_index < 0:
        return Automaton.empty(a.event_objects, name or a.name)
    n, k = a.n_states, a.n_events
    dead = n
    table = np.full((n + 1, max(k, 1)), dead, dtype=np.int64)
    if a.n_transitions:
        table[a.src, a.ev] = a.dst
    marked = np.concatenate((a.marked_mask, [False]))
    start = np.where(marked, 0, 1)
    start[dead] = 2
    labels = _moore(table, start, MOORE_ROUNDS)
    block_of = _hopcroft(table, start) if labels is None else labels
    return _quotient(a, table, block_of, marked, name)


MOORE_ROUNDS = 64  # rounds of signature refinement before Hopcroft takes over


def _relabel(key: npt.NDArray[np.int64]) -> tuple[npt.NDArray[np.int64], int]:
    uniq, inv = np.unique(key, return_inverse=True)
    return inv.astype(np.int64).reshape(-1), int(uniq.size)


def _moore(table: npt.NDArray[np.int64], start: npt.NDArray[np.int64], rounds: int
           ) -> npt.NDArray[np.int64] | None:
    """Moore's partition refinement, vectorised: each round a state's block becomes the
    class of (its block, the blocks of its successors on every event), until the count
    of blocks stops growing — the coarsest partition compatible with the transitions
    (Moore 1956; Hopcroft & Ullman 1979, §3.4).  Each round is k sorts of n keys;
    None after ``rounds`` rounds (a long chain: Hopcroft's O(k n log n) is then the
    right tool, and starts from scratch)."""
    lab, count = _relabel(start)
    for _ in range(rounds):
        new = lab
        nb = count
        for e in range(table.shape[1]):
            new, nb = _relabel(new * (count + 1) + lab[table[:, e]])
        if nb == count:
            return lab
        lab, count = new, nb
    return None


def _hopcroft(table: npt.NDArray[np.int64], start: npt.NDArray[np.int64]
              ) -> npt.NDArray[np.int64]:
    """Hopcroft's algorithm (1971) over preimage lists: the smaller half of each split
    goes back on the work list."""
    n1, k = table.shape
    # Preimages per event: pre[e][t] = sources with δ(s, e) = t (dead included).
    pre: list[dict[int, list[int]]] = []
    for e in range(k):
        d: dict[int, list[int]] = {}
        for s_, t in enumerate(table[:, e].tolist()):
            d.setdefault(t, []).append(s_)
        pre.append(d)
    block_of = np.empty(n1, dtype=np.int64)
    initial = [set(np.flatnonzero(start == b).tolist()) for b in range(3)]
    blocks: list[set[int]] = [b for b in initial if b]
    for i, members in enumerate(blocks):
        for q in members:
            block_of[q] = i
    work = set(range(len(blocks)))
    while work:
        splitter = blocks[work.pop()]
        for e in range(k):
            x: set[int] = set()
            for t in splitter:
                x.update(pre[e].get(t, ()))
            touched: dict[int, set[int]] = {}
            for q in x:
                touched.setdefault(int(block_of[q]), set()).add(q)
            for bi, inter in touched.items():
                y = blocks[bi]
                if len(inter) == len(y):
                    continue
                rest = y - inter
                blocks[bi] = inter
                nb = len(blocks)
                blocks.append(rest)
                for q in rest:
                    block_of[q] = nb
                if bi in work:
                    work.add(nb)
                else:
                    work.add(bi if len(inter) <= len(rest) else nb)
    return block_of


def _quotient(a: Automaton, table: npt.NDArray[np.int64], block_of: npt.NDArray[np.int64],
              marked: npt.NDArray[np.bool_], name: str | None) -> Automaton:
    """The automaton of the classes: each named after its first state, in the order of
    those states; the dead state's class dropped."""
    n, k = a.n_states, a.n_events
    dead = n
    dead_block = int(block_of[dead])
    # the first state of each class, in state order (np.unique's first occurrences)
    blocks, first = np.unique(block_of[:n], return_index=True)
    keep = blocks != dead_block
    blocks, reps = blocks[keep], first[keep]
    order = np.argsort(reps, kind="stable")  # keep the original order of first states
    blocks, reps = blocks[order], reps[order]
    new = np.full(int(block_of.max()) + 1, -1, dtype=np.int64)
    new[blocks] = np.arange(blocks.size)
    tgt = new[block_of[table[reps, :k]]] if k else np.empty((reps.size, 0), np.int64)
    has = tgt >= 0  # row-major: sorted by (class, event)
    src = np.repeat(np.arange(reps.size, dtype=np.int64), has.sum(axis=1))
    ev = np.broadcast_to(np.arange(k, dtype=np.int64), tgt.shape)[has]
    names = [a.states[int(r)] for r in reps.tolist()]
    return Automaton.trusted(names, list(a.event_objects), src, ev, tgt[has],
                             int(new[block_of[a.initial_index]]), marked[reps],
                             name=name or a.name)

