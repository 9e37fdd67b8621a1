"""Reading and writing automata, one module per format; :func:`load`/:func:`save` pick
the format by file extension (or sniff standard input)."""

from __future__ import annotations

import sys
from pathlib import Path

from ..automaton import Automaton
from ..errors import UsageError
from .ads import generate_ads, parse_ads
from .fsm import generate_fsm, parse_fsm
from .gen import generate_gen, parse_gen
from .spec import generate_spec, parse_spec
from .wmod import generate_wmod, parse_wmod

__all__ = ["load", "save", "loads", "dumps", "FORMATS", "WRITE_ONLY", "LOST_IN"]

FORMATS = {
    "yaml": "des-auv spec (YAML)",
    "json": "des-auv spec (JSON)",
    "gen": "libFAUDES token format",
    "wmod": "Waters/Supremica module",
    "fsm": "UMDES/DESUMA/DESops .fsm",
    "ads": "TCT ASCII input (.ADS)",
    "cif": "Eclipse ESCET CIF (explicit automata)",
    "xml": "UltraDES automaton XML",
}
WRITE_ONLY = {"dot": "Graphviz DOT (write only; see des-auv render)"}
EXTENSIONS = {".yaml": "yaml", ".yml": "yaml", ".json": "json", ".gen": "gen",
              ".wmod": "wmod", ".fsm": "fsm", ".ads": "ads", ".cif": "cif", ".xml": "xml",
              ".dot": "dot"}

# What each format cannot carry (said when converting into it).
LOST_IN = {
    "gen": ["state labels", "event labels and reasons", "progress declarations"],
    "wmod": ["state labels", "event labels and reasons", "progress declarations"],
    "fsm": ["the name", "state labels", "event labels and reasons", "progress declarations",
            "the order of the states (the initial state is written first)"],
    "ads": ["observability", "state labels", "event labels and reasons",
            "progress declarations", "the order of the states (the initial state is written "
            "first; names survive in des-auv comments)"],
    "cif": ["observability", "state labels", "event labels and reasons",
            "progress declarations"],
    "xml": ["observability", "state labels", "event labels and reasons",
            "progress declarations", "the order of the states (the initial state is written "
            "first)"],
    "dot": ["everything but the drawing: DOT is not read back"],
}


def format_of(path: str | Path, fmt: str | None = None, *, writing: bool = False) -> str:
    if fmt is not None:
        f = fmt.lower().lstrip(".")
        f = EXTENSIONS.get("." + f, f)
        if f not in FORMATS and not (writing and f in WRITE_ONLY):
            raise UsageError(f"unknown format {fmt!r} (known: {', '.join(sorted(FORMATS))})")
        return f
    p = str(path).split("#", 1)[0]
    suffix = Path(p).suffix.lower()
    got = EXTENSIONS.get(suffix)
    if got is None or (got in WRITE_ONLY and not writing):
        known = ", ".join(sorted(k for k, v in EXTENSIONS.items()
                                 if writing or v not in WRITE_ONLY))
        raise UsageError(f"{p}: unknown file format {suffix or '(no extension)'!r} "
                         f"(known: {known})")
    return got


def sniff(text: str) -> str:
    """The format of text read from standard input."""
    head = text.lstrip()[:2000]
    if "<Module" in head:
        return "wmod"
    if "<Automaton" in head:
        return "xml"
    if "<Generator" in head:
        return "gen"
    if "State size" in head:
        return "ads"
    lines = [ln.strip() for ln in head.splitlines() if ln.strip()]
    first = lines[0] if lines else ""
    if first.isdigit():
        return "fsm"
    if first.startswith("{"):
        return "json"
    code = [ln for ln in lines if not ln.startswith(("#", "//"))]
    if first.startswith("//") or (code and code[0].split(" ", 1)[0] in (
            "controllable", "uncontrollable", "event", "plant", "requirement", "supervisor",
            "automaton")):
        return "cif"
    return "yaml"


def loads(text: str, fmt: str, path: str = "<stdin>", component: str | None = None
          ) -> Automaton:
    """Parse text in the given format."""
    if fmt == "gen":
        return parse_gen(text, path)
    if fmt == "wmod":
        comps = parse_wmod(text, path)
        from .wmod import _pick

        return _pick(comps, path, component)
    if fmt == "fsm":
        return parse_fsm(text, path)
    if fmt == "ads":
        return parse_ads(text, path)
    if fmt == "cif":
        from .cif import parse_cif
        from .wmod import _pick

        return _pick(parse_cif(text, path), path, component)
    if fmt == "xml":
        from .xml_formats import parse_ultrades

        return parse_ultrades(text, path)
    return parse_spec(text, path)


def load(path: str | Path, fmt: str | None = None) -> Automaton:
    """Read an automaton; the format follows from the extension (.yaml/.yml/.json/.gen/
    .wmod/.fsm/.ads/.cif/.xml), or ``fmt``.  ``-`` reads standard input (format sniffed).
    A Waters module or CIF file with several automata takes ``FILE#name``."""
    p = str(path)
    if p == "-" or p.startswith("-#"):
        text = sys.stdin.read()
        return loads(text, format_of("-", fmt) if fmt else sniff(text), "-",
                     p[2:] or None)
    base, _, component = p.partition("#")
    f = format_of(base, fmt)
    if f == "gen":
        from .gen import read_gen

        return read_gen(base)
    from .spec import _read_text

    return loads(_read_text(base), f, base, component or None)


def dumps(automaton: Automaton, fmt: str) -> str:
    if fmt == "gen":
        return generate_gen(automaton)
    if fmt == "wmod":
        return generate_wmod(automaton)
    if fmt == "fsm":
        return generate_fsm(automaton)
    if fmt == "ads":
        return generate_ads(automaton)
    if fmt == "cif":
        from .cif import generate_cif

        return generate_cif(automaton)
    if fmt == "xml":
        from .xml_formats import generate_ultrades

        return generate_ultrades(automaton)
    if fmt == "dot":
        from ..render import to_dot

        return to_dot(automaton)
    return generate_spec(automaton, "json" if fmt == "json" else "yaml")


def save(automaton: Automaton, path: str | Path, fmt: str | None = None) -> None:
    """Write an automaton; the format follows from the extension, or ``fmt``.  ``-``
    writes to standard output (YAML unless ``fmt`` says otherwise).  The text is made
    in full before the file is opened, so a refused conversion writes nothing."""
    p = str(path)
    f = format_of(p, fmt, writing=True) if p != "-" or fmt else "yaml"
    text = dumps(automaton, f)
    if p == "-":
        sys.stdout.write(text)
    else:
        Path(p).write_text(text, encoding="utf-8")
