"""Extended finite automata (EFA) — bounded integer and boolean variables, guards and
updates — flattened exactly into plain automata.

Both Waters/Supremica modules (``VariableComponent``, ``GuardActionBlock``) and Eclipse
ESCET CIF (``disc`` variables, ``when``/``do``) describe the same thing: components
whose edges carry a *guard* (a predicate on the variables) and *updates* (new values of
variables), with events synchronising over components as in any composition.  The
semantics we flatten (the one both tools simulate):

* a transition on event e takes, in every component whose alphabet has e, one of its
  edges on e from its current location; the guards of the chosen edges must all hold,
  and their updates happen at once (a variable updated by two chosen edges is refused);
  a variable no chosen edge updates keeps its value;
* a variable ranges over its declared finite domain; an update that would leave it is
  not possible (the transition is disabled), as bounded types are enforced;
* a state is marked when every component is in a marked location and every variable's
  marking predicate holds (a variable with no marking predicate is marked everywhere);
  it is initial when every component is in an initial location and the variables
  satisfy their initial predicates.

Flattening into plain automata, exactly — the synchronous product of the result equals
the EFA's state space, with the same strings once split events are read back as their
event:

1. *Event splitting.*  Where the edges an event may take differ in their guards or
   updates, the event becomes one variant per combination of such edges (``put:1``,
   ``put:2`` …; :data:`Flattened.variants` says which edges each variant takes);
   elsewhere it keeps its name.
2. *Components* keep their locations; each edge is labelled by the variants that choose
   it.
3. *Variables* coupled by a guard conjunct or an update form a group; each group becomes
   one plant automaton whose states are the reachable valuations (``n=2``,
   ``x=1,y=0``), with a transition on every variant whose conjuncts on the group hold and
   whose updates stay in range.

Anything that cannot be flattened this way (unbounded or real variables, location
references in guards, nondeterministic updates …) is refused by the readers with the
file and line, never dropped.
"""

from __future__ import annotations

import itertools
import operator
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from ..automaton import Automaton, Event
from ..errors import SpecError
from ..limits import MAX_EFA_STATES

__all__ = ["Expr", "Const", "Var", "Unary", "Binary", "Variable", "EfaEdge",
           "EfaComponent", "EfaModel", "flatten", "MAX_VARIANTS"]

MAX_VARIANTS = 10_000  # variants one event may be split into


# --------------------------------------------------------------------------- expressions
class Expr:
    """An integer/boolean expression over variables (booleans are 0 and 1).

    ``eval`` takes one valuation; ``veval`` takes arrays (one entry per valuation) and
    returns the values and a mask of the valuations where it is defined (no division by
    zero).  Two expressions are equal when they say the same (their lines do not count:
    two components may make the same update)."""

    line: int | None = None

    def eval(self, env: Mapping[str, int]) -> int:
        raise NotImplementedError

    def veval(self, env: Mapping[str, npt.NDArray[np.int64]], n: int
              ) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.bool_]]:
        raise NotImplementedError

    def variables(self) -> set[str]:
        raise NotImplementedError

    def conjuncts(self) -> list[Expr]:
        return [self]


@dataclass
class Const(Expr):
    value: int
    line: int | None = field(default=None, compare=False)

    def eval(self, env: Mapping[str, int]) -> int:
        return self.value

    def veval(self, env: Mapping[str, npt.NDArray[np.int64]], n: int
              ) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.bool_]]:
        return np.full(n, self.value, dtype=np.int64), np.ones(n, dtype=bool)

    def variables(self) -> set[str]:
        return set()


@dataclass
class Var(Expr):
    name: str
    line: int | None = field(default=None, compare=False)

    def eval(self, env: Mapping[str, int]) -> int:
        return env[self.name]

    def veval(self, env: Mapping[str, npt.NDArray[np.int64]], n: int
              ) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.bool_]]:
        return env[self.name], np.ones(n, dtype=bool)

    def variables(self) -> set[str]:
        return {self.name}


def _div(a: int, b: int) -> int:
    if b == 0:
        raise ZeroDivisionError
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b >= 0) else -q  # truncation, as Java and CIF's div


def _mod(a: int, b: int) -> int:
    if b == 0:
        raise ZeroDivisionError
    return a - b * _div(a, b)


_BINARY: dict[str, Callable[[int, int], int]] = {
    "+": operator.add, "-": operator.sub, "*": operator.mul, "/": _div, "div": _div,
    "%": _mod, "mod": _mod,
    "==": lambda a, b: int(a == b), "!=": lambda a, b: int(a != b),
    "<": lambda a, b: int(a < b), "<=": lambda a, b: int(a <= b),
    ">": lambda a, b: int(a > b), ">=": lambda a, b: int(a >= b),
    "&": lambda a, b: int(bool(a) and bool(b)), "|": lambda a, b: int(bool(a) or bool(b)),
    "=>": lambda a, b: int((not a) or bool(b)), "<=>": lambda a, b: int(bool(a) == bool(b)),
    "min": min, "max": max,
}
_UNARY: dict[str, Callable[[int], int]] = {"-": operator.neg, "!": lambda a: int(not a),
                                            "+": lambda a: a, "abs": abs}


@dataclass
class Unary(Expr):
    op: str
    arg: Expr
    line: int | None = field(default=None, compare=False)

    def eval(self, env: Mapping[str, int]) -> int:
        return _UNARY[self.op](self.arg.eval(env))

    def veval(self, env: Mapping[str, npt.NDArray[np.int64]], n: int
              ) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.bool_]]:
        a, ok = self.arg.veval(env, n)
        out = {"-": -a, "+": a, "!": (a == 0).astype(np.int64), "abs": np.abs(a)}[self.op]
        return out, ok

    def variables(self) -> set[str]:
        return self.arg.variables()


@dataclass
class Binary(Expr):
    op: str
    left: Expr
    right: Expr
    line: int | None = field(default=None, compare=False)

    def eval(self, env: Mapping[str, int]) -> int:
        if self.op == "&":  # short-circuit: a guard may protect a division
            return int(bool(self.left.eval(env)) and bool(self.right.eval(env)))
        if self.op == "|":
            return int(bool(self.left.eval(env)) or bool(self.right.eval(env)))
        return _BINARY[self.op](self.left.eval(env), self.right.eval(env))

    def veval(self, env: Mapping[str, npt.NDArray[np.int64]], n: int
              ) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.bool_]]:
        a, oka = self.left.veval(env, n)
        b, okb = self.right.veval(env, n)
        op = self.op
        if op == "&":  # defined where the left side is false, or both are defined
            return ((a != 0) & (b != 0)).astype(np.int64), oka & ((a == 0) | okb)
        if op == "|":
            return ((a != 0) | (b != 0)).astype(np.int64), oka & ((a != 0) | okb)
        ok = oka & okb
        if op in ("/", "div", "%", "mod"):
            zero = b == 0
            safe = np.where(zero, 1, b)
            q = np.abs(a) // np.abs(safe) * np.where((a >= 0) == (safe >= 0), 1, -1)
            out = q if op in ("/", "div") else a - safe * q
            return out.astype(np.int64), ok & ~zero
        table: dict[str, Callable[[Any, Any], Any]] = {
            "+": np.add, "-": np.subtract, "*": np.multiply, "==": np.equal,
            "!=": np.not_equal, "<": np.less, "<=": np.less_equal, ">": np.greater,
            ">=": np.greater_equal, "min": np.minimum, "max": np.maximum,
            "=>": lambda x, y: (x == 0) | (y != 0), "<=>": lambda x, y: (x != 0) == (y != 0)}
        return np.asarray(table[op](a, b)).astype(np.int64), ok

    def variables(self) -> set[str]:
        return self.left.variables() | self.right.variables()

    def conjuncts(self) -> list[Expr]:
        if self.op == "&":
            return self.left.conjuncts() + self.right.conjuncts()
        return [self]


BINARY_OPERATORS = frozenset(_BINARY)
UNARY_OPERATORS = frozenset(_UNARY)


# --------------------------------------------------------------------------- the model
@dataclass
class Variable:
    name: str
    domain: list[int]  # the values it may take, in order
    initial: Expr | None = None  # predicate over the variable; None: the whole domain
    initial_values: list[int] | None = None  # or the initial values themselves
    marked: list[Expr] = field(default_factory=list)  # marking predicates (conjoined)
    line: int | None = None


@dataclass
class EfaEdge:
    source: str
    target: str
    event: str
    guard: list[Expr] = field(default_factory=list)  # conjoined
    updates: dict[str, Expr] = field(default_factory=dict)
    line: int | None = None

    @property
    def has_data(self) -> bool:
        return bool(self.guard or self.updates)


@dataclass
class EfaComponent:
    name: str
    kind: str  # PLANT, SPEC, SUPERVISOR, PROPERTY, REQUIREMENT …
    locations: list[str]
    initial: list[str]
    marked: list[str]
    alphabet: list[str]  # events in the component's alphabet (incl. blocked ones)
    edges: list[EfaEdge]
    line: int | None = None


@dataclass
class EfaModel:
    path: str
    events: dict[str, Event]  # declared events, in order
    components: list[EfaComponent]
    variables: dict[str, Variable]

    @property
    def has_data(self) -> bool:
        return bool(self.variables) or any(e.has_data for c in self.components
                                           for e in c.edges)


@dataclass
class Flattened:
    """Plain components, and what each split event variant stands for."""

    components: dict[str, tuple[str, Automaton]]
    variants: dict[str, tuple[str, list[tuple[str, int]]]]  # variant -> (event, edges)


def _fail(path: str, line: int | None, msg: str) -> SpecError:
    return SpecError(path, line, msg)


def flatten(model: EfaModel) -> Flattened:
    """The plain automata of an EFA model (see the module docstring)."""
    path = model.path
    for c in model.components:
        for e in c.edges:
            for v in set().union(*(g.variables() for g in e.guard),
                                 *(u.variables() for u in e.updates.values()),
                                 set(e.updates)):
                if v not in model.variables:
                    raise _fail(path, e.line, f"edge {e.source} -> {e.target} of "
                                              f"{c.name!r} uses {v!r}, which is not a "
                                              f"variable")
    variants = _split_events(model)
    comps: dict[str, tuple[str, Automaton]] = {}
    for c in model.components:
        comps[c.name] = (c.kind, _component(model, c, variants))
    for group in _groups(model):
        aut = _group_automaton(model, group, variants)
        comps[aut.name] = ("PLANT", aut)
    described = {name: (ev, [(cname, i) for cname, i in choice])
                 for ev, vs in variants.items() for name, choice, _ in vs}
    return Flattened(comps, described)


# A variant: (its name, the chosen edge per data component [(component, edge index)],
# the combined guard conjuncts and updates).
_Variant = tuple[str, list[tuple[str, int]], tuple[list[Expr], dict[str, Expr]]]


def _split_events(model: EfaModel) -> dict[str, list[_Variant]]:
    out: dict[str, list[_Variant]] = {}
    for ev in _all_events(model):
        choices: list[list[tuple[str, int, EfaEdge]]] = []
        for c in model.components:
            edges = [(c.name, i, e) for i, e in enumerate(c.edges) if e.event == ev]
            if any(e.has_data for _, _, e in edges):
                choices.append(edges)
        n = 1
        for ch in choices:
            n *= len(ch)
        if n > MAX_VARIANTS:
            raise _fail(model.path, None, f"event {ev!r} would split into {n:,} variants "
                                          f"(more than {MAX_VARIANTS:,})")
        combos = list(itertools.product(*choices)) if choices else [()]
        vs: list[_Variant] = []
        for k, combo in enumerate(combos, 1):
            guard: list[Expr] = []
            updates: dict[str, Expr] = {}
            for _, _, e in combo:
                guard.extend(c for g in e.guard for c in g.conjuncts())
                for var, expr in e.updates.items():
                    if var in updates and updates[var] != expr:
                        raise _fail(model.path, e.line, f"event {ev!r}: variable {var!r} is "
                                                        f"updated by two components at once")
                    updates[var] = expr
            name = ev if len(combos) == 1 else f"{ev}:{k}"
            vs.append((name, [(cname, i) for cname, i, _ in combo], (guard, updates)))
        out[ev] = vs
    return out


def _all_events(model: EfaModel) -> list[str]:
    seen: dict[str, None] = dict.fromkeys(model.events)
    for c in model.components:
        seen.update(dict.fromkeys(c.alphabet))
    return list(seen)


def _variant_event(model: EfaModel, ev: str, name: str) -> Event:
    base = model.events.get(ev, Event(ev))
    return Event(name, controllable=base.controllable, observable=base.observable)


def _component(model: EfaModel, c: EfaComponent, variants: dict[str, list[_Variant]]
               ) -> Automaton:
    events: list[Event] = []
    trans: set[tuple[str, str, str]] = set()
    for ev in dict.fromkeys(c.alphabet):
        vs = variants.get(ev, [])
        events.extend(_variant_event(model, ev, name) for name, _, _ in vs)
        for i, e in enumerate(c.edges):
            if e.event != ev:
                continue
            for name, choice, (guard, _) in vs:
                if _never(guard):
                    continue  # a guard false whatever the variables: the variant blocks
                mine = [j for cname, j in choice if cname == c.name]
                if not mine or mine[0] == i:  # this edge takes part in the variant
                    trans.add((e.source, name, e.target))
    deterministic = len(c.initial) <= 1
    if deterministic:
        seen: set[tuple[str, str]] = set()
        for src, ev_name, _ in trans:
            if (src, ev_name) in seen:
                deterministic = False
                break
            seen.add((src, ev_name))
    try:
        return Automaton(c.locations, events, sorted(trans), c.initial if len(c.initial) != 1
                         else c.initial[0], c.marked, name=c.name,
                         meta={"kind": c.kind}, deterministic=deterministic)
    except Exception as exc:  # a ValidationError: name the component
        raise _fail(model.path, c.line, f"component {c.name!r}: {exc}") from None


def _never(guard: list[Expr]) -> bool:
    """A conjunct over no variable that is false (or divides by zero): the variable
    groups never see it, so the components block the variant."""
    for g in guard:
        if not g.variables():
            try:
                if not g.eval({}):
                    return True
            except ZeroDivisionError:
                return True
    return False


def _groups(model: EfaModel) -> list[list[str]]:
    """Variables coupled by a guard conjunct, an update or a predicate, grouped
    (union-find), in declaration order."""
    parent = {v: v for v in model.variables}

    def find(v: str) -> str:
        while parent[v] != v:
            parent[v] = parent[parent[v]]
            v = parent[v]
        return v

    def join(vs: set[str]) -> None:
        vs = {v for v in vs if v in parent}
        if len(vs) > 1:
            it = iter(vs)
            root = find(next(it))
            for v in it:
                parent[find(v)] = root

    for c in model.components:
        for e in c.edges:
            for g in e.guard:
                for conj in g.conjuncts():
                    join(conj.variables())
            for var, expr in e.updates.items():
                join({var} | expr.variables())
    for variable in model.variables.values():
        for pred in ([variable.initial] if variable.initial is not None else []) + \
                variable.marked:
            join({variable.name} | pred.variables())
    groups: dict[str, list[str]] = {}
    for name in model.variables:
        groups.setdefault(find(name), []).append(name)
    return list(groups.values())


def _group_automaton(model: EfaModel, group: list[str],
                     variants: dict[str, list[_Variant]]) -> Automaton:
    """The plant automaton of a group of coupled variables: its reachable valuations
    (``n=2``, ``x=1,y=0``), with a transition on every variant whose conjuncts on the
    group hold and whose updates stay in range."""
    path = model.path
    vars_ = [model.variables[v] for v in group]
    gset = set(group)
    name = ",".join(group)
    touching: list[tuple[str, str, list[Expr], dict[str, Expr]]] = []
    for ev, vs in variants.items():
        for vname, _, (guard, updates) in vs:
            conj = [g for g in guard if g.variables() & gset]
            ups = {k: u for k, u in updates.items() if k in gset}
            if conj or ups:
                touching.append((ev, vname, conj, ups))
    lows = [min(v.domain) for v in vars_]
    sizes = [len(v.domain) for v in vars_]
    for v, lo, size in zip(vars_, lows, sizes, strict=True):
        if v.domain != list(range(lo, lo + size)):
            raise _fail(path, v.line, f"variable {v.name!r}: its values must be a range")
    total = 1
    for size in sizes:
        total *= size
    if total > MAX_EFA_STATES:
        raise _fail(path, vars_[0].line, f"variables {name}: {total:,} valuations, more "
                                         f"than the limit of {MAX_EFA_STATES:,}")
    radix = np.ones(len(vars_), dtype=np.int64)
    for j in range(1, len(vars_)):
        radix[j] = radix[j - 1] * sizes[j - 1]
    codes = np.arange(total, dtype=np.int64)
    digits = [(codes // radix[j]) % sizes[j] for j in range(len(vars_))]
    env = {var: digits[j] + lows[j] for j, var in enumerate(group)}
    # Initial valuations.
    init_mask = np.ones(total, dtype=bool)
    for v in vars_:
        if v.initial_values is not None:
            init_mask &= np.isin(env[v.name], v.initial_values)
        elif v.initial is not None:
            val, ok = v.initial.veval(env, total)
            init_mask &= ok & (val != 0)
    if not init_mask.any():
        raise _fail(path, vars_[0].line, f"variables {name}: no initial valuation in range")
    # Transitions, every valuation at once.
    srcs, evs, dsts = [], [], []
    for k, (_, _, conj, ups) in enumerate(touching):
        ok = np.ones(total, dtype=bool)
        for g in conj:
            val, defined = g.veval(env, total)
            ok &= defined & (val != 0)
        target = codes.copy()
        for j, var in enumerate(group):
            if var in ups:
                val, defined = ups[var].veval(env, total)
                d = val - lows[j]
                ok &= defined & (d >= 0) & (d < sizes[j])  # out of range: not possible
                target += (np.clip(d, 0, sizes[j] - 1) - digits[j]) * radix[j]
        srcs.append(codes[ok])
        evs.append(np.full(int(ok.sum()), k, dtype=np.int64))
        dsts.append(target[ok])
    src = np.concatenate(srcs) if srcs else np.empty(0, dtype=np.int64)
    evk = np.concatenate(evs) if evs else np.empty(0, dtype=np.int64)
    dst = np.concatenate(dsts) if dsts else np.empty(0, dtype=np.int64)
    # The reachable valuations, in breadth-first order from the initial ones.
    starts = np.flatnonzero(init_mask)
    order = _bfs_order(src, dst, total, starts)
    pos = np.full(total, -1, dtype=np.int64)
    pos[order] = np.arange(order.size)
    keep = pos[src] >= 0
    marked = np.ones(order.size, dtype=bool)
    for v in vars_:
        for pred in v.marked:
            val, defined = pred.veval({var: env[var][order] for var in group}, order.size)
            marked &= defined & (val != 0)
    vals = [env[var][order].tolist() for var in group]
    names = [",".join(f"{var}={x}" for var, x in zip(group, row, strict=True))
             for row in zip(*vals, strict=True)]
    events = [_variant_event(model, e, vname) for e, vname, _, _ in touching]
    return Automaton.from_arrays(names, events, pos[src[keep]], evk[keep], pos[dst[keep]],
                                 pos[starts], marked, name=name,
                                 meta={"kind": "PLANT", "variables": tuple(group)},
                                 deterministic=starts.size <= 1)


def _bfs_order(src: npt.NDArray[np.int64], dst: npt.NDArray[np.int64], n: int,
               starts: npt.NDArray[np.int64]) -> npt.NDArray[np.int64]:
    """Nodes reachable from ``starts``, in breadth-first order (scipy, in C)."""
    import scipy.sparse as sp
    from scipy.sparse import csgraph

    rows = np.concatenate([src, np.full(starts.size, n)])
    cols = np.concatenate([dst, starts])
    g = sp.csr_matrix((np.ones(rows.size, dtype=np.int8), (rows, cols)), shape=(n + 1, n + 1))
    order = csgraph.breadth_first_order(g, n, directed=True, return_predecessors=False)
    out: npt.NDArray[np.int64] = order[1:].astype(np.int64)
    return out


def _value(e: Expr, env: Mapping[str, int], path: str) -> int:
    try:
        return e.eval(env)
    except ZeroDivisionError:
        raise _fail(path, e.line, "division by zero in an update") from None
    except KeyError as exc:
        raise _fail(path, e.line, f"{exc.args[0]!r} is not a variable here") from None


def _holds(e: Expr, env: Mapping[str, int], path: str, line: int | None) -> bool:
    try:
        return bool(e.eval(env))
    except ZeroDivisionError:
        return False  # a guard that divides by zero does not hold
    except KeyError as exc:
        raise _fail(path, line, f"{exc.args[0]!r} is not a variable here") from None


def domain_of_range(lo: int, hi: int, path: str, line: int | None, name: str) -> list[int]:
    """The values lo..hi of a bounded integer variable (refused when empty or too big)."""
    if hi < lo:
        raise _fail(path, line, f"variable {name!r}: empty range {lo}..{hi}")
    if hi - lo + 1 > MAX_EFA_STATES:
        raise _fail(path, line, f"variable {name!r}: range {lo}..{hi} has more than "
                                f"{MAX_EFA_STATES:,} values")
    return list(range(lo, hi + 1))

