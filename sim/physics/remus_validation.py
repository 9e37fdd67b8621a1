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
  Kirchhoff's impulse M ν in NED, for the ideal-fluid and coast-down checks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .. import _remus_kernel as K
from .remus6dof import (
    Remus6DofParams,
    RemusState,
    coefficients,
    initial_state,
    mass_matrix,
    run_fixed,
)

__all__ = ["TurningCircle", "StepResponse", "steady_speed", "turning_circle", "planes_step",
           "depth_step", "heading_step", "kinetic_energy", "impulse"]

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
