"""Diagnosability: the witness pair is real, the AUV sonar examples, and libFAUDES's
IsEventDiagnosable on seeded random live automata without unobservable cycles (the
assumptions under which the classical definition and libFAUDES's test apply)."""

from __future__ import annotations

import numpy as np
import pytest

import des_auv
from des_auv import Automaton, Event
from des_auv.algorithms.diagnosis import diagnosability
from des_auv.errors import DesError
from tests.conftest import oracle
from testsupport.faudes_oracle import to_faudes

ORACLE_CASES = 300


def live_case(seed: int) -> Automaton:
    """Every state has a transition; the unobservable events (fault f, u) only go to
    higher-numbered states, so there is no cycle of unobservable events."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 7))
    obs = [f"o{j}" for j in range(int(rng.integers(1, 4)))]
    trans = set()
    for q in range(n):
        for e in ["f", "u", *obs]:
            if rng.random() < 0.45:
                if e in ("f", "u"):
                    if q < n - 1:
                        trans.add((q, e, int(rng.integers(q + 1, n))))
                else:
                    trans.add((q, e, int(rng.integers(n))))
        if not any(t[0] == q for t in trans):
            trans.add((q, obs[0], int(rng.integers(n))))
    events = [Event("f", observable=False), Event("u", observable=False),
              *[Event(o) for o in obs]]
    return Automaton([f"q{q}" for q in range(n)], events,
                     [(f"q{s}", e, f"q{d}") for s, e, d in sorted(trans)], "q0", [],
                     name="G")


def _check_witness(a: Automaton, res) -> None:
    obs = {e.name for e in a.event_objects if e.observable} - set(res.fault)
    (p1, c1), (p2, c2), (po, co) = res.faulty, res.normal, res.observed
    q1, q2 = a.run(p1), a.run(p2)
    assert q1 is not None and q2 is not None
    assert a.run(c1, start=q1) == q1 and a.run(c2, start=q2) == q2  # real cycles
    assert set(p1 + c1) & set(res.fault)  # the faulty run has the fault
    assert not set(p2 + c2) & set(res.fault)  # the normal run has none
    proj = lambda s: tuple(e for e in s if e in obs)  # noqa: E731
    assert proj(p1) == proj(p2) == po and proj(c1) == proj(c2) == co and co


@pytest.mark.parametrize("seed", range(100))
def test_witness_is_an_ambiguous_pair(seed):
    a = live_case(seed)
    res = diagnosability(a, "f")
    if not res.holds:
        _check_witness(a, res)


def test_sonar_examples():
    silent = des_auv.load("tests/data/diagnosis/sonar_silent.yaml")
    res = diagnosability(silent, "sonar_fail")
    assert not res.holds
    _check_witness(silent, res)
    assert res.faulty == (("sonar_fail",), ("cruise",))
    assert diagnosability(des_auv.load("tests/data/diagnosis/sonar_watchdog.yaml"),
                          "sonar_fail").holds
    # observing nothing but cruise, the watchdog cannot help
    assert not diagnosability(des_auv.load("tests/data/diagnosis/sonar_watchdog.yaml"),
                              "sonar_fail", ["cruise"]).holds


def test_errors_name_the_culprit():
    a = live_case(1)
    with pytest.raises(DesError, match="fault event 'nope' is not an event"):
        diagnosability(a, "nope")
    with pytest.raises(DesError, match="at least one fault"):
        diagnosability(a, [])


def test_unobservable_cycle_after_the_fault_does_not_count():
    """After the fault the vehicle may idle unobservably for ever: that run shows
    nothing, so it cannot be confused with an observed fault-free run for ever."""
    a = Automaton(["n", "f1"], [Event("f", observable=False), Event("idle", observable=False),
                                "tick"],
                  [("n", "tick", "n"), ("n", "f", "f1"), ("f1", "idle", "f1")], "n", [])
    assert diagnosability(a, "f").holds


faudes = oracle("faudes", "libFAUDES oracle: pip install faudes")


def test_equals_libfaudes_is_event_diagnosable():
    disagree, undiagnosable = [], 0
    for seed in range(ORACLE_CASES):
        a = live_case(seed)
        g = to_faudes(a)
        for e in a.event_objects:
            if not e.observable:
                g.ClrObservable(e.name)
        m = faudes.FailureTypeMap()
        fs = faudes.EventSet()
        fs.Insert("f")
        m.AddFailureTypeMapping("F", fs)
        ours = diagnosability(a, "f").holds
        undiagnosable += not ours
        if faudes.IsEventDiagnosable(g, m) != ours:
            disagree.append(seed)
    assert disagree == []
    assert 0.2 * ORACLE_CASES < undiagnosable < 0.8 * ORACLE_CASES
