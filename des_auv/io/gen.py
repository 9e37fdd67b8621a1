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

Large files take a vectorised path: ``<States>`` and ``<TransRel>`` sections of plain
tokens are split with numpy and resolved through an open-addressing hash table of the
names (and integer parsing for indices), a million states in about a second.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..automaton import Automaton, Event
from ..errors import DesError, SpecError, ValidationError
from ..limits import MAX_DECLARED_STATES, MAX_NAME_LENGTH
from .format import Carry, Format
from .gen_tokens import BEGIN, END, INTEGER, STRING, Tok, TokenReader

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
    dense: list[str] | None = None
    src: list[int] = field(default_factory=list)
    ev: list[str] = field(default_factory=list)
    dst: list[int] = field(default_factory=list)
    arrays: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None  # fast path: idx, ev, idx
    event_index_order: list[str] | None = None
    init: set[int] = field(default_factory=set)
    marked: set[int] = field(default_factory=set)

    @property
    def state_name(self) -> dict[int, str | None]:
        self._materialise()
        return self._state_name

    @property
    def by_name(self) -> dict[str, int]:
        self._materialise()
        return self._by_name

    def _materialise(self) -> None:
        if self.dense is not None:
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
                    if not suffix.isdigit():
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


def _read_state_set(tr: TokenReader, g: _Generator, label: str) -> set[int]:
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
                    (g.init if u.value == "Initial" else g.marked).add(idx)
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


def _names(g: _Generator) -> tuple[list[int] | range, list[str]]:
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
        src, ev, dst = pos[s_idx], remap[ev_local], pos[d_idx]
    else:
        src = pos[np.asarray(g.src, dtype=np.int64)]
        ev = np.array([eidx[e] for e in g.ev], dtype=np.int64)
        dst = pos[np.asarray(g.dst, dtype=np.int64)]
    # A transition listed twice is one transition (libFAUDES's TransSet is a set).
    n, k = max(len(names), 1), max(len(events), 1)
    key = (src * k + ev) * n + dst
    if key.size > 1 and not bool((key[1:] > key[:-1]).all()):
        key = np.unique(key)
        dst, rest = key % n, key // n
        src, ev = rest // k, rest % k
    init = pos[sorted(g.init)] if g.init else np.empty(0, dtype=np.int64)
    pair = src * k + ev
    deterministic = init.size <= 1 and not bool((pair[1:] == pair[:-1]).any()) \
        if pair.size > 1 else init.size <= 1
    marked = pos[sorted(g.marked)] if g.marked else np.empty(0, dtype=np.int64)
    try:
        # the fast path's names are checked distinct and plain: no dictionary of them now
        return Automaton.from_arrays(names, events, src, ev, dst, init, marked, name=g.name,
                                     deterministic=deterministic,
                                     names_checked=g.dense is not None)
    except ValidationError as exc:
        raise SpecError(path, None, exc.message) from None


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
    try:
        return _automaton(_read_generator(text, path, raw), path)
    finally:
        _KEY_CACHE.clear()
        _TABLE_CACHE.clear()


def read_gen_bytes(data: bytes, path: str) -> Automaton:
    """A .gen file's bytes (UTF-8; bytes that are not are read as Latin-1, as libFAUDES
    reads bytes)."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        text = data.decode("latin-1")
    return parse_gen(text, path, raw=data if data.isascii() else None)


# --------------------------------------------------------------------------- fast path
_PLAIN_BAD = re.compile(r"[\"'%<>+&=#]")
_NOT_PLAIN_TEXT = re.compile(r"[^!-~ \t\r\n]")  # printable ASCII and the usual blanks
_FAST_MIN = 20_000  # characters: smaller sections are read token by token
_RESERVED = {"true", "True", "false", "False", "inf"}


def _plain_section(tr: TokenReader, label: str) -> tuple[str, int] | None:
    """The body of the section just entered when it holds plain tokens only (then it is
    consumed whole), else None."""
    if tr._peek is not None or tr._pending_end is not None:
        return None
    text = tr.lex.text
    start = tr.lex.pos
    end = text.find(f"</{label}>", start)
    if end < 0 or end - start < _FAST_MIN:
        return None
    body = text[start:end]
    if not _plain_text(tr, body, start):
        return None
    return body, start


# printable ASCII and the usual blanks, but none of _PLAIN_BAD's characters
_PLAIN_BYTES = bytes(sorted(set(range(33, 127)) - set(b"\"'%<>+&=#") | set(b" \t\r\n")))


def _plain_text(tr: TokenReader, body: str, start: int) -> bool:
    """No character of _PLAIN_BAD, nothing but printable ASCII and blanks: on the raw
    bytes, by deleting every allowed byte (C speed) and seeing whether any is left."""
    raw: bytes | None = getattr(tr, "raw", None)
    if raw is not None:
        return not raw[start:start + len(body)].translate(None, _PLAIN_BYTES)
    return not (_PLAIN_BAD.search(body) or _NOT_PLAIN_TEXT.search(body))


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
    _leave(tr, label, start, body)
    return True


def _leave(tr: TokenReader, label: str, start: int, body: str) -> None:
    tr.lex.pos = start + len(body) + len(label) + 3
    tr.level -= 1


def _section_bytes(tr: TokenReader, body: str, start: int) -> bytes:
    raw: bytes | None = getattr(tr, "raw", None)
    if raw is not None:
        return raw[start:start + len(body)]
    return body.encode("utf-8")


def _fast_states(tr: TokenReader, g: _Generator, label: str) -> bool:
    got = _plain_section(tr, label)
    if got is None:
        return False
    body, start = got
    toks = _tokens(_section_bytes(tr, body, start), checked=True)
    if toks is None:
        return False
    words, lens, first, digits = toks
    if digits.all():
        idx = _parse_ints(words, lens)
        if idx is None or np.unique(idx).size != idx.size:
            return False
        for i in idx.tolist():
            g.state_name[i] = None
    else:
        names = body.split()
        if not _all_plain_names(first, digits) or len(names) != lens.size or \
                int(lens.max(initial=0)) > MAX_NAME_LENGTH or \
                not _RESERVED.isdisjoint(names) or len(set(names)) != len(names):
            return False
        if g.has_states:
            g.state_name.update(zip(range(1, len(names) + 1), names, strict=True))
            g.by_name.update(zip(names, range(1, len(names) + 1), strict=True))
        else:
            g.dense = names
            _KEY_CACHE[id(names)] = (names, words)  # the names' tokens: read just now
    _leave(tr, label, start, body)
    return True


def _fast_state_set(tr: TokenReader, g: _Generator, label: str) -> set[int] | None:
    """<InitStates>/<MarkedStates> of plain tokens over the fast path's states: all
    indices or all names, looked up at once; None (read token by token, which names any
    culprit) otherwise."""
    if g.dense is None or tr._peek is not None or tr._pending_end is not None:
        return None
    text, start = tr.lex.text, tr.lex.pos
    end = text.find(f"</{label}>", start)
    if end < 0:
        return None
    body = text[start:end]
    if not _plain_text(tr, body, start):
        return None
    toks = _tokens(_section_bytes(tr, body, start), checked=True)
    if toks is None:
        return None
    words, lens, first, digits = toks
    n = len(g.dense)
    if lens.size == 0:
        found = np.empty(0, dtype=np.int64)
    elif digits.all():
        vals = _parse_ints(words, lens)
        if vals is None or int(vals.min()) < 1 or int(vals.max()) > n:
            return None
        found = vals
    elif _all_plain_names(first, digits):
        got = _lookup(_table_for(_keys_for(g.dense)), words)
        if got is None:
            return None
        found = got.astype(np.int64) + 1
    else:
        return None
    _leave(tr, label, start, body)
    return set(np.unique(found).tolist())


def _all_plain_names(first: np.ndarray, digits: np.ndarray) -> bool:
    letter = ((first >= 65) & (first <= 90)) | ((first >= 97) & (first <= 122)) | (first == 95)
    return bool((letter & ~digits).all())


def _fast_transitions(tr: TokenReader, g: _Generator, label: str) -> bool:
    """<TransRel> of plain tokens: states as indices or names, events by name."""
    if not g.has_states or not g.events:
        return False
    got = _plain_section(tr, label)
    if got is None:
        return False
    body, start = got
    buf = _section_bytes(tr, body, start)
    dense = g.dense is not None
    named = g.dense if g.dense is not None else \
        [nm for nm in g.state_name.values() if nm]
    if not dense and named and len(named) != len(g.state_name):
        return False  # mixed anonymous and named states: token by token
    event_names = list(g.events)
    with ThreadPoolExecutor(max_workers=_WORKERS) as pool:  # numpy lets go of the GIL
        chunks = list(pool.map(lambda v: _chunk_tokens(v, True, not named),
                               _chunk_views(buf)))
    if any(c is None for c in chunks):
        return False
    # Regroup the tokens into whole triples across chunk borders.
    width = max(c[0].shape[1] for c in chunks if c is not None) if chunks else 1
    words = np.concatenate([_widen(c[0], width) for c in chunks if c is not None]) \
        if chunks else np.empty((0, 1), dtype="<u8")
    lens = np.concatenate([c[1] for c in chunks if c is not None]) if chunks else \
        np.empty(0, dtype=np.int64)
    digits = np.concatenate([c[3] for c in chunks if c is not None]) if chunks else \
        np.empty(0, dtype=bool)
    if lens.size % 3:
        return False
    ev_table = _table_for(_keys_for(event_names))
    if named:
        name_table = _table_for(_keys_for(named))  # built here: the cache is not shared

        def find(col: int) -> np.ndarray | None:
            return _lookup(name_table, words[col::3], col == 0)  # sources come in runs
        # the three columns looked up at once (numpy lets go of the GIL); a token found
        # among the names is one of them (plain names all)
        with ThreadPoolExecutor(max_workers=3) as pool:
            jobs = [pool.submit(_lookup, ev_table, words[1::3]),
                    pool.submit(find, 0), pool.submit(find, 2)]
            evs, found_src, found_dst = (j.result() for j in jobs)
        if evs is None or found_src is None or found_dst is None:
            return False
        if dense:  # the k-th name is state k + 1
            cols = [found_src.astype(np.int64) + 1, found_dst.astype(np.int64) + 1]
        else:
            idx_of = np.fromiter((g.by_name[nm] for nm in named), dtype=np.int64,
                                 count=len(named))
            cols = [idx_of[found_src], idx_of[found_dst]]
    else:
        evs = _lookup(ev_table, words[1::3])
        if evs is None:
            return False
        cols = []
        known = np.zeros(max(g.state_name) + 1, dtype=bool)
        known[list(g.state_name)] = True
        for col in (0, 2):
            if not digits[col::3].all():
                return False
            vals = _parse_ints(words[col::3], lens[col::3])
            if vals is None or int(vals.max(initial=0)) >= known.size or \
                    not known[vals].all():
                return False
            cols.append(vals)
    g.arrays = (cols[0], evs.astype(np.int64), cols[1])
    g.event_index_order = event_names
    _leave(tr, label, start, body)
    return True


_CHUNK = 1 << 22  # 4 MiB: temporaries stay in cache and need no fresh pages
_WORKERS = max(1, min(4, os.cpu_count() or 1))
_WS_BYTE = re.compile(rb"\s")


def _chunk_views(buf: bytes) -> Iterator[np.ndarray]:
    """``buf`` as uint8 views of a few MiB each, cut at white space."""
    pos, n = 0, len(buf)
    while pos < n:
        end = min(pos + _CHUNK, n)
        if end < n:  # move the cut to white space so no token is split
            m = _WS_BYTE.search(buf, end)
            end = m.start() if m else n
        yield np.frombuffer(buf, dtype=np.uint8, count=end - pos, offset=pos)
        pos = end


def _widen(rows: np.ndarray, width: int) -> np.ndarray:
    if rows.shape[1] >= width:
        return rows
    return np.pad(rows, ((0, 0), (0, width - rows.shape[1])))


def _chunk_tokens(u: np.ndarray, checked: bool = False, with_digits: bool = True
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
    """The white-space separated tokens of a chunk: (rows of little-endian uint64 words,
    zero past the token's end; lengths; first bytes; all-digits, or an empty array
    without ``with_digits``); None with control characters other than white space —
    unless ``checked`` (the caller has seen printable ASCII and blanks only)."""
    ws = u <= 32
    if not checked and (np.count_nonzero(u < 9) or np.count_nonzero((u - np.uint8(14)) < 18)
                        or np.count_nonzero(u == 127)):
        return None
    edges = np.flatnonzero(ws[1:] != ws[:-1])
    at_ws = ws[edges]
    starts = edges[at_ws] + 1  # white space followed by a token
    ends = edges[~at_ws] + 1  # a token followed by white space
    del edges, at_ws
    if u.size and not ws[0]:
        starts = np.concatenate(([0], starts))
    if u.size and not ws[-1]:
        ends = np.concatenate((ends, [u.size]))
    if starts.size == 0:
        return (np.empty((0, 1), dtype="<u8"), np.empty(0, dtype=np.int64),
                np.empty(0, dtype=np.uint8), np.empty(0, dtype=bool))
    lens = (ends - starts).astype(np.int64)
    width = ((int(lens.max()) + 7) // 8) * 8
    padded = np.concatenate((u, np.zeros(width, dtype=np.uint8)))
    rows = np.ascontiguousarray(np.lib.stride_tricks.sliding_window_view(padded, width)[starts])
    words = rows.view("<u8")
    # zero the bytes past each token's end, a word at a time (cheaper than a byte mask)
    full = np.uint64(0xFFFFFFFFFFFFFFFF)
    for j in range(width // 8):
        keep = np.clip(lens - 8 * j, 0, 8).astype(np.uint64)
        words[:, j] &= np.where(keep == 8, full, (np.uint64(1) << (keep * np.uint64(8)
                                                                    % np.uint64(64))) -
                                np.uint64(1))
    first = rows[:, 0].copy()
    if not with_digits:
        return words, lens, first, np.empty(0, dtype=bool)
    isdig = (rows - np.uint8(48)) < 10  # '0'…'9'; the zero padding wraps to 208
    inside = np.arange(width)[None, :] < lens[:, None]
    digits = (isdig | ~inside).all(axis=1)
    return words, lens, first, np.asarray(digits, dtype=bool)


def _parse_ints(words: np.ndarray, lens: np.ndarray) -> np.ndarray | None:
    """Decimal tokens (all digits) as integers; None beyond 18 digits.  Column by
    column, in arithmetic (no masked copies)."""
    if lens.size == 0:
        return np.empty(0, dtype=np.int64)
    top = int(lens.max())
    if top > 18:
        return None
    rows = np.ascontiguousarray(words).view(np.uint8).reshape(lens.size, -1)
    val = np.zeros(lens.size, dtype=np.int64)
    for j in range(top):
        d = rows[:, j].astype(np.int64) - 48
        val = np.where(lens > j, val * 10 + d, val)
    return val


_MIX = np.uint64(0x9E3779B97F4A7C15)


def _hash_rows(rows: np.ndarray, bits: int) -> np.ndarray:
    h = np.zeros(rows.shape[0], dtype=np.uint64)
    with np.errstate(over="ignore"):
        for j in range(rows.shape[1]):
            h = (h ^ rows[:, j]) * _MIX
            h ^= h >> np.uint64(29)
        out: np.ndarray = (h * _MIX) >> np.uint64(64 - bits)
        return out


_SLOT = np.dtype([("word", "<u8"), ("row", "<i8")])


class _KeyTable:
    """Row index of unique uint64-word keys: a vectorised open-addressing hash table.

    Linear probing, with every pending key placed or probed at once per round, so the
    cost is a few long gathers rather than a Python loop over keys.  Each slot holds
    the key's first word beside its row, so a probe costs one cache line.
    """

    def __init__(self, keys: np.ndarray) -> None:
        self.keys = keys
        n = keys.shape[0]
        self.bits = max(4, int(n).bit_length() + 1)
        self.mask = np.int64((1 << self.bits) - 1)
        slots = np.zeros(1 << self.bits, dtype=_SLOT)
        slots["row"] = -1
        rows = slots["row"]
        pos = _hash_rows(keys, self.bits).astype(np.int64)
        pending = np.arange(n)
        while pending.size:
            p = pos[pending]
            free = rows[p] < 0
            cand, cpos = pending[free], p[free]
            rows[cpos] = cand  # where several claim one slot, one of them wins ...
            won = np.zeros(n, dtype=bool)
            won[cand[rows[cpos] == cand]] = True  # ... and the others see it
            pending = pending[~won[pending]]
            pos[pending] = (pos[pending] + 1) & self.mask
        used = rows >= 0
        slots["word"][used] = keys[rows[used], 0]
        self.slots = slots

    def find(self, query: np.ndarray) -> np.ndarray | None:
        """Index of each query row, or None if one is not in the table."""
        w = self.keys.shape[1]
        if query.shape[1] > w:
            if query[:, w:].any():
                return None  # longer than every key
            query = query[:, :w]
        query = _widen(query, w)
        m = query.shape[0]
        out = np.empty(m, dtype=np.int32)
        if self.keys.shape[0] == 0:
            return None if m else out
        step = 1 << 19
        for lo in range(0, m, step):  # in slices: the temporaries stay small and warm
            q = query[lo:lo + step]
            qpos = _hash_rows(q, self.bits).astype(np.int64)
            todo = np.arange(q.shape[0])
            while todo.size:
                rec = self.slots[qpos[todo]]
                row = rec["row"]
                if (row < 0).any():
                    return None  # an empty slot: that key is not in the table
                hit = rec["word"] == q[todo, 0]
                if w > 1:
                    hit[hit] = (self.keys[row[hit], 1:] == q[todo[hit], 1:]).all(axis=1)
                out[lo + todo[hit]] = row[hit]
                todo = todo[~hit]
                qpos[todo] = (qpos[todo] + 1) & self.mask
        return out


def _lookup(table: _KeyTable, query: np.ndarray, runs: bool = False) -> np.ndarray | None:
    """:meth:`_KeyTable.find`; with ``runs``, each run of equal rows looked up once
    (sources come grouped in the files libFAUDES and we write)."""
    if not runs or query.shape[0] < 2:
        return table.find(query)
    head = np.ones(query.shape[0], dtype=bool)
    head[1:] = (query[1:] != query[:-1]).any(axis=1)
    found = table.find(query[head])
    if found is None:
        return None
    out: np.ndarray = found[np.cumsum(head) - 1]
    return out


_TABLE_CACHE: dict[int, tuple[np.ndarray, _KeyTable]] = {}
_KEY_CACHE: dict[int, tuple[list[str], np.ndarray]] = {}


def _table_for(keys: np.ndarray) -> _KeyTable:
    """One hash table per key array (the state names are looked up more than once)."""
    hit = _TABLE_CACHE.get(id(keys))
    if hit is not None and hit[0] is keys:
        return hit[1]
    table = _KeyTable(keys)
    _TABLE_CACHE[id(keys)] = (keys, table)
    return table


def _keys_for(names: list[str]) -> np.ndarray:
    """Token keys of a list of plain names, remembered while one file is parsed."""
    hit = _KEY_CACHE.get(id(names))
    if hit is not None and hit[0] is names:
        return hit[1]
    got = _tokens(" ".join(names).encode("utf-8"))
    keys = got[0] if got is not None else np.empty((0, 1), dtype="<u8")
    _KEY_CACHE[id(names)] = (names, keys)  # cleared when the parse ends
    return keys


def _tokens(buf: bytes, checked: bool = False
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
    parts = [_chunk_tokens(v, checked) for v in _chunk_views(buf)]
    if any(p is None for p in parts):
        return None
    ok = [p for p in parts if p is not None]
    if not ok:
        return (np.empty((0, 1), dtype="<u8"), np.empty(0, dtype=np.int64),
                np.empty(0, dtype=np.uint8), np.empty(0, dtype=bool))
    width = max(p[0].shape[1] for p in ok)
    return (np.concatenate([_widen(p[0], width) for p in ok]),
            np.concatenate([p[1] for p in ok]), np.concatenate([p[2] for p in ok]),
            np.concatenate([p[3] for p in ok]))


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

