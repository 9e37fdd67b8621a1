"""Mamdani fuzzy inference, batched with numpy; controllers are data (specs/fuzzy/*.yaml).

Mamdani & Assilian, "An experiment in linguistic synthesis with a fuzzy logic
controller", Int. J. Man-Machine Studies 7(1), 1975: AND and implication by min,
aggregation by max, defuzzification by the centroid.  Crisp inputs are clipped to their
universe, as scikit-fuzzy's interpolation does.

**The centroid is exact.**  The aggregate — the maximum of the output sets, each clipped
at its rule strength — is piecewise linear, with its kinks at the sets' corners, where
an edge meets a clip level (its own set's, or another's), and where two edges cross.
All of these are computed (the corners and edge crossings once, the clip crossings per
input), the aggregate is evaluated there, and area and moment are integrated exactly
between them.  Sampling the aggregate on a grid instead (even with each set's own clip
crossings added, as scikit-fuzzy does) misses the kinks where one set's clipped top
meets another's edge: on the declared 0.05 grids that is an error of up to 2·10⁻³;
``tests/sim/test_fuzzy.py`` compares with scikit-fuzzy on a 50× finer universe, where
it is below 10⁻⁶.

**Scaling is data**: a controller's ``scaling`` gives the physical unit of each input
per universe unit and of the output (``output: 10.0`` degrees per unit), and an output
``offset`` — a number, or the name of a set, meaning that set's centroid (``offset:
ZE``: what the controller says when only ZE is concluded is zero, so "no danger" is "no
correction").  :meth:`Controller.corrected` subtracts the offset (what a cascade passes
on); :meth:`Controller.physical` also scales.

A batch of n input vectors costs a few (n × sets) and (n × kinks × sets) array
operations, whatever the number of rules.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from des_auv.io.located import Checker, LocatedMap, load_located, read_text
from des_auv.limits import MAX_YAML_BYTES
from des_auv.resources import specs_dir

__all__ = ["FuzzySet", "Variable", "Rule", "Controller", "load_controller",
           "load_controllers", "FUZZY_DIR"]

FUZZY_DIR = specs_dir() / "fuzzy"
Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class FuzzySet:
    """A triangular (a, b, c) or trapezoidal (a, b, c, d) membership function; a == b or
    c == d makes a shoulder."""

    name: str
    points: tuple[float, ...]

    def __post_init__(self) -> None:
        p = self.points
        if len(p) not in (3, 4) or any(p[i] > p[i + 1] for i in range(len(p) - 1)):
            raise ValueError(f"set {self.name}: points must be 3 (triangle) or 4 "
                             f"(trapezoid) non-decreasing numbers, not {list(p)}")

    def membership(self, x: Array) -> Array:
        p = self.points
        a, b = p[0], p[1]
        c, d = (p[1], p[2]) if len(p) == 3 else (p[2], p[3])
        x = np.asarray(x, dtype=float)
        rise = np.ones_like(x) if b == a else (x - a) / (b - a)
        fall = np.ones_like(x) if d == c else (d - x) / (d - c)
        mu = np.minimum(rise, fall)
        mu = np.where((x >= b) & (x <= c), 1.0, mu)
        return np.clip(mu, 0.0, 1.0)


@dataclass(frozen=True)
class Variable:
    name: str
    lo: float
    hi: float
    step: float
    sets: tuple[FuzzySet, ...]

    @property
    def grid(self) -> Array:
        n = int(round((self.hi - self.lo) / self.step)) + 1
        return np.linspace(self.lo, self.hi, n)

    def index(self, set_name: str) -> int:
        for i, s in enumerate(self.sets):
            if s.name == set_name:
                return i
        raise KeyError(set_name)


@dataclass(frozen=True)
class Rule:
    antecedent: tuple[int, ...]  # per input, the index of its set (-1: not used)
    consequent: int  # index of the output set


def _pieces(points: tuple[float, ...]) -> list[tuple[float, float, float, float]]:
    """The sloped pieces (x0, x1, slope, intercept) of a triangle or trapezoid."""
    a, b = points[0], points[1]
    c, d = (points[1], points[2]) if len(points) == 3 else (points[2], points[3])
    out = []
    if b > a:
        out.append((a, b, 1.0 / (b - a), -a / (b - a)))
    if d > c:
        out.append((c, d, -1.0 / (d - c), d / (d - c)))
    return out


def _trapezoid_moments(x: Array, y: Array) -> tuple[Array, Array]:
    """Area and first moment of the piecewise-linear function through (x, y), exactly
    (per segment: area dx·(y1+y2)/2, moment dx·(y1+y2)·x1/2 + dx²·(y1+2·y2)/6), along
    the last axis."""
    dx = np.diff(x, axis=-1)
    y1, y2 = y[..., :-1], y[..., 1:]
    area = (0.5 * dx * (y1 + y2)).sum(axis=-1)
    moment = (0.5 * dx * (y1 + y2) * x[..., :-1] + dx * dx * (y1 + 2.0 * y2) / 6.0).sum(axis=-1)
    return area, moment


class Controller:
    """A Mamdani controller: inputs, one output, rules; call it on crisp inputs."""

    def __init__(self, name: str, inputs: Sequence[Variable], output: Variable,
                 rules: Sequence[Rule], default: float = 0.0, description: str = "",
                 notes: Mapping[str, Any] | None = None) -> None:
        self.name = name
        self.inputs = tuple(inputs)
        self.output = output
        self.rules = tuple(rules)
        self.default = default
        self.description = description
        self.notes = dict(notes or {})
        self._kinks_setup()
        self._ante = np.array([r.antecedent for r in rules], dtype=np.int64)  # (R, k)
        self._cons = np.array([r.consequent for r in rules], dtype=np.int64)  # (R,)
        # Which rules conclude which output set, for the max per set as one product.
        self._onehot = np.zeros((len(rules), len(output.sets)))
        self._onehot[np.arange(len(rules)), self._cons] = 1.0
        # Input memberships tabulated on each input's grid: every set's corners lie on the
        # grid, so linear interpolation in the table is exact.
        self._tables = [np.stack([s.membership(v.grid) for s in v.sets]) for v in inputs]
        self._points = {v.name: [s.points for s in v.sets] for v in inputs}
        self._rules_py = [(r.antecedent, r.consequent) for r in rules]
        self._by_first: dict[int, list[tuple[int, int]]] | None = None
        if len(inputs) == 2 and all(r.antecedent[0] >= 0 for r in rules):
            self._by_first = {k: [] for k in range(len(inputs[0].sets))}
            for r in rules:
                self._by_first[r.antecedent[0]].append((r.antecedent[1], r.consequent))
        offset = self.notes.get("offset", 0.0)
        self.offset = self.set_centroid(output.index(offset)) if isinstance(offset, str) \
            else float(offset)
        self.scale = float(self.notes.get("output", 1.0))

    def _kinks_setup(self) -> None:
        """What the exact centroid needs that does not depend on the inputs: the output
        sets' corners and the crossings of edges of different sets (each with the sets it
        involves), and every set's sloped pieces."""
        out = self.output
        lo, hi = out.lo, out.hi
        fixed: list[tuple[float, int, int]] = [(lo, -1, -1), (hi, -1, -1)]
        pieces = [_pieces(s.points) for s in out.sets]
        for i, s in enumerate(out.sets):
            fixed.extend((float(p), i, i) for p in s.points if lo <= p <= hi)
        for i in range(len(out.sets)):
            for j in range(i + 1, len(out.sets)):
                for (a0, a1, m1, q1) in pieces[i]:
                    for (b0, b1, m2, q2) in pieces[j]:
                        if m1 != m2:
                            x = (q2 - q1) / (m1 - m2)
                            if max(a0, b0) <= x <= min(a1, b1) and lo <= x <= hi:
                                fixed.append((x, i, j))
        self._fixed = fixed
        self._fixed_x = np.array(sorted({x for x, _, _ in fixed}))
        self._pieces = pieces
        flat = [(s, x0, x1, m, q) for s, ps in enumerate(pieces) for (x0, x1, m, q) in ps]
        self._pc = np.array([[x0, x1, m, q] for _, x0, x1, m, q in flat]).reshape(-1, 4)
        self._pts = [s.points for s in out.sets]
        self._abcd = [(p[0], p[1], p[1], p[2]) if len(p) == 3 else tuple(p) for p in self._pts]

    def corrected(self, y: float) -> float:
        """The output less its offset: zero when only the offset's set is concluded."""
        return y - self.offset

    def physical(self, y: float) -> float:
        """The output in physical units: (y − offset) · scale."""
        return (y - self.offset) * self.scale

    def _aggregate(self, x: Array, strength: Array) -> Array:
        """max_s min(w_s, μ_s(x)) for x of shape (..., P), strength (..., S)."""
        agg = np.zeros(x.shape)
        for s, pts in enumerate(self._pts):
            w = strength[..., s:s + 1]
            agg = np.maximum(agg, np.minimum(w, _membership(pts, x)))
        return agg

    def _centroid(self, strength: Array) -> Array:
        """The exact centroid of the clipped union, per row of ``strength`` (n, S)."""
        n = strength.shape[0]
        lo, hi = self.output.lo, self.output.hi
        # Per row: where each sloped piece meets each set's clip level.
        pc = self._pc  # (P, 4): x0, x1, slope, intercept
        w = strength[:, :, None]  # (n, S, 1)
        with np.errstate(divide="ignore", invalid="ignore"):
            xs = (w - pc[None, None, :, 3]) / pc[None, None, :, 2]  # (n, S, P)
        ok = (xs >= pc[None, None, :, 0]) & (xs <= pc[None, None, :, 1]) & (w > 0)
        xs = np.where(ok, xs, lo).reshape(n, -1)
        cand = np.sort(np.concatenate([np.broadcast_to(self._fixed_x, (n, self._fixed_x.size)),
                                       np.clip(xs, lo, hi)], axis=1), axis=1)
        agg = self._aggregate(cand, strength)
        area, moment = _trapezoid_moments(cand, agg)
        with np.errstate(invalid="ignore", divide="ignore"):
            out: Array = np.where(area > 0, moment / area, self.default)
        return out

    def _centroid_one(self, strength: list[float]) -> float:
        """The exact centroid for one input: the same kinks, over the live sets only."""
        live = [i for i, w in enumerate(strength) if w > 0]
        if not live:
            return self.default
        lo, hi = self.output.lo, self.output.hi
        ls = set(live)
        xs = [x for x, i, j in self._fixed if i < 0 or (i in ls and j in ls)]
        for i in live:
            for (x0, x1, m, q) in self._pieces[i]:
                for j in live:
                    x = (strength[j] - q) / m
                    if x0 <= x <= x1:
                        xs.append(x)
        # Plain Python: a few dozen points, where numpy's per-call cost would dominate.
        cand = sorted({min(max(x, lo), hi) for x in xs})
        corners = [(strength[i], *self._abcd[i]) for i in live]
        ys = []
        for x in cand:
            y = 0.0
            for w, a, b, c, d in corners:
                if (x <= a or x >= d) and not ((x == a and a == b) or (x == d and c == d)):
                    continue  # outside the support (a shoulder's edge is inside)
                m = 1.0 if b <= x <= c else (x - a) / (b - a) if x < b else (d - x) / (d - c)
                if m > w:
                    m = w
                if m > y:
                    y = m
            ys.append(y)
        area = moment = 0.0
        for k in range(len(cand) - 1):
            x1, dx = cand[k], cand[k + 1] - cand[k]
            y1, y2 = ys[k], ys[k + 1]
            area += 0.5 * dx * (y1 + y2)
            moment += 0.5 * dx * (y1 + y2) * x1 + dx * dx * (y1 + 2.0 * y2) / 6.0
        return moment / area if area > 0 else self.default

    def __repr__(self) -> str:
        return (f"<Controller {self.name}: {', '.join(v.name for v in self.inputs)} -> "
                f"{self.output.name}, {len(self.rules)} rules>")

    def memberships(self, x: Array) -> list[Array]:
        """Per input, the (n, sets) membership degrees of the clipped crisp values."""
        out = []
        for j, v in enumerate(self.inputs):
            tab = self._tables[j]
            t = (np.clip(x[:, j], v.lo, v.hi) - v.lo) / v.step
            i0 = np.minimum(t.astype(np.int64), tab.shape[1] - 2)
            f = (t - i0)[:, None]
            out.append(tab[:, i0].T * (1.0 - f) + tab[:, i0 + 1].T * f)
        return out

    def evaluate_one(self, x: Sequence[float]) -> float:
        """One crisp input vector: the same inference, with the small per-rule work in
        plain Python and only the aggregation and centroid on arrays (a control step's
        path, where numpy's per-call overhead would dominate)."""
        mus = []
        for v, xv in zip(self.inputs, x, strict=True):
            xv = min(max(float(xv), v.lo), v.hi)
            mus.append([_tri(p, xv) for p in self._points[v.name]])
        strength = [0.0] * len(self.output.sets)
        if self._by_first is not None:  # two inputs: only rules whose first set is live
            m0, m1 = mus
            for k0, mu0 in enumerate(m0):
                if mu0 <= 0.0:
                    continue
                for k1, cons in self._by_first[k0]:
                    w = m1[k1] if k1 >= 0 else 1.0
                    if mu0 < w:
                        w = mu0
                    if w > strength[cons]:
                        strength[cons] = w
        else:
            for ante, cons in self._rules_py:
                w = 1.0
                for j, k in enumerate(ante):
                    if k >= 0:
                        m = mus[j][k]
                        if m < w:
                            w = m
                if w > strength[cons]:
                    strength[cons] = w
        return self._centroid_one(strength)

    def evaluate(self, x: npt.ArrayLike) -> Array:
        """Outputs for a batch: ``x`` has shape (n, inputs) (or (inputs,) for one)."""
        arr = np.asarray(x, dtype=float)
        single = arr.ndim == 1
        if single:
            arr = arr[None, :]
        if arr.shape[1] != len(self.inputs):
            raise ValueError(f"{self.name} takes {len(self.inputs)} inputs, got "
                             f"{arr.shape[1]}")
        mus = self.memberships(arr)
        fire: Array | None = None
        for j, mu in enumerate(mus):
            col = self._ante[:, j]
            part = np.where(col >= 0, mu[:, np.maximum(col, 0)], 1.0)
            fire = part if fire is None else np.minimum(fire, part)
        assert fire is not None
        # Strength of each output set: the strongest rule concluding it (fire >= 0, so a
        # product with the one-hot map keeps exactly the rules of that set).
        strength = (fire[:, :, None] * self._onehot[None, :, :]).max(axis=1)  # (n, S)
        out = self._centroid(strength)
        return out[0] if single else out

    def set_centroid(self, i: int) -> float:
        """The output when only output set ``i`` is concluded, fully: its centroid."""
        strength = [0.0] * len(self.output.sets)
        strength[i] = 1.0
        return self._centroid_one(strength)

    def __call__(self, *x: float) -> float:
        return self.evaluate_one(x)

    def surface(self, n: int = 61) -> tuple[Array, Array, Array]:
        """The control surface of a two-input controller on an n × n grid."""
        if len(self.inputs) != 2:
            raise ValueError("a surface needs two inputs")
        a = np.linspace(self.inputs[0].lo, self.inputs[0].hi, n)
        b = np.linspace(self.inputs[1].lo, self.inputs[1].hi, n)
        A, B = np.meshgrid(a, b, indexing="ij")
        Z = self.evaluate(np.column_stack([A.ravel(), B.ravel()])).reshape(A.shape)
        return A, B, Z


def _membership(p: tuple[float, ...], x: Array) -> Array:
    """A triangle or trapezoid's membership on an array (FuzzySet.membership's core)."""
    a, b = p[0], p[1]
    c, d = (p[1], p[2]) if len(p) == 3 else (p[2], p[3])
    with np.errstate(divide="ignore", invalid="ignore"):
        rise = np.ones_like(x) if b == a else (x - a) / (b - a)
        fall = np.ones_like(x) if d == c else (d - x) / (d - c)
    mu = np.minimum(rise, fall)
    mu = np.where((x >= b) & (x <= c), 1.0, mu)
    return np.clip(mu, 0.0, 1.0)


def _tri(p: tuple[float, ...], x: float) -> float:
    """A triangle or trapezoid's membership at x (scalar twin of FuzzySet.membership)."""
    a, b = p[0], p[1]
    c, d = (p[1], p[2]) if len(p) == 3 else (p[2], p[3])
    if b <= x <= c:
        return 1.0
    if x < b:
        return 1.0 if a == b else max(0.0, (x - a) / (b - a))
    return 1.0 if d == c else max(0.0, (d - x) / (d - c))


# --------------------------------------------------------------------------- loading
_TOP = ("name", "description", "inputs", "output", "rules", "default", "scaling")
MAX_SETS = 64
MAX_GRID = 100_000  # points of a universe's grid


def _variable(ck: Checker, parent: LocatedMap, name: str) -> Variable:
    """A variable: ``{universe: [low, high, step], sets: {NAME: [a, b, c(, d)]}}``."""
    spec = ck.mapping(parent, name, f"variable {name}", ("universe", "sets"),
                      ("universe", "sets"))
    lo, hi, step = ck.numbers(spec, "universe", f"variable {name}: universe", 3)
    if not (lo < hi and step > 0):
        raise ck.fail(spec, f"variable {name}: universe must be [low, high, step] with "
                            f"low < high and step > 0", "universe")
    if (hi - lo) / step > MAX_GRID:
        raise ck.fail(spec, f"variable {name}: a step of {step:g} makes more than "
                            f"{MAX_GRID:,} grid points", "universe")
    sets_map = ck.mapping(spec, "sets", f"variable {name}: sets")
    if not sets_map or len(sets_map) > MAX_SETS:
        raise ck.fail(spec, f"variable {name}: between 1 and {MAX_SETS} sets", "sets")
    sets = []
    for sname in sets_map:
        pts = ck.numbers(sets_map, sname, f"set {sname} of {name}")
        try:
            sets.append(FuzzySet(sname, tuple(pts)))
        except ValueError as exc:
            raise ck.fail(sets_map, f"variable {name}: {exc}", sname) from None
    return Variable(name, lo, hi, step, tuple(sets))


def _set_index(ck: Checker, where: Any, key: str | int, var: Variable, s: Any) -> int:
    try:
        return var.index(str(s))
    except KeyError:
        raise ck.fail(where, f"rule uses unknown set {s!r} of {var.name} (sets: "
                             f"{', '.join(x.name for x in var.sets)})", key) from None


def _rules(ck: Checker, doc: LocatedMap, inputs: list[Variable], output: Variable
           ) -> list[Rule]:
    """Rules as a table (two inputs: rows × cols) or a list of {if: {…}, then: SET}."""
    names = [v.name for v in inputs]
    r = doc["rules"]
    rules: list[Rule] = []
    if isinstance(r, LocatedMap):
        t = ck.mapping(r, "table", "rules.table", ("rows", "cols", "values"),
                       ("rows", "cols", "values"))
        rname_, cname_ = ck.string(t, "rows", "rows"), ck.string(t, "cols", "cols")
        for key, nm in (("rows", rname_), ("cols", cname_)):
            if nm not in names:
                raise ck.fail(t, f"rules.table.{key} names {nm!r}, not an input", key)
        rows, cols = inputs[names.index(rname_)], inputs[names.index(cname_)]
        values = ck.mapping(t, "values", "rules.table.values")
        for rset, _ in values.items():
            outs = ck.names(values, rset, f"table row {rset}")
            if len(outs) != len(cols.sets):
                raise ck.fail(values, f"table row {rset} needs {len(cols.sets)} entries", rset)
            ri = _set_index(ck, values, rset, rows, rset)
            for cset, o in zip(cols.sets, outs, strict=True):
                ante = [-1] * len(inputs)
                ante[names.index(rows.name)] = ri
                ante[names.index(cols.name)] = cols.index(cset.name)
                rules.append(Rule(tuple(ante), _set_index(ck, values, rset, output, o)))
        return rules
    seq = ck.sequence(doc, "rules", "rules")
    for i in range(len(seq)):
        item = ck.mapping(seq, i, f"rule {i + 1}", ("if", "then"), ("if", "then"))
        cond = ck.mapping(item, "if", f"rule {i + 1}: if")
        ante = [-1] * len(inputs)
        for var, sname in cond.items():
            if var not in names:
                raise ck.fail(cond, f"rule {i + 1} uses {var!r}, not an input", var)
            ante[names.index(var)] = _set_index(ck, cond, var, inputs[names.index(var)], sname)
        rules.append(Rule(tuple(ante), _set_index(ck, item, "then", output,
                                                  ck.string(item, "then", "then"))))
    return rules


def _scaling(ck: Checker, doc: LocatedMap, output: Variable) -> dict[str, Any]:
    """``scaling``: physical units per universe unit of each input and of the output, and
    the output's ``offset`` (a number, or a set whose centroid it is)."""
    if "scaling" not in doc:
        return {}
    m = ck.mapping(doc, "scaling", "scaling")
    out: dict[str, Any] = {}
    for k in m:
        if k == "offset":
            v = m[k]
            if isinstance(v, str):
                if v not in [s.name for s in output.sets]:
                    raise ck.fail(m, f"scaling.offset names {v!r}, not a set of "
                                     f"{output.name}", k)
                out[k] = v
            else:
                out[k] = ck.number(m, k, "scaling.offset")
        else:
            out[k] = ck.number(m, k, f"scaling.{k}", lo=0, lo_open=True)
    return out


def load_controller(path: str | Path) -> Controller:
    """A controller from YAML: inputs, one output, and rules as a table (two inputs) or a
    list of ``{if: {input: set, …}, then: set}``; every error names FILE:LINE."""
    p = str(path)
    doc = load_located(read_text(path, MAX_YAML_BYTES), p, "a fuzzy controller", _TOP,
                       ("inputs", "output", "rules"))
    ck = Checker(p)
    ins = ck.mapping(doc, "inputs", "inputs")
    if not ins:
        raise ck.fail(ins.line, "a controller needs at least one input")
    inputs = [_variable(ck, ins, k) for k in ins]
    out_map = ck.mapping(doc, "output", "output")
    if len(out_map) != 1:
        raise ck.fail(out_map.line, "output must name exactly one variable")
    output = _variable(ck, out_map, next(iter(out_map)))
    rules = _rules(ck, doc, inputs, output)
    if not rules:
        raise ck.fail(doc, "a controller needs at least one rule", "rules")
    default = ck.number(doc, "default", "default") if "default" in doc else 0.0
    return Controller(ck.string(doc, "name", "name") if "name" in doc else Path(p).stem,
                      inputs, output, rules, default,
                      ck.string(doc, "description", "description") if "description" in doc
                      else "", _scaling(ck, doc, output))


def load_controllers(directory: str | Path | None = None) -> dict[str, Controller]:
    """The controllers of a folder (default: the packaged specs/fuzzy/), by name."""
    folder = Path(directory) if directory is not None else FUZZY_DIR
    return {c.name: c for c in (load_controller(f) for f in sorted(folder.glob("*.yaml")))}
