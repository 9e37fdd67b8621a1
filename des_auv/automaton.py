"""The immutable, validated Automaton value.

A deterministic finite automaton (generator) G = (Q, Σ, δ, q0, Qm) in the sense of
Cassandras & Lafortune, *Introduction to Discrete Event Systems* (2nd ed., §2.2),
with the controllable/observable partition of Ramadge & Wonham (1987).

Names are strings at the edge; inside, states and events are integers and the
transition relation is three parallel numpy arrays ``src``, ``ev``, ``dst`` sorted
by ``(src, ev)`` with a CSR row pointer ``indptr`` (transitions of state ``q`` are
``indptr[q]:indptr[q+1]``).  Every algorithm in :mod:`des_auv.algorithms` runs on
that integer form.  Validation happens once, in the constructor; every operation
returns a new value.  Data derived from the value (the reachable mask, a BFS tree, the
reverse CSR …) is kept in named slots of :class:`Derived`, filled on first use.

An automaton may have no initial state (``initial_index == -1``): its languages are
empty.  The *empty automaton* (no states at all) is what trim and synthesis give when
nothing is left.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, overload

import numpy as np
import numpy.typing as npt

from . import _accel
from .errors import DesError, ValidationError
from .limits import MAX_NAME_LENGTH

__all__ = ["Automaton", "Event", "State", "Progress", "LazyNames", "Derived", "csr_indptr",
           "event_dtype",
           "counting_sort", "NondeterminismError", "require_deterministic", "nondeterminism"]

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


def _indexed_triples(triples: list[Any], sidx: Mapping[str, int], eidx: Mapping[str, int]
                     ) -> tuple[Any, ...]:
    """(source, event, target) index arrays of name triples, looked up at C speed; None
    three times when one is malformed or names something unknown (the caller's loop then
    says which)."""
    n = len(triples)
    if n and not set(map(len, triples)) <= {3}:
        return None, None, None
    cols = list(zip(*triples, strict=True)) if n else [(), (), ()]
    try:
        return tuple(np.fromiter(map(table.__getitem__, col), dtype=np.int32, count=n)
                     for col, table in zip(cols, (sidx, eidx, sidx), strict=True))
    except (KeyError, TypeError):
        return None, None, None


class LazyNames(Sequence[str]):
    """Base of name sequences computed on demand (e.g. composite state names), which an
    Automaton keeps as they are instead of turning them into a tuple.  A subclass makes
    one name in :meth:`_name` and may make them all at once in :meth:`materialise`
    (kept in ``_names``); indexing, iteration and equality go through these."""

    _names: list[str] | None = None  # every name, once materialised
    # names made one by one before all are made at once (None: never — a subclass whose
    # full list could be too large to hold)
    _one_by_one: int | None = None
    _asked = 0

    def subset(self, kept: npt.NDArray[np.integer]) -> LazyNames | None:
        """The names of the states ``kept`` (ascending), still made on demand — or None
        when this kind cannot say (the caller then lists them)."""
        return None

    def _name(self, i: int) -> str:
        """The name of state ``i`` (0 <= i < len)."""
        raise NotImplementedError

    def for_many(self, k: int) -> Sequence[str]:
        """The fastest sequence to read ``k`` of these names from: the full list where this
        kind makes them all at once and ``k`` is past its one-by-one limit, else itself
        (a composition's names stay made one by one: all of them may not fit)."""
        if self._names is not None:
            return self._names
        if self._one_by_one is not None and k > self._one_by_one:
            return self.materialise()
        return self

    def materialise(self) -> list[str]:
        """Every name in a list (a subclass makes them its fastest way and keeps them)."""
        return [self._name(i) for i in range(len(self))]

    @overload
    def __getitem__(self, i: int) -> str: ...
    @overload
    def __getitem__(self, i: slice) -> list[str]: ...

    def __getitem__(self, i: int | slice) -> str | list[str]:
        if self._names is not None:
            return self._names[i]
        many = self._one_by_one
        if isinstance(i, slice):
            span = range(*i.indices(len(self)))
            if many is not None and len(span) > many:
                return self.materialise()[i]
            return [self._name(j) for j in span]
        if i < 0:
            i += len(self)
        if not 0 <= i < len(self):
            raise IndexError(i)
        if many is not None:
            self._asked += 1
            if self._asked > many:  # many names wanted: all of them, the fast way
                return self.materialise()[i]
        return self._name(i)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({len(self)} states)"

    def __iter__(self) -> Iterator[str]:
        return iter(self.materialise())

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Sequence) and not isinstance(other, str):
            return len(other) == len(self) and all(a == b for a, b in zip(self, other,
                                                                           strict=True))
        return NotImplemented

    def __hash__(self) -> int:
        return hash(len(self))


def _readonly(a: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
    a.setflags(write=False)
    return a


class Derived:
    """Data derived from an automaton once and kept with it.

    The value is immutable, so derived data never goes stale; each slot is filled by the
    one function that owns it (named in the comment) and read through that function.
    """

    __slots__ = ("state_index", "event_index", "reverse_csr", "forward_graph",
                 "reachable", "coreachable", "bfs_tree", "delta", "event_names", "no_labels")

    def __init__(self) -> None:
        self.state_index: dict[str, int] | None = None  # Automaton.state_index
        self.event_index: dict[str, int] | None = None  # Automaton.event_index
        self.reverse_csr: tuple[npt.NDArray[np.int64], IntArray] | None = None  # reverse_csr
        self.forward_graph: Any = None  # algorithms._graph.forward_graph
        self.reachable: BoolArray | None = None  # algorithms.reach.reachable_mask
        self.coreachable: BoolArray | None = None  # algorithms.reach.coreachable_mask
        self.bfs_tree: Any = None  # algorithms.reach.shortest_paths
        self.delta: Any = None  # Automaton.delta_table
        self.event_names: tuple[str, ...] | None = None  # Automaton.events
        self.no_labels: tuple[None, ...] | None = None  # Automaton.state_labels


class Automaton:
    """A finite automaton (generator): deterministic unless declared otherwise.

    Build it from names::

        Automaton(states=["idle", "busy"], events=[Event("a", controllable=True), "b"],
                  transitions=[("idle", "a", "busy"), ("busy", "b", "idle")],
                  initial="idle", marked=["idle"])

    or from integer arrays with :meth:`from_arrays` (what fast loaders use).  Either way
    it is validated: duplicate names, unknown states or events, nondeterminism and
    duplicate transitions raise :class:`ValidationError` naming the culprit.

    ``initial=None`` (no initial state) gives an automaton whose languages are empty;
    :meth:`empty` is the automaton with no states at all — what trim and synthesis
    return when nothing is left (as libFAUDES and TCT do).  ``deterministic=False``
    admits several transitions on one event from one state and several initial states
    (``initial`` a list), as libFAUDES's generators may have: graph analyses (reach,
    trim, blocking, SCCs, livelocks, projection) take such automata; operations that
    need a deterministic one (composition, synthesis, minimisation, language
    comparison) refuse them with :class:`NondeterminismError` — determinise first
    (:func:`des_auv.determinize`).

    >>> m = Automaton(["idle", "busy"], [Event("a", controllable=True), "b"],
    ...               [("idle", "a", "busy"), ("busy", "b", "idle")], "idle", ["idle"],
    ...               name="machine")
    >>> m
    <Automaton 'machine': 2 states, 2 events, 2 transitions>
    >>> m.run(["a", "b"]) == m.state_index("idle")
    True
    >>> sorted(m.controllable)
    ['a']
    """

    __slots__ = (
        "name",
        "_state_names",
        "_state_labels",
        "_events",
        "_src",
        "ev",
        "dst",
        "indptr",
        "initial_states",
        "_initial",
        "deterministic",
        "marked_mask",
        "controllable_mask",
        "observable_mask",
        "progress",
        "meta",
        "derived",
    )

    name: str
    _state_names: Sequence[str]
    _state_labels: Sequence[str | None] | None
    _events: tuple[Event, ...]
    _src: IntArray | None  # made from indptr when first asked for (the src property)
    ev: npt.NDArray[np.signedinteger[Any]]  # the smallest signed dtype for the alphabet
    dst: IntArray
    indptr: npt.NDArray[np.signedinteger[Any]]  # int64, or int32 from the compositions
    initial_states: IntArray  # sorted; at most one when deterministic
    _initial: int  # the initial state, -1 for none, -2 for several
    deterministic: bool
    marked_mask: BoolArray
    controllable_mask: BoolArray
    observable_mask: BoolArray
    progress: Progress | None
    meta: Mapping[str, Any]
    derived: Derived

    def __init__(
        self,
        states: Iterable[str | State],
        events: Iterable[str | Event],
        transitions: Iterable[Sequence[str]],
        initial: str | Sequence[str] | None,
        marked: Iterable[str] = (),
        *,
        name: str = "",
        progress: Progress | None = None,
        meta: Mapping[str, Any] | None = None,
        deterministic: bool = True,
    ) -> None:
        names: list[str] = list(states)  # type: ignore[arg-type]
        labels: list[str | None] = [None] * len(names)
        if not set(map(type, names)) <= {str}:  # no State object per plain name
            for i, st in enumerate(names):
                if isinstance(st, State):
                    names[i], labels[i] = st.name, st.label
                elif not isinstance(st, str):
                    names[i] = str(st)
        given = list(events)
        event_objs: list[Event] = (
            given if set(map(type, given)) <= {Event}  # type: ignore[assignment]
            else [e if isinstance(e, Event) else Event(str(e)) for e in given])
        sidx = _index_names(names, "state")
        eidx = _index_names([e.name for e in event_objs], "event", event_objs)
        triples = list(transitions)
        src, ev, dst = _indexed_triples(triples, sidx, eidx)
        for i, t in enumerate(triples if src is None else ()):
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
        assert src is not None and ev is not None and dst is not None  # one was refused
        inits = [] if initial is None else [initial] if isinstance(initial, str) \
            else list(initial)
        for nm in inits:
            if nm not in sidx:
                raise ValidationError(f"initial state {nm!r} is not a declared state",
                                      "initial")
        if deterministic and len(inits) > 1:
            raise ValidationError(f"{len(inits)} initial states {inits} (exactly one is "
                                  f"allowed in a deterministic automaton)", "initial")
        marked_mask = np.zeros(len(names), dtype=bool)
        for i, m in enumerate(marked):
            if m not in sidx:
                raise ValidationError(f"marked state {m!r} is not a declared state", "marked", i)
            marked_mask[sidx[m]] = True
        src, ev, dst, det = _sort_and_check(src, ev, dst, names, event_objs, deterministic)
        _check_progress(progress, event_objs, sidx)
        init_arr = np.unique(np.array([sidx[nm] for nm in inits], dtype=np.int32))
        self._assign(name, tuple(names),
                     tuple(labels) if any(lb is not None for lb in labels) else None,
                     tuple(event_objs), src, ev, dst, init_arr, det and init_arr.size <= 1,
                     marked_mask, progress, meta)
        self.derived.state_index = sidx

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_arrays(
        cls,
        state_names: Sequence[str],
        events: Sequence[Event],
        src: npt.ArrayLike,
        ev: npt.ArrayLike,
        dst: npt.ArrayLike,
        initial: int | Sequence[int] | npt.NDArray[np.integer] | None,
        marked: npt.ArrayLike,
        *,
        name: str = "",
        state_labels: Sequence[str | None] | None = None,
        progress: Progress | None = None,
        meta: Mapping[str, Any] | None = None,
        deterministic: bool = True,
        names_checked: bool = False,
        handed_over: bool = False,
    ) -> Automaton:
        """Build from integer arrays, validated; ``marked`` is a boolean mask or an index
        array; ``initial`` an index (or several, when not deterministic), or None (or -1)
        for no initial state.  ``names_checked``: the caller has made sure the state names
        are distinct, non-empty strings within MAX_NAME_LENGTH (a fast reader that has
        already seen them), so no name → index table is built now (it is made on first
        use).  ``handed_over``: the transition arrays are the caller's own, made for this
        automaton and not used after (a reader's), so they are kept rather than copied."""
        n = len(state_names)
        init = _initial_array(initial, n)
        if deterministic and init.size > 1:
            raise ValidationError(f"{init.size} initial states (exactly one is allowed in a "
                                  f"deterministic automaton)", "initial")
        names = state_names if isinstance(state_names, (tuple, LazyNames)) else tuple(state_names)
        sidx = None if names_checked else _index_names(names, "state")
        evs = tuple(events)
        _index_names([e.name for e in evs], "event", list(evs))
        s, e, d = (_int_array(a) for a in (src, ev, dst))
        if not (s.shape == e.shape == d.shape and s.ndim == 1):
            raise ValidationError("transition arrays differ in shape", "transition")
        for arr, bound, what in ((s, n, "source state"), (d, n, "target state"),
                                 (e, len(evs), "event")):
            if arr.size and (int(arr.min()) < 0 or int(arr.max()) >= bound):
                bad = int(np.flatnonzero((arr < 0) | (arr >= bound))[0])
                raise ValidationError(f"transition {bad + 1} has an out-of-range {what} index",
                                      "transition", bad)
        # (in range, so int32 holds them; _sort_and_check makes the fresh copies)
        s32, e32, d32, det = _sort_and_check(s.astype(np.int32, copy=False),
                                             e.astype(np.int32, copy=False),
                                             d.astype(np.int32, copy=False), names, evs,
                                             deterministic, handed_over)
        if progress is not None and sidx is None:
            sidx = _index_names(names, "state")
        _check_progress(progress, evs, sidx)
        labels = _labels(state_labels, n)
        self = cls.__new__(cls)
        self._assign(name, names, labels, evs, s32, e32, d32, init, det and init.size <= 1,
                     _marked(marked, n), progress, meta)
        self.derived.state_index = sidx
        return self

    @classmethod
    def trusted(
        cls,
        state_names: Sequence[str],
        events: Sequence[Event],
        src: npt.ArrayLike | None,
        ev: npt.ArrayLike,
        dst: npt.ArrayLike,
        initial: int | Sequence[int] | npt.NDArray[np.integer] | None,
        marked: npt.ArrayLike,
        *,
        name: str = "",
        state_labels: Sequence[str | None] | None = None,
        progress: Progress | None = None,
        meta: Mapping[str, Any] | None = None,
        deterministic: bool = True,
        indptr: npt.NDArray[np.signedinteger[Any]] | None = None,
    ) -> Automaton:
        """Build from arrays that are valid by construction: the output of an algorithm,
        sorted by (source, event, target), in range, with unique names, held by nobody
        else, and deterministic unless said otherwise.  Nothing but the shapes is checked
        — use :meth:`from_arrays` for anything read or given.  ``src`` may be None when
        ``indptr`` (the CSR row pointer) is given: the sources are then made on demand."""
        n = len(state_names)
        e = np.asarray(ev)
        if not np.issubdtype(e.dtype, np.integer):
            e = e.astype(np.int32)
        d = np.asarray(dst, dtype=np.int32)
        s = None if src is None else np.asarray(src, dtype=np.int32)
        init = _initial_array(initial, n)
        if s is None and (indptr is None or indptr.shape != (n + 1,)
                          or int(indptr[-1]) != d.size):
            raise ValidationError("a trusted automaton without sources needs its row "
                                  "pointer", "transition")
        if not (e.shape == d.shape and d.ndim == 1 and (s is None or s.shape == d.shape)):
            raise ValidationError("inconsistent arrays for a trusted automaton", "transition")
        names = state_names if isinstance(state_names, (tuple, LazyNames)) else tuple(state_names)
        self = cls.__new__(cls)
        self._assign(name, names, _labels(state_labels, n), tuple(events), s, e, d, init,
                     deterministic and init.size <= 1, _marked(marked, n), progress, meta,
                     indptr)
        return self

    @classmethod
    def empty(cls, events: Sequence[Event] = (), name: str = "",
              meta: Mapping[str, Any] | None = None) -> Automaton:
        """The automaton with no states: its generated and marked languages are empty.

        >>> Automaton.empty(name="nothing")
        <Automaton 'nothing': 0 states, 0 events, 0 transitions>
        """
        z = np.empty(0, dtype=np.int32)
        return cls.trusted((), tuple(events), z, z, z, None, np.zeros(0, dtype=bool),
                           name=name, meta=meta)

    def _assign(self, name: str, state_names: Sequence[str],
                state_labels: Sequence[str | None] | None, events: tuple[Event, ...],
                src: IntArray | None, ev: npt.NDArray[np.integer[Any]], dst: IntArray,
                initial: IntArray, deterministic: bool, marked_mask: BoolArray,
                progress: Progress | None, meta: Mapping[str, Any] | None,
                indptr: npt.NDArray[np.signedinteger[Any]] | None = None) -> None:
        n = len(state_names)
        set_ = object.__setattr__
        set_(self, "name", name)
        set_(self, "_state_names", state_names)
        set_(self, "_state_labels", state_labels)
        set_(self, "_events", events)
        set_(self, "_src", None if src is None else _readonly(src))
        set_(self, "ev", _readonly(ev.astype(event_dtype(len(events)), copy=False)))
        set_(self, "dst", _readonly(dst))
        if indptr is None:
            assert src is not None
            indptr = csr_indptr(src, n)
        set_(self, "indptr", _readonly(indptr))
        set_(self, "initial_states", _readonly(initial))
        set_(self, "_initial", int(initial[0]) if initial.size == 1 else -1 if initial.size == 0
             else -2)
        set_(self, "deterministic", bool(deterministic))
        set_(self, "marked_mask", _readonly(marked_mask.astype(bool, copy=False)))
        set_(self, "controllable_mask",
             _readonly(np.array([e.controllable for e in events], dtype=bool)))
        set_(self, "observable_mask",
             _readonly(np.array([e.observable for e in events], dtype=bool)))
        set_(self, "progress", progress)
        set_(self, "meta", MappingProxyType(dict(meta or {})))
        set_(self, "derived", Derived())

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
        return int(self.dst.size)

    @property
    def src(self) -> IntArray:
        """The source of each transition (int32) — made from ``indptr`` the first time it
        is asked for: a large composition keeps only its row pointer until then."""
        if self._src is None:
            n = self.n_states
            counts = np.diff(self.indptr)
            object.__setattr__(self, "_src", _readonly(
                np.repeat(np.arange(n, dtype=np.int32), counts)))
        assert self._src is not None
        return self._src

    @property
    def is_empty(self) -> bool:
        """No initial state: the generated (and so the marked) language is empty."""
        return self.initial_states.size == 0

    @property
    def initial_index(self) -> int:
        """The initial state's index; -1 when there is none.  An automaton with several
        initial states has no single one: NondeterminismError."""
        if self._initial == -2:
            raise NondeterminismError(
                f"{self.name or 'the automaton'} has {self.initial_states.size} initial "
                f"states; this needs a deterministic automaton (determinise it first)")
        return self._initial

    # ------------------------------------------------------------------ names at the edge
    @property
    def states(self) -> Sequence[str]:
        """State names, in index order (a tuple, or computed on demand for compositions)."""
        return self._state_names

    @property
    def state_labels(self) -> Sequence[str | None]:
        if self._state_labels is None:
            if self.derived.no_labels is None:
                self.derived.no_labels = (None,) * self.n_states
            return self.derived.no_labels
        return self._state_labels

    @property
    def event_objects(self) -> tuple[Event, ...]:
        return self._events

    @property
    def events(self) -> tuple[str, ...]:
        """Event names, in index order."""
        names = self.derived.event_names
        if names is None:
            names = self.derived.event_names = tuple(e.name for e in self._events)
        return names

    @property
    def transitions(self) -> list[tuple[str, str, str]]:
        """Transitions as ``(source, event, target)`` name triples, sorted by source."""
        sn, en = self._state_names, self.events
        return [(sn[s], en[e], sn[d]) for s, e, d in
                zip(self.src.tolist(), self.ev.tolist(), self.dst.tolist(), strict=True)]

    @property
    def initial(self) -> str | None:
        """The initial state's name (None when there is none; NondeterminismError when
        there are several — see :attr:`initial_names`)."""
        i = self.initial_index
        return None if i < 0 else self._state_names[i]

    @property
    def initial_names(self) -> list[str]:
        """Every initial state's name (none, one, or — when nondeterministic — several)."""
        return [self._state_names[i] for i in self.initial_states.tolist()]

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
        table = self.derived.state_index
        if table is None:
            table = {s: i for i, s in enumerate(self._state_names)}
            self.derived.state_index = table
        return int(table[name])

    def has_state(self, name: str) -> bool:
        try:
            self.state_index(name)
        except KeyError:
            return False
        return True

    def event_index(self, name: str) -> int:
        """Index of the event called ``name`` (KeyError if there is none)."""
        table = self.derived.event_index
        if table is None:
            table = {e.name: i for i, e in enumerate(self._events)}
            self.derived.event_index = table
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
        """δ(state, event) or None where undefined (binary search in the state's row);
        for a nondeterministic automaton, the first target (see :meth:`successors`)."""
        a, b = int(self.indptr[state]), int(self.indptr[state + 1])
        row = self.ev[a:b]
        j = int(np.searchsorted(row, event))
        if j < row.size and int(row[j]) == event:
            return int(self.dst[a + j])
        return None

    def run(self, events: Iterable[str], start: int | None = None) -> int | None:
        """The state reached from the initial state (or ``start``) by a string of event
        names, or None (deterministic automata)."""
        require_deterministic(self, "run a string")
        q: int | None = start if start is not None else (
            self.initial_index if self.initial_index >= 0 else None)
        for name in events:
            if q is None:
                return None
            try:
                e = self.event_index(name)
            except KeyError:
                return None
            q = self.step(q, e)
        return q

    def reverse_csr(self) -> tuple[npt.NDArray[np.int64], IntArray]:
        """(indptr, transition ids) of the transitions grouped by target state (cached)."""
        cached = self.derived.reverse_csr
        if cached is None:
            order = counting_sort(self.dst, self.n_states)
            cached = (_readonly(csr_indptr(self.dst, self.n_states)), _readonly(order))
            self.derived.reverse_csr = cached
        return cached

    def delta_table(self) -> npt.NDArray[np.int32]:
        """The dense transition table δ as an (n, |Σ|) array, -1 where undefined (cached;
        for the small automata — components, specifications — that compositions index).
        Needs a deterministic automaton."""
        cached = self.derived.delta
        if cached is None:
            require_deterministic(self, "tabulate δ")
            cached = np.full((self.n_states, max(self.n_events, 1)), -1, dtype=np.int32)
            cached[self.src, self.ev] = self.dst
            self.derived.delta = _readonly(cached)
        return cached  # type: ignore[no-any-return]

    # ------------------------------------------------------------------ derived values
    def with_changes(self, **changes: Any) -> Automaton:
        """A copy with ``name``, ``progress``, ``meta`` or ``events`` replaced (events
        keep their names and order; their attributes may change)."""
        allowed = {"name", "progress", "meta", "events"}
        bad = set(changes) - allowed
        if bad:
            raise TypeError(f"with_changes() cannot change {sorted(bad)}")
        events = tuple(changes.get("events", self._events))
        if [e.name for e in events] != list(self.events):
            raise ValueError("with_changes(events=…) must keep the events' names and order")
        progress = changes.get("progress", self.progress)
        if "progress" in changes:
            _check_progress(progress, events, {s: i for i, s in enumerate(self._state_names)})
        return Automaton.trusted(
            self._state_names, events, self._src, self.ev, self.dst, self.initial_states,
            self.marked_mask, name=changes.get("name", self.name),
            state_labels=self._state_labels, progress=progress,
            meta=changes.get("meta", self.meta), deterministic=self.deterministic,
            indptr=self.indptr)

    def __eq__(self, other: object) -> bool:
        """Structural equality: same names, attributes, transitions, marking, progress."""
        if not isinstance(other, Automaton):
            return NotImplemented
        return (
            self.name == other.name
            and self._state_names == other._state_names
            and self.state_labels == other.state_labels
            and self._events == other._events
            and np.array_equal(self.initial_states, other.initial_states)
            and self.deterministic == other.deterministic
            and np.array_equal(self.marked_mask, other.marked_mask)
            and np.array_equal(self.indptr, other.indptr)  # the same sources
            and np.array_equal(self.ev, other.ev)
            and np.array_equal(self.dst, other.dst)
            and self.progress == other.progress
        )

    def __hash__(self) -> int:
        return hash((self.name, self.n_states, self.n_events, self.n_transitions))

    def __repr__(self) -> str:
        nm = f" {self.name!r}" if self.name else ""
        nd = "" if self.deterministic else ", nondeterministic"
        return (f"<Automaton{nm}: {self.n_states} states, {self.n_events} events, "
                f"{self.n_transitions} transitions{nd}>")


class NondeterminismError(DesError):
    """An operation that needs a deterministic automaton was given a nondeterministic one."""


def nondeterminism(aut: Automaton) -> str:
    """Where an automaton is nondeterministic, in words ("" when it is deterministic)."""
    if aut.initial_states.size > 1:
        names = aut.initial_names
        more = ", …" if len(names) > 3 else ""
        return f"{len(names)} initial states ({', '.join(names[:3])}{more})"
    if aut.n_transitions > 1:
        key = aut.src.astype(np.int64) * max(aut.n_events, 1) + aut.ev
        same = np.flatnonzero(key[1:] == key[:-1])
        if same.size:
            j = int(same[0])
            return (f"state {aut.states[int(aut.src[j])]!r} has two transitions on event "
                    f"{aut.events[int(aut.ev[j])]!r} (to {aut.states[int(aut.dst[j])]!r} and "
                    f"to {aut.states[int(aut.dst[j + 1])]!r})")
    return ""


def require_deterministic(aut: Automaton, operation: str) -> None:
    """Raise NondeterminismError, saying where, when ``aut`` is not deterministic."""
    if not aut.deterministic:
        raise NondeterminismError(
            f"{aut.name or 'the automaton'} is nondeterministic ({nondeterminism(aut)}); "
            f"to {operation} it must be deterministic: determinise it first "
            f"(des_auv.determinize, or des-auv convert --determinize)")


def _initial_array(initial: int | Sequence[int] | npt.NDArray[np.integer] | None,
                   n: int) -> IntArray:
    if initial is None:
        arr = np.empty(0, dtype=np.int64)
    elif isinstance(initial, (int, np.integer)):
        arr = np.empty(0, dtype=np.int64) if int(initial) < 0 else np.array([int(initial)])
    else:
        arr = np.asarray(initial, dtype=np.int64).ravel()
    if arr.size and (int(arr.min()) < 0 or int(arr.max()) >= n):
        raise ValidationError("initial state index out of range", "initial")
    return _accel.unique_ints(arr).astype(np.int32)


def event_dtype(n_events: int) -> np.dtype[np.signedinteger[Any]]:
    """The smallest signed integer dtype that numbers ``n_events`` events: a transition's
    event costs one byte for alphabets up to 127 events (signed, so that arithmetic on
    it stays ordinary; every key built from it is widened to int64 first)."""
    for dt in (np.int8, np.int16):
        if n_events <= np.iinfo(dt).max:
            return np.dtype(dt)
    return np.dtype(np.int32)


def csr_indptr(rows: npt.NDArray[Any], n: int) -> npt.NDArray[np.int64]:
    """The CSR row pointer of entries grouped by ``rows`` (values in 0..n-1): entries of
    row q are ``indptr[q]:indptr[q+1]`` once the entries are sorted by row."""
    return _accel.row_pointer(rows, n)


def counting_sort(keys: npt.NDArray[Any], n: int) -> IntArray:
    """The stable order of ``keys`` (values in 0..n-1), in O(len + n): scipy's CSR → CSC
    conversion, which is a counting sort in C."""
    import scipy.sparse as sp

    m = keys.size
    if m == 0:
        return np.empty(0, dtype=np.int32)
    ids = np.arange(1, m + 1, dtype=np.int64)  # +1: explicit zeros would be dropped
    csr = sp.csr_matrix((ids, keys, np.array([0, m], dtype=np.int64)), shape=(1, n))
    out: IntArray = (csr.tocsc().data - 1).astype(np.int32)
    return out


def _labels(labels: Sequence[str | None] | None, n: int) -> Sequence[str | None] | None:
    if labels is None:
        return None
    out = labels if isinstance(labels, (tuple, LazyNames)) else tuple(labels)
    if len(out) != n:
        raise ValidationError("state labels and state names differ in length", "state")
    return out


def _marked(marked: npt.ArrayLike, n: int) -> BoolArray:
    m = np.asarray(marked)
    if m.dtype == bool:
        if m.shape != (n,):
            raise ValidationError("marked mask has the wrong length", "marked")
        out: BoolArray = m.copy()
        return out
    mask = np.zeros(n, dtype=bool)
    if m.size and (m.min() < 0 or m.max() >= n):
        raise ValidationError("marked state index out of range", "marked")
    mask[m.astype(np.int64)] = True
    return mask


def _check_progress(progress: Progress | None, events: Sequence[Event],
                    state_index: Mapping[str, int] | None) -> None:
    if progress is None:
        return
    eset = {e.name for e in events}
    for i, pe in enumerate(sorted(progress.events)):
        if pe not in eset:
            raise ValidationError(f"progress event {pe!r} is not a declared event",
                                  "progress", i)
    for i, ps in enumerate(sorted(progress.states)):
        if state_index is None or ps not in state_index:
            raise ValidationError(f"progress state {ps!r} is not a declared state",
                                  "progress", i)


def _int_array(a: npt.ArrayLike) -> npt.NDArray[np.integer[Any]]:
    """``a`` as an integer array: as it is when it is one already (no int64 copy)."""
    arr = np.asarray(a)
    if arr.dtype.kind in "iu" and arr.dtype.itemsize <= 8:
        return arr
    return np.asarray(a, dtype=np.int64)


def _sort_and_check(
    src: IntArray, ev: IntArray, dst: IntArray, state_names: Sequence[str],
    events: Sequence[Event], deterministic: bool = True, handed_over: bool = False,
) -> tuple[IntArray, IntArray, IntArray, bool]:
    """Transitions sorted by (source, event, target), as fresh arrays (or the given ones,
    ``handed_over``, when already in order), and whether they are deterministic.  A
    transition listed twice is rejected; so is nondeterminism (two targets on one event)
    unless ``deterministic`` is False."""
    def fresh(a: IntArray) -> IntArray:
        return a if handed_over else a.copy()

    increasing, first_pair = _accel.triples_order(src, ev, dst)  # in order? one pass
    if increasing and (first_pair < 0 or not deterministic):
        return fresh(src), fresh(ev), fresh(dst), first_pair < 0
    n = max(len(state_names), 1)
    key = (src.astype(np.int64) * max(len(events), 1) + ev) * n + dst
    if key.size > 1 and not bool((key[1:] >= key[:-1]).all()):
        order = np.argsort(key, kind="stable")
        key = key[order]
        src, ev, dst = src[order], ev[order], dst[order]
    else:  # already in order (files we and libFAUDES write are); never freeze the caller's
        order = np.arange(key.size)
        src, ev, dst = fresh(src), fresh(ev), fresh(dst)
    if key.size < 2:
        return src, ev, dst, True
    twice = np.flatnonzero(key[1:] == key[:-1])
    if twice.size:
        j = int(twice[0])
        s, e, d = state_names[int(src[j])], events[int(ev[j])].name, state_names[int(dst[j])]
        raise ValidationError(f"transition ({s}, {e}, {d}) is listed twice", "transition",
                              int(order[j + 1]))
    pair = key // n
    same = np.flatnonzero(pair[1:] == pair[:-1])
    if same.size and deterministic:
        j = int(same[0])
        s, e = state_names[int(src[j])], events[int(ev[j])].name
        first, second = (j, j + 1) if order[j] < order[j + 1] else (j + 1, j)  # file order
        d1, d2 = state_names[int(dst[first])], state_names[int(dst[second])]
        raise ValidationError(
            f"nondeterministic: state {s!r} has two transitions on event {e!r} "
            f"(to {d1!r} and to {d2!r})",
            "transition",
            int(max(order[j], order[j + 1])),
        )
    return src, ev, dst, not bool(same.size)


def _index_names(
    names: Sequence[str], what: str, events: Sequence[Event] | None = None
) -> dict[str, int]:
    """name -> index; a missing, over-long or duplicate name is a ValidationError."""
    table: dict[str, int] = dict(zip(names, range(len(names)), strict=True))
    if len(table) == len(names) and all(type(nm) is str for nm in table) and \
            "" not in table and max(map(len, table), default=0) <= MAX_NAME_LENGTH:
        return table
    table = {}
    for i, nm in enumerate(names):
        if not isinstance(nm, str) or not nm:
            raise ValidationError(f"{what} {i + 1} has no name", what, i)
        if len(nm) > MAX_NAME_LENGTH:
            raise ValidationError(f"{what} {i + 1} has a name of {len(nm):,} characters "
                                  f"(at most {MAX_NAME_LENGTH:,})", what, i)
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
