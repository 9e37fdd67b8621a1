"""An under-actuated torpedo AUV of the REMUS class, as a reduced model.

One thruster, a rudder and stern planes: the vehicle controls its speed, its yaw rate
and its pitch, and nothing else — no sway, no heave, no hovering, no pivoting; it moves
along its own axis (plus the water current).  The model is the honest minimum the paper
needs (Xu & Feng 2009, §I: "six DOF, four controllable"):

* speed:     u' = (u_c − u) / τ_u,   u_c ∈ [u_reverse, u_max];
* yaw rate:  r' = (r_c − r) / τ_r,   r_c = (δ / δ_max) · u / R_min, with the rudder
  δ = clip(K_ψ · (ψ_d − ψ), ±δ_max) — at full rudder the steady turn has radius R_min;
* pitch:     θ' = (θ_c − θ) / τ_θ,   θ_c = clip(K_z · (z − z_d), ±θ_max) (nose up to rise);
  the stern planes' command is δ_s = clip(K_s · (θ_c − θ), ±δ_max) (logged; their effect
  is lumped into τ_θ);
* the depth envelope: the autopilot never commands a depth outside
  [min_depth + margin, max_depth − margin] — the vehicle's declared limits (the surface
  above, its rating below) — whatever a behaviour asks;
* kinematics (x east, y north, z depth down, ψ clockwise from north):
  x' = u cos θ sin ψ + c_x,  y' = u cos θ cos ψ + c_y,  z' = −u sin θ + c_z.

Defaults and their sources are in docs/simulator.md.  Integration is explicit Euler at
``dt`` (default 0.05 s, ten steps per 0.5 s control step), which these first-order
responses with time constants of seconds integrate well.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .. import _compiled

__all__ = ["VehicleParams", "VehicleState", "Command", "step", "wrap_angle"]


@dataclass(frozen=True)
class VehicleParams:
    max_speed: float = 2.5  # m/s, REMUS 100 top speed
    nominal_speed: float = 2.0  # m/s, the paper's Fig. 13
    reverse_speed: float = -0.5  # m/s, slow emergency reverse (S9)
    min_turn_radius: float = 20.0  # m at full rudder (published REMUS models: 6-22 m)
    fin_limit_deg: float = 15.0  # rudder and stern-plane limit
    tau_speed: float = 2.5  # s
    tau_yaw: float = 2.5  # s, yaw-rate response
    tau_pitch: float = 2.5  # s
    max_pitch_deg: float = 25.0
    heading_gain: float = 1.5  # degrees of rudder per degree of heading error
    depth_gain_deg_per_m: float = 2.0  # degrees of pitch per metre of depth error
    planes_gain: float = 1.0  # degrees of stern plane per degree of pitch error
    min_depth: float = 10.0  # m: the envelope's surface limit (waves, traffic)
    max_depth: float = 300.0  # m: the rated depth (REMUS 100: 100 m; ours a 300 m class)
    envelope_margin: float = 3.0  # m the commanded depth keeps inside the envelope
    safety_radius: float = 10.0  # m every obstacle must stay away (the clearance metric)
    dt: float = 0.05  # s, integration step

    def envelope(self) -> tuple[float, float]:
        """The depths the autopilot may command."""
        return self.min_depth + self.envelope_margin, self.max_depth - self.envelope_margin


@dataclass(frozen=True)
class VehicleState:
    x: float = 0.0
    y: float = 0.0
    depth: float = 50.0
    heading: float = 0.0  # rad, clockwise from north
    pitch: float = 0.0  # rad, nose up positive
    speed: float = 2.0  # m/s along the body axis
    yaw_rate: float = 0.0  # rad/s, clockwise positive
    rudder: float = 0.0  # degrees, the last rudder command (positive turns to starboard)
    planes: float = 0.0  # degrees, the last stern-plane command (positive: nose up)


@dataclass(frozen=True)
class Command:
    """What the autopilot is asked for: heading (rad), depth (m) and speed (m/s)."""

    heading: float
    depth: float
    speed: float


def wrap_angle(a: float) -> float:
    """An angle in (−π, π]."""
    return math.atan2(math.sin(a), math.cos(a))


def step(s: VehicleState, cmd: Command, p: VehicleParams, duration: float,
         current: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> VehicleState:
    """Integrate the vehicle for ``duration`` seconds under the autopilot command
    (compiled: :func:`sim._compiled.vehicle_steps`, the arithmetic of
    :func:`step_reference`)."""
    n = max(1, int(round(duration / p.dt)))
    zlo, zhi = p.envelope()
    cx, cy, cz = current
    f = float  # one compiled signature whatever number types the parameters came as
    x, y, z, psi, th, u, r, rudder, planes = _compiled.vehicle_steps(
        n, duration / n, f(s.x), f(s.y), f(s.depth), f(s.heading), f(s.pitch), f(s.speed),
        f(s.yaw_rate), f(cmd.heading), f(min(max(cmd.depth, zlo), zhi)),
        f(min(max(cmd.speed, p.reverse_speed), p.max_speed)), math.radians(p.fin_limit_deg),
        math.radians(p.max_pitch_deg), f(p.heading_gain), f(p.min_turn_radius),
        math.radians(p.depth_gain_deg_per_m), f(p.planes_gain), f(p.tau_speed),
        f(p.tau_yaw), f(p.tau_pitch), f(cx), f(cy), f(cz))
    return VehicleState(x, y, z, psi, th, u, r, math.degrees(rudder), math.degrees(planes))


def step_reference(s: VehicleState, cmd: Command, p: VehicleParams, duration: float,
                   current: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> VehicleState:
    """:func:`step` in plain Python: the reference the compiled loop is tested against."""
    n = max(1, int(round(duration / p.dt)))
    h = duration / n
    x, y, z, psi, th, u, r = s.x, s.y, s.depth, s.heading, s.pitch, s.speed, s.yaw_rate
    dmax = math.radians(p.fin_limit_deg)
    tmax = math.radians(p.max_pitch_deg)
    uc = min(max(cmd.speed, p.reverse_speed), p.max_speed)
    zlo, zhi = p.envelope()
    zd = min(max(cmd.depth, zlo), zhi)
    cx, cy, cz = current
    rudder = planes = 0.0
    # the loop runs ~10 times a control step: locals and math.* bound once (the same
    # arithmetic as wrap_angle and min/max clipping, in the same order)
    sin, cos, atan2 = math.sin, math.cos, math.atan2
    kh, rmin = p.heading_gain, p.min_turn_radius
    kz = math.radians(p.depth_gain_deg_per_m)
    kp, t_u, t_r, t_th = p.planes_gain, p.tau_speed, p.tau_yaw, p.tau_pitch
    cmd_psi = cmd.heading
    for _ in range(n):
        # v if lo <= v <= hi, else the bound: min(max(v, lo), hi) without two calls
        a = cmd_psi - psi
        rudder = kh * atan2(sin(a), cos(a))
        rudder = -dmax if rudder < -dmax else (dmax if rudder > dmax else rudder)
        rc = (rudder / dmax) * u / rmin
        # nose up to rise going ahead; going astern, nose down rises
        sign = 1.0 if u >= 0 else -1.0
        thc = sign * kz * (z - zd)
        thc = -tmax if thc < -tmax else (tmax if thc > tmax else thc)
        planes = kp * (thc - th)
        planes = -dmax if planes < -dmax else (dmax if planes > dmax else planes)
        u += (uc - u) / t_u * h
        r += (rc - r) / t_r * h
        rmax = abs(u) / rmin  # no turn tighter than R_min, even while slowing
        r = -rmax if r < -rmax else (rmax if r > rmax else r)
        th += (thc - th) / t_th * h
        th = -tmax if th < -tmax else (tmax if th > tmax else th)
        a = psi + r * h
        psi = atan2(sin(a), cos(a))
        ch = cos(th)
        x += (u * ch * sin(psi) + cx) * h
        y += (u * ch * cos(psi) + cy) * h
        z += (-u * sin(th) + cz) * h
    # every field is new: built directly (dataclasses.replace costs more than the loop)
    return VehicleState(x, y, z, psi, th, u, r, math.degrees(rudder), math.degrees(planes))
