"""libFAUDES .gen files, read as libFAUDES reads them and written so that it reads them
back identically.

Reading follows ``vGenerator::DoRead`` (libFAUDES ``cfl_generator.cpp``) on the token
stream of :mod:`des_auv.io.gen_tokens`:

* ``<Generator>`` with the name as an attribute or a following string (quoted or not);
  ``<Alphabet>``/``<A>``, ``<States>``/``<S>`` optional, ``<TransRel>``/``<T>`` required
  (without it the file is read in the XML flavour — see below), then ``<InitStates>``/
  ``<I>`` and ``<MarkedStates>``/``<M>`` in this order; anything else in the generator
  is skipped, as libFAUDES skips it.
* States: a bare integer is a state *index*; a string is a state *name*, which gets the
  next index in the order of the section (``name#7`` gives it index 7);
  ``<Consecutive> a b </Consecutive>`` declares the anonymous indices a…b.  Anywhere else
  — transitions, initial and marked states — an integer is an index and a string a name.
  An anonymous state is named here by its index (``7``; ``#7`` if a named state is
  already called ``7``).  States come in index order.
* Events: a name, optionally followed by its flags — an option ``+CO+`` (letters C/c
  controllable or not, O/o observable or not; F/f, P/p and any other letter are read and
  not carried) or a hex integer (``0x01``: bit 0 controllable, bit 1 observable; default
  ``0x02``).  Tokens libFAUDES skips after an element (other options, hex or float
  numbers, attribute sections) are skipped.  An event listed twice is one event (its
  last flags count); a transition listed twice is one transition.
* A generator with no ``<States>`` takes its states from ``<TransRel>``, one without
  ``<Alphabet>`` its events, as libFAUDES does.
* Several initial states, or two transitions on one event from one state, make a
  nondeterministic automaton (``Automaton.deterministic`` is False), as the generator is.

The XML flavour (``System.XWrite``, read when the file starts with ``<?xml`` or has no
``<TransRel>``): ``<Alphabet>`` of ``<Event name=…>`` with ``<Controllable/>``,
``<Observable value="false"/>`` (or ``<Flags value=…/>``); ``<StateSet>`` of
``<State id=… name=…>`` with ``<Initial/>``, ``<Marked/>``; ``<TransitionRelation>`` of
``<Transition x1=… event=… x2=…/>`` (ids, or names).

Names must be libFAUDES symbols (``SymbolTable::ValidSymbol``: non-empty printable
ASCII without white space, ``"`` or ``#``): a file naming a state or event otherwise is
refused on reading, as libFAUDES refuses it, and such a name is refused on writing.
Writing quotes every name that is not a plain identifier — and the words libFAUDES reads
as numbers (``true``, ``inf`` …) — and escapes ``& < >`` as entities.

Large files take a compiled path (:mod:`des_auv._accel.gen_scan`, numba): ``<States>``,
``<TransRel>``, ``<InitStates>`` and ``<MarkedStates>`` sections of plain tokens are read
in one pass over their bytes and resolved through an open-addressing hash table of the
names (and integer parsing for indices), a million states in about half a second; the
state names stay the file's tokens until asked for.  Anything the fast path does not
expect sends that section to the token reader, which names the culprit.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import _accel
from ..automaton import Automaton, Event
from ..errors import DesError, SpecError, ValidationError
from ..limits import MAX_DECLARED_STATES, MAX_NAME_LENGTH
from .format import Carry, Format
from .gen_tokens import BEGIN, END, INTEGER, STRING, Tok, TokenReader
from .located import is_digits
from .token_names import IndexNames, TokenNames

__all__ = ["parse_gen", "read_gen_bytes", "generate_gen", "FORMAT", "gen_name_problem"]

CONTROLLABLE, OBSERVABLE = 0x01, 0x02
DEFAULT_FLAGS = OBSERVABLE


@dataclass
class _Generator:
    """A libFAUDES generator as it is being read: states by index."""

    name: str = "generator"
    events: dict[str, int] = field(default_factory=dict)  # name -> flags, in order
    _state_name: dict[int, str | None] = field(default_factory=dict)  # index -> name
    _by_name: dict[str, int] = field(default_factory=dict)
    # the fast path's states: indices 1 … n with these (distinct, plain) names — the two
    # dictionaries are made from it only if a token-by-token reader asks for them
    dense: TokenNames | IndexNames | None = None
    src: list[int] = field(default_factory=list)
    ev: list[str] = field(default_factory=list)
    dst: list[int] = field(default_factory=list)
    arrays: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None  # fast path: idx, ev, idx
    name_table: Any = None  # the fast path's hash table of ``dense`` (gen_scan.KeyTable)
    event_index_order: list[str] | None = None
    arrays_are_positions: bool = False  # arrays' states as positions 0 … n-1, not indices
    # indices; the fast path's as a sorted array (a set of a million costs more than it is
    # used for)
    init: set[int] | np.ndarray = field(default_factory=set)
    marked: set[int] | np.ndarray = field(default_factory=set)

    @property
    def state_name(self) -> dict[int, str | None]:
        self._materialise()
        return self._state_name

    @property
    def by_name(self) -> dict[str, int]:
        self._materialise()
        return self._by_name

    def _materialise(self) -> None:
        if isinstance(self.dense, IndexNames):  # anonymous states 1 … n
            n, self.dense = len(self.dense), None
            self._state_name.update(dict.fromkeys(range(1, n + 1)))
        elif self.dense is not None:
            names, self.dense = self.dense, None
            self._state_name.update(zip(range(1, len(names) + 1), names, strict=True))
            self._by_name.update(zip(names, range(1, len(names) + 1), strict=True))

    @property
    def has_states(self) -> bool:
        return self.dense is not None or bool(self._state_name)

    def ins_state(self, index: int | None, name: str | None) -> int:
        if index is None:
            index = max(self.state_name, default=0) + 1
        self.state_name[index] = name
        if name:
            self.by_name[name] = index
        return index


# --------------------------------------------------------------------------- reading
_NOT_SYMBOL = re.compile(r'[^!$-~]')  # printable ASCII but '"' and '#'


def symbol_problem(name: str) -> str | None:
    """Why libFAUDES's symbol tables refuse ``name`` (``SymbolTable::ValidSymbol``:
    non-empty, printable ASCII, no white space, no '"', no '#'), or None."""
    if not name:
        return "it is empty"
    m = _NOT_SYMBOL.search(name)
    if m is None:
        return None
    ch = m.group()
    if ch.isspace():
        return "it holds white space"
    if ch in "\"#":
        return f"it holds {ch!r}"
    if ord(ch) < 0x20 or ord(ch) == 0x7F:
        return "it holds a control character"
    return f"it holds the non-ASCII character {ch!r}"


def _symbol(tr: TokenReader, pos: int, name: str, kind: str) -> str:
    """``name`` if libFAUDES accepts it as a state or event name, else the error it
    raises on reading, with the line.  An empty state name is an anonymous state."""
    if _NOT_SYMBOL.search(name) is None and (name or kind == "state"):
        return name
    raise tr.fail(pos, f"{kind} name {name!r} is not a libFAUDES symbol: "
                       f"{symbol_problem(name)}")


def _attr_flags(tr: TokenReader, default: int) -> int:
    """AttributeCFlags::DoRead: an option, a hex integer, or XML flag tags."""
    t = tr.peek()
    if t.is_integer16 and t.number is not None:
        tr.get()
        return int(t.number)
    if t.is_option:
        tr.get()
        flags = default
        for ch, bit, on in (("C", CONTROLLABLE, True), ("c", CONTROLLABLE, False),
                            ("O", OBSERVABLE, True), ("o", OBSERVABLE, False)):
            if ch in t.value:
                flags = flags | bit if on else flags & ~bit
        return flags
    flags = default
    while True:
        t = tr.peek()
        if t.is_begin("Flags"):
            tr.get()
            v = t.attr_int("value")
            flags = v if v is not None else flags
            tr.read_end("Flags")
            continue
        got = next(((label, bit) for label, bit in (("Controllable", CONTROLLABLE),
                                                   ("Observable", OBSERVABLE))
                    if t.is_begin(label)), None)
        if got is None:
            if t.is_begin("Forcible") or t.is_begin("Preemptible"):
                tr.get()
                tr.read_end(t.value)
                continue
            return flags
        label, bit = got
        tr.get()
        v = t.attr_int("value")
        flags = flags & ~bit if v == 0 else flags | bit
        tr.read_end(label)


def _skip_attributes(tr: TokenReader) -> None:
    """AttrType::Skip: skip what is not the next element, the end, or a Consecutive."""
    while True:
        t = tr.peek()
        if not t.bits or t.kind in (STRING, INTEGER) or t.is_end():
            return
        if t.is_begin("Consecutive"):
            return
        if t.is_begin():
            tr.get()
            tr.read_end(t.value)
            continue
        tr.get()


def _read_alphabet(tr: TokenReader, g: _Generator) -> None:
    t = tr.peek()
    label = "Alphabet" if t.is_begin("Alphabet") else "A" if t.is_begin("A") else ""
    if not label:
        return
    tr.read_begin(label)
    if _fast_alphabet(tr, g, label):
        return
    while not tr.eos(label):
        t = tr.peek()
        if not t.bits:
            raise tr.fail(t.pos, f"<{label}> is never closed")
        if t.is_string:
            tr.get()
            _symbol(tr, t.pos, t.value, "event")
            flags = _attr_flags(tr, DEFAULT_FLAGS)
            _skip_attributes(tr)
            g.events.pop(t.value, None)
            g.events[t.value] = flags
            continue
        if t.is_begin("Event"):
            tr.get()
            name = _symbol(tr, t.pos, t.attrs.get("name", ""), "event")
            flags = _attr_flags(tr, DEFAULT_FLAGS)
            tr.read_end("Event")
            g.events.pop(name, None)
            g.events[name] = flags
            continue
        raise tr.fail(t.pos, f"expected an event in <{label}>, found {t.describe()}")
    tr.read_end(label)


def _read_states(tr: TokenReader, g: _Generator) -> None:
    t = tr.peek()
    label = "States" if t.is_begin("States") else "S" if t.is_begin("S") else ""
    if not label:
        return
    tr.read_begin(label)
    if _fast_states(tr, g, label):
        return
    symnext = 1
    implicit = explicit = False
    while not tr.eos(label):
        t = tr.peek()
        if not t.bits:
            raise tr.fail(t.pos, f"<{label}> is never closed")
        if t.is_integer:
            tr.get()
            idx = int(t.number or 0)
            if not 0 < idx < 1 << 31:
                raise tr.fail(t.pos, f"state index {t.value} is out of range (1 … 2^31-1)")
            if idx in g.state_name:
                raise tr.fail(t.pos, f"state index {idx} appears twice in <{label}>")
            _skip_attributes(tr)
            g.ins_state(idx, None)
            symnext += 1
            continue
        if t.is_string:
            tr.get()
            name, idx = t.value, symnext
            pos = name.find("#")
            if pos < 0:
                implicit = True
            else:
                explicit = True
                if pos < len(name) - 1:
                    suffix = name[pos + 1:]
                    if not is_digits(suffix):
                        raise tr.fail(t.pos, f"state {name!r}: the part after '#' must be "
                                             f"an index")
                    idx, name = int(suffix), name[:pos]
                    if not 0 < idx < 1 << 31:
                        raise tr.fail(t.pos, f"state {t.value!r}: index {suffix} is out of "
                                             f"range (1 … 2^31-1)")
            _symbol(tr, t.pos, name, "state")
            if name in g.by_name or idx in g.state_name:
                raise tr.fail(t.pos, f"state {name!r} (index {idx}) appears twice in "
                                     f"<{label}>")
            _skip_attributes(tr)
            g.ins_state(idx, name)
            symnext += 1
            continue
        if t.is_begin("Consecutive"):
            tr.get()
            a, b = tr.get(), tr.get()
            if not (a.is_integer and b.is_integer):
                raise tr.fail(a.pos, "<Consecutive> needs two state indices")
            _check_range(tr, a, int(a.number or 0), int(b.number or 0))
            if not g.has_states and int(a.number or 0) == 1 and \
                    int(b.number or 0) >= _FAST_MIN // 10:
                # states 1 … n, anonymous: their names made when asked (a state declared
                # after them turns them into the dictionaries, see _materialise)
                g.dense = IndexNames(int(b.number or 0))
                symnext += len(g.dense)
                tr.read_end("Consecutive")
                continue
            for idx in range(int(a.number or 0), int(b.number or 0) + 1):
                if idx in g.state_name:
                    raise tr.fail(a.pos, f"state index {idx} appears twice in <{label}>")
                g.ins_state(idx, None)
                symnext += 1
            tr.read_end("Consecutive")
            continue
        raise tr.fail(t.pos, f"unexpected {t.describe()} in <{label}>")
    tr.read_end(label)
    if implicit and explicit:
        raise tr.fail(t.pos, f"<{label}> mixes names with and without '#index'")


def _check_range(tr: TokenReader, t: Tok, a: int, b: int) -> None:
    if b - a + 1 > MAX_DECLARED_STATES or b >= 1 << 31:
        raise tr.fail(t.pos, f"<Consecutive> {a} {b}: more than the limit of "
                             f"{MAX_DECLARED_STATES:,} states, or an index beyond 2^31")


def _state_ref(tr: TokenReader, g: _Generator, t: Tok, adding: list[bool]) -> int:
    """A state in <TransRel>: an index or a name; new ones are added while the generator
    declared no states (libFAUDES 2.24e's relaxed reading)."""
    isx, isn = adding
    if t.is_integer:
        idx = int(t.number or 0)
        if not 0 < idx < 1 << 31:
            raise tr.fail(t.pos, f"state index {t.value} is out of range (1 … 2^31-1)")
        if idx not in g.state_name and isx:
            g.ins_state(idx, None)
            adding[1] = False
        if idx not in g.state_name:
            raise tr.fail(t.pos, f"transition uses unknown state index {idx}")
        return idx
    if t.is_string:
        idx = g.by_name.get(t.value, 0)
        if not idx and isn:
            idx = g.ins_state(None, _symbol(tr, t.pos, t.value, "state"))
            adding[0] = False
        if not idx:
            raise tr.fail(t.pos, f"transition uses unknown state {t.value!r}")
        return idx
    raise tr.fail(t.pos, f"malformed transition: expected a state, found {t.describe()}")


def _read_transrel(tr: TokenReader, g: _Generator, label: str) -> None:
    tr.read_begin(label)
    if _fast_transitions(tr, g, label):
        return
    adding = [not g.state_name, not g.state_name]
    new_events = not g.events
    while not tr.eos(label):
        x1t = tr.get()
        if not x1t.bits:
            raise tr.fail(x1t.pos, f"<{label}> is never closed")
        if not (x1t.is_integer or x1t.is_string) or x1t.bits & (BEGIN | END):
            raise tr.fail(x1t.pos, f"expected </{label}>, found {x1t.describe()}")
        x1 = _state_ref(tr, g, x1t, adding)
        evt = tr.get()
        if not evt.is_string or evt.bits & (BEGIN | END):
            raise tr.fail(evt.pos, f"malformed transition: expected an event, found "
                                   f"{evt.describe()} (a transition is 'source event "
                                   f"target')")
        if evt.value not in g.events:
            if not new_events:
                raise tr.fail(evt.pos, f"transition uses unknown event {evt.value!r}")
            g.events[_symbol(tr, evt.pos, evt.value, "event")] = DEFAULT_FLAGS
        x2t = tr.get()
        if not (x2t.is_integer or x2t.is_string) or x2t.bits & (BEGIN | END):
            raise tr.fail(x2t.pos, f"malformed transition: expected a state, found "
                                   f"{x2t.describe()}")
        x2 = _state_ref(tr, g, x2t, adding)
        _skip_attributes(tr)
        g.src.append(x1)
        g.ev.append(evt.value)
        g.dst.append(x2)
    tr.read_end(label)


def _read_state_set(tr: TokenReader, g: _Generator, label: str) -> set[int] | np.ndarray:
    tr.read_begin(label)
    fast = _fast_state_set(tr, g, label)
    if fast is not None:
        return fast
    out: set[int] = set()
    while not tr.eos(label):
        t = tr.peek()
        if not t.bits:
            raise tr.fail(t.pos, f"<{label}> is never closed")
        if t.is_integer:
            tr.get()
            idx = int(t.number or 0)
            if idx not in g.state_name:
                raise tr.fail(t.pos, f"<{label}> names state index {idx}, which is not a "
                                     f"state")
            _skip_attributes(tr)
            out.add(idx)
            continue
        if t.is_string:
            tr.get()
            if "#" in t.value:
                raise tr.fail(t.pos, f"<{label}>: {t.value!r} — no '#index' suffix is "
                                     f"allowed here")
            idx = g.by_name.get(t.value, 0)
            if not idx:
                raise tr.fail(t.pos, f"<{label}> names unknown state {t.value!r}")
            _skip_attributes(tr)
            out.add(idx)
            continue
        if t.is_begin("State"):
            tr.get()
            idx = t.attr_int("id") or g.by_name.get(t.attrs.get("name", ""), 0)
            if not idx or idx not in g.state_name:
                raise tr.fail(t.pos, f"<{label}>: cannot tell which state {t.attrs} is")
            out.add(idx)
            tr.read_end("State")
            continue
        if t.is_begin("Consecutive"):
            tr.get()
            a = t.attr_int("from")
            b = t.attr_int("to")
            if tr.peek().is_integer:
                a, b = tr.get().number, tr.get().number
            if not a or b is None or b < a:
                raise tr.fail(t.pos, "invalid range of consecutive states")
            for idx in range(a, b + 1):
                if idx not in g.state_name:
                    raise tr.fail(t.pos, f"<Consecutive> {a} {b}: index {idx} is not a "
                                         f"state")
                out.add(idx)
            tr.read_end("Consecutive")
            continue
        if t.is_begin():
            tr.get()
            tr.read_end(t.value)
            continue
        raise tr.fail(t.pos, f"unexpected {t.describe()} in <{label}>")
    tr.read_end(label)
    return out


def _read_xml(tr: TokenReader, g: _Generator) -> None:
    """The strict XML flavour (``XWrite``), from the token stream."""
    if tr.peek().is_begin("Alphabet"):
        _read_alphabet(tr, g)
    else:
        tr.read_begin("Alphabet")
    tr.read_begin("StateSet")
    while not tr.eos("StateSet"):
        t = tr.get()
        if not t.bits:
            raise tr.fail(t.pos, "<StateSet> is never closed")
        if t.is_begin("Consecutive"):
            a, b = t.attr_int("from"), t.attr_int("to")
            if not a or b is None or b < a:
                raise tr.fail(t.pos, "invalid range of consecutive states")
            _check_range(tr, t, a, b)
            for idx in range(a, b + 1):
                if idx in g.state_name:
                    raise tr.fail(t.pos, f"state index {idx} appears twice")
                g.ins_state(idx, None)
            tr.read_end("Consecutive")
            continue
        if not t.is_begin("State"):
            if t.is_begin():
                tr.read_end(t.value)
            continue
        name = t.attrs.get("name") or None
        if name is not None:
            _symbol(tr, t.pos, name, "state")
        idx = t.attr_int("id") or (g.by_name.get(name, 0) if name else 0)
        if not idx:
            raise tr.fail(t.pos, f"cannot tell the index of the state {t.attrs}")
        if idx in g.state_name:
            raise tr.fail(t.pos, f"state index {idx} appears twice in <StateSet>")
        g.ins_state(idx, name)
        while not tr.eos("State"):
            u = tr.peek()
            if u.is_begin("Initial") or u.is_begin("Marked"):
                tr.get()
                if u.attr_int("value") != 0:
                    into = g.init if u.value == "Initial" else g.marked
                    assert isinstance(into, set)  # the XML reader makes sets
                    into.add(idx)
                tr.read_end(u.value)
                continue
            break
        tr.read_end("State")
    tr.read_end("StateSet")
    tr.read_begin("TransitionRelation")
    while not tr.eos("TransitionRelation"):
        t = tr.get()
        if not t.bits:
            raise tr.fail(t.pos, "<TransitionRelation> is never closed")
        if not t.is_begin("Transition"):
            if t.is_begin():
                tr.read_end(t.value)
            continue
        x1 = t.attr_int("x1") or g.by_name.get(t.attrs.get("x1", ""), 0)
        x2 = t.attr_int("x2") or g.by_name.get(t.attrs.get("x2", ""), 0)
        ev = t.attrs.get("event", "")
        if not x1 or not x2 or x1 not in g.state_name or x2 not in g.state_name:
            raise tr.fail(t.pos, f"transition {t.attrs} names an unknown state")
        if ev not in g.events:
            raise tr.fail(t.pos, f"transition uses unknown event {ev!r}")
        g.src.append(x1)
        g.ev.append(ev)
        g.dst.append(x2)
        tr.read_end("Transition")
    tr.read_end("TransitionRelation")


def _read_generator(text: str, path: str, raw: bytes | None) -> _Generator:
    tr = TokenReader(text, path)
    tr.raw = raw  # type: ignore[attr-defined]  # for the fast path's byte slices
    head = tr.read_begin("Generator")
    g = _Generator(name=head.attrs.get("name", "generator"))
    if tr.peek().is_string and not tr.peek().bits & BEGIN:
        g.name = tr.get().value
    mark = (tr.lex.pos, tr._peek, tr._pending_end, tr.level)
    _read_alphabet(tr, g)
    _read_states(tr, g)
    t = tr.peek()
    if t.is_begin("TransRel") or t.is_begin("T"):
        _read_transrel(tr, g, t.value)
        t = tr.peek()
        if t.is_begin("InitStates") or t.is_begin("I"):
            g.init = _read_state_set(tr, g, t.value)
        t = tr.peek()
        if t.is_begin("MarkedStates") or t.is_begin("M"):
            g.marked = _read_state_set(tr, g, t.value)
    else:  # no <TransRel>: libFAUDES reads the strict XML flavour
        if "<StateSet" not in text and "<TransitionRelation" not in text:
            raise tr.fail(t.pos, f"expected <States> or <TransRel>, found {t.describe()}")
        tr.lex.pos, tr._peek, tr._pending_end, tr.level = mark
        name = g.name
        g = _Generator(name=head.attrs.get("name", name))
        _read_xml(tr, g)
    tr.read_end("Generator")
    return g


def _names(g: _Generator) -> tuple[list[int] | range, Sequence[str]]:
    """The states in index order and their names here (an anonymous state by its index;
    ``#index`` where a named state already has that name)."""
    if g.dense is not None:
        return range(1, len(g.dense) + 1), g.dense
    order = sorted(g.state_name)
    taken = {nm for nm in g.state_name.values() if nm}
    out = []
    for i in order:
        nm = g.state_name[i]
        if not nm:
            nm = str(i)
            while nm in taken:
                nm = "#" + nm
            taken.add(nm)
        out.append(nm)
    return order, out


class _SparsePositions:
    """index -> position for sparse indices (a dense table would be as large as the
    largest index, up to 2^31)."""

    def __init__(self, order: list[int]) -> None:
        self.order = np.asarray(order, dtype=np.int64)

    def __getitem__(self, idx: Any) -> Any:
        return np.searchsorted(self.order, idx)


def _positions(order: list[int] | range) -> np.ndarray | _SparsePositions:
    """A table from libFAUDES index to position in the sorted ``order`` (indices that
    occur in transitions are all declared by now)."""
    if isinstance(order, range):  # 1 … n
        return np.arange(-1, len(order), dtype=np.int64)
    top = max(order, default=0)
    if top > 4 * len(order) + 1024:
        return _SparsePositions(order)
    pos = np.full(top + 1, -1, dtype=np.int64)
    pos[order] = np.arange(len(order))
    return pos


def _automaton(g: _Generator, path: str) -> Automaton:
    order, names = _names(g)
    pos = _positions(order)
    events = [Event(nm, controllable=bool(f & CONTROLLABLE), observable=bool(f & OBSERVABLE))
              for nm, f in g.events.items()]
    eidx = {e.name: i for i, e in enumerate(events)}
    if g.arrays is not None:
        s_idx, ev_local, d_idx = g.arrays
        assert g.event_index_order is not None
        remap = np.array([eidx[nm] for nm in g.event_index_order], dtype=np.int64)
        ev = ev_local if bool((remap == np.arange(remap.size)).all()) else remap[ev_local]
        if g.arrays_are_positions:
            src, dst = s_idx, d_idx
        else:
            src, dst = pos[s_idx], pos[d_idx]
    else:
        src = pos[np.asarray(g.src, dtype=np.int64)]
        ev = np.array([eidx[e] for e in g.ev], dtype=np.int64)
        dst = pos[np.asarray(g.dst, dtype=np.int64)]
    init = pos[_sorted(g.init)] if len(g.init) else np.empty(0, dtype=np.int64)
    src, ev, dst, deterministic = _as_set(src, ev, dst, len(names), len(events))
    deterministic = deterministic and init.size <= 1
    marked = pos[_sorted(g.marked)] if len(g.marked) else np.empty(0, dtype=np.int64)
    try:
        # the fast path's names are checked distinct and plain: no dictionary of them now
        return Automaton.from_arrays(names, events, src, ev, dst, init, marked, name=g.name,
                                     deterministic=deterministic,
                                     names_checked=g.dense is not None,
                                     handed_over=True)  # made here, for this automaton
    except ValidationError as exc:
        raise SpecError(path, None, exc.message) from None


def _sorted(indices: set[int] | np.ndarray) -> np.ndarray:
    return indices if isinstance(indices, np.ndarray) else np.array(sorted(indices),
                                                                   dtype=np.int64)


def _as_set(src: np.ndarray, ev: np.ndarray, dst: np.ndarray, n_states: int,
            n_events: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool]:
    """The transitions sorted, a transition listed twice kept once (libFAUDES's TransSet
    is a set), and whether no (source, event) pair has two targets."""
    increasing, pair_at = _accel.triples_order(src, ev, dst)
    if increasing:
        return src, ev, dst, pair_at < 0
    n, k = max(n_states, 1), max(n_events, 1)
    key = (src.astype(np.int64) * k + ev) * n + dst
    if key.size > 1:
        key = _accel.unique_ints(key)
        dst, rest = key % n, key // n
        src, ev = rest // k, rest % k
    pair = src.astype(np.int64) * k + ev
    return src, ev, dst, not bool((pair[1:] == pair[:-1]).any())


def parse_gen(text: str, path: str = "<gen>", raw: bytes | None = None) -> Automaton:
    """Parse libFAUDES .gen text (token or XML flavour) into an :class:`Automaton`.

    >>> a = parse_gen('<Generator> "G" <Alphabet> a +C+ b </Alphabet> '
    ...               '<States> "1" "3" "2" </States> <TransRel> 1 a 3 3 b 1 </TransRel>'
    ...               '<InitStates> "1" </InitStates> <MarkedStates> 2 </MarkedStates>'
    ...               '</Generator>')
    >>> a.transitions        # a bare 3 is the third state, the one named "2"
    [('1', 'a', '2'), ('2', 'b', '1')]
    >>> sorted(a.marked), sorted(a.controllable)
    (['3'], ['a'])
    """
    return _automaton(_read_generator(text, path, raw), path)


def read_gen_bytes(data: bytes, path: str) -> Automaton:
    """A .gen file's bytes (UTF-8; bytes that are not are read as Latin-1, as libFAUDES
    reads bytes)."""
    raw: bytes | None = data
    try:  # ASCII (as libFAUDES writes): one pass, and the fast path reads the bytes
        text = data.decode("ascii")
    except UnicodeDecodeError:
        raw = None
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError:
            text = data.decode("latin-1")
    return parse_gen(text, path, raw=raw)


# --------------------------------------------------------------------------- fast path
_NOT_PLAIN_TEXT = re.compile(r"[^!-~ \t\r\n]")  # printable ASCII and the usual blanks
_FAST_MIN = 20_000  # characters: smaller sections are read token by token
_RESERVED = {"true", "True", "false", "False", "inf"}


@dataclass
class _Section:
    """A section's body: text offsets, and its bytes as a uint8 view (no copy when the
    file's raw bytes are at hand)."""

    start: int
    end: int
    data: bytes  # holds the body at [offset, offset + end - start)
    offset: int

    @property
    def array(self) -> np.ndarray:
        return np.frombuffer(self.data, dtype=np.uint8, count=self.end - self.start,
                             offset=self.offset)

    def bytes(self) -> bytes:
        return self.data[self.offset:self.offset + self.end - self.start]


def _plain_section(tr: TokenReader, label: str, least: int = 0) -> _Section | None:
    """The body of the section just entered, if it is at least ``least`` characters of
    plain tokens (printable ASCII and blanks, none of ``"'%<>+&=#``: gen_scan._PLAIN), else
    None.  The check runs compiled over the bytes (never without numba)."""
    from .._accel import gen_scan as fast  # numba: imported when a large file asks
    if tr._peek is not None or tr._pending_end is not None or not fast.applies():
        return None
    text = tr.lex.text
    start = tr.lex.pos
    raw: bytes | None = getattr(tr, "raw", None)
    if raw is not None:  # a plain body holds no '<': the first one (memchr) must close it
        end = raw.find(b"<", start)
        if end < 0 or not raw.startswith(f"</{label}>".encode(), end) or end - start < least:
            return None
        section = _Section(start, end, raw, start)
        return section if fast.plain(section.array) else None
    end = text.find(f"</{label}>", start)
    if end < 0 or end - start < least:
        return None
    section = _Section(start, end, text[start:end].encode("utf-8"), 0)
    return section if fast.plain(section.array) else None


_ALPHA_BAD = re.compile(r"[\"'%<>&=#]")
_ALPHA_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.\-]*")
_ALPHA_OPTION = re.compile(r"\+[A-Za-z]*\+")


def _fast_alphabet(tr: TokenReader, g: _Generator, label: str) -> bool:
    """A large <Alphabet> of plain names, each maybe followed by one option ``+CO+``:
    split at once (a million events in well under a second)."""
    if tr._peek is not None or tr._pending_end is not None:
        return False
    text, start = tr.lex.text, tr.lex.pos
    end = text.find(f"</{label}>", start)
    if end < 0 or end - start < _FAST_MIN:
        return False
    body = text[start:end]
    if _ALPHA_BAD.search(body) or _NOT_PLAIN_TEXT.search(body):
        return False
    toks = body.split()
    events: dict[str, int] = {}
    last: str | None = None
    for tok in toks:
        if tok[0] == "+":
            if last is None or not _ALPHA_OPTION.fullmatch(tok):
                return False
            flags = DEFAULT_FLAGS
            for ch, bit, on in (("C", CONTROLLABLE, True), ("c", CONTROLLABLE, False),
                                ("O", OBSERVABLE, True), ("o", OBSERVABLE, False)):
                if ch in tok:
                    flags = flags | bit if on else flags & ~bit
            events[last] = flags
            last = None
            continue
        if tok in _RESERVED or not _ALPHA_NAME.fullmatch(tok):
            return False
        events.pop(tok, None)
        events[tok] = DEFAULT_FLAGS
        last = tok
    g.events.update(events)
    _leave(tr, label, start + len(body))
    return True


def _leave(tr: TokenReader, label: str, end: int) -> None:
    """Past the closing tag of the section whose body ends at ``end``."""
    tr.lex.pos = end + len(label) + 3
    tr.level -= 1


def _fast_states(tr: TokenReader, g: _Generator, label: str) -> bool:
    got = _plain_section(tr, label, _FAST_MIN)
    if got is None:
        return False
    from .._accel import gen_scan as fast
    section = got.bytes()
    buf = np.frombuffer(section, dtype=np.uint8)
    starts, ends, kind, longest, reserved, slots, dup = fast.read_names(buf)
    if kind == 1:  # anonymous states by index
        idx, ok = fast.parse_ints(buf, starts, ends)
        if not ok or _accel.unique_ints(idx).size != idx.size:
            return False
        for i in idx.tolist():
            g.state_name[i] = None
    elif kind == 2:  # plain names, the k-th is state k
        if longest > MAX_NAME_LENGTH or reserved or dup >= 0:
            return False
        names = TokenNames(section, starts, ends)  # decoded when someone asks
        if g.has_states:
            g.state_name.update(zip(range(1, len(names) + 1), names, strict=True))
            g.by_name.update(zip(names, range(1, len(names) + 1), strict=True))
        else:
            g.dense = names
            g.name_table = fast.KeyTable(buf, starts, ends, slots, dup)
    else:
        return False
    _leave(tr, label, got.end)
    return True


def _fast_state_set(tr: TokenReader, g: _Generator, label: str) -> np.ndarray | None:
    """<InitStates>/<MarkedStates> of plain tokens over the fast path's states: all
    indices or all names, looked up at once; None (read token by token, which names any
    culprit) otherwise."""
    from .._accel import gen_scan as fast  # numba: imported when a large file asks
    if g.dense is None:
        return None
    got = _plain_section(tr, label)
    if got is None:
        return None
    buf = got.array
    starts, ends = fast.tokens(buf)
    kind, _, _ = fast.classify(buf, starts, ends)
    n = len(g.dense)
    if kind == 1:
        vals, ok = fast.parse_ints(buf, starts, ends)
        if not ok or (vals.size and (int(vals.min()) < 1 or int(vals.max()) > n)):
            return None
        found = vals
    elif kind == 2:
        table = g.name_table if g.name_table is not None else \
            fast.KeyTable.of_names(list(g.dense))
        g.name_table = table
        rows = table.find(buf, starts, ends)
        if rows is None:
            return None
        found = rows + 1
    else:
        return None
    _leave(tr, label, got.end)
    if found.size < 2 or bool((found[1:] > found[:-1]).all()):
        return found  # a sorted set already (as files are written): no sort
    return _accel.unique_ints(found)


def _fast_transitions(tr: TokenReader, g: _Generator, label: str) -> bool:
    """<TransRel> of plain tokens: states as indices or names, events by name."""
    from .._accel import gen_scan as fast  # numba: imported when a large file asks
    if not g.has_states or not g.events:
        return False
    got = _plain_section(tr, label, _FAST_MIN)
    if got is None:
        return False
    buf = got.array
    dense = g.dense is not None
    named = g.dense if g.dense is not None else \
        [nm for nm in g.state_name.values() if nm]
    if not dense and named and len(named) != len(g.state_name):
        return False  # mixed anonymous and named states: token by token
    event_names = list(g.events)
    events = fast.KeyTable.of_names(event_names)
    if isinstance(g.dense, IndexNames):  # anonymous 1 … n: indices only, no name table
        states = fast.KeyTable.of_names([])
        known = np.zeros(1, dtype=bool)
    elif named:
        states = g.name_table if dense and g.name_table is not None else \
            fast.KeyTable.of_names(list(named))
        if states.duplicate >= 0:
            return False
        known = np.zeros(1, dtype=bool)
    else:
        states = fast.KeyTable.of_names([])
        top = max(g.state_name)
        if top > 4 * len(g.state_name) + 1024:
            return False  # sparse indices: a table as large as the largest is too big
        known = np.zeros(top + 1, dtype=bool)
        known[list(g.state_name)] = True
    # libFAUDES writes the relation of named states by index: the fast path takes both
    triples = fast.transitions(buf, bool(named), states, known, events,
                               rows_by_index=len(named) if dense else 0)
    if triples is None:
        return False
    src, ev, dst = triples
    if not named:
        cols = [src, dst]
    elif dense:  # the k-th name is state k + 1: the rows are the positions
        cols = [src, dst]
        g.arrays_are_positions = True
    else:
        idx_of = np.fromiter((g.by_name[nm] for nm in named), dtype=np.int64,
                             count=len(named))
        cols = [idx_of[src], idx_of[dst]]
    g.arrays = (cols[0], ev, cols[1])
    g.event_index_order = event_names
    _leave(tr, label, got.end)
    return True


# --------------------------------------------------------------------------- writing
_PLAIN_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_.\-]*")


def gen_name_problem(name: str, kind: str) -> str | None:
    """Why libFAUDES could not read ``name`` back as written (None: it can)."""
    why = symbol_problem(name)
    return None if why is None else (f"{why} (a libFAUDES symbol is printable ASCII without "
                                     f"white space, '\"' or '#')")


def _quote(name: str) -> str:
    if _PLAIN_NAME.fullmatch(name) and name not in _RESERVED:
        return name
    esc = (name.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;")
           .replace(">", "&gt;"))
    return f'"{esc}"'


def generate_gen(aut: Automaton) -> str:
    """Token-format text that libFAUDES reads back with the same states, events, flags,
    transitions and so the same languages.  Labels, reasons and progress declarations
    have no place in .gen and are not written.

    >>> from des_auv import Automaton, Event
    >>> print(generate_gen(Automaton(["0.0", "a<b"], [Event("go", controllable=True)],
    ...                              [("0.0", "go", "a<b")], "0.0", ["a<b"], name="m")))
    ... # doctest: +NORMALIZE_WHITESPACE
    <Generator name="m" ftype="System">
    <Alphabet> go +C+ </Alphabet>
    <States> "0.0" "a&lt;b" </States>
    <TransRel> "0.0" go "a&lt;b" </TransRel>
    <InitStates> "0.0" </InitStates>
    <MarkedStates> "a&lt;b" </MarkedStates>
    </Generator>
    """
    for kind, names in (("state", aut.states), ("event", aut.events)):
        for nm in names:
            why = gen_name_problem(nm, kind)
            if why:
                raise DesError(f"{kind} name {nm!r} cannot be written to .gen: {why}")
    sn = [_quote(s) for s in aut.states]
    en = [_quote(e) for e in aut.events]
    alpha = []
    for q, e in zip(en, aut.event_objects, strict=True):
        flags = ("C" if e.controllable else "") + ("" if e.observable else "o")
        alpha.append(f"{q} +{flags}+" if flags else q)
    gname = (aut.name or "generator").replace("&", "&amp;").replace('"', "&quot;") \
        .replace("<", "&lt;").replace(">", "&gt;")
    out = [f'<Generator name="{gname}" ftype="System">', "<Alphabet>", *alpha, "</Alphabet>",
           "<States>", *sn, "</States>", "<TransRel>"]
    out.extend(f"{sn[s]} {en[e]} {sn[d]}" for s, e, d in
               zip(aut.src.tolist(), aut.ev.tolist(), aut.dst.tolist(), strict=True))
    out += ["</TransRel>", "<InitStates>", *(sn[i] for i in aut.initial_states.tolist()),
            "</InitStates>", "<MarkedStates>",
            *(sn[i] for i in np.flatnonzero(aut.marked_mask).tolist()), "</MarkedStates>",
            "</Generator>", ""]
    return "\n".join(out)


def _sniff(text: str) -> bool:
    return "<Generator" in text.lstrip()[:2000]


FORMAT = Format(
    "gen", "libFAUDES generator (.gen, token or XML flavour)", (".gen",),
    frozenset({Carry.NAME, Carry.OBSERVABILITY, Carry.STATE_ORDER, Carry.NO_INITIAL,
               Carry.NONDETERMINISM,
               Carry.INITIAL_STATES, Carry.UNUSED_EVENTS}),
    parse_gen, generate_gen, _sniff, read_bytes=read_gen_bytes)

