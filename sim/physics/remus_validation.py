"""The 6-DOF REMUS model's validation manoeuvres (docs/simulator.md, "Validating the
6-DOF model"; tests/sim/test_remus6dof.py pins their figures).

* :func:`steady_speed` — the straight run at a propeller rpm (depth and heading held);
* :func:`turning_circle` — a fixed rudder at a fixed rpm, depth held: the steady
  turn's diameter, speed loss and drift angle (the ITTC turning-circle test, ITTC
  7.5-04-02-01);
* :func:`planes_step` — the stern planes stepped, rpm fixed, heading held: the pitch
  response (its rate, its peak, the depth change);
* :func:`depth_step` and :func:`heading_step` — the autopilots' step responses
  (overshoot and rise time; the tuning criteria of docs/simulator.md);
* :func:`kinetic_energy` and :func:`impulse` — the mechanical energy ½ νᵀ M ν and
  Kirchhoff's impulse M ν in NED, for the ideal-fluid and coast-down checks;
* :class:`MyringHull` — the hull's profile (Myring 1976, "A theoretical study of body
  drag in subcritical axisymmetric flow", Aeronautical Quarterly 27; Prestero's
  parameters for the REMUS) and the strip integrals Prestero derives coefficients from
  (his §4: the volume, the added mass in sway, the cross-flow drag
  Y_v|v| = −½ρ c_dc ∫2R(x)dx − 2·½ρ S_fin c_df): a check of the tabulated values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .. import _remus_kernel as K
from .remus6dof import (
    PRESTERO,
    Remus6DofParams,
    RemusState,
    coefficients,
    initial_state,
    mass_matrix,
    run_fixed,
)

__all__ = ["TurningCircle", "StepResponse", "steady_speed", "turning_circle", "planes_step",
           "depth_step", "heading_step", "kinetic_energy", "impulse", "MyringHull"]

Array = npt.NDArray[np.float64]
DEPTH_HELD = K.DEPTH | K.SPEED  # the loops a turning circle keeps (speed: by rpm below)


@dataclass(frozen=True)
class TurningCircle:
    diameter: float  # m, the steady turn's
    speed: float  # m/s through the water in the steady turn
    approach_speed: float  # m/s before the rudder was put over
    drift_deg: float  # the drift (sideslip) angle, atan(−v/u), at the CB
    yaw_rate_deg: float  # deg/s
    roll_deg: float  # the steady heel

    @property
    def speed_loss(self) -> float:
        """The fraction of the approach speed lost in the steady turn."""
        return 1.0 - self.speed / self.approach_speed


@dataclass(frozen=True)
class StepResponse:
    overshoot: float  # in the step's units (m, degrees) past the target
    rise_time: float  # s from 10 % to 90 % of the step
    settle_time: float  # s until it stays within 5 % of the step


@dataclass(frozen=True)
class MyringHull:
    """The REMUS 100's hull, Myring's profile with Prestero's parameters (his Table 2.2;
    nose and tail truncated by the offsets), the body origin at the centre of buoyancy
    ``x_cb`` aft of the nose; the fin and cross-flow figures of his §4.5."""

    a: float = 1.91e-1  # m, nose length
    a_offset: float = 1.65e-2  # m, nose truncated by
    b: float = 6.54e-1  # m, mid-body
    c: float = 5.41e-1  # m, tail length
    c_offset: float = 3.68e-2  # m, tail truncated by
    n: float = 2.0  # the nose's exponent
    theta: float = 4.36e-1  # rad, the tail's half-angle
    d: float = 1.91e-1  # m, maximum diameter
    x_cb: float = 6.11e-1  # m, the centre of buoyancy aft of the nose
    rho: float = PRESTERO.rho
    c_dc: float = 1.1  # cross-flow drag coefficient of a cylinder (Hoerner)
    fin_area: float = 6.65e-3  # m², one fin's planform
    c_df: float = 0.56  # a fin's cross-flow drag coefficient (Whicker and Fehlner)

    @property
    def length(self) -> float:
        return self.a + self.b + self.c - self.a_offset - self.c_offset

    def radius(self, xi: Array) -> Array:
        """R at ``xi`` metres aft of the (truncated) nose."""
        x = np.asarray(xi, dtype=np.float64) + self.a_offset  # Myring's coordinate
        d, a, c, t = self.d, self.a, self.c, math.tan(self.theta)
        nose = 0.5 * d * np.abs(1.0 - ((x - a) / a) ** 2) ** (1.0 / self.n)
        s = x - a - self.b
        tail = 0.5 * d - (1.5 * d / c ** 2 - t / c) * s ** 2 + (d / c ** 3 - t / c ** 2) * s ** 3
        out: Array = np.where(x < a, nose, np.where(s < 0.0, 0.5 * d, tail))
        return out

    def _strips(self, n: int = 20001) -> tuple[Array, Array, Array]:
        xi = np.linspace(0.0, self.length, n)
        return xi, self.x_cb - xi, self.radius(xi)  # body x: forward of the CB

    def displaced_mass(self) -> float:
        """ρ ∫ π R² dx: the buoyancy's mass, and the hull's part of −Y_v̇ (strip theory)."""
        xi, _, r = self._strips()
        return float(self.rho * np.trapezoid(np.pi * r * r, xi))

    def centroid(self) -> float:
        """Where the displaced volume's centre lies, forward of the body origin (m)."""
        xi, x, r = self._strips()
        return float(np.trapezoid(np.pi * r * r * x, xi) / np.trapezoid(np.pi * r * r, xi))

    def sway_crossflow_drag(self) -> float:
        """Y_v|v| = −½ρ c_dc ∫ 2R dx − 2 · ½ρ S_fin c_df (kg/m; Prestero §4.5)."""
        xi, _, r = self._strips()
        hull = 0.5 * self.rho * self.c_dc * float(np.trapezoid(2.0 * r, xi))
        return -hull - 2.0 * 0.5 * self.rho * self.fin_area * self.c_df


def steady_speed(rpm: float, p: Remus6DofParams | None = None,
                 duration: float = 150.0) -> float:
    """The speed (m/s) of the straight, level run at ``rpm``, depth and heading held."""
    p = p or Remus6DofParams()
    s = initial_state(0.0, 0.0, 50.0, 0.0, 1.0, p)
    _, xs = run_fixed(s, p, duration, rpm=rpm, loops=K.HEADING | K.DEPTH, depth=50.0)
    return float(xs[-1, K.U])


def turning_circle(rudder_deg: float, rpm: float = 1500.0, p: Remus6DofParams | None = None,
                   duration: float = 300.0) -> TurningCircle:
    """The steady turn under a fixed rudder (positive: to starboard) at ``rpm``, the
    depth held, from a straight run at that rpm."""
    p = p or Remus6DofParams()
    u0 = steady_speed(rpm, p)
    s = initial_state(0.0, 0.0, 50.0, 0.0, u0, p)
    s = RemusState(**{**s.__dict__, "rpm": rpm})
    t, xs = run_fixed(s, p, duration, rudder_deg=rudder_deg, rpm=rpm, loops=K.DEPTH,
                      depth=50.0, record=0.1)
    last = xs[t >= duration / 2]
    # the diameter: the extent of the track over its last half (several full turns)
    n, e = last[:, K.N], last[:, K.E]
    diameter = 0.5 * ((n.max() - n.min()) + (e.max() - e.min()))
    u, v = float(last[:, K.U].mean()), float(last[:, K.V].mean())
    return TurningCircle(float(diameter), float(math.hypot(u, v)), u0,
                         math.degrees(math.atan2(-v, u)) * (1 if rudder_deg >= 0 else -1),
                         math.degrees(float(last[:, K.R].mean())),
                         math.degrees(float(last[:, K.PHI].mean())))


def planes_step(planes_deg: float, rpm: float = 1500.0, p: Remus6DofParams | None = None,
                duration: float = 10.0) -> dict[str, float]:
    """Stern planes stepped to ``planes_deg`` (positive: nose up) from the straight run
    at ``rpm``, the heading held: the pitch rate and angle at 2 s, the largest pitch and
    the depth change over ``duration`` s."""
    p = p or Remus6DofParams()
    u0 = steady_speed(rpm, p)
    s = initial_state(0.0, 0.0, 50.0, 0.0, u0, p)
    s = RemusState(**{**s.__dict__, "rpm": rpm})
    t, xs = run_fixed(s, p, duration, planes_deg=planes_deg, rpm=rpm, loops=K.HEADING,
                      record=0.05)
    at2 = int(np.searchsorted(t, 2.0))
    return {"pitch_rate_2s_deg": math.degrees(float(xs[at2, K.Q])),
            "pitch_2s_deg": math.degrees(float(xs[at2, K.THETA])),
            "pitch_peak_deg": math.degrees(float(xs[:, K.THETA].max() if planes_deg >= 0
                                                  else xs[:, K.THETA].min())),
            "depth_change": float(xs[-1, K.D] - xs[0, K.D])}


def _step(t: Array, y: Array, y0: float, y1: float) -> StepResponse:
    span = y1 - y0
    frac = (y - y0) / span
    over = max(0.0, float(frac.max()) - 1.0) * abs(span)
    t10 = float(t[np.argmax(frac >= 0.1)])
    t90 = float(t[np.argmax(frac >= 0.9)]) if (frac >= 0.9).any() else math.inf
    outside = np.flatnonzero(np.abs(frac - 1.0) > 0.05)
    settle = float(t[outside[-1] + 1]) if outside.size and outside[-1] + 1 < t.size \
        else (math.inf if outside.size else 0.0)
    return StepResponse(over, t90 - t10, settle)


def depth_step(step: float, speed: float = 2.0, p: Remus6DofParams | None = None,
               duration: float = 200.0) -> StepResponse:
    """The depth autopilot asked ``step`` m deeper at ``speed`` (all loops on)."""
    p = p or Remus6DofParams()
    s = initial_state(0.0, 0.0, 50.0, 0.0, speed, p)
    t, xs = run_fixed(s, p, duration, loops=K.ALL_LOOPS, heading=0.0, depth=50.0 + step,
                      speed=speed, record=0.1)
    return _step(t, xs[:, K.D], 50.0, 50.0 + step)


def heading_step(step_deg: float, speed: float = 2.0, p: Remus6DofParams | None = None,
                 duration: float = 100.0) -> StepResponse:
    """The heading autopilot asked to turn ``step_deg`` (degrees of overshoot)."""
    p = p or Remus6DofParams()
    s = initial_state(0.0, 0.0, 50.0, 0.0, speed, p)
    t, xs = run_fixed(s, p, duration, loops=K.ALL_LOOPS, heading=math.radians(step_deg),
                      depth=50.0, speed=speed, record=0.1)
    psi = np.degrees(np.unwrap(xs[:, K.PSI]))
    return _step(t, psi, 0.0, step_deg)


def kinetic_energy(x: Array, p: Remus6DofParams | None = None, *,
                   ideal_fluid: bool = False) -> float:
    """½ νᵀ (M_RB + M_A) ν of a kernel state (J): the body's and the fluid's."""
    p = p or Remus6DofParams()
    mrb, ma = mass_matrix(coefficients(p, ideal_fluid=ideal_fluid))
    nu = x[:6]
    return float(0.5 * nu @ (mrb + ma) @ nu)


def impulse(x: Array, p: Remus6DofParams | None = None, *,
            ideal_fluid: bool = True) -> Array:
    """Kirchhoff's linear impulse (M ν)[0:3] rotated to NED: conserved in an ideal fluid
    without external forces."""
    p = p or Remus6DofParams()
    mrb, ma = mass_matrix(coefficients(p, ideal_fluid=ideal_fluid))
    lin = ((mrb + ma) @ x[:6])[:3]
    phi, th, psi = x[K.PHI], x[K.THETA], x[K.PSI]
    cf, sf, ct, st, cp, sp = (math.cos(phi), math.sin(phi), math.cos(th), math.sin(th),
                              math.cos(psi), math.sin(psi))
    rot = np.array([[cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st],
                    [sp * ct, cp * cf + sf * st * sp, -cp * sf + sp * st * cf],
                    [-st, ct * sf, ct * cf]])
    out: Array = rot @ lin
    return out
