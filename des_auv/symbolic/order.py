"""Variable orders for a synchronous product: which component's bits come first.

The BDD of a product's reachable set is small when components that synchronise sit
close in the order.  Components are placed whole (their current- and next-state bits
interleaved, most significant first), in the given order or in the order the FORCE
heuristic finds: Aloul, Markov & Sakallah, "FORCE: a fast and easy-to-implement
variable-ordering heuristic", GLSVLSI 2003 — each event is a hyperedge over the
components that use it; every round moves each component to the mean of its
hyperedges' centres of gravity and sorts; the order with the least total span is kept.
FORCE is local: it runs from the given order and from the reverse Cuthill–McKee order of
the interaction graph (components adjacent when they share an event; Cuthill & McKee
1969), which puts a chain or a ring given in any order back in line, and the better
result is taken.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import reverse_cuthill_mckee

__all__ = ["force_order", "total_span"]


def total_span(order: Sequence[int], edges: Sequence[Sequence[int]]) -> int:
    """Σ over hyperedges of (last position − first position) in ``order``."""
    pos = {c: i for i, c in enumerate(order)}
    return sum(max(pos[c] for c in e) - min(pos[c] for c in e) for e in edges if len(e) > 1)


def force_order(n: int, edges: Sequence[Sequence[int]], rounds: int = 50) -> list[int]:
    """A component order for ``n`` components linked by hyperedges ``edges`` (lists of
    component indices); never a worse span than 0..n-1."""
    hyper = [sorted({int(c) for c in e}) for e in edges if len(set(e)) > 1]
    if not hyper or n < 3:
        return list(range(n))
    best = _force(n, hyper, list(range(n)), rounds)
    rows = [a for e in hyper for a in e for b in e if a != b]
    cols = [b for e in hyper for a in e for b in e if a != b]
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n)).tocsr()
    rcm = [int(c) for c in reverse_cuthill_mckee(graph, symmetric_mode=True)]
    other = _force(n, hyper, rcm, rounds)
    return other if total_span(other, hyper) < total_span(best, hyper) else best


def _force(n: int, edges: list[list[int]], order: list[int], rounds: int) -> list[int]:
    member: list[list[int]] = [[] for _ in range(n)]
    for k, e in enumerate(edges):
        for c in e:
            member[c].append(k)
    best, best_span = order, total_span(order, edges)
    pos = [0.0] * n
    for i, c in enumerate(order):
        pos[c] = float(i)
    for _ in range(rounds):
        cog = [sum(pos[c] for c in e) / len(e) for e in edges]
        new = [sum(cog[k] for k in member[c]) / len(member[c]) if member[c] else pos[c]
               for c in range(n)]
        order = sorted(range(n), key=lambda c: (new[c], c))
        for i, c in enumerate(order):
            pos[c] = float(i)
        span = total_span(order, edges)
        if span < best_span:
            best, best_span = order, span
        elif span == best_span and order == best:
            break
    return best
