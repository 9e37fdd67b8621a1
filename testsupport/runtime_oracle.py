"""The due alarms as the Python runtime reads them (sim.supervision.closed_loop), derived
independently of the code generator: what the generated code's P_due is compared with
(tests/test_codegen.py, tools/codegen_replay.py)."""

from __future__ import annotations

import des_auv


def expected_due(loop: des_auv.Automaton, sup: des_auv.SupervisorSpec | None,
                 q: int) -> list[int]:
    """A detector is in alarm when its part of the state name is NAME!; its feedback
    events enabled there are raised in the runtime's order (uncontrollable first, then by
    index)."""
    if sup is None:
        return []
    parts = loop.states[q].split(".")
    names = loop.meta["components"]
    alarmed = {n for i, n in enumerate(names) if n in sup.detectors and parts[i] == f"{n}!"}
    rank = sorted(range(loop.n_events), key=lambda e: (bool(loop.controllable_mask[e]), e))
    here = {e for e, _ in loop.successors(q)}
    return [e for e in rank if e in here and loop.events[e] in sup.feedback
            and sup.feedback[loop.events[e]].kind == "detector"
            and sup.feedback[loop.events[e]].source in alarmed]
