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

import re
from pathlib import Path

import numpy as np

from ..automaton import Automaton, Event
from ..errors import DesError, SpecError, ValidationError

__all__ = ["parse_gen", "read_gen", "generate_gen", "write_gen", "faudes_symbol_ok"]

_TOKEN = re.compile(
    r"""(?P<ws>\s+)
      |(?P<comment>%[^\n]*)
      |"(?P<str>[^"]*)"
      |(?P<bad_str>"[^"]*\Z)
      |<(?P<close>/)?(?P<tag>[A-Za-z_][\w.]*)(?P<attrs>(?:\s+[\w.]+\s*=\s*"[^"]*")*)\s*(?P<empty>/)?>
      |(?P<word>[^\s"<]+)
      |(?P<other><)
    """,
    re.VERBOSE,
)
_ATTR = re.compile(r'([\w.]+)\s*=\s*"([^"]*)"')
_PLAIN_SECTION = re.compile(r'["%<+]')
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
    def __init__(self, text: str, path: str) -> None:
        self.text = text
        self.path = path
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

    def section_text(self, name: str) -> tuple[str, int] | None:
        """If the open section ``name`` holds plain tokens only, consume it whole."""
        assert self._peeked is None
        end = self.text.find(f"</{name}>", self.pos)
        if end < 0:
            return None
        body = self.text[self.pos:end]
        if _PLAIN_SECTION.search(body):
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


def parse_gen(text: str, path: str = "<gen>") -> Automaton:
    """Parse libFAUDES token-format text into an :class:`Automaton`."""
    sc = _Scanner(text, path)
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
            names = [str(int(w)) if w.isdigit() else w for w in plain[0].split()]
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
    sidx: dict[str, int] = {}
    for i, nm in enumerate(names):
        if nm in sidx:
            raise sc.fail(st.pos, f"duplicate state name {nm!r} in <States>")
        sidx[nm] = i

    # Transitions
    tr = sc.expect_begin("TransRel")
    src = dst = ev = np.empty(0, dtype=np.int32)
    if tr.kind == "begin":
        fast = _fast_transitions(sc, sidx, eidx)
        if fast is not None:
            src, ev, dst = fast
        else:
            src, ev, dst = _slow_transitions(sc, sidx, eidx)

    def state_list(section: str) -> list[tuple[int, int]]:
        s = sc.expect_begin(section)
        out: list[tuple[int, int]] = []
        if s.kind == "empty":
            return out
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


def _fast_transitions(
    sc: _Scanner, sidx: dict[str, int], eidx: dict[str, int]
) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    saved = sc.pos
    plain = sc.section_text("TransRel")
    if plain is None:
        return None
    toks = plain[0].split()
    m = len(toks) // 3
    try:
        if len(toks) % 3:
            raise KeyError
        src = np.fromiter(map(sidx.__getitem__, toks[0::3]), dtype=np.int32, count=m)
        ev = np.fromiter(map(eidx.__getitem__, toks[1::3]), dtype=np.int32, count=m)
        dst = np.fromiter(map(sidx.__getitem__, toks[2::3]), dtype=np.int32, count=m)
    except KeyError:
        sc.pos = saved  # let the token-by-token reader find and name the culprit
        return None
    return src, ev, dst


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
            raise sc.fail(t.pos, f"transition attributes are not supported ({t.describe()})")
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
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise SpecError(str(path), None, f"cannot read: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise SpecError(str(path), None, "not UTF-8 text") from None
    return parse_gen(text, str(path))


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
