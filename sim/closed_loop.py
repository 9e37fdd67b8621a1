"""The simulator driven by a declared automaton: the behaviour of each control step is
the runtime automaton's current state (specs/G.yaml executed), and the event log is
replayed on the spec afterwards (runtime verification).  The supervised loop — Gc under
M with its history detector, emergency reverse and path planning — builds on this
(issue 6)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from des_auv import Automaton, load

from .behaviours import BEHAVIOURS
from .guards import GuardContext, GuardParams
from .run import Trace, simulate
from .runtime import LogEntry, RuntimeAutomaton, replay
from .scenario import Scenario

__all__ = ["AutomatonRun", "run_automaton", "SPEC_G"]

SPEC_G = Path(__file__).resolve().parent.parent / "specs" / "G.yaml"


@dataclass
class AutomatonRun:
    trace: Trace
    states: list[str]  # the automaton's state at each control step
    log: list[LogEntry]

    def event_string(self) -> list[str]:
        return [e.event for e in self.log]


def run_automaton(scenario: Scenario, duration: float, aut: Automaton | None = None, *,
                  seed: int = 0, guards: GuardParams | None = None) -> AutomatonRun:
    """Run ``aut`` (default G) on the scenario; every logged event is replayed on it."""
    g = aut if aut is not None else load(SPEC_G)
    rt = RuntimeAutomaton(g)
    gp = guards or GuardParams()
    states: list[str] = []

    def select(t: float, ranges: np.ndarray) -> str:
        rt.step(t, GuardContext(ranges, gp))
        states.append(rt.state_name)
        name = rt.label
        if name not in BEHAVIOURS:
            raise KeyError(f"state {rt.state_name} ({name}) has no behaviour in this loop")
        return name

    trace = simulate(scenario, select, duration, seed=seed)
    replay(g, rt.log)  # runtime verification: every step the spec allows
    trace.meta["events"] = [e.event for e in rt.log]
    return AutomatonRun(trace, states, rt.log)
