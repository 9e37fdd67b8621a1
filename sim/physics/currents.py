"""Water currents that vary in space and time: the sum of a uniform stream, a shear with
depth, Lamb–Oseen vortices and a tidal sinusoid.

* uniform — (east, north, down) m/s everywhere;
* shear — the horizontal current falls linearly from ``surface`` (at depth 0) to
  ``bottom`` (at ``depth`` and below), the usual first model of a bottom boundary layer;
* vortex — a Lamb–Oseen vortex (the viscous core of Lamb 1932, §334a): tangential speed
  v_θ(r) = Γ / (2π r) · (1 − exp(−r² / r_c²)), counter-clockwise seen from above for
  Γ > 0, its centre at ``center`` drifting at ``drift`` m/s; v_θ peaks at r ≈ 1.12 r_c
  at 0.638 Γ / (2π r_c);
* tidal — ``amplitude`` (east, north) · sin(2π t / ``period`` + ``phase``) (a scene
  gives the phase in degrees): a tidal stream's reversal (the M2 period is 44,714 s;
  shorter periods test the loop).

A scene declares it (``current: [0.2, 0, 0]`` is the uniform stream alone)::

    current:
      uniform: [0.1, 0.0, 0.0]
      shear: {surface: [0.3, 0.0], bottom: [0.0, 0.0], depth: 250}
      vortex: {center: [800, 100], circulation: 300, core: 60}   # or a list of them
      tidal: {amplitude: [0.0, 0.2], period: 3000, phase: 0}

The vehicle reads the current where it is, once per control step (0.5 s: the field
changes over tens of metres and minutes, the vehicle moves a metre).  Parsing is in
:mod:`sim.experiment.scenario`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["Vortex", "CurrentField", "STILL"]


@dataclass(frozen=True)
class Vortex:
    center: tuple[float, float]  # m east, north at t = 0
    circulation: float  # m²/s, counter-clockwise positive
    core: float  # m, r_c
    drift: tuple[float, float] = (0.0, 0.0)  # m/s the centre moves

    def peak(self) -> float:
        """The largest tangential speed (m/s), at r ≈ 1.121 r_c."""
        return 0.6381 * abs(self.circulation) / (2 * math.pi * self.core)


@dataclass(frozen=True)
class CurrentField:
    uniform: tuple[float, float, float] = (0.0, 0.0, 0.0)
    shear_surface: tuple[float, float] = (0.0, 0.0)
    shear_bottom: tuple[float, float] = (0.0, 0.0)
    shear_depth: float = 0.0  # 0: no shear
    vortices: tuple[Vortex, ...] = ()
    tidal_amplitude: tuple[float, float] = (0.0, 0.0)
    tidal_period: float = 0.0  # s; 0: no tide
    tidal_phase: float = 0.0  # rad

    @property
    def steady_uniform(self) -> bool:
        """Nothing but the uniform stream (the same everywhere, always)."""
        return not (self.shear_depth or self.vortices or self.tidal_period)

    def bound(self) -> float:
        """An upper bound of the current's speed anywhere (m/s)."""
        s = math.hypot(*self.uniform)
        if self.shear_depth:
            s += max(math.hypot(*self.shear_surface), math.hypot(*self.shear_bottom))
        s += sum(v.peak() for v in self.vortices)
        return s + math.hypot(*self.tidal_amplitude)

    def at(self, x: float, y: float, z: float, t: float) -> tuple[float, float, float]:
        """(east, north, down) m/s at (x east, y north, z depth) and time t."""
        ce, cn, cd = self.uniform
        if self.shear_depth:
            f = min(max(z / self.shear_depth, 0.0), 1.0)
            ce += self.shear_surface[0] + f * (self.shear_bottom[0] - self.shear_surface[0])
            cn += self.shear_surface[1] + f * (self.shear_bottom[1] - self.shear_surface[1])
        for v in self.vortices:
            dx = x - (v.center[0] + v.drift[0] * t)
            dy = y - (v.center[1] + v.drift[1] * t)
            r2 = dx * dx + dy * dy
            if r2 > 1e-12:
                # v_θ / r, times (−dy, dx): counter-clockwise in the east-north plane
                k = v.circulation / (2 * math.pi * r2) * (1 - math.exp(-r2 / v.core ** 2))
                ce -= k * dy
                cn += k * dx
        if self.tidal_period:
            s = math.sin(2 * math.pi * t / self.tidal_period + self.tidal_phase)
            ce += self.tidal_amplitude[0] * s
            cn += self.tidal_amplitude[1] * s
        return ce, cn, cd


STILL = CurrentField()
