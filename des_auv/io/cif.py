"""Eclipse ESCET CIF (.cif): automata, groups, events, and bounded data.

Read (the untimed, supervisory-control subset of CIF):

* event declarations ``controllable a, b;``, ``uncontrollable u;``, ``event e;`` (an
  event without controllability is read as uncontrollable), at the top level, in groups
  (``group g: … end``) or inside an automaton — a *local* event, named by its full name
  (``aut.e``) so that two automata's local ``e`` stay two events, as in CIF;
  references resolve from the inside out (``e``, ``g.aut.e``);
* ``plant|requirement|supervisor automaton NAME: … end`` (or ``plant NAME: … end``)
  with ``alphabet …;``, ``monitor [events];`` (the automaton never blocks them),
  locations ``location NAME: initial; marked; edge e1, e2 when G do x := E goto L;``
  (an edge without ``goto`` loops; a nameless location takes the automaton's name);
* data: ``const int N = 3;``, ``enum E = A, B;``, ``disc int[0..5] n = 0;``,
  ``disc bool b;``, ``disc E e = A;`` (``in any``, ``in {…}`` for several initial
  values), guards over the variables (of any automaton: ``other.n``), updates of the
  automaton's own variables, automaton-level ``initial``/``marked`` predicates.  A file
  with data is flattened exactly (:mod:`des_auv.io.efa`).
* invariants over locations: ``requirement invariant [name:] PRED;`` (a state
  invariant), ``… EVENT needs PRED;`` and ``… PRED disables EVENT;`` (event invariants),
  PRED over ``aut.loc`` references — each read as an automaton (a requirement, or a plant
  for ``plant invariant``) over the location tuples of the automata it names: the moves
  into tuples where a state invariant fails, and the event where an event invariant
  forbids it, are taken away.
* Skipped with no effect on behaviour: annotations (``@doc(…)``) and comments.

Refused with the line, never dropped: invariants over variables, location references
in guards, ``if`` updates, functions, definitions and instantiations, imports, time
(``cont``, ``urgent``, ``now``), inputs, real or unbounded variables, channels.  A file
with several automata takes ``FILE.cif#name``.

Written: the events, then each automaton.  Names that are not CIF identifiers are
escaped: a keyword gets CIF's ``$`` prefix; any other name is written as an identifier
with its unusual characters replaced, and a ``// des-auv name IDENT = "original"``
comment that our reader uses to restore it (ESCET ignores comments).
"""

from __future__ import annotations

import itertools
import json
import re
from collections.abc import Mapping
from dataclasses import dataclass, field

from ..automaton import Automaton, Event
from ..errors import SpecError, ValidationError
from .efa import (
    Binary,
    Const,
    EfaComponent,
    EfaEdge,
    EfaModel,
    Expr,
    Unary,
    Var,
    Variable,
    domain_of_range,
    flatten,
)
from .format import Carry, Components, Format
from .located import is_digits

__all__ = ["parse_cif", "cif_model", "generate_cif", "FORMAT", "KEYWORDS"]

_TOK = re.compile(r"""\s+|//[^\n]*|/\*.*?\*/
    |(?P<id>\$?[A-Za-z_][A-Za-z0-9_]*)
    |(?P<num>\d+(?:\.\d+)?(?:[eE][-+]?\d+)?)
    |(?P<str>"(?:[^"\\\n]|\\.)*")
    |(?P<op>:=|\.\.|<=>|=>|<=|>=|!=|[-+*/(){}\[\],;:.<>=@])
    |(?P<x>.)""", re.S | re.X)
_NAME_NOTE = re.compile(r'^\s*//\s*des-auv name\s+(\S+)\s*=\s*("(?:[^"\\]|\\.)*")\s*$', re.M)
KINDS = ("plant", "requirement", "supervisor")
_KEYWORD_TEXT = """
abs acos acosh alg alphabet and any asin asinh atan atanh automaton bool cbrt ceil
channel const cont cos cosh def der disables disc div do dist edge elif else empty
end enum event exp false floor fmt func goto group if import in initial input int
invariant list ln location log marked max min mod monitor namespace needs not now or
plant pow print printfile real requirement return round scale sign sin sinh size
sqrt string supervisor svgcopy svgfile svgin svgmove svgout switch tan tanh tau text
time to true tuple type uncontrollable urgent value void when while controllable
"""
KEYWORDS = frozenset(_KEYWORD_TEXT.split())
UNSUPPORTED = {
    "invariant": "state/event invariants", "needs": "event invariants (needs)",
    "disables": "event invariants (disables)", "cont": "continuous variables (time)",
    "urgent": "urgency (time)", "now": "urgency (time)", "input": "input variables",
    "alg": "algebraic variables", "func": "functions", "import": "imports",
    "def": "definitions and instantiations", "channel": "channels", "if": "if updates",
    "switch": "switch expressions", "namespace": "namespaces", "real": "real variables",
    "print": "print output", "printfile": "print output", "svgfile": "SVG output",
    "svgout": "SVG output", "svgin": "SVG input", "svgcopy": "SVG output",
    "svgmove": "SVG output", "type": "type definitions", "tau": "the tau event",
}


@dataclass
class _Tok:
    kind: str  # id, num, str, op, eof
    text: str
    line: int


def _tokens(text: str, path: str) -> list[_Tok]:
    out: list[_Tok] = []
    line, pos = 1, 0
    while pos < len(text):
        m = _TOK.match(text, pos)
        assert m is not None
        tok = m.group(0)
        if m.lastgroup == "x":
            raise SpecError(path, line, f"unexpected character {tok!r}")
        if m.lastgroup:
            out.append(_Tok(m.lastgroup, tok, line))
        line += tok.count("\n")
        pos = m.end()
    out.append(_Tok("eof", "<end of file>", line))
    return out


@dataclass
class _Scope:
    prefix: str  # "" at the top, "g." in group g, "g.aut." in its automaton
    names: dict[str, str] = field(default_factory=dict)  # local name -> full event name
    children: dict[str, _Scope] = field(default_factory=dict)
    parent: _Scope | None = None
    variables: dict[str, str] = field(default_factory=dict)  # local -> full variable name
    locations: set[str] = field(default_factory=set)


class _Parser:
    def __init__(self, text: str, path: str) -> None:
        self.path = path
        self.toks = _tokens(text, path)
        self.i = 0
        self.renames = {m.group(1): json.loads(m.group(2)) for m in _NAME_NOTE.finditer(text)}
        self.events: dict[str, Event] = {}
        self.components: list[EfaComponent] = []
        self.variables: dict[str, Variable] = {}
        self.constants: dict[str, int] = {}
        self.enums: dict[str, list[str]] = {}
        self.literals: dict[str, int] = {}
        self.top = _Scope("")
        # Edges are resolved once every event is known (a later declaration counts).
        self.pending: list[tuple[EfaComponent, _Scope, list[tuple[list[str], int]]]] = []
        self.monitors: list[tuple[EfaComponent, _Scope, list[tuple[list[str], int]]]] = []
        # (plant|requirement, name, first token, end token, scope, line)
        self.invariants: list[tuple[str, str, int, int, _Scope, int]] = []
        self.loc_refs = False  # while an invariant's predicate is parsed

    # ------------------------------------------------------------- tokens
    def peek(self, k: int = 0) -> _Tok:
        return self.toks[min(self.i + k, len(self.toks) - 1)]

    def take(self, text: str | None = None) -> _Tok:
        t = self.peek()
        if text is not None and t.text != text:
            raise self.fail(t, f"expected {text!r}, found {t.text!r}")
        if t.kind == "eof":
            raise self.fail(t, "unexpected end of file")
        self.i += 1
        return t

    def fail(self, t: _Tok, msg: str) -> SpecError:
        return SpecError(self.path, t.line, msg)

    def ident(self) -> str:
        t = self.take()
        if t.kind != "id":
            raise self.fail(t, f"expected a name, found {t.text!r}")
        if t.text in KEYWORDS:
            raise self.fail(t, f"{t.text!r} is a CIF keyword, not a name (write ${t.text})")
        name = t.text[1:] if t.text.startswith("$") else t.text
        return str(self.renames.get(name, name))

    def dotted(self) -> tuple[list[str], int]:
        line = self.peek().line
        parts = [self.ident()]
        while self.peek().text == "." and self.peek(1).kind == "id":
            self.take(".")
            parts.append(self.ident())
        return parts, line

    def annotations(self) -> None:
        while self.peek().text == "@":
            self.take("@")
            self.dotted()
            if self.peek().text == "(":
                depth = 0
                while True:
                    t = self.take()
                    depth += t.text == "("
                    depth -= t.text == ")"
                    if depth == 0:
                        break

    def refuse_if_unsupported(self) -> None:
        t = self.peek()
        if t.kind == "id" and t.text in UNSUPPORTED:
            raise self.fail(t, f"CIF {UNSUPPORTED[t.text]} ({t.text!r}) cannot be flattened "
                               f"into plain automata: not supported")

    # ------------------------------------------------------------- declarations
    def parse(self) -> EfaModel:
        self.group_body(self.top, top=True)
        for comp, scope, refs in self.pending:
            names = [self.resolve_event(parts, line, scope) for parts, line in refs]
            for e, name in zip(comp.edges, names[:len(comp.edges)], strict=False):
                e.event = name
            comp.alphabet = list(dict.fromkeys(
                [self.resolve_event(p, ln, scope) for p, ln in refs[len(comp.edges):]]
                + [e.event for e in comp.edges]))
        if not self.components:
            raise SpecError(self.path, 1, "the file holds no automaton")
        by_name = {c.name: c for c in self.components}
        for k, (kind, name, start, end, scope, line) in enumerate(self.invariants, 1):
            self.components.append(self.build_invariant(kind, name or f"invariant{k}", start,
                                                        end, scope, line, by_name))
        return EfaModel(self.path, self.events, self.components, self.variables)

    def build_invariant(self, kind: str, name: str, start: int, end: int, scope: _Scope,
                        line: int, comps: dict[str, EfaComponent]) -> EfaComponent:
        """A state or event invariant as an automaton over the locations it names: the
        reachable location tuples where it holds, every move of those automata kept
        except the ones it forbids (into a state where it fails; of the event where it
        forbids it)."""
        saved = self.i
        self.i, self.loc_refs = start, True
        event: str | None = None
        mode = "state"
        try:
            if self.peek(1).text == "needs" or (self.peek(1).text == "." and
                                                 "needs" in [t.text for t in
                                                             self.toks[start:end]]):
                parts, ln = self.dotted()
                event = self.resolve_event(parts, ln, scope)
                self.take("needs")
                mode = "needs"
            pred = self.expr(scope)
            if self.i < end and self.peek().text == "disables":
                self.take("disables")
                parts, ln = self.dotted()
                event = self.resolve_event(parts, ln, scope)
                mode = "disables"
            if self.i != end:
                raise self.fail(self.peek(), f"unexpected {self.peek().text!r} in the invariant")
        finally:
            self.i, self.loc_refs = saved, False
        ref_names = sorted({r.comp for r in _locrefs(pred)})
        if pred.variables():
            raise SpecError(self.path, line, "invariants over variables are not supported "
                                             "(only over locations)")
        if not ref_names:
            raise SpecError(self.path, line, "the invariant names no location")
        members = [comps[r] for r in ref_names]
        for r in _locrefs(pred):
            r.index = comps[r.comp].locations.index(r.loc)
        for c in members:
            seen: set[tuple[str, str]] = set()
            for e in c.edges:
                if (e.source, e.event) in seen and any(
                        x.source == e.source and x.event == e.event and x.target != e.target
                        for x in c.edges):
                    raise SpecError(self.path, line, f"the invariant names {c.name!r}, which "
                                                     f"is nondeterministic: not supported")
                seen.add((e.source, e.event))
        alphabet = list(dict.fromkeys(ev for c in members for ev in c.alphabet))
        if event is not None and event not in alphabet:
            alphabet.append(event)
        moves = [{(e.source, e.event): e.target for e in c.edges} for c in members]
        alpha = [set(c.alphabet) for c in members]

        def holds(locs: tuple[str, ...]) -> bool:
            env = {f"@{c.name}": i for c, i in zip(members, (c.locations.index(x) for c, x in
                                                            zip(members, locs, strict=True)),
                                                    strict=True)}
            return bool(pred.eval(env))

        def named(locs: tuple[str, ...]) -> str:
            return ".".join(locs)

        starts = [t for t in itertools.product(*(c.initial for c in members))]
        if mode == "state":
            starts = [t for t in starts if holds(t)]
        order, index = list(starts), {t: i for i, t in enumerate(starts)}
        edges: list[EfaEdge] = []
        i = 0
        while i < len(order):
            cur = order[i]
            i += 1
            for ev in alphabet:
                nxt = list(cur)
                ok = True
                for j in range(len(members)):
                    if ev in alpha[j]:
                        tgt = moves[j].get((cur[j], ev))
                        if tgt is None:
                            ok = False
                            break
                        nxt[j] = tgt
                if not ok:
                    continue
                t2 = tuple(nxt)
                if mode == "state" and not holds(t2):
                    continue
                if ev == event and (holds(cur) != (mode == "needs")):
                    continue
                if t2 not in index:
                    index[t2] = len(order)
                    order.append(t2)
                edges.append(EfaEdge(named(cur), named(t2), ev, [], {}, line))
        locs = [named(t) for t in order]
        return EfaComponent(name, "REQUIREMENT" if kind == "requirement" else "PLANT", locs,
                            [named(t) for t in starts], list(locs), alphabet, edges, line)

    def group_body(self, scope: _Scope, top: bool) -> None:
        while True:
            self.annotations()
            t = self.peek()
            if t.kind == "eof":
                if not top:
                    raise self.fail(t, "a group is never closed with 'end'")
                return
            if t.text == "end" and not top:
                return
            self.refuse_if_unsupported()
            if t.text in ("controllable", "uncontrollable", "event"):
                self.event_decl(scope)
            elif t.text == "const":
                self.const_decl()
            elif t.text == "enum":
                self.enum_decl()
            elif t.text == "disc":
                raise self.fail(t, "a 'disc' variable must be declared inside an automaton")
            elif t.text == "group":
                self.take()
                name = self.ident()
                self.take(":")
                child = _Scope(scope.prefix + name + ".", parent=scope)
                scope.children[name] = child
                self.group_body(child, top=False)
                self.take("end")
            elif t.text in ("requirement", "plant") and self.peek(1).text == "invariant":
                self.invariant(scope)
            elif t.text in KINDS and self.peek(1).text != "automaton" and \
                    self.peek(2).text != ":":
                raise self.fail(t, "CIF invariants without the 'invariant' keyword are not "
                                   "supported: write 'requirement invariant …;'")
            elif t.text in KINDS or t.text == "automaton":
                kind = self.take().text if t.text in KINDS else "plant"
                if self.peek().text == "automaton":
                    self.take()
                if self.peek().text == "def":
                    raise self.fail(self.peek(), "automaton definitions are not supported")
                nt = self.peek()
                name = self.ident()
                if self.peek().text != ":":
                    raise self.fail(self.peek(), f"expected ':' after automaton {name!r}, "
                                                 f"found {self.peek().text!r} (invariants "
                                                 f"and instantiations are not supported)")
                self.take(":")
                self.automaton(scope, name, kind, nt)
            elif t.kind == "id" and self.peek(1).text == ":":
                raise self.fail(t, "component instantiations are not supported")
            else:
                raise self.fail(t, f"unexpected {t.text!r} at the top level")

    def invariant(self, scope: _Scope) -> None:
        """``requirement invariant [name:] PRED;`` (a state invariant) or
        ``requirement invariant [name:] EVENT needs PRED;`` / ``PRED disables EVENT;``
        (event invariants) — recorded now, built once every automaton is known."""
        t = self.take()
        self.take("invariant")
        name = ""
        if self.peek().kind == "id" and self.peek(1).text == ":":
            name = self.ident()
            self.take(":")
        start = self.i
        depth = 0
        while not (self.peek().text == ";" and depth == 0):
            if self.peek().kind == "eof":
                raise self.fail(t, "the invariant is never closed with ';'")
            depth += self.peek().text in "([{"
            depth -= self.peek().text in ")]}"
            self.take()
        end = self.i
        self.take(";")
        self.invariants.append((t.text, name, start, end, scope, t.line))

    def event_decl(self, scope: _Scope) -> None:
        t = self.take()
        kind = t.text
        if kind != "event" and self.peek().text == "event":
            self.take()
        if self.peek().text in ("int", "bool", "real", "void", "tuple", "list", "string"):
            raise self.fail(self.peek(), "channels (events with data) are not supported")
        while True:
            nt = self.peek()
            local = self.ident()
            full = scope.prefix + local
            ev = Event(full, controllable=kind == "controllable")
            if full in self.events and not self.events[full].same_attributes(ev):
                raise self.fail(nt, f"event {full!r} declared twice with different "
                                    f"controllability")
            self.events.setdefault(full, ev)
            scope.names[local] = full
            if self.peek().text != ",":
                break
            self.take(",")
        self.take(";")

    def const_decl(self) -> None:
        self.take("const")
        self.typ(allow_enum=True)
        while True:
            name = self.ident()
            self.take("=")
            self.constants[name] = self.expr(_Scope("")).eval({})
            if self.peek().text != ",":
                break
            self.take(",")
        self.take(";")

    def enum_decl(self) -> None:
        self.take("enum")
        name = self.ident()
        self.take("=")
        lits = [self.ident()]
        while self.peek().text == ",":
            self.take(",")
            lits.append(self.ident())
        self.take(";")
        self.enums[name] = lits
        for k, lit in enumerate(lits):
            self.literals[lit] = k

    def typ(self, allow_enum: bool = False) -> list[int] | None:
        t = self.take()
        if t.text == "bool":
            return [0, 1]
        if t.text == "int":
            if self.peek().text != "[":
                raise self.fail(t, "an unbounded int cannot be flattened: give a range "
                                   "int[lo..hi]")
            self.take("[")
            lo = self.expr(_Scope("")).eval({})
            self.take("..")
            hi = self.expr(_Scope("")).eval({})
            self.take("]")
            return domain_of_range(lo, hi, self.path, t.line, "int")
        if t.kind == "id" and t.text in self.enums:
            return list(range(len(self.enums[t.text])))
        raise self.fail(t, f"type {t.text!r} is not supported (int[lo..hi], bool or an "
                           f"enumeration)")

    # ------------------------------------------------------------- automata
    def automaton(self, parent: _Scope, name: str, kind: str, where: _Tok) -> None:
        scope = _Scope(parent.prefix + name + ".", parent=parent)
        parent.children[name] = scope
        full = parent.prefix + name
        locs: list[str] = []
        initial: list[str] = []
        marked: list[str] = []
        edges: list[EfaEdge] = []
        refs: list[tuple[list[str], int]] = []  # edge events, then alphabet/monitor events
        alphabet: list[tuple[list[str], int]] | None = None
        monitor: list[tuple[list[str], int]] | None = None
        var_init: list[Expr] = []
        var_mark: list[Expr] = []
        own_vars: list[str] = []
        current: str | None = None
        while True:
            self.annotations()
            t = self.peek()
            if t.kind == "eof":
                raise self.fail(where, f"automaton {name!r} is never closed with 'end'")
            if t.text == "end":
                self.take()
                break
            self.refuse_if_unsupported()
            if t.text in ("controllable", "uncontrollable", "event"):
                self.event_decl(scope)
            elif t.text == "const":
                self.const_decl()
            elif t.text == "enum":
                self.enum_decl()
            elif t.text == "disc":
                own_vars.extend(self.disc(scope))
            elif t.text in ("alphabet", "monitor"):
                self.take()
                got: list[tuple[list[str], int]] = []
                while self.peek().text != ";":
                    got.append(self.dotted())
                    if self.peek().text == ",":
                        self.take(",")
                self.take(";")
                if t.text == "alphabet":
                    alphabet = got
                else:
                    monitor = got
            elif t.text == "location":
                self.take()
                if self.peek().kind == "id" and self.peek().text not in KEYWORDS:
                    current = self.ident()
                else:
                    current = name
                if current in locs:
                    raise self.fail(t, f"location {current!r} declared twice in {name!r}")
                locs.append(current)
                scope.locations.add(current)
                sep = self.take()
                if sep.text not in (":", ";"):
                    raise self.fail(sep, f"expected ':' or ';' after the location, found "
                                         f"{sep.text!r}")
            elif t.text in ("initial", "marked"):
                self.take()
                pred = None if self.peek().text == ";" else self.expr(scope)
                self.take(";")
                if current is None:  # automaton level: a predicate on the data
                    (var_init if t.text == "initial" else var_mark).append(
                        pred if pred is not None else Const(1, t.line))
                    continue
                if pred is not None:
                    try:
                        value = pred.eval({})
                    except KeyError:
                        raise self.fail(t, f"a location's {t.text} predicate over "
                                           f"variables is not supported") from None
                    if not value:
                        continue
                (initial if t.text == "initial" else marked).append(current)
            elif t.text == "edge":
                if current is None:
                    raise self.fail(t, "'edge' outside a location")
                self.take()
                evs = [self.dotted()]
                while self.peek().text == ",":
                    self.take(",")
                    evs.append(self.dotted())
                guard: list[Expr] = []
                updates: dict[str, Expr] = {}
                target = current
                while self.peek().text != ";":
                    clause = self.peek()
                    self.refuse_if_unsupported()
                    if clause.text == "when":
                        self.take()
                        guard.append(self.expr(scope))
                        while self.peek().text == ",":
                            self.take(",")
                            guard.append(self.expr(scope))
                    elif clause.text == "do":
                        self.take()
                        self.updates(scope, updates, clause)
                    elif clause.text == "goto":
                        self.take()
                        target = self.ident()
                    else:
                        raise self.fail(clause, f"expected 'when', 'do', 'goto' or ';' in the "
                                                f"edge, found {clause.text!r}")
                self.take(";")
                for ev in evs:
                    edges.append(EfaEdge(current, target, "", guard, dict(updates), ev[1]))
                    refs.append(ev)
            else:
                raise self.fail(t, f"unexpected {t.text!r} in automaton {name!r}")
        for e in edges:
            if e.target not in locs:
                raise SpecError(self.path, e.line, f"automaton {name!r}: edge goes to "
                                                   f"unknown location {e.target!r}")
        if not locs:
            raise self.fail(where, f"automaton {name!r} has no location")
        for v in own_vars:
            var = self.variables[v]
            var.marked.extend(var_mark)
            if var_init:
                var.initial = _conj([*( [var.initial] if var.initial else []), *var_init])
        comp = EfaComponent(full, kind.upper(), locs, initial, marked, [], edges, where.line)
        extra = (alphabet or []) + (monitor or [])
        self.components.append(comp)
        self.pending.append((comp, scope, refs + extra))
        if monitor is not None:
            self.monitors.append((comp, scope, monitor))

    def disc(self, scope: _Scope) -> list[str]:
        self.take("disc")
        domain = self.typ(allow_enum=True)
        assert domain is not None
        out = []
        while True:
            nt = self.peek()
            local = self.ident()
            full = scope.prefix + local
            scope.variables[local] = full
            init_values: list[int] | None = None
            if self.peek().text == "=":
                self.take("=")
                init_values = [self.expr(scope).eval({})]
            elif self.peek().text == "in":
                self.take("in")
                if self.peek().text == "any":
                    self.take("any")
                    init_values = list(domain)
                else:
                    self.take("{")
                    init_values = [self.expr(scope).eval({})]
                    while self.peek().text == ",":
                        self.take(",")
                        init_values.append(self.expr(scope).eval({}))
                    self.take("}")
            else:  # CIF's default value: 0 (false, the first literal) when in range
                init_values = [0 if 0 in domain else domain[0]]
            bad = [v for v in init_values if v not in set(domain)]
            if bad:
                raise self.fail(nt, f"variable {local!r}: initial value {bad[0]} is out of "
                                    f"its range")
            self.variables[full] = Variable(full, list(domain), None, init_values, [], nt.line)
            out.append(full)
            if self.peek().text != ",":
                break
            self.take(",")
        self.take(";")
        return out

    def updates(self, scope: _Scope, out: dict[str, Expr], where: _Tok) -> None:
        while True:
            parts, line = self.dotted()
            var = self.resolve_var(parts, line, scope)
            if not var.startswith(scope.prefix):
                raise SpecError(self.path, line, f"an edge may only update its own "
                                                 f"automaton's variables, not {var!r}")
            self.take(":=")
            if var in out:
                raise SpecError(self.path, line, f"variable {var!r} updated twice in one edge")
            out[var] = self.expr(scope)
            if self.peek().text != ",":
                return
            self.take(",")

    # ------------------------------------------------------------- names
    def _find_scope(self, scope: _Scope, first: str) -> _Scope | None:
        s: _Scope | None = scope
        while s is not None:
            if first in s.children:
                return s.children[first]
            s = s.parent
        return None

    def resolve_event(self, parts: list[str], line: int, scope: _Scope) -> str:
        if len(parts) == 1:
            s: _Scope | None = scope
            while s is not None:
                if parts[0] in s.names:
                    return s.names[parts[0]]
                s = s.parent
        else:
            target = self._find_scope(scope, parts[0])
            for p in parts[1:-1]:
                target = target.children.get(p) if target is not None else None
            if target is not None and parts[-1] in target.names:
                return target.names[parts[-1]]
        raise SpecError(self.path, line, f"undeclared event {'.'.join(parts)!r}")

    def resolve_var(self, parts: list[str], line: int, scope: _Scope) -> str:
        if len(parts) == 1:
            s: _Scope | None = scope
            while s is not None:
                if parts[0] in s.variables:
                    return s.variables[parts[0]]
                s = s.parent
        else:
            target = self._find_scope(scope, parts[0])
            for p in parts[1:-1]:
                target = target.children.get(p) if target is not None else None
            if target is not None:
                if parts[-1] in target.variables:
                    return target.variables[parts[-1]]
                if parts[-1] in target.locations and self.loc_refs:
                    return "@" + target.prefix[:-1] + "@" + parts[-1]
                if parts[-1] in target.locations:
                    raise SpecError(self.path, line, f"the location reference "
                                                     f"{'.'.join(parts)!r} cannot be "
                                                     f"flattened: not supported")
        if len(parts) > 1:
            raise SpecError(self.path, line, f"{'.'.join(parts)!r} is not a variable of an "
                                             f"automaton declared before (location references "
                                             f"cannot be flattened)")
        raise SpecError(self.path, line, f"{'.'.join(parts)!r} is not a variable or constant")

    # ------------------------------------------------------------- expressions
    _PREC = [("=>", "<=>"), ("or",), ("and",), ("=", "!=", "<", "<=", ">", ">="),
             ("+", "-"), ("*", "/", "div", "mod")]
    _OPS = {"or": "|", "and": "&", "=": "==", "/": "div"}

    def expr(self, scope: _Scope, level: int = 0) -> Expr:
        if level == len(self._PREC):
            return self.unary(scope)
        left = self.expr(scope, level + 1)
        while self.peek().text in self._PREC[level]:
            t = self.take()
            if t.text == "/":
                raise self.fail(t, "real division '/' is not supported (use div)")
            right = self.expr(scope, level + 1)
            left = Binary(self._OPS.get(t.text, t.text), left, right, t.line)
        return left

    def unary(self, scope: _Scope) -> Expr:
        t = self.peek()
        self.refuse_if_unsupported()
        if t.text == "not":
            self.take()
            return Unary("!", self.unary(scope), t.line)
        if t.text in ("-", "+"):
            self.take()
            return Unary(t.text, self.unary(scope), t.line)
        if t.text == "(":
            self.take()
            e = self.expr(scope)
            self.take(")")
            return e
        if t.kind == "num":
            self.take()
            if not is_digits(t.text):
                raise self.fail(t, f"real number {t.text} is not supported")
            return Const(int(t.text), t.line)
        if t.text in ("true", "false"):
            self.take()
            return Const(int(t.text == "true"), t.line)
        if t.text in ("min", "max", "abs"):
            self.take()
            self.take("(")
            args = [self.expr(scope)]
            while self.peek().text == ",":
                self.take(",")
                args.append(self.expr(scope))
            self.take(")")
            if t.text == "abs":
                return Unary("abs", args[0], t.line)
            out = args[0]
            for a in args[1:]:
                out = Binary(t.text, out, a, t.line)
            return out
        if t.kind == "id":
            parts, line = self.dotted()
            if len(parts) == 1 and parts[0] in self.constants:
                return Const(self.constants[parts[0]], line)
            if len(parts) == 1 and parts[0] in self.literals:
                return Const(self.literals[parts[0]], line)
            name = self.resolve_var(parts, line, scope)
            if name.startswith("@"):
                _, comp, loc = name.split("@")
                return LocRef(comp, loc, line)
            return Var(name, line)
        raise self.fail(t, f"unexpected {t.text!r} in an expression")


@dataclass
class LocRef(Expr):
    """``aut.loc`` in an invariant: whether automaton ``comp`` is in location ``loc`` (the
    environment holds each automaton's location index under ``@comp``)."""

    comp: str
    loc: str
    line: int | None = None
    index: int = -1

    def eval(self, env: Mapping[str, int]) -> int:
        return int(env[f"@{self.comp}"] == self.index)

    def variables(self) -> set[str]:
        return set()


def _locrefs(e: Expr) -> list[LocRef]:
    if isinstance(e, LocRef):
        return [e]
    if isinstance(e, Unary):
        return _locrefs(e.arg)
    if isinstance(e, Binary):
        return _locrefs(e.left) + _locrefs(e.right)
    return []


def _conj(preds: list[Expr]) -> Expr:
    out = preds[0]
    for p in preds[1:]:
        out = Binary("&", out, p, p.line)
    return out


def _monitor(model: EfaModel, monitors: list[tuple[EfaComponent, list[str]]]) -> None:
    """A monitored event is never blocked: where no edge on it is enabled, a self-loop
    (guarded by the negation of the enabled edges' guards) takes it."""
    for comp, events in monitors:
        for ev in events or list(comp.alphabet):
            for loc in comp.locations:
                here = [e for e in comp.edges if e.source == loc and e.event == ev]
                if any(not e.guard for e in here):
                    continue  # always enabled here
                guards = [_conj(e.guard) for e in here]
                if guards:
                    any_on = guards[0]
                    for g in guards[1:]:
                        any_on = Binary("|", any_on, g, g.line)
                    comp.edges.append(EfaEdge(loc, loc, ev, [Unary("!", any_on, None)], {},
                                              comp.line))
                else:
                    comp.edges.append(EfaEdge(loc, loc, ev, [], {}, comp.line))
            if ev not in comp.alphabet:
                comp.alphabet.append(ev)


def cif_model(text: str, path: str = "<cif>") -> EfaModel:
    """The file as an EFA model (automata — invariants and monitors resolved —
    variables, guards and updates), before flattening."""
    p = _Parser(text, path)
    model = p.parse()
    mons = [(comp, [p.resolve_event(parts, line, scope) for parts, line in refs])
            for comp, scope, refs in p.monitors]
    _monitor(model, mons)
    seen: set[str] = set()
    for c in model.components:
        if c.name in seen:
            raise SpecError(path, c.line, f"automaton {c.name!r} declared twice")
        seen.add(c.name)
    return model


def parse_cif(text: str, path: str = "<cif>") -> Components:
    """All automata of a CIF file: name → (kind, automaton); a file with data is
    flattened (its variable groups come after the automata)."""
    model = cif_model(text, path)
    if model.has_data:
        return flatten(model).components
    out: Components = {}
    for c in model.components:
        events = [model.events[e] for e in c.alphabet]
        trans = list(dict.fromkeys((e.source, e.event, e.target) for e in c.edges))
        det = len(c.initial) <= 1 and len({(s, e) for s, e, _ in trans}) == len(trans)
        try:
            aut = Automaton(c.locations, events, trans,
                            c.initial[0] if len(c.initial) == 1 else c.initial, c.marked,
                            name=c.name, meta={"kind": c.kind}, deterministic=det)
        except ValidationError as exc:
            raise SpecError(path, c.line, f"automaton {c.name!r}: {exc.message}") from None
        out[c.name] = (c.kind, aut)
    return out


# --------------------------------------------------------------------------- writing
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


_UNSAFE = re.compile(r"[^A-Za-z0-9_]")


class _Names:
    """Identifiers for names: as they are, ``$``-escaped keywords, or a safe identifier
    with a comment that restores the original."""

    def __init__(self, names: list[str]) -> None:
        # Names that are identifiers already keep them: reserved first, so that no
        # made-up identifier can take one (the reader applies a rename everywhere).
        self.used: dict[str, str] = {n: n for n in names
                                     if _IDENT.fullmatch(n) and n not in KEYWORDS}
        self.notes: list[str] = []

    def __call__(self, name: str) -> str:
        if _IDENT.fullmatch(name):
            if name in KEYWORDS:
                return "$" + name
            self.used.setdefault(name, name)
            return name
        base = _UNSAFE.sub("_", name) or "_"
        if not ("A" <= base[0] <= "Z" or "a" <= base[0] <= "z" or base[0] == "_"):
            base = "_" + base
        ident, k = base, 1
        while ident in self.used and self.used[ident] != name or ident in KEYWORDS:
            k += 1
            ident = f"{base}_{k}"
        if ident not in self.used:
            self.used[ident] = name
            # Unprintable characters (line separators too) as JSON escapes: one line.
            text = json.dumps(name, ensure_ascii=not name.isprintable())
            self.notes.append(f"// des-auv name {ident} = {text}")
        return ident


def generate_cif(aut: Automaton) -> str:
    """CIF text declaring the events and the automaton (a plant unless meta says).

    >>> from des_auv import Automaton, Event
    >>> print(generate_cif(Automaton(["S4.X1", "end"], [Event("go", controllable=True)],
    ...                              [("S4.X1", "go", "end")], "S4.X1", ["end"], name="m")))
    // des-auv name S4_X1 = "S4.X1"
    controllable go;
    <BLANKLINE>
    plant automaton m:
      alphabet go;
      location S4_X1:
        initial;
        edge go goto $end;
      location $end:
        marked;
    end
    <BLANKLINE>
    """
    nm = _Names([*aut.states, *aut.events, aut.name or "automaton"])
    kind = str(aut.meta.get("kind", "PLANT")).lower()
    kind = {"spec": "requirement", "property": "requirement"}.get(kind, kind)
    kind = kind if kind in KINDS else "plant"
    ev = [nm(e) for e in aut.events]
    st = [nm(s) for s in aut.states]
    aname = nm(aut.name or "automaton")
    ctrl = [ev[i] for i, e in enumerate(aut.event_objects) if e.controllable]
    unc = [ev[i] for i, e in enumerate(aut.event_objects) if not e.controllable]
    out = list(nm.notes)
    if ctrl:
        out.append(f"controllable {', '.join(ctrl)};")
    if unc:
        out.append(f"uncontrollable {', '.join(unc)};")
    out += ["", f"{kind} automaton {aname}:"]
    if aut.n_events:
        out.append(f"  alphabet {', '.join(ev)};")
    if aut.n_states == 0:
        # CIF needs a location; one that is not initial keeps the language empty.
        out.append("  location;  // no initial location: the empty automaton")
    initial = set(aut.initial_states.tolist())
    marked = aut.marked_mask.tolist()
    indptr = aut.indptr.tolist()
    evs, dsts = aut.ev.tolist(), aut.dst.tolist()
    for q in range(aut.n_states):
        out.append(f"  location {st[q]}:")
        if q in initial:
            out.append("    initial;")
        if marked[q]:
            out.append("    marked;")
        for t in range(indptr[q], indptr[q + 1]):
            out.append(f"    edge {ev[evs[t]]} goto {st[dsts[t]]};")
    out.append("end")
    return "\n".join(out) + "\n"


def _sniff(text: str) -> bool:
    lines = [ln.strip() for ln in text[:4000].splitlines() if ln.strip()]
    code = [ln for ln in lines if not ln.startswith(("//", "/*", "*", "@"))]
    first = code[0].split(" ", 1)[0] if code else ""
    return bool(lines) and (lines[0].startswith("//") or first in (
        "controllable", "uncontrollable", "event", "plant", "requirement", "supervisor",
        "automaton", "group", "const", "enum"))


FORMAT = Format(
    "cif", "Eclipse ESCET CIF (.cif)", (".cif",),
    frozenset({Carry.NAME, Carry.STATE_ORDER, Carry.NO_INITIAL, Carry.NONDETERMINISM,
               Carry.INITIAL_STATES, Carry.UNUSED_EVENTS}),
    parse_cif, generate_cif, _sniff)
