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
    assert loop.initial == "S1.X1.trap0.wander0.budget0"
    names, digits = component_states(loop)
    assert names == ("Gc", "F", "trap", "wander", "budget")
    rep = des_auv.check(loop, ["sg"])
    assert rep.blocking_count == 0 and rep.deadlock_count == 0
    des_auv.save(loop, tmp_path / "loop.gen")
    back = des_auv.load(tmp_path / "loop.gen")
    assert back.n_states == loop.n_states and set(back.transitions) == set(loop.transitions)


def _variant(tmp_path: Path, old: str, new: str) -> Path:
    text = (SPECS / "M.yaml").read_text().replace(old, new)
    assert text != (SPECS / "M.yaml").read_text()
    for f in ("F.yaml", "Gc.yaml", "G.yaml"):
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
    sup = load_supervisor(_variant(tmp_path, "    bound: 2\n    interleaved",
                                   "    bound: 3\n    interleaved"))
    p = verify(Gc, sup).properties["livelock_bounded"]
    assert not p.holds and list(p.witness) == PATTERN * 3


def test_withholding_planning_blocks(tmp_path, Gc):
    # X3 may neither order planning (Σ10 …) nor back off into it (Σ19 … Σ90)
    sup = load_supervisor(_variant(tmp_path, "enable: [s10, s40, s50, s80, s01, s19, s29, "
                                   "s39, s49, s59, s69, s79, s89, s90]", "enable: [s01]"))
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
    ("  X4:\n    enable: []", "  X6:\n    enable: []", "control names 'X6', which is not a "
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
        if not succ:  # the safe end (SR, X5): the episode is over
            break
        e, q = succ[draw(st.integers(0, len(succ) - 1))]
        s.append(loop_aut.events[e])
    return s


def test_every_loop_string_keeps_the_properties(loop, Gc, M):
    co = coreachable_mask(loop)
    mon = pattern_monitor(loop.event_objects, PATTERN, M.livelock_bound + 1, M.interventions,
                          [e for e in loop.events if e not in Gc.events
                           and e not in M.interventions], interleaved=HANDOVERS)

    @given(loop_runs(loop))
    @settings(max_examples=300, deadline=None)
    def prop(s):
        q = loop.run(s)
        assert q is not None
        assert co[q] and (loop.successors(q) or loop.marked_mask[q])  # nonblocking, no deadlock
        gc_part = [e for e in s if e in Gc.events]
        assert Gc.run(gc_part) is not None  # the loop only does what Gc can
        assert mon.states[mon.run(s)] != "matched"  # no (Σ12 Σ24 Σ41)^3 unchecked

    prop()


def test_strings_repeating_the_pattern_k_plus_1_times_are_rejected(loop, M):
    @given(loop_runs(loop), st.lists(st.booleans(), min_size=3, max_size=3))
    @settings(max_examples=300, deadline=None)
    def prop(s, handover):
        # each cycle as the paper writes it, or with emergency-yaw and holding-distance
        # handing over once (S2 → S4 → S2 → S4) as a U-trap showed
        cycles = [WITH_HANDOVER if h else PATTERN for h in handover]
        assert loop.run(s + [e for c in cycles[:M.livelock_bound + 1] for e in c]) is None

    prop()


HANDOVERS = ["s24", "s42"]
WITH_HANDOVER = ["s12", "s24", "s42", "s24", "s41"]
SEEN_IN_A_U_TRAP = PATTERN + WITH_HANDOVER + PATTERN  # u_trap_2026_86: M watched 25 of these


def test_M_reads_the_cycle_through_the_handovers(M):
    assert M.livelock_interleaved == tuple(HANDOVERS)
    assert M.detectors["trap"].interleaved == tuple(HANDOVERS)


def test_a_trap_detector_read_only_in_a_row_misses_the_handover_cycle(tmp_path, Gc):
    """The paper's pattern read strictly in a row (M before this change) lets the cycle
    with a hand-over go by: verify finds the string the U-trap showed."""
    path = _variant(tmp_path, "    bound: 2\n    interleaved: [s24, s42]\n    reason: >-\n"
                    "      the paper's", "    bound: 2\n    reason: >-\n      the paper's")
    rep = verify(Gc, load_supervisor(path))
    p = rep.properties["livelock_bounded"]
    assert not p.holds and "s42" in p.witness
    assert [n for n, r in rep.properties.items() if not r.holds] == ["livelock_bounded"]
    assert closed_loop(Gc, load_supervisor(path)).run(SEEN_IN_A_U_TRAP) is not None
    # … which M itself does not let through without intervening
    assert closed_loop(Gc, load_supervisor(SPECS / "M.yaml")).run(SEEN_IN_A_U_TRAP) is None


@pytest.mark.parametrize(("old", "new", "message"), [
    ("    interleaved: [s24, s42]\n    reason: >-\n      the paper's",
     "    interleaved: [s24, s99]\n    reason: >-\n      the paper's",
     "detector trap: interleaved event 's99' is not an event of Gc"),
    ("  bound: 2\n  interleaved: [s24, s42]\ninterventions_bounded",
     "  bound: 2\n  interleaved: [s98]\ninterventions_bounded",
     "livelock interleaved event 's98' is not an event of Gc"),
    ("    interleaved: [s24, s42]\n    reason: >-\n      the paper's",
     "    interleaved: s24\n    reason: >-\n      the paper's",
     "interleaved"),
])
def test_bad_interleaved_events(tmp_path, Gc, old, new, message):
    path = _variant(tmp_path, old, new)
    with pytest.raises((SpecError, DesError), match=message):
        closed_loop(Gc, load_supervisor(path))
        verify(Gc, load_supervisor(path))


def test_an_ambiguous_interleaving_names_the_line(tmp_path, Gc):
    path = _variant(tmp_path, "    pattern: [s12, s24, s41]\n    bound: 2\n    interleaved: "
                    "[s24, s42]", "    pattern: [s41, s24, s41, s41, s24, s41]\n    bound: 1"
                    "\n    interleaved: [s24]")
    with pytest.raises(SpecError, match=r"M\.yaml:\d+: detector trap: .*two ways"):
        load_supervisor(path)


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
    assert syn.empty and all(k == "blocking" or k.startswith("uncontrollable ")
                             for k in syn.removed)
    # M's closed loop, seen on Gc's events, lies inside supcon; not the other way round.
    sup_gc = des_auv.supcon(Gc, pattern_spec(Gc.event_objects, PATTERN, 2))
    loop_on_gc = des_auv.project(closed_loop(Gc, M), Gc.events)
    assert des_auv.language_included(loop_on_gc, sup_gc)
    back = des_auv.language_included(sup_gc, loop_on_gc)
    # supcon lets the vehicle leave for planning at once (and surface from there)
    assert not back and back.counterexample == ("s10", "s0r")


# ------------------------------------------------------ interventions bounded (issue 12)
PAPER_M = Path(__file__).parent / "data" / "m_paper"


def test_the_first_M_intervenes_for_ever():
    gc = des_auv.load(PAPER_M / "Gc.yaml")
    rep = verify(gc, load_supervisor(PAPER_M / "M.yaml"))
    p = rep.properties["interventions_bounded"]
    assert not p.holds and p.lasso is not None
    prefix, cycle = p.lasso
    assert "sm12" in cycle or "sm13" in cycle  # an intervention on the cycle …
    assert "s01" in cycle  # … handing a path over, which is not progress
    assert "not progress: Σ01 (the supervisor's own)" in p.detail
    assert [n for n, r in rep.properties.items() if not r.holds] == ["interventions_bounded"]
    # the lasso is a run of the loop, and its cycle returns where it started
    loop = closed_loop(gc, load_supervisor(PAPER_M / "M.yaml"))
    q = loop.run(list(prefix))
    assert q is not None and loop.run(list(cycle), q) == q
    j = rep.to_json()["properties"]["interventions_bounded"]
    assert j["lasso"] == {"prefix": list(prefix), "cycle": list(cycle)}


def test_M_bounds_its_interventions(M, Gc, loop):
    p = verify(Gc, M).properties["interventions_bounded"]
    assert p.holds and "σm12, σm13, σm32 (Σ0f)" in p.detail and "(Σg)" in p.detail
    # the budget: ten interventions without Σg end in X5, surface and report
    names, digits = component_states(loop)
    assert any(s.startswith("SR.X5") for s in loop.states)
    assert loop.marked_mask[[i for i, s in enumerate(loop.states)
                             if s.startswith("SR.X5")]].all()


def test_a_budget_the_supervisor_resets_itself_does_not_bound(tmp_path, Gc):
    sup = load_supervisor(_variant(tmp_path, "    reset: [sg]\n", "    reset: [sg, s01]\n"))
    p = verify(Gc, sup).properties["interventions_bounded"]
    assert not p.holds and p.lasso is not None and "s01" in p.lasso[1]


def test_the_supervisors_own_order_is_not_progress(tmp_path, Gc):
    sup = load_supervisor(_variant(tmp_path, "  progress: [sg]\n", "  progress: [sg, s01]\n"))
    p = verify(Gc, sup).properties["interventions_bounded"]
    assert p.holds and "not progress: Σ01 (the supervisor's own)" in p.detail


def test_counter_automaton_counts_resets_and_alarms(M, Gc):
    from des_auv.supervisor import counter_automaton

    F = M.automaton
    c = counter_automaton(Gc, M, M.detectors["budget"], [F.event("sm25"), F.event("sm35")])
    assert c.states == (*(f"budget{i}" for i in range(10)), "budget!", "budget*")  # bound 10
    assert c.states[c.run(["sm12", "s0f", "sg"])] == "budget0"  # Σg clears it
    nine = ["sm12", "sm13", "s0f", "sm13", "sm12", "sm13", "sm12", "s0f", "sm13"]
    assert c.states[c.run(nine)] == "budget9"
    q = c.run([*nine, "sm12"])
    assert c.states[q] == "budget!"
    # urgent: only uncontrollable plant events until F takes the alarm
    allowed = {c.events[e] for e, _ in c.successors(q)}
    assert "s12" in allowed and "s90" not in allowed and "s01" not in allowed
    assert c.states[c.run(["sm35"], q)] == "budget*"


def test_a_counter_with_unknown_events_is_refused(tmp_path, Gc):
    with pytest.raises(DesError, match="counter budget: count event 'sm99' is not an event"):
        closed_loop(Gc, load_supervisor(_variant(tmp_path, "count: [sm12, sm13, sm32]",
                                                 "count: [sm12, sm99, sm32]")))


# ------------------------------------------------------------- transparent (issue 14)
def test_M_is_transparent_while_idle(M, Gc):
    p = verify(Gc, M).properties["transparent"]
    assert p.holds and "every string of G" in p.detail


@pytest.mark.parametrize("old, new, refused", [
    # idle that withholds every calming event
    ("    enable: [s41, s51, s63, s81, s84, s85]\n", "    enable: []\n", "s41"),
    # idle that drops Σ51 only
    ("    enable: [s41, s51, s63, s81, s84, s85]\n",
     "    enable: [s41, s63, s81, s84, s85]\n", "s51"),
])
def test_an_idle_M_that_withholds_is_not_transparent(tmp_path, Gc, old, new, refused):
    sup = load_supervisor(_variant(tmp_path, old, new))
    rep = verify(Gc, sup)
    p = rep.properties["transparent"]
    assert not p.holds and p.witness[-1] == refused
    assert "disabled by the supervisor" in p.detail
    # the witness is a string of G, refused by the loop at its last event
    G = des_auv.load(SPECS / "G.yaml")
    assert G.run(list(p.witness)) is not None
    loop = closed_loop(Gc, sup)
    assert loop.run(list(p.witness[:-1])) is not None
    assert loop.run(list(p.witness)) is None
    # every other property still holds: only transparency sees it
    assert [n for n, r in rep.properties.items() if not r.holds] == ["transparent"]


def test_transparent_reference_must_exist(tmp_path, Gc):
    path = _variant(tmp_path, "  reference: G.yaml\n", "  reference: nowhere.yaml\n")
    with pytest.raises(DesError, match=r"M\.yaml:\d+: transparent: reference .* is not a"):
        verify(Gc, load_supervisor(path))


def test_maximal_compares_with_supcon(M, Gc):
    from des_auv.algorithms.patterns import pattern_spec

    spec = pattern_spec(Gc.event_objects, list(M.livelock_pattern), M.livelock_bound)
    rep = verify(Gc, M, maximal=spec)
    p = rep.properties["maximal"]
    # supcon lets the vehicle leave for planning at once and surface from there; M does not
    assert not p.holds and p.witness == ("s10", "s0r")
    assert "allows nothing beyond it" in p.detail  # … and M stays within supcon
    assert "maximal" not in verify(Gc, M).properties  # asked for only


def test_maximal_needs_a_supervisor(capsys):
    from des_auv.cli import main

    assert main(["verify", str(SPECS / "G.yaml"), "--pattern", "s12,s24,s41", "--bound", "2",
                 "--maximal", "livelock"]) == 2
    assert "--maximal compares a supervisor" in capsys.readouterr().err
