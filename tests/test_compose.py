from __future__ import annotations

import itertools

import pytest
from hypothesis import given, settings

import des_auv
from des_auv import Automaton, DesError, Event
from des_auv.algorithms.compose import component_states
from tests.conftest import oracle
from tests.strategies import automata
from testsupport.faudes_oracle import to_faudes


def shuffle(a: Automaton, b: Automaton) -> set[tuple[tuple[str, str], str, tuple[str, str]]]:
    """Reference parallel composition by definition, from the name triples."""
    ta = {(s, e): d for s, e, d in a.transitions}
    tb = {(s, e): d for s, e, d in b.transitions}
    events = list(dict.fromkeys([*a.events, *b.events]))
    start = (a.initial, b.initial)
    seen, todo, out = {start}, [start], set()
    while todo:
        p, q = todo.pop()
        for e in events:
            np_ = ta.get((p, e)) if e in a.events else p
            nq = tb.get((q, e)) if e in b.events else q
            if np_ is None or nq is None:
                continue
            out.add(((p, q), e, (np_, nq)))
            if (np_, nq) not in seen:
                seen.add((np_, nq))
                todo.append((np_, nq))
    return out


def renamed(a: Automaton, prefix: str) -> Automaton:
    return Automaton([prefix + s for s in a.states], a.event_objects,
                     [(prefix + s, e, prefix + d) for s, e, d in a.transitions],
                     prefix + a.initial, [prefix + m for m in a.marked], name=prefix)


def triples_of(h: Automaton) -> set:
    _, digits = component_states(h)
    return {(tuple(digits[s]), h.events[e], tuple(digits[d]))
            for s, e, d in zip(h.src.tolist(), h.ev.tolist(), h.dst.tolist(), strict=True)}


@given(automata(max_states=5, max_events=3), automata(max_states=5, max_events=3))
def test_parallel_matches_the_definition(a, b):
    b = Automaton(b.states, [Event(e.replace("e", "f") if int(e[1:]) % 2 else e,
                                   controllable=b.event(e).controllable) for e in b.events],
                  [(s, e.replace("e", "f") if int(e[1:]) % 2 else e, d)
                   for s, e, d in b.transitions], b.initial, b.marked)
    b = _align_attrs(a, b)
    a, b = renamed(a, "a"), renamed(b, "b")
    h = des_auv.parallel(a, b)
    expect = shuffle(a, b)
    got = {((h.states[s].split(".")[0], h.states[s].split(".")[1]), h.events[e],
            (h.states[d].split(".")[0], h.states[d].split(".")[1]))
           for s, e, d in zip(h.src.tolist(), h.ev.tolist(), h.dst.tolist(), strict=True)}
    assert got == expect
    assert h.initial == f"{a.initial}.{b.initial}"
    for s in h.states:
        p, q = s.split(".")
        assert (s in h.marked) == (p in a.marked and q in b.marked)


def _align_attrs(a: Automaton, b: Automaton) -> Automaton:
    """Give b's events a's attributes where they share a name."""
    evs = [a.event(e) if e in a.events else b.event(e) for e in b.events]
    return Automaton(b.states, evs, b.transitions, b.initial, b.marked, name=b.name)


@given(automata(max_states=4, max_events=2), automata(max_states=4, max_events=2),
       automata(max_states=4, max_events=2))
@settings(max_examples=60)
def test_parallel_commutative_and_associative_up_to_naming(a, b, c):
    b, c = _align_attrs(a, b), _align_attrs(a, _align_attrs(b, c))
    ab, ba = des_auv.parallel(a, b), des_auv.parallel(b, a)
    assert des_auv.language_equal(ab, ba)
    assert des_auv.language_equal(ab, ba, marked=False)
    left = des_auv.parallel(des_auv.parallel(a, b), c)
    right = des_auv.parallel(a, des_auv.parallel(b, c))
    flat = des_auv.parallel(a, b, c)
    for x, y in itertools.combinations([left, right, flat], 2):
        assert des_auv.language_equal(x, y) and des_auv.language_equal(x, y, marked=False)
    assert left.n_states == right.n_states == flat.n_states


def test_names_and_components_recoverable(G):
    F = des_auv.load("specs/F.yaml")
    h = des_auv.parallel(G, F)
    assert h.initial == "S1.X1"
    names, digits = component_states(h)
    assert names == ("G", "F")
    q = h.state_index("S4.X1")
    assert (G.states[digits[q, 0]], F.states[digits[q, 1]]) == ("S4", "X1")
    assert h.state_labels[q] == "holding-distance / idle"
    assert h.n_states == 8 * 5  # disjoint alphabets: every pair is reachable


def test_product_keeps_common_events_only():
    a = Automaton(["p", "q"], ["x", "y"], [("p", "x", "q"), ("q", "y", "p")], "p", ["p"])
    b = Automaton(["r"], ["x", "z"], [("r", "x", "r"), ("r", "z", "r")], "r", ["r"])
    h = des_auv.product(a, b)
    assert h.events == ("x",) and h.transitions == [("p.r", "x", "q.r")]


def test_selfloop_is_inverse_projection():
    a = Automaton(["p", "q"], ["x"], [("p", "x", "q")], "p", ["q"])
    s = des_auv.selfloop(a, ["y"])
    assert set(s.transitions) == {("p", "x", "q"), ("p", "y", "p"), ("q", "y", "q")}
    assert des_auv.selfloop(a, ["x"]) is a


def test_attribute_clash_is_an_error():
    a = Automaton(["p"], [Event("x", controllable=True)], [], "p")
    b = Automaton(["q"], [Event("x")], [], "q")
    with pytest.raises(DesError, match="event 'x' is controllable in .* but uncontrollable"):
        des_auv.parallel(a, b)


faudes = oracle("faudes", "libFAUDES oracle: pip install faudes")


@given(automata(max_states=6, max_events=3), automata(max_states=6, max_events=3))
def test_parallel_sizes_and_languages_equal_libfaudes(a, b):
    b = _align_attrs(a, renamed(b, "b"))
    a = renamed(a, "a")
    r = faudes.System()
    faudes.Parallel(to_faudes(a), to_faudes(b), r)
    ours = des_auv.parallel(a, b)
    r.Accessible()
    assert r.Size() == ours.n_states and r.TransRelSize() == ours.n_transitions
    assert faudes.LanguageEquality(r, to_faudes(ours))
