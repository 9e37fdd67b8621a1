"""TCT / CTCT ASCII input files (.ADS).

TCT (Wonham's toolbox) names nothing: states are 0 … size−1 with 0 initial, events are
integers 0 … 999 with odd = controllable, even = uncontrollable.  The file holds a name
line, ``State size …`` with the size, ``Marker states:`` (one per line, ``*`` for all,
ended by a blank line), ``Vocal states:`` (ignored) and ``Transitions:`` triples
``source event target``.  ``#`` starts a comment.  A state size of 0 is the empty DES.

Writing an automaton with names, we number the states with the initial state first and
give each event an integer of the right parity (its own name when that is already such
an integer), and record the names in comments — ``# des-auv state 3 = "S4"``,
``# des-auv event 11 = "s41"`` (JSON strings, so any name survives) — which TCT ignores
and our reader uses, so our own files round-trip with their names.  Observability cannot
be carried (TCT has none), nor nondeterminism.
"""

from __future__ import annotations

import json
import re

import numpy as np

from ..automaton import Automaton, Event
from ..errors import DesError, SpecError, ValidationError
from ..limits import MAX_DECLARED_STATES
from .format import Carry, Format
from .located import is_digits

__all__ = ["parse_ads", "generate_ads", "FORMAT"]

_NAME_NOTE = re.compile(r'#\s*des-auv\s+(state|event)\s+(\d+)\s*=\s*("(?:[^"\\]|\\.)*"|\S+)\s*$')


def parse_ads(text: str, path: str = "<ads>") -> Automaton:
    raw = text.splitlines()
    state_names: dict[int, str] = {}
    event_names: dict[int, str] = {}
    lines: list[tuple[int, str]] = []
    for i, ln in enumerate(raw, 1):
        m = _NAME_NOTE.match(ln.strip())
        if m:
            value = m.group(3)
            if value.startswith('"'):
                try:
                    value = json.loads(value)
                except json.JSONDecodeError:
                    raise SpecError(path, i, "malformed des-auv name comment") from None
            (state_names if m.group(1) == "state" else event_names)[int(m.group(2))] = value
            continue
        if ln.lstrip().startswith("#"):
            continue  # a comment line is not a blank line (blank lines end lists)
        body = ln.split("#", 1)[0].rstrip()
        lines.append((i, body))

    def fail(line: int | None, msg: str) -> SpecError:
        return SpecError(path, line, msg)

    it = iter(lines)
    name = ""
    for _i, ln in it:
        if ln.strip():
            name = ln.strip()
            break
    else:
        raise fail(1, "empty file: expected a name line")
    size: int | None = None
    marked: list[int] = []
    all_marked = False
    trans: list[tuple[int, int, int, int]] = []
    section = ""
    for i, ln in it:
        s = ln.strip()
        low = s.lower()
        if low.startswith("state size"):
            section = "size"
            continue
        if low.startswith("marker states"):
            section = "marker"
            continue
        if low.startswith("vocal states"):
            section = "vocal"
            continue
        if low.startswith("transitions"):
            section = "trans"
            continue
        if not s:
            if section in ("marker", "vocal"):
                section = "after"
            continue
        if section == "size":
            if not is_digits(s):
                raise fail(i, f"the state size must be a whole number, not {s!r}")
            if len(s) > 12 or int(s) > MAX_DECLARED_STATES:
                raise fail(i, f"a state size of {s} is more than the limit of "
                              f"{MAX_DECLARED_STATES:,} states")
            size = int(s)
            section = "after"
        elif section == "marker":
            if s == "*":
                all_marked = True
            elif is_digits(s) and len(s) <= 10:
                marked.append(int(s))
            else:
                raise fail(i, f"a marker state must be a state number or *, not {s!r}")
        elif section == "vocal":
            continue
        elif section == "trans":
            parts = s.split()
            if len(parts) != 3 or not all(is_digits(p) and len(p) <= 10 for p in parts):
                raise fail(i, f"a transition is 'source event target' (three numbers), "
                              f"got {s!r}")
            a, e, b = (int(p) for p in parts)
            if e > 999:
                raise fail(i, f"event {e} is out of TCT's range 0..999")
            trans.append((a, e, b, i))
        else:
            raise fail(i, f"unexpected line {s!r} (expected a section heading)")
    if size is None:
        raise fail(None, "no 'State size' section")
    for a, _, b, i in trans:
        for q in (a, b):
            if q >= size:
                raise fail(i, f"transition uses state {q}, but the state size is {size}")
    for q in marked:
        if q >= size:
            raise fail(None, f"marker state {q} is not below the state size {size}")
    evs = sorted({e for _, e, _, _ in trans} | set(event_names))
    events = [Event(event_names.get(e, str(e)), controllable=e % 2 == 1) for e in evs]
    if size == 0:
        return Automaton.empty(events, name)
    sname = [state_names.get(q, str(q)) for q in range(size)] if state_names else \
        list(map(str, range(size)))
    col = {e: i for i, e in enumerate(evs)}
    arr = np.array([(a, col[e], b) for a, e, b, _ in trans], dtype=np.int64).reshape(-1, 3)
    mk = np.ones(size, dtype=bool) if all_marked else np.zeros(size, dtype=bool)
    mk[marked] = True
    try:
        return Automaton.from_arrays(sname, events, arr[:, 0], arr[:, 1], arr[:, 2], 0, mk,
                                     name=name)
    except ValidationError as exc:
        line = trans[exc.index][3] if exc.kind == "transition" and exc.index is not None \
            else None
        raise fail(line, exc.message) from None


def _event_numbers(aut: Automaton) -> list[int]:
    """An integer per event with TCT's parity: its own name if that fits, else the next
    free number of the right parity."""
    nums: list[int | None] = []
    used: set[int] = set()
    for e in aut.event_objects:
        n = int(e.name) if is_digits(e.name) and len(e.name) <= 3 and str(int(e.name)) == \
            e.name else None
        if n is not None and n <= 999 and n % 2 == int(e.controllable) and n not in used:
            nums.append(n)
            used.add(n)
        else:
            nums.append(None)
    out: list[int] = []
    nxt = {0: 0, 1: 1}
    for e, n in zip(aut.event_objects, nums, strict=True):
        if n is None:
            p = int(e.controllable)
            while nxt[p] in used:
                nxt[p] += 2
            n = nxt[p]
            if n > 999:
                raise DesError(f"too many {'controllable' if p else 'uncontrollable'} events "
                               "for TCT's labels 0..999")
            used.add(n)
        out.append(n)
    return out


def generate_ads(aut: Automaton) -> str:
    if aut.n_states == 0:
        order: list[int] = []
    else:
        init = aut.initial_index
        order = [init] + [q for q in range(aut.n_states) if q != init]
    num = {q: i for i, q in enumerate(order)}
    ev = _event_numbers(aut)
    name = re.sub(r"\s+", "_", aut.name or "AUTOMATON")
    out = [name, "# written by des-auv: names are kept in the des-auv comments below"]
    for q in order:
        if aut.states[q] != str(num[q]):
            out.append(f"# des-auv state {num[q]} = {json.dumps(aut.states[q])}")
    for i, e in enumerate(aut.events):
        if e != str(ev[i]):
            out.append(f"# des-auv event {ev[i]} = {json.dumps(e)}")
    out += ["", "State size (State set will be (0,1....,size-1)):", str(aut.n_states), "",
            "Marker states:"]
    out += [str(num[q]) for q in order if aut.marked_mask[q]]
    out += ["", "Vocal states:", "", "Transitions:"]
    for s, e, d in zip(aut.src.tolist(), aut.ev.tolist(), aut.dst.tolist(), strict=True):
        out.append(f"{num[s]} {ev[e]} {num[d]}")
    return "\n".join(out) + "\n"


def _sniff(text: str) -> bool:
    return "State size" in text.lstrip()[:2000]


FORMAT = Format(
    "ads", "TCT ASCII input (.ADS)", (".ads",),
    frozenset({Carry.NAME, Carry.UNUSED_EVENTS}), parse_ads, generate_ads, _sniff,
    kept_otherwise={Carry.STATE_ORDER: "the initial state is written first; names survive "
                                       "in des-auv comments"})
