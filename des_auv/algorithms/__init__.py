"""Pure functions on the integer form of :class:`~des_auv.Automaton`, one module per family."""

from .cycles import (
    Cycle,
    CycleEnumeration,
    Livelock,
    LivelockReport,
    elementary_cycles,
    livelocks,
    nontrivial_sccs,
    strongly_connected_components,
)
from .reach import (
    Witness,
    accessible,
    blocking_states,
    coaccessible,
    coreachable_mask,
    deadlock_states,
    is_trim,
    reachable_mask,
    shortest_paths,
    subautomaton,
    trim,
)

__all__ = [
    "Cycle",
    "CycleEnumeration",
    "Livelock",
    "LivelockReport",
    "Witness",
    "accessible",
    "blocking_states",
    "coaccessible",
    "coreachable_mask",
    "deadlock_states",
    "elementary_cycles",
    "is_trim",
    "livelocks",
    "nontrivial_sccs",
    "reachable_mask",
    "shortest_paths",
    "strongly_connected_components",
    "subautomaton",
    "trim",
]
