"""Reading and writing automata, one module per format; :func:`load`/:func:`save` pick
the format by file extension (or sniff standard input).

Each format module declares itself once (``FORMAT``, a :class:`~des_auv.io.format.Format`:
extensions, what it can carry, parser, generator); :data:`REGISTRY` is built from those
declarations, and so are ``des-auv convert``'s notes on what a target cannot carry.

>>> sorted(REGISTRY)
['ads', 'cif', 'dot', 'fsm', 'gen', 'json', 'promela', 'wmod', 'xml', 'yaml']
>>> REGISTRY["fsm"].lost(load_packaged("G"))
['the name', 'state labels', 'event labels and reasons', 'progress declarations']
"""

from __future__ import annotations

import contextlib
import gc
import sys
import warnings
from collections.abc import Iterator
from pathlib import Path

from ..automaton import Automaton
from ..errors import DesError, InformationLostWarning, UsageError
from ..limits import MAX_FILE_BYTES
from ..resources import packaged_spec, resolve_with_warning
from . import ads, cif, dot, fsm, gen, promela, spec, wmod, xml_formats
from .format import Carry, Components, Format, pick_component
from .located import decode, read_bytes

__all__ = ["load", "save", "loads", "dumps", "load_components", "load_packaged", "REGISTRY",
           "Format", "Carry", "format_of", "sniff"]

REGISTRY: dict[str, Format] = {f.name: f for f in (
    spec.FORMAT, spec.JSON_FORMAT, gen.FORMAT, wmod.FORMAT, fsm.FORMAT, ads.FORMAT,
    cif.FORMAT, xml_formats.FORMAT, dot.FORMAT, promela.FORMAT)}
EXTENSIONS: dict[str, str] = {ext: f.name for f in REGISTRY.values() for ext in f.extensions}
# Sniffing standard input: the most specific formats first; YAML takes the rest.
_SNIFF_ORDER = ("wmod", "xml", "gen", "ads", "fsm", "json", "cif")


def format_of(path: str | Path, fmt: str | None = None, *, writing: bool = False) -> str:
    """The format named by ``fmt`` (a name or an extension) or by the path's extension."""
    def usable(f: str) -> bool:
        return REGISTRY[f].writable if writing else REGISTRY[f].readable

    if fmt is not None:
        f = fmt.lower().lstrip(".")
        f = EXTENSIONS.get("." + f, f)
        if f not in REGISTRY or not usable(f):
            known = ", ".join(sorted(k for k in REGISTRY if usable(k)))
            raise UsageError(f"unknown format {fmt!r} for {'writing' if writing else 'reading'}"
                             f" (known: {known})")
        return f
    p = str(path).split("#", 1)[0]
    suffix = Path(p).suffix.lower()
    got = EXTENSIONS.get(suffix)
    if got is None or not usable(got):
        known = ", ".join(sorted(ext for ext, f in EXTENSIONS.items() if usable(f)))
        raise UsageError(f"{p}: unknown file format {suffix or '(no extension)'!r} "
                         f"(known: {known})")
    return got


def sniff(text: str) -> str:
    """The format of text read from standard input."""
    for name in _SNIFF_ORDER:
        test = REGISTRY[name].sniff
        if test is not None and test(text):
            return name
    return "yaml"


@contextlib.contextmanager
def _collector_paused() -> Iterator[None]:
    """Reading makes millions of small containers and no cycles: the cyclic garbage
    collector's passes over them would cost a third of the time."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def _parse(text: str, fmt: str, path: str) -> Automaton | Components:
    f = REGISTRY[fmt]
    if f.parse is None:
        raise UsageError(f"{f.description} cannot be read")
    with _collector_paused():
        return f.parse(text, path)


def loads(text: str, fmt: str, path: str = "<stdin>", component: str | None = None
          ) -> Automaton:
    """Parse text in the given format (``FILE#component`` picks from a multi-automaton
    format)."""
    got = _parse(text, fmt, path)
    return got if isinstance(got, Automaton) else pick_component(got, path, component)


def _read(path: str, fmt: str) -> Automaton | Components:
    f = REGISTRY[fmt]
    data = read_bytes(path, f.text_limit or MAX_FILE_BYTES)
    if f.read_bytes is not None:
        with _collector_paused():
            return f.read_bytes(data, path)
    return _parse(decode(data, path), fmt, path)


def _stdin() -> tuple[str, str]:
    data = sys.stdin.buffer.read(MAX_FILE_BYTES + 1) if hasattr(sys.stdin, "buffer") \
        else sys.stdin.read().encode("utf-8")
    if len(data) > MAX_FILE_BYTES:
        raise UsageError(f"standard input is more than {MAX_FILE_BYTES:,} bytes")
    text = decode(data, "-")
    return text, sniff(text)


def load_components(path: str | Path, fmt: str | None = None) -> Components:
    """Every automaton of a file, by name: (kind, automaton).  A single-automaton format
    gives one entry, named after the automaton (kind PLANT)."""
    p = resolve_with_warning(str(path), "load_components")
    if p == "-":
        text, sniffed = _stdin()
        got = _parse(text, format_of("-", fmt) if fmt else sniffed, "-")
    else:
        got = _read(p.partition("#")[0], format_of(p, fmt))
    if isinstance(got, Automaton):
        return {got.name or "automaton": (str(got.meta.get("kind", "PLANT")), got)}
    return got


def load(path: str | Path, fmt: str | None = None) -> Automaton:
    """Read an automaton; the format follows from the extension (.yaml/.yml/.json/.gen/
    .wmod/.fsm/.ads/.cif/.xml), or ``fmt``.  ``-`` reads standard input (format sniffed).
    A Waters module or CIF file with several automata takes ``FILE#name``.  The packaged
    specs are :func:`load_packaged`'s (a bare name ``G``, or ``specs/…`` missing from the
    working folder, still reads the packaged spec for one release, with a
    :class:`~des_auv.errors.PackagedFallbackWarning`).

    >>> load(packaged_spec("G"))
    <Automaton 'G': 8 states, 19 events, 19 transitions>
    """
    p = resolve_with_warning(str(path), "load")
    if p == "-" or p.startswith("-#"):
        text, sniffed = _stdin()
        return loads(text, format_of("-", fmt) if fmt else sniffed, "-", p[2:] or None)
    base, _, component = p.partition("#")
    got = _read(base, format_of(base, fmt))
    return got if isinstance(got, Automaton) else pick_component(got, base, component or None)


def load_packaged(name: str) -> Automaton:
    """The packaged automaton ``name`` (``G``, ``Gc``, ``F``), wherever des-auv is installed.

    >>> load_packaged("Gc")
    <Automaton 'Gc': 11 states, 37 events, 37 transitions>
    """
    return load(str(packaged_spec(name)))


def dumps(automaton: Automaton, fmt: str) -> str:
    """Text of the automaton in format ``fmt`` (refused, DesError, when a name cannot be
    represented in it)."""
    f = REGISTRY[fmt]
    if f.generate is None:
        raise UsageError(f"{f.description} cannot be written")
    why = f.refusal(automaton)
    if why:
        raise DesError(f"{automaton.name or 'the automaton'}: {why}"
                       + ("; determinise it first (des-auv convert --determinize)"
                          if not automaton.deterministic else ""))
    return f.generate(automaton)


def save(automaton: Automaton, path: str | Path, fmt: str | None = None) -> None:
    """Write an automaton; the format follows from the extension, or ``fmt``.  ``-``
    writes to standard output (YAML unless ``fmt`` says otherwise).  The text is made
    in full before the file is opened, so a refused conversion writes nothing."""
    p = str(path)
    f = format_of(p, fmt, writing=True) if p != "-" or fmt else "yaml"
    text = dumps(automaton, f)
    lost = REGISTRY[f].lost(automaton)
    if lost:
        warnings.warn(f"{p}: {f} cannot carry " + "; ".join(lost), InformationLostWarning,
                      stacklevel=2)
    if p == "-":
        sys.stdout.write(text)
        return
    from ..outputs import write_text

    write_text(p, text)
