"""Supervisor reduction: the closed loop is unchanged (marked and generated languages),
the transfer line reduces to 2^(N-1), and sizes against libFAUDES's SupReduce."""

from __future__ import annotations

import pytest

import des_auv
from des_auv.algorithms import reduction
from des_auv.algorithms.patterns import pattern_spec
from des_auv.algorithms.reduction import reduction_report
from tests.conftest import oracle
from testsupport.faudes_oracle import to_faudes
from testsupport.oracle_cases import plant_and_spec
from testsupport.random_automata import random_automaton, random_spec
from testsupport.transfer_line import plant_and_spec as transfer_line

ORACLE_CASES = 600  # seeds; about 225 give a nonempty supervisor


def _same_loop(plant, a, b) -> bool:
    x, y = des_auv.parallel(plant, a), des_auv.parallel(plant, b)
    return bool(des_auv.language_equal(x, y) and des_auv.language_equal(x, y, marked=False))


@pytest.mark.parametrize("n", [2, 3, 4, 5, 6])
def test_transfer_line_reduces_to_two_to_the_n_minus_one(n):
    plant, spec = transfer_line(n)
    sup = des_auv.supcon(plant, spec)
    red = reduction_report(plant, sup)
    assert red.supervisor.n_states == 2 ** (n - 1)
    assert _same_loop(plant, sup, red.supervisor)
    assert sorted(s for c in red.cells for s in c) == sorted(sup.states)


def test_paper_supervisor_reduces_and_keeps_the_closed_loop():
    G = des_auv.load_packaged("G")
    sup = des_auv.supcon(G, pattern_spec(G.event_objects, ["s12", "s24", "s41"], 2))
    red = reduction_report(G, sup)
    assert red.supervisor.n_states == 4 < sup.n_states
    assert _same_loop(G, sup, red.supervisor)


def test_empty_supervisor():
    G = des_auv.load_packaged("G")
    red = reduction_report(G, des_auv.Automaton.empty(G.event_objects))
    assert red.supervisor.n_states == 0


def _without_look_ahead(monkeypatch: pytest.MonkeyPatch) -> None:
    # every pair above i goes to the closure: Su & Wonham's procedure as written
    monkeypatch.setattr(reduction._LookAhead, "candidates",
                        lambda self, i: list(range(i + 1, self.n)))


@pytest.mark.parametrize("n", [30, 60, 100])
def test_look_ahead_changes_no_result(n, monkeypatch):
    """The numpy look-ahead only spares closures that would fail: the cells found with
    it are exactly those found trying every pair (random supervisors of a few hundred
    states, where it spares most closures; and the small oracle cases)."""
    cases = [(p, des_auv.supcon(p, random_spec(6, seed=2)))
             for p in (random_automaton(n, marked=0.3, seed=s) for s in (1, 2))]
    cases += [(g, des_auv.supcon(g, k)) for g, k in
              (plant_and_spec(seed, max_plant=8, max_spec=6) for seed in range(150))]
    cases = [(p, s) for p, s in cases if s.n_states]
    fast = [reduction_report(p, s).cells for p, s in cases]
    with monkeypatch.context() as m:
        _without_look_ahead(m)
        slow = [reduction_report(p, s).cells for p, s in cases]
    assert fast == slow
    assert max(s.n_states for _, s in cases) > 100


faudes = oracle("faudes", "libFAUDES oracle: pip install faudes")


def test_closed_loop_kept_and_sizes_against_libfaudes_supreduce():
    """Ours is never larger than SupReduce's result except where SupReduce's result
    changes the marked closed loop (it keeps only the generated one): there ours keeps
    a state libFAUDES merges away, and the test shows libFAUDES's loop differs."""
    cases = smaller = equal = 0
    for seed in range(ORACLE_CASES):
        g, k = plant_and_spec(seed, max_plant=8, max_spec=6)
        sup = des_auv.supcon(g, k)
        if sup.n_states == 0:
            continue
        cases += 1
        red = reduction_report(g, sup).supervisor
        assert _same_loop(g, sup, red), seed
        fg = to_faudes(g)
        r = faudes.System()
        faudes.SupReduce(fg, to_faudes(sup), r)
        if red.n_states > r.Size():
            a, b = faudes.System(), faudes.System()
            faudes.Parallel(fg, to_faudes(sup), a)
            faudes.Parallel(fg, r, b)
            assert not faudes.LanguageEquality(a, b), seed
        else:
            smaller += red.n_states < r.Size()
            equal += red.n_states == r.Size()
    assert cases >= 200
    assert equal >= 0.8 * cases
