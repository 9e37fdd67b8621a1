"""The immutable, validated Automaton value.

A deterministic finite automaton (generator) G = (Q, Σ, δ, q0, Qm) in the sense of
Cassandras & Lafortune, *Introduction to Discrete Event Systems* (2nd ed., §2.2),
with the controllable/observable partition of Ramadge & Wonham (1987).

Names are strings at the edge; inside, states and events are integers and the
transition relation is three parallel numpy arrays ``src``, ``ev``, ``dst`` sorted
by ``(src, ev)`` with a CSR row pointer ``indptr`` (transitions of state ``q`` are
``indptr[q]:indptr[q+1]``).  Every algorithm in :mod:`des_auv.algorithms` runs on
that integer form.  Validation happens once, in the constructor; every operation
returns a new value.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np
import numpy.typing as npt

from .errors import ValidationError

__all__ = ["Automaton", "Event", "State", "Progress", "LazyNames"]

IntArray = npt.NDArray[np.int32]
BoolArray = npt.NDArray[np.bool_]


@dataclass(frozen=True)
class Event:
    """An event with its supervisory-control attributes.

    ``label`` is how the event is displayed (``Σ12`` for the id ``s12``); ``reason``
    says why it has the controllability it has (kept with the spec, shown in docs).
    """

    name: str
    controllable: bool = False
    observable: bool = True
    label: str | None = None
    reason: str | None = None

    def same_attributes(self, other: Event) -> bool:
        return (self.controllable, self.observable) == (other.controllable, other.observable)


@dataclass(frozen=True)
class State:
    """A state name with an optional label (for G: the behaviour it runs)."""

    name: str
    label: str | None = None


@dataclass(frozen=True)
class Progress:
    """What counts as progress for livelock detection (SPIN's non-progress cycles).

    A cycle that takes a progress event or visits a progress state is not a livelock.
    ``Progress()`` (both empty) declares that *nothing* is progress.  An automaton whose
    ``progress`` is ``None`` has declared nothing, and then its marked states count.
    """

    events: frozenset[str] = field(default_factory=frozenset)
    states: frozenset[str] = field(default_factory=frozenset)


class LazyNames(Sequence[str]):
    """Base of name sequences computed on demand (e.g. composite state names), which an
    Automaton keeps as they are instead of turning them into a tuple."""


def _readonly(a: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
    a.setflags(write=False)
    return a


class Automaton:
    """A deterministic automaton with one initial state.

    Build it from names::

        Automaton(states=["idle", "busy"], events=[Event("a", controllable=True), "b"],
                  transitions=[("idle", "a", "busy"), ("busy", "b", "idle")],
                  initial="idle", marked=["idle"])

    or from integer arrays with :meth:`from_arrays` (what algorithms and fast loaders
    use).  Either way it is validated: duplicate names, unknown states or events,
    nondeterminism and duplicate transitions raise :class:`ValidationError` naming the
    culprit.
    """

    __slots__ = (
        "name",
        "_state_names",
        "_state_labels",
        "_events",
        "src",
        "ev",
        "dst",
        "indptr",
        "initial_index",
        "marked_mask",
        "controllable_mask",
        "observable_mask",
        "progress",
        "meta",
        "_cache",
    )

    name: str
    _state_names: Sequence[str]
    _state_labels: Sequence[str | None] | None
    _events: tuple[Event, ...]
    src: IntArray
    ev: IntArray
    dst: IntArray
    indptr: npt.NDArray[np.int64]
    initial_index: int
    marked_mask: BoolArray
    controllable_mask: BoolArray
    observable_mask: BoolArray
    progress: Progress | None
    meta: Mapping[str, Any]
    _cache: dict[str, Any]

    def __init__(
        self,
        states: Iterable[str | State],
        events: Iterable[str | Event],
        transitions: Iterable[Sequence[str]],
        initial: str,
        marked: Iterable[str] = (),
        *,
        name: str = "",
        progress: Progress | None = None,
        meta: Mapping[str, Any] | None = None,
    ) -> None:
        state_objs = [s if isinstance(s, State) else State(str(s)) for s in states]
        event_objs = [e if isinstance(e, Event) else Event(str(e)) for e in events]
        names = [s.name for s in state_objs]
        sidx = _index_names(names, "state")
        eidx = _index_names([e.name for e in event_objs], "event", event_objs)
        triples = list(transitions)
        src = np.empty(len(triples), dtype=np.int32)
        ev = np.empty(len(triples), dtype=np.int32)
        dst = np.empty(len(triples), dtype=np.int32)
        for i, t in enumerate(triples):
            if len(t) != 3:
                raise ValidationError(
                    f"transition {i + 1} must be (source, event, target), got {tuple(t)!r}",
                    "transition",
                    i,
                )
            s, e, d = t
            for what, nm, table in (("source state", s, sidx), ("event", e, eidx),
                                    ("target state", d, sidx)):
                if nm not in table:
                    word = "event" if what == "event" else "state"
                    raise ValidationError(
                        f"transition uses unknown {word} {nm!r}"
                        + (f" as its {what}" if word == "state" else ""),
                        "transition",
                        i,
                    )
            src[i], ev[i], dst[i] = sidx[s], eidx[e], sidx[d]
        if initial not in sidx:
            raise ValidationError(f"initial state {initial!r} is not a declared state", "initial")
        marked_mask = np.zeros(len(names), dtype=bool)
        for i, m in enumerate(marked):
            if m not in sidx:
                raise ValidationError(f"marked state {m!r} is not a declared state", "marked", i)
            marked_mask[sidx[m]] = True
        labels = [s.label for s in state_objs]
        self._init_arrays(
            name=name,
            state_names=tuple(names),
            state_labels=tuple(labels) if any(lb is not None for lb in labels) else None,
            events=tuple(event_objs),
            src=src,
            ev=ev,
            dst=dst,
            initial=sidx[initial],
            marked_mask=marked_mask,
            progress=progress,
            meta=meta,
            state_index=sidx,
        )

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_arrays(
        cls,
        state_names: Sequence[str],
        events: Sequence[Event],
        src: npt.ArrayLike,
        ev: npt.ArrayLike,
        dst: npt.ArrayLike,
        initial: int,
        marked: npt.ArrayLike,
        *,
        name: str = "",
        state_labels: Sequence[str | None] | None = None,
        progress: Progress | None = None,
        meta: Mapping[str, Any] | None = None,
        check_names: bool = True,
        trusted: bool = False,
    ) -> Automaton:
        """Build from integer arrays; ``marked`` is a boolean mask or an index array.

        ``check_names=False`` skips the duplicate-name check, for algorithms whose
        output names are unique by construction.  ``trusted=True`` also skips the
        transition checks: for algorithms whose output is sorted by (source, event),
        deterministic and in range by construction, with arrays nobody else holds.
        """
        self = cls.__new__(cls)
        n = len(state_names)
        m = np.asarray(marked)
        if m.dtype == bool:
            if m.shape != (n,):
                raise ValidationError("marked mask has the wrong length", "marked")
            marked_mask = m.copy()
        else:
            marked_mask = np.zeros(n, dtype=bool)
            if m.size and (m.min() < 0 or m.max() >= n):
                raise ValidationError("marked state index out of range", "marked")
            marked_mask[m.astype(np.int64)] = True
        names = state_names if isinstance(state_names, (tuple, LazyNames)) else tuple(state_names)
        sidx = _index_names(names, "state") if check_names else None
        _index_names([e.name for e in events], "event", list(events))
        self._init_arrays(
            name=name,
            state_names=names,
            state_labels=(None if state_labels is None else state_labels
                          if isinstance(state_labels, (tuple, LazyNames)) else tuple(state_labels)),
            events=tuple(events),
            src=np.asarray(src, dtype=np.int32),
            ev=np.asarray(ev, dtype=np.int32),
            dst=np.asarray(dst, dtype=np.int32),
            initial=int(initial),
            marked_mask=marked_mask,
            progress=progress,
            meta=meta,
            state_index=sidx,
            trusted=trusted,
        )
        return self

    def _init_arrays(
        self,
        *,
        name: str,
        state_names: Sequence[str],
        state_labels: Sequence[str | None] | None,
        events: tuple[Event, ...],
        src: IntArray,
        ev: IntArray,
        dst: IntArray,
        initial: int,
        marked_mask: BoolArray,
        progress: Progress | None,
        meta: Mapping[str, Any] | None,
        state_index: dict[str, int] | None,
        trusted: bool = False,
    ) -> None:
        n, k = len(state_names), len(events)
        if n == 0:
            raise ValidationError("an automaton needs at least one state (its initial state)",
                                  "initial")
        if not 0 <= initial < n:
            raise ValidationError("initial state index out of range", "initial")
        if state_labels is not None and len(state_labels) != n:
            raise ValidationError("state labels and state names differ in length", "state")
        if not (src.shape == ev.shape == dst.shape and src.ndim == 1):
            raise ValidationError("transition arrays differ in shape", "transition")
        for arr, bound, what in (() if trusted else
                                 ((src, n, "source state"), (dst, n, "target state"),
                                  (ev, k, "event"))):
            if arr.size and (int(arr.min()) < 0 or int(arr.max()) >= bound):
                bad = int(np.flatnonzero((arr < 0) | (arr >= bound))[0])
                raise ValidationError(f"transition {bad + 1} has an out-of-range {what} index",
                                      "transition", bad)
        if not trusted:
            src, ev, dst = _sort_and_check(src, ev, dst, state_names, events)
        if progress is not None:
            eset = {e.name for e in events}
            sset = state_index if state_index is not None else set(state_names)
            for i, pe in enumerate(sorted(progress.events)):
                if pe not in eset:
                    raise ValidationError(f"progress event {pe!r} is not a declared event",
                                          "progress", i)
            for i, ps in enumerate(sorted(progress.states)):
                if ps not in sset:
                    raise ValidationError(f"progress state {ps!r} is not a declared state",
                                          "progress", i)
        indptr = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(np.bincount(src, minlength=n), out=indptr[1:])
        set_ = object.__setattr__
        set_(self, "name", name)
        set_(self, "_state_names", state_names)
        set_(self, "_state_labels", state_labels)
        set_(self, "_events", events)
        set_(self, "src", _readonly(src))
        set_(self, "ev", _readonly(ev))
        set_(self, "dst", _readonly(dst))
        set_(self, "indptr", _readonly(indptr))
        set_(self, "initial_index", initial)
        set_(self, "marked_mask", _readonly(marked_mask.astype(bool, copy=False)))
        set_(self, "controllable_mask",
             _readonly(np.array([e.controllable for e in events], dtype=bool)))
        set_(self, "observable_mask",
             _readonly(np.array([e.observable for e in events], dtype=bool)))
        set_(self, "progress", progress)
        set_(self, "meta", MappingProxyType(dict(meta or {})))
        set_(self, "_cache", {} if state_index is None else {"state_index": state_index})

    def __setattr__(self, key: str, value: object) -> None:
        raise AttributeError("Automaton is immutable; build a new one instead")

    def __delattr__(self, key: str) -> None:
        raise AttributeError("Automaton is immutable")

    # ------------------------------------------------------------------ sizes
    @property
    def n_states(self) -> int:
        return len(self._state_names)

    @property
    def n_events(self) -> int:
        return len(self._events)

    @property
    def n_transitions(self) -> int:
        return int(self.src.size)

    # ------------------------------------------------------------------ names at the edge
    @property
    def states(self) -> Sequence[str]:
        """State names, in index order (a tuple, or computed on demand for compositions)."""
        return self._state_names

    @property
    def state_labels(self) -> Sequence[str | None]:
        if self._state_labels is None:
            return (None,) * self.n_states
        return self._state_labels

    @property
    def event_objects(self) -> tuple[Event, ...]:
        return self._events

    @property
    def events(self) -> tuple[str, ...]:
        """Event names, in index order."""
        return tuple(e.name for e in self._events)

    @property
    def transitions(self) -> list[tuple[str, str, str]]:
        """Transitions as ``(source, event, target)`` name triples, sorted by source."""
        sn, en = self._state_names, self.events
        return [(sn[s], en[e], sn[d]) for s, e, d in
                zip(self.src.tolist(), self.ev.tolist(), self.dst.tolist(), strict=True)]

    @property
    def initial(self) -> str:
        return self._state_names[self.initial_index]

    @property
    def marked(self) -> frozenset[str]:
        sn = self._state_names
        return frozenset(sn[i] for i in np.flatnonzero(self.marked_mask).tolist())

    @property
    def controllable(self) -> frozenset[str]:
        return frozenset(e.name for e in self._events if e.controllable)

    @property
    def uncontrollable(self) -> frozenset[str]:
        return frozenset(e.name for e in self._events if not e.controllable)

    def state_index(self, name: str) -> int:
        """Index of the state called ``name`` (KeyError if there is none)."""
        table = self._cache.get("state_index")
        if table is None:
            table = {s: i for i, s in enumerate(self._state_names)}
            self._cache["state_index"] = table
        return int(table[name])

    def has_state(self, name: str) -> bool:
        try:
            self.state_index(name)
        except KeyError:
            return False
        return True

    def event_index(self, name: str) -> int:
        """Index of the event called ``name`` (KeyError if there is none)."""
        table = self._cache.get("event_index")
        if table is None:
            table = {e.name: i for i, e in enumerate(self._events)}
            self._cache["event_index"] = table
        return int(table[name])

    def event(self, name: str) -> Event:
        return self._events[self.event_index(name)]

    def event_label(self, index: int) -> str:
        e = self._events[index]
        return e.label or e.name

    # ------------------------------------------------------------------ integer views
    def successors(self, state: int) -> list[tuple[int, int]]:
        """``(event, target)`` pairs leaving ``state``, by event index."""
        a, b = int(self.indptr[state]), int(self.indptr[state + 1])
        return list(zip(self.ev[a:b].tolist(), self.dst[a:b].tolist(), strict=True))

    def step(self, state: int, event: int) -> int | None:
        """δ(state, event) or None where undefined (binary search in the state's row)."""
        a, b = int(self.indptr[state]), int(self.indptr[state + 1])
        row = self.ev[a:b]
        j = int(np.searchsorted(row, event))
        if j < row.size and int(row[j]) == event:
            return int(self.dst[a + j])
        return None

    def run(self, events: Iterable[str]) -> int | None:
        """The state reached from the initial state by a string of event names, or None."""
        q: int | None = self.initial_index
        for name in events:
            try:
                e = self.event_index(name)
            except KeyError:
                return None
            q = self.step(q, e) if q is not None else None
            if q is None:
                return None
        return q

    def reverse_csr(self) -> tuple[npt.NDArray[np.int64], IntArray]:
        """(indptr, transition ids) of the transitions grouped by target state (cached)."""
        cached = self._cache.get("reverse_csr")
        if cached is None:
            # A counting sort by target: scipy's CSR -> CSC conversion, in C and stable.
            import scipy.sparse as sp

            n, m = self.n_states, self.n_transitions
            ids = np.arange(1, m + 1, dtype=np.int64)  # +1: explicit zeros would be dropped
            csc = sp.csr_matrix((ids, self.dst, self.indptr), shape=(n, n)).tocsc()
            order = (csc.data - 1).astype(np.int32)
            rptr = csc.indptr.astype(np.int64)
            cached = (_readonly(rptr), _readonly(order))
            self._cache["reverse_csr"] = cached
        return cached

    # ------------------------------------------------------------------ derived values
    def with_changes(self, **changes: Any) -> Automaton:
        """A copy with ``name``, ``progress``, ``meta`` or ``events`` replaced."""
        allowed = {"name", "progress", "meta", "events"}
        bad = set(changes) - allowed
        if bad:
            raise TypeError(f"with_changes() cannot change {sorted(bad)}")
        return Automaton.from_arrays(
            self._state_names,
            changes.get("events", self._events),
            self.src,
            self.ev,
            self.dst,
            self.initial_index,
            self.marked_mask,
            name=changes.get("name", self.name),
            state_labels=self._state_labels,
            progress=changes.get("progress", self.progress),
            meta=changes.get("meta", self.meta),
            check_names=False,
        )

    def __eq__(self, other: object) -> bool:
        """Structural equality: same names, attributes, transitions, marking, progress."""
        if not isinstance(other, Automaton):
            return NotImplemented
        return (
            self.name == other.name
            and self._state_names == other._state_names
            and self.state_labels == other.state_labels
            and self._events == other._events
            and self.initial_index == other.initial_index
            and np.array_equal(self.marked_mask, other.marked_mask)
            and np.array_equal(self.src, other.src)
            and np.array_equal(self.ev, other.ev)
            and np.array_equal(self.dst, other.dst)
            and self.progress == other.progress
        )

    def __hash__(self) -> int:
        return hash((self.name, self.n_states, self.n_events, self.n_transitions))

    def __repr__(self) -> str:
        nm = f" {self.name!r}" if self.name else ""
        return (f"<Automaton{nm}: {self.n_states} states, {self.n_events} events, "
                f"{self.n_transitions} transitions>")


def _sort_and_check(
    src: IntArray, ev: IntArray, dst: IntArray, state_names: Sequence[str],
    events: Sequence[Event],
) -> tuple[IntArray, IntArray, IntArray]:
    """Transitions sorted by (source, event), as fresh arrays; duplicates and
    nondeterminism show up as equal neighbours of the sort key and are rejected."""
    key = src.astype(np.int64) * max(len(events), 1) + ev
    if key.size > 1 and not bool((key[1:] >= key[:-1]).all()):
        order = np.argsort(key, kind="stable")
        key = key[order]
        src, ev, dst = src[order], ev[order], dst[order]
    else:  # already in order (files we and libFAUDES write are); never freeze the caller's
        order = np.arange(key.size)
        src, ev, dst = src.copy(), ev.copy(), dst.copy()
    same = np.flatnonzero(key[1:] == key[:-1]) if key.size > 1 else key[:0]
    if same.size:
        j = int(same[0])
        s, e = state_names[int(src[j])], events[int(ev[j])].name
        d1, d2 = state_names[int(dst[j])], state_names[int(dst[j + 1])]
        where = int(order[j + 1])
        if d1 == d2:
            raise ValidationError(f"transition ({s}, {e}, {d1}) is listed twice",
                                  "transition", where)
        raise ValidationError(
            f"nondeterministic: state {s!r} has two transitions on event {e!r} "
            f"(to {d1!r} and to {d2!r})",
            "transition",
            where,
        )
    return src, ev, dst


def _index_names(
    names: Sequence[str], what: str, events: Sequence[Event] | None = None
) -> dict[str, int]:
    table: dict[str, int] = {}
    for i, nm in enumerate(names):
        if not isinstance(nm, str) or not nm:
            raise ValidationError(f"{what} {i + 1} has no name", what, i)
        if nm in table:
            if events is not None:
                first, again = events[table[nm]], events[i]
                if not first.same_attributes(again):
                    raise ValidationError(
                        f"event {nm!r} declared twice with different attributes "
                        f"(controllable {str(first.controllable).lower()} vs "
                        f"{str(again.controllable).lower()}, observable "
                        f"{str(first.observable).lower()} vs {str(again.observable).lower()})",
                        what,
                        i,
                    )
            raise ValidationError(f"duplicate {what} name {nm!r}", what, i)
        table[nm] = i
    return table
