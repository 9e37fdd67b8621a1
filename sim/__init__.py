"""The compact closed-loop simulator of Xu & Feng (2009): vehicle, sonars, fuzzy
behaviours.  It depends on des_auv; des_auv never imports it.

Parts: the vehicle (:mod:`sim.vehicle`), the world and exact ray casting
(:mod:`sim.world`), the five sonars (:mod:`sim.sonar`), scenes as data
(:mod:`sim.scenario`), the fuzzy engine and the paper's six controllers (:mod:`sim.fuzzy`,
``specs/fuzzy/``), the behaviours (:mod:`sim.behaviours`) and the run loop with its
:class:`~sim.run.Trace` (:mod:`sim.run`, :mod:`sim.plotting`).
"""

from .fuzzy import Controller, FuzzySet, Variable, load_controller, load_controllers

__all__ = ["Controller", "FuzzySet", "Variable", "load_controller", "load_controllers"]
