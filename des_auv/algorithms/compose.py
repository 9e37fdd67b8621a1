"""Composition: synchronous (parallel) composition, product and self-loops.

Definitions follow Cassandras & Lafortune (2008), §2.3.2: in the parallel composition
G1 ‖ … ‖ Gn an event shared by several components occurs only when all of them take it
together, and a private event interleaves; the product G1 × … × Gn keeps only the events
of every alphabet.  Only the reachable part is built.

The exploration engine is breadth-first and vectorised: a composite state is one int64
(mixed radix over the component sizes); for a whole BFS level at once, each event's
target is the sum of the participating components' moves, looked up in dense per-
component tables.  Transitions come out sorted by (source, event) because each level
is a contiguous block of new state indices.  Composite names such as ``S4.X1.c2`` are
produced lazily from the component states, which stay recoverable through
:func:`component_states`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from ..automaton import Automaton, Event, LazyNames, event_dtype, require_deterministic
from ..errors import DesError
from ..limits import MAX_COMPOSITE_STATES
from ._graph import component_tables

__all__ = ["parallel", "product", "selfloop", "component_states", "CompositeNames", "explore",
           "Exploration", "build_composition", "event_kind", "CompositeIndex"]

DENSE_LIMIT = 1 << 28  # composite spaces up to this size index states with one array


class CompositeIndex:
    """The composite states of a composition as mixed-radix int64 codes: component j of
    state i is ``codes[i] // radix[j] % sizes[j]`` — 8 bytes a state however many
    components, the (n, k) table of component states made only when asked for."""

    def __init__(self, codes: npt.NDArray[np.int64], radix: npt.NDArray[np.int64],
                 sizes: npt.NDArray[np.int64]) -> None:
        self.codes, self.radix, self.sizes = codes, radix, sizes
        self._digits: npt.NDArray[np.int32] | None = None

    def __len__(self) -> int:
        return int(self.codes.size)

    def subset(self, kept: npt.NDArray[np.integer]) -> CompositeIndex:
        return CompositeIndex(self.codes[kept], self.radix, self.sizes)

    def column(self, j: int, rows: npt.NDArray[np.integer] | None = None
               ) -> npt.NDArray[np.int32]:
        c = self.codes if rows is None else self.codes[rows]
        out: npt.NDArray[np.int32] = ((c // self.radix[j]) % self.sizes[j]).astype(np.int32)
        return out

    def row(self, i: int) -> list[int]:
        c = int(self.codes[i])
        return [c // int(r) % int(s) for r, s in zip(self.radix.tolist(), self.sizes.tolist(),
                                                     strict=True)]

    @property
    def digits(self) -> npt.NDArray[np.int32]:
        """The (n, k) component states of every state (made once, then kept)."""
        if self._digits is None:
            k = self.radix.size
            d = np.empty((self.codes.size, k), dtype=np.int32)
            for j in range(k):
                d[:, j] = self.column(j)
            self._digits = d
        return self._digits


class CompositeNames(LazyNames):
    """State names of a composition, made on demand: ``"S4.X1"`` from the components."""

    def __init__(self, component_names: Sequence[Sequence[str]],
                 index: CompositeIndex | npt.NDArray[np.int32], sep: str = ".") -> None:
        self.component_names = [tuple(c) for c in component_names]
        if not isinstance(index, CompositeIndex):  # an (n, k) table of component states
            digits = np.asarray(index, dtype=np.int64)
            sizes = np.array([len(c) for c in self.component_names], dtype=np.int64)
            radix = np.concatenate(([1], np.cumprod(sizes)[:-1])).astype(np.int64)
            index = CompositeIndex((digits * radix[None, :]).sum(axis=1), radix, sizes)
        self.composite = index
        self.sep = sep
        self._names: list[str] | None = None

    @property
    def digits(self) -> npt.NDArray[np.int32]:
        return self.composite.digits

    def subset(self, kept: npt.NDArray[np.integer]) -> CompositeNames:
        return CompositeNames(self.component_names, self.composite.subset(kept), self.sep)

    def __len__(self) -> int:
        return len(self.composite)

    def _name(self, i: int) -> str:
        return self.sep.join(c[d] for c, d in zip(self.component_names, self.composite.row(i),
                                                  strict=True))

    def materialise(self) -> list[str]:
        if self._names is None:
            cols = [np.asarray(c, dtype=object)[self.composite.column(j)]
                    for j, c in enumerate(self.component_names)]
            if len(cols) == 1:
                self._names = [str(x) for x in cols[0]]
            else:
                joined = cols[0]
                for c in cols[1:]:
                    joined = joined + self.sep + c
                self._names = list(joined)
        return self._names



def event_kind(e: Event) -> str:
    """``controllable`` / ``uncontrollable, unobservable`` …: an event's attributes in words."""
    return ("controllable" if e.controllable else "uncontrollable") + (
        "" if e.observable else ", unobservable")


def _merge_alphabets(automata: Sequence[Automaton]) -> list[Event]:
    """Union of the alphabets in order of first appearance; attributes must agree."""
    seen: dict[str, tuple[Event, str]] = {}
    out: list[Event] = []
    for a in automata:
        for e in a.event_objects:
            if e.name in seen:
                first, owner = seen[e.name]
                if not first.same_attributes(e):
                    raise DesError(
                        f"event {e.name!r} is {event_kind(first)} in "
                        f"{owner or 'the first automaton'} but {event_kind(e)} in "
                        f"{a.name or 'another'}")
                continue
            seen[e.name] = (e, a.name)
            out.append(e)
    return out


@dataclass
class Exploration:
    """The reachable part of a composition, in integer form: states as codes (in index
    order), transitions as CSR (``indptr``, ``ev``, ``dst``) sorted by (source, event)."""

    index: CompositeIndex
    indptr: npt.NDArray[np.signedinteger[Any]]  # int32 below 2^31 transitions
    ev: npt.NDArray[np.signedinteger[Any]]
    dst: npt.NDArray[np.int32]
    marked: npt.NDArray[np.bool_]  # every component marked
    events: list[Event]
    stopped: npt.NDArray[np.bool_]  # states the stop rule kept from being expanded

    @property
    def n_states(self) -> int:
        return len(self.index)

    @property
    def digits(self) -> npt.NDArray[np.int32]:
        return self.index.digits


# Rows of a BFS level expanded at once: bounds the per-level scratch (a row costs about
# 10 bytes per event) without changing the order in which states are found.
CHUNK_ROWS = 1 << 15


class _Column:
    """An array written chunk by chunk, grown in place (``ndarray.resize``: ``realloc``,
    which moves large blocks by remapping pages instead of copying them), so that the
    exploration's output never exists twice and no chunk is left to fragment the heap;
    capacity not yet written costs no memory."""

    def __init__(self, dtype: Any, bound: int) -> None:
        # 64 MB of address space (or what ``bound`` values need): above glibc's largest
        # mmap threshold (32 MB), so a large block is mapped, never in the heap, and
        # every later resize is a remap
        self.data = np.empty(max(1, min((64 << 20) // np.dtype(dtype).itemsize, bound)),
                             dtype=dtype)
        self.size = 0

    def widen(self, dtype: Any) -> None:
        """The same values in a wider dtype (a row pointer past 2^31 transitions)."""
        self.data = self.data[:max(self.size, 1)].astype(dtype)

    def append(self, values: npt.NDArray[Any]) -> None:
        end = self.size + values.size
        if end > self.data.size:
            self.data.resize(max(end, self.data.size + self.data.size // 2), refcheck=False)
        self.data[self.size:end] = values
        self.size = end

    def finish(self) -> npt.NDArray[Any]:
        self.data.resize(self.size, refcheck=False)
        out = self.data
        self.data = np.empty(0, dtype=out.dtype)
        return out


class _StateTable:
    """Index of each composite code found so far.  A dense table (index + 1, 0 = not
    found) while the composite space is small enough — zero pages the OS hands out only
    where states fall — else sorted codes searched with ``searchsorted``."""

    def __init__(self, total: int, dense_limit: int) -> None:
        self.dense: npt.NDArray[np.int32] | None = (
            np.zeros(total, dtype=np.int32) if total <= dense_limit else None)
        self.codes = np.empty(0, dtype=np.int64)  # sorted (sparse mode)
        self.index = np.empty(0, dtype=np.int32)

    def lookup(self, codes: npt.NDArray[np.int64]) -> npt.NDArray[np.int32]:
        """Index of each code, -1 where not found."""
        if self.dense is not None:
            out: npt.NDArray[np.int32] = self.dense[codes] - 1
            return out
        if self.codes.size == 0:
            return np.full(codes.size, -1, dtype=np.int32)
        pos = np.minimum(np.searchsorted(self.codes, codes), self.codes.size - 1)
        return np.where(self.codes[pos] == codes, self.index[pos], -1).astype(np.int32)

    def first_occurrences(self, codes: npt.NDArray[np.int64]) -> npt.NDArray[np.int64]:
        """The distinct values of ``codes`` (none of them in the table), in order of
        their first occurrence."""
        if self.dense is not None and codes.size > 64:
            # mark each code with its position, last position first, so that the first
            # occurrence's mark is the one left; then keep the occurrences that own it
            pos = np.arange(1, codes.size + 1, dtype=np.int32)
            self.dense[codes[::-1]] = -pos[::-1]
            own = self.dense[codes] == -pos
            self.dense[codes] = 0
            out: npt.NDArray[np.int64] = codes[own]
            return out
        cand, first = np.unique(codes, return_index=True)
        res: npt.NDArray[np.int64] = cand[np.argsort(first, kind="stable")]
        return res

    def add(self, codes: npt.NDArray[np.int64], first: int) -> None:
        """Give the (new, distinct) ``codes`` the indices first, first + 1, …"""
        idx = np.arange(first, first + codes.size, dtype=np.int32)
        if self.dense is not None:
            self.dense[codes] = idx + 1
            return
        order = np.argsort(codes)
        sc, si = codes[order], idx[order]
        pos = np.searchsorted(self.codes, sc)
        self.codes = np.insert(self.codes, pos, sc)
        self.index = np.insert(self.index, pos, si)


def explore(
    automata: Sequence[Automaton],
    events: Sequence[Event] | None = None,
    stop: Callable[[npt.NDArray[np.int32]], npt.NDArray[np.bool_]] | None = None,
) -> Exploration:
    """Breadth-first reachable part of the synchronous composition of ``automata``.

    ``events`` is the global alphabet (default: the union); an event outside a
    component's alphabet leaves that component where it is, an event of the global
    alphabet that no component knows is never enabled.  ``stop(digits)`` may mark
    states of a new level that must not be expanded (on-the-fly pruning, as supcon
    does for states that disable an uncontrollable event).

    Memory: 8 bytes a state for its code, 5 (up to 127 events) a transition for its
    event and target, 8 a state for the row pointer, 1 for marking — and, while it
    runs, the state table (4 bytes per composite code while the space is at most
    DENSE_LIMIT, else 12 per state found) and the scratch of one chunk of a level.
    """
    evs = list(events) if events is not None else _merge_alphabets(automata)
    for a in automata:
        require_deterministic(a, "compose")
    k = len(automata)
    sizes = np.array([a.n_states for a in automata], dtype=np.int64)
    total = 1
    for s in sizes.tolist():
        total *= int(s)
    if total >= MAX_COMPOSITE_STATES:
        raise DesError(f"composite state space too large to index ({total} states)")
    radix = np.ones(k, dtype=np.int64)
    for j in range(1, k):
        radix[j] = radix[j - 1] * sizes[j - 1]
    evdt = event_dtype(len(evs))
    if any(a.initial_index < 0 for a in automata):  # a component with an empty language
        return Exploration(CompositeIndex(np.empty(0, dtype=np.int64), radix, sizes),
                           np.zeros(1, dtype=np.int64), np.empty(0, dtype=evdt),
                           np.empty(0, dtype=np.int32), np.zeros(0, dtype=bool), evs,
                           np.zeros(0, dtype=bool))
    tables = component_tables(automata, evs)
    n_ev = len(evs)
    # Per component: the global events it takes part in, and its move as a change of the
    # code, state by state — ``-total`` where it refuses the event, which makes the sum
    # of the parts negative (every other part keeps the code within [0, total)).
    moves: list[tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]] = []
    known = np.zeros(n_ev, dtype=bool)
    for j, (tab, col) in enumerate(tables):
        gcols = np.flatnonzero(col >= 0)
        t = tab[:, col[gcols]].astype(np.int64)
        here = np.arange(tab.shape[0], dtype=np.int64)[:, None]
        delta = np.where(t >= 0, (t - here) * radix[j], -total)
        moves.append((gcols, np.ascontiguousarray(delta.T)))  # (events of j, states of j)
        known[gcols] = True
    # with many components refusing at once the sum of the -total could overflow: after
    # each component, clamp to -total (later parts add less than total: still negative)
    clamp = max(1, k) * total >= (1 << 62)
    unknown = np.flatnonzero(~known)
    marked_of = [a.marked_mask for a in automata]
    init = int(sum(a.initial_index * int(r) for a, r in zip(automata, radix.tolist(),
                                                              strict=True)))
    table = _StateTable(total, DENSE_LIMIT)
    table.add(np.array([init], dtype=np.int64), 0)
    n_known = 1
    ev_row = np.arange(n_ev, dtype=evdt)
    # int32 row pointer while the transitions number fewer than 2^31
    codes_out, indptr_out = _Column(np.int64, total), _Column(np.int32, total + 1)
    ev_out, dst_out = _Column(evdt, total * n_ev), _Column(np.int32, total * n_ev)
    marked_out = _Column(bool, total)
    stopped_out = _Column(bool, total if stop is not None else 0)  # with a stop rule only
    frontier = np.array([init], dtype=np.int64)
    codes_out.append(frontier)
    indptr_out.append(np.zeros(1, dtype=np.int32))
    n_trans = 0
    while frontier.size:
        level_new: list[npt.NDArray[np.int64]] = []
        for c0 in range(0, frontier.size, CHUNK_ROWS):
            base = frontier[c0:c0 + CHUNK_ROWS]
            f = base.size
            target = np.empty((max(n_ev, 1), f), dtype=np.int64)  # event-major scratch
            target[:] = base
            mk = np.ones(f, dtype=bool)
            digs = []
            for j in range(k):
                dj = (base // radix[j]) % sizes[j]
                mk &= marked_of[j][dj]
                gcols, delta = moves[j]
                for i, g in enumerate(gcols.tolist()):
                    target[g] += delta[i].take(dj)
                if clamp and gcols.size:
                    np.maximum(target, -total, out=target)
                if stop is not None:
                    digs.append(dj.astype(np.int32))
            marked_out.append(mk)
            if stop is not None:
                expand = ~stop(np.stack(digs, axis=1) if digs else
                               np.zeros((f, 0), dtype=np.int32))
                target[:, ~expand] = -1
                stopped_out.append(~expand)
            if unknown.size:
                target[unknown] = -1
            tv = target[:n_ev].T  # (rows, events): row-major order is (source, event)
            has = tv >= 0
            ends = np.cumsum(has.sum(axis=1, dtype=np.int64)) + n_trans
            if int(ends[-1]) > np.iinfo(indptr_out.data.dtype).max:
                indptr_out.widen(np.int64)
            indptr_out.append(ends)
            n_trans = int(ends[-1])
            dst_codes = tv[has]
            ev_out.append(np.broadcast_to(ev_row, (f, n_ev))[has])
            del target, tv, has
            idx = table.lookup(dst_codes)
            fresh = dst_codes[idx < 0]
            if fresh.size:  # new states, in order of first discovery
                new_codes = table.first_occurrences(fresh)
                table.add(new_codes, n_known)
                n_known += new_codes.size
                level_new.append(new_codes)
                idx = table.lookup(dst_codes)
            dst_out.append(idx)
        frontier = np.concatenate(level_new) if level_new else np.empty(0, dtype=np.int64)
        codes_out.append(frontier)
    del table
    return Exploration(
        index=CompositeIndex(codes_out.finish(), radix, sizes),
        indptr=indptr_out.finish(),
        ev=ev_out.finish(),
        dst=dst_out.finish(),
        marked=marked_out.finish(),
        events=evs,
        stopped=stopped_out.finish() if stop is not None else
        np.zeros(codes_out.size, dtype=bool),
    )


def build_composition(automata: Sequence[Automaton], ex: Exploration, name: str,
                      events: Sequence[Event]) -> Automaton:
    """The Automaton of an :class:`Exploration`: composite names made lazily, marked
    where every component is, components recoverable (:func:`component_states`)."""
    names = CompositeNames([a.states for a in automata], ex.index)
    labels = None
    if any(a._state_labels is not None for a in automata):
        labels = CompositeNames([[lb or s for s, lb in zip(a.states, a.state_labels,
                                                           strict=True)]
                                 for a in automata], ex.index, " / ")
    return Automaton.trusted(
        names, list(events), None, ex.ev, ex.dst, 0 if ex.n_states else -1,
        ex.marked, name=name, state_labels=labels, indptr=ex.indptr,
        meta={"components": tuple(a.name for a in automata), "composite": ex.index},
    )


def parallel(*automata: Automaton, name: str | None = None) -> Automaton:
    """G1 ‖ G2 ‖ …: shared events synchronise, private events interleave (reachable part).

    Events shared by several components must agree on their attributes.  State names
    join the component names with dots (``S4.X1.c2``); :func:`component_states`
    recovers the components.

    >>> from des_auv import Automaton
    >>> a = Automaton(["0", "1"], ["x", "s"], [("0", "x", "1"), ("1", "s", "0")], "0", ["0"])
    >>> b = Automaton(["p", "q"], ["y", "s"], [("p", "y", "q"), ("q", "s", "p")], "p", ["p"])
    >>> ab = parallel(a, b)
    >>> ab.n_states, sorted(ab.marked)
    (4, ['0.p'])
    >>> ab.run(["x", "y", "s"]) == ab.state_index("0.p")
    True
    """
    if not automata:
        raise DesError("parallel() needs at least one automaton")
    events = _merge_alphabets(automata)
    ex = explore(automata, events)
    return build_composition(automata, ex, name or "||".join(a.name or "?" for a in automata),
                             events)


def product(*automata: Automaton, name: str | None = None) -> Automaton:
    """G1 × G2 × …: only events in every alphabet, taken by all components together."""
    if not automata:
        raise DesError("product() needs at least one automaton")
    common = set(automata[0].events)
    for a in automata[1:]:
        common &= set(a.events)
    events = [e for e in _merge_alphabets(automata) if e.name in common]
    ex = explore(automata, events)
    return build_composition(automata, ex, name or "x".join(a.name or "?" for a in automata),
                             events)


def selfloop(aut: Automaton, events: Sequence[Event | str]) -> Automaton:
    """Inverse projection onto a larger alphabet: each new event loops on every state.

    Events already in the alphabet are left as they are (their attributes must agree).
    """
    add: list[Event] = []
    have = set(aut.events)
    for e in events:
        new = e if isinstance(e, Event) else Event(e)
        if new.name in have:
            if isinstance(e, Event) and not aut.event(new.name).same_attributes(new):
                raise DesError(f"event {new.name!r} has other attributes in {aut.name}")
            continue
        have.add(new.name)
        add.append(new)
    if not add:
        return aut
    n, k0 = aut.n_states, aut.n_events
    new_src = np.repeat(np.arange(n, dtype=np.int32), len(add))
    new_ev = np.tile(np.arange(k0, k0 + len(add), dtype=np.int32), n)
    src = np.concatenate((aut.src, new_src))
    ev = np.concatenate((aut.ev, new_ev))
    dst = np.concatenate((aut.dst, new_src))
    order = np.lexsort((ev, src))  # keep the (source, event) order of the arrays
    return Automaton.trusted(
        aut.states, list(aut.event_objects) + add, src[order], ev[order], dst[order],
        aut.initial_states, aut.marked_mask, name=aut.name, state_labels=aut._state_labels,
        progress=aut.progress, meta=aut.meta, deterministic=aut.deterministic,
    )


def component_states(aut: Automaton) -> tuple[tuple[str, ...], npt.NDArray[np.int32]]:
    """(component names, (n, k) array of component state indices) of a composition."""
    try:
        return aut.meta["components"], aut.meta["composite"].digits
    except KeyError:
        raise DesError(f"{aut.name or 'this automaton'} is not a composition") from None

