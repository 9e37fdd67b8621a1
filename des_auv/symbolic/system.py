"""A synchronous product G1 ‖ … ‖ Gn encoded on BDDs, never built.

Each component's state is a binary number on its own variables (⌈log2 n⌉ bits, most
significant first; a one-state component has none), with a primed copy for the next
state, the two interleaved bit by bit, components placed whole in the chosen order
(:mod:`.order`).  The transition relation is *partitioned by event* (Burch, Clarke &
Long, "Symbolic model checking with partitioned transition relations", VLSI 1991): the
relation of event e is the conjunction of its users' relations and mentions only their
variables, so an image quantifies and renames only those —

    Img_e(S) = (∃ x_U . S(x) ∧ T_e(x_U, x'_U)) [x'_U := x_U]

with CUDD's one-pass AndAbstract.  Reachability *chains* the partitions (each event's
image is added before the next is taken — far fewer rounds than breadth-first search)
and keeps every increment as a layer labelled with its event, so that a witness string
to any reached state is read backwards from the layers: a predecessor by that event in
an earlier layer, found by bisection over the cumulative sets.  Witnesses are real
strings of the product, not necessarily the shortest.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..algorithms.compose import _merge_alphabets
from ..automaton import Automaton, Event
from ..errors import DesError
from .bdd import Manager, new_manager
from .order import force_order

__all__ = ["SymbolicSystem", "Reached", "ORDERS"]

ORDERS = ("force", "given")


def _bits(n: int) -> int:
    return (n - 1).bit_length() if n > 1 else 0


@dataclass
class Reached:
    """The reachable set (within a restriction) and the layers it grew by."""

    states: Any
    layers: list[tuple[int, Any]]  # (event index or -1 for the start, new states)
    cumulative: list[Any]  # union of layers[0..i]
    rounds: int

    def layer_of(self, system: SymbolicSystem, u: Any) -> int:
        """The first layer whose cumulative set meets ``u`` (bisection)."""
        lo, hi = 0, len(self.cumulative) - 1
        if (self.cumulative[hi] & u) == system.m.false:
            raise DesError("internal: the state is not in the reached set")
        while lo < hi:
            mid = (lo + hi) // 2
            if (self.cumulative[mid] & u) != system.m.false:
                hi = mid
            else:
                lo = mid + 1
        return lo


@dataclass
class _Encoded:
    aut: Automaton
    role: str
    cur: list[str]
    nxt: list[str]
    local: dict[str, int] = field(default_factory=dict)  # event name -> local index


class SymbolicSystem:
    """The product of ``plants`` and ``specs`` (specifications take part in the product
    like plants; they differ only in controllability and synthesis)."""

    def __init__(self, plants: Sequence[Automaton], specs: Sequence[Automaton] = (), *,
                 order: str | Sequence[int] = "force", backend: str | None = None) -> None:
        comps = list(plants) + list(specs)
        if not comps:
            raise DesError("the symbolic engine needs at least one automaton")
        self.automata = comps
        self.n_plants = len(plants)
        self.events: list[Event] = _merge_alphabets(comps)
        self.event_index = {e.name: i for i, e in enumerate(self.events)}
        users: list[list[int]] = [[] for _ in self.events]
        for k, a in enumerate(comps):
            for name in a.events:
                users[self.event_index[name]].append(k)
        self.users = users
        self.order = self._order(order, len(comps))
        if order == "force":
            self.order = force_order(len(comps), [u for u in users if len(u) > 1])
        self.order_name = order if isinstance(order, str) else "given list"
        enc: list[_Encoded] = []
        for k, a in enumerate(comps):
            b = _bits(a.n_states)
            enc.append(_Encoded(a, "plant" if k < self.n_plants else "spec",
                                [f"q{k}.{j}" for j in range(b)],
                                [f"q{k}.{j}'" for j in range(b)],
                                {name: i for i, name in enumerate(a.events)}))
        self.enc = enc
        names: list[str] = []
        for k in self.order:
            for c, n in zip(enc[k].cur, enc[k].nxt, strict=True):
                names += [c, n]
        self.m: Manager = new_manager(names, backend)
        self.current = [v for k in range(len(comps)) for v in enc[k].cur]
        self.current_set = set(self.current)
        self._build()

    @staticmethod
    def _order(order: str | Sequence[int], n: int) -> list[int]:
        if isinstance(order, str):
            if order not in ORDERS:
                raise DesError(f"unknown variable order {order!r} (use one of "
                               f"{', '.join(ORDERS)})")
            return list(range(n))
        got = [int(k) for k in order]
        if sorted(got) != list(range(n)):
            raise DesError(f"a variable order must list each of the {n} components once")
        return got

    # ------------------------------------------------------------------ encoding
    def code(self, k: int, state: int, primed: bool = False) -> Any:
        """The BDD of component k being in ``state``."""
        e = self.enc[k]
        names = e.nxt if primed else e.cur
        b = len(names)
        return self.m.cube({v: bool((state >> (b - 1 - j)) & 1) for j, v in enumerate(names)})

    def _less_than(self, names: list[str], bound: int) -> Any:
        """x < bound for the number x on ``names`` (most significant first)."""
        m = self.m
        b = len(names)
        if bound >= 1 << b:
            return m.true
        out = m.false
        # x < bound  ⟺  at the first bit where they differ, x has 0 and bound 1
        for j in range(b - 1, -1, -1):
            bit = (bound >> (b - 1 - j)) & 1
            x = m.var(names[j])
            out = (~x & m.true) | (x & out) if bit else (~x & out)
        return out

    def _component_sets(self, k: int, states: np.ndarray) -> Any:
        out = self.m.false
        for s in np.unique(states).tolist():
            out |= self.code(k, int(s))
        return out

    def _build(self) -> None:
        m = self.m
        self.initial = m.true
        self.marked = m.true
        self.valid = m.true
        self.empty = False
        for k, e in enumerate(self.enc):
            a = e.aut
            if a.initial_index < 0:
                self.empty = True
                self.initial = m.false
                continue
            self.initial &= self.code(k, a.initial_index)
            self.marked &= self._component_sets(k, np.flatnonzero(a.marked_mask))
            self.valid &= self._less_than(e.cur, a.n_states)
        # per event: the relation over its users, what its image quantifies and renames,
        # and where each user enables it (plants and specifications apart)
        self.relation: list[Any] = []
        self.enabled_plant: list[Any] = []
        self.enabled_spec: list[Any] = []
        self._qcur: list[set[str]] = []
        self._qnxt: list[set[str]] = []
        self._to_cur: list[dict[str, str]] = []
        self._to_nxt: list[dict[str, str]] = []
        for i, ev in enumerate(self.events):
            rel, en_p, en_s = m.true, m.true, m.true
            qc: set[str] = set()
            qn: set[str] = set()
            for k in self.users[i]:
                e = self.enc[k]
                a = e.aut
                sel = a.ev == e.local[ev.name]
                part = m.false
                enabled = m.false
                for s, d in zip(a.src[sel].tolist(), a.dst[sel].tolist(), strict=True):
                    part |= self.code(k, s) & self.code(k, d, primed=True)
                for s in np.unique(a.src[sel]).tolist():
                    enabled |= self.code(k, s)
                rel &= part
                if k < self.n_plants:
                    en_p &= enabled
                else:
                    en_s &= enabled
                qc.update(e.cur)
                qn.update(e.nxt)
            self.relation.append(rel)
            self.enabled_plant.append(en_p)
            self.enabled_spec.append(en_s)
            self._qcur.append(qc)
            self._qnxt.append(qn)
            pairs = [(c, n) for k in self.users[i]
                     for c, n in zip(self.enc[k].cur, self.enc[k].nxt, strict=True)]
            self._to_cur.append({n: c for c, n in pairs})
            self._to_nxt.append({c: n for c, n in pairs})
        self.active = [i for i, r in enumerate(self.relation) if r != m.false]

    # ------------------------------------------------------------------ operations
    def image(self, s: Any, i: int) -> Any:
        return self.m.rename(self.m.and_exists(s, self.relation[i], self._qcur[i]),
                             self._to_cur[i])

    def preimage(self, s: Any, i: int) -> Any:
        return self.m.and_exists(self.relation[i], self.m.rename(s, self._to_nxt[i]),
                                 self._qnxt[i])

    def deadlocks(self, within: Any) -> Any:
        """The states of ``within`` where no event can occur (a conjunction of local
        refusals, which stays small where the disjunction of the enabled sets need not)."""
        dead = within
        for i in self.active:
            dead &= ~self.enabled(i)
        return dead

    def enabled(self, i: int) -> Any:
        """States where event i can occur (every user enables it)."""
        return self.enabled_plant[i] & self.enabled_spec[i]

    def reach(self, within: Any | None = None, start: Any | None = None) -> Reached:
        """Everything reachable from ``start`` (the initial state) inside ``within``."""
        m = self.m
        r = self.initial if start is None else start
        if within is not None:
            r &= within
        layers: list[tuple[int, Any]] = [(-1, r)]
        cumulative = [r]
        rounds = 0
        # seen[i]: the reached set when event i was last applied — the next application
        # needs only the states added since (its frontier)
        seen: dict[int, Any] = {}
        changed = r != m.false
        while changed:
            changed = False
            rounds += 1
            for i in self.active:
                last = seen.get(i)
                frontier = r if last is None else r & ~last
                seen[i] = r
                if frontier == m.false:
                    continue
                new = self.image(frontier, i) & ~r
                if within is not None:
                    new &= within
                if new != m.false:
                    r |= new
                    layers.append((i, new))
                    cumulative.append(r)
                    changed = True
        return Reached(r, layers, cumulative, rounds)

    def backward(self, targets: Any, within: Any, events: Sequence[int] | None = None
                 ) -> Any:
        """The states of ``within`` from which ``targets`` can be reached inside
        ``within`` (by ``events``, default all) — a chained least fixed point."""
        m = self.m
        c = targets & within
        # chained in reverse event order: dependencies that forward chaining follows in
        # one round (s_i then f_i then s_i+1 …) are then followed backwards in one round
        use = self.active if events is None else [i for i in events if i in self._active_set]
        use = use[::-1]
        changed = c != m.false
        while changed:
            changed = False
            for i in use:
                new = self.preimage(c, i) & within & ~c
                if new != m.false:
                    c |= new
                    changed = True
        return c

    @property
    def _active_set(self) -> set[int]:
        return set(self.active)

    def count(self, u: Any) -> int:
        return self.m.count(u & self.valid, self.current_set)

    # ------------------------------------------------------------------ states, strings
    def decode(self, assignment: dict[str, bool]) -> tuple[int, ...]:
        out = []
        for e in self.enc:
            v = 0
            for name in e.cur:
                v = (v << 1) | int(assignment.get(name, False))
            out.append(v)
        return tuple(out)

    def cube_of(self, state: Sequence[int]) -> Any:
        bits: dict[str, bool] = {}
        for e, s in zip(self.enc, state, strict=True):
            b = len(e.cur)
            bits.update({v: bool((s >> (b - 1 - j)) & 1) for j, v in enumerate(e.cur)})
        return self.m.cube(bits)

    def pick(self, u: Any) -> tuple[int, ...]:
        return self.decode(self.m.pick(u & self.valid))

    def names_of(self, state: Sequence[int]) -> tuple[str, ...]:
        return tuple(e.aut.states[s] for e, s in zip(self.enc, state, strict=True))

    def witness(self, reached: Reached, targets: Any) -> tuple[list[str], tuple[int, ...]]:
        """A string from the initial state to a state of ``targets`` (reached), and that
        state."""
        m = self.m
        j = reached.layer_of(self, targets)
        end = self.pick(targets & reached.layers[j][1])
        state = end
        events: list[str] = []
        while j > 0:
            i = reached.layers[j][0]
            pre = self.preimage(self.cube_of(state), i)
            k = reached.layer_of(self, pre)
            if k >= j:
                raise DesError("internal: a layer without a predecessor in an earlier one")
            state = self.pick(pre & reached.layers[k][1])
            events.append(self.events[i].name)
            j = k
        if (self.cube_of(state) & self.initial) == m.false:
            raise DesError("internal: the witness does not start at the initial state")
        events.reverse()
        return events, end

    def states_of(self, u: Any, limit: int) -> Iterator[tuple[int, ...]]:
        """The states of ``u`` (at most ``limit`` of them are asked for)."""
        for n, got in enumerate(self.m.bdd.pick_iter(u & self.valid, care_vars=self.current)):
            if n >= limit:
                return
            yield self.decode(got)

    def successors(self, state: tuple[int, ...]) -> Iterator[tuple[int, tuple[int, ...]]]:
        """Explicit successors of one product state: (event index, state)."""
        for i in self.active:
            options: list[list[tuple[int, int]]] = []
            for k in self.users[i]:
                e = self.enc[k]
                a = e.aut
                lo, hi = int(a.indptr[state[k]]), int(a.indptr[state[k] + 1])
                le = e.local[self.events[i].name]
                nxt = [int(d) for ev, d in zip(a.ev[lo:hi].tolist(), a.dst[lo:hi].tolist(),
                                              strict=True) if ev == le]
                if not nxt:
                    break
                options.append([(k, d) for d in nxt])
            else:
                yield from ((i, t) for t in _combine(state, options))

    def nodes(self, u: Any) -> int:
        return self.m.nodes(u)


def _combine(state: tuple[int, ...], options: list[list[tuple[int, int]]]
             ) -> Iterator[tuple[int, ...]]:
    if not options:
        yield state
        return
    head, rest = options[0], options[1:]
    for k, d in head:
        s = list(state)
        s[k] = d
        yield from _combine(tuple(s), rest)
