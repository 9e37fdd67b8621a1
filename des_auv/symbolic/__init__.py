"""Symbolic verification and synthesis on BDDs: the product of many components is
encoded, never built (:mod:`.system`); nonblocking, controllability and supcon with
witness strings (:mod:`.verify`); variable orders (:mod:`.order`); the BDD manager
(:mod:`.bdd`: CUDD through ``dd``, or ``dd``'s pure-Python backend)."""

from .bdd import backend_names
from .system import SymbolicSystem
from .verify import (
    SymbolicSynthesis,
    SymbolicVerdict,
    symbolic_controllable,
    symbolic_nonblocking,
    symbolic_supcon,
)

__all__ = ["SymbolicSystem", "SymbolicVerdict", "SymbolicSynthesis", "symbolic_nonblocking",
           "symbolic_controllable", "symbolic_supcon", "backend_names"]
