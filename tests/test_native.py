"""The compiled kernels (des_auv._accel) against the numpy paths they stand in for.

Each case builds the same automaton twice — once with every input sent to the kernels
(NATIVE_MIN = 0), once with the kernels off (DES_AUV_NATIVE=0) — and asks for the same
results: masks, trim and sub-automata, SCCs, cycles under bounds, livelocks, checks.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import des_auv
from des_auv._accel import backend as _native
from des_auv.algorithms import cycles, reach
from des_auv.algorithms._graph import backward_graph
from des_auv.automaton import Automaton, Event
from des_auv.check import check
from des_auv.errors import ValidationError

from .strategies import automata


@contextmanager
def native(on: bool, monkeypatch: pytest.MonkeyPatch, calls: list[int] | None = None
           ) -> Iterator[None]:
    """Every input to the kernels (``calls`` records each size asked about), or none."""
    real = _native.wanted
    with monkeypatch.context() as m:
        if on:
            m.setattr(_native, "NATIVE_MIN", 0)
            m.delenv("DES_AUV_NATIVE", raising=False)
            if calls is not None:
                m.setattr(_native, "wanted", lambda size: calls.append(size) or real(size))
        else:
            m.setenv("DES_AUV_NATIVE", "0")
        yield


def _random(seed: int, n: int, k: int, per_state: float, nondet: bool) -> Automaton:
    """A random automaton in array form (several initial states when nondeterministic)."""
    rng = np.random.default_rng(seed)
    m = int(n * per_state)
    src = rng.integers(0, n, m)
    ev = rng.integers(0, k, m)
    dst = rng.integers(0, n, m)
    key = np.unique((src * k + ev) * n + dst)
    if not nondet:  # one target per (source, event)
        pair = key // n
        key = key[np.concatenate(([True], pair[1:] != pair[:-1]))]
    src, rest = key // (k * n), key % (k * n)
    ev, dst = rest // n, rest % n
    events = [Event(f"e{j}", controllable=bool(c)) for j, c in enumerate(rng.random(k) < 0.5)]
    init = rng.choice(n, size=3 if nondet else 1, replace=False)
    marked = rng.random(n) < 0.2
    return Automaton.from_arrays([f"q{i}" for i in range(n)], events, src, ev, dst,
                                 init if nondet else int(init[0]), marked,
                                 deterministic=not nondet)


def _fresh(a: Automaton) -> Automaton:
    """The same automaton with nothing derived cached."""
    return Automaton.trusted(list(a.states), a.event_objects, a.src, a.ev, a.dst,
                             a.initial_states, a.marked_mask, deterministic=a.deterministic)


def _same(a: Automaton, b: Automaton) -> bool:
    return (list(a.states) == list(b.states) and a.event_objects == b.event_objects
            and np.array_equal(a.indptr, b.indptr) and np.array_equal(a.ev, b.ev)
            and np.array_equal(a.dst, b.dst) and np.array_equal(a.marked_mask, b.marked_mask)
            and np.array_equal(a.initial_states, b.initial_states))


def _both(monkeypatch: pytest.MonkeyPatch, a: Automaton, f: Callable[[Automaton], Any]
          ) -> tuple[Any, Any]:
    calls: list[int] = []
    with native(True, monkeypatch, calls):
        got = f(_fresh(a))
    assert calls, "the case never reached a kernel"
    with native(False, monkeypatch):
        want = f(_fresh(a))
    return got, want


CASES = [(seed, n, k, d, nd) for seed, (n, k, d, nd) in enumerate(
    [(1, 1, 1.0, False), (5, 2, 1.5, False), (40, 3, 1.2, False), (300, 4, 1.1, False),
     (2000, 8, 3.0, False), (60, 2, 2.5, True), (500, 3, 1.6, True), (3000, 5, 1.05, False)])]


@pytest.mark.parametrize(("seed", "n", "k", "d", "nd"), CASES)
def test_reach_trim_and_graphs_agree(monkeypatch, seed, n, k, d, nd):
    a = _random(seed, n, k, d, nd)
    got, want = _both(monkeypatch, a, lambda x: (reach.reachable_mask(x).copy(),
                                                 reach.coreachable_mask(x).copy()))
    assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])
    got, want = _both(monkeypatch, a, des_auv.trim)
    assert _same(got, want)
    keep = np.random.default_rng(seed).random(a.n_states) < 0.6
    got, want = _both(monkeypatch, a, lambda x: reach.subautomaton(x, keep))
    assert _same(got, want)
    got, want = _both(monkeypatch, a, lambda x: (reach.shortest_paths(x).order.tolist(),
                                                 reach.shortest_paths(x).pred.tolist()))
    assert got == want
    got, want = _both(monkeypatch, a, lambda x: backward_graph(x))
    assert (got != want).nnz == 0 and np.array_equal(got.indptr, want.indptr)


@pytest.mark.parametrize(("seed", "n", "k", "d", "nd"), CASES)
def test_sccs_cycles_and_livelocks_agree(monkeypatch, seed, n, k, d, nd):
    a = _random(seed, n, k, d, nd)
    emask = np.random.default_rng(seed + 7).random(a.n_transitions) < 0.8
    within = np.random.default_rng(seed + 8).random(a.n_states) < 0.9

    def sccs(x: Automaton) -> list[list[int]]:
        return [c.tolist() for c in cycles.nontrivial_sccs(x)] + \
            [c.tolist() for c in cycles.nontrivial_sccs(x, emask, within)]

    got, want = _both(monkeypatch, a, sccs)
    assert got == want
    for bound, budget, most in ((3, 10**6, 1000), (6, 400, 1000), (8, 10**6, 7), (16, 5000, 50)):
        got, want = _both(monkeypatch, a, lambda x, b=bound, g=budget, m=most:
                          cycles.elementary_cycles(x, length_bound=b, budget=g, max_cycles=m))
        assert got == want, (bound, budget, most)
    got, want = _both(monkeypatch, a, lambda x: cycles.livelocks(x, length_bound=5))
    assert got.livelocks == want.livelocks and got.complete == want.complete
    assert got.excluded_cycles == want.excluded_cycles and got.bound == want.bound


@settings(max_examples=150, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(automata(max_states=9, max_events=3))
def test_small_automata_agree(monkeypatch, a):
    got, want = _both(monkeypatch, a, lambda x: check(x).to_json())
    assert got == want
    got, want = _both(monkeypatch, a, des_auv.trim)
    assert _same(got, want)


@pytest.mark.parametrize("deterministic", [True, False])
@given(data=st.data())
@settings(max_examples=60, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
def test_from_arrays_agrees_on_any_order_and_names_the_same_culprit(monkeypatch, deterministic,
                                                                     data):
    n = data.draw(st.integers(1, 6))
    rows = data.draw(st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, 1),
                                        st.integers(0, n - 1)), max_size=12))
    src, ev, dst = (np.array([r[i] for r in rows], dtype=np.int64) for i in range(3))

    def build(_: Automaton) -> Any:
        try:
            return _fresh(Automaton.from_arrays([f"s{i}" for i in range(n)],
                                                [Event("a"), Event("b")], src, ev, dst, 0, [],
                                                deterministic=deterministic))
        except ValidationError as exc:
            return str(exc)

    got, want = _both(monkeypatch, Automaton(["x"], ["a"], [], "x"), build)
    assert (got == want) if isinstance(want, str) else _same(got, want)


@pytest.mark.parametrize("n", [3, 5])
def test_synthesis_and_modular_checks_agree(monkeypatch, n):
    """supcon and the modular nonblocking check search their products with
    search_from, which the kernels serve for large graphs."""
    from testsupport.transfer_line import plant_and_spec

    plant, spec = plant_and_spec(n)
    got, want = _both(monkeypatch, plant, lambda p: des_auv.supcon(p, spec))
    assert _same(got, want) and got.n_states == 2 * 3 ** (n - 1)
    events = [Event("e0"), Event("e1", controllable=True), Event("e2")]
    parts = [Automaton.from_arrays(list(r.states), events, r.src, r.ev, r.dst, r.initial_index,
                                   r.marked_mask)
             for r in (_random(40 + i, 30, 3, 1.5, False) for i in range(3))]
    got, want = _both(monkeypatch, parts[0],
                      lambda p: (lambda v: (v.holds, v.witness, v.largest))(
                          des_auv.modular_nonblocking([p, *parts[1:]])))
    assert got == want


def test_kernels_compile_without_a_cache_where_none_can_be_written(monkeypatch):
    """A read-only install with no writable home: numba refuses cache=True outright;
    the kernels are then compiled in the process instead of failing to import."""
    pytest.importorskip("numba", reason="numba is hidden: nothing compiles")
    import numba.core.caching as caching

    from des_auv._accel import compiled

    def no_place(self: object, *args: object) -> None:
        raise OSError("read-only")

    monkeypatch.setattr(caching._CacheLocator, "ensure_cache_path", no_place)

    @compiled()
    def plus_one(x: int) -> int:
        return x + 1

    assert plus_one(41) == 42
