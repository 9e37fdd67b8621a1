from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import des_auv
from des_auv import Automaton, Event
from des_auv.algorithms.reach import subautomaton
from tests.conftest import oracle
from tests.strategies import automata
from testsupport.faudes_oracle import to_faudes
from testsupport.transfer_line import plant_and_spec as transfer_line


@st.composite
def plant_and_spec(draw, max_states: int = 5):
    g = draw(automata(max_states=max_states, max_events=3))
    k = draw(automata(max_states=max_states, max_events=3))
    evs = [g.event(e) for e in k.events if e in g.events]
    k = Automaton(k.states, evs, [t for t in k.transitions if t[1] in g.events], k.initial,
                  k.marked, name="K")
    return g, k


@pytest.mark.parametrize("n", [2, 3, 4, 5])
def test_transfer_line_supervisor_size(n):
    plant, spec = transfer_line(n)
    sup = des_auv.supcon(plant, spec)
    assert sup.n_states == 2 * 3 ** (n - 1)
    assert des_auv.is_controllable(plant, sup) and des_auv.is_nonblocking(sup)


@given(plant_and_spec())
def test_supcon_laws(case):
    g, k = case
    syn = des_auv.synthesize(g, k)
    sup = syn.supervisor
    h = des_auv.parallel(g, k)
    assert des_auv.language_included(sup, h)  # contained in the specification
    if syn.empty:
        assert sup.n_transitions == 0 and not sup.marked
        assert "empty" in syn.reason
        return
    assert des_auv.is_controllable(g, sup)
    assert des_auv.is_nonblocking(sup) and des_auv.is_trim(sup)
    again = des_auv.supcon(g, sup)  # idempotent
    assert des_auv.language_equal(again, sup)


@given(plant_and_spec(max_states=3))
@settings(max_examples=80)
def test_every_controllable_nonblocking_subautomaton_is_inside_supcon(case):
    g, k = case
    h = des_auv.parallel(g, k)
    assume(h.n_states <= 9)
    sup = des_auv.supcon(g, k)
    others = [q for q in range(h.n_states) if q != h.initial_index]
    for r in range(len(others) + 1):
        for subset in itertools.combinations(others, r):
            keep = np.zeros(h.n_states, dtype=bool)
            keep[[h.initial_index, *subset]] = True
            cand = des_auv.trim(subautomaton(h, keep))
            if not cand.marked:
                continue
            if des_auv.is_controllable(g, cand) and des_auv.is_nonblocking(cand):
                assert des_auv.language_included(cand, sup), (cand.transitions, sup.transitions)


@given(plant_and_spec())
def test_controllability_witness(case):
    g, k = case
    c = des_auv.controllability(g, k)
    if c.holds:
        return
    h = des_auv.parallel(g, des_auv.selfloop(k, [e for e in g.event_objects
                                                 if e.name not in k.events]))
    assert h.run(c.string) is not None  # the string is in the closed-loop language
    assert not g.event(c.event).controllable
    qg = g.run(c.string)
    assert qg is not None and g.step(qg, g.event_index(c.event)) is not None
    assert h.run([*c.string, c.event]) is None


faudes = oracle("faudes", "libFAUDES oracle: pip install faudes")


@given(plant_and_spec())
def test_supcon_equals_libfaudes(case):
    g, k = case
    fg, fk = to_faudes(g), to_faudes(k)
    faudes.InvProject(fk, fg.Alphabet())
    r = faudes.System()
    faudes.SupCon(fg, fk, r)
    ours = des_auv.supcon(g, k)
    assert faudes.LanguageEquality(r, to_faudes(ours))
    if ours.n_states == 0:  # the empty supervisor is the empty automaton, as libFAUDES's
        assert r.Size() == 0
    rc = faudes.System(r)
    faudes.PrefixClosure(rc)
    oc = to_faudes(ours)
    faudes.PrefixClosure(oc)
    if ours.marked:
        assert faudes.LanguageEquality(rc, oc)


@given(plant_and_spec())
def test_controllability_and_nonblocking_verdicts_equal_libfaudes(case):
    g, k = case
    fg = to_faudes(g)
    h = des_auv.trim(des_auv.parallel(g, des_auv.selfloop(
        k, [e for e in g.event_objects if e.name not in k.events])))
    fh = to_faudes(h)
    assert des_auv.is_controllable(g, h) == faudes.IsControllable(fg, fh)
    assert des_auv.is_nonblocking(g) == faudes.IsNonblocking(fg)


# ------------------------------------------- controllability taken from the plant
def _plant_and_silent_spec():
    plant = Automaton(["1", "2", "3"], [Event("a", controllable=True), Event("b"),
                                        Event("c", controllable=True)],
                      [("1", "a", "2"), ("2", "b", "3"), ("3", "c", "1"), ("2", "c", "1")],
                      "1", ["1"], name="plant")
    # As libFAUDES users write specs: a plain generator, every event uncontrollable.
    spec = Automaton(["x", "y"], [Event("a"), Event("b")], [("x", "a", "y"), ("y", "b", "x")],
                     "x", ["x"], name="spec")
    return plant, spec


def test_a_spec_without_controllable_events_takes_them_from_the_plant():
    plant, spec = _plant_and_silent_spec()
    syn = des_auv.synthesize(plant, spec)
    assert syn.notes == ["the specification 'spec' declares no controllable event: "
                         "controllability is taken from the plant 'plant'"]
    assert syn.supervisor.controllable == {"a", "c"}
    # the same supervisor as with the attributes copied by hand
    fixed = spec.with_changes(events=[plant.event(e) for e in spec.events])
    assert des_auv.language_equal(syn.supervisor, des_auv.supcon(plant, fixed))


def test_conflicting_attributes_are_the_plants_and_said():
    plant, spec = _plant_and_silent_spec()
    spec = spec.with_changes(events=[Event("a", controllable=True),
                                     Event("b", controllable=True)])
    syn = des_auv.synthesize(plant, spec)
    assert syn.notes == ["attributes are the plant's: b (controllable in the spec, "
                         "uncontrollable in the plant)"]
    assert "b" not in syn.supervisor.controllable


def test_silent_spec_agrees_with_libfaudes():
    faudes = pytest.importorskip("faudes")
    plant, spec = _plant_and_silent_spec()
    g = to_faudes(plant)
    k = faudes.Generator()  # a plain generator: no attributes at all
    for e in spec.events:
        k.InsEvent(e)
    for s in spec.states:
        k.InsState(s)
    k.SetInitState(spec.initial)
    for s in spec.marked:
        k.SetMarkedState(s)
    for s, e, d in spec.transitions:
        k.SetTransition(s, e, d)
    k.InsEvent("c")  # libFAUDES wants equal alphabets: c is free in the spec
    for s in spec.states:
        k.SetTransition(s, "c", s)
    r = faudes.Generator()
    faudes.SupCon(g, k, r)
    ours = to_faudes(des_auv.supcon(plant, spec))
    assert faudes.LanguageEquality(r, ours)


def test_cli_synth_says_where_controllability_came_from(tmp_path, capsys):
    plant, spec = _plant_and_silent_spec()
    des_auv.save(plant, tmp_path / "p.gen")
    des_auv.save(spec, tmp_path / "s.gen")
    from des_auv.cli import main

    assert main(["synth", str(tmp_path / "p.gen"), str(tmp_path / "s.gen")]) == 0
    out = capsys.readouterr().out
    assert "note: the specification 'spec' declares no controllable event: " \
           "controllability is taken from the plant 'plant'" in out
    assert main(["synth", str(tmp_path / "p.gen"), str(tmp_path / "s.gen"), "--json"]) == 0
    import json

    assert json.loads(capsys.readouterr().out)["notes"]
