from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given

from des_auv import Automaton, Event, Progress, State, ValidationError
from tests.strategies import automata, automaton_and_string


def machine() -> Automaton:
    return Automaton(
        [State("idle", "waiting"), "busy", "down"],
        [Event("a", controllable=True), "b", Event("c", controllable=True),
         Event("d", controllable=True)],
        [("idle", "a", "busy"), ("busy", "b", "down"), ("busy", "d", "idle"),
         ("down", "c", "idle")],
        "idle",
        ["idle"],
        name="machine",
    )


def test_names_at_the_edge():
    m = machine()
    assert m.states == ("idle", "busy", "down")
    assert m.events == ("a", "b", "c", "d")
    assert m.initial == "idle"
    assert m.marked == {"idle"}
    assert m.controllable == {"a", "c", "d"}
    assert m.uncontrollable == {"b"}
    assert set(m.transitions) == {("idle", "a", "busy"), ("busy", "b", "down"),
                                  ("busy", "d", "idle"), ("down", "c", "idle")}
    assert m.state_labels == ("waiting", None, None)
    assert (m.n_states, m.n_events, m.n_transitions) == (3, 4, 4)


def test_integer_form_is_sorted_csr():
    m = machine()
    assert m.src.dtype == np.int32 and m.indptr.tolist() == [0, 1, 3, 4]
    assert m.successors(1) == [(1, 2), (3, 0)]
    assert m.step(1, 3) == 0 and m.step(0, 1) is None
    assert m.run(["a", "b", "c"]) == 0
    assert m.run(["b"]) is None
    assert m.run(["zz"]) is None


def test_immutable():
    m = machine()
    with pytest.raises(AttributeError):
        m.name = "x"  # type: ignore[misc]
    with pytest.raises(ValueError):
        m.src[0] = 2


@pytest.mark.parametrize(
    ("kwargs", "message", "kind", "index"),
    [
        (dict(transitions=[("idle", "a", "busy"), ("idle", "a", "down")]),
         "nondeterministic: state 'idle' has two transitions on event 'a' "
         "(to 'busy' and to 'down')", "transition", 1),
        (dict(transitions=[("idle", "s99", "busy")]),
         "transition uses unknown event 's99'", "transition", 0),
        (dict(transitions=[("idle", "a", "nowhere")]),
         "transition uses unknown state 'nowhere' as its target state", "transition", 0),
        (dict(transitions=[("nowhere", "a", "idle")]),
         "transition uses unknown state 'nowhere' as its source state", "transition", 0),
        (dict(states=["idle", "busy", "idle"]), "duplicate state name 'idle'", "state", 2),
        (dict(events=["a", "a"]), "duplicate event name 'a'", "event", 1),
        (dict(events=["a", Event("a", controllable=True)]),
         "event 'a' declared twice with different attributes (controllable false vs true, "
         "observable true vs true)", "event", 1),
        (dict(initial="zz"), "initial state 'zz' is not a declared state", "initial", None),
        (dict(marked=["zz"]), "marked state 'zz' is not a declared state", "marked", 0),
        (dict(transitions=[("idle", "a", "busy"), ("idle", "a", "busy")]),
         "transition (idle, a, busy) is listed twice", "transition", 1),
        (dict(progress=Progress(frozenset({"zz"}))), "progress event 'zz' is not a declared "
         "event", "progress", 0),
    ],
)
def test_validation_names_the_culprit(kwargs, message, kind, index):
    base = dict(states=["idle", "busy", "down"], events=["a", "b"], transitions=[],
                initial="idle", marked=[])
    base.update(kwargs)
    with pytest.raises(ValidationError) as ei:
        Automaton(**base)
    assert str(ei.value) == message
    assert ei.value.kind == kind and ei.value.index == index


def test_the_empty_automaton_is_a_value():
    e = Automaton.empty([Event("a")], name="nothing")
    assert (e.n_states, e.initial, e.initial_names, e.is_empty) == (0, None, [], True)
    assert Automaton.from_arrays([], [Event("a")], [], [], [], None, np.zeros(0, bool),
                                 name="nothing") == e
    with pytest.raises(ValidationError, match="initial state index out of range"):
        Automaton.from_arrays([], [], [], [], [], 0, np.zeros(0, bool))
    no_init = Automaton(["p", "q"], ["a"], [("p", "a", "q")], None)
    assert no_init.is_empty and no_init.initial is None and no_init.run(["a"]) is None


def test_nondeterminism_is_declared_and_carried():
    with pytest.raises(ValidationError, match="nondeterministic: state 'p' has two"):
        Automaton(["p", "q"], ["a"], [("p", "a", "q"), ("p", "a", "p")], "p")
    n = Automaton(["p", "q"], ["a"], [("p", "a", "q"), ("p", "a", "p")], ["p", "q"],
                  deterministic=False)
    assert not n.deterministic and n.initial_names == ["p", "q"]
    from des_auv import NondeterminismError

    with pytest.raises(NondeterminismError, match="2 initial states"):
        n.initial_index  # noqa: B018
    with pytest.raises(NondeterminismError, match="has two transitions on event 'a'"):
        Automaton(["p", "q"], ["a"], [("p", "a", "q"), ("p", "a", "p")], "p",
                  deterministic=False).delta_table()
    # Declared nondeterministic but deterministic in fact: it is deterministic.
    d = Automaton(["p"], ["a"], [("p", "a", "p")], "p", deterministic=False)
    assert d.deterministic


def test_from_arrays_range_checked():
    with pytest.raises(ValidationError, match="out-of-range target state"):
        Automaton.from_arrays(["a"], [Event("x")], [0], [0], [5], 0, [0])


def test_equality_and_with_changes():
    m = machine()
    assert m == machine()
    r = m.with_changes(name="other")
    assert r != m and r.name == "other" and r.transitions == m.transitions


@given(automaton_and_string())
def test_run_agrees_with_stepping_names(case):
    a, s = case
    q = a.initial
    table = {(x, e): y for x, e, y in a.transitions}
    for e in s:
        q = table.get((q, e))
        if q is None:
            break
    got = a.run(s)
    assert (got is None and q is None) or (got is not None and a.states[got] == q)


@given(automata())
def test_csr_matches_transitions(a):
    for q in range(a.n_states):
        row = [(a.events[e], a.states[d]) for e, d in a.successors(q)]
        expect = sorted((e, d) for s, e, d in a.transitions if s == a.states[q])
        assert sorted(row) == expect
    assert list(a.ev[a.indptr[0]:a.indptr[1]]) == sorted(a.ev[a.indptr[0]:a.indptr[1]])
