"""UltraDES's automaton XML (.xml).

``<Automaton Name=…>`` with ``<States>`` (``Name``, ``Marking="Marked|Unmarked"``,
positional ``Id``), ``<InitialState Id=…>``, ``<Events>`` (``Controllability=
"Controllable|Uncontrollable"``) and ``<Transitions Origin Trigger Destination>`` by id.
Names are attribute values: any name XML can hold is represented exactly.  UltraDES
automata are deterministic with one initial state and carry no observability.

(libFAUDES's XML generator format is read by :mod:`des_auv.io.gen`, from ``.gen`` files.)
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..automaton import Automaton, Event
from ..errors import DesError, SpecError, ValidationError
from ..limits import MAX_XML_BYTES
from .format import Carry, Format
from .xmlsafe import attr, check_xml_name, local, parse_xml

__all__ = ["parse_ultrades", "generate_ultrades", "FORMAT"]


def parse_ultrades(text: str, path: str = "<xml>") -> Automaton:
    doc = parse_xml(text, path)
    root = doc.root
    if local(root) != "Automaton":
        raise SpecError(path, doc.line(root), f"expected an UltraDES <Automaton>, found "
                                              f"<{local(root)}>")
    sid: dict[str, str] = {}
    states, marked = [], []
    for s in root.iter("State"):
        name, i = s.get("Name"), s.get("Id")
        if name is None or i is None:
            raise SpecError(path, doc.line(s), "a <State> needs Name and Id")
        m = s.get("Marking", "Unmarked")
        if m not in ("Marked", "Unmarked"):
            raise SpecError(path, doc.line(s), f"state {name!r}: Marking must be Marked or "
                                               f"Unmarked, not {m!r}")
        if i in sid:
            raise SpecError(path, doc.line(s), f"state id {i!r} appears twice")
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
            raise SpecError(path, doc.line(e), "an <Event> needs Name and Id")
        if c not in ("Controllable", "Uncontrollable"):
            raise SpecError(path, doc.line(e), f"event {name!r}: Controllability must be "
                                               f"Controllable or Uncontrollable, not {c!r}")
        eid[i] = name
        events.append(Event(name, controllable=c == "Controllable"))
    init = root.find("InitialState")
    if states and (init is None or init.get("Id") not in sid):
        raise SpecError(path, doc.line(init) if init is not None else None,
                        "no initial state (<InitialState Id=…> naming a state)")
    initial = sid[init.get("Id", "")] if states and init is not None else None
    trans = []
    for t in root.iter("Transition"):
        o, g, d = t.get("Origin"), t.get("Trigger"), t.get("Destination")
        for what, v, table in (("state", o, sid), ("event", g, eid), ("state", d, sid)):
            if v not in table:
                raise SpecError(path, doc.line(t), f"transition refers to unknown {what} id "
                                                   f"{v!r}")
        trans.append((sid[o or ""], eid[g or ""], sid[d or ""]))
    name = root.get("Name") or Path(path).stem
    if not states:
        return Automaton.empty(events, name)
    try:
        return Automaton(states, events, trans, initial, marked, name=name)
    except ValidationError as exc:
        raise SpecError(path, None, exc.message) from None


def generate_ultrades(aut: Automaton) -> str:
    if aut.n_states == 0:
        raise DesError(f"{aut.name or 'the automaton'}: UltraDES XML cannot hold the empty "
                       f"automaton (it needs an initial state)")
    for s in [*aut.states, *aut.events, aut.name]:
        check_xml_name(s, "UltraDES XML")
    init = aut.initial_index
    order = [init] + [q for q in range(aut.n_states) if q != init]
    num = np.empty(aut.n_states, dtype=np.int64)
    num[order] = np.arange(aut.n_states)
    out = [f"<Automaton Name={attr(aut.name or 'automaton')}>", "  <States>"]
    names, marked = aut.states, aut.marked_mask
    for q in order:
        mk = "Marked" if marked[q] else "Unmarked"
        out.append(f'    <State Name={attr(names[q])} Marking="{mk}" Id="{num[q]}"/>')
    out += ["  </States>", '  <InitialState Id="0"/>', "  <Events>"]
    for i, e in enumerate(aut.event_objects):
        c = "Controllable" if e.controllable else "Uncontrollable"
        out.append(f'    <Event Name={attr(e.name)} Controllability="{c}" Id="{i}"/>')
    out += ["  </Events>", "  <Transitions>"]
    ns, nd = num[aut.src].tolist(), num[aut.dst].tolist()
    for s, e, d in zip(ns, aut.ev.tolist(), nd, strict=True):
        out.append(f'    <Transition Origin="{s}" Trigger="{e}" Destination="{d}"/>')
    out += ["  </Transitions>", "</Automaton>", ""]
    return "\n".join(out)


def _sniff(text: str) -> bool:
    return "<Automaton" in text.lstrip()[:2000]


FORMAT = Format(
    "xml", "UltraDES automaton XML (.xml)", (".xml",),
    frozenset({Carry.NAME, Carry.UNUSED_EVENTS}), parse_ultrades, generate_ultrades, _sniff,
    text_limit=MAX_XML_BYTES,
    kept_otherwise={Carry.STATE_ORDER: "the initial state is written first"})
