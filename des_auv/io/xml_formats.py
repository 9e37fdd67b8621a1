"""XML flavours: libFAUDES's XML generator format (``System.XWrite``, read when a .gen
file starts with ``<?xml``) and UltraDES's automaton XML (.xml).

libFAUDES XML: ``<Generator name=… ftype="System">`` with ``<Alphabet>`` of
``<Event name=…>`` (``<Controllable/>``, ``<Unobservable/>`` children), ``<StateSet>`` of
``<State id=… name=…>`` (``<Initial/>``, ``<Marked/>``) and ``<TransitionRelation>`` of
``<Transition x1=… event=… x2=…>`` by state id.

UltraDES: ``<Automaton Name=…>`` with ``<States>`` (``Name``, ``Marking="Marked|Unmarked"``,
positional ``Id``), ``<InitialState Id=…>``, ``<Events>`` (``Controllability=
"Controllable|Uncontrollable"``) and ``<Transitions Origin Trigger Destination>`` by id.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

from ..automaton import Automaton, Event
from ..errors import SpecError, ValidationError

__all__ = ["parse_faudes_xml", "parse_ultrades", "generate_ultrades", "write_ultrades"]


def _root(text: str, path: str) -> ET.Element:
    # The text is already decoded: drop an XML declaration (and its encoding) first.
    body = re.sub(r"^\s*<\?xml[^>]*\?>", lambda m: "\n" * m.group(0).count("\n"), text)
    try:
        return ET.fromstring(body)
    except ET.ParseError as exc:
        line = exc.position[0] if hasattr(exc, "position") else None
        raise SpecError(path, line, f"invalid XML: {str(exc).split(':')[0]}") from None


def _build(path: str, name: str, states: list[str], events: list[Event],
           trans: list[tuple[str, str, str]], initial: list[str], marked: list[str]
           ) -> Automaton:
    if not initial:
        raise SpecError(path, None, "no initial state")
    if len(initial) > 1:
        raise SpecError(path, None, f"{len(initial)} initial states {initial} (exactly one is "
                                    "allowed)")
    try:
        return Automaton(states, events, trans, initial[0], marked, name=name)
    except ValidationError as exc:
        raise SpecError(path, None, exc.message) from None


def parse_faudes_xml(text: str, path: str = "<gen>") -> Automaton:
    root = _root(text, path)
    if root.tag != "Generator":
        raise SpecError(path, None, f"expected <Generator>, found <{root.tag}>")
    events = []
    alpha = root.find("Alphabet")
    for e in (alpha.findall("Event") if alpha is not None else []):
        name = e.get("name")
        if not name:
            raise SpecError(path, None, "an <Event> has no name")
        events.append(Event(name, controllable=e.find("Controllable") is not None,
                            observable=e.find("Unobservable") is None))
    ids: dict[str, str] = {}
    states, initial, marked = [], [], []
    sset = root.find("StateSet")
    for s in (sset.findall("State") if sset is not None else []):
        sid = s.get("id") or ""
        name = s.get("name") or sid
        ids[sid] = name
        states.append(name)
        if s.find("Initial") is not None:
            initial.append(name)
        if s.find("Marked") is not None:
            marked.append(name)
    trans = []
    rel = root.find("TransitionRelation")
    for t in (rel.findall("Transition") if rel is not None else []):
        x1, label, x2 = t.get("x1"), t.get("event"), t.get("x2")
        if x1 not in ids or x2 not in ids:
            raise SpecError(path, None, f"transition refers to unknown state id "
                                        f"{x1 if x1 not in ids else x2!r}")
        trans.append((ids[x1], label or "", ids[x2]))
    return _build(path, root.get("name") or Path(path).stem, states, events, trans, initial,
                  marked)


def parse_ultrades(text: str, path: str = "<xml>") -> Automaton:
    root = _root(text, path)
    if root.tag != "Automaton":
        raise SpecError(path, None, f"expected an UltraDES <Automaton>, found <{root.tag}>")
    sid: dict[str, str] = {}
    states, marked = [], []
    for s in root.iter("State"):
        name, i = s.get("Name"), s.get("Id")
        if name is None or i is None:
            raise SpecError(path, None, "a <State> needs Name and Id")
        m = s.get("Marking", "Unmarked")
        if m not in ("Marked", "Unmarked"):
            raise SpecError(path, None, f"state {name!r}: Marking must be Marked or Unmarked, "
                                        f"not {m!r}")
        sid[i] = name
        states.append(name)
        if m == "Marked":
            marked.append(name)
    eid: dict[str, str] = {}
    events = []
    for e in root.iter("Event"):
        name, i = e.get("Name"), e.get("Id")
        c = e.get("Controllability", "Uncontrollable")
        if name is None or i is None:
            raise SpecError(path, None, "an <Event> needs Name and Id")
        if c not in ("Controllable", "Uncontrollable"):
            raise SpecError(path, None, f"event {name!r}: Controllability must be "
                                        f"Controllable or Uncontrollable, not {c!r}")
        eid[i] = name
        events.append(Event(name, controllable=c == "Controllable"))
    init = root.find("InitialState")
    initial = [sid[init.get("Id", "")]] if init is not None and init.get("Id") in sid else []
    trans = []
    for t in root.iter("Transition"):
        o, g, d = t.get("Origin"), t.get("Trigger"), t.get("Destination")
        for what, v, table in (("state", o, sid), ("event", g, eid), ("state", d, sid)):
            if v not in table:
                raise SpecError(path, None, f"transition refers to unknown {what} id {v!r}")
        trans.append((sid[o or ""], eid[g or ""], sid[d or ""]))
    return _build(path, root.get("Name") or Path(path).stem, states, events, trans, initial,
                  marked)


def generate_ultrades(aut: Automaton) -> str:
    root = ET.Element("Automaton", {"Name": aut.name or "automaton"})
    order = [aut.initial_index] + [q for q in range(aut.n_states) if q != aut.initial_index]
    num = {q: i for i, q in enumerate(order)}
    st = ET.SubElement(root, "States")
    for q in order:
        ET.SubElement(st, "State", {"Name": aut.states[q], "Marking": "Marked" if
                                    aut.marked_mask[q] else "Unmarked", "Id": str(num[q])})
    ET.SubElement(root, "InitialState", {"Id": "0"})
    ev = ET.SubElement(root, "Events")
    for i, e in enumerate(aut.event_objects):
        ET.SubElement(ev, "Event", {"Name": e.name, "Controllability": "Controllable" if
                                    e.controllable else "Uncontrollable", "Id": str(i)})
    tr = ET.SubElement(root, "Transitions")
    for s, e, d in zip(aut.src.tolist(), aut.ev.tolist(), aut.dst.tolist(), strict=True):
        ET.SubElement(tr, "Transition", {"Origin": str(num[s]), "Trigger": str(e),
                                         "Destination": str(num[d])})
    ET.indent(root)
    return ET.tostring(root, encoding="unicode") + "\n"


def write_ultrades(aut: Automaton, path: str | Path) -> None:
    Path(path).write_text(generate_ultrades(aut), encoding="utf-8")
