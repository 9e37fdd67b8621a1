"""The same controller built with scikit-fuzzy's control API: the test oracle."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from sim.control.fuzzy import Controller


def to_skfuzzy(c: Controller) -> Any:
    fuzz = pytest.importorskip("skfuzzy", reason="scikit-fuzzy oracle: pip install "
                               "scikit-fuzzy")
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


def skfuzzy_primitives_eval(c: Controller, x: np.ndarray, refine: int = 50) -> np.ndarray:
    """The same inference from scikit-fuzzy's primitives, for a batch: memberships by
    ``interp_membership`` on the declared input grids, min/max, and ``defuzz(...,
    'centroid')`` on the output universe refined ``refine`` times (so the kinks the
    declared grid misses cost below 10⁻⁶).

    scikit-fuzzy's centroid walks the samples in a Python loop; a sample collinear with
    its neighbours adds nothing to the area or moment of the piecewise-linear function
    it integrates, so only the others are handed to it (same value, 100× faster)."""
    fuzz = pytest.importorskip("skfuzzy", reason="scikit-fuzzy oracle: pip install "
                               "scikit-fuzzy")

    def mf(universe: np.ndarray, pts: tuple[float, ...]) -> np.ndarray:
        return fuzz.trimf(universe, list(pts)) if len(pts) == 3 else \
            fuzz.trapmf(universe, list(pts))

    mus = []
    for j, v in enumerate(c.inputs):
        xs = np.clip(x[:, j], v.lo, v.hi)
        mus.append(np.column_stack([fuzz.interp_membership(v.grid, mf(v.grid, s.points), xs)
                                    for s in v.sets]))
    out = c.output
    fine = np.linspace(out.lo, out.hi, (len(out.grid) - 1) * refine + 1)
    shapes = np.array([mf(fine, s.points) for s in out.sets])  # (S, m)
    strength = np.zeros((len(x), len(out.sets)))
    for r in c.rules:
        w = np.ones(len(x))
        for j, k in enumerate(r.antecedent):
            if k >= 0:
                w = np.fmin(w, mus[j][:, k])
        strength[:, r.consequent] = np.fmax(strength[:, r.consequent], w)
    res = np.empty(len(x))
    for n in range(len(x)):
        agg = np.fmin(strength[n][:, None], shapes).max(axis=0)
        if agg.sum() <= 0:
            res[n] = c.default
            continue
        bend = np.abs(agg[:-2] - 2.0 * agg[1:-1] + agg[2:]) > 1e-12
        keep = np.concatenate([[True], bend, [True]])
        res[n] = fuzz.defuzz(fine[keep], agg[keep], "centroid")
    return res
