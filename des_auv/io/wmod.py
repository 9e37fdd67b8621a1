"""Waters / Supremica module files (.wmod): XML with event declarations and components.

The module schema (http://waters.sourceforge.net/xsd/module): ``<EventDeclList>`` holds
``<EventDecl Kind="CONTROLLABLE|UNCONTROLLABLE|PROPOSITION" Name=… [Observable="false"]>``;
each ``<SimpleComponent Kind="PLANT|SPEC|SUPERVISOR|PROPERTY" Name=…>`` has a ``<Graph>``
with an optional ``<LabelBlock>`` (events the component blocks: in its alphabet but on
no edge), ``<NodeList>`` of ``<SimpleNode Name=… Initial="true">`` — marked when its
``<EventList>`` holds the proposition ``:accepting`` — and ``<EdgeList>`` of
``<Edge Source=… Target=…>`` labelled by one or more events.  When a module declares no
``:accepting`` proposition, every state is marked (the Waters convention).

A module may hold several components: ``load("m.wmod#name")`` picks one;
:func:`read_wmod_components` gives them all.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

from ..automaton import Automaton, Event, State
from ..errors import DesError, SpecError, ValidationError

__all__ = ["read_wmod", "read_wmod_components", "parse_wmod", "generate_wmod", "write_wmod"]

NS = "http://waters.sourceforge.net/xsd/module"
BASE = "http://waters.sourceforge.net/xsd/base"
KINDS = ("CONTROLLABLE", "UNCONTROLLABLE", "PROPOSITION")
COMPONENT_KINDS = ("PLANT", "SPEC", "SUPERVISOR", "PROPERTY")


def _tag(el: ET.Element) -> str:
    return el.tag.split("}", 1)[-1]


def _children(el: ET.Element, name: str) -> list[ET.Element]:
    return [c for c in el if _tag(c) == name]


def _child(el: ET.Element, name: str) -> ET.Element | None:
    got = _children(el, name)
    return got[0] if got else None


_NAMED = re.compile(r'<(\w+)\b[^>]*?\bName="([^"]*)"')


def _line_index(text: str) -> dict[object, int]:
    """Where each ``<Tag … Name="x"`` first appears — keyed by (tag, name) and by name —
    for error lines (ElementTree keeps none)."""
    out: dict[object, int] = {}
    for i, line in enumerate(text.splitlines(), 1):
        for m in _NAMED.finditer(line):
            out.setdefault((m.group(1), m.group(2)), i)
            out.setdefault(m.group(2), i)
    return out


def parse_wmod(text: str, path: str = "<wmod>") -> dict[str, tuple[str, Automaton]]:
    """All components of a module: name → (kind, automaton), in file order."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        line = exc.position[0] if hasattr(exc, "position") else None
        msg = str(exc).split(":")[0]
        raise SpecError(path, line, f"invalid XML: {msg}") from None
    lines = _line_index(text)

    def fail(name: object, msg: str) -> SpecError:
        return SpecError(path, lines.get(name or "", None), msg)

    def comp(cname: str) -> tuple[str, str]:
        return ("SimpleComponent", cname)

    if _tag(root) != "Module":
        raise SpecError(path, 1, f"expected a <Module> element, found <{_tag(root)}>")
    decls = _child(root, "EventDeclList")
    if decls is None:
        raise fail(None, "the module has no <EventDeclList>")
    events: dict[str, Event] = {}
    has_accepting = False
    for d in _children(decls, "EventDecl"):
        name, kind = d.get("Name"), d.get("Kind")
        if not name:
            raise fail(None, "an <EventDecl> has no Name")
        if kind not in KINDS:
            raise fail(("EventDecl", name), f"event {name!r} has unknown kind {kind!r} (known: "
                             f"{', '.join(KINDS)})")
        if kind == "PROPOSITION":
            if name == ":accepting":
                has_accepting = True
            continue
        if name in events:
            raise fail(("EventDecl", name), f"event {name!r} declared twice")
        events[name] = Event(name, controllable=kind == "CONTROLLABLE",
                             observable=d.get("Observable", "true") != "false")
    comps = _child(root, "ComponentList")
    if comps is None:
        raise fail(None, "the module has no <ComponentList>")
    out: dict[str, tuple[str, Automaton]] = {}
    for c in _children(comps, "SimpleComponent"):
        cname, ckind = c.get("Name") or "", c.get("Kind") or ""
        if ckind not in COMPONENT_KINDS:
            raise fail(comp(cname), f"component {cname!r} has unknown kind {ckind!r} (known: "
                              f"{', '.join(COMPONENT_KINDS)})")
        graph = _child(c, "Graph")
        if graph is None:
            raise fail(comp(cname), f"component {cname!r} has no <Graph>")
        used: list[str] = []
        blocked = _child(graph, "LabelBlock")
        if blocked is not None:
            used.extend(i.get("Name") or "" for i in _children(blocked, "SimpleIdentifier"))
        states: list[State] = []
        initial: list[str] = []
        marked: list[str] = []
        nodes = _child(graph, "NodeList")
        for n in _children(nodes, "SimpleNode") if nodes is not None else []:
            sname = n.get("Name")
            if not sname:
                raise fail(comp(cname), f"a node of {cname!r} has no Name")
            states.append(State(sname))
            if n.get("Initial") == "true":
                initial.append(sname)
            props = _child(n, "EventList")
            names = [i.get("Name") for i in _children(props, "SimpleIdentifier")] \
                if props is not None else []
            if ":accepting" in names or not has_accepting:
                marked.append(sname)
        trans: list[tuple[str, str, str]] = []
        edges = _child(graph, "EdgeList")
        for e in _children(edges, "Edge") if edges is not None else []:
            src, dst = e.get("Source"), e.get("Target")
            if src is None or dst is None:
                raise fail(comp(cname), f"an edge of {cname!r} lacks Source or Target")
            lb = _child(e, "LabelBlock")
            labels = [i.get("Name") or "" for i in _children(lb, "SimpleIdentifier")] \
                if lb is not None else []
            if not labels:
                raise fail(src, f"edge {src} -> {dst} of {cname!r} has no event")
            for ev in labels:
                if ev not in events:
                    raise fail(ev, f"edge {src} -> {dst} of {cname!r} uses undeclared event "
                                   f"{ev!r}")
                used.append(ev)
                trans.append((src, ev, dst))
        if not initial:
            raise fail(comp(cname), f"component {cname!r} has no initial state")
        if len(initial) > 1:
            raise fail(("SimpleNode", initial[1]),
                       f"component {cname!r} has {len(initial)} initial states {initial} "
                       f"(exactly one is allowed)")
        alphabet = [events[e] for e in events if e in set(used)]
        try:
            aut = Automaton(states, alphabet, trans, initial[0], marked, name=cname,
                            meta={"kind": ckind})
        except ValidationError as exc:
            raise fail(comp(cname), f"component {cname!r}: {exc.message}") from None
        out[cname] = (ckind, aut)
    if not out:
        raise fail(None, "the module has no components")
    return out


def read_wmod_components(path: str | Path) -> dict[str, tuple[str, Automaton]]:
    from .spec import _read_text

    return parse_wmod(_read_text(path), str(path))


def read_wmod(path: str | Path, component: str | None = None) -> Automaton:
    """One component of a module: the named one, or the only one."""
    return _pick(read_wmod_components(path), str(path), component)


def _pick(comps: dict[str, tuple[str, Automaton]], path: str, component: str | None
          ) -> Automaton:
    if component is None:
        if len(comps) > 1:
            raise DesError(f"{path}: the file holds {len(comps)} components "
                           f"({', '.join(comps)}); name one as {path}#{next(iter(comps))}")
        return next(iter(comps.values()))[1]
    if component not in comps:
        raise DesError(f"{path}: no component {component!r} (components: "
                       f"{', '.join(comps)})")
    return comps[component][1]


def generate_wmod(components: Automaton | dict[str, tuple[str, Automaton]],
                  module: str | None = None) -> str:
    """Module XML for one automaton (a PLANT, unless its meta says otherwise) or several."""
    if isinstance(components, Automaton):
        a = components
        components = {a.name or "automaton": (str(a.meta.get("kind", "PLANT")), a)}
    events: dict[str, Event] = {}
    for _, a in components.values():
        for e in a.event_objects:
            if e.name in events and not events[e.name].same_attributes(e):
                raise DesError(f"event {e.name!r} has different attributes in two components")
            events.setdefault(e.name, e)
    name = module or next(iter(components))
    root = ET.Element("Module", {"Name": name, "xmlns": NS, "xmlns:ns2": BASE})
    decl = ET.SubElement(root, "EventDeclList")
    ET.SubElement(decl, "EventDecl", {"Kind": "PROPOSITION", "Name": ":accepting"})
    for e in events.values():
        attrs = {"Kind": "CONTROLLABLE" if e.controllable else "UNCONTROLLABLE",
                 "Name": e.name}
        if not e.observable:
            attrs["Observable"] = "false"
        ET.SubElement(decl, "EventDecl", attrs)
    clist = ET.SubElement(root, "ComponentList")
    for cname, (kind, a) in components.items():
        comp = ET.SubElement(clist, "SimpleComponent", {"Kind": kind, "Name": cname})
        graph = ET.SubElement(comp, "Graph")
        on_edges = set(a.events[e] for e in set(a.ev.tolist()))
        unused = [e for e in a.events if e not in on_edges]
        if unused:
            lb = ET.SubElement(graph, "LabelBlock")
            for name in unused:
                ET.SubElement(lb, "SimpleIdentifier", {"Name": name})
        nodes = ET.SubElement(graph, "NodeList")
        marked = a.marked
        for s in a.states:
            attrs = {"Name": s}
            if s == a.initial:
                attrs["Initial"] = "true"
            node = ET.SubElement(nodes, "SimpleNode", attrs)
            if s in marked:
                el = ET.SubElement(node, "EventList")
                ET.SubElement(el, "SimpleIdentifier", {"Name": ":accepting"})
        edges = ET.SubElement(graph, "EdgeList")
        for s, ev, d in a.transitions:
            edge = ET.SubElement(edges, "Edge", {"Source": s, "Target": d})
            lb = ET.SubElement(edge, "LabelBlock")
            ET.SubElement(lb, "SimpleIdentifier", {"Name": ev})
    ET.indent(root)
    return ('<?xml version="1.0" encoding="UTF-8" standalone="yes"?>\n'
            + ET.tostring(root, encoding="unicode") + "\n")


def write_wmod(aut: Automaton, path: str | Path) -> None:
    Path(path).write_text(generate_wmod(aut), encoding="utf-8")
