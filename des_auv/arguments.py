"""Numeric command-line arguments, checked where argparse reads them, for both shells
(``des-auv`` and the simulator's commands): a value that is not a number, not finite or
out of range is refused with exit 2 and a message naming the flag (argparse's
``error: argument --duration: …``), never a traceback, an overflow or a run that would
not end.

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
import math
import warnings
from collections.abc import Callable
from typing import Any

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
