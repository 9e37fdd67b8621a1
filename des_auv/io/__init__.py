"""Reading and writing automata, one module per format; :func:`load`/:func:`save` pick
the format by file extension."""

from __future__ import annotations

from pathlib import Path

from ..automaton import Automaton
from ..errors import UsageError
from .gen import read_gen, write_gen
from .spec import read_spec, write_spec

__all__ = ["load", "save", "FORMATS"]

FORMATS = {
    ".yaml": "des-auv spec (YAML)",
    ".yml": "des-auv spec (YAML)",
    ".json": "des-auv spec (JSON)",
    ".gen": "libFAUDES token format",
}


def _suffix(path: str | Path) -> str:
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        known = ", ".join(sorted(FORMATS))
        raise UsageError(f"{path}: unknown file format {suffix or '(no extension)'!r} "
                         f"(known: {known})")
    return suffix


def load(path: str | Path) -> Automaton:
    """Read an automaton; the format follows from the extension (.yaml/.yml/.json/.gen)."""
    if _suffix(path) == ".gen":
        return read_gen(path)
    return read_spec(path)


def save(automaton: Automaton, path: str | Path) -> None:
    """Write an automaton; the format follows from the extension."""
    suffix = _suffix(path)
    if suffix == ".gen":
        write_gen(automaton, path)
    else:
        write_spec(automaton, path, "json" if suffix == ".json" else "yaml")
