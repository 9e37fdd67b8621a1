"""Nonblocking, controllability and supcon on the BDD-encoded product (:mod:`.system`).

- Nonblocking: the reachable set R (chained images), the coreachable set of the marked
  states inside R (chained preimages); the blocking states are R minus it, and a witness
  string leads to one of them (a deadlock when there is one: it explains itself).
- Controllability of specifications E over plants P: a reachable state of P ‖ E is bad
  when the plants enable an uncontrollable event some specification using it refuses;
  the witness is a string to it and that event.
- supcon (Ramadge & Wonham 1987, symbolically after Vahidi, Fabian & Lennartson,
  "Efficient supervisory synthesis of large systems", Control Eng. Practice 14(10),
  2006): the greatest fixed point Z = ν Z. Good ∧ coreach_Z(marked) ∧ ¬ucreach(¬…) —
  from the good states remove, in turn, the states that cannot reach a marked state
  inside Z and the states from which an uncontrollable string leaves Z, until nothing
  changes; the supervisor is what is reachable inside Z.  Computed over the whole state
  space, the reachable part equals the explicit engine's (every state on a path from a
  reachable state is reachable); tests/test_symbolic.py compares the two on random
  component sets.

Every result is plain data (counts, strings, an explicit automaton when small): no BDD
outlives the call.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from ..automaton import Automaton
from ..errors import DesError
from .system import Reached, SymbolicSystem

__all__ = ["SymbolicVerdict", "SymbolicSynthesis", "symbolic_nonblocking",
           "symbolic_controllable", "symbolic_supcon", "EXPLICIT_LIMIT"]

EXPLICIT_LIMIT = 200_000  # states up to which a result is also made an explicit automaton


@dataclass
class SymbolicVerdict:
    """A verdict on a product, with its witness."""

    property: str
    holds: bool
    reachable: int
    components: int
    witness: list[str] | None = None  # a string to the offending state
    state: list[str] | None = None  # that state, per component
    event: str | None = None  # controllability: the refused uncontrollable event
    blocking: int | None = 0  # how many reachable states block (None: not counted)
    deadlocks: int = 0  # how many of them enable no event
    rounds: int = 0
    bdd_nodes: int = 0  # nodes of the reachable set's BDD
    seconds: float = 0.0
    backend: str = ""
    order: str = ""
    notes: list[str] = field(default_factory=list)

    def __bool__(self) -> bool:
        return self.holds

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"property": self.property, "holds": self.holds,
                               "engine": "symbolic", "components": self.components,
                               "reachable_states": self.reachable,
                               "witness": self.witness, "state": self.state}
        if self.property == "nonblocking":
            out["blocking_states"] = self.blocking
            out["deadlock_states"] = self.deadlocks
        if self.event is not None:
            out["event"] = self.event
        out.update({"rounds": self.rounds, "bdd_nodes": self.bdd_nodes,
                    "seconds": round(self.seconds, 3), "backend": self.backend,
                    "order": self.order, "notes": self.notes})
        return out


@dataclass
class SymbolicSynthesis:
    """supcon of plants and specifications, symbolically."""

    empty: bool
    states: int  # reachable states of the supervisor
    transitions: int | None
    product_reachable: int  # reachable states of plants ‖ specifications
    iterations: int
    supervisor: Automaton | None  # explicit, when it has at most ``limit`` states
    seconds: float
    backend: str
    order: str
    bdd_nodes: int
    notes: list[str] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        return {"engine": "symbolic", "empty": self.empty, "states": self.states,
                "transitions": self.transitions,
                "product_reachable_states": self.product_reachable,
                "iterations": self.iterations, "bdd_nodes": self.bdd_nodes,
                "seconds": round(self.seconds, 3), "backend": self.backend,
                "order": self.order, "notes": self.notes}


def _system(plants: Sequence[Automaton], specs: Sequence[Automaton], order: Any,
            backend: str | None, notes: list[str] | None = None) -> SymbolicSystem:
    """The encoded product; a specification's events take the plants' attributes
    (controllability is the plants', as in the explicit engine), said in ``notes``."""
    if specs:
        attrs = {e.name: e for p in plants for e in p.event_objects}
        aligned = []
        for s in specs:
            differ = [e.name for e in s.event_objects
                      if e.name in attrs and not attrs[e.name].same_attributes(e)]
            if differ and notes is not None:
                notes.append(f"{s.name}: the attributes of {', '.join(differ[:5])}"
                             f"{' …' if len(differ) > 5 else ''} are the plants'")
            aligned.append(s.with_changes(events=[attrs.get(e.name, e)
                                                  for e in s.event_objects])
                           if differ else s)
        specs = aligned
    return SymbolicSystem(plants, specs, order=order, backend=backend)


def _reach(sy: SymbolicSystem, v: SymbolicVerdict) -> Reached | None:
    """The reachable set, its count and size in ``v``; None for an empty product."""
    if sy.empty:
        v.notes.append("a component has no initial state: the product is empty")
        return None
    reached = sy.reach()
    v.reachable = sy.count(reached.states)
    v.rounds = reached.rounds
    v.bdd_nodes = sy.nodes(reached.states)
    return reached


def symbolic_nonblocking(automata: Sequence[Automaton], *, order: Any = "force",
                         backend: str | None = None, count_blocking: bool = False
                         ) -> SymbolicVerdict:
    """Is G1 ‖ … ‖ Gn nonblocking?  With a string to a blocking state when it is not —
    to an unmarked deadlock when there is one (found without the backward fixed point;
    ``count_blocking`` computes it anyway, to count the blocking states)."""
    t0 = time.perf_counter()
    sy = _system(automata, (), order, backend)
    m = sy.m
    v = SymbolicVerdict("nonblocking", True, 0, len(automata), backend=m.backend,
                        order=sy.order_name)
    reached = _reach(sy, v)
    if reached is None:
        v.seconds = time.perf_counter() - t0
        return v
    r = reached.states
    dead = sy.deadlocks(r & ~sy.marked)  # unmarked deadlocks: blocking at once
    v.deadlocks = sy.count(dead)
    if dead != m.false and not count_blocking:
        # a reachable unmarked deadlock settles the verdict: no backward fixed point
        v.holds = False
        v.blocking = None
        v.notes.append("blocking: a reachable deadlock; the blocking states were not "
                       "counted (count_blocking=True, or --count-blocking, counts them)")
        events, end = sy.witness(reached, dead)
        v.witness, v.state = events, list(sy.names_of(end))
    else:
        co = sy.backward(sy.marked & r, r)
        blocking = r & ~co
        if blocking != m.false:
            v.holds = False
            v.blocking = sy.count(blocking)
            events, end = sy.witness(reached, dead if dead != m.false else blocking)
            v.witness, v.state = events, list(sy.names_of(end))
    v.seconds = time.perf_counter() - t0
    return v


def symbolic_controllable(plants: Sequence[Automaton], specs: Sequence[Automaton], *,
                          order: Any = "force", backend: str | None = None
                          ) -> SymbolicVerdict:
    """Are the specifications controllable with respect to the plants?"""
    if not specs:
        raise DesError("controllability needs at least one specification")
    t0 = time.perf_counter()
    notes: list[str] = []
    sy = _system(plants, specs, order, backend, notes)
    m = sy.m
    v = SymbolicVerdict("controllable", True, 0, len(plants) + len(specs),
                        backend=m.backend, order=sy.order_name, notes=notes)
    reached = _reach(sy, v)
    if reached is None:
        v.seconds = time.perf_counter() - t0
        return v
    r = reached.states
    for i, ev in enumerate(sy.events):
        if ev.controllable or not any(k >= sy.n_plants for k in sy.users[i]):
            continue
        bad = r & sy.enabled_plant[i] & ~sy.enabled_spec[i]
        if bad != m.false:
            v.holds = False
            events, end = sy.witness(reached, bad)
            v.witness, v.state, v.event = events, list(sy.names_of(end)), ev.name
            break
    v.seconds = time.perf_counter() - t0
    return v


def symbolic_supcon(plants: Sequence[Automaton], specs: Sequence[Automaton], *,
                    order: Any = "force", backend: str | None = None,
                    limit: int = EXPLICIT_LIMIT, name: str = "supcon") -> SymbolicSynthesis:
    """The supremal controllable nonblocking supervisor of ``specs`` over ``plants``."""
    t0 = time.perf_counter()
    spec_events = {e for s in specs for e in s.events}
    plant_events = {e for p in plants for e in p.events}
    extra = sorted(spec_events - plant_events)
    if extra:
        raise DesError("the specifications use events no plant has: " + ", ".join(extra))
    notes: list[str] = []
    sy = _system(plants, specs, order, backend, notes)
    m = sy.m
    if sy.empty:
        return SymbolicSynthesis(True, 0, 0, 0, 0, None, time.perf_counter() - t0,
                                 m.backend, sy.order_name, 0,
                                 [*notes, "a component has no initial state"])
    bad = m.false
    uncontrollable = [i for i, ev in enumerate(sy.events) if not ev.controllable]
    for i in uncontrollable:
        if any(k >= sy.n_plants for k in sy.users[i]):
            bad |= sy.enabled_plant[i] & ~sy.enabled_spec[i]
    z = sy.valid & ~bad
    iterations = 0
    while True:
        iterations += 1
        co = sy.backward(sy.marked & z, z)
        # the states from which an uncontrollable string leaves co
        lost = sy.backward(sy.valid & ~co, sy.valid, uncontrollable)
        nz = co & ~lost
        if nz == z:
            break
        z = nz
    product = sy.reach()
    n_product = sy.count(product.states)
    if (sy.initial & z) == m.false:
        return SymbolicSynthesis(True, 0, 0, n_product, iterations, None,
                                 time.perf_counter() - t0, m.backend, sy.order_name, 0, notes)
    sup = sy.reach(within=z).states
    n = sy.count(sup)
    automaton = _explicit(sy, sup, name) if n <= limit else None
    if automaton is None:
        notes.append(f"the supervisor has {n:,} states: more than {limit:,}, kept symbolic "
                     "(counts only)")
    return SymbolicSynthesis(False, n, automaton.n_transitions if automaton else None,
                             n_product, iterations, automaton, time.perf_counter() - t0,
                             m.backend, sy.order_name, sy.nodes(sup), notes)


def _explicit(sy: SymbolicSystem, states: Any, name: str) -> Automaton:
    """The automaton on the given (reachable, closed-loop) states: transitions between
    them, states named like the explicit engine's ``a.b.c``."""
    inside = set(sy.states_of(states, EXPLICIT_LIMIT + 1))
    start = sy.pick(sy.initial)
    order = [start]
    index = {start: 0}
    triples: list[tuple[str, str, str]] = []
    label = [".".join(sy.names_of(start))]
    i = 0
    while i < len(order):
        s = order[i]
        for ev, t in sy.successors(s):
            if t not in inside:
                continue
            if t not in index:
                index[t] = len(order)
                order.append(t)
                label.append(".".join(sy.names_of(t)))
            triples.append((label[i], sy.events[ev].name, label[index[t]]))
        i += 1
    marked = [label[j] for j, s in enumerate(order)
              if all(sy.automata[k].marked_mask[q] for k, q in enumerate(s))]
    return Automaton(label, sy.events, triples, label[0], marked, name=name)
