"""The paper's automata as declared in specs/: what Xu & Feng (2009) state, checked."""

from __future__ import annotations

import re

import des_auv
from tests.conftest import SPECS

G_EVENTS = ["12", "13", "24", "35", "41", "42", "46", "51", "53", "57", "63", "68", "78", "72",
            "81", "84", "85", "86", "87"]
GC_ADDED = ["10", "40", "50", "80", "01", "19", "29", "39", "49", "59", "69", "79", "89", "90"]
BEHAVIOURS = {"S1": "go-to-destination", "S2": "emergency-yaw", "S3": "emergency-ascend",
              "S4": "holding-distance", "S5": "holding-altitude",
              "S6": "holding-distance + emergency-ascend",
              "S7": "holding-altitude + emergency-ascend",
              "S8": "holding-distance + holding-altitude"}


def _sigma_moves(a: des_auv.Automaton) -> None:
    """Every event Σij goes from Si to Sj, and is the only transition labelled so."""
    for s, e, d in a.transitions:
        m = re.fullmatch(r"s(\d)(\d)", e)
        if m is None:
            continue  # s0f, s0r, s9r, sg: named by what they say, not by their states
        i, j = m.groups()
        assert (s, d) == (f"S{i}", f"S{j}")
    assert len({e for _, e, _ in a.transitions}) == a.n_transitions


def test_G_is_the_papers_automaton(G):
    assert G.states == tuple(f"S{i}" for i in range(1, 9))
    assert dict(zip(G.states, G.state_labels, strict=True)) == BEHAVIOURS
    assert sorted(G.events) == sorted(f"s{x}" for x in G_EVENTS)
    assert all(G.event(f"s{x}").label == f"Σ{x}" for x in G_EVENTS)
    assert G.n_transitions == 19
    _sigma_moves(G)
    assert G.initial == "S1" and G.marked == {"S1"}
    assert G.progress == des_auv.Progress()  # nothing in G is progress


def test_every_event_has_a_reason():
    for name in ("G", "Gc", "F"):
        a = des_auv.load(SPECS / f"{name}.yaml")
        for e in a.event_objects:
            assert e.reason, f"{name}: event {e.name} has no reason for its controllability"


def test_Gc_extends_G(G, Gc):
    # the paper's S0..S9, and SR "surface and report" (issue 12)
    assert Gc.states == (*(f"S{i}" for i in range(10)), "SR")
    assert set(Gc.events) == set(G.events) | {f"s{x}" for x in GC_ADDED} | {
        "s0f", "s0r", "s9r", "sg"}
    assert set(G.transitions) <= set(Gc.transitions)
    assert Gc.n_transitions == 19 + 14 + 4
    _sigma_moves(Gc)
    for x in GC_ADDED:
        assert Gc.event(f"s{x}").controllable, "the supervisor's orders are controllable"
    # the world's answers are not the supervisor's to choose
    assert not Gc.event("s0f").controllable and not Gc.event("sg").controllable
    assert Gc.event("s0r").controllable and Gc.event("s9r").controllable
    assert {("S0", "s0f", "S9"), ("S0", "s0r", "SR"), ("S9", "s9r", "SR"),
            ("S1", "sg", "S1")} <= set(Gc.transitions)
    for e in G.events:
        assert Gc.event(e).controllable == G.event(e).controllable
    assert Gc.initial == "S1" and Gc.marked == {"S1", "SR"}
    assert Gc.progress.events == frozenset({"sg"})


def test_F_is_the_supervisors_automaton():
    F = des_auv.load(SPECS / "F.yaml")
    assert F.states == ("X1", "X2", "X3", "X4", "X5")
    assert set(F.transitions) == {("X1", "sm12", "X2"), ("X1", "sm13", "X3"),
                                  ("X2", "sm23", "X3"), ("X3", "sm34", "X4"),
                                  ("X4", "sm41", "X1"), ("X3", "sm32", "X2"),
                                  ("X2", "sm25", "X5"), ("X3", "sm35", "X5")}
    assert F.initial == "X1" and F.marked == {"X1", "X5"}
    assert F.event("sm13").label == "σm13"


def test_papers_cycle_has_one_controllable_event(G):
    assert [G.event(e).controllable for e in ("s12", "s24", "s41")] == [False, False, True]
