from __future__ import annotations

import networkx as nx
import numpy as np
from hypothesis import given

import des_auv
from des_auv.algorithms.reach import (
    blocking_states,
    coreachable_mask,
    deadlock_states,
    reachable_mask,
)
from tests.conftest import oracle
from tests.strategies import automata
from testsupport.faudes_oracle import blocking_names, lists, to_faudes


def nxgraph(a: des_auv.Automaton) -> nx.DiGraph:
    g = nx.DiGraph()
    g.add_nodes_from(a.states)
    g.add_edges_from((s, d) for s, _, d in a.transitions)
    return g


@given(automata())
def test_accessible_and_coaccessible_match_graph_search(a):
    g = nxgraph(a)
    reach = {a.initial} | nx.descendants(g, a.initial)
    co = set(a.marked).union(*[nx.ancestors(g, m) for m in a.marked]) if a.marked else set()
    assert {a.states[i] for i in np.flatnonzero(reachable_mask(a))} == reach
    assert {a.states[i] for i in np.flatnonzero(coreachable_mask(a))} == co
    assert set(des_auv.accessible(a).states) == reach
    assert set(des_auv.coaccessible(a).states) == co


@given(automata())
def test_trim_is_idempotent_and_trim(a):
    t = des_auv.trim(a)
    assert des_auv.trim(t) == t
    if t.marked:
        assert des_auv.is_trim(t)


@given(automata())
def test_trim_keeps_transitions_between_kept_states(a):
    t = des_auv.trim(a)
    kept = set(t.states)
    if not t.marked:  # empty marked language: the empty automaton
        assert t.n_states == 0 and t.n_transitions == 0 and t.is_empty
        return
    assert set(t.transitions) == {x for x in a.transitions if x[0] in kept and x[2] in kept}
    assert t.controllable == a.controllable and t.events == a.events


@given(automata())
def test_witness_strings_are_accepted_shortest_and_end_where_reported(a):
    g = nxgraph(a)
    dist = nx.single_source_shortest_path_length(g, a.initial)
    for count, wits in (blocking_states(a), deadlock_states(a)):
        assert count == len(wits)
        for w in wits:
            q = a.run(w.path)
            assert q is not None and a.states[q] == w.state
            assert len(w.path) == dist[w.state]


@given(automata())
def test_blocking_and_deadlock_definitions(a):
    reach = reachable_mask(a)
    co = coreachable_mask(a)
    _, blk = blocking_states(a)
    assert {w.state for w in blk} == {a.states[i] for i in np.flatnonzero(reach & ~co)}
    _, dl = deadlock_states(a)
    out = {s for s, _, _ in a.transitions}
    assert {w.state for w in dl} == {s for i, s in enumerate(a.states)
                                     if reach[i] and s not in out and s not in a.marked}
    # Every deadlock is a blocking state.
    assert {w.state for w in dl} <= {w.state for w in blk}


def test_witness_limit_keeps_the_count_exact():
    a = des_auv.Automaton(["q0", "q1", "q2", "q3"], ["a", "b", "c"],
                          [("q0", "a", "q1"), ("q0", "b", "q2"), ("q0", "c", "q3")], "q0", [])
    count, wits = deadlock_states(a, limit=2)
    assert count == 3 and [w.state for w in wits] == ["q1", "q2"]


faudes = oracle("faudes", "libFAUDES oracle: pip install faudes")


@given(automata(max_states=12, max_events=4))
def test_trim_equals_libfaudes(a):
    g = to_faudes(a)
    g.Trim()
    t = des_auv.trim(a)
    ours = lists(to_faudes(t)) if t.marked else None
    theirs = lists(g)
    if ours is None:
        assert theirs["states"] == set()  # libFAUDES leaves an empty generator
    else:
        assert ours["states"] == theirs["states"]
        assert ours["transitions"] == theirs["transitions"]


@given(automata(max_states=12, max_events=4))
def test_blocking_states_equal_libfaudes(a):
    _, ours = blocking_states(a)
    assert {w.state for w in ours} == blocking_names(to_faudes(a))
    assert (not ours) == faudes.IsNonblocking(to_faudes(a))
