"""What both shells share — ``des-auv``'s own commands and the simulator's
(``simulate``, ``scenarios``, ``campaign``, plugins through the ``des_auv.commands``
entry point) — so that they speak with one voice (docs/conventions.md):

* exit codes (:class:`Exit`): 0 the property holds / the run met its expectation, 1 a
  property fails / a run missed, 2 bad input or usage, 3 internal error, 130
  interrupted;
* the parser (:class:`Parser`): a usage error is two lines, ``error: …`` and a hint,
  exit 2;
* numeric arguments checked where argparse reads them (:func:`integer`, :func:`finite`,
  :func:`seed`, :func:`count`): a value that is not a number, not finite or out of range
  is refused with exit 2 and a message naming the flag (argparse's ``error: argument
  --duration: …``), never a traceback, an overflow or a run that would not end;
* one reading of ``--progress`` (:func:`progress`), of comma lists (:func:`names`), of
  output paths (:func:`output_file`, :func:`output_dir`: refused before any work) and
  one JSON writer (:func:`print_json`);
* deprecated spellings (:class:`DeprecatedAlias`): the old flag works for one release
  and warns.

>>> import argparse
>>> p = argparse.ArgumentParser(prog="x", exit_on_error=False)
>>> _ = p.add_argument("--duration", type=finite(0, 1e6, low_open=True))
>>> p.parse_args(["--duration", "2.5"]).duration
2.5
>>> p.parse_args(["--duration", "nan"])
Traceback (most recent call last):
argparse.ArgumentError: argument --duration: 'nan' is not a finite number
"""

from __future__ import annotations

import argparse
import enum
import json
import math
import sys
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from .outputs import check_output_dir, check_output_file

if TYPE_CHECKING:
    from .automaton import Automaton, Progress

__all__ = ["Exit", "Parser", "integer", "finite", "seed", "count", "DeprecatedAlias",
           "names", "progress", "output_file", "output_dir", "print_json", "verdict"]


class Exit(enum.IntEnum):
    """The exit codes of every command (ESCET's convention, and the shell's 130)."""

    OK = 0  # the property holds; the run met its expectation
    FAIL = 1  # a property fails; a run missed its expectation
    USAGE = 2  # bad input or usage: one line naming the file or flag
    INTERNAL = 3  # a bug: a traceback to report
    INTERRUPTED = 130  # Ctrl-C (128 + SIGINT)


def verdict(holds: bool) -> Exit:
    """Exit.OK when it holds, else Exit.FAIL."""
    return Exit.OK if holds else Exit.FAIL


class Parser(argparse.ArgumentParser):
    """argparse, with its usage errors in the house style (and exit 2)."""

    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"error: {self.prog}: {message}\n"
                         f"hint: run '{self.prog} --help'\n")
        raise SystemExit(Exit.USAGE)


def names(arg: str | None) -> list[str] | None:
    """A comma-separated list of names (blanks dropped); None stays None."""
    return None if arg is None else [x.strip() for x in arg.split(",") if x.strip()]


def progress(aut: Automaton, arg: str | None) -> Progress | None:
    """``--progress NAMES`` of every command: events and/or states, ``event:NAME`` /
    ``state:NAME`` where a name is both; an empty string: nothing is progress; None: what
    the automaton declares."""
    from .check import parse_progress

    return None if arg is None else parse_progress(aut, arg.split(","))


def output_file(path: str | None, what: str = "output") -> None:
    """Refuse a bad output file before any work is done ('-' is standard output)."""
    if path is not None and path != "-":
        check_output_file(path, what)


def output_dir(path: str | Path | None, what: str = "output folder") -> None:
    """Refuse (or make) an output folder before any work is done."""
    if path is not None:
        check_output_dir(path, what)


def print_json(obj: Any, *, indent: int | None = None) -> None:
    """One JSON object on standard output, in one write (json.dump's many small writes
    are slow on large reports)."""
    sys.stdout.write(json.dumps(obj, ensure_ascii=False, indent=indent) + "\n")

SEED_MAX = 2**32 - 1  # numpy's SeedSequence takes more, but a seed is a 32-bit word here


def integer(low: int, high: int, what: str = "an integer") -> Callable[[str], int]:
    """An int in [low, high]."""
    def parse(text: str) -> int:
        try:
            value = int(text.strip(), 10)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {what}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"{value} is out of range: {low} to {high}")
        return value
    parse.__name__ = "integer"  # argparse names the type in its messages
    return parse


def finite(low: float, high: float, *, low_open: bool = False) -> Callable[[str], float]:
    """A finite float in [low, high] (or (low, high] with ``low_open``)."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
        if value < low or value > high or (low_open and value == low):
            lo = f"more than {low:g}" if low_open else f"at least {low:g}"
            raise argparse.ArgumentTypeError(f"{value:g} is out of range: {lo}, at most "
                                             f"{high:g}")
        return value
    parse.__name__ = "number"
    return parse


class DeprecatedAlias(argparse.Action):
    """A store action whose old spelling still works for one release, with a warning
    (``DeprecationWarning``) that names the new one (argparse's public Action: choices
    and type are applied before it is called)."""

    def __init__(self, *args: Any, old: str, **kwargs: Any) -> None:
        self.old = old
        super().__init__(*args, **kwargs)

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: Any, option_string: str | None = None) -> None:
        if option_string == self.old:
            new = next(s for s in self.option_strings if s != self.old)
            warnings.warn(f"{self.old} is deprecated: use {new}", DeprecationWarning,
                          stacklevel=2)
        setattr(namespace, self.dest, values)


def seed() -> Callable[[str], int]:
    """A random seed: 0 to 2^32 - 1."""
    return integer(0, SEED_MAX, "a seed (a whole number, 0 or more)")


def count(high: int, what: str = "a whole number") -> Callable[[str], int]:
    """A positive count, at most ``high``."""
    return integer(1, high, what)
