"""UMDES-LIB / DESUMA / DESops / UltraDES ``.fsm`` text files.

Layout: the first line is the number of states; then, one block per state, a line
``name<TAB>marked(0|1)<TAB>number_of_transitions`` followed by that many lines
``event<TAB>target<TAB>c|uc<TAB>o|uo``.  The first state is the initial state.  Blocks
are separated by blank lines.  An event's attributes come from its transitions, so an
event with no transition cannot be carried — except by the optional trailing block
``EVENTS`` (one ``event<TAB>c|uc<TAB>o|uo`` line each), which we write when needed and
read when present.
"""

from __future__ import annotations

from pathlib import Path

from ..automaton import Automaton, Event
from ..errors import SpecError, ValidationError

__all__ = ["parse_fsm", "read_fsm", "generate_fsm", "write_fsm"]


def parse_fsm(text: str, path: str = "<fsm>") -> Automaton:
    lines = [(i + 1, ln.strip()) for i, ln in enumerate(text.splitlines())]
    body = [(i, ln) for i, ln in lines if ln and not ln.startswith("#")]

    def fail(line: int | None, msg: str) -> SpecError:
        return SpecError(path, line, msg)

    if not body:
        raise fail(1, "empty file: the first line must give the number of states")
    first_line, first = body[0]
    if not first.isdigit():
        raise fail(first_line, f"the first line must be the number of states, not {first!r}")
    n = int(first)
    pos = 1
    states: list[str] = []
    marked: list[str] = []
    trans: list[tuple[str, str, str]] = []
    tline: list[int] = []
    attrs: dict[str, tuple[bool, bool, int]] = {}

    def attr(event: str, c: str, o: str, line: int) -> None:
        if c not in ("c", "uc"):
            raise fail(line, f"controllability must be c or uc, not {c!r}")
        if o not in ("o", "uo"):
            raise fail(line, f"observability must be o or uo, not {o!r}")
        got = (c == "c", o == "o", line)
        if event in attrs and attrs[event][:2] != got[:2]:
            raise fail(line, f"event {event!r} has other attributes here than on line "
                             f"{attrs[event][2]}")
        attrs.setdefault(event, got)

    for _ in range(n):
        if pos >= len(body):
            raise fail(body[-1][0], f"the file declares {n} states but ends after "
                                    f"{len(states)}")
        line, head = body[pos]
        parts = head.split()
        if len(parts) != 3:
            raise fail(line, f"a state line is 'name marked transitions', got {head!r}")
        name, mk, count = parts
        if mk not in ("0", "1"):
            raise fail(line, f"marked must be 0 or 1, not {mk!r}")
        if not count.isdigit():
            raise fail(line, f"the number of transitions must be a whole number, "
                             f"not {count!r}")
        states.append(name)
        if mk == "1":
            marked.append(name)
        pos += 1
        for _ in range(int(count)):
            if pos >= len(body):
                raise fail(line, f"state {name!r} announces {count} transitions; the file "
                                 f"ends first")
            tl, t = body[pos]
            tp = t.split()
            if len(tp) != 4:
                raise fail(tl, f"a transition line is 'event target c|uc o|uo', got {t!r}")
            attr(tp[0], tp[2], tp[3], tl)
            trans.append((name, tp[0], tp[1]))
            tline.append(tl)
            pos += 1
    block: list[str] = []
    if pos < len(body) and body[pos][1] == "EVENTS":
        pos += 1
        while pos < len(body):
            line, t = body[pos]
            tp = t.split()
            if len(tp) != 3:
                raise fail(line, f"an EVENTS line is 'event c|uc o|uo', got {t!r}")
            attr(tp[0], tp[1], tp[2], line)
            block.append(tp[0])
            pos += 1
    if pos < len(body):
        raise fail(body[pos][0], f"unexpected line after the {n} states: {body[pos][1]!r}")
    if not states:
        raise fail(first_line, "no states: an automaton needs its initial state")
    # The EVENTS block, when present, gives the alphabet's order; otherwise first use.
    rank = {e: i for i, e in enumerate(block)}
    events = [Event(e, controllable=c, observable=o) for e, (c, o, _) in
              sorted(attrs.items(), key=lambda kv: (rank.get(kv[0], len(rank)), kv[1][2]))]
    try:
        return Automaton(states, events, trans, states[0], marked, name=Path(path).stem)
    except ValidationError as exc:
        at = tline[exc.index] if exc.kind == "transition" and exc.index is not None else None
        raise fail(at, exc.message) from None


def read_fsm(path: str | Path) -> Automaton:
    from .spec import _read_text

    return parse_fsm(_read_text(path), str(path))


def generate_fsm(aut: Automaton) -> str:
    """``.fsm`` text; the initial state is written first, as the format requires."""
    order = [aut.initial_index] + [q for q in range(aut.n_states) if q != aut.initial_index]
    out = [str(aut.n_states), ""]
    en, sn = aut.events, aut.states
    for q in order:
        succ = aut.successors(q)
        out.append(f"{sn[q]}\t{int(bool(aut.marked_mask[q]))}\t{len(succ)}")
        for k, d in succ:
            ev = aut.event_objects[k]
            out.append(f"{en[k]}\t{sn[d]}\t{'c' if ev.controllable else 'uc'}\t"
                       f"{'o' if ev.observable else 'uo'}")
        out.append("")
    # The events in first-use order, as the reader will see them; list them all when that
    # order or the alphabet would differ from the automaton's.
    seen: list[int] = []
    for q in order:
        for k, _ in aut.successors(q):
            if k not in seen:
                seen.append(k)
    if seen != list(range(aut.n_events)):
        out.append("EVENTS")
        for obj in aut.event_objects:
            out.append(f"{obj.name}\t{'c' if obj.controllable else 'uc'}\t"
                       f"{'o' if obj.observable else 'uo'}")
    return "\n".join(out) + "\n"


def write_fsm(aut: Automaton, path: str | Path) -> None:
    Path(path).write_text(generate_fsm(aut), encoding="utf-8")
