"""The 6-DOF REMUS 100 model (sim/physics/remus6dof.py, sim/_remus_kernel.py): the
kernel against Prestero's component-form equations, the ideal fluid's invariants, the
dissipation of damping, and the validation figures of docs/simulator.md pinned."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sim import _remus_kernel as K
from sim.physics import remus6dof as R
from sim.physics.remus_validation import (
    MyringHull,
    depth_step,
    heading_step,
    impulse,
    kinetic_energy,
    planes_step,
    steady_speed,
    turning_circle,
)
from sim.physics.vehicle import Command, VehicleParams

P = R.Remus6DofParams()
H = R.PRESTERO


def _accelerations(nu: np.ndarray, angles: tuple[float, float, float] = (0, 0, 0),
                   ideal: bool = True) -> np.ndarray:
    x = np.zeros(K.NSTATE)
    x[:6] = nu
    x[K.PHI], x[K.THETA], x[K.PSI] = angles
    out = np.zeros(K.NSTATE)
    K._derivative(x, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, R.kernel_params(P, ideal_fluid=ideal),
                  out)
    return out


def _prestero_added_mass_forces(nu: np.ndarray) -> np.ndarray:
    """The added-mass terms of Prestero's component equations (his table of the cross
    terms and the Munk moments), without the accelerations."""
    u, v, w, p, q, r = nu
    munk = R.munk_terms(H)
    return np.array([
        H.Xwq * w * q + H.Xqq * q * q + H.Xvr * v * r + H.Xrr * r * r,
        munk["Yur"] * u * r + H.Ywp * w * p + H.Ypq * p * q,
        munk["Zuq"] * u * q + H.Zvp * v * p + H.Zrp * r * p,
        0.0,
        munk["Muw"] * u * w + munk["Muq"] * u * q + H.Mvp * v * p + H.Mrp * r * p,
        munk["Nuv"] * u * v + munk["Nur"] * u * r + H.Nwp * w * p + H.Npq * p * q,
    ])


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-2, 2), min_size=6, max_size=6))
def test_the_added_mass_coriolis_matrix_is_prestero_s_cross_terms(nu_list):
    """M ν' + C_RB(ν)ν of the kernel in an ideal fluid is −C_A(ν)ν; Prestero writes it
    term by term.  His M_rp, N_pq (±4.86) are −N_ṙ, M_q̇ less K_ṗ (4.81) rounded: 2 %."""
    nu = np.array(nu_list)
    h = R.coefficients(P, ideal_fluid=True)
    mrb, ma = R.mass_matrix(h)
    acc = _accelerations(nu)[:6]
    u, v, w, p, q, r = nu
    m = h.mass
    crb = np.array([m * (q * w - r * v), m * (r * u - p * w), m * (p * v - q * u),
                    (h.Izz - h.Iyy) * q * r, (h.Ixx - h.Izz) * r * p,
                    (h.Iyy - h.Ixx) * p * q])
    got = (mrb + ma) @ acc + crb
    want = _prestero_added_mass_forces(nu)
    scale = 1.0 + 4.9 * float(np.abs(nu[3:]).max() * np.abs(nu).max())
    assert np.allclose(got, want, atol=0.02 * scale), (got, want)


def test_prestero_s_cross_terms_are_the_added_masses():
    """The cross terms Prestero tabulates are the added masses (Fossen eq. 6.43)."""
    assert (H.Xwq, H.Xqq, H.Xvr, H.Xrr) == (H.Zwd, H.Zqd, -H.Yvd, -H.Yrd)
    assert (H.Ywp, H.Ypq, H.Zvp, H.Zrp) == (-H.Zwd, -H.Zqd, H.Yvd, H.Yrd)
    assert (H.Mvp, H.Nwp) == (-H.Nvd, H.Mwd)
    assert H.Mrp == pytest.approx(H.Kpd - H.Nrd, rel=0.02)
    assert H.Npq == pytest.approx(H.Mqd - H.Kpd, rel=0.02)


def test_an_ideal_fluid_conserves_energy_and_impulse():
    """Kirchhoff's body: no drag, no lift, neutral, G at B — ½νᵀMν and the NED linear
    impulse stay constant (the check of C_RB, C_A and the RK4 step)."""
    s = R.RemusState(surge=1.5, sway=0.3, heave=-0.2, roll_rate=0.5, pitch_rate=0.1,
                     yaw_rate=0.2, roll=0.2, pitch=-0.1)
    _, xs = R.run_fixed(s, P, 60.0, record=0.5, ideal_fluid=True)
    energy = np.array([kinetic_energy(x, P, ideal_fluid=True) for x in xs])
    imp = np.array([impulse(x, P) for x in xs])
    assert np.ptp(energy) / energy[0] < 1e-4
    assert np.abs(imp - imp[0]).max() / np.linalg.norm(imp[0]) < 1e-4


@settings(max_examples=15, deadline=None)
@given(st.floats(-0.5, 2.5), st.floats(-0.5, 0.5), st.floats(-0.5, 0.5),
       st.floats(-1, 1), st.floats(-0.3, 0.3), st.floats(-0.5, 0.5),
       st.floats(-0.5, 0.5), st.floats(-0.5, 0.5))
def test_with_the_propeller_off_damping_only_dissipates(u, v, w, p, q, r, roll, pitch):
    """Neutral trim, fins amidships, no thrust: the mechanical energy (kinetic and the
    pendulum of zg) never grows."""
    pn = R.Remus6DofParams(net_buoyancy=0.0)
    s = R.RemusState(surge=u, sway=v, heave=w, roll_rate=p, pitch_rate=q, yaw_rate=r,
                     roll=roll, pitch=pitch)
    _, xs = R.run_fixed(s, pn, 30.0, record=0.05)
    h = R.coefficients(pn)
    energy = np.array([kinetic_energy(x, pn) + h.W * h.zg * (
        1 - math.cos(x[K.PHI]) * math.cos(x[K.THETA])) for x in xs])
    assert np.diff(energy).max() <= 1e-9 * max(energy[0], 1e-6)
    assert energy[-1] < energy[0] or energy[0] < 1e-9


def test_the_hull_profile_gives_back_the_tabulated_cross_flow_drag():
    """Prestero's coefficients checked against his hull (Myring's profile with his
    parameters) by the strip integrals he derives them with: the profile's length is the
    vehicle's, its volume's buoyancy his B within 5 % and its centroid at the origin (the
    centre of buoyancy); its sway cross-flow drag −½ρ c_dc ∫2R dx less the fins' is his
    Z_w|w| and our Y_v|v| (−1.31e2; tabulated −1.31e3, ten times what his own integral
    gives, and an axisymmetric hull's Y_v|v| is its Z_w|w|); the hull's strip added mass
    is within 10 % of his Y_v̇, the rest the fins'."""
    hull = MyringHull()
    assert hull.length == pytest.approx(1.3327, abs=1e-4)
    assert hull.displaced_mass() * 9.81 == pytest.approx(H.B, rel=0.05)
    assert abs(hull.centroid()) < 0.01
    assert hull.sway_crossflow_drag() == pytest.approx(H.Zww, rel=0.05)
    assert H.Yvv == H.Zww
    assert -hull.displaced_mass() == pytest.approx(H.Yvd, rel=0.10)
    assert -hull.displaced_mass() > H.Yvd  # the fins add to it


def test_steady_speed_follows_the_propeller_law():
    """Prestero's balance: 1500 rpm drives 1.51–1.54 m/s; above ~1 m/s the speed is
    linear in rpm (the thrust law's zero), below it the trim's drag costs speed."""
    assert steady_speed(1500) == pytest.approx(1.54, abs=0.02)
    assert steady_speed(1000) == pytest.approx(1.02, abs=0.02)
    assert steady_speed(2000) == pytest.approx(2.06, abs=0.02)
    assert steady_speed(2500) == pytest.approx(R.steady_speed_per_rpm(P) * 2500 / 60,
                                               rel=0.01)


def test_the_turning_circle_at_full_rudder():
    """13.6° of rudder at 1500 rpm: an 8.8 m circle (6.6 body lengths), 14 % of the speed
    lost, 8.9° of drift — and the same to port within half a metre; half the rudder, a
    10.5 m circle.  (Until Y_v|v| was read as −1.31e2, the sway drag ten times that
    held the drift to 3.4° and the circle to 12.1 m.)"""
    tc = turning_circle(13.6)
    assert tc.diameter == pytest.approx(8.8, abs=0.6)
    assert tc.speed_loss == pytest.approx(0.145, abs=0.015)
    assert tc.drift_deg == pytest.approx(8.9, abs=0.6)
    port = turning_circle(-13.6)
    assert abs(port.diameter - tc.diameter) < 0.5
    half = turning_circle(6.8)
    assert half.diameter == pytest.approx(10.5, abs=0.6)
    assert half.diameter > tc.diameter  # less rudder, wider


def test_the_pitch_response_to_a_planes_step():
    """5° of planes at 1500 rpm: 5.3° of pitch after 2 s, nose up and rising."""
    up = planes_step(5.0)
    assert up["pitch_2s_deg"] == pytest.approx(5.3, abs=0.6)
    assert up["depth_change"] < 0  # rises
    assert planes_step(-5.0)["depth_change"] > 0


@pytest.mark.parametrize("speed", [1.0, 1.5, 2.0])
def test_the_autopilots_meet_their_tuning_criteria(speed):
    """docs/simulator.md, "Tuning the 6-DOF autopilots": a 90° heading step within 2°
    of overshoot and 30 s; a 20 m depth step within 10 % of overshoot, settled in 90 s."""
    hs = heading_step(90.0, speed)
    assert hs.overshoot < 2.0 and hs.rise_time < 30.0
    ds = depth_step(20.0, speed)
    assert ds.overshoot < 2.0 and ds.settle_time < 90.0


def test_the_kernel_compiled_is_its_python():
    s = R.initial_state(0, 0, 50, 0.3, 2.0, P)
    a, b = s.vector(), s.vector()
    pr = R.kernel_params(P)
    args = (0.9, 60.0, 1.8, 0.1, -0.05, 0.0, 0.0, pr, K.ALL_LOOPS, 0.0, 0.0, 0.0)
    iz_a = K.remus_steps(40, 0.05, a, *args)
    iz_b = K.remus_steps.py_func(40, 0.05, b, *args)
    assert np.allclose(a, b, rtol=1e-9, atol=1e-12) and iz_a == pytest.approx(iz_b)


def test_step_keeps_the_depth_envelope_and_reads_the_current():
    """The command's depth is clipped to the vehicle's envelope; a current carries it."""
    vp = VehicleParams(min_depth=10.0, envelope_margin=3.0)
    s = R.initial_state(0, 0, 20, 0.0, 2.0, P)
    for _ in range(200):
        s = R.step(s, Command(0.0, 0.0, 2.0), vp, P, 0.5)
    assert s.depth == pytest.approx(13.0, abs=1.0)
    still = R.initial_state(0, 0, 50, 0.0, 1.5, P)
    drift = still
    for _ in range(40):
        still = R.step(still, Command(0.0, 50.0, 1.5), vp, P, 0.5)
        drift = R.step(drift, Command(0.0, 50.0, 1.5), vp, P, 0.5, current=(0.3, 0.0, 0.0))
    assert drift.x - still.x == pytest.approx(0.3 * 20.0, rel=0.2)  # set east
    assert drift.speed == pytest.approx(still.speed, abs=0.05)  # through the water


def test_astern_the_hull_cannot_hold_its_heading():
    """Why S9 limits an astern run's swing (Tuning.astern_swing_deg): backing at 0.5 m/s
    with the heading held, the REMUS swings past 30° within 20 s and spins on (its fins
    lead, the Munk moment wins past ~2.4° of sideslip), in still water or a current,
    whatever the rudder asks — the propeller's torque heels it and picks the way; without
    that torque the symmetric hull backs straight."""
    from dataclasses import replace

    vp = VehicleParams()

    def swing(p: R.Remus6DofParams, demand: float, current: tuple[float, float, float]
              ) -> float:
        s, turned = R.initial_state(0.0, 0.0, 100.0, 0.0, 2.0, p), 0.0
        for _ in range(40):  # 20 s
            nxt = R.step(s, Command(s.heading + demand, 100.0, -0.5), vp, p, 0.5, current)
            turned += math.atan2(math.sin(nxt.heading - s.heading),
                                 math.cos(nxt.heading - s.heading))
            s = nxt
        assert s.speed < -0.3
        return turned

    for current in ((0.0, 0.0, 0.0), (0.25, 0.0, 0.0), (0.0, -0.25, 0.0)):
        for demand in (0.0, math.radians(30.0), math.radians(-30.0)):
            assert swing(P, demand, current) < -math.radians(30.0)
    untorqued = replace(P, hydro=replace(H, K_prop=0.0))
    assert abs(swing(untorqued, 0.0, (0.0, 0.0, 0.0))) < math.radians(1.0)
