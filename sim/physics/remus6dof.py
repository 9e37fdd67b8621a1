"""The 6-DOF REMUS 100 model: rigid body, hydrodynamics, fins and propeller.

Fossen's matrix form (*Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd
ed., 2021, eqs. 6.1–6.5, and §10.3 for currents)::

    M_RB ν' + C_RB(ν) ν + M_A ν_r' + C_A(ν_r) ν_r + D(ν_r) ν_r + g(η) = τ,   η' = J(η) ν

with ν = (u, v, w, p, q, r) in BODY, η = (N, E, D, φ, θ, ψ), ν_r = ν − ν_c the velocity
through the water, and the coefficients of Prestero's REMUS model (T. Prestero,
*Verification of a Six-Degree of Freedom Simulation Model for the REMUS Autonomous
Underwater Vehicle*, MIT/WHOI MSc thesis, 2001): mass, inertia and the centre of gravity
below the centre of buoyancy; the added mass; axial and cross-flow drag; body and fin lift
(his "combined" coefficients, less the Munk moments the added-mass Coriolis matrix
already gives); fin lift. Each value names its coefficient in Prestero's notation
(docs/simulator.md lists them with their source).

Beyond Prestero:

* the **propeller** — Prestero models a constant thrust X_prop = 3.86 N and torque
  K_prop = −0.543 N m; we need a speed command, so thrust follows the usual open-water
  law with a thrust coefficient falling linearly in the advance ratio,
  T = ρ D⁴ K_T0 (n|n| − |n| u_r / (D J0)), its zero J0 set so that Prestero's thrust
  balance holds at 1500 rpm and 1.51 m/s; the torque keeps Prestero's ratio K/X; the
  shaft answers its command as a first-order lag;
* the **fins** — Prestero's ±13.6° limit, a first-order servo with a rate limit (the
  value is ours: Prestero does not publish one); the fin lift reverses going astern
  (u|u|, not u²);
* the **autopilots** — heading (PD on the rudder), depth (an outer loop commanding
  pitch, with an integral for the trim's positive buoyancy, an inner PD on the stern
  planes) and speed (feed-forward on the propeller's steady speed-per-rpm, plus a
  proportional term); tuned by the procedure in docs/simulator.md.

Integration: classical RK4 at ``dt`` (0.05 s, ten steps per control step), the current
held for the control step (constant and irrotational in NED, as §10.3 assumes), compiled
through numba (:mod:`sim._remus_kernel`).  The simulator's frame is x east, y north, z
depth; the model's NED is (N, E, D) = (y, x, z); heading and pitch agree.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

import numpy as np
import numpy.typing as npt

from .. import _remus_kernel as K
from .vehicle import Command, VehicleParams

__all__ = ["PresteroCoefficients", "Remus6DofParams", "RemusState", "step", "initial_state",
           "coefficients",
           "kernel_params", "mass_matrix", "run_fixed", "steady_speed_per_rpm", "PRESTERO"]

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class PresteroCoefficients:
    """Prestero (2001): the REMUS 100's mass properties and hydrodynamic coefficients,
    in his notation and SI units, as his thesis tabulates them (docs/simulator.md)."""

    rho: float = 1030.0  # kg/m³, sea water
    W: float = 299.0  # N, weight
    B: float = 306.0  # N, buoyancy (positively buoyant)
    zg: float = 1.96e-2  # m, centre of gravity below the centre of buoyancy
    Ixx: float = 1.77e-1  # kg m²
    Iyy: float = 3.45
    Izz: float = 3.45
    # added mass
    Xud: float = -9.30e-1  # kg
    Yvd: float = -3.55e1  # kg
    Yrd: float = 1.93  # kg m/rad
    Zwd: float = -3.55e1
    Zqd: float = -1.93
    Kpd: float = -7.04e-2  # kg m²/rad
    Mwd: float = -1.93
    Mqd: float = -4.88
    Nvd: float = 1.93
    Nrd: float = -4.88
    # axial and cross-flow drag
    Xuu: float = -1.62  # kg/m
    # kg/m.  Tabulated −1.31e3 in the transcriptions we have (the DSTO script keeps it,
    # and makes Z_w|w| match); −1.31e2 is his own cross-flow integral over the hull
    # (−½ρ c_dc ∫2R dx less the fins': −132 on his Myring profile, tests) and Z_w|w|,
    # which an axisymmetric hull must equal (docs/simulator.md)
    Yvv: float = -1.31e2
    Yrr: float = 6.32e-1  # kg m/rad²
    Zww: float = -1.31e2
    Zqq: float = -6.32e-1
    Kpp: float = -1.30e-1  # kg m²/rad²
    Mww: float = 3.18  # kg
    Mqq: float = -1.88e2  # kg m²/rad²
    Nvv: float = -3.18
    Nrr: float = -9.40e1
    # combined terms: body lift, fin lift and the Munk moments
    Yuv: float = -2.86e1  # kg/m
    Yur: float = 5.22  # kg/rad
    Zuw: float = -2.86e1
    Zuq: float = -5.22
    Muw: float = 2.40e1  # kg
    Muq: float = -2.00  # kg m/rad
    Nuv: float = -2.40e1
    Nur: float = -2.00
    # fin lift
    Yuudr: float = 9.64  # kg/(m rad)
    Zuuds: float = -9.64
    Muuds: float = -6.15  # kg/rad
    Nuudr: float = -6.15
    # the added-mass cross terms Prestero lists (C_A gives them; kept to test that)
    Xwq: float = -3.55e1
    Xqq: float = -1.93
    Xvr: float = 3.55e1
    Xrr: float = -1.93
    Ywp: float = 3.55e1
    Ypq: float = 1.93
    Zvp: float = -3.55e1
    Zrp: float = 1.93
    Mvp: float = -1.93
    Mrp: float = 4.86
    Nwp: float = -1.93
    Npq: float = -4.86
    # the propeller as Prestero models it, and the fins' limit
    X_prop: float = 3.86  # N
    K_prop: float = -5.43e-1  # N m
    fin_limit_deg: float = 13.6
    nominal_rpm: float = 1500.0
    nominal_speed: float = 1.544  # m/s: his balance X_prop = −X_u|u| u² at the nominal rpm

    @property
    def mass(self) -> float:
        return self.W / 9.81


PRESTERO = PresteroCoefficients()


@dataclass(frozen=True)
class Remus6DofParams:
    """The 6-DOF vehicle: Prestero's coefficients, the propeller law, the fin servos and
    the autopilot gains (docs/simulator.md: where each comes from)."""

    hydro: PresteroCoefficients = field(default_factory=PresteroCoefficients)
    prop_diameter: float = 0.14  # m (a 5.5-inch propeller)
    kt0: float = 0.10  # the thrust coefficient at zero advance (bollard ~25 N at 1500 rpm)
    max_rpm: float = 2700.0  # 2.5 m/s needs ~2480 rpm
    tau_rpm: float = 0.5  # s, the shaft's response
    fin_rate_deg: float = 20.0  # deg/s, the servos' slew limit (ours)
    tau_fin: float = 0.1  # s, the servos' response below it
    # autopilots (docs/simulator.md, "Tuning the 6-DOF autopilots")
    heading_kp: float = 1.2  # rad of rudder per rad of heading error
    heading_kd: float = 1.5  # rad of rudder per rad/s of yaw rate
    # m: the heading loop turns at most at max(|u|, schedule_speed) / turn_radius — at
    # the nominal 2 m/s the reduced model's R_min, the turns G's guards were made for
    # (the hull itself turns on a 9 m circle at full rudder, so fast that the side
    # sonars lose an obstacle before S2 → S4 can be read); slower, tighter; 0: no limit
    turn_radius: float = 20.0
    depth_kp: float = 0.06  # rad of pitch per metre of depth error
    depth_ki: float = 0.002  # rad of pitch per metre·second
    depth_i_max: float = 60.0  # m·s: the integral's bound (anti-windup)
    pitch_kp: float = 2.0  # rad of planes per rad of pitch error
    pitch_kd: float = 2.0  # rad of planes per rad/s of pitch rate
    max_pitch_deg: float = 25.0
    speed_kp: float = 10.0  # rps per m/s of speed error
    schedule_speed: float = 2.0  # m/s at which the fin gains are as given ((u_ref/u)²)
    schedule_floor: float = 0.7  # m/s: below it the schedule stops growing
    dt: float = 0.05  # s, the RK4 step
    # B − W in newtons: the trim the vehicle is ballasted to.  Prestero's as-tested
    # 7 N (B = 306 N) is more than the planes hold level below ~1.3 m/s; the DSTO
    # REMUS model (Hall & Anstee 2011) trims to 0.75 lbf = 3.34 N.  None: Prestero's B.
    net_buoyancy: float | None = 3.34

    def with_gains(self, **gains: float) -> Remus6DofParams:
        return replace(self, **gains)  # type: ignore[arg-type]


@dataclass(frozen=True)
class RemusState:
    """The vehicle's state; the first nine fields are what the reduced model's
    :class:`~sim.physics.vehicle.VehicleState` has, in its frame and units."""

    x: float = 0.0  # m east
    y: float = 0.0  # m north
    depth: float = 50.0
    heading: float = 0.0  # rad, clockwise from north
    pitch: float = 0.0  # rad, nose up
    speed: float = 0.0  # m/s, through the water along the body axis
    yaw_rate: float = 0.0  # rad/s
    rudder: float = 0.0  # degrees, the rudder's angle (positive turns to starboard)
    planes: float = 0.0  # degrees, the stern planes' angle (positive: nose up)
    roll: float = 0.0  # rad
    sway: float = 0.0  # m/s, over the ground, BODY
    heave: float = 0.0
    roll_rate: float = 0.0
    pitch_rate: float = 0.0
    rpm: float = 0.0
    surge: float = 0.0  # m/s over the ground, BODY
    depth_integral: float = 0.0  # the depth loop's integral (m·s)

    def vector(self) -> Array:
        """The kernel's state vector."""
        x = np.zeros(K.NSTATE)
        x[K.U], x[K.V], x[K.W] = self.surge, self.sway, self.heave
        x[K.P], x[K.Q], x[K.R] = self.roll_rate, self.pitch_rate, self.yaw_rate
        x[K.N], x[K.E], x[K.D] = self.y, self.x, self.depth
        x[K.PHI], x[K.THETA], x[K.PSI] = self.roll, self.pitch, self.heading
        x[K.DR], x[K.DS] = -math.radians(self.rudder), -math.radians(self.planes)
        x[K.REV] = self.rpm / 60.0
        return x


def _from_vector(x: Array, i_z: float, current: tuple[float, float, float]) -> RemusState:
    th, psi = float(x[K.THETA]), float(x[K.PSI])
    cx, cy, cz = current  # east, north, down
    # the water speed ahead: the surge less the current's component along the body axis
    u_r = float(x[K.U]) - (math.cos(th) * (math.cos(psi) * cy + math.sin(psi) * cx)
                           - math.sin(th) * cz)
    return RemusState(float(x[K.E]), float(x[K.N]), float(x[K.D]), psi, th, u_r,
                      float(x[K.R]), -math.degrees(float(x[K.DR])),
                      -math.degrees(float(x[K.DS])), float(x[K.PHI]), float(x[K.V]),
                      float(x[K.W]), float(x[K.P]), float(x[K.Q]), float(x[K.REV]) * 60.0,
                      float(x[K.U]), i_z)


def mass_matrix(h: PresteroCoefficients) -> tuple[Array, Array]:
    """M_RB about the body origin (r_g = (0, 0, zg)) and M_A (Fossen eqs. 3.44, 6.38)."""
    m, zg = h.mass, h.zg
    mrb = np.array([[m, 0, 0, 0, m * zg, 0],
                    [0, m, 0, -m * zg, 0, 0],
                    [0, 0, m, 0, 0, 0],
                    [0, -m * zg, 0, h.Ixx, 0, 0],
                    [m * zg, 0, 0, 0, h.Iyy, 0],
                    [0, 0, 0, 0, 0, h.Izz]], dtype=float)
    ma = -np.array([[h.Xud, 0, 0, 0, 0, 0],
                    [0, h.Yvd, 0, 0, 0, h.Yrd],
                    [0, 0, h.Zwd, 0, h.Zqd, 0],
                    [0, 0, 0, h.Kpd, 0, 0],
                    [0, 0, h.Mwd, 0, h.Mqd, 0],
                    [0, h.Nvd, 0, 0, 0, h.Nrd]], dtype=float)
    return mrb, ma


def munk_terms(h: PresteroCoefficients) -> dict[str, float]:
    """The coefficients of the u·v, u·r, u·w, u·q products that C_A(ν_r)ν_r contributes
    (Fossen eq. 6.43 expanded): what Prestero's combined coefficients hold besides lift."""
    return {"Yuv": 0.0, "Yur": h.Xud, "Zuw": 0.0, "Zuq": -h.Xud,
            "Muw": -(h.Zwd - h.Xud), "Muq": -h.Zqd, "Nuv": -(h.Xud - h.Yvd), "Nur": h.Yrd}


def _advance(p: Remus6DofParams) -> float:
    """1 / (D J0): the thrust law's zero, from Prestero's balance at his nominal point."""
    h = p.hydro
    n0 = h.nominal_rpm / 60.0
    c = h.rho * p.prop_diameter ** 4 * p.kt0
    # c (n0² − n0 u0 a) = −X_u|u| u0²  →  a
    return float((n0 * n0 + h.Xuu * h.nominal_speed ** 2 / c) / (n0 * h.nominal_speed))


def steady_speed_per_rpm(p: Remus6DofParams) -> float:
    """m/s per rps of the steady straight run (thrust = axial drag; linear in rpm)."""
    h = p.hydro
    c = h.rho * p.prop_diameter ** 4 * p.kt0
    a = _advance(p)
    # c(n² − n u a) + X_uu u² = 0, u = κ n:  X_uu κ² − c a κ + c = 0
    disc = (c * a) ** 2 - 4 * h.Xuu * c
    return float((c * a - math.sqrt(disc)) / (2 * h.Xuu))


def coefficients(p: Remus6DofParams, *, ideal_fluid: bool = False) -> PresteroCoefficients:
    """The coefficients the kernel runs on: Prestero's, trimmed to ``net_buoyancy``; or
    the ideal fluid's (:func:`kernel_params`)."""
    h = p.hydro
    if p.net_buoyancy is not None:
        h = replace(h, B=h.W + p.net_buoyancy)
    if ideal_fluid:
        zeros = {f.name: 0.0 for f in fields(h)
                 if f.name in ("Xuu", "Yvv", "Yrr", "Zww", "Zqq", "Kpp", "Mww", "Mqq",
                               "Nvv", "Nrr", "Yuv", "Yur", "Zuw", "Zuq", "Muw", "Muq",
                               "Nuv", "Nur", "zg")}
        h = replace(h, B=h.W, **zeros)
    return h


def kernel_params(p: Remus6DofParams, *, ideal_fluid: bool = False) -> Array:
    """The kernel's parameter vector (:mod:`sim._remus_kernel`).  ``ideal_fluid``: no
    drag, no lift, neutral buoyancy with G at B (Kirchhoff's body: energy and impulse are
    conserved — the check of C_RB, C_A and the integrator)."""
    h = coefficients(p, ideal_fluid=ideal_fluid)
    munk = munk_terms(h)
    mrb, ma = mass_matrix(h)
    pr = np.zeros(K.NPARAM + 36)
    pr[K.P_M], pr[K.P_ZG] = h.mass, h.zg
    pr[K.P_IXX], pr[K.P_IYY], pr[K.P_IZZ] = h.Ixx, h.Iyy, h.Izz
    pr[K.P_W], pr[K.P_B] = h.W, h.B
    pr[K.P_AU], pr[K.P_AV], pr[K.P_AW] = -h.Xud, -h.Yvd, -h.Zwd
    pr[K.P_AP], pr[K.P_AQ], pr[K.P_AR] = -h.Kpd, -h.Mqd, -h.Nrd
    pr[K.P_AVR], pr[K.P_AWQ] = -h.Yrd, -h.Zqd
    for name in ("XUU", "YVV", "YRR", "ZWW", "ZQQ", "KPP", "MWW", "MQQ", "NVV", "NRR"):
        pr[getattr(K, f"P_{name}")] = getattr(h, name[0] + name[1:].lower())
    for name in ("Yuv", "Yur", "Zuw", "Zuq", "Muw", "Muq", "Nuv", "Nur"):
        lift = 0.0 if ideal_fluid else getattr(h, name) - munk[name]
        pr[getattr(K, f"P_{name.upper()}")] = lift
    pr[K.P_YDR], pr[K.P_NDR] = h.Yuudr, h.Nuudr
    pr[K.P_ZDS], pr[K.P_MDS] = h.Zuuds, h.Muuds
    pr[K.P_THRUST] = h.rho * p.prop_diameter ** 4 * p.kt0
    pr[K.P_ADVANCE] = _advance(p)
    pr[K.P_TORQUE] = h.K_prop / h.X_prop
    pr[K.P_TAU_REV], pr[K.P_REV_MAX] = p.tau_rpm, p.max_rpm / 60.0
    pr[K.P_FIN_MAX] = math.radians(h.fin_limit_deg)
    pr[K.P_FIN_RATE], pr[K.P_TAU_FIN] = math.radians(p.fin_rate_deg), p.tau_fin
    pr[K.P_K_PSI], pr[K.P_K_R] = p.heading_kp, p.heading_kd
    pr[K.P_K_Z], pr[K.P_KI_Z], pr[K.P_I_Z_MAX] = p.depth_kp, p.depth_ki, p.depth_i_max
    pr[K.P_K_THETA], pr[K.P_K_Q] = p.pitch_kp, p.pitch_kd
    pr[K.P_THETA_MAX] = math.radians(p.max_pitch_deg)
    pr[K.P_K_U], pr[K.P_U_PER_REV] = p.speed_kp, steady_speed_per_rpm(p)
    pr[K.P_U_REF], pr[K.P_U_MIN] = p.schedule_speed, p.schedule_floor
    pr[K.P_TURN_RADIUS] = p.turn_radius
    pr[K.P_MINV:] = np.linalg.inv(mrb + ma).ravel()
    return pr


_PARAMS_CACHE: dict[Remus6DofParams, Array] = {}


def _params(p: Remus6DofParams) -> Array:
    pr = _PARAMS_CACHE.get(p)
    if pr is None:
        pr = _PARAMS_CACHE[p] = kernel_params(p)
    return pr


def initial_state(x: float, y: float, depth: float, heading: float, speed: float,
                  p: Remus6DofParams) -> RemusState:
    """Straight and level at ``speed`` through still water, the propeller at its
    steady rpm for it."""
    return RemusState(x=x, y=y, depth=depth, heading=heading, speed=speed, surge=speed,
                      rpm=60.0 * speed / steady_speed_per_rpm(p))


def step(s: RemusState, cmd: Command, vp: VehicleParams, p: Remus6DofParams,
         duration: float, current: tuple[float, float, float] = (0.0, 0.0, 0.0)
         ) -> RemusState:
    """Integrate ``duration`` seconds under the autopilot command; the depth envelope and
    speed range are the vehicle's (``vp``), as for the reduced model."""
    n = max(1, int(round(duration / p.dt)))
    zlo, zhi = vp.envelope()
    x = s.vector()
    cx, cy, cz = current
    i_z = K.remus_steps(n, duration / n, x, float(cmd.heading),
                        float(min(max(cmd.depth, zlo), zhi)),
                        float(min(max(cmd.speed, vp.reverse_speed), vp.max_speed)),
                        float(cy), float(cx), float(cz), float(s.depth_integral),
                        _params(p), K.ALL_LOOPS, 0.0, 0.0, 0.0)
    return _from_vector(x, float(i_z), current)


def run_fixed(s: RemusState, p: Remus6DofParams, duration: float, *, rudder_deg: float = 0.0,
              planes_deg: float = 0.0, rpm: float = 0.0, dt: float | None = None,
              record: float = 1.0, ideal_fluid: bool = False, loops: int = 0,
              heading: float = 0.0, depth: float = 0.0, speed: float = 0.0,
              current: tuple[float, float, float] = (0.0, 0.0, 0.0)
              ) -> tuple[Array, Array]:
    """Fixed fin angles (our signs) and propeller rpm for ``duration`` s, except the
    channels ``loops`` puts under their autopilot (toward ``heading``, ``depth``,
    ``speed``); the times and the kernel's state vectors every ``record`` seconds (the
    validation manoeuvres of docs/simulator.md)."""
    pr = kernel_params(p, ideal_fluid=ideal_fluid)
    h = dt or p.dt
    per = max(1, int(round(record / h)))
    steps = int(round(duration / (per * h)))
    x = s.vector()
    out = np.empty((steps + 1, K.NSTATE))
    out[0] = x
    i_z = 0.0
    for i in range(steps):
        i_z = K.remus_steps(per, h, x, heading, depth, speed, current[1], current[0],
                            current[2], i_z, pr, loops, -math.radians(rudder_deg),
                            -math.radians(planes_deg), rpm / 60.0)
        out[i + 1] = x
    times: Array = np.arange(steps + 1, dtype=np.float64) * (per * h)
    return times, out
