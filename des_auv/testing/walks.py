"""Runs and lassos of an automaton, decoded from bytes: what the strategies of
:mod:`des_auv.testing.strategies` draw, with no Hypothesis in this module.

A run is a walk from the initial state: each byte of the choice string picks one of the
transitions leaving the current state (``byte % out-degree``, more bytes where a state
has more than 256), so the empty string is the empty run and every byte lowered towards
zero picks the state's first transition by event index.  That is what makes
Hypothesis's byte shrinker (shorter, then smaller) shrink a run towards a short string
of early events.  Completions (to a marked state, to a state on a cycle, back round a
cycle) follow shortest paths, found once per automaton by breadth-first search over its
reverse CSR (Cormen et al., *Introduction to Algorithms*, §22.2).

Walking is a few list look-ups a step — the automaton's CSR arrays as Python lists,
made once per automaton — and state names are looked up only when ``Run.states`` is
read, since a composition names its states on demand.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..algorithms.cycles import strongly_connected_components
from ..algorithms.reach import coreachable_mask, reachable_mask
from ..automaton import Automaton, BoolArray

__all__ = ["Run", "Lasso", "Walker", "LassoWalker", "decode_word", "NoLassoError"]


class NoLassoError(ValueError):
    """The automaton has no reachable cycle, so no run of it repeats for ever."""


@dataclass(frozen=True, eq=False)
class Run:
    """A string the automaton allows and the states it passes: ``states`` has one entry
    more than ``events`` (the initial state first)."""

    automaton: Automaton = field(repr=False)
    events: tuple[str, ...]
    state_ids: tuple[int, ...] = field(repr=False)

    @property
    def states(self) -> tuple[str, ...]:
        names = self.automaton.states
        return tuple(names[q] for q in self.state_ids)

    @property
    def end(self) -> str:
        """The state the run ends in."""
        return self.automaton.states[self.state_ids[-1]]

    # A run reads as its string of event names: len, iteration, indexing, + (giving a
    # tuple), and == with a tuple or list of names.
    def __len__(self) -> int:
        return len(self.events)

    def __iter__(self) -> Iterator[str]:
        return iter(self.events)

    def __getitem__(self, i: Any) -> Any:
        return self.events[i]

    def __add__(self, other: object) -> tuple[str, ...]:
        if isinstance(other, (Run, tuple, list)):
            return self.events + tuple(other)
        return NotImplemented

    def __radd__(self, other: object) -> tuple[str, ...]:
        if isinstance(other, (tuple, list)):
            return tuple(other) + self.events
        return NotImplemented

    def __eq__(self, other: object) -> bool:
        if isinstance(other, (tuple, list)):
            return self.events == tuple(other)
        if not isinstance(other, Run):
            return NotImplemented
        return self.events == other.events and self.states == other.states

    def __hash__(self) -> int:
        return hash(self.events)  # equal runs, and a run and its tuple, hash alike

    def __repr__(self) -> str:
        return f"Run(events={self.events!r}, states={self.states!r})"

    def _repr_pretty_(self, printer: Any, cycle: bool) -> None:
        # how Hypothesis (and IPython) show it in a failing example: names, not indices
        printer.text(repr(self))

    def __str__(self) -> str:
        return " ".join(self.events) or "ε"


@dataclass(frozen=True, eq=False)
class Lasso:
    """An infinite run ``prefix · cycle^ω``: the cycle starts and ends where the prefix
    ends."""

    prefix: Run
    cycle: Run

    def unrolled(self, times: int = 2) -> tuple[str, ...]:
        """The prefix followed by ``times`` turns of the cycle."""
        return self.prefix.events + self.cycle.events * times

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Lasso):
            return NotImplemented
        return (self.prefix, self.cycle) == (other.prefix, other.cycle)

    def __hash__(self) -> int:
        return hash((self.prefix, self.cycle))

    def __repr__(self) -> str:
        return (f"Lasso(prefix={self.prefix.events!r}, cycle={self.cycle.events!r}, "
                f"states={self.cycle.states!r})")

    def _repr_pretty_(self, printer: Any, cycle: bool) -> None:
        printer.text(repr(self))

    def __str__(self) -> str:
        head = " ".join(self.prefix.events)
        return f"{head + ' ' if head else ''}({' '.join(self.cycle.events)})^ω"


def _pick(choices: bytes, i: int, degree: int) -> tuple[int, int]:
    """(a choice in range(degree), the next unread byte) from ``choices[i:]``."""
    k, span = choices[i], 256
    i += 1
    while span < degree and i < len(choices):
        k, span = k * 256 + choices[i], span * 256
        i += 1
    return k % degree, i


def decode_word(choices: bytes, alphabet: Sequence[str]) -> tuple[str, ...]:
    """A string over ``alphabet``, one letter per byte (two where it has more than 256)."""
    n = len(alphabet)
    if n == 0:
        return ()
    out = []
    i = 0
    while i < len(choices):
        k, i = _pick(choices, i, n)
        out.append(alphabet[k])
    return tuple(out)


class _Rows:
    """The CSR rows of an automaton as Python lists, optionally only the transitions a
    mask keeps (still grouped by source, in event order)."""

    def __init__(self, aut: Automaton, keep: BoolArray | None = None) -> None:
        if keep is None:
            self.indptr = aut.indptr.tolist()
            self.ev = aut.ev.tolist()
            self.dst = aut.dst.tolist()
        else:
            counts = np.bincount(aut.src[keep], minlength=aut.n_states)
            self.indptr = np.concatenate(([0], np.cumsum(counts))).tolist()
            self.ev = aut.ev[keep].tolist()
            self.dst = aut.dst[keep].tolist()

    def walk(self, choices: bytes, q: int, max_len: int, events: list[int],
             states: list[int]) -> int:
        """Extend ``events``/``states`` by up to ``max_len`` steps from ``q``, one choice
        each, stopping where the bytes run out or no transition is left; the end state."""
        indptr, ev, dst = self.indptr, self.ev, self.dst
        i, n = 0, len(choices)
        while i < n and len(events) < max_len:
            lo = indptr[q]
            degree = indptr[q + 1] - lo
            if degree == 0:
                break
            if degree == 1:
                k = 0
                i += 1
            elif degree <= 256:
                k = choices[i] % degree
                i += 1
            else:
                k, i = _pick(choices, i, degree)
            t = lo + k
            events.append(ev[t])
            q = dst[t]
            states.append(q)
        return q


def _towards(aut: Automaton, targets: BoolArray, keep: BoolArray | None = None
             ) -> list[int]:
    """For every state, the transition that starts a shortest path to a target state
    (over the kept transitions): -1 at the targets and where none is reachable."""
    n = aut.n_states
    next_t = [-1] * n
    seen = targets.copy()
    rev_ptr, rev_ids = aut.reverse_csr()
    ptr, ids = rev_ptr.tolist(), rev_ids.tolist()
    src = aut.src.tolist()
    kept = None if keep is None else keep.tolist()
    queue = deque(np.flatnonzero(targets).tolist())
    seen_l = seen.tolist()
    while queue:
        v = queue.popleft()
        for j in range(ptr[v], ptr[v + 1]):
            t = ids[j]
            if kept is not None and not kept[t]:
                continue
            u = src[t]
            if not seen_l[u]:
                seen_l[u] = True
                next_t[u] = t
                queue.append(u)
    return next_t


class Walker:
    """Runs of one automaton from its initial state (or ``start``), decoded from bytes.

    ``marked=True``: only runs that can still reach a marked state, each completed by a
    shortest string to one — strings of the marked language Lm.
    """

    def __init__(self, aut: Automaton, *, start: str | None = None,
                 marked: bool = False) -> None:
        self.aut = aut
        starts = [aut.state_index(start)] if start is not None else \
            aut.initial_states.tolist()
        self._complete: list[int] | None = None
        if marked:
            good = coreachable_mask(aut)
            self.rows = _Rows(aut, good[aut.dst])
            self._complete = _towards(aut, aut.marked_mask)
            starts = [q for q in starts if good[q]]
        else:
            self.rows = _Rows(aut)
        self.starts = starts  # several initial states: the first byte picks one
        self.empty = not starts
        self.start_bytes = 1 if len(starts) > 1 else 0
        self._ev, self._dst = aut.ev.tolist(), aut.dst.tolist()
        self._names = aut.events

    def run(self, choices: bytes, max_len: int) -> Run:
        """The run ``choices`` picks."""
        if self.empty:
            if not self.aut.initial_states.size:
                raise ValueError(f"{self.aut.name or 'the automaton'} has no initial state: "
                                 f"it has no runs")
            raise ValueError(f"{self.aut.name or 'the automaton'}'s marked language is "
                             f"empty: no marked state is reachable")
        q0 = self.starts[0]
        if self.start_bytes and choices:
            k, i = _pick(choices, 0, len(self.starts))
            q0, choices = self.starts[k], choices[i:]
        events: list[int] = []
        states = [q0]
        q = self.rows.walk(choices, q0, max_len, events, states)
        if self._complete is not None:
            self._follow(self._complete, q, events, states)
        names = self._names
        return Run(self.aut, tuple([names[e] for e in events]), tuple(states))

    def _follow(self, next_t: list[int], q: int, events: list[int], states: list[int]
                ) -> int:
        while next_t[q] >= 0:
            t = next_t[q]
            events.append(self._ev[t])
            q = self._dst[t]
            states.append(q)
        return q


class LassoWalker:
    """Lassos of one automaton: a run to a state on a cycle, then a cycle through it
    inside its strongly connected component."""

    def __init__(self, aut: Automaton) -> None:
        self.aut = aut
        n = aut.n_states
        comp = np.full(n, -1, dtype=np.int64)
        for i, c in enumerate(strongly_connected_components(aut)):
            comp[c] = i
        self.comp = comp
        inner = comp[aut.src] == comp[aut.dst] if n else np.zeros(0, dtype=bool)
        cyclic = np.zeros(n, dtype=bool)
        cyclic[aut.src[inner]] = True  # a transition inside a component lies on a cycle
        cyclic &= reachable_mask(aut)
        leads = coreachable_mask(aut, cyclic)
        # the initial states a cycle is reachable from; several: the first byte picks
        self.starts = [q for q in aut.initial_states.tolist() if leads[q]]
        if not self.starts:
            raise NoLassoError(f"{aut.name or 'the automaton'} has no reachable cycle: "
                               f"no run of it goes on for ever")
        self.prefix_rows = _Rows(aut, leads[aut.dst])
        self.cycle_rows = _Rows(aut, inner)
        self.inner = inner
        self.to_cycle = _towards(aut, cyclic)
        self.cyclic = cyclic.tolist()
        self._back: dict[int, list[int]] = {}
        self._ev, self._dst = aut.ev.tolist(), aut.dst.tolist()
        self._names = aut.events

    def _back_to(self, v: int) -> list[int]:
        back = self._back.get(v)
        if back is None:
            target = np.zeros(self.aut.n_states, dtype=bool)
            target[v] = True
            back = self._back[v] = _towards(self.aut, target, self.inner)
            if len(self._back) > 4096:  # a bound on the cache for very large automata
                self._back.pop(next(iter(self._back)))
        return back

    def lasso(self, prefix_choices: bytes, cycle_choices: bytes, max_prefix: int,
              max_cycle: int) -> Lasso:
        q0 = self.starts[0]
        if len(self.starts) > 1 and prefix_choices:
            k, i = _pick(prefix_choices, 0, len(self.starts))
            q0, prefix_choices = self.starts[k], prefix_choices[i:]
        events: list[int] = []
        states = [q0]
        q = self.prefix_rows.walk(prefix_choices, q0, max_prefix, events, states)
        while not self.cyclic[q]:
            t = self.to_cycle[q]
            events.append(self._ev[t])
            q = self._dst[t]
            states.append(q)
        names = self._names
        prefix = Run(self.aut, tuple([names[e] for e in events]), tuple(states))
        cev: list[int] = []
        cst = [q]
        # at least one step: a cycle is not empty (byte 0 where no choice is left)
        first = cycle_choices[:1] or b"\0"
        v = self.cycle_rows.walk(first, q, 1, cev, cst)
        v = self.cycle_rows.walk(cycle_choices[1:], v, max(max_cycle, 1), cev, cst)
        back = self._back_to(q)
        while v != q:
            t = back[v]
            cev.append(self._ev[t])
            v = self._dst[t]
            cst.append(v)
        cycle = Run(self.aut, tuple([names[e] for e in cev]), tuple(cst))
        return Lasso(prefix, cycle)
