"""Located documents: files read safely, and YAML/JSON whose mappings and lists remember
their lines — the one base every loader (automaton specs, supervisor specs, scenes,
fuzzy controllers, scene families) builds on, so that every error reads
``error: FILE:LINE: message``.

Reading (:func:`read_text`): at most :data:`~des_auv.limits.MAX_FILE_BYTES`; text is
decoded by its byte-order mark, else by the encoding an XML declaration names, else as
UTF-8 — and a file that is none of these is refused with the offending byte's line.

YAML (:func:`load_located`) is loaded with libyaml's safe parser when present
(PyYAML's otherwise), and only plain data comes out: strings, whole numbers of at most
:data:`~des_auv.limits.MAX_INT_DIGITS` digits, finite or infinite floats, booleans, null,
lists and mappings with string keys.  Dates stay strings; other tags (``!!binary``,
``!!set``, Python tags) are refused.  Aliases are expanded in the count of nodes, which is
bounded (the "billion laughs" document), and a recursive alias is refused; so is nesting
deeper than :data:`~des_auv.limits.MAX_NESTING`.

Validation is composed of small rules (:class:`Checker`): ``mapping``, ``keys``,
``string``, ``number``, ``boolean``, ``names`` … each raising a :class:`SpecError` at the
value's line; a loader writes one function per section of its format out of them
(automata-lib's ``_validate_*`` style).
"""

from __future__ import annotations

import codecs
import contextlib
import math
import os
import re
import stat
from collections.abc import Sequence
from pathlib import Path
from typing import Any, BinaryIO

import yaml

from ..errors import SpecError
from ..limits import (
    MAX_FILE_BYTES,
    MAX_INT_DIGITS,
    MAX_NESTING,
    MAX_YAML_BYTES,
    MAX_YAML_NODES,
)
from .bulk import BULK_MIN_CHARS, bulk_json, bulk_yaml

__all__ = ["LocatedMap", "LocatedList", "read_bytes", "read_text", "decode",
           "load_located", "line_of", "Checker", "type_name"]


class LocatedMap(dict):  # type: ignore[type-arg]
    """A YAML mapping that remembers its own line and the line of each value."""

    __slots__ = ("line", "lines")
    line: int
    lines: dict[str, int]


class LocatedList(list):  # type: ignore[type-arg]
    """A YAML sequence that remembers its own line and the line of each item (a list,
    or a :class:`~des_auv.io.bulk.LineRange`)."""

    __slots__ = ("line", "lines")
    line: int
    lines: Sequence[int]


def is_digits(text: str) -> bool:
    """Whether ``text`` is one or more ASCII digits 0-9 — not ``str.isdigit``, which also
    says yes to '²' and '①' (and ``int`` then refuses them with a ValueError).

    >>> is_digits("42"), is_digits("4²"), is_digits("")
    (True, False, False)
    """
    return text.isascii() and text.isdigit()


# --------------------------------------------------------------------------- files
def read_bytes(path: str | Path, limit: int = MAX_FILE_BYTES) -> bytes:
    """A file's bytes, or a SpecError naming the file (missing, a folder, too large)."""
    p = Path(path)
    try:
        st = p.stat()
        size = st.st_size
        if stat.S_ISDIR(st.st_mode):
            raise SpecError(str(path), None, "is a folder, not a file")
        if stat.S_ISSOCK(st.st_mode):
            raise SpecError(str(path), None, "is a socket, not a file")
        if size > limit:
            raise SpecError(str(path), None, f"is {size:,} bytes, more than the limit of "
                                             f"{limit:,}")
        with _open(p, st.st_mode) as f:
            # read(n) would allocate n bytes at once: read what the file holds, in pieces
            # for a pipe or a file that grows.
            parts, total = [], 0
            while total <= limit:
                chunk = f.read(max(size + 1 - total, 1 << 20))
                if not chunk:
                    break
                parts.append(chunk)
                total += len(chunk)
            data = b"".join(parts)
    except OSError as exc:
        raise SpecError(str(path), None, f"cannot read: {exc.strerror or exc}") from None
    if len(data) > limit:  # a pipe or a file that grew
        raise SpecError(str(path), None, f"is more than the limit of {limit:,} bytes")
    return data


def _open(p: Path, mode: int) -> BinaryIO:
    """The file for reading.  A named pipe is opened without waiting for a writer (a
    plain open blocks until one comes, for ever if none does): with a writer — a shell's
    ``<(…)`` — it reads what the writer writes; with none, it reads nothing."""
    if not stat.S_ISFIFO(mode):
        return p.open("rb")
    fd = os.open(p, os.O_RDONLY | os.O_NONBLOCK)
    os.set_blocking(fd, True)  # now wait for the data of a writer that is there
    return os.fdopen(fd, "rb")


_BOMS = ((codecs.BOM_UTF32_LE, "utf-32"), (codecs.BOM_UTF32_BE, "utf-32"),
         (codecs.BOM_UTF8, "utf-8-sig"), (codecs.BOM_UTF16_LE, "utf-16"),
         (codecs.BOM_UTF16_BE, "utf-16"))
_XML_DECL = re.compile(rb"""^\s*<\?xml[^>]*?encoding\s*=\s*["']([A-Za-z0-9._-]+)["']""")


def declared_encoding(data: bytes) -> str | None:
    """The encoding an XML declaration names (``<?xml … encoding="windows-1252"?>``)."""
    m = _XML_DECL.match(data[:512])
    return m.group(1).decode("ascii") if m else None


def decode(data: bytes, path: str, encoding: str | None = None) -> str:
    """Text from bytes: by byte-order mark, else ``encoding`` (or the XML declaration's),
    else UTF-8; a refusal names the line of the first byte that does not decode."""
    for bom, enc in _BOMS:
        if data.startswith(bom):
            encoding = enc
            break
    else:
        encoding = encoding or declared_encoding(data) or "utf-8"
    try:
        codecs.lookup(encoding)
    except LookupError:
        raise SpecError(path, 1, f"unknown text encoding {encoding!r}") from None
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise SpecError(path, line, f"not {encoding} text (byte 0x{data[exc.start]:02x} "
                                    f"cannot be decoded)") from None


def read_text(path: str | Path, limit: int = MAX_FILE_BYTES,
              encoding: str | None = None) -> str:
    """A text file's contents (see :func:`decode`), or a SpecError naming the file."""
    return decode(read_bytes(path, limit), str(path), encoding)


# --------------------------------------------------------------------------- YAML
_Base: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _Loader(_Base):  # type: ignore[misc]
    """Safe YAML with located collections and nothing but plain data."""


# No dates: a timestamp-looking scalar stays a string (JSON has no dates either).
_Loader.yaml_implicit_resolvers = {
    k: [(tag, rx) for tag, rx in v if tag != "tag:yaml.org,2002:timestamp"]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()}

_PLAIN_TAGS = {"tag:yaml.org,2002:str", "tag:yaml.org,2002:int", "tag:yaml.org,2002:float",
               "tag:yaml.org,2002:bool", "tag:yaml.org,2002:null", "tag:yaml.org,2002:seq",
               "tag:yaml.org,2002:map"}


def _construct_map(loader: Any, node: yaml.MappingNode) -> LocatedMap:
    out = LocatedMap()
    out.line = node.start_mark.line + 1
    out.lines = {}
    for knode, vnode in node.value:
        if knode.tag == "tag:yaml.org,2002:merge":
            raise SpecError("", knode.start_mark.line + 1, "YAML merge keys ('<<') are not "
                                                           "supported")
        key = loader.construct_object(knode, deep=True)
        if not isinstance(key, str):
            raise SpecError("", knode.start_mark.line + 1,
                            f"mapping key {key!r} is not a string")
        if key in out:
            raise SpecError("", knode.start_mark.line + 1, f"key {key!r} appears twice")
        out[key] = loader.construct_object(vnode, deep=True)
        out.lines[key] = vnode.start_mark.line + 1
    return out


def _construct_seq(loader: Any, node: yaml.SequenceNode) -> LocatedList:
    out = LocatedList(loader.construct_object(n, deep=True) for n in node.value)
    out.line = node.start_mark.line + 1
    out.lines = [n.start_mark.line + 1 for n in node.value]
    return out


def _construct_int(loader: Any, node: yaml.ScalarNode) -> int:
    digits = sum(ch.isdigit() or ch in "abcdefABCDEF" for ch in str(node.value))
    if digits > MAX_INT_DIGITS:
        raise SpecError("", node.start_mark.line + 1,
                        f"the integer {str(node.value)[:12]}… ({digits} digits) is too large "
                        f"(at most {MAX_INT_DIGITS} digits)")
    value: int = yaml.SafeLoader.construct_yaml_int(loader, node)
    return value


def _refuse(loader: Any, node: yaml.Node) -> None:
    raise SpecError("", node.start_mark.line + 1,
                    f"YAML tag {node.tag!r} is not supported (plain data only)")


_Loader.add_constructor("tag:yaml.org,2002:map", _construct_map)
_Loader.add_constructor("tag:yaml.org,2002:seq", _construct_seq)
_Loader.add_constructor("tag:yaml.org,2002:int", _construct_int)
_Loader.add_constructor(None, _refuse)
for _tag in ("tag:yaml.org,2002:timestamp", "tag:yaml.org,2002:binary",
             "tag:yaml.org,2002:set", "tag:yaml.org,2002:omap", "tag:yaml.org,2002:pairs"):
    _Loader.add_constructor(_tag, _refuse)


def _check_graph(root: yaml.Node, path: str) -> None:
    """Bound the expanded size of the node graph (aliases count every time they are
    used), its nesting, and refuse recursive aliases — before anything is constructed."""
    size: dict[int, int] = {}
    on_path: set[int] = set()
    # Iterative post-order walk; a node shared by aliases is sized once (memoised).
    stack: list[tuple[yaml.Node, int, bool]] = [(root, 1, False)]
    while stack:
        node, depth, done = stack.pop()
        nid = id(node)
        if done:
            on_path.discard(nid)
            kids = _children(node)
            total = 1 + sum(size[id(k)] for k in kids)
            if total > MAX_YAML_NODES:
                raise SpecError(path, node.start_mark.line + 1,
                                f"the document expands to more than {MAX_YAML_NODES:,} "
                                f"nodes (aliases used over and over?)")
            size[nid] = total
            continue
        if nid in size:
            continue
        if nid in on_path:
            raise SpecError(path, node.start_mark.line + 1, "a recursive YAML alias "
                                                            "(a collection holding itself)")
        if depth > MAX_NESTING:
            raise SpecError(path, node.start_mark.line + 1,
                            f"collections nested more than {MAX_NESTING} deep")
        if node.tag not in _PLAIN_TAGS and not isinstance(node, yaml.ScalarNode):
            _refuse(None, node)
        on_path.add(nid)
        stack.append((node, depth, True))
        for k in _children(node):
            if id(k) not in size:
                stack.append((k, depth + 1, False))


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    if isinstance(node, yaml.MappingNode):
        return [x for pair in node.value for x in pair]
    return []


_PRECOUNT_CHARS = 4 << 20  # above this, nodes are counted before the graph is built


def _count_nodes(text: str, path: str) -> None:
    """Refuse a document of more than MAX_YAML_NODES nodes from its event stream, before
    libyaml builds the node graph (a few hundred bytes a node)."""
    n = 0
    for ev in yaml.parse(text, Loader=_Base):
        if isinstance(ev, (yaml.ScalarEvent, yaml.SequenceStartEvent, yaml.MappingStartEvent,
                           yaml.AliasEvent)):
            n += 1
            if n > MAX_YAML_NODES:
                line = ev.start_mark.line + 1 if ev.start_mark is not None else None
                raise SpecError(path, line,
                                f"the document has more than {MAX_YAML_NODES:,} nodes (write "
                                f"long lists one item a line, which is read in bulk)")


def _load_node_by_node(text: str, path: str) -> Any:
    """The document through libyaml's node graph: checked, then constructed."""
    if len(text) > _PRECOUNT_CHARS:
        with contextlib.suppress(yaml.YAMLError):  # the loader below says where
            _count_nodes(text, path)
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            doc: Any = None
        else:
            _check_graph(node, path)
            doc = loader.construct_document(node)
    except SpecError as exc:
        raise SpecError(path, exc.line, exc.message) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        problem = exc.problem or exc.context or "malformed"
        raise SpecError(path, line, f"invalid YAML: {problem}") from None
    except yaml.YAMLError as exc:
        raise SpecError(path, None, f"invalid YAML: {exc}") from None
    except RecursionError:
        raise SpecError(path, None, f"collections nested more than {MAX_NESTING} deep"
                        ) from None
    finally:
        loader.dispose()
    return doc


def load_located(text: str, path: str, what: str = "",
                 allowed: Sequence[str] = (), required: Sequence[str] = ()) -> Any:
    """YAML (or JSON) whose mappings and lists remember their lines.

    Errors are :class:`SpecError` with the file and line.  With ``what`` the document
    must be a mapping (named so in the message) whose keys are ``allowed`` (when given)
    and include ``required``.
    """
    if len(text) > MAX_YAML_BYTES:
        raise SpecError(path, None, f"{len(text):,} characters is more than the limit of "
                                    f"{MAX_YAML_BYTES:,} for a YAML or JSON document")
    if "\x00" in text:
        raise SpecError(path, text.count("\n", 0, text.index("\x00")) + 1,
                        "a NUL character: not a text document")
    if len(text) >= BULK_MIN_CHARS:
        def slow(t: str) -> Any:
            return _load_node_by_node(t, path)

        bulk = bulk_json if text.lstrip()[:1] == "{" else bulk_yaml
        doc = bulk(text, slow, (LocatedMap, LocatedList))
    else:
        doc = _load_node_by_node(text, path)
    if what:
        ck = Checker(path)
        if not isinstance(doc, LocatedMap):
            raise SpecError(path, getattr(doc, "line", 1),
                            f"{what} must be a mapping, not {type_name(doc)}")
        ck.keys(doc, allowed, required, what)
    return doc


# --------------------------------------------------------------------------- rules
def line_of(container: Any, key: str | int | None = None,
            default: int | None = None) -> int | None:
    """The line of ``container[key]`` (or of the container itself)."""
    if isinstance(container, LocatedMap) and isinstance(key, str):
        return container.lines.get(key, container.line)
    if isinstance(container, LocatedList) and isinstance(key, int) and \
            0 <= key < len(container.lines):
        return container.lines[key]
    return getattr(container, "line", default)


def type_name(v: object) -> str:
    if isinstance(v, bool):
        return "a boolean"
    if isinstance(v, (int, float)):
        return "a number"
    if isinstance(v, str):
        return "a string"
    if isinstance(v, list):
        return "a list"
    if isinstance(v, dict):
        return "a mapping"
    if v is None:
        return "empty"
    return type(v).__name__


class Checker:
    """Small validation rules bound to a file: each returns the checked value or raises
    a :class:`SpecError` at the line of the value (or of its container)."""

    def __init__(self, path: str) -> None:
        self.path = path

    def fail(self, where: Any, msg: str, key: str | int | None = None) -> SpecError:
        line = where if isinstance(where, int) or where is None else line_of(where, key)
        return SpecError(self.path, line, msg)

    def get(self, parent: Any, key: str | int, what: str) -> Any:
        """``parent[key]``, or a SpecError saying it is missing."""
        try:
            return parent[key]
        except (KeyError, IndexError, TypeError):
            raise self.fail(parent if not isinstance(parent, (int, type(None))) else None,
                            f"{what} is missing") from None

    def keys(self, m: LocatedMap, allowed: Sequence[str] = (), required: Sequence[str] = (),
             where: str = "") -> None:
        if allowed:
            for k in m:
                if k not in allowed:
                    raise self.fail(m, f"unknown key {k!r} in {where} (allowed: "
                                       f"{', '.join(allowed)})", k)
        for req in required:
            if req not in m:
                raise self.fail(m.line, f"missing required key {req!r}"
                                + (f" in {where}" if where else ""))

    def mapping(self, parent: Any, key: str | int, what: str,
                allowed: Sequence[str] = (), required: Sequence[str] = ()) -> LocatedMap:
        v = self.get(parent, key, what)
        if not isinstance(v, LocatedMap):
            raise self.fail(parent, f"{what} must be a mapping, not {type_name(v)}", key)
        self.keys(v, allowed, required, what)
        return v

    def sequence(self, parent: Any, key: str | int, what: str, *, allow_null: bool = True,
                 max_items: int | None = None) -> LocatedList:
        v = self.get(parent, key, what)
        if v is None and allow_null:
            v = LocatedList()
            v.line, v.lines = line_of(parent, key) or 1, []
        if not isinstance(v, LocatedList):
            raise self.fail(parent, f"{what} must be a list, not {type_name(v)}", key)
        if max_items is not None and len(v) > max_items:
            raise self.fail(parent, f"{what}: {len(v):,} items, more than the limit of "
                                    f"{max_items:,}", key)
        return v

    def string(self, parent: Any, key: str | int, what: str, *,
               allow_numbers: bool = True) -> str:
        v = self.get(parent, key, what)
        ok = isinstance(v, str) or (allow_numbers and isinstance(v, int)
                                    and not isinstance(v, bool))
        if not ok:
            raise self.fail(parent, f"{what} must be a string, not {type_name(v)}", key)
        return str(v)

    def boolean(self, parent: Any, key: str | int, what: str) -> bool:
        v = self.get(parent, key, what)
        if not isinstance(v, bool):
            raise self.fail(parent, f"{what} must be true or false, not {v!r}", key)
        return v

    def number(self, parent: Any, key: str | int, what: str, *, integer: bool = False,
               lo: float | None = None, hi: float | None = None, lo_open: bool = False,
               finite: bool = True) -> float:
        v = self.get(parent, key, what)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or (
                integer and not isinstance(v, int)):
            kind = "a whole number" if integer else "a number"
            raise self.fail(parent, f"{what} must be {kind}, not {type_name(v)}"
                            + (f" {v!r}" if isinstance(v, (str, bool)) else ""), key)
        if finite and not math.isfinite(v):
            raise self.fail(parent, f"{what} must be finite, not {v!r}", key)
        if lo is not None and (v < lo or (lo_open and v == lo)):
            raise self.fail(parent, f"{what} must be {'>' if lo_open else '>='} {lo:g}, "
                                    f"not {v!r}", key)
        if hi is not None and v > hi:
            raise self.fail(parent, f"{what} must be at most {hi:g}, not {v!r}", key)
        return float(v) if not integer else v

    def integer(self, parent: Any, key: str | int, what: str, *, lo: int | None = None,
                hi: int | None = None) -> int:
        return int(self.number(parent, key, what, integer=True, lo=lo, hi=hi))

    def names(self, parent: Any, key: str | int, what: str) -> list[str]:
        seq = self.sequence(parent, key, what)
        if all(type(x) is str for x in seq):
            return list(seq)
        return [self.string(seq, i, f"{what} item") for i in range(len(seq))]

    def numbers(self, parent: Any, key: str | int, what: str, n: int | None = None
                ) -> list[float]:
        v = self.get(parent, key, what)
        if not isinstance(v, list) or (n is not None and len(v) != n):
            count = f"{n} numbers" if n is not None else "numbers"
            raise self.fail(parent, f"{what} must be a list of {count}", key)
        return [self.number(v, i, f"{what} entry {i + 1}") for i in range(len(v))]


def plain(v: Any) -> Any:
    """Located data as plain dicts and lists (for JSON output and metadata)."""
    if isinstance(v, dict):
        return {k: plain(x) for k, x in v.items()}
    if isinstance(v, list):
        return [plain(x) for x in v]
    return v
