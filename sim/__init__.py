"""The compact closed-loop simulator of Xu & Feng (2009): vehicle, sonars, fuzzy
behaviours.  It depends on des_auv; des_auv never imports it.

Built so far: the fuzzy engine (:mod:`sim.fuzzy`) and the paper's six fuzzy
controllers as data (``specs/fuzzy/``).  The vehicle, the world, the sonars, the
behaviours and the run loop are issue 5's remaining parts.
"""

from .fuzzy import Controller, FuzzySet, Variable, load_controller, load_controllers

__all__ = ["Controller", "FuzzySet", "Variable", "load_controller", "load_controllers"]
