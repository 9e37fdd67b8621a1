"""libFAUDES's token stream, as ``faudes::Token`` and ``faudes::TokenReader`` read it
(libFAUDES ``cfl_token.cpp``, ``cfl_tokenreader.cpp``) — the layer under the .gen reader.

A token is one of: a quoted string (``"…"`` or ``'…'``, XML entities decoded, runs of
control characters read as one blank), an option (``+…+``), markup (``<Tag a="v">``,
``</Tag>``, ``<Tag/>`` read as a begin and an end; comments, processing instructions,
CDATA and document type declarations skipped), or a bare word up to white space or
markup.  A bare word is also *interpreted as a number* the way libFAUDES does: decimal
digits are an Integer, ``0x…`` an Integer16 (also an Integer), ``true``/``false``/``inf``
Integers too, ``1.5`` or ``-3`` a Float — which is why a bare ``1`` in a state position is
a state *index*, not a name.  ``%`` starts a comment to the end of the line (only where a
token would start).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from ..errors import SpecError

__all__ = ["Tok", "Lexer", "TokenReader", "interpret_number", "STRING", "INTEGER",
           "INTEGER16", "BOOLEAN", "FLOAT", "OPTION", "BEGIN", "END", "BINARY"]

# Type bits, as faudes::Token's.
STRING, INTEGER, INTEGER16, BOOLEAN, FLOAT, OPTION, BEGIN, END, BINARY = (
    1 << i for i in range(9))

_ENTITIES = {"&amp;": "&", "&quot;": '"', "&apos;": "'", "&lt;": "<", "&gt;": ">"}
_ENTITY = re.compile(r"&[^;\s]*;")
_CTRL_RUN = re.compile(r"[\x00-\x1f\x7f]+")


def _unescape(s: str) -> str:
    if "&" in s:
        s = _ENTITY.sub(lambda m: _ENTITIES.get(m.group(0), m.group(0)), s)
    if _CTRL_RUN.search(s):
        s = _CTRL_RUN.sub(" ", s)
    return s


def interpret_number(s: str) -> tuple[int, int | None]:
    """(type bits, integer value) of a bare word, as ``Token::InterpretNumber``."""
    if s in ("inf", "+inf"):
        return INTEGER | FLOAT, (1 << 63) - 1
    if s == "-inf":
        return FLOAT | INTEGER, -(1 << 63) + 1
    if s in ("true", "True"):
        return INTEGER | BOOLEAN, 1
    if s in ("false", "False"):
        return INTEGER | BOOLEAN, 0
    base, comma, minus, ok, iv = 10, -1, False, False, 0
    for cnt, c in enumerate(s, 1):
        if c == "x" and iv == 0 and cnt == 2 and comma < 0 and not minus:
            base = 16
            continue
        if c == "-" and cnt == 1:
            minus = True
            continue
        if c == "." and comma < 0 and base == 10:
            comma = 0
            continue
        if base == 10 and c not in "0123456789" or base == 16 and c not in \
                "0123456789abcdefABCDEF":
            return 0, None
        iv = base * iv + int(c, 16)
        if comma >= 0:
            comma += 1
        ok = True
    if not ok:
        return 0, None
    kind = FLOAT
    if comma <= 0 and not minus:
        kind |= INTEGER
        if base == 16:
            kind |= INTEGER16
        for _ in range(max(comma, 0)):
            iv //= base
        return kind, iv
    return kind, None


@dataclass
class Tok:
    """A token: type bits, its string value, integer value where it is an Integer, the
    attributes of a tag, and where it starts (character offset)."""

    bits: int
    value: str
    pos: int
    number: int | None = None
    attrs: dict[str, str] = field(default_factory=dict)

    def is_begin(self, label: str | None = None) -> bool:
        return bool(self.bits & BEGIN) and (label is None or self.value == label)

    def is_end(self, label: str | None = None) -> bool:
        return bool(self.bits & END) and not self.bits & BEGIN and (
            label is None or self.value == label)

    @property
    def is_string(self) -> bool:
        return bool(self.bits & STRING)

    @property
    def is_integer(self) -> bool:
        return bool(self.bits & INTEGER)

    @property
    def is_integer16(self) -> bool:
        return bool(self.bits & INTEGER16)

    @property
    def is_option(self) -> bool:
        return bool(self.bits & OPTION)

    @property
    def kind(self) -> int:
        """The single type ``Token::Type()`` reports (its order of precedence)."""
        for b in (BEGIN, END, INTEGER16, BOOLEAN, INTEGER, FLOAT, OPTION, BINARY, STRING):
            if self.bits & b:
                return b
        return 0

    def describe(self) -> str:
        if self.bits & BEGIN:
            return f"<{self.value}>"
        if self.bits & END:
            return f"</{self.value}>"
        if not self.bits:
            return "the end of the file"
        return repr(self.value)

    def attr_int(self, name: str) -> int | None:
        v = self.attrs.get(name)
        if v is None:
            return None
        bits, num = interpret_number(v)
        return num if bits & INTEGER else None


_SPACE = re.compile(r"[\x00-\x20\x7f]+")
_BARE = re.compile(r"[^\x00-\x20\x7f<>]+")
_QUOTED = {'"': re.compile(r'"([^"<>]*)"'), "'": re.compile(r"'([^'<>]*)'")}
_OPTION = re.compile(r"\+([^+<>]*)\+")
_TAG = re.compile(r"<(/?)([A-Za-z_:][^\s/>]*)((?:\s+[^\s=/>]+\s*=\s*(?:\"[^\"]*\"|'[^']*'|"
                  r"[^\s>]+))*)\s*(/?)>")
_ATTR = re.compile(r"([^\s=/>]+)\s*=\s*(?:\"([^\"]*)\"|'([^']*)'|([^\s>]+))")
_SKIPPED = (("<!--", "-->"), ("<?", "?>"), ("<![CDATA[", "]]>"), ("<!", ">"))


class Lexer:
    """The tokens of a text, one at a time (with an end-of-file token at the end)."""

    def __init__(self, text: str, path: str) -> None:
        self.text = text
        self.path = path
        self.pos = 0

    def line_at(self, pos: int) -> int:
        return self.text.count("\n", 0, pos) + 1

    def fail(self, pos: int, msg: str) -> SpecError:
        return SpecError(self.path, self.line_at(pos), msg)

    def next(self) -> Tok:
        text, n = self.text, len(self.text)
        while True:
            m = _SPACE.match(text, self.pos)
            if m:
                self.pos = m.end()
            if self.pos >= n:
                return Tok(0, "", n)
            c = text[self.pos]
            if c == "%":
                nl = min((i for i in (text.find("\n", self.pos), text.find("\r", self.pos))
                          if i >= 0), default=n)
                self.pos = nl
                continue
            start = self.pos
            if c in "\"'":
                m = _QUOTED[c].match(text, start)
                if m is None:
                    end = text.find(c, start + 1)
                    markup = min((i for i in (text.find("<", start), text.find(">", start))
                                  if i >= 0), default=len(text))
                    if end < 0 or markup < end and text.count("\n", start, markup):
                        raise self.fail(start, "unterminated quoted string")
                    raise self.fail(start, "'<' or '>' inside a quoted string (libFAUDES "
                                           "ends the string there; write &lt; or &gt;)")
                self.pos = m.end()
                return Tok(STRING, _unescape(m.group(1)), start)
            if c == "+":
                m = _OPTION.match(text, start)
                if m is None:
                    raise self.fail(start, "unterminated option '+…+'")
                self.pos = m.end()
                return Tok(OPTION | STRING, m.group(1), start)
            if c == "=":
                raise self.fail(start, "binary tokens ('=…=') are not supported")
            if c == "<":
                skipped = False
                for opener, closer in _SKIPPED:
                    if text.startswith(opener, start):
                        end = text.find(closer, start + len(opener))
                        if end < 0:
                            raise self.fail(start, f"{opener}… is never closed")
                        self.pos = end + len(closer)
                        skipped = True
                        break
                if skipped:
                    continue
                m = _TAG.match(text, start)
                if m is None:
                    raise self.fail(start, "malformed tag")
                self.pos = m.end()
                name = m.group(2)
                if m.group(1):
                    return Tok(END, name, start)
                attrs = {a: _unescape(b if b is not None else c2 if c2 is not None else d)
                         for a, b, c2, d in _ATTR.findall(m.group(3) or "")}
                bits = BEGIN | (END if m.group(4) else 0)
                return Tok(bits, name, start, attrs=attrs)
            m = _BARE.match(text, start)
            if m is None:  # a lone '>'
                raise self.fail(start, f"unexpected {c!r}")
            self.pos = m.end()
            word = _unescape(m.group(0))
            bits, num = interpret_number(word)
            return Tok(STRING | bits, word, start, num)


class TokenReader:
    """Tokens with one token of look-ahead and section levels, as faudes::TokenReader:
    an empty tag ``<X/>`` reads as a begin and an end."""

    def __init__(self, text: str, path: str) -> None:
        self.lex = Lexer(text, path)
        self.path = path
        self._peek: Tok | None = None
        self._pending_end: Tok | None = None
        self.level = 0

    def fail(self, pos: int, msg: str) -> SpecError:
        return self.lex.fail(pos, msg)

    def _raw(self) -> Tok:
        if self._pending_end is not None:
            t, self._pending_end = self._pending_end, None
            return t
        t = self.lex.next()
        if t.bits & BEGIN and t.bits & END:  # <X/>: begin now, end next
            self._pending_end = Tok(END, t.value, t.pos)
            return Tok(BEGIN, t.value, t.pos, attrs=t.attrs)
        return t

    def peek(self) -> Tok:
        if self._peek is None:
            self._peek = self._raw()
        return self._peek

    def get(self) -> Tok:
        t = self.peek()
        self._peek = None
        if t.bits & BEGIN:
            self.level += 1
        elif t.bits & END:
            self.level -= 1
        return t

    def eos(self, label: str) -> bool:
        return self.peek().is_end(label)

    def read_begin(self, label: str) -> Tok:
        """Skip to the begin of section ``label`` at the current level and enter it."""
        level = self.level
        while True:
            t = self.peek()
            if not t.bits:
                raise self.fail(t.pos, f"section <{label}> expected, found the end of the file")
            if t.is_begin(label) and self.level == level:
                return self.get()
            if t.is_end() and self.level == level:
                raise self.fail(t.pos, f"section <{label}> expected, found {t.describe()}")
            self.get()

    def read_end(self, label: str) -> None:
        """Skip to the end of the current section ``label`` and leave it."""
        level = self.level
        while True:
            t = self.peek()
            if not t.bits:
                raise self.fail(t.pos, f"</{label}> expected, found the end of the file")
            if t.is_end() and self.level == level:
                if t.value != label:
                    raise self.fail(t.pos, f"</{label}> expected, found {t.describe()}")
                self.get()
                return
            self.get()
