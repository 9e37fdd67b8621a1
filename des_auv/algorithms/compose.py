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

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import overload

import numpy as np
import numpy.typing as npt

from ..automaton import Automaton, Event, LazyNames, require_deterministic
from ..errors import DesError
from ..limits import MAX_COMPOSITE_STATES
from ._graph import component_tables

__all__ = ["parallel", "product", "selfloop", "component_states", "CompositeNames", "explore",
           "Exploration", "build_composition", "event_kind"]

DENSE_LIMIT = 1 << 26  # composite spaces up to this size index states with one array


class CompositeNames(LazyNames):
    """State names of a composition, made on demand: ``"S4.X1"`` from the components."""

    def __init__(self, component_names: Sequence[Sequence[str]], digits: npt.NDArray[np.int32],
                 sep: str = ".") -> None:
        self.component_names = [tuple(c) for c in component_names]
        self.digits = digits  # (n, k): the component state of each composite state
        self.sep = sep
        self._names: list[str] | None = None

    def __len__(self) -> int:
        return int(self.digits.shape[0])

    @overload
    def __getitem__(self, i: int) -> str: ...
    @overload
    def __getitem__(self, i: slice) -> list[str]: ...

    def __getitem__(self, i: int | slice) -> str | list[str]:
        if self._names is not None:
            return self._names[i]
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        row = self.digits[i]
        return self.sep.join(c[int(d)] for c, d in zip(self.component_names, row, strict=True))

    def materialise(self) -> list[str]:
        if self._names is None:
            cols = [np.asarray(c, dtype=object)[self.digits[:, j]]
                    for j, c in enumerate(self.component_names)]
            if len(cols) == 1:
                self._names = [str(x) for x in cols[0]]
            else:
                joined = cols[0]
                for c in cols[1:]:
                    joined = joined + self.sep + c
                self._names = list(joined)
        return self._names

    def __iter__(self) -> Iterator[str]:
        return iter(self.materialise())

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Sequence) and not isinstance(other, str):
            return len(other) == len(self) and all(a == b for a, b in zip(self, other,
                                                                           strict=True))
        return NotImplemented

    def __hash__(self) -> int:
        return hash(len(self))

    def __repr__(self) -> str:
        return f"CompositeNames({len(self)} states)"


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
    """The reachable part of a composition, in integer form."""

    digits: npt.NDArray[np.int32]  # (n, k) component state of each composite state
    src: npt.NDArray[np.int32]
    ev: npt.NDArray[np.int32]
    dst: npt.NDArray[np.int32]
    events: list[Event]
    stopped: npt.NDArray[np.bool_]  # states the stop rule kept from being expanded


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
    if any(a.initial_index < 0 for a in automata):  # a component with an empty language
        z = np.empty(0, dtype=np.int32)
        return Exploration(np.zeros((0, k), dtype=np.int32), z, z, z, evs,
                           np.zeros(0, dtype=bool))
    radix = np.ones(k, dtype=np.int64)
    for j in range(1, k):
        radix[j] = radix[j - 1] * sizes[j - 1]
    tables = component_tables(automata, evs)
    n_ev = len(evs)
    participating = [[j for j in range(k) if tables[j][1][e] >= 0] for e in range(n_ev)]
    init_digits = np.array([a.initial_index for a in automata], dtype=np.int64)
    init = int((init_digits * radix).sum())

    dense = total <= DENSE_LIMIT
    index_of = np.full(total, -1, dtype=np.int32) if dense else None
    sorted_codes = np.array([init], dtype=np.int64)
    sorted_index = np.array([0], dtype=np.int64)
    if index_of is not None:
        index_of[init] = 0

    codes_levels = [np.array([init], dtype=np.int64)]
    frontier = codes_levels[0]
    first_index = 0
    n_known = 1
    srcs: list[npt.NDArray[np.int32]] = []
    evl: list[npt.NDArray[np.int32]] = []
    dsts: list[npt.NDArray[np.int64]] = []
    stopped_levels: list[npt.NDArray[np.bool_]] = []
    while frontier.size:
        digits = (frontier[:, None] // radix[None, :]) % sizes[None, :]
        expand = np.ones(frontier.size, dtype=bool)
        if stop is not None:
            expand = ~stop(digits.astype(np.int32))
        stopped_levels.append(~expand)
        rows = np.flatnonzero(expand)
        f = rows.size
        target = np.full((f, max(n_ev, 1)), -1, dtype=np.int64)
        dig = digits[rows]
        base = frontier[rows]
        for e in range(n_ev):
            parts = participating[e]
            if not parts:
                continue
            code = base.copy()
            ok = np.ones(f, dtype=bool)
            for j in parts:
                table, col = tables[j]
                t = table[dig[:, j], col[e]]
                ok &= t >= 0
                code += (t.astype(np.int64) - dig[:, j]) * radix[j]
            target[ok, e] = code[ok]
        flat = target[:, :n_ev].ravel()
        has = flat >= 0
        src_rows = np.repeat(rows, n_ev)[has]
        ev_ids = np.tile(np.arange(n_ev, dtype=np.int32), f)[has]
        dst_codes = flat[has]
        # New states, in order of first discovery.
        cand, first = np.unique(dst_codes, return_index=True)
        if index_of is not None:
            new_mask = index_of[cand] < 0
        else:
            pos = np.searchsorted(sorted_codes, cand)
            pos = np.minimum(pos, sorted_codes.size - 1)
            new_mask = sorted_codes[pos] != cand
        new_codes = cand[new_mask][np.argsort(first[new_mask], kind="stable")]
        new_idx = np.arange(n_known, n_known + new_codes.size, dtype=np.int64)
        if index_of is not None:
            index_of[new_codes] = new_idx
        else:
            allc = np.concatenate((sorted_codes, new_codes))
            alli = np.concatenate((sorted_index, new_idx))
            order = np.argsort(allc, kind="stable")
            sorted_codes, sorted_index = allc[order], alli[order]
        srcs.append((src_rows + first_index).astype(np.int32))
        evl.append(ev_ids)
        dsts.append(dst_codes)
        first_index = n_known
        n_known += new_codes.size
        codes_levels.append(new_codes)
        frontier = new_codes

    codes = np.concatenate(codes_levels)
    digits_all = ((codes[:, None] // radix[None, :]) % sizes[None, :]).astype(np.int32)
    dst_code = np.concatenate(dsts) if dsts else np.empty(0, dtype=np.int64)
    if index_of is not None:
        dst = index_of[dst_code]
    else:
        pos = np.searchsorted(sorted_codes, dst_code)
        dst = sorted_index[pos].astype(np.int32)
    return Exploration(
        digits=digits_all,
        src=np.concatenate(srcs) if srcs else np.empty(0, dtype=np.int32),
        ev=np.concatenate(evl) if evl else np.empty(0, dtype=np.int32),
        dst=dst.astype(np.int32),
        events=evs,
        stopped=np.concatenate(stopped_levels) if stopped_levels else np.zeros(0, bool),
    )


def build_composition(automata: Sequence[Automaton], ex: Exploration, name: str,
                      events: Sequence[Event]) -> Automaton:
    """The Automaton of an :class:`Exploration`: composite names made lazily, marked
    where every component is, components recoverable (:func:`component_states`)."""
    marked = np.ones(ex.digits.shape[0], dtype=bool)
    for j, a in enumerate(automata):
        marked &= a.marked_mask[ex.digits[:, j]]
    names = CompositeNames([a.states for a in automata], ex.digits)
    labels = None
    if any(a._state_labels is not None for a in automata):
        labels = CompositeNames([[lb or s for s, lb in zip(a.states, a.state_labels,
                                                           strict=True)]
                                 for a in automata], ex.digits, " / ")
    return Automaton.trusted(
        names, list(events), ex.src, ex.ev, ex.dst, 0 if ex.digits.shape[0] else -1,
        marked, name=name, state_labels=labels,
        meta={"components": tuple(a.name for a in automata), "component_states": ex.digits},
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
        return aut.meta["components"], aut.meta["component_states"]
    except KeyError:
        raise DesError(f"{aut.name or 'this automaton'} is not a composition") from None

