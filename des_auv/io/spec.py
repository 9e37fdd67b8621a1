"""The des-auv spec format: an automaton as YAML (or JSON) data.

The format is described by the JSON Schema ``specs/schema/automaton.schema.json``
(draft 2020-12) so that editors can validate it; this loader checks the same rules
itself so that every error names its file and line::

    name: machine
    states: [idle, {id: busy, label: working}]
    events:
      - {id: a, controllable: true, reason: the operator starts the machine}
      - b
    transitions:
      - [idle, a, busy]
      - [busy, b, idle]
    initial: idle
    marked: [idle]
    progress: {events: [], states: []}   # optional: what counts as progress

JSON files are read by the same parser (JSON is a subset of YAML 1.2 for such data),
so their errors carry line numbers too.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml

from ..automaton import Automaton, Event, Progress, State
from ..errors import SpecError, ValidationError

__all__ = ["parse_spec", "read_spec", "generate_spec", "write_spec", "spec_dict"]

TOP_KEYS = ("name", "description", "states", "events", "transitions", "initial", "marked",
            "progress", "meta")
STATE_KEYS = ("id", "label")
EVENT_KEYS = ("id", "label", "controllable", "observable", "reason")
PROGRESS_KEYS = ("events", "states", "reason")


class _Map(dict):  # type: ignore[type-arg]
    """A YAML mapping that remembers its own line and the line of each value."""

    line: int
    lines: dict[str, int]


class _Seq(list):  # type: ignore[type-arg]
    """A YAML sequence that remembers its own line and the line of each item."""

    line: int
    lines: list[int]


class _Loader(yaml.SafeLoader):
    pass


def _construct_map(loader: _Loader, node: yaml.MappingNode) -> _Map:
    out = _Map()
    out.line = node.start_mark.line + 1
    out.lines = {}
    for knode, vnode in node.value:
        key = loader.construct_object(knode, deep=True)
        if not isinstance(key, str):
            raise SpecError("", knode.start_mark.line + 1, f"mapping key {key!r} is not a string")
        if key in out:
            raise SpecError("", knode.start_mark.line + 1, f"key {key!r} appears twice")
        out[key] = loader.construct_object(vnode, deep=True)
        out.lines[key] = vnode.start_mark.line + 1
    return out


def _construct_seq(loader: _Loader, node: yaml.SequenceNode) -> _Seq:
    out = _Seq(loader.construct_object(n, deep=True) for n in node.value)
    out.line = node.start_mark.line + 1
    out.lines = [n.start_mark.line + 1 for n in node.value]
    return out


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_map)
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_seq)


def _type_name(v: object) -> str:
    if isinstance(v, bool):
        return "a boolean"
    if isinstance(v, (int, float)):
        return "a number"
    if isinstance(v, str):
        return "a string"
    if isinstance(v, list):
        return "a list"
    if isinstance(v, dict):
        return "a mapping"
    if v is None:
        return "empty"
    return type(v).__name__


class _Ctx:
    def __init__(self, path: str) -> None:
        self.path = path

    def fail(self, line: int | None, msg: str) -> SpecError:
        return SpecError(self.path, line, msg)


def _line_of(container: Any, key: str | int, default: int | None = None) -> int | None:
    if isinstance(container, _Map) and isinstance(key, str):
        return container.lines.get(key, container.line)
    if isinstance(container, _Seq) and isinstance(key, int) and key < len(container.lines):
        return container.lines[key]
    return getattr(container, "line", default)


def _want_str(ctx: _Ctx, parent: Any, key: str | int, what: str) -> str:
    v = parent[key]
    if isinstance(v, bool) or not isinstance(v, (str, int)):
        raise ctx.fail(_line_of(parent, key), f"{what} must be a string, not {_type_name(v)}")
    return str(v)


def _want_list(ctx: _Ctx, parent: Any, key: str, what: str) -> _Seq:
    v = parent[key]
    if v is None:
        v = _Seq()
        v.line, v.lines = _line_of(parent, key) or 1, []
    if not isinstance(v, list):
        raise ctx.fail(_line_of(parent, key), f"{what} must be a list, not {_type_name(v)}")
    return v  # type: ignore[return-value]


def _want_bool(ctx: _Ctx, parent: Any, key: str, what: str) -> bool:
    v = parent[key]
    if not isinstance(v, bool):
        raise ctx.fail(_line_of(parent, key), f"{what} must be true or false, not {v!r}")
    return v


def _check_keys(ctx: _Ctx, m: _Map, allowed: Sequence[str], where: str) -> None:
    for k in m:
        if k not in allowed:
            raise ctx.fail(m.lines.get(k, m.line),
                           f"unknown key {k!r} in {where} (allowed: {', '.join(allowed)})")


def _name_list(ctx: _Ctx, parent: Any, key: str, what: str) -> tuple[list[str], _Seq]:
    seq = _want_list(ctx, parent, key, what)
    return [_want_str(ctx, seq, i, f"{what} item") for i in range(len(seq))], seq


def load_located(text: str, path: str, what: str = "",
                 allowed: Sequence[str] = (), required: Sequence[str] = ()) -> Any:
    """YAML (or JSON) whose mappings and lists remember their lines (``_Map``/``_Seq``).

    Errors are :class:`SpecError` with the file and line.  With ``what`` the document
    must be a mapping (named so in the message) whose keys are ``allowed`` (when given)
    and include ``required``.
    """
    try:
        doc = yaml.load(text, Loader=_Loader)  # noqa: S506 - a SafeLoader subclass
    except SpecError as exc:
        raise SpecError(path, exc.line, exc.message) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        problem = exc.problem or exc.context or "malformed"
        raise SpecError(path, line, f"invalid YAML: {problem}") from None
    except yaml.YAMLError as exc:
        raise SpecError(path, None, f"invalid YAML: {exc}") from None
    if what:
        if not isinstance(doc, _Map):
            raise SpecError(path, getattr(doc, "line", 1), f"{what} must be a mapping")
        if allowed:
            _check_keys(_Ctx(path), doc, allowed, what)
        for req in required:
            if req not in doc:
                raise SpecError(path, doc.line, f"missing required key {req!r}")
    return doc


def parse_spec(text: str, path: str = "<spec>") -> Automaton:
    """Parse spec text (YAML or JSON) into a validated :class:`Automaton`."""
    ctx = _Ctx(path)
    doc = load_located(text, path)
    if not isinstance(doc, _Map):
        raise ctx.fail(getattr(doc, "line", 1),
                       f"a spec must be a mapping with states, events and transitions, "
                       f"not {_type_name(doc)}")
    _check_keys(ctx, doc, TOP_KEYS, "the spec")
    for req in ("states", "events", "transitions"):
        if req not in doc:
            raise ctx.fail(doc.line, f"missing required key {req!r}")

    name = _want_str(ctx, doc, "name", "name") if "name" in doc else Path(path).stem
    meta: dict[str, Any] = {}
    if "description" in doc:
        meta["description"] = _want_str(ctx, doc, "description", "description")
    if "meta" in doc:
        if not isinstance(doc["meta"], dict):
            raise ctx.fail(_line_of(doc, "meta"), "meta must be a mapping")
        meta["meta"] = _plain(doc["meta"])

    # States
    sseq = _want_list(ctx, doc, "states", "states")
    states: list[State] = []
    for i, item in enumerate(sseq):
        line = _line_of(sseq, i)
        if isinstance(item, _Map):
            _check_keys(ctx, item, STATE_KEYS, f"state {i + 1}")
            if "id" not in item:
                raise ctx.fail(line, f"state {i + 1} has no 'id'")
            sid = _want_str(ctx, item, "id", "state id")
            label = _want_str(ctx, item, "label", "state label") if "label" in item else None
            states.append(State(sid, label))
        else:
            states.append(State(_want_str(ctx, sseq, i, "a state")))

    # Events
    eseq = _want_list(ctx, doc, "events", "events")
    events: list[Event] = []
    for i, item in enumerate(eseq):
        line = _line_of(eseq, i)
        if isinstance(item, _Map):
            _check_keys(ctx, item, EVENT_KEYS, f"event {i + 1}")
            if "id" not in item:
                raise ctx.fail(line, f"event {i + 1} has no 'id'")
            events.append(Event(
                _want_str(ctx, item, "id", "event id"),
                controllable=(_want_bool(ctx, item, "controllable", "controllable")
                              if "controllable" in item else False),
                observable=(_want_bool(ctx, item, "observable", "observable")
                            if "observable" in item else True),
                label=_want_str(ctx, item, "label", "event label") if "label" in item else None,
                reason=(_want_str(ctx, item, "reason", "reason") if "reason" in item else None),
            ))
        else:
            events.append(Event(_want_str(ctx, eseq, i, "an event")))

    # Transitions
    tseq = _want_list(ctx, doc, "transitions", "transitions")
    triples: list[tuple[str, str, str]] = []
    for i, item in enumerate(tseq):
        line = _line_of(tseq, i)
        if not isinstance(item, list) or len(item) != 3:
            raise ctx.fail(line, "a transition must be a list [source, event, target], "
                                 f"not {_type_name(item) if not isinstance(item, list) else item}")
        s, e, d = (_want_str(ctx, item, j, "a transition's entry") for j in range(3))
        triples.append((s, e, d))

    # Initial and marked
    if "initial" not in doc or doc["initial"] is None or doc["initial"] == []:
        raise ctx.fail(_line_of(doc, "initial") if "initial" in doc else doc.line,
                       "no initial state (give exactly one with 'initial:')")
    init_v = doc["initial"]
    if isinstance(init_v, list):
        inits, _ = _name_list(ctx, doc, "initial", "initial")
        if len(inits) > 1:
            raise ctx.fail(_line_of(doc, "initial"),
                           f"{len(inits)} initial states {inits} (exactly one is allowed)")
        initial = inits[0]
    else:
        initial = _want_str(ctx, doc, "initial", "initial")
    marked, mseq = _name_list(ctx, doc, "marked", "marked") if "marked" in doc else ([], None)

    progress = None
    if "progress" in doc:
        p = doc["progress"]
        if not isinstance(p, _Map):
            raise ctx.fail(_line_of(doc, "progress"),
                           "progress must be a mapping with 'events' and/or 'states'")
        _check_keys(ctx, p, PROGRESS_KEYS, "progress")
        pe, _ = _name_list(ctx, p, "events", "progress events") if "events" in p else ([], None)
        ps, _ = _name_list(ctx, p, "states", "progress states") if "states" in p else ([], None)
        progress = Progress(frozenset(pe), frozenset(ps))
        if "reason" in p:
            meta["progress_reason"] = _want_str(ctx, p, "reason", "progress reason")

    try:
        return Automaton(states, events, triples, initial, marked, name=name,
                         progress=progress, meta=meta)
    except ValidationError as exc:
        i = exc.index or 0
        where: dict[str, Any] = {"state": (sseq, i), "event": (eseq, i),
                                 "transition": (tseq, i), "initial": (doc, "initial"),
                                 "marked": (mseq, i) if mseq is not None else (doc, "marked"),
                                 "progress": (doc, "progress")}
        line = _line_of(*where[exc.kind]) if exc.kind in where else None
        raise ctx.fail(line, exc.message) from None


def _plain(v: Any) -> Any:
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_plain(x) for x in v]
    return v


def _read_text(path: str | Path) -> str:
    """A text file's contents, or a SpecError naming the file."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise SpecError(str(path), None, f"cannot read: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise SpecError(str(path), None, "not UTF-8 text") from None


def read_spec(path: str | Path) -> Automaton:
    return parse_spec(_read_text(path), str(path))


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
    out["initial"] = aut.initial
    out["marked"] = [s for s in aut.states if s in aut.marked]
    if aut.progress is not None:
        p: dict[str, Any] = {"events": sorted(aut.progress.events),
                             "states": sorted(aut.progress.states)}
        if "progress_reason" in aut.meta:
            p["reason"] = aut.meta["progress_reason"]
        out["progress"] = p
    if "meta" in aut.meta:
        out["meta"] = aut.meta["meta"]
    return out


class _Dumper(yaml.SafeDumper):
    pass


def _repr_list(dumper: yaml.SafeDumper, data: list[Any]) -> yaml.Node:
    flow = all(not isinstance(x, (dict, list)) for x in data) and len(data) <= 12
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


def _repr_dict(dumper: yaml.SafeDumper, data: dict[str, Any]) -> yaml.Node:
    flow = all(not isinstance(x, (dict, list)) for x in data.values()) and len(data) <= 6
    return dumper.represent_mapping("tag:yaml.org,2002:map", data.items(), flow_style=flow)


_Dumper.add_representer(list, _repr_list)
_Dumper.add_representer(dict, _repr_dict)


def generate_spec(aut: Automaton, fmt: str = "yaml") -> str:
    """Spec text for ``aut``: ``fmt`` is ``"yaml"`` or ``"json"``."""
    data = spec_dict(aut)
    if fmt == "json":
        return json.dumps(data, indent=2, ensure_ascii=False) + "\n"
    out: str = yaml.dump(data, Dumper=_Dumper, allow_unicode=True, sort_keys=False, width=100)
    return out


def write_spec(aut: Automaton, path: str | Path, fmt: str | None = None) -> None:
    p = Path(path)
    if fmt is None:
        fmt = "json" if p.suffix.lower() == ".json" else "yaml"
    p.write_text(generate_spec(aut, fmt), encoding="utf-8")
