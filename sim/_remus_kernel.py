"""The compiled kernel of the 6-DOF REMUS 100 model (:mod:`sim.physics.remus6dof`): the
autopilot and a fixed-step classical Runge–Kutta (RK4) integration of

    M ν' = τ_fins + τ_prop − C_RB(ν) ν − C_A(ν_r) ν_r + τ_D(ν_r) + τ_L(ν_r) − g(η) + M_A ν_c'

(Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed., 2021,
§6.5 and §10.3: the relative-velocity form for a current ν_c that is constant and
irrotational in NED during a step, so ν_c' = −ω × ν_c in BODY), with Prestero's (2001)
REMUS coefficients.  ``M = M_RB + M_A``, ``C_RB`` from the Newton–Euler equations about
the body origin (the centre of buoyancy), ``C_A`` the skew-symmetric Coriolis matrix of
the added mass (Fossen eq. 6.43), which reproduces Prestero's added-mass cross terms
(X_wq, X_vr, Y_wp, …, the Munk moments) — tests/sim/test_remus6dof.py checks that.

Through numba (:mod:`des_auv._accel`) when it is installed, else the same Python.  The
state is one float array (:data:`NSTATE` entries, indices below); the parameters one
float array (indices ``P_*``, filled by :func:`sim.physics.remus6dof.kernel_params`).
"""

from __future__ import annotations

import math

import numpy as np

from des_auv._accel import compiled, entry

# ---------------------------------------------------------------- the state vector
U, V, W, P, Q, R = 0, 1, 2, 3, 4, 5  # BODY velocities (absolute, over the ground)
N, E, D, PHI, THETA, PSI = 6, 7, 8, 9, 10, 11  # NED position, Euler angles (zyx)
DR, DS, REV = 12, 13, 14  # rudder, stern planes (Prestero's signs, rad), propeller (rps)
NSTATE = 15

# ---------------------------------------------------------------- the parameter vector
(P_M, P_ZG, P_IXX, P_IYY, P_IZZ, P_W, P_B,
 P_AU, P_AV, P_AW, P_AP, P_AQ, P_AR, P_AVR, P_AWQ,
 P_XUU, P_YVV, P_YRR, P_ZWW, P_ZQQ, P_KPP, P_MWW, P_MQQ, P_NVV, P_NRR,
 P_YUV, P_YUR, P_ZUW, P_ZUQ, P_MUW, P_MUQ, P_NUV, P_NUR,
 P_YDR, P_NDR, P_ZDS, P_MDS,
 P_THRUST, P_ADVANCE, P_TORQUE, P_TAU_REV, P_REV_MAX,
 P_FIN_MAX, P_FIN_RATE, P_TAU_FIN,
 P_K_PSI, P_K_R, P_K_Z, P_KI_Z, P_I_Z_MAX, P_K_THETA, P_K_Q, P_THETA_MAX,
 P_K_U, P_U_PER_REV, P_U_REF, P_U_MIN, P_TURN_RADIUS) = range(58)
NPARAM = 58
# the inverse of M (36 entries, row-major) follows the named parameters
P_MINV = NPARAM
# the autopilot loops (remus_steps' ``loops``)
HEADING, DEPTH, SPEED = 1, 2, 4
ALL_LOOPS = HEADING | DEPTH | SPEED


@compiled()
def _derivative(x: np.ndarray, cmd_dr: float, cmd_ds: float, cmd_rev: float,
                cur_n: float, cur_e: float, cur_d: float, pr: np.ndarray,
                out: np.ndarray) -> None:
    """x' into ``out``: the rigid body, the hydrodynamics, the actuators."""
    u, v, w, p, q, r = x[U], x[V], x[W], x[P], x[Q], x[R]
    phi, th, psi = x[PHI], x[THETA], x[PSI]
    dr, ds, rev = x[DR], x[DS], x[REV]
    sf, cf = math.sin(phi), math.cos(phi)
    st, ct = math.sin(th), math.cos(th)
    sp, cp = math.sin(psi), math.cos(psi)
    # R(Θ), BODY → NED (zyx convention, Fossen eq. 2.18)
    r11, r12, r13 = cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st
    r21, r22, r23 = sp * ct, cp * cf + sf * st * sp, -cp * sf + sp * st * cf
    r31, r32, r33 = -st, ct * sf, ct * cf
    # the current in BODY (Rᵀ c) and the relative velocity
    uc = r11 * cur_n + r21 * cur_e + r31 * cur_d
    vc = r12 * cur_n + r22 * cur_e + r32 * cur_d
    wc = r13 * cur_n + r23 * cur_e + r33 * cur_d
    ur, vr, wr = u - uc, v - vc, w - wc
    m, zg = pr[P_M], pr[P_ZG]
    ixx, iyy, izz = pr[P_IXX], pr[P_IYY], pr[P_IZZ]
    # −C_RB(ν)ν: −m(ω×v + ω×(ω×r_g)) and −(ω×Iω + m r_g×(ω×v)), r_g = (0, 0, zg)
    wxv0 = q * w - r * v
    wxv1 = r * u - p * w
    wxv2 = p * v - q * u
    f0 = -m * (wxv0 + p * r * zg)
    f1 = -m * (wxv1 + q * r * zg)
    f2 = -m * (wxv2 - (p * p + q * q) * zg)
    f3 = -((izz - iyy) * q * r - m * zg * wxv1)
    f4 = -((ixx - izz) * r * p + m * zg * wxv0)
    f5 = -((iyy - ixx) * p * q)
    # −C_A(ν_r)ν_r = (a1 × ω, a1 × v_r + b1 × ω), a1 = A11 v_r + A12 ω, b1 = A21 v_r + A22 ω
    au, av, aw = pr[P_AU], pr[P_AV], pr[P_AW]
    ap, aq, ar = pr[P_AP], pr[P_AQ], pr[P_AR]
    avr, awq = pr[P_AVR], pr[P_AWQ]
    a0 = au * ur
    a1 = av * vr + avr * r
    a2 = aw * wr + awq * q
    b0 = ap * p
    b1 = awq * wr + aq * q  # M_A is symmetric: A21 = A12ᵀ
    b2 = avr * vr + ar * r
    f0 += a1 * r - a2 * q
    f1 += a2 * p - a0 * r
    f2 += a0 * q - a1 * p
    f3 += a1 * wr - a2 * vr + b1 * r - b2 * q
    f4 += a2 * ur - a0 * wr + b2 * p - b0 * r
    f5 += a0 * vr - a1 * ur + b0 * q - b1 * p
    # quadratic (cross-flow and axial) drag τ_D
    f0 += pr[P_XUU] * ur * abs(ur)
    f1 += pr[P_YVV] * vr * abs(vr) + pr[P_YRR] * r * abs(r)
    f2 += pr[P_ZWW] * wr * abs(wr) + pr[P_ZQQ] * q * abs(q)
    f3 += pr[P_KPP] * p * abs(p)
    f4 += pr[P_MWW] * wr * abs(wr) + pr[P_MQQ] * q * abs(q)
    f5 += pr[P_NVV] * vr * abs(vr) + pr[P_NRR] * r * abs(r)
    # body and fin lift τ_L (Prestero's combined coefficients less the Munk terms of C_A):
    # a lift force opposes the cross-flow whichever way the water comes, so it goes with
    # |u| (Prestero's u is ahead only); the Munk terms in C_A keep their sign, u·v
    ua_ = abs(ur)
    f1 += pr[P_YUV] * ua_ * vr + pr[P_YUR] * ua_ * r
    f2 += pr[P_ZUW] * ua_ * wr + pr[P_ZUQ] * ua_ * q
    f4 += pr[P_MUW] * ua_ * wr + pr[P_MUQ] * ua_ * q
    f5 += pr[P_NUV] * ua_ * vr + pr[P_NUR] * ua_ * r
    # the fins (lift reverses with the flow: u|u|)
    uu = ur * abs(ur)
    f1 += pr[P_YDR] * uu * dr
    f5 += pr[P_NDR] * uu * dr
    f2 += pr[P_ZDS] * uu * ds
    f4 += pr[P_MDS] * uu * ds
    # the propeller: K_T falling linearly with the advance ratio (zero at J0)
    thrust = pr[P_THRUST] * (rev * abs(rev) - abs(rev) * ur * pr[P_ADVANCE])
    f0 += thrust
    f3 += pr[P_TORQUE] * thrust
    # −g(η): weight at the centre of gravity, buoyancy at the origin (Fossen eq. 4.6)
    wb = pr[P_W] - pr[P_B]
    zw = zg * pr[P_W]
    f0 -= wb * st
    f1 += wb * ct * sf
    f2 += wb * ct * cf
    f3 -= zw * ct * sf
    f4 -= zw * st
    # + M_A ν_c', ν_c' = −ω × ν_c (a current constant in NED, seen from a turning body)
    dc0 = -(q * wc - r * vc)
    dc1 = -(r * uc - p * wc)
    dc2 = -(p * vc - q * uc)
    f0 += au * dc0
    f1 += av * dc1
    f2 += aw * dc2
    f4 += awq * dc2
    f5 += avr * dc1
    # ν' = M⁻¹ f
    k = P_MINV
    for i in range(6):
        out[i] = (pr[k] * f0 + pr[k + 1] * f1 + pr[k + 2] * f2 + pr[k + 3] * f3
                  + pr[k + 4] * f4 + pr[k + 5] * f5)
        k += 6
    # η' = J(η) ν
    out[N] = r11 * u + r12 * v + r13 * w
    out[E] = r21 * u + r22 * v + r23 * w
    out[D] = r31 * u + r32 * v + r33 * w
    out[PHI] = p + (q * sf + r * cf) * st / ct
    out[THETA] = q * cf - r * sf
    out[PSI] = (q * sf + r * cf) / ct
    # fin servos: first order, rate-limited; the propeller shaft: first order
    rate, tau_f = pr[P_FIN_RATE], pr[P_TAU_FIN]
    ddr = (cmd_dr - dr) / tau_f
    out[DR] = -rate if ddr < -rate else (rate if ddr > rate else ddr)
    dds = (cmd_ds - ds) / tau_f
    out[DS] = -rate if dds < -rate else (rate if dds > rate else dds)
    out[REV] = (cmd_rev - rev) / pr[P_TAU_REV]


@compiled()
def _clip(a: float, lim: float) -> float:
    return -lim if a < -lim else (lim if a > lim else a)


@entry
@compiled()
def remus_steps(n: int, h: float, x: np.ndarray, cmd_psi: float, zd: float, ud: float,
                cur_n: float, cur_e: float, cur_d: float, i_z: float, pr: np.ndarray,
                loops: int, fixed_dr: float, fixed_ds: float, fixed_rev: float) -> float:
    """``n`` RK4 steps of ``h`` seconds on ``x`` (in place) under the autopilots that
    ``loops`` names (:data:`HEADING` | :data:`DEPTH` | :data:`SPEED`), the other channels
    held at the fixed commands (the validation manoeuvres); returns the depth loop's
    integral."""
    k1 = np.empty(NSTATE)
    k2 = np.empty(NSTATE)
    k3 = np.empty(NSTATE)
    k4 = np.empty(NSTATE)
    y = np.empty(NSTATE)
    fmax = pr[P_FIN_MAX]
    cmd_dr, cmd_ds, cmd_rev = fixed_dr, fixed_ds, fixed_rev
    for _ in range(n):
        # the water speed ahead: the fins' and the propeller's effect go with it
        ct, st = math.cos(x[THETA]), math.sin(x[THETA])
        cp, sp = math.cos(x[PSI]), math.sin(x[PSI])
        u_r = x[U] - (ct * cp * cur_n + ct * sp * cur_e - st * cur_d)
        sign = 1.0 if u_r >= 0 else -1.0
        # the fins' force goes with u²: their gains scheduled by (u_ref / u)², bounded
        ua = max(abs(u_r), pr[P_U_MIN])
        sched = pr[P_U_REF] * pr[P_U_REF] / (ua * ua)
        if loops & HEADING:
            a = cmd_psi - x[PSI]
            e_psi = math.atan2(math.sin(a), math.cos(a))
            # the heading error asks a yaw rate, at most max(|u|, u_ref) / R_turn (at
            # the nominal speed the turns G's guards are made for; slower, the hull's
            # agility; 0: no limit), the rudder makes it (PD form)
            r_cmd = pr[P_K_PSI] / pr[P_K_R] * e_psi
            if pr[P_TURN_RADIUS] > 0:
                r_cmd = _clip(r_cmd, max(abs(u_r), pr[P_U_REF]) / pr[P_TURN_RADIUS])
            # ours: positive rudder turns to starboard; Prestero's positive δr to port
            cmd_dr = -sign * _clip(sched * pr[P_K_R] * (r_cmd - x[R]), fmax)
        if loops & DEPTH:
            ez = x[D] - zd  # deeper than asked: nose up to rise (astern: nose down)
            i_z = _clip(i_z + ez * h, pr[P_I_Z_MAX])
            thc = sign * _clip(pr[P_K_Z] * ez + pr[P_KI_Z] * i_z, pr[P_THETA_MAX])
            # ours: positive planes raise the nose; Prestero's positive δs lowers it
            cmd_ds = -sign * _clip(sched * (pr[P_K_THETA] * (thc - x[THETA])
                                            - pr[P_K_Q] * x[Q]), fmax)
        if loops & SPEED:
            cmd_rev = _clip(ud / pr[P_U_PER_REV] + pr[P_K_U] * (ud - u_r), pr[P_REV_MAX])
        _derivative(x, cmd_dr, cmd_ds, cmd_rev, cur_n, cur_e, cur_d, pr, k1)
        for i in range(NSTATE):
            y[i] = x[i] + 0.5 * h * k1[i]
        _derivative(y, cmd_dr, cmd_ds, cmd_rev, cur_n, cur_e, cur_d, pr, k2)
        for i in range(NSTATE):
            y[i] = x[i] + 0.5 * h * k2[i]
        _derivative(y, cmd_dr, cmd_ds, cmd_rev, cur_n, cur_e, cur_d, pr, k3)
        for i in range(NSTATE):
            y[i] = x[i] + h * k3[i]
        _derivative(y, cmd_dr, cmd_ds, cmd_rev, cur_n, cur_e, cur_d, pr, k4)
        for i in range(NSTATE):
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        # the servos stop at their limits
        x[DR] = _clip(x[DR], fmax)
        x[DS] = _clip(x[DS], fmax)
        a = x[PSI]
        x[PSI] = math.atan2(math.sin(a), math.cos(a))
    return i_z
