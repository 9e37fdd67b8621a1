"""Large YAML and JSON documents read in bulk, with the same result as the located
loader of :mod:`des_auv.io.located` — the same values and the same lines — at a million
items a second instead of some tens of thousands.

The located loader builds a Python object per YAML node and walks the node graph twice
(the alias bound, then construction); a million-state spec has about five million
nodes.  Almost all of them sit in a few long lists written one item per line, as
des-auv's writers emit them and as people write them:

* YAML — a top-level key whose value is a block list with each item on one line: a
  scalar (``- s7``), a flow list of scalars (``- [s0, a, s1]``) or a flow mapping of
  scalars (``- {id: a, controllable: true}``); or a one-line flow list of scalars
  (``marked: [s0, s5]``).  Such a section is matched with regular expressions over its
  whole text.  The rest of the document, short by then, with each such section replaced
  by ``key: []`` on the same lines, goes through the located loader, which catches
  duplicate keys and every other error with its line.  A section with anything else in
  it — a comment, a blank line, a nested block, an alias, an escape — goes to the
  located loader whole.
* JSON — parsed by the standard library's C parser, with what YAML reads differently
  (a key twice, ``NaN``, ``1e5``, escapes, integers past the digit limit, characters
  YAML refuses, deep nesting) sent to the located loader instead.  A top-level list
  written one item per line (as des-auv writes JSON) gets the lines of its items;
  otherwise everything in a top-level value is on the line of its key.

Scalars are resolved as PyYAML's safe loader resolves them (YAML 1.1): a plain word
that starts with a letter or ``_`` is a string unless it is a boolean
(``true``/``yes``/``on``/``false``/``no``/``off`` in three spellings) or ``null``;
``0`` and ``-?[1-9][0-9]*`` are integers (at most
:data:`~des_auv.limits.MAX_INT_DIGITS` digits); quoted text without escapes is a
string.  Any other scalar sends its section to the located loader, so both paths give
the same document (``tests/test_io_bulk.py`` checks values and lines against it).
"""

from __future__ import annotations

import itertools
import json
import re
from collections.abc import Callable, Iterator
from functools import lru_cache
from typing import Any

from ..limits import MAX_INT_DIGITS, MAX_NESTING

__all__ = ["BULK_MIN_CHARS", "bulk_yaml", "bulk_json", "LineRange"]

BULK_MIN_CHARS = 1 << 17  # smaller documents go through the located loader alone
_MIN_SECTION = 4096  # characters: shorter sections are quick enough the located way

Loader = Callable[[str], Any]


class LineRange:
    """The lines ``start, start + step, …`` of ``n`` items: a list of ints without the
    list (``step`` 0: all on one line)."""

    __slots__ = ("start", "n", "step")

    def __init__(self, start: int, n: int, step: int = 1) -> None:
        self.start, self.n, self.step = start, n, step

    def __len__(self) -> int:
        return self.n

    def __getitem__(self, i: int) -> int:
        if not -self.n <= i < self.n:
            raise IndexError(i)
        return self.start + (i % self.n) * self.step

    def __iter__(self) -> Iterator[int]:
        return (self.start + i * self.step for i in range(self.n))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, (LineRange, list, tuple)):
            return NotImplemented
        return list(self) == list(other)

    def __repr__(self) -> str:
        return f"LineRange({self.start}, {self.n}, {self.step})"


# ------------------------------------------------------------------------ scalars
_WORD = r"[A-Za-z_][A-Za-z0-9_.\-]*"
_INT = rf"-?(?:0|[1-9][0-9]{{0,{MAX_INT_DIGITS - 1}}})"
# What PyYAML's reader accepts, less the line breaks, the quote and (in "…") backslash.
_PRINTABLE = "\t\x20-\x7e\xa0-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff"
_DQ = '"[\t\x20\x21\x23-\x5b\x5d-\x7e\xa0-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]*"'
_SQ = "'[\t\x20-\x26\x28-\x7e\xa0-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]*'"
_SCALAR = f"(?:{_WORD}|{_INT}|{_DQ}|{_SQ})"
_TRUE = frozenset(["true", "True", "TRUE", "yes", "Yes", "YES", "on", "On", "ON"])
_FALSE = frozenset(["false", "False", "FALSE", "no", "No", "NO", "off", "Off", "OFF"])
_NULL = frozenset(["null", "Null", "NULL"])
_SPECIAL = _TRUE | _FALSE | _NULL


def _value(tok: str) -> Any:
    c = tok[0]
    if c == '"' or c == "'":
        return tok[1:-1]
    if c == "-" or "0" <= c <= "9":
        return int(tok)
    if tok in _SPECIAL:
        return True if tok in _TRUE else False if tok in _FALSE else None
    return tok


_SCALAR_TOKEN = re.compile(_SCALAR)
_PAIR = re.compile(rf"({_WORD}):[ \t]+({_SCALAR})")
_SEQ_INNER = rf"[ \t]*((?:{_SCALAR}[ \t]*,[ \t]*)*{_SCALAR})?[ \t]*"
_MAP_INNER = rf"[ \t]*((?:{_WORD}:[ \t]+{_SCALAR}[ \t]*,[ \t]*)*{_WORD}:[ \t]+{_SCALAR})?[ \t]*"


@lru_cache(maxsize=16)
def _item_patterns(indent: str) -> tuple[re.Pattern[str], ...]:
    """Whole-line patterns of block-list items at one indentation: plain words, triples
    of plain words (the two common cases, matched in one pass), then any scalar, flow
    list or flow mapping (line by line)."""
    p = re.escape(indent) + "- "
    return (re.compile(rf"^{p}({_WORD})[ \t]*$", re.M),
            re.compile(rf"^{p}\{{id: ({_WORD})(?:, controllable: (true|false))?"
                       rf"(?:, observable: (true|false))?\}}[ \t]*$", re.M),
            re.compile(rf"^{p}\[({_WORD}), ({_WORD}), ({_WORD})\][ \t]*$", re.M),
            re.compile(rf"{p}({_SCALAR})[ \t]*"),
            re.compile(rf"{p}\[{_SEQ_INNER}\][ \t]*"),
            re.compile(rf"{p}\{{{_MAP_INNER}\}}[ \t]*"))


_HEADER = re.compile(r"([A-Za-z_][A-Za-z0-9_]*):[ \t]*")
_FLOW_HEADER = re.compile(rf"([A-Za-z_][A-Za-z0-9_]*):[ \t]+\[{_SEQ_INNER}\][ \t]*")
_TOP_LINE = re.compile(r"^[^ \t\n\-#]", re.M)
_NOT_ONE_DOCUMENT = re.compile(r"^(?:---|\.\.\.|%)", re.M)


# --------------------------------------------------------------------------- YAML
def bulk_yaml(text: str, load: Loader, located: tuple[type[Any], type[Any]]) -> Any:
    """``text`` as the located loader ``load`` returns it, its long block lists read in
    bulk; ``located`` is (LocatedMap, LocatedList)."""
    if any(ch in text for ch in ("\r", "\x85", "\u2028", "\u2029")) or \
            _NOT_ONE_DOCUMENT.search(text):
        return load(text)  # other line breaks, several documents or directives
    lmap, llist = located
    sections = _sections(text, lmap, llist)
    if not sections:
        return load(text)
    parts, last = [], 0
    for key, (start, end, _, _) in sections.items():
        parts.append(text[last:start])
        parts.append(f"{key}: []" + "\n" * text.count("\n", start, end))
        last = end
    parts.append(text[last:])
    doc: Any = load("".join(parts))
    # Each section must have been read as that key's value at its line; otherwise (a
    # header inside a multi-line string …) the document is not what it seemed.
    if not isinstance(doc, lmap) or any(
            key not in doc or doc[key] != [] or doc.lines.get(key) != header_line
            for key, (_, _, header_line, _) in sections.items()):
        return load(text)
    for key, (_, _, _, value) in sections.items():
        doc[key] = value
        doc.lines[key] = value.line
    return doc


def _sections(text: str, lmap: type, llist: type
              ) -> dict[str, tuple[int, int, int, Any]]:
    """Top-level keys whose value can be read in bulk: key -> (start, end, header line,
    the located list), text[start:end] being the header and the body."""
    tops = [m.start() for m in _TOP_LINE.finditer(text)] + [len(text)]
    out: dict[str, tuple[int, int, int, Any]] = {}
    seen: set[str] = set()
    line, counted = 1, 0
    for pos, nxt in zip(tops, tops[1:], strict=False):
        if nxt - pos < _MIN_SECTION:
            continue
        eol = text.find("\n", pos, nxt)
        eol = nxt if eol < 0 else eol
        m = _HEADER.fullmatch(text, pos, eol)
        flow = None if m else _FLOW_HEADER.fullmatch(text, pos, eol)
        if m is None and flow is None:
            continue
        key = (m or flow).group(1)  # type: ignore[union-attr]
        if key in seen:
            continue  # twice: the located loader says so
        seen.add(key)
        line += text.count("\n", counted, pos)
        counted = pos
        if flow is not None:
            if text[eol:nxt].strip():
                continue
            out[key] = (pos, eol, line, _one_line(flow.group(2) or "", line, llist))
            continue
        end = nxt
        while end > eol + 1 and text[end - 1] == "\n":
            end -= 1  # the newlines before the next key stay with it
        value = _block_list(text[eol + 1:end], line + 1, lmap, llist)
        if value is not None:
            out[key] = (pos, end, line, value)
    return out


def _block_list(body: str, first: int, lmap: type, llist: type) -> Any:
    """A block list with one item a line, or None when a line is anything else."""
    if not body:
        return None
    n = body.count("\n") + 1
    indent = body[:len(body) - len(body.lstrip(" "))]
    if not body.startswith(indent + "- "):
        return None
    words_rx, events_rx, triples_rx, scalar_rx, seq_rx, map_rx = _item_patterns(indent)
    out = llist()
    out.line, out.lines = first, LineRange(first, n)
    words = words_rx.findall(body)
    if len(words) == n and _SPECIAL.isdisjoint(words):
        out.extend(words)
        return out
    if body.startswith(indent + "- {id: "):
        events = events_rx.findall(body)
        if len(events) == n and _SPECIAL.isdisjoint(e[0] for e in events):
            append = out.append
            for k, (name, ctrl, obs) in enumerate(events, first):
                item = lmap(id=name)
                lines = {"id": k}
                if ctrl:
                    item["controllable"], lines["controllable"] = ctrl == "true", k
                if obs:
                    item["observable"], lines["observable"] = obs == "true", k
                item.line, item.lines = k, lines
                append(item)
            return out
    triples = triples_rx.findall(body)
    if len(triples) == n and _SPECIAL.isdisjoint(itertools.chain.from_iterable(triples)):
        append = out.append
        for k, t in enumerate(triples, first):
            item = llist(t)
            item.line, item.lines = k, (k, k, k)
            append(item)
        return out
    for k, row in enumerate(body.split("\n")):
        ln = first + k
        if (m := scalar_rx.fullmatch(row)) is not None:
            out.append(_value(m.group(1)))
        elif (m := seq_rx.fullmatch(row)) is not None:
            out.append(_flow_seq([_value(t) for t in _SCALAR_TOKEN.findall(m.group(1) or "")],
                                 ln, llist))
        elif (m := map_rx.fullmatch(row)) is not None:
            item = _flow_map(m.group(1) or "", ln, lmap)
            if item is None:
                return None
            out.append(item)
        else:
            return None
    return out


def _flow_seq(items: list[Any], line: int, llist: type) -> Any:
    out = llist(items)
    out.line, out.lines = line, (line,) * len(items)
    return out


def _flow_map(inner: str, line: int, lmap: type) -> Any:
    out = lmap()
    out.line, out.lines = line, {}
    for k, v in _PAIR.findall(inner):
        if k in out:
            return None  # a key twice: the located loader says so
        out[k] = _value(v)
        out.lines[k] = line
    return out


def _one_line(inner: str, line: int, llist: type) -> Any:
    return _flow_seq([_value(t) for t in _SCALAR_TOKEN.findall(inner)], line, llist)


# --------------------------------------------------------------------------- JSON
class _Different(Exception):
    """The located loader would read this JSON differently (or refuse it)."""


def _pairs(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out = dict(pairs)
    if len(out) != len(pairs):
        raise _Different  # a key twice
    return out


def _constant(name: str) -> Any:
    raise _Different  # NaN, Infinity


_YAML_FLOAT = re.compile(r"-?[0-9]+\.[0-9]*(?:[eE][-+][0-9]+)?")


def _float(text: str) -> float:
    if not _YAML_FLOAT.fullmatch(text):
        raise _Different  # 1e5 is a string to YAML 1.1
    return float(text)


def _int(text: str) -> int:
    if len(text) - text.startswith("-") > MAX_INT_DIGITS:
        raise _Different
    return int(text)


_NOT_PRINTABLE = re.compile(f"[^\n{_PRINTABLE}]")


def bulk_json(text: str, load: Loader, located: tuple[type, type]) -> Any:
    """A JSON document as ``load`` (the located loader) returns it."""
    if "\\" in text or "\r" in text or _NOT_PRINTABLE.search(text):
        return load(text)
    try:
        data = json.loads(text, object_pairs_hook=_pairs, parse_constant=_constant,
                          parse_int=_int, parse_float=_float)
    except (_Different, ValueError, RecursionError):
        return load(text)
    lmap, llist = located
    if not isinstance(data, dict) or not data:
        return load(text)
    key_lines = _json_key_lines(text, list(data))
    doc = lmap()
    doc.line, doc.lines = text.count("\n", 0, text.find("{")) + 1, {}
    ends = [*key_lines[1:], _closing_line(text)]
    for (key, v), line, nxt in zip(data.items(), key_lines, ends, strict=True):
        items = None
        # "key": [ … one item a line … ], the next key two lines after the last item
        if isinstance(v, list) and nxt == line + len(v) + 2 and v:
            items = LineRange(line + 1, len(v))
        conv = _convert(v, line, items, lmap, llist, 1)
        if conv is _FAIL:
            return load(text)
        doc[key] = conv
        doc.lines[key] = line  # where the value starts: "key": [ …
    return doc


_FAIL = object()
_CONTAINERS = frozenset({list, dict})


def _convert(v: Any, line: int, items: LineRange | None, lmap: type, llist: type,
             depth: int) -> Any:
    if depth > MAX_NESTING:
        return _FAIL
    if isinstance(v, list):
        out = llist()
        lines = items if items is not None else LineRange(line, len(v), 0)
        out.line, out.lines = line, lines
        kinds = set(map(type, v))
        if not kinds & _CONTAINERS:  # scalars only
            out.extend(v)
            return out
        if kinds == {list} and _CONTAINERS.isdisjoint(map(type, itertools.chain.from_iterable(v))):
            append = out.append  # lists of scalars (transitions), each on its line
            for x, ln in zip(v, lines, strict=True):
                item = llist(x)
                item.line, item.lines = ln, (ln,) * len(x)
                append(item)
            return out
        if kinds == {dict} and _CONTAINERS.isdisjoint(
                map(type, itertools.chain.from_iterable(map(dict.values, v)))):
            append = out.append  # mappings of scalars (events), each on its line
            for x, ln in zip(v, lines, strict=True):
                item = lmap(x)
                item.line, item.lines = ln, dict.fromkeys(x, ln)
                append(item)
            return out
        for x, ln in zip(v, lines, strict=True):
            if type(x) is list or type(x) is dict:
                c = _convert(x, ln, None, lmap, llist, depth + 1)
                if c is _FAIL:
                    return _FAIL
                out.append(c)
            else:
                out.append(x)
        return out
    if isinstance(v, dict):
        m = lmap()
        m.line, m.lines = line, {}
        for k, x in v.items():
            c = _convert(x, line, None, lmap, llist, depth + 1)
            if c is _FAIL:
                return _FAIL
            m[k] = c
            m.lines[k] = line
        return m
    return v


def _json_key_lines(text: str, keys: list[str]) -> list[int]:
    """The line of each top-level key, found in order at the first key's indentation
    (the first line of the document where that cannot be told)."""
    first = text.find("{") + 1
    out: list[int] = []
    pos, line = first, text.count("\n", 0, first) + 1
    indent: str | None = None
    for key in keys:
        quoted = re.escape(json.dumps(key, ensure_ascii=False))
        if indent is None:
            m = re.compile(rf"^([ \t]*){quoted}[ \t]*:", re.M).search(text, pos)
            if m is None:
                return [line] * len(keys)
            indent = m.group(1)
        else:
            m = re.compile(rf"^{re.escape(indent)}{quoted}[ \t]*:", re.M).search(text, pos)
            if m is None:
                return [*out, *[out[-1] if out else line] * (len(keys) - len(out))]
        line += text.count("\n", pos, m.start())
        pos = m.start()
        out.append(line)
    return out


def _closing_line(text: str) -> int:
    return text.count("\n", 0, text.rfind("}")) + 1
