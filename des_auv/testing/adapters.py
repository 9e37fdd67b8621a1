"""Adapters for :func:`des_auv.testing.model_test`: an automaton run as an
implementation (the reference, or another automaton said to behave the same), and the C
code ``des-auv codegen`` writes, loaded and driven through exactly its C API.
"""

from __future__ import annotations

from typing import Any

from ..automaton import Automaton, require_deterministic
from ..codegen import Compiled, build, generate_c
from ..supervisor import SupervisorSpec

__all__ = ["AutomatonAdapter", "CompiledAdapter"]


class AutomatonAdapter:
    """A deterministic automaton as an implementation: fire follows δ, state() names the
    state and enabled() lists what δ defines there.  ``states=False``: no state() — for
    an automaton whose states are named otherwise, such as a minimised or reduced one
    compared by behaviour alone; ``enabled=False``: no enabled(), only what fire says."""

    def __init__(self, aut: Automaton, *, states: bool = True, enabled: bool = True
                 ) -> None:
        require_deterministic(aut, "run as an implementation")
        self.aut = aut
        self._delta = aut.delta_table().tolist()
        self._index = {e: i for i, e in enumerate(aut.events)}
        self.q = aut.initial_index
        # a method the adapter should not offer is hidden by a None attribute: the
        # driver compares only what is callable
        if not states:
            self.state = None  # type: ignore[assignment]
        if not enabled:
            self.enabled = None  # type: ignore[assignment]

    def reset(self) -> None:
        self.q = self.aut.initial_index

    def fire(self, event: str) -> bool:
        e = self._index.get(event)
        if e is None or self.q < 0:
            return False
        q2 = self._delta[self.q][e]
        if q2 < 0:
            return False
        self.q = q2
        return True

    def state(self) -> str:
        return self.aut.states[self.q]

    def enabled(self) -> set[str]:
        row = self._delta[self.q] if self.q >= 0 else []
        return {self.aut.events[e] for e in range(len(row)) if row[e] >= 0}


class CompiledAdapter:
    """The generated C code (``des-auv codegen``) as an implementation, through its API:
    ``P_init``, ``P_event_id``, ``P_step``, ``P_enabled``, ``P_state_name``.  With a C
    compiler: ``model_test(loop, CompiledAdapter.build(plant, supervisor))`` where
    ``loop = des_auv.codegen.loop_for(plant, supervisor)``, the closed loop the code is.
    """

    def __init__(self, code: Compiled) -> None:
        self.code = code
        self.s = code.new_state()
        self._ids = {name: i for i, name in enumerate(code.events) if name is not None}

    @classmethod
    def build(cls, plant: Automaton, supervisor: SupervisorSpec | Automaton | None = None,
              *, prefix: str = "desauv_test", **build_options: Any) -> CompiledAdapter:
        """Generate the code of ``plant`` (under ``supervisor``), compile it (cached) and
        load it."""
        gen = generate_c(plant, supervisor, prefix=prefix)
        return cls(Compiled(build(gen, **build_options), gen.prefix))

    def reset(self) -> None:
        self.s = self.code.new_state()

    def fire(self, event: str) -> bool:
        # the name goes through P_event_id, as a driver in C would look it up
        i = self.code.event_id(event)
        return i >= 0 and self.code.step(self.s, i) == 0

    def state(self) -> str:
        return self.code.state_name(self.s)

    def enabled(self) -> set[str]:
        return {name for name, i in self._ids.items() if self.code.enabled(self.s, i)}
