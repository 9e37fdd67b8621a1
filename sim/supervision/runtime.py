"""Runtime automata: the declared automaton (specs/G.yaml, specs/Gc.yaml) executed, and
every event log replayed on it (runtime verification).

Each control step the runtime looks at the transitions leaving its current state and
fires at most one event whose guard (:mod:`sim.guards`) holds, by a documented priority:
uncontrollable events first (a new detection must not wait), then controllable ones,
each group in the order the spec declares its events.  A supervisor may restrict the
controllable events to its control pattern.  The behaviour that runs is the current
state's label (``S4`` → holding-distance), so the switching *is* the spec.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any, ClassVar

from des_auv import Automaton, DesError

from .guards import GUARDS, Guard, GuardContext

__all__ = ["RuntimeAutomaton", "CompiledRuntime", "LogEntry", "RuntimeVerificationError",
           "replay", "missing_guards"]


class RuntimeVerificationError(DesError):
    """A simulated step that the declared automaton does not allow."""


@dataclass(frozen=True)
class LogEntry:
    time: float
    source: str
    event: str
    target: str


def missing_guards(aut: Automaton, guards: dict[str, tuple[Guard, str]] = GUARDS
                   ) -> tuple[set[str], set[str]]:
    """(events of the spec without a guard, guards that name no event of the spec)."""
    return set(aut.events) - set(guards), set(guards) - set(aut.events)


@dataclass
class RuntimeAutomaton:
    aut: Automaton
    guards: dict[str, tuple[Guard, str]] = field(default_factory=lambda: dict(GUARDS))
    state: int = -1
    log: list[LogEntry] = field(default_factory=list)

    def __post_init__(self) -> None:
        missing, _ = missing_guards(self.aut, self.guards)
        if missing:
            raise DesError(f"{self.aut.name}: no guard for the events {sorted(missing)}")
        if self.state < 0:
            self.state = self.aut.initial_index
        order = sorted(range(self.aut.n_events),
                       key=lambda e: (bool(self.aut.controllable_mask[e]), e))
        self._rank = {e: i for i, e in enumerate(order)}
        self._names: dict[int, str] = {}

    @property
    def state_name(self) -> str:
        # a closed loop's names are built on demand: asked every step, kept once built
        name = self._names.get(self.state)
        if name is None:
            name = self._names[self.state] = self.aut.states[self.state]
        return name

    @property
    def label(self) -> str:
        return self.aut.state_labels[self.state] or self.state_name

    def step(self, time: float, ctx: GuardContext, allowed: Iterable[str] | None = None
             ) -> str | None:
        """Fire at most one enabled event whose guard holds; return its id (or None)."""
        allow = None if allowed is None else set(allowed)
        options = sorted(self.aut.successors(self.state), key=lambda ed: self._rank[ed[0]])
        for e, dst in options:
            name = self.aut.events[e]
            if allow is not None and self.aut.controllable_mask[e] and name not in allow:
                continue
            if self.guards[name][0](ctx):
                self.log.append(LogEntry(time, self.state_name, name, self.aut.states[dst]))
                self.state = dst
                return name
        return None


@dataclass
class CompiledRuntime(RuntimeAutomaton):
    """The same runtime, stepping through the generated C code (des_auv.codegen) instead
    of the Python tables: the events tried in the same order, each enabled one asked of
    the code (P_enabled), the one whose guard holds taken by P_step; the state is the
    code's own (its index is the closed loop's, so the rest of the driver reads it as
    before).  Built once per closed loop and process (a shared library in the cache)."""

    plant: Automaton | None = None  # with supervisor: the code des-auv codegen writes
    supervisor: Any = None
    _loaded: ClassVar[dict[int, Any]] = {}

    def __post_init__(self) -> None:
        super().__post_init__()
        from des_auv.codegen import Compiled, build, generate_c

        key = id(self.aut)
        if key not in CompiledRuntime._loaded:
            if self.plant is not None and self.supervisor is not None:
                gen = generate_c(self.plant, self.supervisor, prefix="desauv_loop")
            else:
                gen = generate_c(self.aut, None, prefix="desauv_loop")
            if gen.states != self.aut.n_states or gen.transitions != self.aut.n_transitions:
                raise RuntimeVerificationError(f"{self.aut.name}: the generated code has "
                                               f"{gen.states} states, the loop "
                                               f"{self.aut.n_states}")
            CompiledRuntime._loaded[key] = (self.aut, Compiled(build(gen), gen.prefix))
        self.code = CompiledRuntime._loaded[key][1]
        self._c_state = self.code.new_state()
        self._c_state.q = self.state
        self._order = sorted(range(self.aut.n_events), key=self._rank.__getitem__)

    @property
    def state_name(self) -> str:
        return str(self.code.state_name(self._c_state))

    def step(self, time: float, ctx: GuardContext, allowed: Iterable[str] | None = None
             ) -> str | None:
        allow = None if allowed is None else set(allowed)
        code, s = self.code, self._c_state
        for e in self._order:
            if not code.enabled(s, e):
                continue
            name = self.aut.events[e]
            if allow is not None and self.aut.controllable_mask[e] and name not in allow:
                continue
            if self.guards[name][0](ctx):
                source = code.state_name(s)
                if code.step(s, e) != 0:
                    raise RuntimeVerificationError(f"t = {time:.1f} s: the generated code "
                                                   f"refused {name} it had enabled")
                self.state = int(s.q)
                self.log.append(LogEntry(time, source, name, code.state_name(s)))
                return name
        return None


def replay(aut: Automaton, log: Iterable[LogEntry]) -> int:
    """Replay a log on the declared automaton from its initial state; the final state.

    Raises :class:`RuntimeVerificationError` naming the time, state and event of the
    first step the automaton does not allow.
    """
    q = aut.initial_index
    for entry in log:
        if aut.states[q] != entry.source:
            raise RuntimeVerificationError(
                f"t = {entry.time:.1f} s: the log says {entry.source}, the automaton is in "
                f"{aut.states[q]}")
        try:
            e = aut.event_index(entry.event)
        except KeyError:
            raise RuntimeVerificationError(f"t = {entry.time:.1f} s: event {entry.event!r} is "
                                           f"not an event of {aut.name}") from None
        nxt = aut.step(q, e)
        if nxt is None or aut.states[nxt] != entry.target:
            raise RuntimeVerificationError(
                f"t = {entry.time:.1f} s: {aut.name} has no transition {entry.source} "
                f"--{entry.event}--> {entry.target}")
        q = nxt
    return q
