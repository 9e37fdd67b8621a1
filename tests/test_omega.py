"""Büchi (livelock-free) and complete synthesis: laws, the paper's G, and libFAUDES's
SupBuechiCon / SupConCmpl as oracles on seeded random pairs."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.sparse import csgraph

import des_auv
from des_auv import Automaton, Event, Progress
from des_auv.algorithms._graph import restricted
from des_auv.algorithms.control import align_spec
from des_auv.algorithms.omega import synthesize_complete, synthesize_live
from des_auv.algorithms.reach import shortest_paths
from tests.conftest import oracle
from testsupport.faudes_oracle import to_faudes
from testsupport.oracle_cases import plant_and_spec

ORACLE_PAIRS = 400


def _acyclic_outside(aut: Automaton, accepting: np.ndarray) -> bool:
    """No cycle of ``aut`` avoids the accepting states."""
    off = ~accepting
    keep = off[aut.src] & off[aut.dst]
    if (keep & (aut.src == aut.dst)).any():
        return False
    g = restricted(aut.src, aut.dst, aut.n_states, keep)
    ncomp, _ = csgraph.connected_components(g, directed=True, connection="strong")
    return ncomp == aut.n_states


def _breakable_cycles_outside(aut: Automaton, accepting: np.ndarray) -> bool:
    """A cycle of ``aut`` that avoids the accepting states and takes a controllable
    event (one a supervisor could have cut)."""
    off = ~accepting
    keep = off[aut.src] & off[aut.dst]
    g = restricted(aut.src, aut.dst, aut.n_states, keep)
    _, label = csgraph.connected_components(g, directed=True, connection="strong")
    inside = keep & (label[aut.src] == label[aut.dst])
    return bool((inside & aut.controllable_mask[aut.ev]).any())


def _all_marked(a: Automaton) -> Automaton:
    return Automaton(a.states, a.event_objects, a.transitions, a.initial, a.states,
                     name=a.name)


def _progress_case(seed: int) -> tuple[Automaton, Automaton, Progress]:
    g, k = plant_and_spec(seed)
    rng = np.random.default_rng(10_000 + seed)
    states = frozenset(s for s in g.states if rng.random() < 0.3)
    events = frozenset(e for e in g.events if rng.random() < 0.3)
    return g, k, Progress(events=events, states=states)


@pytest.mark.parametrize("seed", range(120))
def test_live_supervisor_with_forcing_laws(seed):
    """A forced order preempts the uncontrollable events: wherever the live supervisor
    refuses an uncontrollable event the plant allows, it enables a forcible one; no
    cycle avoids progress through a controllable event or a state that could force."""
    g, k, p = _progress_case(seed)
    rng = np.random.default_rng(30_000 + seed)
    forc = [e.name for e in g.event_objects if e.controllable and rng.random() < 0.5]
    res = synthesize_live(g, k, p, forcible=forc)
    if res.empty:
        return
    sup = res.supervisor
    assert not _breakable_cycles_outside(sup, sup.marked_mask)
    comp = des_auv.component_states(sup)[1]
    fset = set(forc)
    for q in range(sup.n_states):
        here = {sup.events[e] for e, _ in sup.successors(q)}
        gq = int(comp[q, 0])
        refused = {g.events[e] for e, _ in g.successors(gq)} - here
        if any(not g.event(e).controllable for e in refused):
            assert here & fset, (seed, sup.states[q])
    off = ~sup.marked_mask
    keep = off[sup.src] & off[sup.dst]
    graph = restricted(sup.src, sup.dst, sup.n_states, keep)
    _, label = csgraph.connected_components(graph, directed=True, connection="strong")
    on_cycle = keep & (label[sup.src] == label[sup.dst])
    aligned, _ = align_spec(g, k)
    paths = shortest_paths(sup)
    for q in set(sup.src[on_cycle].tolist()):  # no state on such a cycle could force
        gq = int(comp[q, 0])
        kq = aligned.run(paths.names(q))
        legal = {g.events[e] for e, _ in g.successors(gq)
                 if aligned.step(kq, aligned.event_index(g.events[e])) is not None}
        assert not (legal & fset), (seed, q)


@pytest.mark.parametrize("seed", range(150))
def test_live_supervisor_laws(seed):
    g, k, p = _progress_case(seed)
    res = synthesize_live(g, k, p)
    sup = res.supervisor
    if res.empty:
        assert sup.n_states == 0 and "no live supervisor" in res.reason
        return
    # every closed-loop cycle passes progress or is one no supervisor can break (reported),
    # nothing deadlocks, nothing uncontrollable of the plant is refused, and the closed
    # loop stays inside the specification
    assert not _breakable_cycles_outside(sup, sup.marked_mask)
    if not res.unbreakable:
        assert _acyclic_outside(sup, sup.marked_mask)
    strict = synthesize_live(g, k, p, tolerate_unbreakable=False)
    if not strict.empty:
        assert _acyclic_outside(strict.supervisor, strict.supervisor.marked_mask)
    ends = np.flatnonzero(np.diff(sup.indptr) == 0)
    assert sup.marked_mask[ends].all()  # a deadlock only where progress rests
    assert des_auv.is_controllable(g, _all_marked(sup))
    legal = des_auv.parallel(g, des_auv.selfloop(k, [e for e in g.event_objects
                                                     if e.name not in k.events]))
    assert des_auv.language_included(sup, legal, marked=False)
    # the live supervisor is part of the supremal ω-behaviour's closed language
    assert des_auv.language_included(sup, res.omega, marked=False)


def test_unbreakable_cycle_reported_with_its_lasso():
    u = Event("u")
    go = Event("go", controllable=True)
    plant = Automaton(["a", "b", "c"], [go, u, Event("done")],
                      [("a", "go", "b"), ("b", "u", "b"), ("a", "done", "c"),
                       ("c", "done", "a")], "a", name="P")
    res = synthesize_live(plant, progress=Progress(events=frozenset({"done"})),
                      tolerate_unbreakable=False)
    assert not res.empty
    lasso = res.unbreakable[0]
    assert lasso.prefix == ("go",) and lasso.cycle == ("u",)
    assert ("a.*.n", "go", "b.*.n") not in res.supervisor.transitions  # avoided
    # reached uncontrollably, the same cycle leaves no supervisor
    plant2 = Automaton(["a", "b"], [u, Event("done")], [("a", "u", "b"), ("b", "u", "b"),
                                                        ("b", "done", "a")], "a", name="P2")
    res2 = synthesize_live(plant2, progress=Progress(events=frozenset({"done"})),
                       tolerate_unbreakable=False)
    assert res2.empty and str(res2.unbreakable[0]) == "u (u)^ω"
    assert "cannot" not in res2.reason and "u (u)^ω" in res2.reason


def test_g_alone_the_wander_cycle_is_unbreakable():
    """In G the sonar events are uncontrollable: Σ12 then Σ24 Σ42 for ever is a cycle no
    supervisor of G can break.  Tolerated (and reported), the live supervisor must still
    cut every cycle it can — Σ41 closes the paper's cycle, so it goes; held to the strict
    objective, no supervisor exists."""
    G = des_auv.load_packaged("G")
    p = Progress(states=frozenset({"S5"}))
    strict = synthesize_live(G, progress=p, tolerate_unbreakable=False)
    assert strict.empty
    assert any(x.prefix == ("s12",) and x.cycle == ("s24", "s42") for x in strict.unbreakable)
    res = synthesize_live(G, progress=p)
    assert not res.empty and res.unbreakable
    assert not _breakable_cycles_outside(res.supervisor, res.supervisor.marked_mask)
    assert "s41" not in {e for _, e, _ in res.supervisor.transitions}


ORDERS = ["s10", "s40", "s50", "s80", "s01", "s19", "s29", "s39", "s49", "s59", "s69",
          "s79", "s89", "s90", "s0r", "s9r"]  # M's orders in Gc (specs/M.yaml)


def test_gc_needs_forced_orders_to_be_live():
    """Disabling alone cannot break Σ24 Σ42 (both uncontrollable) even in Gc; forcing the
    supervisor's orders (reverse, plan, surface) can — as M does."""
    Gc = des_auv.load_packaged("Gc")
    progress = Progress(events=frozenset({"sg"}), states=frozenset({"SR"}))
    assert synthesize_live(Gc, progress=progress, tolerate_unbreakable=False).empty
    res = synthesize_live(Gc, progress=progress, forcible=ORDERS)
    assert not res.empty and not res.unbreakable
    sup = res.supervisor
    assert _acyclic_outside(sup, sup.marked_mask)
    # it does not give up at once: the vehicle may still turn away from the first wall
    assert "s12" in {e for _, e, _ in sup.transitions}
    q: int | None = sup.initial_index
    for _ in range(sup.n_states + 1):  # (Σ12 Σ24 Σ41)^ω is not a closed-loop run
        for e in ("s12", "s24", "s41"):
            q = sup.step(q, sup.event_index(e)) if q is not None else None
    assert q is None


faudes = oracle("faudes", "libFAUDES oracle: pip install faudes")


def _pair(seed):
    g, k = plant_and_spec(seed)
    fg, fk = to_faudes(g), to_faudes(k)
    faudes.InvProject(fk, fg.Alphabet())
    return g, k, fg, fk


def test_supcon_live_omega_equals_libfaudes_supbuechicon():
    """Compared: the Büchi languages (ω-strings through marked states infinitely often)
    of our ``omega`` and of SupBuechiCon(plant, spec) — with the plant's marking as
    libFAUDES reads it (a run that passes it finitely often is not the plant's)."""
    disagree, nonempty = [], 0
    for seed in range(ORACLE_PAIRS):
        g, k, fg, fk = _pair(seed)
        r = faudes.System()
        faudes.SupBuechiCon(fg, fk, r)
        ours = synthesize_live(g, k).omega
        nonempty += r.Size() > 0
        if not faudes.BuechiLanguageEquality(r, to_faudes(ours)):
            disagree.append(seed)
    assert disagree == []
    assert nonempty >= ORACLE_PAIRS // 10  # the cases are not all trivial


def test_declared_progress_equals_supbuechicon_of_the_progress_spec():
    """Progress states X of the plant: our game equals libFAUDES's on the plant with
    every state marked (no fairness assumption) and the spec ‖ (plant marked at X)."""
    disagree = []
    for seed in range(200):
        g, k = plant_and_spec(seed)
        rng = np.random.default_rng(20_000 + seed)
        xs = [s for s in g.states if rng.random() < 0.4]
        ours = synthesize_live(g, k, Progress(states=frozenset(xs)), ends=False,
                           tolerate_unbreakable=False).omega
        watch = Automaton(g.states, g.event_objects, g.transitions, g.initial, xs, name="X")
        spec = des_auv.parallel(_all_marked(des_auv.selfloop(
            k, [e for e in g.event_objects if e.name not in k.events])), watch)
        fs = to_faudes(spec)
        r = faudes.System()
        faudes.SupBuechiCon(to_faudes(_all_marked(g)), fs, r)
        if not faudes.BuechiLanguageEquality(r, to_faudes(ours)):
            disagree.append(seed)
    assert disagree == []


def test_supcon_complete_equals_libfaudes_supconcmpl():
    disagree = []
    for seed in range(ORACLE_PAIRS):
        g, k, fg, fk = _pair(seed)
        r = faudes.System()
        faudes.SupConCmpl(fg, fk, r)
        ours = synthesize_complete(g, k).supervisor
        fo = to_faudes(ours)
        same = faudes.LanguageEquality(r, fo)
        rc, oc = faudes.System(r), faudes.System(fo)
        faudes.PrefixClosure(rc)
        faudes.PrefixClosure(oc)
        if not (same and faudes.LanguageEquality(rc, oc)):
            disagree.append(seed)
        if not ours.is_empty:
            assert not des_auv.deadlock_states(ours)[0]
    assert disagree == []
