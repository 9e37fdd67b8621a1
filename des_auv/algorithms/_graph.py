"""The graph plumbing every algorithm shares, named once (as scipy.sparse.csgraph keeps
its conversions in ``_tools``/``_validation``).

* :func:`csr` — a scipy CSR adjacency matrix from a row pointer and targets;
* :func:`forward_graph` / :func:`backward_graph` — an automaton's transitions as CSR
  matrices, forward (cached on the value) and reversed;
* :func:`restricted` — the CSR of a subset of the transitions (an edge mask, a set of
  live states);
* :func:`search_from` — the states reachable from a set of start states (breadth-first,
  in scipy's C code, several starts through one virtual source; compiled for large
  graphs, :mod:`des_auv._kernels`);
* :func:`component_tables` — per component of a composition, its dense δ table and the
  column of each global event (for the exploration engine and every product-based check).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
import scipy.sparse as sp
from scipy.sparse import csgraph

from .. import _native
from ..automaton import Automaton, BoolArray, Event, IntArray, csr_indptr

__all__ = ["csr", "forward_graph", "backward_graph", "restricted", "search_from", "level_search",
           "component_tables", "csr_indptr"]


def csr(indptr: npt.NDArray[np.int64], targets: npt.NDArray[np.integer], n: int
        ) -> sp.csr_matrix:
    """A boolean-weighted (int8) CSR matrix with the given row pointer and columns."""
    data = np.ones(targets.size, dtype=np.int8)
    return sp.csr_matrix((data, targets, indptr), shape=(n, n))


def forward_graph(aut: Automaton) -> sp.csr_matrix:
    """The transitions as a CSR matrix source → target (cached on the automaton)."""
    g = aut.derived.forward_graph
    if g is None:
        g = csr(aut.indptr, aut.dst, aut.n_states)
        aut.derived.forward_graph = g
    return g


def backward_graph(aut: Automaton) -> sp.csr_matrix:
    """The transitions reversed, target → source: the forward matrix transposed (scipy's
    CSR → CSC conversion, a counting sort in C — 5 bytes a transition, no source array;
    the same counting sort compiled for large automata)."""
    if _native.wanted(aut.n_transitions):
        indptr, indices = _native.reach_kernels().csr_transpose(aut.indptr, aut.dst, aut.n_states)
        return csr(indptr, indices, aut.n_states)
    out: sp.csr_matrix = forward_graph(aut).T.tocsr()
    return out


def restricted(src: IntArray, dst: IntArray, n: int, keep: BoolArray | None = None,
               *, reverse: bool = False) -> sp.csr_matrix:
    """The CSR of the transitions ``src[i] → dst[i]`` with ``keep[i]`` (all when None),
    grouped by source (or by target with ``reverse``); the arrays need not be sorted."""
    s, d = (src, dst) if keep is None else (src[keep], dst[keep])
    if reverse:
        s, d = d, s
    order = np.argsort(s, kind="stable") if s.size > 1 and bool((s[1:] < s[:-1]).any()) \
        else None
    if order is not None:
        s, d = s[order], d[order]
    return csr(csr_indptr(s, n), d.astype(np.int32, copy=False), n)


# Above this many edges a search runs level by level in numpy on the CSR arrays as they
# are: csgraph first copies the matrix with float64 weights (8 bytes an edge).  Large
# graphs here are compositions, broad and shallow, where a level costs little.
LEVEL_SEARCH_EDGES = 1 << 24


def level_search(indptr: npt.NDArray[np.integer], indices: npt.NDArray[np.integer],
                 starts: npt.NDArray[np.integer], n: int) -> BoolArray:
    """Mask of the states reachable from ``starts`` along the CSR graph (breadth-first,
    a whole level at a time; memory: the mask and one level's edges)."""
    seen = np.zeros(n, dtype=bool)
    stamp = np.zeros(n, dtype=np.int32)  # scratch: which occurrence of a state owns it
    frontier = np.unique(np.asarray(starts, dtype=np.int64))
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


def search_from(graph: sp.csr_matrix, starts: npt.NDArray[np.integer], n: int) -> BoolArray:
    """Mask of the states reachable in ``graph`` from any state in ``starts``."""
    mask = np.zeros(n, dtype=bool)
    if starts.size == 0 or n == 0:
        return mask
    if _native.wanted(graph.nnz):
        return np.asarray(_native.reach_kernels().csr_reach(graph.indptr, graph.indices,
                                                      np.asarray(starts), n))
    if graph.nnz >= LEVEL_SEARCH_EDGES:
        return level_search(graph.indptr, graph.indices, starts, n)
    if starts.size == 1:
        order = csgraph.breadth_first_order(graph, int(starts[0]), directed=True,
                                            return_predecessors=False)
    else:
        # One virtual source n with an edge to every start state.
        indptr = np.concatenate([graph.indptr, [graph.indptr[-1] + starts.size]])
        indices = np.concatenate([graph.indices, starts.astype(graph.indices.dtype)])
        data = np.ones(indices.size, dtype=np.int8)
        g2 = sp.csr_matrix((data, indices, indptr), shape=(n + 1, n + 1))
        order = csgraph.breadth_first_order(g2, n, directed=True, return_predecessors=False)
        order = order[order < n]
    mask[order] = True
    return mask


def component_tables(automata: Sequence[Automaton], events: Sequence[Event]
                     ) -> list[tuple[npt.NDArray[np.int32], npt.NDArray[np.int64]]]:
    """Per component: its dense (n_j, |Σ_j|) δ table (-1 undefined) and, per global
    event, the component's column for it (-1: not in the component's alphabet)."""
    out = []
    gidx = {e.name: i for i, e in enumerate(events)}
    for a in automata:
        col = np.full(len(events), -1, dtype=np.int64)
        for j, e in enumerate(a.events):
            if e in gidx:  # a component event outside the global alphabet never occurs
                col[gidx[e]] = j
        out.append((a.delta_table(), col))
    return out
