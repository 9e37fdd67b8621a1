"""Eclipse ESCET CIF (.cif): the explicit-automaton subset.

Read: event declarations (``controllable a, b;``, ``uncontrollable u;``, ``event e;`` —
the last without controllability, read as uncontrollable), and
``plant|requirement|supervisor automaton NAME: … end`` with an optional ``alphabet …;``
and locations ``location NAME: initial; marked; edge e1, e2 goto L; edge e;`` (an edge
without ``goto`` loops).  Top-level state/event invariants (``requirement invariant …;``)
are skipped: they are not automata.  Guards, updates, data (``disc``, ``when``, ``do``)
and other CIF constructs are refused with a message naming the line.  A file with several
automata takes ``FILE.cif#name``.  Written: the declarations and one automaton.
"""

from __future__ import annotations

import re
from pathlib import Path

from ..automaton import Automaton, Event
from ..errors import SpecError, ValidationError

__all__ = ["parse_cif", "generate_cif", "write_cif"]

_TOK = re.compile(r"\s+|//[^\n]*|/\*.*?\*/|(?P<id>[A-Za-z_$][\w.$]*)|(?P<p>[:;,])|(?P<x>.)",
                  re.S)
KINDS = ("plant", "requirement", "supervisor")
UNSUPPORTED = {"disc", "cont", "when", "do", "invariant", "urgent", "input", "alg", "const",
               "func", "group", "import", "enum", "type", "svgfile", "svgout", "svgin",
               "print", "printfile", "tau", "now", "if", "elif", "else", "monitor"}


def _tokens(text: str, path: str) -> list[tuple[str, int]]:
    out: list[tuple[str, int]] = []
    line = 1
    pos = 0
    while pos < len(text):
        m = _TOK.match(text, pos)
        assert m is not None
        tok = m.group(0)
        if m.group("id") or m.group("p") or m.group("x"):
            out.append((tok, line))  # other characters fail where the parser meets them
        line += tok.count("\n")
        pos = m.end()
    return out


def parse_cif(text: str, path: str = "<cif>") -> dict[str, tuple[str, Automaton]]:
    """All automata of a CIF file: name → (kind, automaton)."""
    toks = _tokens(text, path)
    i = 0

    def peek() -> tuple[str, int]:
        return toks[i] if i < len(toks) else ("<end of file>", toks[-1][1] if toks else 1)

    def take(expect: str | None = None) -> tuple[str, int]:
        nonlocal i
        tok, line = peek()
        if expect is not None and tok != expect:
            raise SpecError(path, line, f"expected {expect!r}, found {tok!r}")
        if i >= len(toks):
            raise SpecError(path, line, "unexpected end of file")
        i += 1
        return tok, line

    def names_until_semicolon() -> list[tuple[str, int]]:
        out = [take()]
        while peek()[0] == ",":
            take(",")
            out.append(take())
        take(";")
        return out

    events: dict[str, Event] = {}

    def declare(kind: str, line: int) -> None:
        for name, ln in names_until_semicolon():
            ev = Event(name, controllable=kind == "controllable")
            if name in events and not events[name].same_attributes(ev):
                raise SpecError(path, ln, f"event {name!r} declared twice with different "
                                          f"controllability")
            events.setdefault(name, ev)

    out: dict[str, tuple[str, Automaton]] = {}
    while i < len(toks):
        tok, line = peek()
        if tok in ("controllable", "uncontrollable", "event"):
            take()
            declare(tok, line)
        elif tok in KINDS and i + 1 < len(toks) and toks[i + 1][0] == "invariant":
            while peek()[0] != ";":  # a state/event invariant: not an automaton
                take()
            take(";")
        elif tok in KINDS or tok == "automaton":
            kind = take()[0] if tok in KINDS else "plant"
            take("automaton")
            name, nline = take()
            take(":")
            aut, i = _parse_automaton(toks, i, path, name, kind, events)
            if name in out:
                raise SpecError(path, nline, f"automaton {name!r} declared twice")
            out[name] = (kind, aut)
        elif tok in UNSUPPORTED:
            raise SpecError(path, line, f"CIF construct {tok!r} is not supported (only "
                                        "explicit automata are read)")
        else:
            raise SpecError(path, line, f"unexpected {tok!r} at the top level")
    if not out:
        raise SpecError(path, 1, "the file holds no automaton")
    return out


def _parse_automaton(toks: list[tuple[str, int]], start: int, path: str, name: str, kind: str,
                     events: dict[str, Event]) -> tuple[Automaton, int]:
    i = start
    locs: list[str] = []
    initial: list[str] = []
    marked: list[str] = []
    edges: list[tuple[str, str, str, int]] = []
    alphabet: list[str] | None = None
    local: dict[str, Event] = {}
    current: str | None = None
    anon = 0

    def tok() -> tuple[str, int]:
        if i >= len(toks):
            raise SpecError(path, toks[-1][1], f"automaton {name!r} is never closed with 'end'")
        return toks[i]

    while True:
        t, line = tok()
        if t == "end":
            i += 1
            break
        if t in ("controllable", "uncontrollable", "event"):
            i += 1
            while True:
                n, _ = tok()
                local[n] = Event(n, controllable=t == "controllable")
                i += 1
                if tok()[0] == ",":
                    i += 1
                    continue
                break
            if tok()[0] != ";":
                raise SpecError(path, tok()[1], f"expected ';', found {tok()[0]!r}")
            i += 1
        elif t == "alphabet":
            i += 1
            alphabet = []
            while tok()[0] != ";":
                if tok()[0] != ",":
                    alphabet.append(tok()[0])
                i += 1
            i += 1
        elif t == "location":
            i += 1
            n, _ = tok()
            if n in (":", ";"):
                current = f"l{anon}" if anon else name
                anon += 1
            else:
                current = n
                i += 1
            if current in locs:
                raise SpecError(path, line, f"location {current!r} declared twice in "
                                            f"{name!r}")
            locs.append(current)
            sep, _ = tok()
            if sep not in (":", ";"):
                raise SpecError(path, tok()[1], f"expected ':' or ';' after location, found "
                                                f"{sep!r}")
            i += 1
        elif t in ("initial", "marked"):
            if current is None:
                raise SpecError(path, line, f"{t!r} outside a location")
            (initial if t == "initial" else marked).append(current)
            i += 1
            if tok()[0] != ";":
                raise SpecError(path, tok()[1], f"only plain '{t};' is supported, found "
                                                f"{tok()[0]!r}")
            i += 1
        elif t == "edge":
            if current is None:
                raise SpecError(path, line, "'edge' outside a location")
            i += 1
            labels = [tok()[0]]
            i += 1
            while tok()[0] == ",":
                i += 1
                labels.append(tok()[0])
                i += 1
            target = current
            if tok()[0] == "goto":
                i += 1
                target = tok()[0]
                i += 1
            if tok()[0] in UNSUPPORTED:
                raise SpecError(path, tok()[1], f"edge {tok()[0]!r} clauses (guards, updates) "
                                                "are not supported")
            if tok()[0] != ";":
                raise SpecError(path, tok()[1], f"expected ';' after the edge, found "
                                                f"{tok()[0]!r}")
            i += 1
            for lb in labels:
                edges.append((current, lb, target, line))
        elif t in UNSUPPORTED:
            raise SpecError(path, line, f"CIF construct {t!r} is not supported (only explicit "
                                        "automata are read)")
        else:
            raise SpecError(path, line, f"unexpected {t!r} in automaton {name!r}")
    known = {**events, **local}
    used = [e for _, e, _, _ in edges] + (alphabet or [])
    for e in used:
        if e not in known:
            at = next((ln for _, x, _, ln in edges if x == e), None)
            raise SpecError(path, at, f"automaton {name!r} uses undeclared event {e!r}")
    order = list(dict.fromkeys(used))
    if not locs:
        raise SpecError(path, toks[start][1], f"automaton {name!r} has no location")
    if not initial:
        raise SpecError(path, toks[start][1], f"automaton {name!r} has no initial location")
    if len(initial) > 1:
        raise SpecError(path, toks[start][1], f"automaton {name!r} has {len(initial)} initial "
                                              f"locations {initial} (exactly one is allowed)")
    try:
        aut = Automaton(locs, [known[e] for e in order],
                        [(a, e, b) for a, e, b, _ in edges], initial[0], marked, name=name,
                        meta={"kind": kind.upper()})
    except ValidationError as exc:
        at = edges[exc.index][3] if exc.kind == "transition" and exc.index is not None \
            else None
        raise SpecError(path, at, f"automaton {name!r}: {exc.message}") from None
    return aut, i


def generate_cif(aut: Automaton) -> str:
    """CIF text declaring the events and the automaton (a plant unless meta says)."""
    def ident(s: str) -> str:
        if not re.fullmatch(r"[A-Za-z_][\w]*", s):
            from ..errors import DesError

            raise DesError(f"name {s!r} is not a CIF identifier (letters, digits and _, not "
                           "starting with a digit)")
        return s

    kind = str(aut.meta.get("kind", "PLANT")).lower()
    kind = kind if kind in KINDS else "plant"
    ctrl = [ident(e.name) for e in aut.event_objects if e.controllable]
    unc = [ident(e.name) for e in aut.event_objects if not e.controllable]
    out = []
    if ctrl:
        out.append(f"controllable {', '.join(ctrl)};")
    if unc:
        out.append(f"uncontrollable {', '.join(unc)};")
    out += ["", f"{kind} automaton {ident(aut.name or 'automaton')}:"]
    if aut.n_events:
        out.append(f"  alphabet {', '.join(aut.events)};")
    for q, s in enumerate(aut.states):
        out.append(f"  location {ident(s)}:")
        if q == aut.initial_index:
            out.append("    initial;")
        if aut.marked_mask[q]:
            out.append("    marked;")
        for e, d in aut.successors(q):
            out.append(f"    edge {aut.events[e]} goto {aut.states[d]};")
    out.append("end")
    return "\n".join(out) + "\n"


def write_cif(aut: Automaton, path: str | Path) -> None:
    Path(path).write_text(generate_cif(aut), encoding="utf-8")
