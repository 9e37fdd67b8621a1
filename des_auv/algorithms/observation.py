"""Partial observation: the observer, normality, the supremal normal sublanguage, supcon
under partial observation, and observability with a witness pair.

* Observer: natural projection onto the observable events and the subset construction
  (Cassandras & Lafortune, *Introduction to Discrete Event Systems*, 2nd ed., §2.5.2).
* Normality (Lin & Wonham, "On observability of discrete-event systems", Inf. Sci. 44,
  1988): K is normal with respect to L and P when P⁻¹(P(K)) ∩ L = K.  The supremal
  normal sublanguage is computed with the closed form of Brandt, Garg, Kumar, Lin,
  Marcus & Wonham, "Formulas for calculating supremal controllable and normal
  sublanguages", Systems & Control Letters 15, 1990: sup N(K) = K − P⁻¹(P(L − K̄))Σ*.
* supcon under partial observation: the largest controllable and normal sublanguage,
  the fixpoint of supcon and supnorm (Cho & Marcus, "On supremal languages of classes of
  sublanguages that arise in supervisor synthesis problems with partial observation",
  Math. Control Signals Systems 2, 1989), as libFAUDES's ``SupConNorm``.
* Observability (Lin & Wonham 1988): two strings of K̄ that look alike must agree on
  every controllable event the plant allows after both (and on marking); the check
  explores pairs of states of K reached by strings with the same projection and, when
  it fails, returns the two strings and the event.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from ..automaton import Automaton, Event, require_deterministic
from ..errors import DesError
from .compose import parallel, product, selfloop
from .control import align_spec, supcon
from .language import language_included, minimize, project, subset_construction
from .reach import accessible, trim

__all__ = ["observer", "observable_events", "is_normal", "normality", "Normality", "supnorm",
           "supcon_normal", "Observability", "observability", "is_observable",
           "complement", "prefix_closure", "generated", "difference"]


def observable_events(aut: Automaton, observable: Iterable[str] | None = None) -> list[str]:
    """The observable events: ``observable`` when given (each must be an event of
    ``aut``), else the events whose ``observable`` attribute is set."""
    if observable is None:
        return [e.name for e in aut.event_objects if e.observable]
    chosen = list(dict.fromkeys(observable))
    unknown = [e for e in chosen if e not in aut.events]
    if unknown:
        raise DesError(f"{unknown[0]!r} is not an event of {aut.name}")
    return [e for e in aut.events if e in set(chosen)]


def observer(aut: Automaton, observable: Iterable[str] | None = None,
             name: str | None = None) -> Automaton:
    """The deterministic observer: each state is the set of states ``aut`` may be in
    after a string of observations (named ``{q1,q3}``; marked when one of them is)."""
    return project(aut, observable_events(aut, observable), name=name or f"Obs({aut.name})")


# ----------------------------------------------------------------- language algebra
def complement(aut: Automaton, events: Iterable[Event | str] | None = None) -> Automaton:
    """Σ* − Lm(aut) over ``aut``'s alphabet (plus ``events``): completed with a dead
    state, marking flipped."""
    require_deterministic(aut, "complement")
    a = aut
    if events is not None:
        extra = [e for e in events if (e.name if isinstance(e, Event) else e) not in a.events]
        if extra:
            a = Automaton(a.states, [*a.event_objects, *[e if isinstance(e, Event) else Event(e)
                                                        for e in extra]],
                          a.transitions, a.initial, a.marked, name=a.name)
    n, k = a.n_states, a.n_events
    table = np.full((n + 1, k), n, dtype=np.int64)
    table[a.src, a.ev.astype(np.int64)] = a.dst
    src = np.repeat(np.arange(n + 1), k)
    ev = np.tile(np.arange(k), n + 1)
    marked = np.concatenate([~a.marked_mask, [True]])
    init = a.initial_index if a.initial_index >= 0 else n
    names = [*a.states, "⊥"]
    while "⊥" in a.states and names[-1] in a.states:
        names[-1] += "'"
    return Automaton.trusted(names, list(a.event_objects), src, ev, table.ravel(), init,
                             marked, name=f"co({a.name})")


def prefix_closure(aut: Automaton) -> Automaton:
    """The prefix closure of Lm(aut): its trim part with every state marked."""
    t = trim(aut)
    return Automaton.trusted(t.states, list(t.event_objects), None, t.ev, t.dst,
                             t.initial_states, np.ones(t.n_states, dtype=bool),
                             name=f"closure({aut.name})", indptr=t.indptr)


def generated(aut: Automaton) -> Automaton:
    """L(aut), the generated language: the accessible part with every state marked."""
    t = accessible(aut)
    return Automaton.trusted(t.states, list(t.event_objects), None, t.ev, t.dst,
                             t.initial_states, np.ones(t.n_states, dtype=bool),
                             name=f"L({aut.name})", indptr=t.indptr)


def difference(a: Automaton, b: Automaton) -> Automaton:
    """Lm(a) − Lm(b) (b's alphabet ⊆ a's; b's missing events self-looped)."""
    missing = [e for e in a.event_objects if e.name not in b.events]
    bb = selfloop(b, missing)
    return trim(product(a, complement(bb), name=f"{a.name}-{b.name}"))


def _then_anything(aut: Automaton) -> Automaton:
    """Lm(aut)·Σ*: a marked state becomes an absorbing marked sink."""
    a = trim(aut)
    if a.is_empty or a.initial_index < 0:
        return a
    n, k = a.n_states, a.n_events
    sink = n
    m = a.marked_mask
    keep = ~m[a.src]
    src = np.concatenate([a.src[keep], np.flatnonzero(m).repeat(k), np.full(k, sink)])
    ev = np.concatenate([a.ev[keep], np.tile(np.arange(k), int(m.sum())), np.arange(k)])
    dst = np.concatenate([a.dst[keep], np.full(int(m.sum()) * k, sink), np.full(k, sink)])
    order = np.lexsort((ev, src))
    marked = np.concatenate([m, [True]])  # a marked state accepts ε, then anything
    init = a.initial_index
    return trim(Automaton.trusted([*a.states, "Σ*"], list(a.event_objects), src[order],
                                  ev[order], dst[order], init, marked,
                                  name=f"{a.name}·Σ*"))


def _numbered(aut: Automaton, name: str) -> Automaton:
    """The same automaton with states named x0, x1, … (language operations nest names
    beyond reading)."""
    return Automaton.trusted([f"x{i}" for i in range(aut.n_states)], list(aut.event_objects),
                             None, aut.ev, aut.dst, aut.initial_states, aut.marked_mask,
                             name=name, indptr=aut.indptr)


def _projected(aut: Automaton, obs: list[str], name: str) -> Automaton:
    """The projection onto ``obs``, states numbered (the sets are not needed here)."""
    kept = [e for e in aut.event_objects if e.name in set(obs)]
    if aut.initial_states.size == 0:
        return Automaton.empty(kept, name)
    order, src, ev, dst, marked = subset_construction(aut, set(obs))
    return Automaton.trusted([f"x{i}" for i in range(len(order))], kept, src, ev, dst, 0,
                             marked, name=name)


def _inverse_projection(aut: Automaton, events: list[Event]) -> Automaton:
    return selfloop(aut, [e for e in events if e.name not in aut.events])


# ---------------------------------------------------------------------- normality
@dataclass(frozen=True)
class Normality:
    """Whether K is normal w.r.t. L; if not, a shortest string of P⁻¹(P(K)) ∩ L that K
    lacks, and the string of K it looks like."""

    holds: bool
    string: tuple[str, ...] = ()
    looks_like: tuple[str, ...] = ()

    def __bool__(self) -> bool:
        return self.holds

    def to_json(self) -> dict[str, object]:
        return {"holds": self.holds, "string": list(self.string),
                "looks_like": list(self.looks_like)}


def normality(plant: Automaton, k: Automaton, observable: Iterable[str] | None = None,
              *, marked: bool = True) -> Normality:
    """Is K normal with respect to the plant and the projection onto ``observable``?

    ``marked=True`` (the default, as libFAUDES's ``IsNormal``): the marked languages,
    P⁻¹(P(K)) ∩ Lm(plant) = K.  ``marked=False``: the closed ones (Lin & Wonham's
    normality of K̄), P⁻¹(P(K̄)) ∩ L(plant) = K̄.
    """
    obs = observable_events(plant, observable)
    kk, _ = align_spec(plant, k)
    kk = trim(product(plant, kk, name=k.name))
    if not marked:
        kk = prefix_closure(kk)
        lp = generated(plant)
    else:
        lp = trim(plant)
    looks = _inverse_projection(_projected(kk, obs, "P(K)"), list(plant.event_objects))
    big = trim(product(lp, looks))
    inc = language_included(big, kk)
    if inc.holds:
        return Normality(True)
    s = inc.counterexample or ()
    return Normality(False, s, _look_alike(kk, obs, s))


def _look_alike(k: Automaton, obs: list[str], s: tuple[str, ...]) -> tuple[str, ...]:
    """A shortest string of Lm(k) with the projection of ``s``."""
    target = [e for e in s if e in set(obs)]
    erased = np.array([e not in set(obs) for e in k.events])
    start = (k.initial_index, 0)
    parent: dict[tuple[int, int], tuple[tuple[int, int], int] | None] = {start: None}
    queue = deque([start])
    while queue:
        cur = queue.popleft()
        q, i = cur
        if i == len(target) and k.marked_mask[q]:
            out: list[str] = []
            c: tuple[int, int] | None = cur
            while parent[c] is not None:  # type: ignore[index]
                prev, e = parent[c]  # type: ignore[index,misc]
                out.append(k.events[e])
                c = prev
            return tuple(reversed(out))
        for e, d in k.successors(q):
            nxt = (d, i) if erased[e] else ((d, i + 1) if i < len(target)
                                            and k.events[e] == target[i] else None)
            if nxt is not None and nxt not in parent:
                parent[nxt] = (cur, e)
                queue.append(nxt)
    return ()


def is_normal(plant: Automaton, k: Automaton, observable: Iterable[str] | None = None,
              *, marked: bool = True) -> bool:
    return normality(plant, k, observable, marked=marked).holds


def supnorm(plant: Automaton, k: Automaton, observable: Iterable[str] | None = None,
            *, closed: bool = False, name: str | None = None) -> Automaton:
    """The supremal sublanguage of K that is normal with respect to L, for the
    generated languages K = L(plant ‖ k) and L = L(plant) — libFAUDES's ``SupNorm``:
    K − P⁻¹(P(L − K)), marked (not prefix-closed in general).  ``closed=True``: the
    supremal normal *and* prefix-closed one, K − P⁻¹(P(L − K))Σ* (``SupNormClosed``)."""
    obs = observable_events(plant, observable)
    kk, _ = align_spec(plant, k)
    kl = generated(product(plant, kk, name=k.name))
    outside = difference(generated(plant), kl)  # L − K
    tainted = _projected(outside, obs, "P(L-K)")
    if closed:
        tainted = _then_anything(tainted)
    tainted = _inverse_projection(tainted, list(plant.event_objects))
    res = difference(kl, tainted) if not tainted.is_empty else trim(kl)
    res = minimize(_numbered(res, "K")) if res.n_states else res
    return _numbered(res, name or f"supnorm({plant.name},{k.name})")


def _sup_closure_normal(plant: Automaton, m: Automaton, obs: list[str]) -> Automaton:
    """Lm(m) ∩ (L − P⁻¹(P(L − closure(m)))Σ*): the strings of m whose every prefix is in
    the supremal closed normal sublanguage of m's closure — one step of the fixpoint."""
    outside = difference(generated(plant), prefix_closure(m))
    tainted = _inverse_projection(_then_anything(_projected(outside, obs, "P(L-K)")),
                                  list(plant.event_objects))
    return trim(difference(m, tainted)) if not tainted.is_empty else trim(m)


def supcon_normal(plant: Automaton, spec: Automaton,
                  observable: Iterable[str] | None = None, name: str | None = None,
                  max_rounds: int = 1000) -> Automaton:
    """The supremal sublanguage of Lm(plant ‖ spec) that is controllable and whose prefix
    closure is normal with respect to L(plant), trim (libFAUDES's ``SupConNorm``):
    supcon and the closure-normal step alternated until neither changes."""
    obs = observable_events(plant, observable)
    cur, _ = align_spec(plant, spec)
    cur = _numbered(minimize(_numbered(trim(product(plant, cur)), "K")), "K")
    for _ in range(max_rounds):
        nxt = supcon(plant, cur)
        nxt = _sup_closure_normal(plant, nxt, obs) if nxt.n_states else nxt
        nxt = _numbered(minimize(_numbered(nxt, "K")), "K") if nxt.n_states else nxt
        # nxt ⊆ cur always (both steps only remove strings) and both are trim and
        # minimal: equal languages have equally many states, and then one inclusion of
        # the marked languages decides (the closed ones are their prefix closures)
        if nxt.n_states == cur.n_states and language_included(cur, nxt):
            return _numbered(nxt, name or f"supcon_normal({plant.name},{spec.name})")
        cur = nxt
    raise DesError(f"supcon_normal did not settle in {max_rounds} rounds")


# ------------------------------------------------------------------- observability
@dataclass(frozen=True)
class Observability:
    """Whether K is observable; if not, two strings of K̄ with the same projection and
    the controllable event that K allows after ``string`` and refuses after ``other``
    although the plant allows it (or, for ``event`` None, K marks ``string`` and not
    ``other`` although the plant marks both)."""

    holds: bool
    string: tuple[str, ...] = ()
    other: tuple[str, ...] = ()
    event: str | None = None

    def __bool__(self) -> bool:
        return self.holds

    def to_json(self) -> dict[str, object]:
        return {"holds": self.holds, "string": list(self.string), "other": list(self.other),
                "event": self.event}


def observability(plant: Automaton, k: Automaton,
                  observable: Iterable[str] | None = None) -> Observability:
    """Decide observability of K = Lm(plant ‖ k) with respect to the plant, the plant's
    controllable events and the projection onto ``observable`` (Lin & Wonham 1988)."""
    obs_set = set(observable_events(plant, observable))
    kk, _ = align_spec(plant, k)
    h = trim(parallel(plant, kk))
    if h.n_states == 0:
        return Observability(True)
    from .compose import component_states

    _, comp = component_states(h)
    pstate = comp[:, 0]
    ptable = plant.delta_table()
    htable = h.delta_table()
    ctrl = [i for i, e in enumerate(h.events) if h.event_objects[i].controllable]
    obs = np.array([e in obs_set for e in h.events])
    pmarked = plant.marked_mask
    start = (h.initial_index, h.initial_index)
    # parent: pair -> (previous pair, event, which moved: 0 both, 1 first, 2 second)
    parent: dict[tuple[int, int], tuple[tuple[int, int], int, int] | None] = {start: None}
    queue = deque([start])

    def strings(p: tuple[int, int]) -> tuple[tuple[str, ...], tuple[str, ...]]:
        a: list[str] = []
        b: list[str] = []
        cur: tuple[int, int] | None = p
        while parent[cur] is not None:  # type: ignore[index]
            prev, e, who = parent[cur]  # type: ignore[index,misc]
            if who in (0, 1):
                a.append(h.events[e])
            if who in (0, 2):
                b.append(h.events[e])
            cur = prev
        return tuple(reversed(a)), tuple(reversed(b))

    while queue:
        p = queue.popleft()
        x, y = p
        for e in ctrl:
            if htable[x, e] >= 0 and htable[y, e] < 0 and ptable[pstate[y], e] >= 0:
                s, t = strings(p)
                return Observability(False, s, t, h.events[e])
        if h.marked_mask[x] and not h.marked_mask[y] and pmarked[pstate[y]]:
            s, t = strings(p)
            return Observability(False, s, t, None)
        for e in range(h.n_events):
            if obs[e]:
                x2, y2 = int(htable[x, e]), int(htable[y, e])
                moves = [((x2, y2), 0)] if x2 >= 0 and y2 >= 0 else []
            else:
                moves = []
                if htable[x, e] >= 0:
                    moves.append(((int(htable[x, e]), y), 1))
                if htable[y, e] >= 0:
                    moves.append(((x, int(htable[y, e])), 2))
            for q, who in moves:
                if q not in parent:
                    parent[q] = (p, e, who)
                    queue.append(q)
    return Observability(True)


def is_observable(plant: Automaton, k: Automaton,
                  observable: Iterable[str] | None = None) -> bool:
    return observability(plant, k, observable).holds
