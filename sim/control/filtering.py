"""Sonar ranges made fit for events: dropouts bridged, noise rejected.

A guard that reads raw ranges fires on noise: with σ = 5 m a range near a threshold
crosses it every other step, and a dropout (a ping with no echo, read as R_max) looks
like an obstacle vanishing.  Each sonar's ranges go through two small steps, in order:

1. *Dropout bridging* — a reading of R_max ("no echo") right after an echo is held at
   the last echo for up to ``hold`` control steps (1.5 s): an obstacle does not vanish
   between two pings; one that is really gone stays gone past the hold.
2. *Median of three* — the median of the last three bridged readings, which removes a
   single outlier and divides white noise's standard deviation by about 1.5, for one
   step (0.5 s, a metre of travel) of delay on a real change.

The guards' hysteresis (a detection threshold 20–25 m inside the clearing one) then
takes the rest: with σ = 5 m, 10 % dropouts and a 6° beam, an event fires once where the
guard means it (``tests/sim/test_filtering.py``).  The behaviours read the same filtered
ranges; the trace keeps the raw ones too.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

__all__ = ["RangeFilter"]

Array = npt.NDArray[np.float64]


class RangeFilter:
    """Per-sonar dropout bridging and median-of-three (see the module docstring)."""

    def __init__(self, max_ranges: Array, hold: int = 3, window: int = 3) -> None:
        self.max_ranges = np.asarray(max_ranges, dtype=float)
        self.hold = hold
        self.window = window
        # five floats a step: plain Python lists (numpy's cost per call dominates here;
        # the comparisons and min/max are the same operations on the same doubles)
        self._rmax: list[float] = self.max_ranges.tolist()
        self._last_echo: list[float] = list(self._rmax)
        self._held: list[int] = [0] * len(self._rmax)
        self._recent: list[list[float]] = []

    def update(self, raw: Array) -> Array:
        r: list[float] = np.asarray(raw, dtype=float).tolist()
        last, held, hold = self._last_echo, self._held, self.hold
        for i, rmax in enumerate(self._rmax):
            if r[i] >= rmax - 1e-9:  # no echo
                if last[i] < rmax and held[i] < hold:  # bridged: the last echo held
                    r[i] = last[i]
                    held[i] += 1
                else:
                    held[i] = 0
                    last[i] = rmax
            else:
                held[i] = 0
                last[i] = r[i]
        self._recent.append(r)
        if len(self._recent) > self.window:
            self._recent.pop(0)
        if len(self._recent) == 3:  # the usual window: the median of three, directly
            a, b, c = self._recent
            return np.array([max(min(x, y), min(max(x, y), z))
                             for x, y, z in zip(a, b, c, strict=True)])
        out: Array = np.median(np.array(self._recent), axis=0)
        return out
