"""Compiled kernels of the load and trim path, kept as machine code (:mod:`._objcode`).

The kernels a large ``load`` + ``trim`` runs, so that a fresh process does them without
importing numba (its start-up was a third of loading a million states); the rest of the
compiled kernels, which ``check`` adds, stay in :mod:`des_auv._kernels`.  Outputs are
arrays the caller allocates; each function here allocates them and calls its kernel.

- :func:`triples_order` — whether (source, event, target) rows are strictly increasing
  and the first row whose (source, event) repeats the previous row's.
- :func:`csr_reach` — breadth-first search over a CSR graph from several roots (Moore
  1959), a FIFO queue in one array.
- :func:`csr_transpose` — the reverse CSR by a counting sort (stable: sources ascending
  within each target's row, as scipy's CSR → CSC conversion gives).
- :func:`restrict_csr` — the sub-automaton's CSR over the kept states, renumbered.
- :func:`row_pointer` — a CSR row pointer by counting.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from ._objcode import KernelModule

_K = KernelModule(__name__)

# The dtypes an automaton's arrays have (row pointer int64, states int32, events the
# smallest of int8/16/32) and scipy's graphs (int32 or int64 throughout); a call with
# others goes to numba's njit.
_IDX = ("i4", "i8")
_EV = ("i1", "i2", "i4")


@_K.kernel(*[("i4[:]", f"{e}[:]", "i4[:]") for e in _EV])
def _triples_order(src: Any, ev: Any, dst: Any) -> int:
    """-2 when not strictly increasing by (source, event, target); else the first row
    whose (source, event) equals the previous row's, or -1."""
    first_pair = -1
    for i in range(1, src.size):
        s0, e0, d0, s1, e1, d1 = src[i - 1], ev[i - 1], dst[i - 1], src[i], ev[i], dst[i]
        if s1 < s0 or (s1 == s0 and (e1 < e0 or (e1 == e0 and d1 <= d0))):
            return -2
        if first_pair < 0 and s1 == s0 and e1 == e0:
            first_pair = i
    return first_pair


def triples_order(src: npt.NDArray[Any], ev: npt.NDArray[Any], dst: npt.NDArray[Any]
                  ) -> tuple[bool, int]:
    """(strictly increasing by (source, event, target), first row whose (source, event)
    equals the previous row's, or -1)."""
    r = _triples_order(src, ev, dst)
    return (False, -1) if r == -2 else (True, r)


@_K.kernel(*[(p, i, f"{r}[:]", "?[:]", "i4[:]")
             for p, i in (("i4[:]", "i4[:]"), ("i8[:]", "i8[:]"), ("i8[:]", "i4[:]"))
             for r in _IDX])
def _csr_reach(indptr: Any, indices: Any, roots: Any, seen: Any, queue: Any) -> int:
    tail = 0
    for r in roots:
        if not seen[r]:
            seen[r] = True
            queue[tail] = r
            tail += 1
    head = 0
    while head < tail:
        v = queue[head]
        head += 1
        for k in range(indptr[v], indptr[v + 1]):
            w = indices[k]
            if not seen[w]:
                seen[w] = True
                queue[tail] = w
                tail += 1
    return tail


def csr_reach(indptr: npt.NDArray[Any], indices: npt.NDArray[Any], roots: npt.NDArray[Any],
              n: int) -> npt.NDArray[np.bool_]:
    """Mask of the states reachable from ``roots`` along the CSR graph."""
    seen = np.zeros(n, dtype=np.bool_)
    _csr_reach(indptr, indices, roots, seen, np.empty(n, dtype=np.int32))
    return seen


@_K.kernel(("i8[:]", "i4[:]", "i8[:]", "i4[:]", "i8[:]"))
def _csr_transpose(indptr: Any, indices: Any, counts: Any, out: Any, fill: Any) -> int:
    n = counts.size - 1
    for k in range(indices.size):
        counts[indices[k] + 1] += 1
    for v in range(n):
        counts[v + 1] += counts[v]
    for v in range(n):
        fill[v] = counts[v]
    for v in range(n):
        for k in range(indptr[v], indptr[v + 1]):
            w = indices[k]
            out[fill[w]] = v
            fill[w] += 1
    return 0


def csr_transpose(indptr: npt.NDArray[Any], indices: npt.NDArray[Any], n: int
                  ) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int32]]:
    """(row pointer, column indices) of the transposed graph."""
    counts = np.zeros(n + 1, dtype=np.int64)
    out = np.empty(indices.size, dtype=np.int32)
    _csr_transpose(indptr, indices, counts, out, np.empty(n, dtype=np.int64))
    return counts, out


@_K.kernel(("i8[:]", "i4[:]", "?[:]", "i4[:]"))
def _restrict_count(indptr: Any, dst: Any, keep: Any, newidx: Any) -> int:
    """The new numbers of the kept states (into ``newidx``); the transitions kept."""
    k = 0
    for v in range(keep.size):
        newidx[v] = k
        if keep[v]:
            k += 1
    m = 0
    for v in range(keep.size):
        if keep[v]:
            for j in range(indptr[v], indptr[v + 1]):
                if keep[dst[j]]:
                    m += 1
    return m


@_K.kernel(*[("i8[:]", f"{e}[:]", "i4[:]", "?[:]", "i4[:]", "i8[:]", f"{e}[:]", "i4[:]")
             for e in _EV])
def _restrict_fill(indptr: Any, ev: Any, dst: Any, keep: Any, newidx: Any,
                   out_ptr: Any, out_ev: Any, out_dst: Any) -> int:
    m = 0
    for v in range(keep.size):
        if keep[v]:
            for j in range(indptr[v], indptr[v + 1]):
                w = dst[j]
                if keep[w]:
                    out_ev[m] = ev[j]
                    out_dst[m] = newidx[w]
                    m += 1
            out_ptr[newidx[v] + 1] = m
    return m


def restrict_csr(indptr: npt.NDArray[Any], ev: npt.NDArray[Any], dst: npt.NDArray[Any],
                 keep: npt.NDArray[np.bool_]
                 ) -> tuple[npt.NDArray[np.int64], npt.NDArray[Any], npt.NDArray[np.int32]]:
    """The CSR of the transitions between kept states, renumbered in order: (row
    pointer, events, targets)."""
    newidx = np.empty(keep.size, dtype=np.int32)
    m = _restrict_count(indptr, dst, keep, newidx)
    k = int(np.count_nonzero(keep))
    out_ptr = np.zeros(k + 1, dtype=np.int64)
    out_ev = np.empty(m, dtype=ev.dtype)
    out_dst = np.empty(m, dtype=np.int32)
    _restrict_fill(indptr, ev, dst, keep, newidx, out_ptr, out_ev, out_dst)
    return out_ptr, out_ev, out_dst


@_K.kernel(("i4[:]", "i8[:]"), ("i8[:]", "i8[:]"))
def _row_pointer(rows: Any, ptr: Any) -> int:
    n = ptr.size - 1
    for r in rows:
        ptr[r + 1] += 1
    for q in range(n):
        ptr[q + 1] += ptr[q]
    return 0


def row_pointer(rows: npt.NDArray[Any], n: int) -> npt.NDArray[np.int64]:
    """The CSR row pointer of entries grouped by ``rows`` (a count per row, summed)."""
    ptr = np.zeros(n + 1, dtype=np.int64)
    _row_pointer(rows, ptr)
    return ptr


def source() -> str:
    """Where this process's kernels came from: "cache", "compiled" or "njit"."""
    return _K.source
