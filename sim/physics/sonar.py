"""The five ranging sonars of Xu & Feng (2009), §2.2, and their danger levels.

So1 forward-left, So2 forward, So3 forward-right, So4 forward-down, So5 downward.  So1–So4
share R_max (100 m: Fig. 12 plots 0–100 m), So5 has its own R_max5.  Each sonar is a
direction in the body frame (yaw from the bow, clockwise positive; pitch, nose-up
positive), turned into the world by the vehicle's heading and pitch.  A beam of width w
is sampled by its axis and four rays on a cone of half-angle w/2, and reports the
nearest return (sonars report the first echo).  Gaussian noise and dropouts (a dropout
reads R_max, "no echo") come from an explicit seed.

Danger levels (larger = closer): e = k·(R_max − R) with k = 6/R_max, on [0, 6] — the
universe of the fuzzy inputs (paper-model.md §1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .. import _compiled
from .world import World

__all__ = ["SonarSpec", "SonarSuite", "PAPER_SONARS", "SONAR_NAMES", "danger"]

Array = npt.NDArray[np.float64]
SONAR_NAMES = ("FL", "F", "FR", "FD", "D")


@dataclass(frozen=True)
class SonarSpec:
    name: str
    yaw_deg: float  # from the bow, clockwise (starboard) positive
    pitch_deg: float  # nose-up positive: forward-down is negative
    max_range: float = 100.0


PAPER_SONARS = (
    SonarSpec("FL", -30.0, 0.0),
    SonarSpec("F", 0.0, 0.0),
    SonarSpec("FR", 30.0, 0.0),
    SonarSpec("FD", 0.0, -30.0),
    SonarSpec("D", 0.0, -90.0, 100.0),
)


def _direction(heading: float, pitch: float, yaw: float, tilt: float) -> Array:
    """Unit vector (east, north, down) of a sonar axis in the world."""
    h = heading + yaw
    el = pitch + tilt  # elevation above the horizon
    return np.array([math.cos(el) * math.sin(h), math.cos(el) * math.cos(h), -math.sin(el)])


def danger(ranges: Array, max_ranges: Array) -> Array:
    """e = k (R_max − R), k = 6 / R_max, clipped to [0, 6]."""
    # np.clip's semantics; minimum/maximum cost a third of it on five values
    return np.minimum(np.maximum(6.0 / max_ranges * (max_ranges - ranges), 0.0), 6.0)


class SonarSuite:
    """The five sonars on a vehicle: ranges and danger levels from a pose."""

    def __init__(self, specs: tuple[SonarSpec, ...] = PAPER_SONARS, beam_width_deg: float = 0.0,
                 noise_std: float = 0.0, dropout: float = 0.0, seed: int | None = 0) -> None:
        self.specs = specs
        self.beam = math.radians(beam_width_deg)
        self.noise_std = noise_std
        self.dropout = dropout
        self.rng = np.random.default_rng(seed)
        self.max_ranges = np.array([s.max_range for s in specs])
        offsets = [(0.0, 0.0)]
        if self.beam > 0:
            half = self.beam / 2
            offsets += [(half, 0.0), (-half, 0.0), (0.0, half), (0.0, -half)]
        self.offsets = offsets
        self._axes = [(math.radians(s.yaw_deg) + dy, math.radians(s.pitch_deg) + dp)
                      for s in specs for dy, dp in offsets]
        self._rmax = np.repeat(self.max_ranges, len(offsets))
        self._yaws = np.array([a for a, _ in self._axes])
        self._tilts = np.array([b for _, b in self._axes])
        self._reach = float(self._rmax.max())  # the world's packing for this reach

    def nearest_returns(self, world: World, x: float, y: float, depth: float,
                        heading: float, pitch: float) -> Array:
        """Each beam's nearest return before noise (compiled: sim._compiled)."""
        out: Array = _compiled.sonar_ranges(
            x, y, depth, heading, pitch, self._yaws, self._tilts, self._rmax,
            len(self.offsets), *world.packed(self._reach))
        return out

    def nearest_returns_reference(self, world: World, x: float, y: float, depth: float,
                                  heading: float, pitch: float) -> Array:
        """:meth:`nearest_returns` through :meth:`World.cast_reference` (numpy)."""
        k = len(self.offsets)
        dirs = np.array([_direction(heading, pitch, yaw, tilt) for yaw, tilt in self._axes])
        origins = np.empty_like(dirs)
        origins[:] = (x, y, depth)
        out: Array = world.cast_reference(origins, dirs, self._rmax).reshape(
            len(self.specs), k).min(axis=1)
        return out

    def ranges(self, world: World, x: float, y: float, depth: float, heading: float,
               pitch: float) -> Array:
        r = self.nearest_returns(world, x, y, depth, heading, pitch)
        if self.noise_std > 0:
            r = r + self.rng.normal(0.0, self.noise_std, r.shape) * (r < self.max_ranges)
        if self.dropout > 0:
            r = np.where(self.rng.random(r.shape) < self.dropout, self.max_ranges, r)
        out: Array = np.minimum(np.maximum(r, 0.0), self.max_ranges)  # np.clip, cheaper
        return out

    def dangers(self, ranges: Array) -> Array:
        return danger(ranges, self.max_ranges)
