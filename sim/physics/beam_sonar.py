"""Sonars with beams: a beam pattern, a detection threshold, incidence and seabed loss.

Each sonar is a circular piston transducer (the usual model of an echo sounder or an
obstacle-avoidance pinger; Urick, *Principles of Underwater Sound*, 3rd ed., 1983, §3.5):
its one-way intensity pattern is

    b(θ) = [2 J1(x) / x]²,   x = k a sin θ,

with k a set by the beam width — the −3 dB point (x = 1.616) at half the full width —
so a narrower beam is a larger transducer.  The pattern is sampled by rays: the axis, a
ring of four at the half-power angle and a ring of eight at the first side lobe
(x = 5.136, −17.6 dB one way), each a true cone about the sonar's axis.

A ray that hits a surface at range R returns an echo of level (dB, two ways)

    L = 2 · 10 log10 b(θ) + S + 10 log10 cos²α − 40 log10 (R / R_max),

S the surface's scattering (0 dB for an obstacle, ``seabed_db`` for the seabed), α the
angle of incidence (Lambert's law, Urick §8.5: backscatter ∝ cos²α), 40 log R the two-way
spherical spreading.  Levels are relative to a hard target met square on the axis at
the sonar's range R_max; the sonar reports the nearest return whose level reaches
``threshold_db``, and R_max ("no echo") when none does.  With the default threshold
(−20 dB: 20 dB of margin at R_max) the main lobe sees what the ideal ray sees except at
grazing incidence, while the side lobe sees a hard target up to 0.42 R_max off the axis
(at ~3.2 beam widths): false near returns from what is beside the beam, and a sloping or
close seabed seen by the forward sonars — the effects a beam has that a ray has not.

The surface's normal at a hit is estimated from two neighbour rays (0.3° off, in two
directions); where a neighbour misses or lands on another surface the incidence is taken
as square (the echo is not weakened: the conservative guess for a range sensor).  Noise
and dropouts are :class:`~sim.physics.sonar.SonarSuite`'s.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from scipy.special import j1

from .sonar import PAPER_SONARS, SonarSpec, SonarSuite
from .world import World

__all__ = ["BeamSonarSuite", "pattern_db", "HALF_POWER_X", "SIDE_LOBE_X", "DEFAULT_BEAM"]

Array = npt.NDArray[np.float64]
HALF_POWER_X = 1.6163  # 2 J1(x)/x = 1/√2
SIDE_LOBE_X = 5.1356  # the first side lobe's peak
DEFAULT_BEAM = 6.0  # degrees: a sonar whose spec is a ray gets this beam
RING_MAIN = 4
RING_SIDE = 8
NEIGHBOUR = math.radians(0.3)


def pattern_db(theta: Array | float, beam_deg: float) -> Array:
    """One-way intensity pattern 10 log10 b(θ) (dB) of a piston of full −3 dB width
    ``beam_deg``."""
    ka = HALF_POWER_X / math.sin(math.radians(beam_deg) / 2)
    x = ka * np.sin(np.abs(np.asarray(theta, dtype=float)))
    with np.errstate(divide="ignore", invalid="ignore"):
        a = np.where(x > 1e-9, 2 * j1(x) / x, 1.0)
    out: Array = 10 * np.log10(np.maximum(a * a, 1e-30))
    return out


def _cone(axis: Array, theta: float, k: int) -> Array:
    """k unit vectors at angle θ around ``axis``."""
    helper = np.array([0.0, 0.0, 1.0]) if abs(axis[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    e1 = np.cross(axis, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    phi = 2 * np.pi * np.arange(k) / k
    out: Array = (math.cos(theta) * axis[None, :] + math.sin(theta) * (
        np.cos(phi)[:, None] * e1[None, :] + np.sin(phi)[:, None] * e2[None, :]))
    return out


def _body_axis(s: SonarSpec) -> Array:
    """The sonar's axis in BODY (forward, starboard, down), from its yaw and tilt."""
    yaw, el = math.radians(s.yaw_deg), math.radians(s.pitch_deg)
    return np.array([math.cos(el) * math.cos(yaw), math.cos(el) * math.sin(yaw),
                     -math.sin(el)])


class BeamSonarSuite(SonarSuite):
    """The five sonars with beam patterns (module docstring)."""

    def __init__(self, specs: tuple[SonarSpec, ...] = PAPER_SONARS, noise_std: float = 0.0,
                 dropout: float = 0.0, seed: int | None = 0, threshold_db: float = -20.0,
                 seabed_db: float = -10.0) -> None:
        specs = tuple(s if s.beam_deg > 0 else SonarSpec(s.name, s.yaw_deg, s.pitch_deg,
                                                         s.max_range, DEFAULT_BEAM)
                      for s in specs)
        super().__init__(specs, noise_std=noise_std, dropout=dropout, seed=seed)
        self.threshold_db = threshold_db
        self.seabed_db = seabed_db
        dirs: list[Array] = []
        gain: list[Array] = []
        owner: list[int] = []
        for i, s in enumerate(specs):
            a = _body_axis(s)
            half = math.radians(s.beam_deg) / 2
            ka = HALF_POWER_X / math.sin(half)
            side = math.asin(min(1.0, SIDE_LOBE_X / ka))
            rays = np.vstack([a[None, :], _cone(a, half, RING_MAIN), _cone(a, side, RING_SIDE)])
            theta = np.array([0.0] + [half] * RING_MAIN + [side] * RING_SIDE)
            dirs.append(rays)
            gain.append(2 * pattern_db(theta, s.beam_deg))
            owner += [i] * len(rays)
        body = np.vstack(dirs)
        # each ray and its two neighbours, 0.3° off in two directions (for the normal)
        n1 = np.array([_cone(d, NEIGHBOUR, 4)[0] for d in body])
        n2 = np.array([_cone(d, NEIGHBOUR, 4)[1] for d in body])
        self._body = np.vstack([body, n1, n2])
        self._gain = np.concatenate(gain)
        self._owner = np.array(owner, dtype=np.int64)
        self._ray_rmax = self.max_ranges[self._owner]

    @property
    def rays_per_sonar(self) -> int:
        return 1 + RING_MAIN + RING_SIDE

    def _world_dirs(self, heading: float, pitch: float) -> Array:
        """BODY (forward, starboard, down) → world (east, north, down) for yaw ψ and
        pitch θ (roll is not modelled by the sonars' mounting: it is small)."""
        cp, sp = math.cos(pitch), math.sin(pitch)
        ch, sh = math.cos(heading), math.sin(heading)
        f, s, d = self._body[:, 0], self._body[:, 1], self._body[:, 2]
        # pitch about the starboard axis (nose up), then heading about down
        fh = f * cp + d * sp  # horizontal, ahead
        dz = -f * sp + d * cp  # down
        east = fh * sh + s * ch
        north = fh * ch - s * sh
        out: Array = np.column_stack([east, north, dz])
        return out

    def echo_levels(self, world: World, x: float, y: float, depth: float, heading: float,
                    pitch: float) -> tuple[Array, Array]:
        """Each ray's range and echo level (dB; −inf where it hits nothing)."""
        m = len(self._gain)
        d = self._world_dirs(heading, pitch)
        o = np.empty_like(d)
        o[:] = (x, y, depth)
        rmax = np.concatenate([self._ray_rmax] * 3)
        r = world.cast(o, d, rmax)
        r0, r1, r2 = r[:m], r[m:2 * m], r[2 * m:]
        hit = r0 < self._ray_rmax
        p0 = o[:m] + r0[:, None] * d[:m]
        p1 = o[:m] + r1[:, None] * d[m:2 * m]
        p2 = o[:m] + r2[:, None] * d[2 * m:]
        nrm = np.cross(p1 - p0, p2 - p0)
        nn = np.linalg.norm(nrm, axis=1)
        # a neighbour that misses, or jumps to another surface, gives no normal
        near = (r1 < self._ray_rmax) & (r2 < self._ray_rmax) & \
            (np.abs(r1 - r0) < 0.2 * r0 + 0.5) & (np.abs(r2 - r0) < 0.2 * r0 + 0.5) & \
            (nn > 1e-9)
        with np.errstate(divide="ignore", invalid="ignore"):
            cos_a = np.where(near, np.abs(np.einsum("ij,ij->i", nrm, d[:m])) / nn, 1.0)
        bed = np.abs(p0[:, 2] - world.seabed.depth_at(p0[:, 0], p0[:, 1])) < 0.05
        with np.errstate(divide="ignore"):
            level = (self._gain + np.where(bed, self.seabed_db, 0.0)
                     + 10 * np.log10(np.maximum(cos_a * cos_a, 1e-12))
                     - 40 * np.log10(np.maximum(r0, 1e-3) / self._ray_rmax))
        out_level: Array = np.where(hit, level, -np.inf)
        return r0, out_level

    def nearest_returns(self, world: World, x: float, y: float, depth: float,
                        heading: float, pitch: float) -> Array:
        """Each sonar's nearest return above the threshold, before noise."""
        r, level = self.echo_levels(world, x, y, depth, heading, pitch)
        heard = np.where(level >= self.threshold_db, r, np.inf)
        out = np.full(len(self.specs), np.inf)
        np.minimum.at(out, self._owner, heard)
        result: Array = np.minimum(out, self.max_ranges)
        return result

    def nearest_returns_reference(self, world: World, x: float, y: float, depth: float,
                                  heading: float, pitch: float) -> Array:
        return self.nearest_returns(world, x, y, depth, heading, pitch)
