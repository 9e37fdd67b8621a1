from __future__ import annotations

import networkx as nx
import numpy as np
from hypothesis import given
from hypothesis import strategies as st

import des_auv
from des_auv import Progress
from des_auv.algorithms.cycles import elementary_cycles, livelocks, nontrivial_sccs
from tests.strategies import automata


def nxgraph(a: des_auv.Automaton) -> nx.DiGraph:
    g = nx.DiGraph()
    g.add_nodes_from(range(a.n_states))
    g.add_edges_from(zip(a.src.tolist(), a.dst.tolist(), strict=True))
    return g


def canon(states) -> tuple[int, ...]:
    states = list(states)
    i = states.index(min(states))
    return tuple(states[i:] + states[:i])


@given(automata(max_states=9))
def test_sccs_equal_networkx(a):
    ours = {frozenset(c.tolist()) for c in des_auv.strongly_connected_components(a)}
    theirs = {frozenset(c) for c in nx.strongly_connected_components(nxgraph(a))}
    assert ours == theirs


@given(automata(max_states=9))
def test_nontrivial_sccs_are_those_with_a_cycle(a):
    g = nxgraph(a)
    expect = {frozenset(c) for c in nx.strongly_connected_components(g)
              if len(c) > 1 or g.has_edge(next(iter(c)), next(iter(c)))}
    assert {frozenset(c.tolist()) for c in nontrivial_sccs(a)} == expect


@given(automata(max_states=7))
def test_elementary_cycles_equal_networkx(a):
    enum = elementary_cycles(a, max_cycles=None, budget=None)
    assert enum.complete
    ours = [canon(c.states) for c in enum.cycles]
    assert len(ours) == len(set(ours)), "each cycle once"
    assert set(ours) == {canon(c) for c in nx.simple_cycles(nxgraph(a))}


@given(automata(max_states=8), st.integers(1, 4))
def test_length_bounded_cycles_equal_networkx(a, bound):
    enum = elementary_cycles(a, max_cycles=None, budget=None, length_bound=bound)
    ours = {canon(c.states) for c in enum.cycles}
    assert ours == {canon(c) for c in nx.simple_cycles(nxgraph(a), length_bound=bound)}


@given(automata(max_states=7))
def test_cycle_events_close_the_walk(a):
    for c in elementary_cycles(a).cycles:
        q = c.states[0]
        for i, e in enumerate(c.events):
            q = a.step(q, e)
            assert q == c.states[(i + 1) % len(c.states)]


def test_bounds_are_reported():
    # A complete digraph on 6 states has 409 elementary cycles.
    names = [f"q{i}" for i in range(6)]
    evs = [f"to{j}" for j in range(6)]
    a = des_auv.Automaton(names, evs, [(f"q{i}", f"to{j}", f"q{j}") for i in range(6)
                                       for j in range(6) if i != j], "q0", ["q0"])
    assert len(elementary_cycles(a, max_cycles=None, budget=None).cycles) == 409
    capped = elementary_cycles(a, max_cycles=10)
    assert not capped.complete and capped.bound == "10 cycles" and len(capped.cycles) == 10
    starved = elementary_cycles(a, budget=20)
    assert not starved.complete and starved.bound == "work budget of 20 edge visits"


def _walk(a: des_auv.Automaton, events: list[int], start: int) -> int | None:
    q: int | None = start
    for e in events:
        q = a.step(q, e) if q is not None else None
    return q


@given(automata(max_states=8), st.data())
def test_livelocks_are_non_progress_lassos(a, data):
    pev = data.draw(st.sets(st.sampled_from(a.events)))
    pst = data.draw(st.sets(st.sampled_from(a.states)))
    prog = Progress(frozenset(pev), frozenset(pst))
    rep = livelocks(a, prog, max_cycles=None, budget=None)
    # Existence: a reachable cycle that avoids progress states and events (networkx).
    g = nx.DiGraph()
    reach = des_auv.algorithms.reach.reachable_mask(a)
    for s, e, d in zip(a.src.tolist(), a.ev.tolist(), a.dst.tolist(), strict=True):
        if (reach[s] and a.events[e] not in pev and a.states[s] not in pst
                and a.states[d] not in pst):
            g.add_edge(s, d)
    has = any(True for _ in nx.simple_cycles(g))
    assert rep.found == has == bool(rep.livelocks)
    assert rep.complete
    assert {canon(c) for c in nx.simple_cycles(g)} == {canon(lv.cycle.states)
                                                       for lv in rep.livelocks}
    for lv in rep.livelocks:
        entry = lv.cycle.states[0]
        assert _walk(a, list(lv.prefix), a.initial_index) == entry
        assert _walk(a, list(lv.cycle.events), entry) == entry
        assert not any(a.events[e] in pev for e in lv.cycle.events)
        assert not any(a.states[q] in pst for q in lv.cycle.states)
        assert lv.through_marked == bool(a.marked_mask[list(lv.cycle.states)].any())
        assert lv.uncontrollable == (not a.controllable_mask[list(lv.cycle.events)].any())


@given(automata(max_states=7))
def test_default_progress_is_marked_states_and_the_rest_is_counted(a):
    rep = livelocks(a, max_cycles=None, budget=None)
    assert rep.progress_source == "marked states (default)"
    total = len(elementary_cycles(a, node_mask=des_auv.algorithms.reach.reachable_mask(a),
                                  max_cycles=None, budget=None).cycles)
    for lv in rep.livelocks:
        assert not lv.through_marked
    assert rep.excluded_cycles + len(rep.livelocks) == total


def test_G_livelock_is_the_papers_endless_cycle(G):
    rep = livelocks(G)
    assert rep.complete and len(rep.regions) == 1
    as_json = [lv.to_json(G) for lv in rep.livelocks]
    paper = {"prefix": [], "cycle": ["s12", "s24", "s41"], "states": ["S1", "S2", "S4", "S1"],
             "through_marked": True, "uncontrollable": False}
    assert paper in as_json
    assert len(as_json) == 21  # every elementary cycle of G: nothing in G is progress


def test_marking_alone_hides_the_papers_cycle(G):
    textbook = G.with_changes(progress=None)
    rep = livelocks(textbook)
    cycles = [lv.to_json(G)["cycle"] for lv in rep.livelocks]
    assert ["s12", "s24", "s41"] not in cycles
    assert rep.excluded_cycles > 0  # ... and the report says how many it did not count


def test_declaring_s41_progress_breaks_only_cycles_through_it(G):
    rep = livelocks(G, Progress(frozenset({"s41"})))
    for lv in rep.livelocks:
        assert G.event_index("s41") not in lv.cycle.events
    assert rep.found  # e.g. Σ24 Σ42 remains


def test_large_graph_listing_is_bounded_but_existence_exact():
    rng = np.random.default_rng(1)
    n = 5000
    src = np.repeat(np.arange(n), 2).astype(np.int32)
    ev = np.tile([0, 1], n).astype(np.int32)
    dst = rng.integers(0, n, 2 * n).astype(np.int32)
    a = des_auv.Automaton.from_arrays([f"q{i}" for i in range(n)],
                                      [des_auv.Event("a"), des_auv.Event("b")],
                                      src, ev, dst, 0, np.zeros(n, bool))
    rep = livelocks(a)
    assert rep.found and rep.livelocks
    assert not rep.complete
    # Listed cycles have at most 16 states, except the one shortest-cycle witness that
    # every livelock region gets whatever its length.
    long = [lv for lv in rep.livelocks if len(lv.cycle.states) > 16]
    assert len(long) <= len(rep.regions)
