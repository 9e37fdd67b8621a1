"""Diagnosability of fault events, with an ambiguous pair of runs as the witness.

Sampath, Sengupta, Lafortune, Sinnamohideen & Teneketzis, "Diagnosability of discrete-
event systems", IEEE TAC 40(9), 1995, define it; the test is the verifier (twin plant) of
Jiang, Huang, Chandra & Kumar, "A polynomial algorithm for testing diagnosability of
discrete-event systems", IEEE TAC 46(8), 2001, and Yoo & Lafortune, IEEE TAC 47(9), 2002.

The verifier pairs two copies of the automaton that read the same observations: an
observable event moves both, an unobservable one moves one copy, and each copy carries a
flag "a fault has happened".  The fault is *not* diagnosable when a cycle of the verifier
keeps the first copy faulty and the second fault-free and takes an observable event: two
infinite runs, one faulty and one not, that no observation tells apart.  Requiring an
observable event on the cycle makes the test sound when the automaton has cycles of
unobservable events (the classical statement assumes none); deadlocks end runs and are
reported as a note, since the definition speaks of infinite runs.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
from scipy.sparse import csgraph

from ..automaton import Automaton, require_deterministic
from ..errors import DesError
from ._graph import restricted
from .observation import observable_events

__all__ = ["Diagnosis", "diagnosability", "is_diagnosable"]


@dataclass(frozen=True)
class Diagnosis:
    """The verdict; when not diagnosable, a faulty run and a fault-free run, each a
    prefix and a cycle repeated for ever, that look the same (``observed``)."""

    holds: bool
    fault: tuple[str, ...]
    faulty: tuple[tuple[str, ...], tuple[str, ...]] = ((), ())
    normal: tuple[tuple[str, ...], tuple[str, ...]] = ((), ())
    observed: tuple[tuple[str, ...], tuple[str, ...]] = ((), ())
    verifier_states: int = 0
    notes: list[str] = field(default_factory=list)

    def __bool__(self) -> bool:
        return self.holds

    def to_json(self) -> dict[str, object]:
        def lasso(x: tuple[tuple[str, ...], tuple[str, ...]]) -> dict[str, list[str]]:
            return {"prefix": list(x[0]), "cycle": list(x[1])}

        out: dict[str, object] = {"holds": self.holds, "fault": list(self.fault),
                                  "verifier_states": self.verifier_states,
                                  "notes": self.notes}
        if not self.holds:
            out.update(faulty=lasso(self.faulty), normal=lasso(self.normal),
                       observed=lasso(self.observed))
        return out


def _faults(aut: Automaton, fault: str | Iterable[str]) -> list[str]:
    names = [fault] if isinstance(fault, str) else list(dict.fromkeys(fault))
    if not names:
        raise DesError("diagnosability needs at least one fault event")
    unknown = [f for f in names if f not in aut.events]
    if unknown:
        raise DesError(f"fault event {unknown[0]!r} is not an event of {aut.name}")
    return names


def diagnosability(aut: Automaton, fault: str | Iterable[str],
                   observable: Iterable[str] | None = None) -> Diagnosis:
    """Is every occurrence of a fault event (one of ``fault``) detected after finitely
    many observations?  ``observable`` defaults to the events' attributes; a fault event
    is always treated as unobservable."""
    require_deterministic(aut, "test diagnosability")
    faults = _faults(aut, fault)
    obs_names = set(observable_events(aut, observable)) - set(faults)
    notes: list[str] = []
    if aut.initial_index < 0:
        return Diagnosis(True, tuple(faults), notes=["the automaton has no initial state"])
    n_ev = aut.n_events
    obs = np.array([e in obs_names for e in aut.events])
    is_fault = np.array([e in set(faults) for e in aut.events])
    table = aut.delta_table()
    dead = np.diff(aut.indptr) == 0
    if dead.any():
        notes.append(f"{int(dead.sum())} state(s) without a transition: runs that stop "
                     f"there are finite and have no say in diagnosability")
    # verifier states (x1, f1, x2, f2), found breadth-first; edges kept for the cycles
    start = (aut.initial_index, 0, aut.initial_index, 0)
    index = {start: 0}
    order = [start]
    parent: list[tuple[int, int, int]] = [(-1, -1, -1)]  # (prev, event, who: 0/1/2)
    src: list[int] = []
    dst: list[int] = []
    joint: list[bool] = []
    lab: list[tuple[int, int]] = []  # (event, who)
    i = 0
    while i < len(order):
        x1, f1, x2, f2 = order[i]
        for e in range(n_ev):
            moves = []
            if obs[e]:
                y1, y2 = int(table[x1, e]), int(table[x2, e])
                if y1 >= 0 and y2 >= 0:
                    moves.append(((y1, f1, y2, f2), 0))
            else:
                y1 = int(table[x1, e])
                if y1 >= 0:
                    moves.append(((y1, f1 | int(is_fault[e]), x2, f2), 1))
                y2 = int(table[x2, e])
                if y2 >= 0:
                    moves.append(((x1, f1, y2, f2 | int(is_fault[e])), 2))
            for q, who in moves:
                j = index.get(q)
                if j is None:
                    j = index[q] = len(order)
                    order.append(q)
                    parent.append((i, e, who))
                src.append(i)
                dst.append(j)
                joint.append(who == 0)
                lab.append((e, who))
        i += 1
    n = len(order)
    st = np.array(order, dtype=np.int64).reshape(n, 4)
    split = (st[:, 1] == 1) & (st[:, 3] == 0)
    s = np.array(src, dtype=np.int64)
    d = np.array(dst, dtype=np.int64)
    jt = np.array(joint, dtype=bool)
    if s.size == 0:
        return Diagnosis(True, tuple(faults), verifier_states=n, notes=notes)
    keep = split[s] & split[d]
    graph = restricted(s.astype(np.int32), d.astype(np.int32), n, keep)
    ncomp, label = csgraph.connected_components(graph, directed=True, connection="strong")
    inside = keep & (label[s] == label[d])
    witness_comp = np.zeros(ncomp, dtype=bool)
    witness_comp[label[s[inside & jt]]] = True
    if not witness_comp.any():
        return Diagnosis(True, tuple(faults), verifier_states=n, notes=notes)
    # the witness: the first-found verifier state on such a cycle and an observable
    # transition of the cycle from it; then back to it within the component
    cand = np.flatnonzero(inside & jt & witness_comp[label[s]])
    k = int(cand[np.argmin(s[cand])])
    v = int(s[k])
    comp = label[v]
    # a shortest path inside the component from the edge's target back to v
    back = _path_within(s, d, inside & (label[s] == comp), int(d[k]), v)
    cycle_edges = [k, *back]
    prefix_edges = _tree_path(parent, v)
    ev_names = aut.events

    def runs(edges: list[tuple[int, int]]) -> tuple[tuple[str, ...], tuple[str, ...],
                                                    tuple[str, ...]]:
        r1 = tuple(ev_names[e] for e, w in edges if w in (0, 1))
        r2 = tuple(ev_names[e] for e, w in edges if w in (0, 2))
        seen = tuple(ev_names[e] for e, w in edges if w == 0)
        return r1, r2, seen

    p1, p2, po = runs(prefix_edges)
    c1, c2, co = runs([lab[x] for x in cycle_edges])
    return Diagnosis(False, tuple(faults), (p1, c1), (p2, c2), (po, co), n, notes)


def _tree_path(parent: list[tuple[int, int, int]], v: int) -> list[tuple[int, int]]:
    out = []
    while parent[v][0] >= 0:
        prev, e, who = parent[v]
        out.append((e, who))
        v = prev
    out.reverse()
    return out


def _path_within(s: np.ndarray, d: np.ndarray, mask: np.ndarray, a: int, b: int
                 ) -> list[int]:
    """Edge indices of a shortest path a → b through the edges in ``mask``."""
    if a == b:
        return []
    idx = np.flatnonzero(mask)
    out_of: dict[int, list[int]] = {}
    for k in idx.tolist():
        out_of.setdefault(int(s[k]), []).append(k)
    prev = {a: -1}
    queue = deque([a])
    while queue:
        u = queue.popleft()
        for k in out_of.get(u, []):
            w = int(d[k])
            if w not in prev:
                prev[w] = k
                if w == b:
                    path = []
                    while w != a:
                        path.append(prev[w])
                        w = int(s[prev[w]])
                    path.reverse()
                    return path
                queue.append(w)
    raise AssertionError("the states are in one strongly connected component")


def is_diagnosable(aut: Automaton, fault: str | Iterable[str],
                   observable: Iterable[str] | None = None) -> bool:
    return diagnosability(aut, fault, observable).holds
