"""Reachability: accessible, coaccessible and trim parts, blocking and deadlock states.

Definitions follow Cassandras & Lafortune (2008), §2.2.5: the accessible part Ac(G)
keeps the states reachable from q0, the coaccessible part CoAc(G) those from which a
marked state is reachable, Trim(G) = Ac(CoAc(G)); G is blocking when some reachable
state is not coaccessible.  A deadlock state is a reachable, unmarked state with no
event enabled.

Searches are breadth-first over the CSR arrays of :class:`~des_auv.Automaton`,
in scipy.sparse.csgraph's C implementation; the multi-source backward search adds
one virtual source joined to every start state.  Witness strings are shortest:
they follow the BFS tree from q0.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import _accel
from ..automaton import Automaton, BoolArray, IntArray, LazyNames, Progress
from ._graph import backward_graph, forward_graph, search_from

__all__ = [
    "Witness",
    "reachable_mask",
    "coreachable_mask",
    "accessible",
    "coaccessible",
    "trim",
    "subautomaton",
    "is_trim",
    "blocking_states",
    "deadlock_states",
    "ShortestPaths",
    "shortest_paths",
]


@dataclass(frozen=True)
class Witness:
    """A state and a shortest event string from the initial state that reaches it."""

    state: str
    path: tuple[str, ...]

    def to_json(self) -> dict[str, object]:
        return {"state": self.state, "path": list(self.path)}


def reachable_mask(aut: Automaton) -> BoolArray:
    """Boolean mask of the states reachable from the initial state (cached; all False
    when there is no initial state).

    >>> from des_auv import Automaton
    >>> a = Automaton(["p", "q", "r"], ["x"], [("p", "x", "q")], "p")
    >>> reachable_mask(a).tolist()
    [True, True, False]
    """
    mask = aut.derived.reachable
    if mask is None:
        mask = search_from(forward_graph(aut), aut.initial_states, aut.n_states)
        mask.setflags(write=False)
        aut.derived.reachable = mask
    return mask


def coreachable_mask(aut: Automaton, targets: BoolArray | None = None) -> BoolArray:
    """Mask of the states from which a state in ``targets`` (default: marked) is reachable."""
    use_cache = targets is None
    if use_cache and aut.derived.coreachable is not None:
        return aut.derived.coreachable
    tmask = aut.marked_mask if targets is None else targets
    mask = search_from(backward_graph(aut), np.flatnonzero(tmask).astype(np.int32),
                       aut.n_states)
    if use_cache:
        mask.setflags(write=False)
        aut.derived.coreachable = mask
    return mask


def subautomaton(aut: Automaton, keep: BoolArray, name: str | None = None) -> Automaton:
    """The automaton restricted to the states in ``keep``.

    State indices are renumbered in their old order, so names and order are preserved.
    When ``keep`` drops the initial state the result has no initial state.
    """
    name = aut.name if name is None else name
    if bool(keep.all()):  # nothing to drop: the same arrays (a large trim builds nothing)
        return aut if name == aut.name else aut.with_changes(name=name)
    newidx = (np.cumsum(keep, dtype=np.int64) - 1).astype(np.int32)
    names = aut.states
    kept = np.flatnonzero(keep)
    new_names: Sequence[str] = _subset(names, kept)
    labels = None if aut._state_labels is None else _subset(aut._state_labels, kept)
    meta = dict(aut.meta)
    if "composite" in meta:  # the components of the states kept (component_states)
        meta["composite"] = meta["composite"].subset(kept)
    indptr, ev, dst = _accel.restrict_csr(aut.indptr, aut.ev, aut.dst, keep)
    # A renumbering that keeps order: still sorted and deterministic.
    return Automaton.trusted(
        new_names,
        aut.event_objects,
        None,
        ev,
        dst,
        newidx[aut.initial_states[keep[aut.initial_states]]],
        aut.marked_mask[keep],
        name=name,
        state_labels=labels,
        progress=_restrict_progress(aut, keep),
        meta=meta,
        deterministic=aut.deterministic,
        indptr=indptr,
    )


def _subset(names: Sequence[Any], kept: npt.NDArray[np.integer]) -> Sequence[Any]:
    lazy = names.subset(kept) if isinstance(names, LazyNames) else None
    return lazy if lazy is not None else [names[i] for i in kept.tolist()]


def _restrict_progress(aut: Automaton, keep: BoolArray) -> Progress | None:
    p = aut.progress
    if p is None or not p.states:
        return p
    return Progress(events=p.events,
                    states=frozenset(s for s in p.states if keep[aut.state_index(s)]))


def accessible(aut: Automaton) -> Automaton:
    """Ac(G): the states reachable from the initial state (none when there is none)."""
    return subautomaton(aut, reachable_mask(aut))


def coaccessible(aut: Automaton) -> Automaton:
    """CoAc(G): the states that can reach a marked state.

    When the initial state cannot reach a marked state it is dropped with the rest, and
    the result has no initial state.
    """
    return subautomaton(aut, coreachable_mask(aut))


def trim(aut: Automaton) -> Automaton:
    """Trim(G): accessible and coaccessible.

    When no marked state is reachable the marked language is empty and so is the result:
    the automaton with no states (as libFAUDES's Trim and TCT's trim give).

    >>> from des_auv import Automaton
    >>> a = Automaton(["p", "q", "r"], ["x", "y"], [("p", "x", "q"), ("p", "y", "r")],
    ...               "p", ["q"])
    >>> trim(a).states
    ('p', 'q')
    >>> trim(Automaton(["p"], ["x"], [], "p")).n_states   # nothing marked: empty
    0
    """
    # the two searches at once where they run compiled (one in a thread)
    forward = _accel.background(aut.n_transitions, lambda: reachable_mask(aut))
    keep = coreachable_mask(aut) & forward()
    if not keep[aut.initial_states].any():
        keep = np.zeros(aut.n_states, dtype=bool)
    return subautomaton(aut, keep)


def is_trim(aut: Automaton) -> bool:
    return bool((reachable_mask(aut) & coreachable_mask(aut)).all())


# ---------------------------------------------------------------------------- witnesses
def shortest_paths(aut: Automaton) -> ShortestPaths:
    """A breadth-first tree from q0 (cached on the automaton)."""
    cached = aut.derived.bfs_tree
    if cached is None:
        order, pred = _accel.bfs_tree(aut.indptr, aut.dst, aut.initial_states, aut.n_states)
        cached = ShortestPaths(aut, order, pred)
        aut.derived.bfs_tree = cached
    return cached  # type: ignore[no-any-return]


class ShortestPaths:
    """Shortest event strings from q0 along a BFS tree."""

    def __init__(self, aut: Automaton, order: npt.NDArray[np.int64],
                 pred: npt.NDArray[np.int64]) -> None:
        self.aut = aut
        self.order = order  # states in BFS order: depth is non-decreasing
        self.pred = pred  # predecessor state, -1 at the roots and where unreachable
        rank = np.full(aut.n_states, -1, dtype=np.int64)
        rank[order] = np.arange(order.size)
        self.rank = rank

    def reachable(self, state: int) -> bool:
        return bool(self.rank[state] >= 0)

    def state_path(self, state: int) -> list[int]:
        """States from q0 to ``state`` inclusive."""
        if self.rank[state] < 0:
            raise ValueError(f"state {self.aut.states[state]!r} is unreachable")
        seq = [state]
        q = state
        while self.pred[q] >= 0:
            q = int(self.pred[q])
            seq.append(q)
        seq.reverse()
        return seq

    def event_path(self, state: int) -> list[int]:
        """Event indices of a shortest string from q0 to ``state``."""
        seq = self.state_path(state)
        return [edge_event(self.aut, a, b) for a, b in zip(seq, seq[1:], strict=False)]

    def names(self, state: int) -> tuple[str, ...]:
        en = self.aut.events
        return tuple(en[e] for e in self.event_path(state))


def edge_event(aut: Automaton, a: int, b: int) -> int:
    """The smallest event index on a transition a → b (ValueError if none)."""
    lo, hi = int(aut.indptr[a]), int(aut.indptr[a + 1])
    hits = np.flatnonzero(aut.dst[lo:hi] == b)
    if hits.size == 0:
        raise ValueError(f"no transition from {a} to {b}")
    return int(aut.ev[lo + int(hits[0])])


def _witnesses(aut: Automaton, states: IntArray, limit: int | None) -> list[Witness]:
    paths = shortest_paths(aut)
    # Shortest strings first; ties in BFS order (deterministic).
    ordered = states[np.argsort(paths.rank[states], kind="stable")]
    if limit is not None:
        ordered = ordered[:limit]
    return [Witness(aut.states[q], paths.names(q)) for q in ordered.tolist()]


def blocking_states(aut: Automaton, limit: int | None = None) -> tuple[int, list[Witness]]:
    """Reachable states from which no marked state is reachable.

    Returns the total count and up to ``limit`` witnesses (shortest strings first).

    >>> from des_auv import Automaton
    >>> a = Automaton(["p", "q", "dead"], ["x", "y"], [("p", "x", "q"), ("q", "x", "p"),
    ...               ("p", "y", "dead")], "p", ["q"])
    >>> blocking_states(a)
    (1, [Witness(state='dead', path=('y',))])
    """
    bad = np.flatnonzero(reachable_mask(aut) & ~coreachable_mask(aut)).astype(np.int32)
    return int(bad.size), _witnesses(aut, bad, limit)


def deadlock_mask(aut: Automaton) -> BoolArray:
    """Reachable, unmarked states with no outgoing transition."""
    out = np.diff(aut.indptr) > 0
    return reachable_mask(aut) & ~out & ~aut.marked_mask


def deadlock_states(aut: Automaton, limit: int | None = None) -> tuple[int, list[Witness]]:
    """Deadlock states (nothing enabled, not marked), with shortest strings to each."""
    bad = np.flatnonzero(deadlock_mask(aut)).astype(np.int32)
    return int(bad.size), _witnesses(aut, bad, limit)
