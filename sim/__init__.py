"""The compact closed-loop simulator of Xu & Feng (2009).  It depends on des_auv;
des_auv never imports it.

Layers, each importing only the ones above it in this list (tests/test_architecture.py
checks the order):

* :mod:`sim.physics` — the vehicle, the world with exact ray casting, the five sonars,
  the scene value;
* :mod:`sim.control` — the fuzzy engine and the paper's controllers (``specs/fuzzy/``),
  the behaviours, and the run loop with its :class:`~sim.control.loop.Trace`;
* :mod:`sim.supervision` — guards (events from sensors), the runtime automata, the
  planner, the closed loop of G or of Gc under M;
* :mod:`sim.experiment` — scene files and the library, metrics and expectations, the
  suite, scene families and campaigns;
* :mod:`sim.output` — files and figures;
* :mod:`sim.cli` — the ``simulate``, ``scenarios`` and ``campaign`` commands.
"""

from .control.fuzzy import Controller, FuzzySet, Variable, load_controller, load_controllers

__all__ = ["Controller", "FuzzySet", "Variable", "load_controller", "load_controllers"]
