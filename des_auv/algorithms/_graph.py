"""The graph plumbing every algorithm shares, named once (as scipy.sparse.csgraph keeps
its conversions in ``_tools``/``_validation``).

* :func:`csr` — a scipy CSR adjacency matrix from a row pointer and targets;
* :func:`forward_graph` / :func:`backward_graph` — an automaton's transitions as CSR
  matrices, forward (cached on the value) and reversed;
* :func:`restricted` — the CSR of a subset of the transitions (an edge mask, a set of
  live states);
* :func:`search_from` — the states reachable from a set of start states (breadth-first,
  in scipy's C code, several starts through one virtual source; compiled for large
  graphs, :mod:`des_auv._accel`);
* :func:`component_tables` — per component of a composition, its dense δ table and the
  column of each global event (for the exploration engine and every product-based check).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
import scipy.sparse as sp

from .. import _accel
from .._accel import level_search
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
    indptr, indices = _accel.csr_transpose(aut.indptr, aut.dst, aut.n_states)
    return csr(indptr, indices, aut.n_states)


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


def search_from(graph: sp.csr_matrix, starts: npt.NDArray[np.integer], n: int) -> BoolArray:
    """Mask of the states reachable in ``graph`` from any state in ``starts``."""
    return _accel.reach(graph.indptr, graph.indices, np.asarray(starts), n)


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
