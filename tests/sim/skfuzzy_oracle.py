"""The same controller built with scikit-fuzzy's control API: the test oracle."""

from __future__ import annotations

from typing import Any

import numpy as np

from sim.control.fuzzy import Controller


def to_skfuzzy(c: Controller) -> Any:
    import skfuzzy as fuzz
    from skfuzzy import control as ctrl

    def mf(universe: np.ndarray, pts: tuple[float, ...]) -> np.ndarray:
        return fuzz.trimf(universe, list(pts)) if len(pts) == 3 else \
            fuzz.trapmf(universe, list(pts))

    ants = []
    for v in c.inputs:
        a = ctrl.Antecedent(v.grid, v.name)
        for s in v.sets:
            a[s.name] = mf(v.grid, s.points)
        ants.append(a)
    out = ctrl.Consequent(c.output.grid, c.output.name, defuzzify_method="centroid")
    for s in c.output.sets:
        out[s.name] = mf(c.output.grid, s.points)
    rules = []
    for r in c.rules:
        terms = [ants[j][c.inputs[j].sets[k].name] for j, k in enumerate(r.antecedent)
                 if k >= 0]
        ante = terms[0]
        for t in terms[1:]:
            ante = ante & t
        rules.append(ctrl.Rule(ante, out[c.output.sets[r.consequent].name]))
    return ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules))


def skfuzzy_eval(sim: Any, c: Controller, x: np.ndarray) -> float:
    for v, val in zip(c.inputs, x, strict=True):
        sim.input[v.name] = float(np.clip(val, v.lo, v.hi))
    sim.compute()
    return float(sim.output[c.output.name])
