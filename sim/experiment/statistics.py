"""Rates with confidence intervals over campaign rows.

A rate k/n is reported with the Wilson score interval at 95 % (Wilson 1927; Brown, Cai
& DasGupta, *Interval Estimation for a Binomial Proportion*, Statist. Sci. 2001, who
recommend it over the normal "Wald" interval, which collapses to a point at 0 and 1 —
exactly where a safety rate lives).  Parameters are binned into equal-width bins over
their observed range (a handful of bins: campaigns are hundreds of runs, not millions).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

__all__ = ["wilson", "Rate", "rate", "group", "success", "bins", "CLASSES"]

Z95 = 1.959963984540054
# outcome columns of the rate tables, in this order
CLASSES = ("goal", "collision", "envelope", "livelock", "time", "surfaced", "error")


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of k successes in n trials.

    >>> lo, hi = wilson(0, 50)
    >>> lo, round(hi, 4)
    (0.0, 0.0713)
    >>> [round(v, 4) for v in wilson(45, 50)]
    [0.7864, 0.9565]
    """
    if n <= 0:
        return (0.0, 1.0)
    p = k / n
    d = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / d
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    # at k = 0 and k = n the bounds are exactly 0 and 1 (rounding would miss them)
    lo = 0.0 if k == 0 else max(0.0, centre - half)
    hi = 1.0 if k == n else min(1.0, centre + half)
    return (lo, hi)


@dataclass(frozen=True)
class Rate:
    k: int
    n: int

    @property
    def p(self) -> float:
        return self.k / self.n if self.n else math.nan

    @property
    def interval(self) -> tuple[float, float]:
        return wilson(self.k, self.n)

    def __str__(self) -> str:
        if not self.n:
            return "—"
        lo, hi = self.interval
        return f"{100 * self.p:.1f} % [{100 * lo:.1f}, {100 * hi:.1f}]"


def success(row: Mapping[str, Any]) -> bool:
    """The goal, reached without a collision, inside the envelope and keeping the
    vehicle's safety radius."""
    return row.get("outcome") == "goal" and bool(row.get("safe"))


def rate(rows: Sequence[Mapping[str, Any]], pred: Any) -> Rate:
    return Rate(sum(1 for r in rows if pred(r)), len(rows))


def group(rows: Iterable[Mapping[str, Any]], *keys: str) -> dict[tuple[Any, ...],
                                                                 list[Mapping[str, Any]]]:
    out: dict[tuple[Any, ...], list[Mapping[str, Any]]] = {}
    for r in rows:
        out.setdefault(tuple(r.get(k) for k in keys), []).append(r)
    return out


def bins(values: Sequence[float], n: int = 4) -> list[tuple[float, float]]:
    """``n`` equal-width bins over the values' range (fewer when few values differ).

    >>> bins([0, 1, 2, 3, 4], 2)
    [(0.0, 2.0), (2.0, 4.0)]
    >>> bins([5, 5, 5])
    [(5.0, 5.0)]
    """
    vs = sorted(float(v) for v in values)
    if not vs:
        return []
    lo, hi = vs[0], vs[-1]
    distinct = len(set(vs))
    if hi == lo:
        return [(lo, hi)]
    n = max(1, min(n, distinct))
    w = (hi - lo) / n
    return [(lo + i * w, lo + (i + 1) * w if i < n - 1 else hi) for i in range(n)]


def in_bin(v: float, b: tuple[float, float], last: bool) -> bool:
    return b[0] <= v < b[1] or (last and v == b[1])
