"""The des-auv spec format: an automaton as YAML (or JSON) data.

The format is described by the JSON Schema ``specs/schema/automaton.schema.json``
(draft 2020-12) so that editors can validate it; this loader checks the same rules
itself — one small function per section, built from :mod:`des_auv.io.located`'s rules —
so that every error names its file and line::

    name: machine
    states: [idle, {id: busy, label: working}]
    events:
      - {id: a, controllable: true, reason: the operator starts the machine}
      - b
    transitions:
      - [idle, a, busy]
      - [busy, b, idle]
    initial: idle                        # null: no initial state (an empty language)
    # deterministic: false               # admits nondeterminism (and several initial)
    marked: [idle]
    progress: {events: [], states: []}   # optional: what counts as progress

JSON files are read by the same parser (JSON is a subset of YAML 1.2 for such data),
so their errors carry line numbers too.
"""

from __future__ import annotations

import itertools
import json
import re
from pathlib import Path
from typing import Any

import numpy as np

from ..automaton import Automaton, Event, Progress, State
from ..errors import SpecError, ValidationError
from ..limits import MAX_EVENTS, MAX_STATES, MAX_TRANSITIONS, MAX_YAML_BYTES
from .format import Carry, Format
from .located import Checker, LocatedList, LocatedMap, line_of, load_located, plain, type_name

__all__ = ["parse_spec", "generate_spec", "spec_dict", "FORMAT", "JSON_FORMAT"]

TOP_KEYS = ("name", "description", "states", "events", "transitions", "initial", "marked",
            "progress", "meta", "deterministic")
STATE_KEYS = ("id", "label")
EVENT_KEYS = ("id", "label", "controllable", "observable", "reason")
PROGRESS_KEYS = ("events", "states", "reason")
_PLAIN_EVENT_KEYS = frozenset({"id", "controllable", "observable"})


# ------------------------------------------------------------------ one rule per section
def _states(ck: Checker, doc: LocatedMap) -> tuple[list[str | State], LocatedList]:
    seq = ck.sequence(doc, "states", "states", max_items=MAX_STATES)
    if all(type(x) is str for x in seq):  # the common case: plain names, in one pass
        return list(seq), seq
    out: list[str | State] = []
    for i, item in enumerate(seq):
        if isinstance(item, LocatedMap):
            ck.keys(item, STATE_KEYS, (), f"state {i + 1}")
            if "id" not in item:
                raise ck.fail(seq, f"state {i + 1} has no 'id'", i)
            label = ck.string(item, "label", "state label") if "label" in item else None
            out.append(State(ck.string(item, "id", "state id"), label))
        else:
            out.append(State(ck.string(seq, i, "a state")))
    return out, seq


def _events(ck: Checker, doc: LocatedMap) -> tuple[list[Event], LocatedList]:
    seq = ck.sequence(doc, "events", "events", max_items=MAX_EVENTS)
    plain_events = _plain_events(seq)
    if plain_events is not None:
        return plain_events, seq
    out: list[Event] = []
    for i, item in enumerate(seq):
        if not isinstance(item, LocatedMap):
            out.append(Event(ck.string(seq, i, "an event")))
            continue
        ck.keys(item, EVENT_KEYS, (), f"event {i + 1}")
        if "id" not in item:
            raise ck.fail(seq, f"event {i + 1} has no 'id'", i)
        out.append(Event(
            ck.string(item, "id", "event id"),
            controllable=(ck.boolean(item, "controllable", "controllable")
                          if "controllable" in item else False),
            observable=(ck.boolean(item, "observable", "observable")
                        if "observable" in item else True),
            label=ck.string(item, "label", "event label") if "label" in item else None,
            reason=ck.string(item, "reason", "reason") if "reason" in item else None,
        ))
    return out, seq


def _plain_events(seq: LocatedList) -> list[Event] | None:
    """Events given as names and flags only (as des-auv writes them), checked a column
    at a time; None when some item needs the item-by-item rules."""
    if not set(map(type, seq)) <= {LocatedMap} or \
            not _PLAIN_EVENT_KEYS.issuperset(itertools.chain.from_iterable(seq)):
        return None
    ids = [x.get("id") for x in seq]
    ctrl = [x.get("controllable", False) for x in seq]
    obs = [x.get("observable", True) for x in seq]
    if not (set(map(type, ids)) <= {str} and set(map(type, ctrl)) <= {bool}
            and set(map(type, obs)) <= {bool}):
        return None
    return list(map(Event, ids, ctrl, obs))


def _transitions(ck: Checker, doc: LocatedMap) -> tuple[list[tuple[str, str, str]],
                                                       LocatedList]:
    seq = ck.sequence(doc, "transitions", "transitions", max_items=MAX_TRANSITIONS)
    if set(map(type, seq)) <= {LocatedList} and set(map(len, seq)) <= {3} and \
            set(map(type, itertools.chain.from_iterable(seq))) <= {str}:
        return seq, seq  # the common case: three names each, checked a column at a time
    out: list[tuple[str, str, str]] = []
    for i, item in enumerate(seq):
        if not isinstance(item, list) or len(item) != 3:
            shown = type_name(item) if not isinstance(item, list) else plain(item)
            raise ck.fail(seq, f"a transition must be a list [source, event, target], "
                               f"not {shown}", i)
        s, e, d = (ck.string(item, j, "a transition's entry") for j in range(3))
        out.append((s, e, d))
    return out, seq


def _initial(ck: Checker, doc: LocatedMap, deterministic: bool) -> str | list[str] | None:
    if "initial" not in doc:
        raise ck.fail(doc.line, "no initial state (give exactly one with 'initial:', or "
                                "'initial: null' for none)")
    v = doc["initial"]
    if v is None:
        return None
    if isinstance(v, list):
        inits = ck.names(doc, "initial", "initial")
        if len(inits) > 1 and deterministic:
            raise ck.fail(doc, f"{len(inits)} initial states {inits} (exactly one is "
                               f"allowed; declare 'deterministic: false' for several)",
                          "initial")
        return inits if len(inits) > 1 else inits[0] if inits else None
    return ck.string(doc, "initial", "initial")


def _progress(ck: Checker, doc: LocatedMap, meta: dict[str, Any]) -> Progress | None:
    if "progress" not in doc:
        return None
    p = doc["progress"]
    if not isinstance(p, LocatedMap):
        raise ck.fail(doc, "progress must be a mapping with 'events' and/or 'states'",
                      "progress")
    ck.keys(p, PROGRESS_KEYS, (), "progress")
    pe = ck.names(p, "events", "progress events") if "events" in p else []
    ps = ck.names(p, "states", "progress states") if "states" in p else []
    if "reason" in p:
        meta["progress_reason"] = ck.string(p, "reason", "progress reason")
    return Progress(frozenset(pe), frozenset(ps))


def _meta(ck: Checker, doc: LocatedMap) -> dict[str, Any]:
    meta: dict[str, Any] = {}
    if "description" in doc:
        meta["description"] = ck.string(doc, "description", "description")
    if "meta" in doc:
        meta["meta"] = plain(ck.mapping(doc, "meta", "meta"))
    return meta


def parse_spec(text: str, path: str = "<spec>") -> Automaton:
    """Parse spec text (YAML or JSON) into a validated :class:`Automaton`.

    >>> a = parse_spec("states: [p, q]\\nevents: [x]\\ntransitions: [[p, x, q]]\\n"
    ...                "initial: p\\nmarked: [q]\\n", "m.yaml")
    >>> a.transitions
    [('p', 'x', 'q')]
    >>> parse_spec("states: [p]\\nevents: []\\ntransitions: [[p, y, p]]\\ninitial: p\\n",
    ...            "m.yaml")
    Traceback (most recent call last):
    des_auv.errors.SpecError: m.yaml:3: transition uses unknown event 'y'
    """
    ck = Checker(path)
    doc = load_located(text, path)
    if not isinstance(doc, LocatedMap):
        raise ck.fail(getattr(doc, "line", 1),
                      f"a spec must be a mapping with states, events and transitions, "
                      f"not {type_name(doc)}")
    ck.keys(doc, TOP_KEYS, (), "the spec")
    for req in ("states", "events", "transitions"):
        if req not in doc:
            raise ck.fail(doc.line, f"missing required key {req!r}")
    name = ck.string(doc, "name", "name") if "name" in doc else Path(path).stem
    meta = _meta(ck, doc)
    states, sseq = _states(ck, doc)
    events, eseq = _events(ck, doc)
    triples, tseq = _transitions(ck, doc)
    deterministic = ck.boolean(doc, "deterministic", "deterministic") \
        if "deterministic" in doc else True
    initial = _initial(ck, doc, deterministic)
    if "marked" in doc:
        marked, mseq = ck.names(doc, "marked", "marked"), doc["marked"]
    else:
        marked, mseq = [], None
    progress = _progress(ck, doc, meta)
    try:
        return Automaton(states, events, triples, initial, marked, name=name,
                         progress=progress, meta=meta, deterministic=deterministic)
    except ValidationError as exc:
        i = exc.index or 0
        where: dict[str, Any] = {"state": (sseq, i), "event": (eseq, i),
                                 "transition": (tseq, i), "initial": (doc, "initial"),
                                 "marked": (mseq, i) if isinstance(mseq, LocatedList)
                                 else (doc, "marked"),
                                 "progress": (doc, "progress")}
        line = line_of(*where[exc.kind]) if exc.kind in where else None
        raise SpecError(path, line, exc.message) from None


def spec_dict(aut: Automaton) -> dict[str, Any]:
    """The automaton as plain spec data (what the YAML and JSON writers emit)."""
    out: dict[str, Any] = {"name": aut.name}
    if "description" in aut.meta:
        out["description"] = aut.meta["description"]
    states: list[Any] = []
    for s, lb in zip(aut.states, aut.state_labels, strict=True):
        states.append({"id": s, "label": lb} if lb is not None else s)
    out["states"] = states
    events: list[Any] = []
    for e in aut.event_objects:
        d: dict[str, Any] = {"id": e.name}
        if e.label is not None:
            d["label"] = e.label
        d["controllable"] = e.controllable
        if not e.observable:
            d["observable"] = False
        if e.reason is not None:
            d["reason"] = e.reason
        events.append(d)
    out["events"] = events
    out["transitions"] = [list(t) for t in aut.transitions]
    inits = aut.initial_names
    out["initial"] = None if not inits else inits[0] if len(inits) == 1 else inits
    if not aut.deterministic:
        out["deterministic"] = False
    states_ = aut.states
    out["marked"] = [states_[i] for i in np.flatnonzero(aut.marked_mask).tolist()]
    if aut.progress is not None:
        p: dict[str, Any] = {"events": sorted(aut.progress.events),
                             "states": sorted(aut.progress.states)}
        if "progress_reason" in aut.meta:
            p["reason"] = aut.meta["progress_reason"]
        out["progress"] = p
    if "meta" in aut.meta:
        out["meta"] = aut.meta["meta"]
    return out


_PLAIN = re.compile(r"[A-Za-z_][A-Za-z0-9_.\-]*")
_RESERVED = frozenset([
    "y", "Y", "yes", "Yes", "YES", "n", "N", "no", "No", "NO", "true", "True", "TRUE",
    "false", "False", "FALSE", "on", "On", "ON", "off", "Off", "OFF", "null", "Null", "NULL"])


def yaml_scalar(v: Any) -> str:
    """A YAML scalar that reads back as exactly ``v``: plain where that is safe, else
    double-quoted with escapes (control characters, line separators, the BOM)."""
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return json.dumps(v)
    text = str(v)
    if _PLAIN.fullmatch(text) and text not in _RESERVED:
        return text
    out = ['"']
    for ch in text:
        o = ord(ch)
        if ch in '"\\':
            out.append("\\" + ch)
        elif o < 0x20 or 0x7F <= o <= 0x9F or o in (0x2028, 0x2029, 0xFEFF) or \
                0xD800 <= o <= 0xDFFF:
            out.append(f"\\u{o:04x}")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def _flow(items: Any) -> str:
    if isinstance(items, dict):
        return "{" + ", ".join(f"{yaml_scalar(k)}: {_flow(v)}" for k, v in items.items()) + "}"
    if isinstance(items, (list, tuple)):
        return "[" + ", ".join(_flow(x) for x in items) + "]"
    return yaml_scalar(items)


def _block(key: str, items: list[Any], flow_up_to: int = 12) -> list[str]:
    if not items:
        return [f"{key}: []"]
    if len(items) <= flow_up_to and all(not isinstance(x, (dict, list)) for x in items):
        return [f"{key}: {_flow(items)}"]
    return [f"{key}:", *(f"- {_flow(x)}" for x in items)]


def _yaml_text(data: dict[str, Any]) -> str:
    """Spec data as YAML, written directly (a million states in a second; PyYAML's
    emitter takes minutes): block lists of flow items."""
    lines: list[str] = []
    for key, v in data.items():
        if key in ("states", "events", "transitions", "marked"):
            lines += _block(key, v)
        elif key == "meta":
            lines.append("meta: " + _flow(v))
        elif isinstance(v, dict):
            lines.append(f"{key}: {_flow(v)}")
        elif isinstance(v, list):
            lines += _block(key, v)
        else:
            lines.append(f"{key}: {yaml_scalar(v)}")
    return "\n".join(lines) + "\n"


def generate_spec(aut: Automaton, fmt: str = "yaml") -> str:
    """Spec text for ``aut``: ``fmt`` is ``"yaml"`` or ``"json"``.  Every name is written
    exactly (plain where YAML reads it back as itself, quoted and escaped otherwise)."""
    data = spec_dict(aut)
    if fmt == "json":
        return _json_text(data)
    return _yaml_text(data)


def _json_text(data: dict[str, Any]) -> str:
    """Spec data as JSON with one list item a line (each error then has its own line,
    and a million states read in bulk: :mod:`des_auv.io.bulk`)."""
    out = ["{"]
    keys = list(data)
    for k, key in enumerate(keys):
        v = data[key]
        comma = "," if k < len(keys) - 1 else ""
        name = json.dumps(key, ensure_ascii=False)
        if isinstance(v, list) and v:
            out.append(f"  {name}: [")
            items = [json.dumps(x, ensure_ascii=False) for x in v]
            out.append(",\n".join("    " + x for x in items))
            out.append("  ]" + comma)
        else:
            out.append(f"  {name}: {json.dumps(v, ensure_ascii=False)}{comma}")
    out.append("}")
    return "\n".join(out) + "\n"


def _generate_json(aut: Automaton) -> str:
    return generate_spec(aut, "json")


def _sniff_json(text: str) -> bool:
    return text.lstrip().startswith("{")


_ALL = frozenset(Carry)
FORMAT = Format("yaml", "des-auv spec (YAML)", (".yaml", ".yml"), _ALL, parse_spec,
                generate_spec, text_limit=MAX_YAML_BYTES)
JSON_FORMAT = Format("json", "des-auv spec (JSON)", (".json",), _ALL, parse_spec,
                     _generate_json, _sniff_json, text_limit=MAX_YAML_BYTES)
