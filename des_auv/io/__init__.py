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
}
WRITE_ONLY = {"dot": "Graphviz DOT (write only; see des-auv render)"}
EXTENSIONS = {".yaml": "yaml", ".yml": "yaml", ".json": "json", ".gen": "gen",
              ".wmod": "wmod", ".fsm": "fsm", ".ads": "ads", ".dot": "dot"}

# What each format cannot carry (said when converting into it).
LOST_IN = {
    "gen": ["state labels", "event labels and reasons", "progress declarations"],
    "wmod": ["state labels", "event labels and reasons", "progress declarations"],
    "fsm": ["the name", "state labels", "event labels and reasons", "progress declarations",
            "the order of the states (the initial state is written first)"],
    "ads": ["observability", "state labels", "event labels and reasons",
            "progress declarations", "the order of the states (the initial state is written "
            "first; names survive in des-auv comments)"],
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
    head = text.lstrip()[:200]
    if head.startswith("<?xml") or head.startswith("<Module"):
        return "wmod"
    if head.startswith("<Generator"):
        return "gen"
    first = head.split("\n", 1)[0].strip()
    if first.isdigit():
        return "fsm"
    if head.startswith("{"):
        return "json"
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
    return parse_spec(text, path)


def load(path: str | Path, fmt: str | None = None) -> Automaton:
    """Read an automaton; the format follows from the extension (.yaml/.yml/.json/.gen/
    .wmod/.fsm/.ads), or ``fmt``.  ``-`` reads standard input (format sniffed).  A Waters
    module with several components takes ``FILE.wmod#component``."""
    p = str(path)
    if p == "-":
        text = sys.stdin.read()
        return loads(text, format_of("-", fmt) if fmt else sniff(text), "<stdin>")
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
