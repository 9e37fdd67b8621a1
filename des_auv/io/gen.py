"""libFAUDES token format (.gen), as ``faudes.System.Write`` produces it.

Grammar (libFAUDES reference, "Token IO"): a ``<Generator name="..." ftype="System">``
element (older files: ``<Generator> "name"``) holding the sections ``<Alphabet>``,
``<States>``, ``<TransRel>``, ``<InitStates>``, ``<MarkedStates>``.  Tokens are
separated by white space; ``%`` starts a comment; names may be quoted; a bare integer
in a state position is a state *index* (we name such a state by its decimal index);
``<Consecutive> a b </Consecutive>`` declares the index range a..b.  An event may be
followed by its attribute token ``+C+`` (controllable), ``+o+`` (unobservable),
``+Co+`` and so on; ``F``/``A`` (forcible, high-level) flags are read and dropped.

Large files are the point of this module: the ``<States>`` and ``<TransRel>``
sections, when they hold plain names only, are split in one call and mapped to
integers through a dict, which keeps a million-state file to a few seconds.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from ..automaton import Automaton, Event
from ..errors import DesError, SpecError, ValidationError

__all__ = ["parse_gen", "read_gen", "generate_gen", "write_gen", "faudes_symbol_ok"]

_TOKEN = re.compile(
    r"""(?P<ws>\s+)
      |(?P<comment>%[^\n]*)
      |"(?P<str>[^"\n]*)"
      |(?P<bad_str>"[^"\n]*)
      |<(?P<close>/)?(?P<tag>[A-Za-z_][\w.]*)(?P<attrs>(?:\s+[\w.]+\s*=\s*"[^"]*")*)\s*(?P<empty>/)?>
      |(?P<word>[^\s"<]+)
      |(?P<other><)
    """,
    re.VERBOSE,
)
_ATTR = re.compile(r'([\w.]+)\s*=\s*"([^"]*)"')
_SYMBOL_OK = re.compile(r"[!-~]+")  # printable ASCII, no space


class _Tok:
    __slots__ = ("kind", "value", "attrs", "pos")

    def __init__(self, kind: str, value: str, pos: int, attrs: dict[str, str] | None = None):
        self.kind = kind  # begin, end, empty, str, word, opt, eof
        self.value = value
        self.pos = pos
        self.attrs = attrs or {}

    def describe(self) -> str:
        return {
            "begin": f"<{self.value}>",
            "end": f"</{self.value}>",
            "empty": f"<{self.value}/>",
            "eof": "the end of the file",
        }.get(self.kind, repr(self.value))


class _Scanner:
    def __init__(self, text: str, path: str, raw: bytes | None = None) -> None:
        self.text = text
        self.path = path
        # For ASCII text, character and byte offsets agree: sections can be sliced as bytes.
        if raw is None and text.isascii():
            raw = text.encode("ascii")
        self.raw = raw
        self.pos = 0
        self._peeked: _Tok | None = None

    def line_at(self, pos: int) -> int:
        return self.text.count("\n", 0, pos) + 1

    def fail(self, pos: int, msg: str) -> SpecError:
        return SpecError(self.path, self.line_at(pos), msg)

    def peek(self) -> _Tok:
        if self._peeked is None:
            self._peeked = self._scan()
        return self._peeked

    def next(self) -> _Tok:
        t = self.peek()
        self._peeked = None
        return t

    def _scan(self) -> _Tok:
        text = self.text
        while True:
            if self.pos >= len(text):
                return _Tok("eof", "", self.pos)
            m = _TOKEN.match(text, self.pos)
            assert m is not None  # the last alternatives match any character
            start, self.pos = self.pos, m.end()
            kind = m.lastgroup
            if kind in ("ws", "comment"):
                continue
            if kind == "str":
                return _Tok("str", m.group("str"), start)
            if kind == "bad_str":
                raise self.fail(start, "unterminated quoted string")
            if kind == "tag" or m.group("tag"):
                name = m.group("tag")
                attrs = dict(_ATTR.findall(m.group("attrs") or ""))
                if m.group("close"):
                    return _Tok("end", name, start)
                return _Tok("empty" if m.group("empty") else "begin", name, start, attrs)
            if kind == "word":
                w = m.group("word")
                if len(w) >= 2 and w[0] == "+" and w[-1] == "+":
                    return _Tok("opt", w[1:-1], start)
                return _Tok("word", w, start)
            raise self.fail(start, "malformed tag")

    def expect_begin(self, name: str) -> _Tok:
        t = self.next()
        if t.kind not in ("begin", "empty") or t.value != name:
            raise self.fail(t.pos, f"expected <{name}>, found {t.describe()}")
        return t

    def section_bytes(self, name: str) -> tuple[bytes, int] | None:
        """Like :meth:`section_text`, as UTF-8 bytes (sliced without a copy of the text)."""
        got = self.section_text(name)
        if got is None:
            return None
        body, start = got
        if self.raw is not None:
            return self.raw[start:start + len(body)], start
        return body.encode("utf-8"), start

    def section_text(self, name: str) -> tuple[str, int] | None:
        """If the open section ``name`` holds plain tokens only, consume it whole."""
        assert self._peeked is None
        end = self.text.find(f"</{name}>", self.pos)
        if end < 0:
            return None
        body = self.text[self.pos:end]
        if any(ch in body for ch in '"%<+'):
            return None
        start = self.pos
        self.pos = end + len(name) + 3
        return body, start


def _state_name(t: _Tok, sc: _Scanner) -> str:
    if t.kind == "str":
        return t.value
    if t.kind == "word":
        return str(int(t.value)) if t.value.isdigit() else t.value
    raise sc.fail(t.pos, f"expected a state, found {t.describe()}")


def parse_gen(text: str, path: str = "<gen>", raw: bytes | None = None) -> Automaton:
    """Parse libFAUDES token-format text into an :class:`Automaton`.

    ``raw``: the same text as ASCII bytes, when the caller has them (saves a copy).
    """
    try:
        return _parse_gen(text, path, raw)
    finally:
        _KEY_CACHE.clear()
        _TABLE_CACHE.clear()


def _parse_gen(text: str, path: str, raw: bytes | None) -> Automaton:
    if text.lstrip().startswith("<?xml"):  # libFAUDES's XML flavour (System.XWrite)
        from .xml_formats import parse_faudes_xml

        return parse_faudes_xml(text, path)
    sc = _Scanner(text, path, raw)
    head = sc.expect_begin("Generator")
    if head.kind == "empty":
        raise sc.fail(head.pos, "empty <Generator/>: no states")
    name = head.attrs.get("name", "")
    if sc.peek().kind == "str":
        name = sc.next().value
    if not name:
        name = Path(path).stem

    # Alphabet
    alpha = sc.expect_begin("Alphabet")
    events: list[Event] = []
    eline: list[int] = []
    if alpha.kind == "begin":
        while True:
            t = sc.next()
            if t.kind == "end":
                if t.value != "Alphabet":
                    raise sc.fail(t.pos, f"expected </Alphabet>, found {t.describe()}")
                break
            if t.kind == "eof":
                raise sc.fail(alpha.pos, "<Alphabet> is never closed")
            if t.kind not in ("word", "str"):
                raise sc.fail(t.pos, f"expected an event name in <Alphabet>, found {t.describe()}")
            ctrl, obs = False, True
            if sc.peek().kind == "opt":
                o = sc.next()
                for ch in o.value:
                    if ch in "Cc":
                        ctrl = ch == "C"
                    elif ch in "Oo":
                        obs = ch == "O"
                    elif ch in "FfAa":
                        pass  # forcible / high-level: not carried
                    else:
                        raise sc.fail(o.pos, f"unknown event attribute '+{o.value}+' "
                                             f"(known flags: C c O o F f A a)")
            events.append(Event(t.value, controllable=ctrl, observable=obs))
            eline.append(t.pos)
    eidx: dict[str, int] = {}
    for i, e in enumerate(events):
        if e.name in eidx:
            first = events[eidx[e.name]]
            what = ("with different attributes" if not first.same_attributes(e) else "")
            raise sc.fail(eline[i], f"event {e.name!r} declared twice {what}".rstrip())
        eidx[e.name] = i

    # States
    st = sc.expect_begin("States")
    names: list[str] = []
    if st.kind == "begin":
        plain = sc.section_text("States")
        if plain is not None:
            names = plain[0].split()
            if any(map(str.isdigit, names)):
                names = [str(int(w)) if w.isdigit() else w for w in names]
        else:
            while True:
                t = sc.next()
                if t.kind == "end":
                    if t.value != "States":
                        raise sc.fail(t.pos, f"expected </States>, found {t.describe()}")
                    break
                if t.kind == "eof":
                    raise sc.fail(st.pos, "<States> is never closed")
                if t.kind == "begin" and t.value == "Consecutive":
                    a, b = sc.next(), sc.next()
                    if not (a.kind == b.kind == "word" and a.value.isdigit() and b.value.isdigit()):
                        raise sc.fail(a.pos, "<Consecutive> needs two state indices")
                    names.extend(str(i) for i in range(int(a.value), int(b.value) + 1))
                    c = sc.next()
                    if c.kind != "end" or c.value != "Consecutive":
                        raise sc.fail(c.pos, f"expected </Consecutive>, found {c.describe()}")
                    continue
                if t.kind == "opt" or t.kind == "begin":
                    raise sc.fail(t.pos, f"state attributes are not supported ({t.describe()})")
                names.append(_state_name(t, sc))
    if len(set(names)) != len(names):
        seen: set[str] = set()
        for nm in names:
            if nm in seen:
                raise sc.fail(st.pos, f"duplicate state name {nm!r} in <States>")
            seen.add(nm)
    lazy: dict[str, dict[str, int]] = {}

    def state_index() -> dict[str, int]:
        if "s" not in lazy:
            lazy["s"] = {nm: i for i, nm in enumerate(names)}
        return lazy["s"]

    # Transitions
    tr = sc.expect_begin("TransRel")
    src = dst = ev = np.empty(0, dtype=np.int32)
    if tr.kind == "begin":
        fast = _fast_transitions(sc, names, events)
        if fast is not None:
            src, ev, dst = fast
        else:
            src, ev, dst = _slow_transitions(sc, state_index(), eidx)

    def state_list(section: str) -> list[tuple[int, int]]:
        s = sc.expect_begin(section)
        out: list[tuple[int, int]] = []
        if s.kind == "empty":
            return out
        plain = sc.section_text(section)
        if plain is not None:
            toks = [str(int(w)) if w.isdigit() else w for w in plain[0].split()]
            if len(toks) <= 16:  # a handful (the initial state): list.index runs in C
                try:
                    return [(names.index(t), plain[1]) for t in toks]
                except ValueError:
                    pass
            else:
                keys, qkeys = _keys_for(names), _keys_for(toks)
                found = (_table_for(keys).find(qkeys) if keys is not None and qkeys is not None
                         else None)
                if found is not None:
                    return [(i, plain[1]) for i in found.tolist()]
            sc.pos = plain[1]  # unknown name: read token by token to name it
        sidx = state_index()
        while True:
            t = sc.next()
            if t.kind == "end":
                if t.value != section:
                    raise sc.fail(t.pos, f"expected </{section}>, found {t.describe()}")
                return out
            if t.kind == "eof":
                raise sc.fail(s.pos, f"<{section}> is never closed")
            nm = _state_name(t, sc)
            if nm not in sidx:
                raise sc.fail(t.pos, f"{section} names unknown state {nm!r}")
            out.append((sidx[nm], t.pos))

    inits = state_list("InitStates")
    marked = state_list("MarkedStates")
    if not inits:
        raise sc.fail(sc.pos, "no initial state (<InitStates> is empty)")
    if len(inits) > 1:
        raise sc.fail(inits[1][1], f"{len(inits)} initial states "
                                   f"{[names[i] for i, _ in inits]} (exactly one is allowed)")
    # Skip further sections we do not carry (e.g. attribute maps), then the end tag.
    while True:
        t = sc.next()
        if t.kind == "end" and t.value == "Generator":
            break
        if t.kind == "eof":
            raise sc.fail(head.pos, "<Generator> is never closed")
        if t.kind == "begin":
            _skip_section(sc, t)
        elif t.kind != "empty":
            raise sc.fail(t.pos, f"unexpected {t.describe()} in <Generator>")
    tail = sc.next()
    if tail.kind != "eof":
        raise sc.fail(tail.pos, f"unexpected {tail.describe()} after </Generator>")
    try:
        return Automaton.from_arrays(names, events, src, ev, dst, inits[0][0],
                                     np.array([i for i, _ in marked], dtype=np.int64),
                                     name=name, check_names=False)
    except ValidationError as exc:
        if exc.kind == "transition" and exc.index is not None:
            raise sc.fail(tr.pos, f"{exc.message} (transition {exc.index + 1} of <TransRel>)"
                          ) from None
        raise sc.fail(head.pos, exc.message) from None


def _skip_section(sc: _Scanner, begin: _Tok) -> None:
    depth = 1
    while depth:
        t = sc.next()
        if t.kind == "eof":
            raise sc.fail(begin.pos, f"<{begin.value}> is never closed")
        if t.kind == "begin":
            depth += 1
        elif t.kind == "end":
            depth -= 1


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


def _iter_token_keys(buf: bytes) -> Iterator[np.ndarray | None]:
    """The tokens of ``buf``, chunk by chunk, as rows of uint64 words (see
    :func:`_chunk_keys`); None for a chunk with stray control characters."""
    for view in _chunk_views(buf):
        yield _chunk_keys(view)


def _widen(rows: np.ndarray, width: int) -> np.ndarray:
    if rows.shape[1] >= width:
        return rows
    return np.pad(rows, ((0, 0), (0, width - rows.shape[1])))


def _token_keys(buf: bytes) -> np.ndarray | None:
    """Each white-space separated token of ``buf`` as a row of little-endian uint64 words."""
    parts: list[np.ndarray] = []
    for part in _iter_token_keys(buf):
        if part is None:
            return None
        parts.append(part)
    if not parts:
        return np.empty((0, 1), dtype="<u8")
    width = max(p.shape[1] for p in parts)
    return np.concatenate([_widen(p, width) for p in parts])


def _chunk_keys(u: np.ndarray) -> np.ndarray | None:
    ws = u <= 32
    # Control characters other than white space: (u - 14) wraps below 18 for 14..31.
    if np.count_nonzero(u < 9) or np.count_nonzero((u - np.uint8(14)) < 18):
        return None
    edges = np.flatnonzero(ws[1:] != ws[:-1])
    starts = edges[ws[edges]] + 1  # white space followed by a token
    ends = edges[~ws[edges]] + 1  # a token followed by white space
    if u.size and not ws[0]:
        starts = np.concatenate(([0], starts))
    if u.size and not ws[-1]:
        ends = np.concatenate((ends, [u.size]))
    if starts.size == 0:
        return np.empty((0, 1), dtype="<u8")
    lens = ends - starts
    width = ((int(lens.max()) + 7) // 8) * 8
    padded = np.concatenate((u, np.zeros(width, dtype=np.uint8)))
    rows = np.lib.stride_tricks.sliding_window_view(padded, width)[starts]
    words = np.ascontiguousarray(rows).view("<u8")
    # Zero the bytes past each token's end (little-endian: low bytes come first).
    for k in range(words.shape[1]):
        words[:, k] &= _BYTE_MASKS[np.clip(lens - 8 * k, 0, 8)]
    return words


_BYTE_MASKS = np.array([(1 << (8 * i)) - 1 for i in range(9)], dtype="<u8")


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


_TABLE_CACHE: dict[int, tuple[np.ndarray, _KeyTable]] = {}


def _table_for(keys: np.ndarray) -> _KeyTable:
    """One hash table per key array (the state names are looked up more than once)."""
    hit = _TABLE_CACHE.get(id(keys))
    if hit is not None and hit[0] is keys:
        return hit[1]
    table = _KeyTable(keys)
    _TABLE_CACHE[id(keys)] = (keys, table)
    return table


_KEY_CACHE: dict[int, tuple[list[str], np.ndarray | None]] = {}


def _keys_for(names: list[str]) -> np.ndarray | None:
    """Token keys of a list of names, remembered while one file is parsed."""
    hit = _KEY_CACHE.get(id(names))
    if hit is not None and hit[0] is names:
        return hit[1]
    keys = _token_keys(" ".join(names).encode("utf-8"))
    _KEY_CACHE[id(names)] = (names, keys)  # cleared when the parse ends
    return keys


def _fast_transitions(
    sc: _Scanner, names: list[str], events: list[Event]
) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """<TransRel> without a Python object per token: chunks of token keys are looked up
    in hash tables of the state and event names as they come."""
    saved = sc.pos
    plain = sc.section_bytes("TransRel")
    if plain is None:
        return None
    state_keys = _keys_for(names) if names else None
    event_keys = _keys_for([e.name for e in events]) if events else None
    if state_keys is None or event_keys is None:
        sc.pos = saved
        return None
    states, evs = _table_for(state_keys), _table_for(event_keys)
    # Two passes over the chunks, each spread over the cores (numpy releases the GIL in
    # the long gathers): token keys per chunk, then lookups per block of whole triples.
    with ThreadPoolExecutor(max_workers=_WORKERS) as pool:
        chunks = list(pool.map(_chunk_keys, _chunk_views(plain[0])))
        if any(c is None for c in chunks):
            sc.pos = saved
            return None
        blocks: list[np.ndarray] = []
        carry = np.empty((0, 1), dtype="<u8")
        for keys in chunks:
            assert keys is not None
            if carry.shape[0]:
                w = max(carry.shape[1], keys.shape[1])
                keys = np.concatenate((_widen(carry, w), _widen(keys, w)))
            usable = keys.shape[0] // 3 * 3
            carry = keys[usable:]
            blocks.append(keys[:usable].reshape(-1, 3, keys.shape[1]))
        if carry.shape[0]:
            sc.pos = saved  # a dangling part of a transition
            return None

        def lookup(tri: np.ndarray) -> tuple[np.ndarray, ...] | None:
            src = _find_runs(states, tri[:, 0])
            ev = evs.find(tri[:, 1])
            dst = states.find(tri[:, 2])
            return None if src is None or ev is None or dst is None else (src, ev, dst)

        out = list(pool.map(lookup, blocks))
    if any(o is None for o in out):
        sc.pos = saved  # let the token-by-token reader find and name the culprit
        return None
    if not out:
        return _empty3()
    return (np.concatenate([o[0] for o in out if o is not None]),
            np.concatenate([o[1] for o in out if o is not None]),
            np.concatenate([o[2] for o in out if o is not None]))


def _find_runs(table: _KeyTable, query: np.ndarray) -> np.ndarray | None:
    """:meth:`_KeyTable.find`, looking up each run of equal rows once (sources come
    grouped in the files libFAUDES and we write)."""
    if query.shape[0] < 2:
        return table.find(query)
    head = np.ones(query.shape[0], dtype=bool)
    head[1:] = (query[1:] != query[:-1]).any(axis=1)
    found = table.find(query[head])
    if found is None:
        return None
    out: np.ndarray = found[np.cumsum(head) - 1]
    return out


def _empty3() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    e = np.empty(0, dtype=np.int32)
    return e, e, e


def _slow_transitions(
    sc: _Scanner, sidx: dict[str, int], eidx: dict[str, int]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    s_l: list[int] = []
    e_l: list[int] = []
    d_l: list[int] = []
    open_pos = sc.pos
    while True:
        t = sc.next()
        if t.kind == "end":
            if t.value != "TransRel":
                raise sc.fail(t.pos, f"expected </TransRel>, found {t.describe()}")
            break
        if t.kind == "eof":
            raise sc.fail(open_pos, "<TransRel> is never closed")
        if t.kind == "opt":
            continue  # a transition attribute: not carried
        if t.kind in ("begin", "empty"):
            raise sc.fail(t.pos, f"expected </TransRel>, found {t.describe()}")
        e, d = sc.next(), sc.next()
        for tok in (e, d):
            if tok.kind not in ("word", "str"):
                raise sc.fail(tok.pos, f"malformed transition: expected a name, found "
                                       f"{tok.describe()} (a transition is 'source event target')")
        s_nm, d_nm = _state_name(t, sc), _state_name(d, sc)
        if s_nm not in sidx:
            raise sc.fail(t.pos, f"transition uses unknown state {s_nm!r}")
        if e.value not in eidx:
            raise sc.fail(e.pos, f"transition uses unknown event {e.value!r}")
        if d_nm not in sidx:
            raise sc.fail(d.pos, f"transition uses unknown state {d_nm!r}")
        s_l.append(sidx[s_nm])
        e_l.append(eidx[e.value])
        d_l.append(sidx[d_nm])
    return (np.array(s_l, dtype=np.int32), np.array(e_l, dtype=np.int32),
            np.array(d_l, dtype=np.int32))


def read_gen(path: str | Path) -> Automaton:
    p = Path(path)
    try:
        data = p.read_bytes()
        text = data.decode("utf-8")
    except OSError as exc:
        raise SpecError(str(path), None, f"cannot read: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise SpecError(str(path), None, "not UTF-8 text") from None
    return parse_gen(text, str(path), raw=data if data.isascii() else None)


def faudes_symbol_ok(name: str) -> bool:
    """Whether libFAUDES accepts ``name`` as a symbol (printable ASCII, no '#' or '\"')."""
    return bool(_SYMBOL_OK.fullmatch(name)) and "#" not in name and '"' not in name


def _quote(name: str) -> str:
    if name.isdigit() or name[0] in "+<%" or name.endswith("+"):
        return f'"{name}"'
    return name


def generate_gen(aut: Automaton) -> str:
    """Token-format text that libFAUDES reads back with the same language and partition.

    Labels, reasons and progress declarations have no place in .gen and are not written.
    """
    for kind, names in (("state", aut.states), ("event", aut.events)):
        for nm in names:
            if not faudes_symbol_ok(nm):
                raise DesError(f"{kind} name {nm!r} cannot be written to .gen: libFAUDES "
                               "symbols are printable ASCII without spaces, '#' or '\"'")
    sn = [_quote(s) for s in aut.states]
    en = [_quote(e) for e in aut.events]
    alpha = []
    for q, e in zip(en, aut.event_objects, strict=True):
        flags = ("C" if e.controllable else "") + ("" if e.observable else "o")
        alpha.append(f"{q} +{flags}+" if flags else q)
    out = [f'<Generator name="{aut.name or "generator"}" ftype="System">', "",
           "<Alphabet>", *alpha, "</Alphabet>", "", "<States>", *sn, "</States>", "",
           "<TransRel>"]
    out.extend(f"{sn[s]} {en[e]} {sn[d]}" for s, e, d in
               zip(aut.src.tolist(), aut.ev.tolist(), aut.dst.tolist(), strict=True))
    out += ["</TransRel>", "", "<InitStates>", sn[aut.initial_index], "</InitStates>", ""]
    marked = np.flatnonzero(aut.marked_mask).tolist()
    if marked:
        out += ["<MarkedStates>", *(sn[i] for i in marked), "</MarkedStates>"]
    else:
        out.append("<MarkedStates/>")
    out += ["", "</Generator>", ""]
    return "\n".join(out)


def write_gen(aut: Automaton, path: str | Path) -> None:
    Path(path).write_text(generate_gen(aut), encoding="utf-8")
