"""Waters / Supremica module files (.wmod): XML with event declarations and components,
plain or extended with variables.

The module schema (http://waters.sourceforge.net/xsd/module): ``<EventDeclList>`` holds
``<EventDecl Kind="CONTROLLABLE|UNCONTROLLABLE|PROPOSITION" Name=… [Observable="false"]>``;
each ``<SimpleComponent Kind="PLANT|SPEC|SUPERVISOR|PROPERTY" Name=…>`` has a ``<Graph>``
with an optional ``<LabelBlock>`` (events in its alphabet on no edge: it blocks them),
``<NodeList>`` of ``<SimpleNode Name=… Initial="true">`` — marked when its
``<EventList>`` holds the proposition ``:accepting`` — and ``<EdgeList>`` of
``<Edge Source=… Target=…>`` labelled by one or more events.  When a module declares no
``:accepting`` proposition, every state is marked (the Waters convention).  Several
initial nodes, or two edges on one event from one node, make a nondeterministic
automaton, as Waters allows.

Variables (Supremica's extended automata): ``<VariableComponent Name=…>`` with a
``<VariableRange>`` (``lo..hi``, bounds from constants and ``<ConstantAliasList>``),
``<VariableInitial>`` and ``<VariableMarking>`` predicates; edges carry a
``<GuardActionBlock>`` of ``<Guards>`` (conjoined) and ``<Actions>`` (``x = e``,
``x += e``, ``x -= e``).  Expressions: integers, variables, constants, ``+ - * / %``,
``== != < <= > >=``, ``& | !``.  Such a module is flattened exactly
(:mod:`des_auv.io.efa`): the components with split events, and one plant automaton per
group of coupled variables.  What cannot be flattened — parametrised components
(``ForeachComponent``, ``Instance``), indexed events, enumerated ranges, next-state
(primed) variables, propositions other than ``:accepting`` on nodes — is refused with
its line.

A module may hold several components: ``load("m.wmod#name")`` picks one;
``load_components`` gives them all.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from ..automaton import Automaton, Event, State
from ..errors import DesError, SpecError, ValidationError
from ..limits import MAX_XML_BYTES
from .efa import (
    BINARY_OPERATORS,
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
from .xmlsafe import XmlDoc, attr, check_xml_name, local, parse_xml

__all__ = ["parse_wmod", "wmod_model", "generate_wmod", "FORMAT"]

NS = "http://waters.sourceforge.net/xsd/module"
BASE = "http://waters.sourceforge.net/xsd/base"
KINDS = ("CONTROLLABLE", "UNCONTROLLABLE", "PROPOSITION")
COMPONENT_KINDS = ("PLANT", "SPEC", "SUPERVISOR", "PROPERTY")
UNSUPPORTED = {
    "ForeachComponent": "parametrised components (ForeachComponent)",
    "Instance": "module instances",
    "ForeachEvent": "parametrised events (ForeachEvent)",
    "ForeachEventAlias": "parametrised event aliases",
    "EventAliasList": "event aliases",
    "InstanceList": "module instances",
}


def _children(el: ET.Element, name: str) -> list[ET.Element]:
    return [c for c in el if local(c) == name]


def _child(el: ET.Element, name: str) -> ET.Element | None:
    got = _children(el, name)
    return got[0] if got else None


class _Reader:
    def __init__(self, doc: XmlDoc, path: str) -> None:
        self.doc = doc
        self.path = path
        self.constants: dict[str, int] = {}
        self.variables: set[str] = set()

    def fail(self, el: ET.Element | None, msg: str) -> SpecError:
        return SpecError(self.path, self.doc.line(el), msg)

    # ------------------------------------------------------------- expressions
    def expr(self, el: ET.Element) -> Expr:
        tag = local(el)
        line = self.doc.line(el)
        if tag == "IntConstant":
            v = el.get("Value", "")
            try:
                return Const(int(v), line)
            except ValueError:
                raise self.fail(el, f"IntConstant {v!r} is not a whole number") from None
        if tag == "SimpleIdentifier":
            name = el.get("Name", "")
            if name in self.constants:
                return Const(self.constants[name], line)
            if name in self.variables:
                return Var(name, line)
            if name.upper() in ("TRUE", "FALSE"):
                return Const(int(name.upper() == "TRUE"), line)
            raise self.fail(el, f"{name!r} is neither a variable nor a constant")
        if tag == "UnaryExpression":
            op = el.get("Operator", "")
            kids = list(el)
            if op == "'":
                raise self.fail(el, "next-state (primed) variables are not supported")
            if op not in ("-", "!") or len(kids) != 1:
                raise self.fail(el, f"unary operator {op!r} is not supported")
            return Unary(op, self.expr(kids[0]), line)
        if tag == "BinaryExpression":
            op = el.get("Operator", "")
            kids = list(el)
            op = {"&&": "&", "||": "|", "==": "=="}.get(op, op)
            if len(kids) != 2:
                raise self.fail(el, f"operator {op!r} needs two operands")
            if op not in BINARY_OPERATORS or op in ("div", "mod", "min", "max"):
                raise self.fail(el, f"operator {op!r} is not supported here")
            return Binary(op, self.expr(kids[0]), self.expr(kids[1]), line)
        if tag in ("IndexedIdentifier", "QualifiedIdentifier", "EnumSetExpression",
                   "FunctionCallExpression"):
            raise self.fail(el, f"{tag} is not supported (only plain variables, constants "
                                f"and integers)")
        raise self.fail(el, f"unexpected <{tag}> in an expression")

    def constant(self, el: ET.Element) -> int:
        try:
            return self.expr(el).eval({})
        except KeyError:
            raise self.fail(el, "a range bound must be a constant") from None

    # ------------------------------------------------------------- sections
    def read(self) -> tuple[EfaModel, bool]:
        root = self.doc.root
        if local(root) != "Module":
            raise SpecError(self.path, 1, f"expected a <Module> element, found <{local(root)}>")
        for el in root.iter():
            if local(el) in UNSUPPORTED:
                raise self.fail(el, f"{UNSUPPORTED[local(el)]} are not supported: flatten the "
                                    f"module in Waters/Supremica first (its 'instantiate' "
                                    f"step)")
        aliases = _child(root, "ConstantAliasList")
        for a in _children(aliases, "ConstantAlias") if aliases is not None else []:
            expr = _child(a, "ConstantAliasExpression")
            kids = list(expr) if expr is not None else []
            if len(kids) != 1:
                raise self.fail(a, f"constant {a.get('Name')!r} has no value")
            self.constants[a.get("Name", "")] = self.constant(kids[0])
        decls = _child(root, "EventDeclList")
        if decls is None:
            raise self.fail(root, "the module has no <EventDeclList>")
        events: dict[str, Event] = {}
        propositions: set[str] = set()
        has_accepting = False
        for d in _children(decls, "EventDecl"):
            name, kind = d.get("Name"), d.get("Kind")
            if not name:
                raise self.fail(d, "an <EventDecl> has no Name")
            if kind not in KINDS:
                raise self.fail(d, f"event {name!r} has unknown kind {kind!r} (known: "
                                   f"{', '.join(KINDS)})")
            if _child(d, "RangeList") is not None:
                raise self.fail(d, f"event {name!r} is an indexed event array: not supported")
            if kind == "PROPOSITION":
                propositions.add(name)
                has_accepting = has_accepting or name == ":accepting"
                continue
            if name in events:
                raise self.fail(d, f"event {name!r} declared twice")
            events[name] = Event(name, controllable=kind == "CONTROLLABLE",
                                 observable=d.get("Observable", "true") != "false")
        comps = _child(root, "ComponentList")
        if comps is None:
            raise self.fail(root, "the module has no <ComponentList>")
        var_els = _children(comps, "VariableComponent")
        self.variables = {v.get("Name", "") for v in var_els}
        variables = {v.name: v for v in (self.variable(el) for el in var_els)}
        components = [self.component(c, events, propositions, has_accepting)
                      for c in _children(comps, "SimpleComponent")]
        if not components and not variables:
            raise self.fail(comps, "the module has no components")
        model = EfaModel(self.path, events, components, variables)
        return model, bool(variables)

    def variable(self, el: ET.Element) -> Variable:
        name = el.get("Name", "")
        rng = _child(el, "VariableRange")
        kids = list(rng) if rng is not None else []
        if len(kids) != 1:
            raise self.fail(el, f"variable {name!r} has no range")
        r = kids[0]
        if local(r) == "BinaryExpression" and r.get("Operator") == "..":
            lo, hi = (self.constant(k) for k in r)
            domain = domain_of_range(lo, hi, self.path, self.doc.line(r), name)
        elif local(r) == "SimpleIdentifier" and r.get("Name", "").lower() == "boolean":
            domain = [0, 1]
        else:
            raise self.fail(r, f"variable {name!r}: only integer ranges lo..hi are "
                               f"supported (enumerations are not)")
        init_el = _child(el, "VariableInitial")
        init = None
        if init_el is not None and len(list(init_el)) == 1:
            init = self.expr(list(init_el)[0])
        marks: list[Expr] = []
        for m in _children(el, "VariableMarking"):
            kids = list(m)
            prop = kids[0].get("Name") if kids and local(kids[0]) == "SimpleIdentifier" else ""
            if prop != ":accepting":
                raise self.fail(m, f"variable {name!r}: marking for {prop!r} is not "
                                   f"supported (only :accepting)")
            marks.extend(self.expr(k) for k in kids[1:])
        return Variable(name, domain, init, None, marks, self.doc.line(el))

    def component(self, c: ET.Element, events: dict[str, Event], propositions: set[str],
                  has_accepting: bool) -> EfaComponent:
        cname, ckind = c.get("Name") or "", c.get("Kind") or ""
        if ckind not in COMPONENT_KINDS:
            raise self.fail(c, f"component {cname!r} has unknown kind {ckind!r} (known: "
                               f"{', '.join(COMPONENT_KINDS)})")
        graph = _child(c, "Graph")
        if graph is None:
            raise self.fail(c, f"component {cname!r} has no <Graph>")
        alphabet: list[str] = []
        blocked = _child(graph, "LabelBlock")
        for i in _children(blocked, "SimpleIdentifier") if blocked is not None else []:
            ev = i.get("Name") or ""
            if ev not in events:
                raise self.fail(i, f"component {cname!r} blocks undeclared event {ev!r}")
            alphabet.append(ev)
        locs: list[str] = []
        initial: list[str] = []
        marked: list[str] = []
        nodes = _child(graph, "NodeList")
        for n in list(nodes) if nodes is not None else []:
            if local(n) == "GroupNode":
                continue  # a drawing aid: its edges are expanded by Waters; refused below
            if local(n) != "SimpleNode":
                raise self.fail(n, f"unexpected <{local(n)}> in the node list")
            sname = n.get("Name")
            if not sname:
                raise self.fail(n, f"a node of {cname!r} has no Name")
            locs.append(sname)
            if n.get("Initial") == "true":
                initial.append(sname)
            props = _child(n, "EventList")
            names = [i.get("Name") for i in _children(props, "SimpleIdentifier")] \
                if props is not None else []
            for p in names:
                if p != ":accepting" and p in propositions:
                    raise self.fail(n, f"node {sname!r} of {cname!r} carries the proposition "
                                       f"{p!r}: only :accepting is supported")
            if ":accepting" in names or not has_accepting:
                marked.append(sname)
        edges: list[EfaEdge] = []
        edge_list = _child(graph, "EdgeList")
        for e in _children(edge_list, "Edge") if edge_list is not None else []:
            src, dst = e.get("Source"), e.get("Target")
            if src is None or dst is None:
                raise self.fail(e, f"an edge of {cname!r} lacks Source or Target")
            for end in (src, dst):
                if end not in locs:
                    raise self.fail(e, f"edge {src} -> {dst} of {cname!r}: {end!r} is not a "
                                       f"node (group nodes are not supported)")
            lb = _child(e, "LabelBlock")
            # Geometry (LabelGeometry, PointGeometry …) places the label in the editor.
            labels = [i for i in list(lb) if not local(i).endswith("Geometry")] \
                if lb is not None else []
            if not labels:
                raise self.fail(e, f"edge {src} -> {dst} of {cname!r} has no event")
            guard, updates = self.guard_actions(e, cname)
            for i in labels:
                if local(i) != "SimpleIdentifier":
                    raise self.fail(i, f"edge {src} -> {dst} of {cname!r}: {local(i)} labels "
                                       f"are not supported")
                ev = i.get("Name") or ""
                if ev not in events:
                    raise self.fail(i, f"edge {src} -> {dst} of {cname!r} uses undeclared "
                                       f"event {ev!r}")
                alphabet.append(ev)
                edges.append(EfaEdge(src, dst, ev, guard, updates, self.doc.line(e)))
        if not initial:
            initial = []  # no initial node: the component's language is empty
        return EfaComponent(cname, ckind, locs, initial, marked, list(dict.fromkeys(alphabet)),
                            edges, self.doc.line(c))

    def guard_actions(self, edge: ET.Element, cname: str) -> tuple[list[Expr], dict[str, Expr]]:
        block = _child(edge, "GuardActionBlock")
        if block is None:
            return [], {}
        guard: list[Expr] = []
        updates: dict[str, Expr] = {}
        g = _child(block, "Guards")
        for el in list(g) if g is not None else []:
            guard.append(self.expr(el))
        a = _child(block, "Actions")
        for el in list(a) if a is not None else []:
            op = el.get("Operator")
            kids = list(el)
            if local(el) != "BinaryExpression" or op not in ("=", "+=", "-=", "*=") or \
                    len(kids) != 2 or local(kids[0]) != "SimpleIdentifier":
                raise self.fail(el, "an action must be 'x = e', 'x += e' or 'x -= e'")
            var = kids[0].get("Name", "")
            if var not in self.variables:
                raise self.fail(el, f"action assigns {var!r}, which is not a variable")
            value = self.expr(kids[1])
            if op != "=":
                value = Binary(op[0], Var(var, self.doc.line(el)), value, self.doc.line(el))
            if var in updates:
                raise self.fail(el, f"edge of {cname!r} assigns {var!r} twice")
            updates[var] = value
        return guard, updates


def wmod_model(text: str, path: str = "<wmod>") -> EfaModel:
    """The module as an EFA model (components, variables, guards and updates), before
    flattening."""
    return _Reader(parse_xml(text, path), path).read()[0]


def parse_wmod(text: str, path: str = "<wmod>") -> Components:
    """All components of a module: name → (kind, automaton), in file order; a module with
    variables is flattened (its variable groups come after the components)."""
    doc = parse_xml(text, path)
    model, has_vars = _Reader(doc, path).read()
    if has_vars or model.has_data:
        return flatten(model).components
    out: Components = {}
    for c in model.components:
        events = [model.events[e] for e in c.alphabet]
        deterministic = len(c.initial) <= 1 and len({(e.source, e.event) for e in c.edges}) \
            == len(c.edges)
        try:
            aut = Automaton([State(s) for s in c.locations], events,
                            _unique([(e.source, e.event, e.target) for e in c.edges]),
                            c.initial[0] if len(c.initial) == 1 else c.initial, c.marked,
                            name=c.name, meta={"kind": c.kind}, deterministic=deterministic)
        except ValidationError as exc:
            raise SpecError(path, c.line, f"component {c.name!r}: {exc.message}") from None
        if c.name in out:
            raise SpecError(path, c.line, f"component {c.name!r} declared twice")
        out[c.name] = (c.kind, aut)
    return out


def _unique(triples: list[tuple[str, str, str]]) -> list[tuple[str, str, str]]:
    return list(dict.fromkeys(triples))  # an edge drawn twice is one transition


def generate_wmod(components: Automaton | Components, module: str | None = None) -> str:
    """Module XML for one automaton (a PLANT, unless its meta says otherwise) or several.
    Names are XML attribute values, so any name XML can hold is represented exactly.

    >>> from des_auv import Automaton
    >>> print(generate_wmod(Automaton(["a&b"], ["go"], [("a&b", "go", "a&b")], "a&b"))
    ...       .splitlines()[4])
    <EventDecl Kind="UNCONTROLLABLE" Name="go"/>
    """
    if isinstance(components, Automaton):
        a = components
        components = {a.name or "automaton": (str(a.meta.get("kind", "PLANT")), a)}
    events: dict[str, Event] = {}
    for _, a in components.values():
        for e in a.event_objects:
            if e.name in events and not events[e.name].same_attributes(e):
                raise DesError(f"event {e.name!r} has different attributes in two components")
            if e.name.startswith(":"):
                raise DesError(f"event name {e.name!r} cannot be written to .wmod: names "
                               "starting with ':' are propositions there")
            events.setdefault(e.name, e)
    name = module or next(iter(components))
    for n in [name, *components]:
        check_xml_name(n, ".wmod")
    for _, a in components.values():
        for s in [*a.states, *a.events]:
            check_xml_name(s, ".wmod")
    out = ['<?xml version="1.0" encoding="UTF-8" standalone="yes"?>',
           f'<Module xmlns="{NS}" xmlns:ns2="{BASE}" Name={attr(name)}>',
           "<EventDeclList>", '<EventDecl Kind="PROPOSITION" Name=":accepting"/>']
    for e in events.values():
        kind = "CONTROLLABLE" if e.controllable else "UNCONTROLLABLE"
        obs = "" if e.observable else ' Observable="false"'
        out.append(f'<EventDecl Kind="{kind}" Name={attr(e.name)}{obs}/>')
    out += ["</EventDeclList>", "<ComponentList>"]
    for cname, (kind, a) in components.items():
        ckind = kind if kind in COMPONENT_KINDS else "SPEC" if kind == "REQUIREMENT" \
            else "PLANT"
        out += [f'<SimpleComponent Kind="{ckind}" Name={attr(cname)}>', "<Graph>"]
        qs = [attr(s) for s in a.states]
        es = [attr(e) for e in a.events]
        on_edges = set(a.ev.tolist())
        unused = [i for i in range(a.n_events) if i not in on_edges]
        if unused:
            out.append("<LabelBlock>" + "".join(f"<SimpleIdentifier Name={es[i]}/>"
                                                 for i in unused) + "</LabelBlock>")
        out.append("<NodeList>")
        initial = set(a.initial_states.tolist())
        for q in range(a.n_states):
            init = ' Initial="true"' if q in initial else ""
            if a.marked_mask[q]:
                out.append(f"<SimpleNode Name={qs[q]}{init}><EventList>"
                           '<SimpleIdentifier Name=":accepting"/></EventList></SimpleNode>')
            else:
                out.append(f"<SimpleNode Name={qs[q]}{init}/>")
        out.append("</NodeList>")
        out.append("<EdgeList>")
        for s, e, d in zip(a.src.tolist(), a.ev.tolist(), a.dst.tolist(), strict=True):
            out.append(f"<Edge Source={qs[s]} Target={qs[d]}><LabelBlock><SimpleIdentifier "
                       f"Name={es[e]}/></LabelBlock></Edge>")
        out += ["</EdgeList>", "</Graph>", "</SimpleComponent>"]
    out += ["</ComponentList>", "</Module>", ""]
    return "\n".join(out)


def _sniff(text: str) -> bool:
    return "<Module" in text.lstrip()[:2000]


FORMAT = Format(
    "wmod", "Waters/Supremica module (.wmod)", (".wmod",),
    frozenset({Carry.NAME, Carry.OBSERVABILITY, Carry.STATE_ORDER, Carry.NO_INITIAL,
               Carry.NONDETERMINISM,
               Carry.INITIAL_STATES, Carry.UNUSED_EVENTS}),
    parse_wmod, generate_wmod, _sniff, text_limit=MAX_XML_BYTES)
