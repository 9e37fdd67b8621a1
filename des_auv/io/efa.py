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

import numpy as np

from ..automaton import Automaton, Event
from ..errors import SpecError
from ..limits import MAX_EFA_STATES

__all__ = ["Expr", "Const", "Var", "Unary", "Binary", "Variable", "EfaEdge",
           "EfaComponent", "EfaModel", "flatten", "MAX_VARIANTS"]

MAX_VARIANTS = 10_000  # variants one event may be split into


# --------------------------------------------------------------------------- expressions
class Expr:
    """An integer/boolean expression over variables (booleans are 0 and 1)."""

    line: int | None = None

    def eval(self, env: Mapping[str, int]) -> int:
        raise NotImplementedError

    def variables(self) -> set[str]:
        raise NotImplementedError

    def conjuncts(self) -> list[Expr]:
        return [self]


@dataclass
class Const(Expr):
    value: int
    line: int | None = None

    def eval(self, env: Mapping[str, int]) -> int:
        return self.value

    def variables(self) -> set[str]:
        return set()


@dataclass
class Var(Expr):
    name: str
    line: int | None = None

    def eval(self, env: Mapping[str, int]) -> int:
        return env[self.name]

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
    line: int | None = None

    def eval(self, env: Mapping[str, int]) -> int:
        return _UNARY[self.op](self.arg.eval(env))

    def variables(self) -> set[str]:
        return self.arg.variables()


@dataclass
class Binary(Expr):
    op: str
    left: Expr
    right: Expr
    line: int | None = None

    def eval(self, env: Mapping[str, int]) -> int:
        if self.op == "&":  # short-circuit: a guard may protect a division
            return int(bool(self.left.eval(env)) and bool(self.right.eval(env)))
        if self.op == "|":
            return int(bool(self.left.eval(env)) or bool(self.right.eval(env)))
        return _BINARY[self.op](self.left.eval(env), self.right.eval(env))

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
            for name, choice, _ in vs:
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
    path = model.path
    vars_ = [model.variables[v] for v in group]
    gset = set(group)
    name = ",".join(group)
    # The variants that touch this group, with their conjuncts and updates on it.
    touching: list[tuple[str, str, list[Expr], dict[str, Expr]]] = []
    for ev, vs in variants.items():
        for vname, _, (guard, updates) in vs:
            conj = [g for g in guard if g.variables() & gset]
            ups = {k: u for k, u in updates.items() if k in gset}
            if conj or ups:
                touching.append((ev, vname, conj, ups))
    # Initial valuations.
    inits: list[list[int]] = []
    for v in vars_:
        if v.initial_values is not None:
            vals = [x for x in v.initial_values if x in set(v.domain)]
        elif v.initial is not None:
            vals = [x for x in v.domain if _holds(v.initial, {v.name: x}, path, v.line)]
        else:
            vals = list(v.domain)
        if not vals:
            raise _fail(path, v.line, f"variable {v.name!r} has no initial value in its range")
        inits.append(vals)
    start = [tuple(t) for t in itertools.product(*inits)]
    if len(start) > MAX_EFA_STATES:
        raise _fail(path, vars_[0].line, f"variables {name}: more than {MAX_EFA_STATES:,} "
                                         f"initial valuations")
    domains = [set(v.domain) for v in vars_]
    index = {val: i for i, val in enumerate(start)}
    order = list(start)
    src: list[int] = []
    ev_ids: list[int] = []
    dst: list[int] = []
    i = 0
    while i < len(order):
        val = order[i]
        env = dict(zip(group, val, strict=True))
        for k, (_, _, conj, ups) in enumerate(touching):
            if not all(_holds(g, env, path, g.line) for g in conj):
                continue
            new = list(val)
            ok = True
            for j, var in enumerate(group):
                if var in ups:
                    x = _value(ups[var], env, path)
                    if x not in domains[j]:
                        ok = False  # out of range: not possible
                        break
                    new[j] = x
            if not ok:
                continue
            t = tuple(new)
            if t not in index:
                if len(order) >= MAX_EFA_STATES:
                    raise _fail(path, vars_[0].line, f"variables {name}: more than "
                                                     f"{MAX_EFA_STATES:,} valuations")
                index[t] = len(order)
                order.append(t)
            src.append(i)
            ev_ids.append(k)
            dst.append(index[t])
        i += 1
    names = [",".join(f"{var}={x}" for var, x in zip(group, val, strict=True)) for val in order]
    marked = np.array([all(_holds(p, dict(zip(group, val, strict=True)), path, p.line)
                           for v in vars_ for p in v.marked) for val in order], dtype=bool)
    evs = [_variant_event(model, ev, vname) for ev, vname, _, _ in touching]
    init_idx = np.array([index[s] for s in start], dtype=np.int64)
    return Automaton.from_arrays(names, evs, src, ev_ids, dst, init_idx, marked, name=name,
                                 meta={"kind": "PLANT", "variables": tuple(group)},
                                 deterministic=len(start) <= 1)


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

