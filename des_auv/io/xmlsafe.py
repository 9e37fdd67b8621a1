"""XML read safely, with the line of every element.

The XML formats (.wmod, libFAUDES's XML .gen, UltraDES .xml) are parsed with expat into
ElementTree elements, and:

* no document type and no entity declaration is accepted — so no external entity is
  ever resolved and no entity can expand (the "billion laughs");
* the text is decoded first (:func:`des_auv.io.located.decode`: byte-order mark, else
  the declared encoding — Supremica on Windows writes ``windows-1252`` — else UTF-8) and
  expat is told so, overriding the declaration;
* nesting is bounded (:data:`~des_auv.limits.MAX_NESTING`);
* every element's line is kept (:meth:`XmlDoc.line`), for ``FILE:LINE`` errors.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from xml.parsers import expat

from ..errors import SpecError
from ..limits import MAX_NESTING

__all__ = ["XmlDoc", "parse_xml", "local", "attr", "check_xml_name"]


def local(el: ET.Element) -> str:
    """An element's tag without its namespace."""
    return el.tag.split("}", 1)[-1]


class XmlDoc:
    """A parsed document: the root element and the line where each element starts."""

    def __init__(self, root: ET.Element, lines: dict[int, int]) -> None:
        self.root = root
        self._lines = lines

    def line(self, el: ET.Element | None) -> int | None:
        return None if el is None else self._lines.get(id(el))


class _Refused(Exception):
    pass


def parse_xml(text: str, path: str) -> XmlDoc:
    """Parse XML text (already decoded) into elements with their lines."""
    builder = ET.TreeBuilder()
    lines: dict[int, int] = {}
    depth = 0
    p = expat.ParserCreate(encoding="utf-8", namespace_separator="}")
    p.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    refused: list[tuple[int, str]] = []

    def refuse(msg: str) -> None:
        refused.append((p.CurrentLineNumber, msg))
        raise _Refused

    def start(tag: str, attrs: dict[str, str]) -> None:
        nonlocal depth
        depth += 1
        if depth > MAX_NESTING:
            refuse(f"elements nested more than {MAX_NESTING} deep")
        tag = "{" + tag if "}" in tag else tag
        attrs = {("{" + k if "}" in k else k): v for k, v in attrs.items()}
        el = builder.start(tag, attrs)
        lines[id(el)] = p.CurrentLineNumber

    def end(tag: str) -> None:
        nonlocal depth
        depth -= 1
        builder.end("{" + tag if "}" in tag else tag)

    p.StartElementHandler = start
    p.EndElementHandler = end
    p.CharacterDataHandler = builder.data
    p.StartDoctypeDeclHandler = lambda *a: refuse(
        "a document type declaration (<!DOCTYPE …>): not accepted, so that no external "
        "entity is ever read")
    p.EntityDeclHandler = lambda *a: refuse("an entity declaration: not accepted")
    p.ExternalEntityRefHandler = lambda *a: refuse(  # type: ignore[assignment]
        "an external entity: not accepted")
    try:
        p.Parse(text.encode("utf-8"), True)
    except _Refused:
        line, msg = refused[0]
        raise SpecError(path, line, msg) from None
    except expat.ExpatError as exc:
        msg = expat.ErrorString(exc.code) if exc.code else str(exc)
        raise SpecError(path, exc.lineno, f"invalid XML: {msg}") from None
    except RecursionError:
        raise SpecError(path, None, "invalid XML: nested too deep") from None
    root = builder.close()
    return XmlDoc(root, lines)


_ATTR_ESCAPES = {"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "\t": "&#9;",
                 "\n": "&#10;", "\r": "&#13;"}


def attr(value: str) -> str:
    """An XML attribute value, quoted and escaped so that a parser reads back ``value``."""
    if not any(ch in value for ch in _ATTR_ESCAPES):
        return f'"{value}"'
    return '"' + "".join(_ATTR_ESCAPES.get(ch, ch) for ch in value) + '"'


def check_xml_name(name: str, fmt: str) -> None:
    """Refuse a name XML cannot hold (control characters other than tab and newlines,
    surrogates, U+FFFE/U+FFFF)."""
    from ..errors import DesError

    for ch in name:
        o = ord(ch)
        if (o < 32 and ch not in "\t\n\r") or 0xD800 <= o <= 0xDFFF or o in (0xFFFE, 0xFFFF):
            raise DesError(f"name {name!r} cannot be written to {fmt}: XML cannot hold the "
                           f"character U+{o:04X}")
