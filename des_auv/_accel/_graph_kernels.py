"""The graph kernels, compiled by numba where it is installed (:mod:`.backend`); the
public functions of :mod:`des_auv._accel.graph` decide when they apply and hold the
numpy/scipy paths they stand in for (the tests compare the two).

Load and trim:

- :func:`triples_order` — whether (source, event, target) rows are strictly increasing
  and the first row whose (source, event) repeats the previous row's.
- :func:`csr_reach` — breadth-first search over a CSR graph from several roots (Moore
  1959), a FIFO queue in one array.
- :func:`csr_transpose` — the reverse CSR by a counting sort (stable: sources ascending
  within each target's row, as scipy's CSR → CSC conversion gives).
- :func:`restrict_csr` — the sub-automaton's CSR over the kept states, renumbered.
- :func:`row_pointer` — a CSR row pointer by counting.

Cycles and witnesses:

- :func:`scc_labels` — strongly connected components (Pearce 2016), and
  :func:`nontrivial_components` those with a cycle, grouped.
- :func:`bounded_cycles` — the elementary cycles of at most L states whose lowest-ranked
  state is the root, a depth-bounded DFS (as networkx's ``simple_cycles`` with a
  ``length_bound``), under an edge-visit budget; :func:`roots_by_component` orders its
  roots, :func:`hop_events` names a cycle's hops.
- :func:`shortest_cycle` (breadth-first from a state back to it), :func:`bfs_tree` (the
  witness tree).

Outputs are arrays the caller allocates where a kernel fills them; the functions without
a leading underscore allocate them and call their kernel.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from .backend import compiled, entry


@entry
@compiled()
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


@entry
@compiled()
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


@entry
@compiled()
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


@entry
@compiled()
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


@entry
@compiled()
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


@entry
@compiled()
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



@entry
@compiled()
def bounded_cycles(indptr: Any, dst: Any, edge_ok: Any, comp_of: Any, comp_ids: Any,
                   roots: Any, rank: Any, max_length: int, budget: int, cap: int
                   ) -> tuple[Any, Any, int, bool]:
    """Elementary cycles of at most ``max_length`` states, root by root.

    ``roots`` lists, component by component (``comp_ids[i]`` the component of root i,
    ``comp_of`` every state's component or -1), the roots in their search order; a
    cycle found from a root enters only states of its component ranked above it.  A
    state's successors are its distinct targets over the transitions ``edge_ok``
    allows, ascending.  Each successor looked at spends one unit of ``budget``; the
    search stops after ``cap`` cycles.  Returns (the cycles' states laid end to end,
    their start offsets, the budget left, whether it ran out).
    """
    n = indptr.size - 1
    out = np.empty(1024, dtype=np.int64)
    offs = np.zeros(1024, dtype=np.int64)
    n_out, n_cyc = 0, 0
    # successor lists of the states on the path: distinct, ascending; one slice per depth
    succ = np.empty(1024, dtype=np.int64)
    s_lo = np.empty(max_length + 1, dtype=np.int64)
    s_hi = np.empty(max_length + 1, dtype=np.int64)
    s_at = np.empty(max_length + 1, dtype=np.int64)
    path = np.empty(max_length + 1, dtype=np.int64)
    on_path = np.zeros(n, dtype=np.bool_)
    left = budget
    for i in range(roots.size):
        root, comp = roots[i], comp_ids[i]
        r0 = rank[root]
        depth = 0
        path[0] = root
        on_path[root] = True
        succ, top = _successors(succ, 0, indptr, dst, edge_ok, root)
        s_lo[0], s_hi[0], s_at[0] = 0, top, 0
        while depth >= 0:
            advanced = False
            while s_at[depth] < s_hi[depth]:
                w = succ[s_at[depth]]
                s_at[depth] += 1
                left -= 1
                if left < 0:
                    return out[:n_out], offs[:n_cyc + 1], left, True
                if w == root:
                    need = n_out + depth + 1
                    while need > out.size:
                        out = _grow(out)
                    for j in range(depth + 1):
                        out[n_out + j] = path[j]
                    n_out = need
                    n_cyc += 1
                    if n_cyc >= offs.size:
                        offs = _grow(offs)
                    offs[n_cyc] = n_out
                    if n_cyc >= cap:
                        return out[:n_out], offs[:n_cyc + 1], left, False
                elif (depth + 1 < max_length and comp_of[w] == comp and not on_path[w]
                      and rank[w] > r0):
                    depth += 1
                    path[depth] = w
                    on_path[w] = True
                    lo = s_hi[depth - 1]
                    succ, top = _successors(succ, lo, indptr, dst, edge_ok, w)
                    s_lo[depth], s_hi[depth], s_at[depth] = lo, top, lo
                    advanced = True
                    break
            if not advanced:
                on_path[path[depth]] = False
                depth -= 1
    return out[:n_out], offs[:n_cyc + 1], left, False


@compiled()
def _successors(succ: Any, lo: int, indptr: Any, dst: Any, edge_ok: Any, v: int
                ) -> tuple[Any, int]:
    """v's distinct targets over the allowed transitions, ascending, written at
    succ[lo:]: (the buffer, grown if need be, and the end of what was written)."""
    top = lo
    for k in range(indptr[v], indptr[v + 1]):
        if edge_ok[k]:
            if top >= succ.size:
                succ = _grow(succ)
            succ[top] = dst[k]
            top += 1
    _sort_unique(succ, lo, top)
    return succ, lo + _unique_len(succ, lo, top)


@compiled()
def _grow(a: Any) -> Any:
    b = np.empty(2 * a.size, dtype=a.dtype)
    b[:a.size] = a
    return b


@compiled()
def _sort_unique(a: Any, lo: int, hi: int) -> None:
    """Sort a[lo:hi]: by insertion for the few entries of a usual row."""
    if hi - lo > 32:
        a[lo:hi] = np.sort(a[lo:hi])
        return
    for i in range(lo + 1, hi):
        x = a[i]
        j = i - 1
        while j >= lo and a[j] > x:
            a[j + 1] = a[j]
            j -= 1
        a[j + 1] = x


@compiled()
def _unique_len(a: Any, lo: int, hi: int) -> int:
    """Drop repeats from the sorted a[lo:hi] in place; the number left."""
    if hi <= lo:
        return 0
    k = lo
    for i in range(lo + 1, hi):
        if a[i] != a[k]:
            k += 1
            a[k] = a[i]
    return k - lo + 1


@compiled()
def scc_labels(indptr: Any, dst: Any, edge_ok: Any) -> Any:
    """The strongly connected component of every state over the transitions ``edge_ok``
    allows, numbered in the order they are completed (Pearce 2016, "A space-efficient
    algorithm for finding strongly connected components": one rindex per state — the
    visit index while the state is open, its component once closed — so each transition
    costs a single random read)."""
    n = indptr.size - 1
    rindex = np.zeros(n, dtype=np.int64)
    root = np.zeros(n, dtype=np.bool_)
    call = np.empty(n, dtype=np.int64)  # the DFS path
    edge = np.empty(n, dtype=np.int64)  # next transition of each path entry
    stack = np.empty(n, dtype=np.int64)  # open states that are not roots
    index = 1
    c = n - 1
    sp = 0
    for r in range(n):
        if rindex[r] != 0:
            continue
        depth = 0
        call[0], edge[0] = r, indptr[r]
        root[r] = True
        rindex[r] = index
        index += 1
        while depth >= 0:
            v = call[depth]
            k = edge[depth]
            if k < indptr[v + 1]:
                edge[depth] = k + 1
                if not edge_ok[k]:
                    continue
                w = dst[k]
                if rindex[w] == 0:
                    depth += 1
                    call[depth], edge[depth] = w, indptr[w]
                    root[w] = True
                    rindex[w] = index
                    index += 1
                elif rindex[w] < rindex[v]:
                    rindex[v] = rindex[w]
                    root[v] = False
                continue
            depth -= 1  # v is done
            if root[v]:
                index -= 1
                while sp > 0 and rindex[v] <= rindex[stack[sp - 1]]:
                    sp -= 1
                    rindex[stack[sp]] = c
                    index -= 1
                rindex[v] = c
                c -= 1
            else:
                stack[sp] = v
                sp += 1
            if depth >= 0:
                u = call[depth]
                if rindex[v] < rindex[u]:
                    rindex[u] = rindex[v]
                    root[u] = False
    return (n - 1) - rindex


@compiled()
def group_components(label: Any, good: Any) -> tuple[Any, Any]:
    """The states of the components ``good`` marks, each ascending, the components in
    the order of their smallest state: (states end to end, start offsets)."""
    n = label.size
    n_comp = good.size
    size = np.zeros(n_comp, dtype=np.int64)
    first = np.full(n_comp, -1, dtype=np.int64)
    rank = np.full(n_comp, -1, dtype=np.int64)
    n_good = 0
    for v in range(n):
        c = label[v]
        if good[c]:
            if first[c] < 0:
                first[c] = v
                rank[c] = n_good
                n_good += 1
            size[c] += 1
    offs = np.zeros(n_good + 1, dtype=np.int64)
    for c in range(n_comp):
        if rank[c] >= 0:
            offs[rank[c] + 1] = size[c]
    for i in range(n_good):
        offs[i + 1] += offs[i]
    fill = offs[:-1].copy()
    out = np.empty(offs[n_good], dtype=np.int32)
    for v in range(n):
        c = label[v]
        if good[c]:
            out[fill[rank[c]]] = v
            fill[rank[c]] += 1
    return out, offs


@entry
@compiled()
def shortest_cycle(indptr: Any, dst: Any, edge_ok: Any, v: int) -> Any:
    """A shortest cycle through ``v`` (its states from v on): breadth-first from v,
    successors in transition order, the first transition back into v found closing it;
    empty if there is none."""
    n = indptr.size - 1
    parent = np.full(n, -2, dtype=np.int64)
    queue = np.empty(n, dtype=np.int64)
    parent[v] = -1
    queue[0] = v
    head, tail = 0, 1
    while head < tail:
        u = queue[head]
        head += 1
        for k in range(indptr[u], indptr[u + 1]):
            if not edge_ok[k]:
                continue
            w = dst[k]
            if w == v:
                length = 1
                x = u
                while x != v:
                    x = parent[x]
                    length += 1
                seq = np.empty(length, dtype=np.int64)
                x = u
                j = length - 1
                while True:
                    seq[j] = x
                    if x == v:
                        break
                    x = parent[x]
                    j -= 1
                return seq
            if parent[w] == -2:
                parent[w] = u
                queue[tail] = w
                tail += 1
    return np.empty(0, dtype=np.int64)


@entry
@compiled()
def hop_events(indptr: Any, dst: Any, ev: Any, edge_ok: Any, controllable: Any,
               flat: Any, offs: Any) -> tuple[Any, Any, bool]:
    """For the cycles ``flat[offs[i]:offs[i+1]]``: each hop's event — its smallest
    uncontrollable one if it has one, else its smallest — and its number of parallel
    transitions; False if a hop is not a transition ``edge_ok`` allows."""
    events = np.empty(flat.size, dtype=np.int64)
    counts = np.empty(flat.size, dtype=np.int64)
    for i in range(offs.size - 1):
        a, b = offs[i], offs[i + 1]
        for j in range(a, b):
            u = flat[j]
            w = flat[j + 1] if j + 1 < b else flat[a]
            best = -1
            best_c = True
            count = 0
            for k in range(indptr[u], indptr[u + 1]):
                if edge_ok[k] and dst[k] == w:
                    e = ev[k]
                    c = controllable[e]
                    count += 1
                    if best < 0 or (best_c and not c) or (c == best_c and e < best):
                        best, best_c = e, c
            if count == 0:
                return events, counts, False
            events[j] = best
            counts[j] = count
    return events, counts, True


@entry
@compiled()
def nontrivial_components(indptr: Any, dst: Any, edge_ok: Any, within: Any
                          ) -> tuple[Any, Any]:
    """The SCCs with a cycle (more than one state, or a self-loop) over the transitions
    ``edge_ok`` allows, those with a state outside ``within`` dropped (an empty
    ``within``: none dropped), grouped as :func:`group_components` does."""
    label = scc_labels(indptr, dst, edge_ok)
    n = label.size
    n_comp = 0
    for v in range(n):
        if label[v] + 1 > n_comp:
            n_comp = label[v] + 1
    size = np.zeros(n_comp, dtype=np.int64)
    for v in range(n):
        size[label[v]] += 1
    good = size > 1
    for v in range(n):
        for k in range(indptr[v], indptr[v + 1]):
            if edge_ok[k] and dst[k] == v:
                good[label[v]] = True
    if within.size:
        for v in range(n):
            if not within[v]:
                good[label[v]] = False
    grouped: tuple[Any, Any] = group_components(label, good)
    return grouped


@entry
@compiled()
def roots_by_component(comp_of: Any, n_comps: int, rank: Any) -> tuple[Any, Any, bool]:
    """The states of each component (``comp_of``, -1 for none) in ascending ``rank``,
    component after component: (states, their components, False if two states of a
    component share a rank ≥ 0 — the caller then sorts).  Ranks are -1 or distinct:
    the -1s come first, by index."""
    n = comp_of.size
    top = 0
    for v in range(n):
        if rank[v] + 1 > top:
            top = rank[v] + 1
    inv = np.full(top, -1, dtype=np.int64)
    size = np.zeros(n_comps + 1, dtype=np.int64)
    for v in range(n):
        c = comp_of[v]
        if c >= 0:
            size[c + 1] += 1
            r = rank[v]
            if r >= 0:
                if inv[r] >= 0:
                    return np.empty(0, np.int64), np.empty(0, np.int64), False
                inv[r] = v
    for c in range(n_comps):
        size[c + 1] += size[c]
    fill = size[:-1].copy()
    roots = np.empty(size[n_comps], dtype=np.int64)
    comps = np.empty(size[n_comps], dtype=np.int64)
    for v in range(n):  # rank -1 first, in index order
        c = comp_of[v]
        if c >= 0 and rank[v] < 0:
            roots[fill[c]] = v
            comps[fill[c]] = c
            fill[c] += 1
    for r in range(top):
        v = inv[r]
        if v >= 0:
            c = comp_of[v]
            roots[fill[c]] = v
            comps[fill[c]] = c
            fill[c] += 1
    return roots, comps, True


@entry
@compiled()
def bfs_tree(indptr: Any, indices: Any, roots: Any, n: int) -> tuple[Any, Any]:
    """Breadth-first from ``roots`` (in that order), each state's successors in ascending
    order: (the states in visiting order, each state's predecessor; -1 at the roots and
    where unreached) — what scipy's breadth_first_order gives (it sorts each row) from
    one root, or from a virtual one before several."""
    succ = np.empty(64, dtype=np.int64)
    pred = np.full(n, -1, dtype=np.int64)
    seen = np.zeros(n, dtype=np.bool_)
    order = np.empty(n, dtype=np.int64)
    tail = 0
    for r in roots:
        if not seen[r]:
            seen[r] = True
            order[tail] = r
            tail += 1
    head = 0
    while head < tail:
        v = order[head]
        head += 1
        d = indptr[v + 1] - indptr[v]
        if d > succ.size:
            succ = np.empty(2 * d, dtype=np.int64)
        succ[:d] = indices[indptr[v]:indptr[v + 1]]
        _sort_unique(succ, 0, d)
        for j in range(d):  # (a repeated target is seen the second time: skipped)
            w = succ[j]
            if not seen[w]:
                seen[w] = True
                pred[w] = v
                order[tail] = w
                tail += 1
    return order[:tail].copy(), pred


def warm() -> None:
    """One call of a small kernel: numba sets up its typing and lowering registries on a
    process's first call (~0.15 s), whichever kernel it is."""
    _warm_entry(np.zeros(1, dtype=np.int64), 0, 0)


_warm_entry = entry(_unique_len)
