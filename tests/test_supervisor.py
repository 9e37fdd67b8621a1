"""The supervisor as data, its closed loop, verification and synthesis on the paper."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import des_auv
from des_auv import DesError, SpecError
from des_auv.algorithms.compose import component_states
from des_auv.algorithms.patterns import pattern_monitor, pattern_spec
from des_auv.algorithms.reach import coreachable_mask
from des_auv.supervisor import closed_loop, load_supervisor
from des_auv.verify import PROPERTY_NAMES, verify
from tests.conftest import SPECS

PATTERN = ["s12", "s24", "s41"]


@pytest.fixture(scope="module")
def M():
    return load_supervisor(SPECS / "M.yaml")


@pytest.fixture(scope="module")
def loop(M, Gc):
    return closed_loop(Gc, M)


def test_M_on_Gc_verifies(M, Gc):
    rep = verify(Gc, M)
    assert rep.ok and set(rep.properties) == set(PROPERTY_NAMES)
    j = rep.to_json()
    assert j["ok"] is True and all(p["holds"] for p in j["properties"].values())


def test_G_alone_fails_livelock_bounded_with_the_papers_string(G):
    for k in (1, 2, 3):
        rep = verify(G, pattern=PATTERN, bound=k)
        p = rep.properties["livelock_bounded"]
        assert not p.holds and list(p.witness) == PATTERN * (k + 1)
        assert [n for n, r in rep.properties.items() if not r.holds] == ["livelock_bounded"]


def test_closed_loop_is_an_ordinary_automaton(loop, tmp_path: Path):
    assert loop.initial == "S1.X1.trap0.wander0"
    names, digits = component_states(loop)
    assert names == ("Gc", "F", "trap", "wander")
    rep = des_auv.check(loop, ["s01"])
    assert rep.blocking_count == 0 and rep.deadlock_count == 0
    des_auv.save(loop, tmp_path / "loop.gen")
    back = des_auv.load(tmp_path / "loop.gen")
    assert back.n_states == loop.n_states and set(back.transitions) == set(loop.transitions)


def _variant(tmp_path: Path, old: str, new: str) -> Path:
    text = (SPECS / "M.yaml").read_text().replace(old, new)
    assert text != (SPECS / "M.yaml").read_text()
    for f in ("F.yaml", "Gc.yaml"):
        (tmp_path / f).write_text((SPECS / f).read_text())
    p = tmp_path / "M.yaml"
    p.write_text(text)
    return p


def test_a_detector_that_never_wakes_lets_the_cycle_return(tmp_path, Gc):
    sup = load_supervisor(_variant(tmp_path, "wake: s01\n", ""))
    p = verify(Gc, sup).properties["livelock_bounded"]
    assert not p.holds
    w = [e for e in p.witness if e in Gc.events]  # σm41 may fall inside a round
    assert "s01" in w and w[-9:] == PATTERN * 3  # after a replanning, three rounds again


def test_a_bound_above_the_detector_is_not_enough(tmp_path, Gc):
    sup = load_supervisor(_variant(tmp_path, "    bound: 2\n    reason: the paper's",
                                   "    bound: 3\n    reason: the paper's"))
    p = verify(Gc, sup).properties["livelock_bounded"]
    assert not p.holds and list(p.witness) == PATTERN * 3


def test_withholding_planning_blocks(tmp_path, Gc):
    sup = load_supervisor(_variant(tmp_path, "enable: [s10, s40, s50, s80, s01]",
                                   "enable: [s01]"))
    rep = verify(Gc, sup)
    assert not rep.properties["nonblocking"].holds
    assert rep.properties["nonblocking"].state is not None


def test_reset_from_the_wrong_event_is_caught(tmp_path, Gc):
    sup = load_supervisor(_variant(tmp_path, "sm34: {event: s01,", "sm34: {event: s40,"))
    p = verify(Gc, sup).properties["reset"]
    assert not p.holds and "not S1" in p.detail


def test_admissibility_catches_a_disabled_uncontrollable_event(Gc):
    from des_auv.verify import _admissible

    # A "supervisor" that refuses Σ12 once Σ13 has happened.
    r = des_auv.Automaton(["a", "b"], [Gc.event("s12"), Gc.event("s13")],
                          [("a", "s12", "a"), ("a", "s13", "b")], "a", ["a", "b"], name="R")
    bad = des_auv.parallel(Gc, r)
    p = _admissible(Gc, bad)
    assert not p.holds and p.witness[-1] == "s12"


@pytest.mark.parametrize(("old", "new", "message"), [
    ("  X4:\n    enable: []", "  X5:\n    enable: []", "control names 'X5', which is not a "
     "state of F"),
    ("enable: [s41, s51,", "enable: [s12, s51,", "control of X1 lists 's12', which is "
     "uncontrollable in Gc"),
    ("sm41: {internal: true,", "sm99: {internal: true,", "feedback names 'sm99', which is not "
     "an event of F"),
    ("detector: wander\n", "detector: wobble\n", "feedback of sm12 names unknown "
     "detector 'wobble'"),
    ("    bound: 3\n", "    bound: zero\n", "detector wander: bound must be a whole number, "
     "not a string 'zero'"),
    ("    bound: 3\n", "    bound: 0\n", "detector wander: bound must be >= 1, not 0"),
    ("    bound: 3\n", "    bound: 100000000\n", "detector wander: a pattern of 2 events "
     "repeated 100000000 times is longer than the limit"),
])
def test_bad_supervisor_specs(tmp_path, Gc, old, new, message):
    path = _variant(tmp_path, old, new)
    with pytest.raises((SpecError, DesError), match=message):
        closed_loop(Gc, load_supervisor(path))


# ------------------------------------------------------------- strings of the closed loop
@st.composite
def loop_runs(draw, loop_aut):
    q, s = loop_aut.initial_index, []
    for _ in range(draw(st.integers(0, 40))):
        succ = loop_aut.successors(q)
        e, q = succ[draw(st.integers(0, len(succ) - 1))]
        s.append(loop_aut.events[e])
    return s


def test_every_loop_string_keeps_the_properties(loop, Gc, M):
    co = coreachable_mask(loop)
    mon = pattern_monitor(loop.event_objects, PATTERN, M.livelock_bound + 1, M.interventions,
                          [e for e in loop.events if e not in Gc.events
                           and e not in M.interventions])

    @given(loop_runs(loop))
    @settings(max_examples=300, deadline=None)
    def prop(s):
        q = loop.run(s)
        assert q is not None
        assert co[q] and loop.successors(q)  # nonblocking, no deadlock
        gc_part = [e for e in s if e in Gc.events]
        assert Gc.run(gc_part) is not None  # the loop only does what Gc can
        assert mon.states[mon.run(s)] != "matched"  # no (Σ12 Σ24 Σ41)^3 unchecked

    prop()


def test_strings_repeating_the_pattern_k_plus_1_times_are_rejected(loop, M):
    @given(loop_runs(loop))
    @settings(max_examples=300, deadline=None)
    def prop(s):
        assert loop.run(s + PATTERN * (M.livelock_bound + 1)) is None

    prop()


# ------------------------------------------------------------------------ synthesis
def _uncontrollable(a, names):
    return a.with_changes(events=[des_auv.Event(e.name, e.controllable and e.name not in names,
                                                e.observable, e.label, e.reason)
                                  for e in a.event_objects])


def test_synthesis_on_the_paper(G, Gc, M):
    spec_g = pattern_spec(G.event_objects, PATTERN, 2)
    sup_g = des_auv.synthesize(G, spec_g)
    assert not sup_g.empty and des_auv.is_controllable(G, sup_g.supervisor)
    # It withholds Σ41 after two rounds, nothing else.
    h = des_auv.parallel(G, spec_g)
    assert set(h.transitions) - set(sup_g.supervisor.transitions) == set()
    sup = sup_g.supervisor
    after_two = sup.state_index("S4.c8")  # two rounds and Σ12 Σ24 of the third matched
    assert "s41" not in {sup.events[e] for e, _ in sup.successors(after_two)}
    assert {sup.events[e] for e, _ in sup.successors(after_two)} == {"s42", "s46"}
    unc_g = _uncontrollable(G, set(G.events))
    assert des_auv.synthesize(unc_g, pattern_spec(unc_g.event_objects, PATTERN, 2)).empty
    unc_gc = _uncontrollable(Gc, set(G.events))
    syn = des_auv.synthesize(unc_gc, pattern_spec(unc_gc.event_objects, PATTERN, 2))
    assert syn.empty and "blocking" in syn.removed
    # M's closed loop, seen on Gc's events, lies inside supcon; not the other way round.
    sup_gc = des_auv.supcon(Gc, pattern_spec(Gc.event_objects, PATTERN, 2))
    loop_on_gc = des_auv.project(closed_loop(Gc, M), Gc.events)
    assert des_auv.language_included(loop_on_gc, sup_gc)
    back = des_auv.language_included(sup_gc, loop_on_gc)
    assert not back and back.counterexample == ("s10", "s01")
