from __future__ import annotations

import itertools

from hypothesis import given
from hypothesis import strategies as st

import des_auv
from des_auv import Automaton
from tests.conftest import oracle
from tests.strategies import automata
from testsupport.faudes_oracle import closure, to_faudes


def strings(a: Automaton, max_len: int) -> tuple[set[tuple[str, ...]], set[tuple[str, ...]]]:
    """(generated, marked) strings of length <= max_len, by brute force."""
    gen, mk = set(), set()
    for n in range(max_len + 1):
        for s in itertools.product(a.events, repeat=n):
            q = a.run(s)
            if q is not None:
                gen.add(s)
                if a.marked_mask[q]:
                    mk.add(s)
    return gen, mk


@given(automata(max_states=5, max_events=2), automata(max_states=5, max_events=2))
def test_inclusion_and_its_counterexample(a, b):
    for marked in (True, False):
        inc = des_auv.language_included(a, b, marked=marked)
        ga, ma = strings(a, 5)
        gb, mb = strings(b, 5)
        la, lb = (ma, mb) if marked else (ga, gb)
        if inc:
            assert la <= lb
        else:
            cex = inc.counterexample
            assert cex is not None
            # in a's language and not in b's — decided by running them (a shortest
            # counterexample may be longer than the strings enumerated here)
            qa, qb = a.run(list(cex)), b.run(list(cex))
            assert qa is not None and (not marked or bool(a.marked_mask[qa]))
            assert qb is None or (marked and not bool(b.marked_mask[qb]))
            # shortest: no shorter string of la is missing from lb
            assert all(len(s) >= len(cex) for s in la - lb)


@given(automata(max_states=6, max_events=3))
def test_minimize_preserves_both_languages_and_is_idempotent(a):
    m = des_auv.minimize(a)
    assert des_auv.language_equal(m, a) and des_auv.language_equal(m, a, marked=False)
    assert des_auv.minimize(m).n_states == m.n_states
    assert m.n_states <= des_auv.accessible(a).n_states


@given(automata(max_states=6, max_events=3), st.data())
def test_projection_is_the_image_of_the_language(a, data):
    keep = data.draw(st.sets(st.sampled_from(a.events)))
    p = des_auv.project(a, keep)
    assert set(p.events) == keep
    ga, ma = strings(a, 4)
    gp, mp = strings(p, 2)
    img = {tuple(e for e in s if e in keep) for s in ga}
    img_m = {tuple(e for e in s if e in keep) for s in ma}
    assert {s for s in img if len(s) <= 2} <= gp
    assert {s for s in img_m if len(s) <= 2} <= mp


faudes = oracle("faudes", "libFAUDES oracle: pip install faudes")


@given(automata(max_states=7, max_events=3))
def test_minimize_size_equals_libfaudes_statemin(a):
    r = faudes.System()
    fa = to_faudes(a)
    fa.Accessible()
    faudes.StateMin(fa, r)
    assert des_auv.minimize(a).n_states == r.Size()


@given(automata(max_states=6, max_events=3), st.data())
def test_projection_languages_equal_libfaudes(a, data):
    keep = sorted(data.draw(st.sets(st.sampled_from(a.events))))
    r = faudes.System()
    alph = faudes.EventSet()
    for e in keep:
        alph.Insert(e)
    faudes.Project(to_faudes(a), alph, r)
    ours = to_faudes(des_auv.project(a, keep))
    assert faudes.LanguageEquality(r, ours)
    assert faudes.LanguageEquality(closure(r), closure(ours))


@given(automata(max_states=5, max_events=2), automata(max_states=5, max_events=2))
def test_equality_verdicts_equal_libfaudes(a, b):
    assert bool(des_auv.language_equal(a, b)) == faudes.LanguageEquality(to_faudes(a),
                                                                          to_faudes(b))
    assert bool(des_auv.language_included(a, b)) == faudes.LanguageInclusion(to_faudes(a),
                                                                              to_faudes(b))


@given(automata(max_states=9, max_events=3))
def test_moore_and_hopcroft_give_the_same_quotient(a):
    """The vectorised refinement (Moore) and the preimage one (Hopcroft) it hands over
    to on long chains: the same coarsest partition, so the same automaton."""
    from des_auv.algorithms import language

    if not a.deterministic:
        return
    fast = des_auv.minimize(a)
    saved = language.MOORE_ROUNDS
    try:
        language.MOORE_ROUNDS = 0  # straight to Hopcroft
        slow = des_auv.minimize(a)
    finally:
        language.MOORE_ROUNDS = saved
    assert fast == slow


def test_a_long_chain_falls_back_to_hopcroft():
    n = 200  # distinguishing the chain takes n rounds of Moore
    states = [f"c{i}" for i in range(n)]
    trans = [(states[i], "x", states[i + 1]) for i in range(n - 1)]
    a = Automaton(states, ["x"], trans, "c0", [states[-1]])
    m = des_auv.minimize(a)
    assert m.n_states == n and m.states == tuple(states)
