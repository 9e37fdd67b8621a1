"""The five ranging sonars of Xu & Feng (2009), §2.2, and their danger levels.

So1 forward-left, So2 forward, So3 forward-right, So4 forward-down, So5 downward.  So1–So4
share R_max (100 m: Fig. 12 plots 0–100 m), So5 has its own R_max5.  Each sonar is a
direction in the body frame (yaw from the bow, clockwise positive; pitch, nose-up
positive), turned into the world by the vehicle's heading and pitch.  A beam of width w
is sampled by its axis and four rays on a cone of half-angle w/2, and reports the
nearest return (sonars report the first echo); a beam of width 0 is its axis alone.
Gaussian noise and dropouts (a dropout reads R_max, "no echo") come from an explicit
seed.

The paper gives no beam widths.  The forward sonar So2 is a 6° cone (``FORWARD_BEAM``),
the others rays: with five ideal rays a 3 m pillar 5 m off the track lies between So2's
axis and So1's, 30° away, until it is 12 m off — inside what the vehicle needs to stop
or turn (measured: 5.7 m at the closest under M, ``thin_pillar_ideal_rays``); a 6° cone
sees it ~35 m off.  Wider cones on the side sonars change G's paper behaviour (the box
canyon's livelock is no longer read), so only So2 has one (docs/choices.md).

Danger levels (larger = closer): e = k·(R_max − R) with k = 6/R_max, on [0, 6] — the
universe of the fuzzy inputs (paper-model.md §1).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from .. import _compiled
from .world import World

__all__ = ["SonarSpec", "SonarSuite", "PAPER_SONARS", "SONAR_NAMES", "FORWARD_BEAM", "danger",
           "with_beams"]

Array = npt.NDArray[np.float64]
SONAR_NAMES = ("FL", "F", "FR", "FD", "D")


@dataclass(frozen=True)
class SonarSpec:
    name: str
    yaw_deg: float  # from the bow, clockwise (starboard) positive
    pitch_deg: float  # nose-up positive: forward-down is negative
    max_range: float = 100.0
    beam_deg: float = 0.0  # the full width of the beam's cone; 0: a ray


FORWARD_BEAM = 6.0  # degrees: So2's cone (module docstring)

PAPER_SONARS = (
    SonarSpec("FL", -30.0, 0.0),
    SonarSpec("F", 0.0, 0.0, beam_deg=FORWARD_BEAM),
    SonarSpec("FR", 30.0, 0.0),
    SonarSpec("FD", 0.0, -30.0),
    SonarSpec("D", 0.0, -90.0, 100.0),
)


def _direction(heading: float, pitch: float, yaw: float, tilt: float) -> Array:
    """Unit vector (east, north, down) of a sonar axis in the world."""
    h = heading + yaw
    el = pitch + tilt  # elevation above the horizon
    return np.array([math.cos(el) * math.sin(h), math.cos(el) * math.cos(h), -math.sin(el)])


def with_beams(specs: tuple[SonarSpec, ...], beams: Mapping[str, float]
               ) -> tuple[SonarSpec, ...]:
    """``specs`` with the named sonars' beam widths replaced (a scene's
    ``beam_width: {F: 0}``)."""
    return tuple(replace(s, beam_deg=float(beams[s.name])) if s.name in beams else s
                 for s in specs)


def danger(ranges: Array, max_ranges: Array) -> Array:
    """e = k (R_max − R), k = 6 / R_max, clipped to [0, 6]."""
    # np.clip's semantics; minimum/maximum cost a third of it on five values
    return np.minimum(np.maximum(6.0 / max_ranges * (max_ranges - ranges), 0.0), 6.0)


class SonarSuite:
    """The five sonars on a vehicle: ranges and danger levels from a pose."""

    def __init__(self, specs: tuple[SonarSpec, ...] = PAPER_SONARS,
                 beam_width_deg: float | None = None, noise_std: float = 0.0,
                 dropout: float = 0.0, seed: int | None = 0) -> None:
        """``beam_width_deg``, when given, is every sonar's beam (a scene's
        ``beam_width: 6``); otherwise each keeps its spec's."""
        if beam_width_deg is not None:
            specs = tuple(replace(s, beam_deg=float(beam_width_deg)) for s in specs)
        self.specs = specs
        self.noise_std = noise_std
        self.dropout = dropout
        self.rng = np.random.default_rng(seed)
        self.max_ranges = np.array([s.max_range for s in specs])
        axes: list[tuple[float, float, float]] = []
        starts = [0]
        for s in specs:
            yaw, tilt, half = (math.radians(s.yaw_deg), math.radians(s.pitch_deg),
                               math.radians(s.beam_deg) / 2)
            axes.append((yaw, tilt, s.max_range))
            if half > 0:
                axes += [(yaw + half, tilt, s.max_range), (yaw - half, tilt, s.max_range),
                         (yaw, tilt + half, s.max_range), (yaw, tilt - half, s.max_range)]
            starts.append(len(axes))
        self._starts = np.array(starts, dtype=np.int64)
        self._yaws = np.array([a[0] for a in axes])
        self._tilts = np.array([a[1] for a in axes])
        self._rmax = np.array([a[2] for a in axes])
        self._reach = float(self._rmax.max())  # the world's packing for this reach

    @property
    def beams_deg(self) -> tuple[float, ...]:
        return tuple(s.beam_deg for s in self.specs)

    def nearest_returns(self, world: World, x: float, y: float, depth: float,
                        heading: float, pitch: float) -> Array:
        """Each beam's nearest return before noise (compiled: sim._compiled)."""
        out: Array = _compiled.sonar_ranges(
            x, y, depth, heading, pitch, self._yaws, self._tilts, self._rmax,
            self._starts, *world.packed(self._reach))
        return out

    def nearest_returns_reference(self, world: World, x: float, y: float, depth: float,
                                  heading: float, pitch: float) -> Array:
        """:meth:`nearest_returns` through :meth:`World.cast_reference` (numpy)."""
        dirs = np.array([_direction(heading, pitch, yaw, tilt)
                         for yaw, tilt in zip(self._yaws, self._tilts, strict=True)])
        origins = np.empty_like(dirs)
        origins[:] = (x, y, depth)
        rays = world.cast_reference(origins, dirs, self._rmax)
        out: Array = np.minimum.reduceat(rays, self._starts[:-1])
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
