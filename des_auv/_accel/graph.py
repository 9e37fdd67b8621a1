"""One function per graph kernel: each decides itself whether its compiled form applies
(:func:`.backend.wanted`: numba there and the input large enough) and otherwise runs the
numpy/scipy path it stands in for.  Callers — :class:`~des_auv.Automaton`,
``des_auv.algorithms`` — never ask which backend runs.

The compiled kernels are in :mod:`._graph_kernels`; the tests run every function both
ways on random graphs and compare (tests/test_accel.py, tests/test_native.py).  A few
functions answer ``None`` where only the compiled form exists (the caller's own
search runs instead): :func:`bounded_cycles`, :func:`hop_rows`.
"""

from __future__ import annotations

import threading
from typing import Any

import numpy as np
import numpy.typing as npt
import scipy.sparse as sp
from scipy.sparse import csgraph

from . import backend

IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]

# Above this many edges a search runs level by level in numpy on the CSR arrays as they
# are: csgraph first copies the matrix with float64 weights (8 bytes an edge).  Large
# graphs here are compositions, broad and shallow, where a level costs little.
LEVEL_SEARCH_EDGES = 1 << 24


def _kernels() -> Any:
    from . import _graph_kernels  # numba, imported with the first large input
    return _graph_kernels


def _csr(indptr: npt.NDArray[Any], targets: npt.NDArray[Any], n: int) -> sp.csr_matrix:
    return sp.csr_matrix((np.ones(targets.size, dtype=np.int8), targets, indptr),
                         shape=(n, n))


def row_pointer(rows: npt.NDArray[Any], n: int) -> IntArray:
    """The CSR row pointer of entries grouped by ``rows`` (values in 0..n-1)."""
    if backend.wanted(rows.size):
        out: IntArray = _kernels().row_pointer(rows, n)
        return out
    indptr = np.zeros(n + 1, dtype=np.int64)
    if n:
        np.cumsum(np.bincount(rows, minlength=n), out=indptr[1:])
    return indptr


def triples_order(src: npt.NDArray[Any], ev: npt.NDArray[Any], dst: npt.NDArray[Any]
                  ) -> tuple[bool, int]:
    """(the rows strictly increasing by (source, event, target), the first row whose
    (source, event) equals the previous row's or -1; -1 when not increasing)."""
    if backend.wanted(src.size):
        got: tuple[bool, int] = _kernels().triples_order(src, ev, dst)
        return got
    if src.size < 2:
        return True, -1
    ds = np.diff(src.astype(np.int64))
    de = np.diff(ev.astype(np.int64))
    dd = np.diff(dst.astype(np.int64))
    same_pair = (ds == 0) & (de == 0)
    if not bool(((ds > 0) | ((ds == 0) & (de > 0)) | (same_pair & (dd > 0))).all()):
        return False, -1
    first = np.flatnonzero(same_pair)
    return True, int(first[0]) + 1 if first.size else -1


def csr_transpose(indptr: npt.NDArray[Any], indices: npt.NDArray[Any], n: int
                  ) -> tuple[IntArray, npt.NDArray[np.int32]]:
    """(row pointer, column indices) of the transposed graph, sources ascending within
    each row (a counting sort; scipy's CSR → CSC conversion, which is one in C)."""
    if backend.wanted(indices.size):
        got: tuple[IntArray, npt.NDArray[np.int32]] = _kernels().csr_transpose(
            indptr, indices, n)
        return got
    t = _csr(indptr, indices, n).T.tocsr()
    return t.indptr.astype(np.int64, copy=False), t.indices.astype(np.int32, copy=False)


def level_search(indptr: npt.NDArray[np.integer], indices: npt.NDArray[np.integer],
                 starts: npt.NDArray[np.integer], n: int) -> BoolArray:
    """Mask of the states reachable from ``starts`` along the CSR graph (breadth-first,
    a whole level at a time; memory: the mask and one level's edges)."""
    seen = np.zeros(n, dtype=bool)
    stamp = np.zeros(n, dtype=np.int32)  # scratch: which occurrence of a state owns it
    frontier = unique_ints(np.asarray(starts, dtype=np.int64))
    seen[frontier] = True
    while frontier.size:
        lo = indptr[frontier].astype(np.int64)
        counts = indptr[frontier + 1] - lo
        total = int(counts.sum())
        if total == 0:
            break
        # the level's edge ids: row r's run lo_r, lo_r + 1, … laid end to end
        ids = np.repeat(lo - (np.cumsum(counts) - counts), counts)
        ids += np.arange(total, dtype=np.int64)
        nxt = indices[ids]
        del ids
        nxt = nxt[~seen[nxt]]
        # distinct without sorting: each state keeps the mark of one of its occurrences
        pos = np.arange(nxt.size, dtype=np.int32)
        stamp[nxt] = pos
        frontier = nxt[stamp[nxt] == pos].astype(np.int64)
        seen[frontier] = True
    return seen


def reach(indptr: npt.NDArray[Any], indices: npt.NDArray[Any], starts: npt.NDArray[Any],
          n: int) -> BoolArray:
    """Mask of the states reachable along the CSR graph from any state in ``starts``
    (breadth-first: compiled, level by level for very large graphs, else scipy's C code
    with one virtual source before several starts)."""
    mask = np.zeros(n, dtype=bool)
    if starts.size == 0 or n == 0:
        return mask
    if backend.wanted(indices.size):
        return np.asarray(_kernels().csr_reach(indptr, indices, np.asarray(starts), n))
    if indices.size >= LEVEL_SEARCH_EDGES:
        return level_search(indptr, indices, starts, n)
    if starts.size == 1:
        order = csgraph.breadth_first_order(_csr(indptr, indices, n), int(starts[0]),
                                            directed=True, return_predecessors=False)
    else:
        ip = np.concatenate([indptr, [indptr[-1] + starts.size]])
        ix = np.concatenate([indices, starts.astype(indices.dtype)])
        order = csgraph.breadth_first_order(_csr(ip, ix, n + 1), n, directed=True,
                                            return_predecessors=False)
        order = order[order < n]
    mask[order] = True
    return mask


def restrict_csr(indptr: npt.NDArray[Any], ev: npt.NDArray[Any], dst: npt.NDArray[Any],
                 keep: BoolArray) -> tuple[IntArray, npt.NDArray[Any], npt.NDArray[np.int32]]:
    """The CSR of the transitions between kept states, renumbered in order: (row
    pointer, events, targets)."""
    if backend.wanted(dst.size):
        got: tuple[IntArray, npt.NDArray[Any], npt.NDArray[np.int32]] = \
            _kernels().restrict_csr(indptr, ev, dst, keep)
        return got
    newidx = (np.cumsum(keep, dtype=np.int64) - 1).astype(np.int32)
    kept = np.flatnonzero(keep)
    # a transition stays when both ends do; its source from the row pointer
    tkeep = np.repeat(keep, np.diff(indptr))
    tkeep &= keep[dst]
    out_ptr = np.zeros(kept.size + 1, dtype=np.int64)
    np.cumsum(_row_counts(tkeep, indptr)[kept], out=out_ptr[1:])
    return out_ptr, ev[tkeep], newidx[dst[tkeep]]


def _row_counts(mask: BoolArray, indptr: npt.NDArray[np.integer]) -> IntArray:
    """Per row of the CSR, how many of its entries ``mask`` holds."""
    n = indptr.size - 1
    out = np.zeros(n, dtype=np.int64)
    starts = indptr[:-1]
    nonempty = indptr[1:] > starts
    if nonempty.any():  # consecutive non-empty rows: each segment is exactly one row
        out[nonempty] = np.add.reduceat(mask, starts[nonempty], dtype=np.int64)
    return out


def bfs_tree(indptr: npt.NDArray[Any], dst: npt.NDArray[Any], roots: npt.NDArray[Any],
             n: int) -> tuple[IntArray, IntArray]:
    """Breadth-first from ``roots`` in that order, each state's successors ascending:
    (the states in visiting order, each state's predecessor; -1 at the roots and where
    unreached) — scipy's breadth_first_order from one root, or from a virtual one before
    several."""
    if roots.size == 0:
        return np.empty(0, dtype=np.int64), np.full(n, -1, dtype=np.int64)
    if backend.wanted(dst.size):
        got: tuple[IntArray, IntArray] = _kernels().bfs_tree(
            indptr, dst, roots.astype(np.int64), n)
        return got
    if roots.size == 1:
        order, pred = csgraph.breadth_first_order(_csr(indptr, dst, n), int(roots[0]),
                                                  directed=True, return_predecessors=True)
        pred = np.where(pred < 0, -1, pred)
    else:  # several initial states: one virtual root n before them all
        ip = np.concatenate([indptr, [indptr[-1] + roots.size]])
        ix = np.concatenate([dst, roots.astype(dst.dtype)])
        order, pred = csgraph.breadth_first_order(_csr(ip, ix, n + 1), n, directed=True,
                                                  return_predecessors=True)
        order, pred = order[1:], pred[:n]
        pred = np.where((pred < 0) | (pred == n), -1, pred)
    return order.astype(np.int64), pred.astype(np.int64)


def nontrivial_components(indptr: npt.NDArray[Any], src: npt.NDArray[Any],
                          dst: npt.NDArray[Any], edge_ok: BoolArray | None,
                          within: BoolArray | None) -> list[npt.NDArray[np.int32]]:
    """The SCCs with a cycle (more than one state, or a self-loop) over the transitions
    ``edge_ok`` allows (all when None), those with a state outside ``within`` dropped;
    each ascending, the components in the order of their smallest state.  Compiled:
    Pearce's algorithm on the CSR as it is; else scipy's strong components."""
    n = indptr.size - 1
    if n == 0:
        return []
    if backend.wanted(dst.size):
        ok = np.ones(dst.size, dtype=bool) if edge_ok is None else edge_ok
        flat, offs = _kernels().nontrivial_components(
            indptr, dst, ok, np.empty(0, dtype=bool) if within is None else within)
        return [flat[a:b] for a, b in zip(offs[:-1].tolist(), offs[1:].tolist(), strict=True)]
    if edge_ok is None:
        g = _csr(indptr, dst, n)
        loops = src == dst
    else:  # the transitions are sorted by source, so a mask keeps them grouped
        s, d = src[edge_ok], dst[edge_ok]
        g = _csr(row_pointer(s, n), d.astype(np.int32, copy=False), n)
        loops = (src == dst) & edge_ok
    _, labels = csgraph.connected_components(g, directed=True, connection="strong")
    good = np.bincount(labels) > 1
    good[labels[src[loops]]] = True
    if within is not None:
        good[labels[~within]] = False
    sel = np.flatnonzero(good[labels])
    if sel.size == 0:
        return []
    lab = labels[sel]
    order = np.argsort(lab, kind="stable")
    sel, lab = sel[order], lab[order]
    bounds = np.flatnonzero(np.diff(lab)) + 1
    comps = [c.astype(np.int32) for c in np.split(sel, bounds)]
    comps.sort(key=lambda c: int(c[0]))
    return comps


def shortest_cycle(indptr: npt.NDArray[Any], dst: npt.NDArray[Any], edge_ok: BoolArray,
                   v: int) -> list[int] | None:
    """A shortest cycle through ``v`` (its states from v on) over the transitions
    ``edge_ok`` allows, breadth-first, successors in transition order — compiled; None
    where the compiled form does not apply (the caller's own search runs)."""
    if not backend.wanted(dst.size):
        return None
    seq = _kernels().shortest_cycle(indptr, dst, edge_ok, v)
    if seq.size == 0:
        raise ValueError("no cycle through the state")
    out: list[int] = seq.tolist()
    return out


class HopRows:
    """Each hop of a cycle read off its row of the CSR (compiled): its event — its
    smallest uncontrollable one if it has one, else its smallest — and its number of
    parallel transitions."""

    def __init__(self, indptr: npt.NDArray[Any], dst: npt.NDArray[Any],
                 ev: npt.NDArray[Any], edge_ok: BoolArray, controllable: BoolArray) -> None:
        self.rows = (indptr, dst, ev, edge_ok, controllable)

    def hops(self, states: Any) -> tuple[list[int], list[int]] | None:
        """(events, parallel counts) of the cycle's hops; None if one is no transition."""
        flat = np.asarray(states, dtype=np.int64)
        events, counts, ok = _kernels().hop_events(
            *self.rows, flat, np.array([0, flat.size], dtype=np.int64))
        return (events.tolist(), counts.tolist()) if ok else None


def hop_rows(indptr: npt.NDArray[Any], dst: npt.NDArray[Any], ev: npt.NDArray[Any],
             edge_ok: BoolArray | None, controllable: BoolArray) -> HopRows | None:
    """A :class:`HopRows` where the compiled form applies (no sort needed), else None
    (the caller sorts its own index of hops)."""
    if not backend.wanted(dst.size):
        return None
    ok = np.ones(dst.size, dtype=bool) if edge_ok is None else edge_ok
    return HopRows(indptr, dst, ev, ok, controllable)


def bounded_cycles(indptr: npt.NDArray[Any], dst: npt.NDArray[Any], edge_ok: BoolArray,
                   comps: list[npt.NDArray[Any]], order: npt.NDArray[Any],
                   length_bound: int, budget: int, cap: int
                   ) -> tuple[list[list[int]], int, bool] | None:
    """The elementary cycles of at most ``length_bound`` states, component by component,
    each rooted at its lowest-ranked state (``order``), at most ``cap`` of them, each
    successor looked at spending one unit of ``budget``: (the cycles, the budget left,
    whether it ran out) — compiled; None where the compiled form does not apply (the
    caller's own search runs: the same cycles in the same order)."""
    if not backend.wanted(dst.size):
        return None
    k = _kernels()
    comp_of = np.full(indptr.size - 1, -1, dtype=np.int64)
    for i, comp_arr in enumerate(comps):
        comp_of[comp_arr] = i
    rank = np.asarray(order, dtype=np.int64)
    # each component's roots in rank order: a bucket pass when ranks are distinct
    roots, comp_ids, ok = k.roots_by_component(comp_of, len(comps), rank) \
        if rank.size and int(rank.min()) >= -1 else (None, None, False)
    if not ok:
        roots = _joined([c[np.argsort(order[c], kind="stable")] for c in comps])
        comp_ids = _joined([np.full(c.size, i, dtype=np.int64) for i, c in enumerate(comps)])
    flat, offs, left, ran_out = k.bounded_cycles(
        indptr, dst, edge_ok, comp_of, comp_ids, roots, rank, length_bound,
        max(budget, 0), cap)
    bounds = offs.tolist()
    states = flat.tolist()
    cycles = [states[a:b] for a, b in zip(bounds[:-1], bounds[1:], strict=True)]
    return cycles, int(left), bool(ran_out)


def _joined(parts: list[npt.NDArray[Any]]) -> IntArray:
    return np.concatenate(parts).astype(np.int64) if parts else np.empty(0, dtype=np.int64)


def unique_ints(a: npt.NDArray[Any]) -> npt.NDArray[Any]:
    """The distinct values of an integer array, ascending — without :func:`numpy.unique`,
    whose algorithm for integers changed between numpy releases (2.3+ hashes; 8–17×
    slower on int64 than 2.2's sort): an array already strictly increasing (as files are
    written) is returned as it is, otherwise one sort and a comparison of neighbours."""
    if a.size < 2:
        return np.array(a, copy=True)
    if bool((a[1:] > a[:-1]).all()):
        return a
    s: npt.NDArray[Any] = np.sort(a, kind="stable")
    keep = np.empty(s.size, dtype=bool)
    keep[0] = True
    np.not_equal(s[1:], s[:-1], out=keep[1:])
    return s[keep]


def warm() -> None:
    """Import numba and set up its registries with one call of a small kernel (numba does
    that on a process's first call, ~0.15 s, whichever kernel it is)."""
    _kernels().warm()


def prepare(n_bytes: int) -> threading.Thread | None:
    """Before reading an input of ``n_bytes`` that will go to the compiled kernels
    (``check`` of a large file), import numba and set up its registries in a thread:
    the file's bytes are read meanwhile.  The caller joins the thread after the read, so
    nothing exits while numba is half imported.  Small inputs, or no numba: None."""
    if not backend.wanted(n_bytes // backend.PREPARE_BYTES_PER_ELEMENT):
        return None
    thread = threading.Thread(target=warm, name="des-auv-numba", daemon=True)
    thread.start()
    return thread
