"""des-auv: a formal discrete-event-systems toolkit for the behaviour-switching logic of
an under-actuated AUV (Xu & Feng, OCEANS 2009).

Quick tour:

>>> import des_auv
>>> G = des_auv.load_packaged("G")  # the paper's G, packaged (or a path: load("specs/G.yaml"))
>>> report = des_auv.check(G)
>>> report.ok                       # G has the livelock (Σ12 Σ24 Σ41)^ω
False
>>> des_auv.trim(G)
<Automaton 'G': 8 states, 19 events, 19 transitions>
"""

from __future__ import annotations

from .algorithms.compose import component_states, parallel, product, selfloop
from .algorithms.control import (
    controllability,
    is_controllable,
    is_nonblocking,
    supcon,
    synthesize,
)
from .algorithms.cycles import (
    condensation,
    elementary_cycles,
    livelocks,
    simple_cycles,
    strongly_connected_components,
)
from .algorithms.diagnosis import diagnosability, is_diagnosable
from .algorithms.language import determinize, language_equal, language_included, minimize, project
from .algorithms.modular import modular_nonblocking
from .algorithms.observation import (
    is_normal,
    is_observable,
    normality,
    observability,
    observer,
    supcon_normal,
    supnorm,
)
from .algorithms.omega import supcon_complete, supcon_live, synthesize_complete, synthesize_live
from .algorithms.reach import (
    accessible,
    blocking_states,
    coaccessible,
    deadlock_states,
    is_trim,
    trim,
)
from .algorithms.reduction import reduce, reduce_supervisor, reduction_report
from .automaton import Automaton, Event, NondeterminismError, Progress, State
from .check import CheckReport, check
from .errors import (
    DesError,
    InformationLostWarning,
    PackagedFallbackWarning,
    SpecError,
    UsageError,
    ValidationError,
)
from .io import load, load_components, load_packaged, save
from .supervisor import SupervisorSpec, closed_loop, load_supervisor
from .verify import VerifyReport, verify
from .version import __version__

__all__ = [
    "diagnosability",
    "is_diagnosable",
    "modular_nonblocking",
    "is_normal",
    "is_observable",
    "normality",
    "observability",
    "observer",
    "supcon_normal",
    "supnorm",
    "supcon_complete",
    "supcon_live",
    "synthesize_complete",
    "synthesize_live",
    "reduce",
    "reduction_report",
    "reduce_supervisor",
    "Automaton",
    "CheckReport",
    "NondeterminismError",
    "condensation",
    "determinize",
    "load_components",
    "load_packaged",
    "simple_cycles",
    "DesError",
    "Event",
    "Progress",
    "SpecError",
    "State",
    "SupervisorSpec",
    "VerifyReport",
    "UsageError",
    "ValidationError",
    "InformationLostWarning",
    "PackagedFallbackWarning",
    "__version__",
    "accessible",
    "blocking_states",
    "check",
    "closed_loop",
    "coaccessible",
    "component_states",
    "controllability",
    "deadlock_states",
    "elementary_cycles",
    "is_controllable",
    "is_nonblocking",
    "is_trim",
    "language_equal",
    "language_included",
    "livelocks",
    "load",
    "load_supervisor",
    "minimize",
    "parallel",
    "product",
    "project",
    "save",
    "selfloop",
    "strongly_connected_components",
    "supcon",
    "synthesize",
    "trim",
    "verify",
]
