"""Synthesis for infinite behaviour: livelock-free (Büchi) supervisors and complete ones.

* **Büchi synthesis** (Thistle & Wonham, "Supervision of infinite behavior of discrete-
  event systems", SIAM J. Control Optim. 32(4), 1994; the game view of Grädel, Thomas &
  Wilke (eds.), *Automata, Logics, and Infinite Games*, LNCS 2500, ch. 2).  The plant ‖
  specification product is a game: the supervisor may disable controllable events, the
  plant picks among the enabled ones; a state where the plant allows an uncontrollable
  event the specification refuses, and a state with nothing enabled, is lost.  The
  supervisor wins a run when it visits an accepting state infinitely often.  The winning
  region is the nested fixpoint W = νZ. μY. CPre((Acc ∩ Z) ∪ Y), where q ∈ CPre(X) when
  every uncontrollable transition of q enters X and some transition of q does.  Two
  supervisors come out of W:

  - ``omega``: every transition between winning states — the supremal ω-controllable
    sublanguage of the accepted ω-language, as libFAUDES's ``SupBuechiCon`` computes it
    (its Büchi language is compared with libFAUDES's in the tests);
  - ``supervisor``: the *live* realisation.  ``omega`` may still allow a controllable
    cycle that never reaches progress (its ω-language excludes those runs, the closed loop
    does not), and no largest closed-loop behaviour without such cycles exists in general
    (two live supervisors can each allow half of a non-progress cycle).  The live
    supervisor keeps, outside accepting states, only transitions that lower the attractor
    rank (the μ-iteration at which a state joined W) or enter an accepting state; every
    uncontrollable transition does one of the two by construction, so every cycle of the
    closed loop passes an accepting state and nothing deadlocks.

  Acceptance is the plant's declared progress (or the ``progress`` argument: progress
  states of the plant, progress events through a two-state monitor "the last event was a
  progress event").  With none declared it is libFAUDES's: the plant's and the
  specification's marked states both infinitely often (degeneralised with a 0/1 flag).

* **Complete synthesis** (as libFAUDES's ``SupConCmpl``; Kumar, Garg & Marcus, "On
  supervisory control of sequential behaviors", IEEE TAC 37(12), 1992): the supremal
  controllable sublanguage of the specification's closed behaviour in which no string is
  a dead end — remove, until nothing changes, the states that refuse an uncontrollable
  event of the plant and the states left without a transition.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.sparse import csgraph

from ..automaton import Automaton, BoolArray, Event, Progress
from ..errors import DesError
from ._graph import csr, restricted, search_from
from .compose import build_composition, component_states, explore, parallel
from .control import _bad_rule, _coreachable_within, align_spec
from .reach import shortest_paths, subautomaton

__all__ = ["Lasso", "LiveSynthesis", "synthesize_live", "supcon_live", "supcon_buechi",
           "supcon_complete", "CompleteSynthesis", "synthesize_complete"]

MAX_LASSOS = 10


@dataclass(frozen=True)
class Lasso:
    """An infinite run u v^ω: ``prefix`` = u from the initial state, ``cycle`` = v, and
    the states v passes (product states, ``plant.spec``)."""

    prefix: tuple[str, ...]
    cycle: tuple[str, ...]
    states: tuple[str, ...]

    def to_json(self) -> dict[str, object]:
        return {"prefix": list(self.prefix), "cycle": list(self.cycle),
                "states": list(self.states)}

    def __str__(self) -> str:
        return f"{' '.join(self.prefix) or 'ε'} ({' '.join(self.cycle)})^ω"


@dataclass
class LiveSynthesis:
    """The result of :func:`synthesize_live`."""

    supervisor: Automaton  # live: every closed-loop cycle passes an accepting state
    omega: Automaton  # every transition between winning states (libFAUDES SupBuechiCon)
    empty: bool
    acceptance: str  # what the accepting (marked) states of the results mean
    product_states: int
    winning_states: int
    rounds: int  # rounds of the outer (ν) fixpoint
    unbreakable: list[Lasso] = field(default_factory=list)  # all-uncontrollable, no progress
    notes: list[str] = field(default_factory=list)

    @property
    def reason(self) -> str:
        if not self.empty:
            return (f"live supervisor with {self.supervisor.n_states} states "
                    f"({self.omega.n_states} winning and reachable, "
                    f"{self.product_states} explored)")
        why = ("a cycle no supervisor can break: " + str(self.unbreakable[0])
               if self.unbreakable else "every run is forced into a dead end, a refused "
               "uncontrollable event or a cycle that never reaches acceptance")
        return f"no live supervisor exists: {why}"

    def to_json(self) -> dict[str, object]:
        return {"empty": self.empty, "acceptance": self.acceptance,
                "states": self.supervisor.n_states, "omega_states": self.omega.n_states,
                "product_states": self.product_states, "rounds": self.rounds,
                "unbreakable": [x.to_json() for x in self.unbreakable],
                "notes": self.notes}


# ------------------------------------------------------------------- the game graph
@dataclass
class _Game:
    aut: Automaton  # the arena plant ‖ spec [‖ monitor]: names for reports
    accepting: BoolArray  # colour 2
    fair: BoolArray  # runs that visit these only finitely often are not the plant's
    bad: BoolArray  # refuses an uncontrollable event of the plant: lost
    acceptance: str
    notes: list[str]
    plant_marked: BoolArray | None = None  # libFAUDES's acceptance: F0, F1 of the ω-language
    spec_marked: BoolArray | None = None
    forcible: BoolArray | None = None  # per event: the supervisor may force it
    rest: BoolArray | None = None  # accepting states without a transition: a safe end
    excused: BoolArray | None = None  # per transition: on a cycle no supervisor can break

    def buechi(self, sub: Automaton, kept: npt.NDArray[np.int64]) -> Automaton:
        """``sub`` (the states ``kept`` of the arena) marked with its Büchi acceptance."""
        if self.plant_marked is None or self.spec_marked is None:
            return _remark(sub, self.accepting[kept])
        return _flagged(sub, self.plant_marked[kept], self.spec_marked[kept])


def _monitor(events: tuple[Event, ...], progress_events: frozenset[str]) -> Automaton:
    """Two states: 'p' just after a progress event (marked), 'n' otherwise."""
    trans = [(s, e.name, "p" if e.name in progress_events else "n")
             for s in ("n", "p") for e in events]
    return Automaton(["n", "p"], list(events), trans, "n", ["p"], name="progress")


def _declared(plant: Automaton, progress: Progress | None) -> Progress | None:
    p = progress if progress is not None else plant.progress
    if p is None:
        return None
    unknown_s = sorted(set(p.states) - set(plant.states))
    unknown_e = sorted(set(p.events) - set(plant.events))
    if unknown_s:
        raise DesError(f"progress state {unknown_s[0]!r} is not a state of {plant.name}")
    if unknown_e:
        raise DesError(f"progress event {unknown_e[0]!r} is not an event of {plant.name}")
    return p


def _arena(plant: Automaton, spec: Automaton, progress: Progress | None) -> _Game:
    sp, notes = align_spec(plant, spec)
    p = _declared(plant, progress)
    if p is not None and p.events:
        sp = parallel(sp, _monitor(plant.event_objects, p.events), name=sp.name)
    stop, _ = _bad_rule(plant, sp)
    ex = explore([plant, sp], plant.event_objects, stop=stop)
    h = build_composition([plant, sp], ex, f"{plant.name}||{spec.name}", plant.event_objects)
    n = h.n_states
    d = ex.digits
    if p is None:
        pm = plant.marked_mask[d[:, 0]] if n else np.zeros(0, dtype=bool)
        sm = sp.marked_mask[d[:, 1]] if n else np.zeros(0, dtype=bool)
        return _Game(h, sm, pm, ex.stopped.copy(),
                     "the plant's and the specification's marked states both infinitely "
                     "often, runs that pass the plant's marked states only finitely often "
                     "not being the plant's (libFAUDES's SupBuechiCon)", notes, pm, sm)
    acc = np.zeros(n, dtype=bool)
    if p.states and n:
        pmask = np.zeros(plant.n_states, dtype=bool)
        pmask[[plant.state_index(s) for s in p.states]] = True
        acc |= pmask[d[:, 0]]
    if p.events and n:
        _, mon = component_states(sp)
        acc |= (mon[:, 1] == 1)[d[:, 1]]
    what = ", ".join([*(f"state {s}" for s in sorted(p.states)),
                      *(f"event {e}" for e in sorted(p.events))]) or "nothing"
    return _Game(_remark(h, acc), acc, np.ones(n, dtype=bool), ex.stopped.copy(),
                 f"progress infinitely often ({what})", notes)


def _remark(h: Automaton, marked: BoolArray) -> Automaton:
    return Automaton.trusted(h.states, list(h.event_objects), None, h.ev, h.dst,
                             h.initial_states, marked, name=h.name, indptr=h.indptr,
                             meta=h.meta)


def _flagged(h: Automaton, f0: BoolArray, f1: BoolArray) -> Automaton:
    """Degeneralise 'F0 and F1 infinitely often': states (q, i); leaving q with flag i
    moves the flag on when q ∈ F_i; (q, 0) with q ∈ F0 accepts."""
    n = h.n_states
    if n == 0:
        return h
    src, ev, dst = h.src.astype(np.int64), h.ev, h.dst.astype(np.int64)
    fs = [f0, f1]
    s_all, e_all, d_all = [], [], []
    for i in (0, 1):
        nxt = np.where(fs[i][src], 1 - i, i)
        s_all.append(src + i * n)
        e_all.append(ev)
        d_all.append(dst + nxt * n)
    s2 = np.concatenate(s_all)
    e2 = np.concatenate(e_all)
    d2 = np.concatenate(d_all)
    order = np.lexsort((e2, s2))
    names = [f"{s}|{i}" for i in (0, 1) for s in h.states]
    acc = np.concatenate([f0, np.zeros(n, dtype=bool)])
    full = Automaton.trusted(names, list(h.event_objects), s2[order], e2[order], d2[order],
                             h.initial_index, acc, name=h.name)
    keep = search_from(csr(full.indptr, full.dst, 2 * n),
                       np.array([h.initial_index], np.int32), 2 * n)
    return subautomaton(full, keep)


def _solve(g: _Game, bad: BoolArray
           ) -> tuple[BoolArray, npt.NDArray[np.int64], npt.NDArray[np.int64], int]:
    """The winning region of the 3-colour parity game "GF fair → GF accepting" (colour
    2 accepting, 1 fair and not accepting, 0 neither; the largest colour seen infinitely
    often must be even):  W = νZ2. μZ1. νZ0. CPre(Ω2∩Z2 ∪ Ω1∩Z1 ∪ Ω0∩Z0), where
    q ∈ CPre(X) when every uncontrollable transition of q enters X and some transition
    does.  With every state fair (declared progress) Ω0 is empty and this is the Büchi
    game νZ2. μZ1. CPre(Ω2∩Z2 ∪ Ω1∩Z1).

    With ``g.excused``, a transition on a cycle no supervisor can break has colour 0: a
    run that ends on such a cycle is the plant's own doing and not held against the
    supervisor (co-Büchi "eventually only excused transitions").

    Returns W, the μ-layer of each winning state in the last ν-round (-1 elsewhere),
    each transition's colour, and the number of ν-rounds."""
    aut = g.aut
    n = aut.n_states
    src, dst = aut.src, aut.dst
    unc = ~aut.controllable_mask[aut.ev]
    forc = g.forcible[aut.ev] if g.forcible is not None else None
    colour = np.where(g.accepting, 2, np.where(g.fair, 1, 0)).astype(np.int64)
    c_dst = colour[dst]
    if g.excused is not None:  # staying on an unbreakable cycle for ever is excused
        c_dst = np.where(g.excused & (c_dst != 2), 0, c_dst)

    def cpre(z2: BoolArray, z1: BoolArray, z0: BoolArray) -> BoolArray:
        ok = np.where(c_dst == 2, z2[dst], np.where(c_dst == 1, z1[dst], z0[dst]))
        some = np.zeros(n, dtype=bool)
        some[src[ok]] = True
        fail = np.zeros(n, dtype=bool)
        fail[src[unc & ~ok]] = True
        won = some & ~fail
        if forc is not None:  # forcing an event preempts the uncontrollable ones
            won[src[ok & forc]] = True
        if g.rest is not None:
            won |= g.rest & z2
        return won & ~bad

    z2 = ~bad
    rounds = 0
    while True:
        rounds += 1
        z1 = np.zeros(n, dtype=bool)
        layer = np.full(n, -1, dtype=np.int64)
        k = 0
        while True:
            z0 = z2.copy()
            while True:  # νZ0 (one round when no state has colour 0)
                nz0 = z0 & cpre(z2, z1, z0)
                if np.array_equal(nz0, z0):
                    break
                z0 = nz0
            grown = z0 & ~z1
            if not grown.any():
                break
            layer[grown] = k
            z1 = z0 | z1
            k += 1
        if np.array_equal(z1, z2):
            return z2, layer, c_dst, rounds
        z2 = z1


def _continues(aut: Automaton, win: BoolArray, g: _Game) -> BoolArray:
    """Winning states that can reach, through winning states, a cycle that passes an
    accepting state and a fair one (a run of the ω-language)."""
    n = aut.n_states
    src, dst = aut.src, aut.dst
    graph = restricted(src, dst, n, win[src] & win[dst])
    ncomp, label = csgraph.connected_components(graph, directed=True, connection="strong")
    inside = win[src] & win[dst] & (label[src] == label[dst])
    cyclic = np.zeros(ncomp, dtype=bool)
    cyclic[label[src[inside]]] = True
    acc = np.zeros(ncomp, dtype=bool)
    acc[label[g.accepting & win]] = True
    fair = np.zeros(ncomp, dtype=bool)
    fair[label[g.fair & win]] = True
    ends = (cyclic & acc & fair)[label] & win
    if g.rest is not None:
        ends |= g.rest & win
    if g.excused is not None:
        ends[src[g.excused & win[src] & win[dst]]] = True
    target = np.flatnonzero(ends).astype(np.int32)
    return search_from(graph.T.tocsr(), target, n) & win


def _edge_events(aut: Automaton, seq: list[int], emask: BoolArray) -> list[int]:
    out = []
    for a, b in zip(seq, [*seq[1:], seq[0]], strict=True):
        lo, hi = int(aut.indptr[a]), int(aut.indptr[a + 1])
        hit = np.flatnonzero((aut.dst[lo:hi] == b) & emask[lo:hi])
        out.append(int(aut.ev[lo + int(hit[0])]))
    return out


def _unbreakable(g: _Game, limit: int) -> tuple[list[Lasso], BoolArray]:
    """Reachable cycles of uncontrollable transitions that pass no accepting state and a
    fair one, one shortest lasso per strongly connected region; and the transitions that
    lie on such cycles (reachable or not)."""
    from .cycles import _shortest_cycle_through

    aut = g.aut
    n = aut.n_states
    none = np.zeros(aut.n_transitions, dtype=bool)
    if n == 0:
        return [], none
    src, dst = aut.src, aut.dst
    off = ~g.accepting & ~g.bad
    if g.forcible is not None:  # a state with an event to force has a way out
        off[src[g.forcible[aut.ev]]] = False
    emask = ~aut.controllable_mask[aut.ev] & off[src] & off[dst]
    if not emask.any():
        return [], none
    graph = restricted(src, dst, n, emask)
    ncomp, label = csgraph.connected_components(graph, directed=True, connection="strong")
    size = np.bincount(label, minlength=ncomp)
    loop = np.zeros(ncomp, dtype=bool)
    loop[label[src[emask & (src == dst)]]] = True
    cyclic = (size > 1) | loop
    on_cycle = emask & (label[src] == label[dst]) & cyclic[label[src]]
    paths = shortest_paths(aut)
    cands = np.flatnonzero(cyclic[label] & g.fair & (paths.rank >= 0))
    best: dict[int, int] = {}
    for q in cands[np.argsort(paths.rank[cands], kind="stable")].tolist():
        best.setdefault(int(label[q]), q)
    out = []
    for v in list(best.values())[:limit]:
        seq = _shortest_cycle_through(aut, v, emask, None)
        evs = _edge_events(aut, seq, emask)
        out.append(Lasso(paths.names(v), tuple(aut.events[e] for e in evs),
                         tuple(aut.states[q] for q in seq)))
    return out, on_cycle


def synthesize_live(plant: Automaton, spec: Automaton | None = None,
                    progress: Progress | None = None, *, forcible: Iterable[str] = (),
                    ends: bool = True, tolerate_unbreakable: bool = True,
                    lassos: int = MAX_LASSOS) -> LiveSynthesis:
    """A live supervisor: the closed loop never deadlocks, never takes an uncontrollable
    event the specification refuses, and every run passes progress infinitely often.

    ``spec`` defaults to everything the plant does (only liveness is asked).  The result
    carries the supremal ω-controllable behaviour (``omega``), the live supervisor
    (``supervisor``, each closed-loop cycle through an accepting state) and the
    reachable cycles no supervisor can break (all their events uncontrollable) as lassos.

    ``forcible`` events (Golaszewski & Ramadge, "Control of discrete event processes
    with forced events", CDC 1987) are the supervisor's orders: it may force one and so
    preempt the uncontrollable events of that state — the paper's M orders reverse and
    planning so.  With progress declared and ``ends`` (the default), a progress state
    without a transition is a safe end (the run stays there: "surface and report"); with
    ``ends=False`` it is a dead end, as in a pure Büchi game.  With progress declared and
    ``tolerate_unbreakable`` (the default), a cycle no supervisor can break is reported
    and tolerated — the supervisor must break every non-progress cycle it *can* break;
    with ``tolerate_unbreakable=False`` (and always in libFAUDES's acceptance) the plant
    reaching one uncontrollably leaves no supervisor.

    >>> from des_auv import Automaton, Event, Progress
    >>> go, spin = Event("go", controllable=True), Event("spin", controllable=True)
    >>> plant = Automaton(["a", "b"], [go, spin, "back"],
    ...                   [("a", "spin", "a"), ("a", "go", "b"), ("b", "back", "a")], "a")
    >>> live = synthesize_live(plant, progress=Progress(events=frozenset({"back"})))
    >>> for t in sorted(live.supervisor.transitions):  # spin^ω cut: one spin per return
    ...     print(*t)
    a.*.n go b.*.n
    a.*.p go b.*.n
    a.*.p spin a.*.n
    b.*.n back a.*.p
    """
    if spec is None:
        spec = Automaton(["*"], list(plant.event_objects),
                         [("*", e, "*") for e in plant.events], "*", ["*"], name="all")
    g = _arena(plant, spec, progress)
    aut = g.aut
    forced = sorted(set(forcible))
    unknown = [e for e in forced if e not in plant.events]
    if unknown:
        raise DesError(f"forcible event {unknown[0]!r} is not an event of {plant.name}")
    if forced:
        g.forcible = np.isin(np.array(plant.events), forced)
    if g.plant_marked is None and aut.n_states and ends:
        out = np.diff(aut.indptr) > 0
        g.rest = g.accepting & ~out & ~g.bad
        if g.rest.any():
            shown = sorted({aut.states[q] for q in np.flatnonzero(g.rest)[:5].tolist()})
            g.notes.append("progress states without a transition are safe ends (the run "
                           "rests there): " + ", ".join(shown))
    name = f"supcon_live({plant.name},{spec.name})"
    if aut.n_states == 0:
        empty = Automaton.empty(plant.event_objects, name)
        return LiveSynthesis(empty, empty, True, g.acceptance, 0, 0, 0, [], g.notes)
    unbreakable, on_cycle = _unbreakable(g, lassos)
    if tolerate_unbreakable and g.plant_marked is None:
        g.excused = on_cycle
    # The ω-language must be reachable from every state the closed loop can be in (each
    # string of the closed loop extends to an accepted run): winning states that cannot
    # reach, between winning states, a cycle through an accepting and a fair state are
    # lost as well, and the game is solved again until nothing changes.
    bad = g.bad.copy()
    rounds = 0
    while True:
        win, layer, colour, r = _solve(g, bad)  # colour: per transition
        rounds += r
        good = _continues(aut, win, g)
        if not (win & ~good).any():
            break
        bad |= ~good
    if not win[aut.initial_index]:
        empty = Automaton.empty(plant.event_objects, name)
        return LiveSynthesis(empty, empty, True, g.acceptance, aut.n_states, 0, rounds,
                             unbreakable, g.notes)
    src, dst = aut.src, aut.dst
    inside = win[src] & win[dst]
    omega_part, kept = _kept_edges(aut, inside, aut.marked_mask, name + ".omega")
    tolerated = None
    if g.excused is not None:
        on = np.zeros(aut.n_states, dtype=bool)
        on[src[g.excused & inside]] = True
        tolerated = on[kept]
    omega = buechi_trim(g.buechi(omega_part, kept), ends=g.rest is not None,
                        also=tolerated)
    # The positional winning strategy: accepting successors anywhere in W, fair ones in a
    # lower μ-layer, the others in the same or a lower layer.  Where an uncontrollable
    # event would leave the strategy the supervisor forces one of its orders instead and
    # only that transition remains.  Outside the regions of non-accepting states that a
    # run could circle for ever (strongly connected without accepting states) every
    # transition between winning states stays.  Inside one, the strategy's transitions
    # stay and the others are added back greedily (in transition order) while no cycle
    # through a controllable transition closes — a run that avoids acceptance for ever
    # ends in a region and then only on cycles no supervisor could break.
    c = colour
    step = inside & ((c == 2) | ((c == 1) & (layer[dst] < layer[src]))
                     | ((c == 0) & (layer[dst] <= layer[src])))
    unc = ~aut.controllable_mask[aut.ev]
    if g.forcible is not None:
        # force only where it is needed: a state that wins without forcing keeps the
        # strategy of the game without forcing (which never leaves that region)
        free = replace(g, forcible=None)
        win0, layer0, colour0, _ = _solve(free, bad)
        win0 &= win
        in0 = win0[src] & win0[dst]
        step0 = in0 & ((colour0 == 2) | ((colour0 == 1) & (layer0[dst] < layer0[src]))
                       | ((colour0 == 0) & (layer0[dst] <= layer0[src])))
        step = np.where(win0[src], step0, step)
        inside = np.where(win0[src], in0, inside)
    must = np.zeros(aut.n_states, dtype=bool)  # states that must force an order
    must[src[unc & inside & ~step]] = True
    must[src[unc & ~inside]] = True
    must &= win
    region = _non_accepting_regions(aut, inside, g.accepting)
    same = (region[src] > 0) & (region[src] == region[dst])
    keep = inside & ~(~step & same & ~unc)
    if g.forcible is not None:
        keep &= ~must[src] | (g.forcible[aut.ev] & step)
    if g.plant_marked is None:  # every state fair: add back what closes no cycle
        groups: list[npt.NDArray[np.int64]] = []
        if g.forcible is not None:
            # a state that must force may still let the plant move, when none of its
            # moves stays in W-less territory or closes a cycle
            leaves = np.zeros(aut.n_states, dtype=bool)
            leaves[src[unc & ~inside]] = True
            for q in np.flatnonzero(must & ~leaves).tolist():
                lo, hi = int(aut.indptr[q]), int(aut.indptr[q + 1])
                e = np.arange(lo, hi)
                groups.append(e[inside[lo:hi] & ~keep[lo:hi]])
        cand = np.flatnonzero(inside & ~keep & same & ~unc & ~must[src])
        groups += [np.array([k]) for k in cand.tolist()]
        keep = _add_back(aut, keep & same, groups, keep, same)
    step = keep
    live, _ = _kept_edges(aut, step, g.accepting, name)
    return LiveSynthesis(live, omega, False, g.acceptance, aut.n_states,
                         int(win.sum()), rounds, unbreakable, g.notes)


GREEDY_LIMIT = 20_000_000  # candidate transitions × region transitions beyond which the
# live supervisor keeps the strategy's transitions only in that region


def _add_back(aut: Automaton, base: BoolArray, groups: list[npt.NDArray[np.int64]],
              keep: BoolArray, same: BoolArray) -> BoolArray:
    """``keep`` plus each group of transitions (in order) none of which closes a cycle
    with ``base``, the groups added so far and the group itself (transitions between
    different regions — ``same`` False — cannot close one)."""
    if not groups:
        return keep
    if sum(x.size for x in groups) * max(int(base.sum()), 1) > GREEDY_LIMIT:
        return keep
    out: BoolArray = keep.copy()
    succ: dict[int, list[int]] = {}
    for k in np.flatnonzero(base).tolist():
        succ.setdefault(int(aut.src[k]), []).append(int(aut.dst[k]))

    def reaches(v: int, u: int) -> bool:
        if u == v:
            return True
        seen = {v}
        stack = [v]
        while stack:
            x = stack.pop()
            for y in succ.get(x, ()):
                if y == u:
                    return True
                if y not in seen:
                    seen.add(y)
                    stack.append(y)
        return False

    for group in groups:
        added: list[tuple[int, int]] = []
        ok = True
        for k in group.tolist():
            if not same[k]:
                continue
            u, v = int(aut.src[k]), int(aut.dst[k])
            if reaches(v, u):
                ok = False
                break
            succ.setdefault(u, []).append(v)
            added.append((u, v))
        if ok:
            out[group] = True
        else:
            for u, v in added:
                succ[u].remove(v)
    return out


def _non_accepting_regions(aut: Automaton, edge: BoolArray, accepting: BoolArray
                           ) -> npt.NDArray[np.int64]:
    """Per state: the strongly connected region of non-accepting states (through
    ``edge``) it lies in, numbered from 1, when that region has a cycle; 0 otherwise."""
    n = aut.n_states
    src, dst = aut.src, aut.dst
    e = edge & ~accepting[src] & ~accepting[dst]
    graph = restricted(src, dst, n, e)
    ncomp, label = csgraph.connected_components(graph, directed=True, connection="strong")
    cyc = np.zeros(ncomp, dtype=bool)
    cyc[label[src[e & (label[src] == label[dst])]]] = True
    return np.where(cyc[label], label + 1, 0).astype(np.int64)


def _kept_edges(aut: Automaton, keep_edge: BoolArray, marked: BoolArray,
                name: str) -> tuple[Automaton, npt.NDArray[np.int64]]:
    """The part of ``aut`` reachable from its initial state through ``keep_edge``, and
    the states of ``aut`` it keeps."""
    n = aut.n_states
    ev, dst = aut.ev[keep_edge], aut.dst[keep_edge]
    src = aut.src[keep_edge]
    cut = Automaton.trusted(aut.states, list(aut.event_objects), src, ev, dst,
                            aut.initial_states, marked, name=name, meta=aut.meta)
    reach = search_from(csr(cut.indptr, cut.dst, n), aut.initial_states.astype(np.int32), n)
    return subautomaton(cut, reach, name), np.flatnonzero(reach)


class _LegacyEmpty:
    """``empty`` on :class:`_LiveSupervisor`: the class's constructor of the empty
    automaton, and on an instance the result object's ``empty`` flag, with a warning."""

    def __get__(self, obj: Any, owner: type | None = None) -> Any:
        if obj is None:
            return Automaton.__dict__["empty"].__get__(None, owner)
        return obj._legacy("empty")


class _LiveSupervisor(Automaton):
    """What :func:`supcon_live` returns for one release: the live supervisor, an
    automaton, that still answers the old result object's attributes (``.supervisor``,
    ``.empty``, ``.omega``, …) with a DeprecationWarning naming synthesize_live."""

    empty = _LegacyEmpty()
    _RESULT_NAMES = frozenset(("supervisor", "omega", "empty", "acceptance",
                               "product_states", "winning_states", "rounds", "unbreakable",
                               "notes", "reason", "to_json"))

    def _legacy(self, name: str) -> Any:
        warnings.warn(f"supcon_live(...).{name}: supcon_live returns the supervisor "
                      f"automaton now; the result object is synthesize_live(...)",
                      DeprecationWarning, stacklevel=3)
        return getattr(self.__dict__["_result"], name)

    def __getattr__(self, name: str) -> Any:  # only what the automaton does not have
        if name in _LiveSupervisor._RESULT_NAMES and "_result" in self.__dict__:
            return self._legacy(name)
        raise AttributeError(name)

    @classmethod
    def of(cls, result: LiveSynthesis) -> _LiveSupervisor:
        sup = result.supervisor
        out = cls.__new__(cls)
        for slot in Automaton.__slots__:
            object.__setattr__(out, slot, object.__getattribute__(sup, slot))
        out.__dict__["_result"] = result
        return out


def supcon_live(plant: Automaton, spec: Automaton | None = None,
                progress: Progress | None = None, *, forcible: Iterable[str] = (),
                ends: bool = True, tolerate_unbreakable: bool = True) -> Automaton:
    """The live supervisor of :func:`synthesize_live` (the empty automaton when there is
    none); the result object, with its lassos and notes, is :func:`synthesize_live`.

    >>> from des_auv import Automaton, Event, Progress
    >>> go = Event("go", controllable=True)
    >>> plant = Automaton(["a", "b"], [go, "back"], [("a", "go", "b"), ("b", "back", "a")],
    ...                   "a")
    >>> supcon_live(plant, progress=Progress(events=frozenset({"back"}))).n_states
    3
    """
    return _LiveSupervisor.of(synthesize_live(plant, spec, progress, forcible=forcible,
                                              ends=ends,
                                              tolerate_unbreakable=tolerate_unbreakable))


def buechi_trim(aut: Automaton, *, ends: bool = False,
                also: BoolArray | None = None) -> Automaton:
    """The states on some accepted infinite run: reachable, and able to reach a cycle
    through a marked (accepting) state — libFAUDES's ``BuechiTrim``.  ``ends``: a marked
    state without a transition counts too (the run rests there); ``also``: states that
    count as well (on a tolerated cycle)."""
    n = aut.n_states
    if n == 0:
        return aut
    g = csr(aut.indptr, aut.dst, n)
    ncomp, label = csgraph.connected_components(g, directed=True, connection="strong")
    size = np.bincount(label, minlength=ncomp)
    src, dst = aut.src, aut.dst
    loop = np.zeros(ncomp, dtype=bool)
    loop[label[src[src == dst]]] = True
    good = np.zeros(ncomp, dtype=bool)
    good[label[aut.marked_mask]] = True
    good &= (size > 1) | loop
    on = good[label]
    if ends:
        on |= aut.marked_mask & (np.diff(aut.indptr) == 0)
    if also is not None:
        on |= also
    target = np.flatnonzero(on).astype(np.int32)
    co = search_from(g.T.tocsr(), target, n)
    fwd = restricted(src, dst, n, co[src] & co[dst])
    keep = co & search_from(fwd, aut.initial_states.astype(np.int32), n) \
        if co[aut.initial_states].any() else np.zeros(n, dtype=bool)
    if keep.all():
        return aut
    if not keep.any():
        return Automaton.empty(aut.event_objects, aut.name)
    return subautomaton(aut, keep)


def supcon_buechi(plant: Automaton, spec: Automaton) -> Automaton:
    """The supremal ω-controllable sublanguage of the Büchi language of plant ‖ spec
    (libFAUDES's ``SupBuechiCon``): see :func:`synthesize_live` (``omega``)."""
    return synthesize_live(plant, spec).omega


# ------------------------------------------------------------------ complete synthesis
@dataclass
class CompleteSynthesis:
    supervisor: Automaton
    empty: bool
    product_states: int
    removed_refusing: int  # states that refuse an uncontrollable plant event
    removed_dead_ends: int  # states left without a transition
    removed_blocking: int  # states from which no marked state can be reached
    notes: list[str] = field(default_factory=list)

    @property
    def reason(self) -> str:
        if self.empty:
            return ("no complete supervisor exists: every string is forced into a dead end "
                    "or a refused uncontrollable event")
        return (f"complete supervisor with {self.supervisor.n_states} states "
                f"({self.product_states} explored, {self.removed_refusing} refused an "
                f"uncontrollable event, {self.removed_dead_ends} were dead ends, "
                f"{self.removed_blocking} blocking)")


def synthesize_complete(plant: Automaton, spec: Automaton) -> CompleteSynthesis:
    """The supremal controllable, complete and nonblocking sublanguage of
    Lm(plant ‖ spec), as libFAUDES's ``SupConCmpl``: supcon with dead ends removed too —
    every string of the closed loop can go on and can still reach a marked state."""
    sp, notes = align_spec(plant, spec)
    stop, _ = _bad_rule(plant, sp)
    ex = explore([plant, sp], plant.event_objects, stop=stop)
    name = f"supcon_complete({plant.name},{spec.name})"
    h = build_composition([plant, sp], ex, name, plant.event_objects)
    n = h.n_states
    if n == 0:
        return CompleteSynthesis(Automaton.empty(plant.event_objects, name), True, 0, 0, 0,
                                 0, notes)
    alive = ~ex.stopped
    refusing = int(ex.stopped.sum())
    dead_ends = blocked = 0
    src, dst = h.src, h.dst
    unc = ~h.controllable_mask[h.ev]
    while True:
        inside = alive[src] & alive[dst]
        has = np.zeros(n, dtype=bool)
        has[src[inside]] = True
        leak = np.zeros(n, dtype=bool)
        leak[src[unc & ~alive[dst]]] = True
        leak &= alive
        dead = alive & ~has & ~leak
        blocking = alive & ~leak & ~dead & ~_coreachable_within(h, alive)
        if not (leak.any() or dead.any() or blocking.any()):
            break
        refusing += int(leak.sum())
        dead_ends += int(dead.sum())
        blocked += int(blocking.sum())
        alive &= ~(leak | dead | blocking)
    if not alive[0]:
        return CompleteSynthesis(Automaton.empty(plant.event_objects, name), True, n,
                                 refusing, dead_ends, blocked, notes)
    sup, _ = _kept_edges(h, alive[src] & alive[dst], h.marked_mask, name)
    return CompleteSynthesis(sup, False, n, refusing, dead_ends, blocked, notes)


def supcon_complete(plant: Automaton, spec: Automaton) -> Automaton:
    """See :func:`synthesize_complete`."""
    return synthesize_complete(plant, spec).supervisor
