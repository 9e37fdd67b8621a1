"""UMDES-LIB / DESUMA / DESops / UltraDES ``.fsm`` text files.

Layout: the first line is the number of states; then, one block per state, a line
``name<TAB>marked(0|1)<TAB>number_of_transitions`` followed by that many lines
``event<TAB>target<TAB>c|uc<TAB>o|uo``.  The first state is the initial state.  Blocks
are separated by blank lines.  An event's attributes come from its transitions, so an
event on no transition cannot be carried (said when converting).  Two transitions on
one event from one state are read as a nondeterministic automaton, as UMDES allows; a
file with ``0`` states is the empty automaton.  An old des-auv trailing ``EVENTS`` block
is still read, never written (other readers reject it).

Names are whitespace-separated fields: a name with white space, or starting with ``#``
(a comment here), cannot be written and is refused.
"""

from __future__ import annotations

from ..automaton import Automaton, Event
from ..errors import DesError, SpecError, ValidationError
from .format import Carry, Format
from .located import is_digits

__all__ = ["parse_fsm", "generate_fsm", "FORMAT"]


def parse_fsm(text: str, path: str = "<fsm>") -> Automaton:
    lines = [(i + 1, ln.strip()) for i, ln in enumerate(text.splitlines())]
    body = [(i, ln) for i, ln in lines if ln and not ln.startswith("#")]

    def fail(line: int | None, msg: str) -> SpecError:
        return SpecError(path, line, msg)

    if not body:
        raise fail(1, "empty file: the first line must give the number of states")
    first_line, first = body[0]
    if not is_digits(first):
        raise fail(first_line, f"the first line must be the number of states, not {first!r}")
    if len(first) > 10:
        raise fail(first_line, f"{first} states is too many")
    n = int(first)
    if n > len(body):
        raise fail(first_line, f"the file declares {n} states but has only {len(body) - 1} "
                               f"more lines")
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
        if not is_digits(count) or len(count) > 10:
            raise fail(line, f"the number of transitions must be a whole number, "
                             f"not {count!r}")
        if int(count) > len(body) - pos:
            raise fail(line, f"state {name!r} announces {count} transitions; the file ends "
                             f"first")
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
    from pathlib import Path

    name = Path(path).stem
    # The EVENTS block, when present, gives the alphabet's order; otherwise first use.
    rank = {e: i for i, e in enumerate(block)}
    events = [Event(e, controllable=c, observable=o) for e, (c, o, _) in
              sorted(attrs.items(), key=lambda kv: (rank.get(kv[0], len(rank)), kv[1][2]))]
    if not states:
        return Automaton.empty(events, name)
    det = len({(s, e) for s, e, _ in trans}) == len(trans)
    try:
        return Automaton(states, events, trans, states[0], marked, name=name,
                         deterministic=det)
    except ValidationError as exc:
        at = tline[exc.index] if exc.kind == "transition" and exc.index is not None else None
        raise fail(at, exc.message) from None


def _field(name: str, kind: str) -> str:
    if not name or any(ch.isspace() for ch in name) or name.startswith("#") or \
            (kind == "state" and name == "EVENTS"):
        raise DesError(f"{kind} name {name!r} cannot be written to .fsm: fields are "
                       f"separated by white space (and '#' starts a comment)")
    return name


def generate_fsm(aut: Automaton) -> str:
    """``.fsm`` text; the initial state is written first, as the format requires."""
    init = aut.initial_states.tolist()
    order = init + [q for q in range(aut.n_states) if q not in set(init)]
    out = [str(aut.n_states), ""]
    en = [_field(e, "event") for e in aut.events]
    sn = [_field(s, "state") for s in aut.states]
    for q in order:
        succ = aut.successors(q)
        out.append(f"{sn[q]}\t{int(bool(aut.marked_mask[q]))}\t{len(succ)}")
        for k, d in succ:
            ev = aut.event_objects[k]
            out.append(f"{en[k]}\t{sn[d]}\t{'c' if ev.controllable else 'uc'}\t"
                       f"{'o' if ev.observable else 'uo'}")
        out.append("")
    return "\n".join(out) + "\n"


def _sniff(text: str) -> bool:
    for ln in text[:2000].splitlines():
        s = ln.strip()
        if s and not s.startswith("#"):
            return is_digits(s)
    return False


FORMAT = Format(
    "fsm", "UMDES/DESUMA/DESops .fsm", (".fsm",),
    frozenset({Carry.OBSERVABILITY, Carry.NONDETERMINISM}), parse_fsm, generate_fsm, _sniff,
    kept_otherwise={Carry.STATE_ORDER: "the initial state is written first"})
