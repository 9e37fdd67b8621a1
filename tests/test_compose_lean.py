"""The lean exploration engine (issue 16): its numbering, chunking, sparse state table,
stop rule and CSR output against a plain breadth-first reference; the level-by-level
search against csgraph; trims that keep names lazy and components right."""

from __future__ import annotations

from collections import deque

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse import csgraph

from des_auv import Automaton, Event, parallel, trim
from des_auv.algorithms import compose
from des_auv.algorithms._graph import level_search
from des_auv.algorithms.compose import CompositeNames, component_states, explore
from tests.strategies import automata


def reference_bfs(parts: list[Automaton]) -> tuple[list[tuple[str, ...]],
                                                   list[tuple[int, str, int]]]:
    """Composite states in order of first discovery (FIFO, events in alphabet order)
    and the transitions, by definition from the name triples."""
    events = list(dict.fromkeys(e for a in parts for e in a.events))
    delta = [{(s, e): d for s, e, d in a.transitions} for a in parts]
    start = tuple(a.initial for a in parts)
    index = {start: 0}
    order = [start]
    todo = deque([start])
    trans = []
    while todo:
        q = todo.popleft()
        for e in events:
            nxt = []
            for a, d, s in zip(parts, delta, q, strict=True):
                if e in a.events:
                    t = d.get((s, e))
                    if t is None:
                        break
                    nxt.append(t)
                else:
                    nxt.append(s)
            else:
                r = tuple(nxt)
                if r not in index:
                    index[r] = len(order)
                    order.append(r)
                    todo.append(r)
                trans.append((index[q], e, index[r]))
    return order, trans


def _plain(parts: list[Automaton]) -> list[Automaton]:
    """Components that can be composed: an initial state, shared events alike."""
    return [p.with_changes(events=[Event(e) for e in p.events]) for p in parts
            if p.initial_index >= 0]


def _check_against_reference(parts: list[Automaton]) -> None:
    order, trans = reference_bfs(parts)
    got = parallel(*parts)
    assert got.n_states == len(order)
    names = [".".join(q) for q in order]
    assert list(got.states) == names
    assert sorted(got.transitions) == sorted((names[s], e, names[d]) for s, e, d in trans)
    # the CSR is sorted by (source, event) and sources come from the row pointer
    assert np.array_equal(got.src, np.repeat(np.arange(got.n_states), np.diff(got.indptr)))
    key = got.src.astype(np.int64) * max(got.n_events, 1) + got.ev
    assert (np.diff(key) > 0).all()
    assert sorted(got.marked) == sorted(
        n for n, q in zip(names, order, strict=True)
        if all(s in a.marked for a, s in zip(parts, q, strict=True)))
    _, digits = component_states(got)
    assert [tuple(a.states[i] for a, i in zip(parts, row, strict=True))
            for row in digits.tolist()] == order


@settings(max_examples=150, deadline=None)
@given(st.lists(automata(max_states=5, max_events=3), min_size=1, max_size=4))
def test_numbering_and_csr_match_a_plain_bfs(parts: list[Automaton]) -> None:
    parts = _plain(parts)
    if parts:
        _check_against_reference(parts)


@settings(max_examples=60, deadline=None)
@given(st.lists(automata(max_states=5, max_events=3), min_size=2, max_size=4))
def test_small_chunks_and_the_sparse_table_change_nothing(parts: list[Automaton]) -> None:
    parts = _plain(parts)
    if not parts:
        return
    base = parallel(*parts)
    saved = compose.CHUNK_ROWS, compose.DENSE_LIMIT
    try:
        compose.CHUNK_ROWS, compose.DENSE_LIMIT = 2, 0  # rows two at a time; sorted codes
        other = parallel(*parts)
    finally:
        compose.CHUNK_ROWS, compose.DENSE_LIMIT = saved
    assert list(other.states) == list(base.states)
    assert np.array_equal(other.indptr, base.indptr)
    assert np.array_equal(other.ev, base.ev) and np.array_equal(other.dst, base.dst)
    assert np.array_equal(other.marked_mask, base.marked_mask)


def test_first_occurrence_order_in_a_large_level() -> None:
    """The dense table's duplicate-free pass (more than 64 new codes at once) keeps the
    order of first discovery: a star of 200 leaves reached in reverse order twice."""
    n = 201
    trans = [("c", f"e{i}", f"l{199 - i}") for i in range(200)]
    hub = Automaton(["c"] + [f"l{i}" for i in range(200)],
                    [f"e{i}" for i in range(200)], trans, "c", ["c"])
    order, _ = reference_bfs([hub])
    got = parallel(hub)
    assert got.n_states == n and list(got.states) == [".".join(q) for q in order]


def test_stop_rule_leaves_rows_empty() -> None:
    a = Automaton(["0", "1", "2"], ["x"], [("0", "x", "1"), ("1", "x", "2"), ("2", "x", "0")],
                  "0", ["0"])
    ex = explore([a], stop=lambda d: d[:, 0] == 1)
    assert ex.n_states == 2 and ex.stopped.tolist() == [False, True]
    assert ex.indptr.tolist() == [0, 1, 1] and ex.dst.tolist() == [1]


def test_event_dtype_is_the_smallest() -> None:
    evs = [f"e{i}" for i in range(130)]
    a = Automaton(["p", "q"], evs, [("p", e, "q") for e in evs], "p", ["q"])
    assert a.ev.dtype == np.int16 and parallel(a).ev.dtype == np.int16
    b = Automaton(["p", "q"], ["x"], [("p", "x", "q")], "p", ["q"])
    assert b.ev.dtype == np.int8 and parallel(b).indptr.dtype == np.int32


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 60), st.integers(0, 200), st.integers(0, 2**32 - 1))
def test_level_search_equals_csgraph(n: int, m: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    s, d = rng.integers(0, n, m), rng.integers(0, n, m)
    g = sp.csr_matrix((np.ones(m, np.int8), (s, d)), shape=(n, n))
    starts = rng.integers(0, n, int(rng.integers(1, 4)))
    ref = np.zeros(n, dtype=bool)
    for q in starts.tolist():
        ref[csgraph.breadth_first_order(g, q, return_predecessors=False)] = True
    assert np.array_equal(level_search(g.indptr, g.indices, starts, n), ref)


def test_trim_keeps_names_lazy_and_components_right() -> None:
    m = Automaton(["I", "W", "D"], ["s", "f", "k"],
                  [("I", "s", "W"), ("W", "f", "I"), ("W", "k", "D")], "I", ["I"], name="M")
    b = Automaton(["E", "F"], ["f", "t"], [("E", "f", "F"), ("F", "t", "E")], "E", ["E"],
                  name="B")
    g = parallel(m, b)
    t = trim(g)
    assert isinstance(t._state_names, CompositeNames)  # still made on demand
    assert "D" not in ".".join(t.states)
    _, digits = component_states(t)
    assert [f"{m.states[i]}.{b.states[j]}" for i, j in digits.tolist()] == list(t.states)
    assert trim(t) is t  # nothing to drop: the same value


@pytest.mark.parametrize("n", [3, 5])
def test_transfer_line_counts(n: int) -> None:
    from testsupport.transfer_line import buffers, machines
    g = parallel(*machines(n), *buffers(n))
    assert g.n_states == 2 ** (2 * n - 1)
    order, trans = reference_bfs(machines(n) + buffers(n))
    assert g.n_transitions == len(trans)
    assert list(g.states)[:50] == [".".join(q) for q in order[:50]]


def test_column_grows_in_place_and_widens() -> None:
    col = compose._Column(np.int32, bound=3)
    for k in range(50):
        col.append(np.arange(k, dtype=np.int32))
    col.widen(np.int64)
    col.append(np.array([2**40], dtype=np.int64))
    out = col.finish()
    assert out.dtype == np.int64
    assert out.tolist() == [i for k in range(50) for i in range(k)] + [2**40]


def test_many_refusals_do_not_wrap_round() -> None:
    """61 two-state components (2^61 codes: the refusals' sum is clamped): the first
    refuses x where it starts, the other 60 would take it — so x is never enabled, and
    a clamp that let a later part's move lift the sum back above zero would invent it."""
    first = Automaton(["0", "1"], ["x"], [("1", "x", "0")], "0", ["0"], name="A0")
    rest = [Automaton(["0", "1"], ["x"], [("0", "x", "1")], "0", ["0"], name=f"A{i}")
            for i in range(1, 61)]
    g = parallel(first, *rest)
    assert g.n_states == 1 and g.n_transitions == 0
