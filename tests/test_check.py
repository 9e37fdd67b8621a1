from __future__ import annotations

import pytest

import des_auv
from des_auv import Progress, UsageError
from des_auv.check import parse_progress
from des_auv.report import format_check
from tests.conftest import DATA, SPECS


def test_G_fails_on_its_livelock_only(G):
    rep = des_auv.check(G)
    assert not rep.ok and rep.failures == ["livelock"]
    j = rep.to_json()
    assert j["unreachable"] == [] and j["blocking"] == [] and j["deadlocks"] == []
    assert j["sccs"] == [[f"S{i}" for i in range(1, 9)]]
    assert {"prefix": [], "cycle": ["s12", "s24", "s41"], "states": ["S1", "S2", "S4", "S1"],
            "through_marked": True, "uncontrollable": False} in j["livelocks"]
    assert j["progress"] == {"source": "declared in the spec", "events": [], "states": []}


def test_G_text_report_shows_the_cycle(G):
    text = format_check(des_auv.check(G), "specs/G.yaml")
    assert "ε · (Σ12 Σ24 Σ41)^ω   S1 → S2 → S4 → S1  [passes a marked state]" in text
    assert text.rstrip().endswith("verdict: FAILS (livelock)")


def test_textbook_view_passes_G_and_says_what_it_did_not_count(G):
    rep = des_auv.check(G.with_changes(progress=None))
    assert ["s12", "s24", "s41"] not in [lv["cycle"] for lv in rep.to_json()["livelocks"]]
    text = format_check(rep)
    assert "cycle(s) that pass a marked state" in text


def test_F_alone_has_one_retry_livelock_and_counts_its_cycles_through_X1():
    """F by itself may plan, fail and reverse for ever (X2 ⇄ X3): only M's budget bounds
    that, on the closed loop (interventions_bounded).  Otherwise F is well formed."""
    F = des_auv.load(SPECS / "F.yaml")
    rep = des_auv.check(F)
    assert rep.blocking_count == 0 and rep.deadlock_count == 0 and not rep.unreachable
    assert rep.failures == ["livelock"]
    [lk] = rep.livelock.livelocks
    assert sorted(F.events[e] for e in lk.cycle.events) == ["sm23", "sm32"]
    assert rep.to_json()["cycles_not_counted"]["count"] == 2


def test_machine_from_libfaudes_is_ok():
    rep = des_auv.check(des_auv.load(DATA / "faudes_machine.gen"))
    assert rep.ok and rep.to_json()["trim"]


def test_blocking_and_deadlock_witnesses():
    a = des_auv.Automaton(["q0", "q1", "q2", "q3"], ["a", "b", "c"],
                          [("q0", "a", "q1"), ("q1", "b", "q2"), ("q2", "b", "q2"),
                           ("q0", "c", "q3")], "q0", ["q0"])
    j = des_auv.check(a).to_json()
    assert not j["ok"] and j["failures"] == ["blocking", "deadlock", "livelock"]
    assert j["blocking"] == [{"state": "q1", "path": ["a"]}, {"state": "q3", "path": ["c"]},
                             {"state": "q2", "path": ["a", "b"]}]
    assert j["deadlocks"] == [{"state": "q3", "path": ["c"]}]
    assert j["sccs"] == [["q2"]]  # a self-loop is a non-trivial SCC
    # q2's self-loop is a livelock too under the default (it never visits q0).
    assert j["livelocks"][0]["cycle"] == ["b"]


def test_unreachable_states_are_listed():
    a = des_auv.Automaton(["q0", "q1"], ["a"], [("q1", "a", "q0")], "q0", ["q0"])
    j = des_auv.check(a).to_json()
    assert j["unreachable"] == ["q1"] and j["ok"] and not j["trim"]


def test_parse_progress(G, Gc):
    assert parse_progress(G, ["s41", "S4"]) == Progress(frozenset({"s41"}), frozenset({"S4"}))
    assert parse_progress(G, [""]) == Progress()
    assert parse_progress(G, None) is None
    with pytest.raises(UsageError, match="'zz' is neither an event nor a state of G"):
        parse_progress(G, ["zz"])
    both = des_auv.Automaton(["x"], ["x"], [], "x")
    with pytest.raises(UsageError, match="both an event and a state; write event:x or state:x"):
        parse_progress(both, ["x"])
    assert parse_progress(both, ["event:x"]) == Progress(frozenset({"x"}))
    with pytest.raises(UsageError, match="'S1' is not an event"):
        parse_progress(G, ["event:S1"])


def test_progress_argument_overrides_the_spec(G):
    rep = des_auv.check(G, ["s41", "s51", "s81"])
    cycles = [lv["cycle"] for lv in rep.to_json()["livelocks"]]
    assert ["s12", "s24", "s41"] not in cycles and ["s24", "s42"] in cycles
    assert rep.to_json()["progress"]["source"] == "given as argument"


def test_json_and_text_say_the_same_of_determinism():
    """One source: the automaton's own flag (the JSON once said true for any input)."""
    from des_auv import Automaton, check
    nd = Automaton(["p", "q", "r"], ["a"], [("p", "a", "q"), ("p", "a", "r")], "p", ["q"],
                   deterministic=False)
    rep = check(nd)
    assert rep.to_json()["deterministic"] is False
    assert "two transitions on event 'a'" in rep.to_json()["nondeterminism"]
    assert "deterministic no: state 'p' has two transitions" in format_check(rep)
    det = check(Automaton(["p"], ["a"], [("p", "a", "p")], "p", ["p"]))
    assert det.to_json()["deterministic"] is True and det.to_json()["nondeterminism"] is None
