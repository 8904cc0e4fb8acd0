"""The instantaneous extended rigid-body equations (docs/physics.md section 3)."""

from __future__ import annotations

import numpy as np
import pytest

import morphwing as mw
from reference.dynamics import body_accelerations


@pytest.fixture(scope="module")
def aircraft():
    return mw.gull_wing()


def _random_state(aircraft, seed):
    rng = np.random.default_rng(seed)
    n = len(aircraft.joint_names)
    q = aircraft.q0 + 0.3 * rng.normal(size=n)
    qd, qdd = rng.normal(size=n), 3.0 * rng.normal(size=n)
    sums = aircraft.compile().mass_sums(q, qd, qdd)
    return (
        sums,
        rng.normal(size=3) * 20.0,
        rng.normal(size=3),
        rng.normal(size=3) * 50,
        rng.normal(size=3) * 5,
    )


@pytest.mark.parametrize("seed", range(5))
def test_linear_momentum_balance(aircraft, seed):
    """Newton's law for the whole aircraft: with p_b = m V + omega x m dr_cm +
    m dr_cm' (inertial momentum in body axes), dp_b/dt + omega x p_b = F_ext
    + m g_b (docs/physics.md section 6, free-flight identity). Checked with the solved
    accelerations; it fails if any of F1..F4 is wrong."""
    sums, v, w, f, mo = _random_state(aircraft, seed)
    g = np.array([0.5, -1.0, 9.7])
    acc = body_accelerations(sums, v, w, f, mo, g)
    m, md, mdr, mda = (
        sums["mass"],
        sums["first_moment"],
        sums["first_moment_rate"],
        sums["first_moment_accel"],
    )
    p = m * v + np.cross(w, md) + mdr
    p_dot = m * acc.velocity_dot_body + np.cross(acc.omega_dot_body, md) + np.cross(w, mdr) + mda
    residual = p_dot + np.cross(w, p) - (f + m * g)
    assert np.abs(residual).max() < 1e-11 * (np.abs(f).max() + m * 10)


@pytest.mark.parametrize("seed", range(5))
def test_angular_momentum_balance_about_o(aircraft, seed):
    """Euler's law about the moving point O: with H_O = J omega + sum m r x v'
    + m dr_cm x V, dH_O/dt + omega x H_O = tau_O - V x p_b in body axes
    (Goldstein, Classical Mechanics, Sec. 1.2, for a moving reference point).
    The rate of H_O is built from its definition, independently of the
    grouping of M1..M4."""
    sums, v, w, f, mo = _random_state(aircraft, seed)
    g = np.array([0.0, 0.3, 9.8])
    acc = body_accelerations(sums, v, w, f, mo, g)
    m, md, mdr = sums["mass"], sums["first_moment"], sums["first_moment_rate"]
    j, jr = sums["inertia"], sums["inertia_rate"]
    h, hr = sums["relative_angular_momentum"], sums["relative_angular_momentum_rate"]
    vd, wd = acc.velocity_dot_body, acc.omega_dot_body
    h_o = j @ w + h + np.cross(md, v)
    h_o_dot = jr @ w + j @ wd + hr + np.cross(mdr, v) + np.cross(md, vd)
    p = m * v + np.cross(w, md) + mdr
    tau = mo + np.cross(md, g)
    residual = h_o_dot + np.cross(w, h_o) - (tau - np.cross(v, p))
    assert np.abs(residual).max() < 1e-10 * (np.abs(tau).max() + np.abs(h_o).max())


def test_rigid_aircraft_is_newton_euler(aircraft):
    """docs/physics.md section 3: with qdot = qddot = 0, F1 = F2 = M1 = M3 = M4 = 0 and
    the equations are the rigid-body Newton-Euler equations about O:
    m (a_O + omegadot x c + omega x (omega x c)) = F and
    J omegadot + omega x J omega + m c x a_O = tau (c = dr_cm)."""
    n = len(aircraft.joint_names)
    sums = aircraft.compile().mass_sums(aircraft.q0 + 0.2, np.zeros(n), np.zeros(n))
    v, w = np.array([30.0, 1.0, 2.0]), np.array([0.2, -0.1, 0.3])
    f, mo = np.array([10.0, -5.0, -400.0]), np.array([3.0, 20.0, -1.0])
    acc = body_accelerations(sums, v, w, f, mo)
    for vec in (
        acc.morphing_force_f1,
        acc.morphing_force_f2,
        acc.morphing_moment_m1,
        acc.morphing_moment_m3,
        acc.morphing_moment_m4,
    ):
        assert np.all(vec == 0.0)
    m, c, j = sums["mass"], sums["first_moment"] / sums["mass"], sums["inertia"]
    a_o = acc.velocity_dot_body + np.cross(w, v)
    wd = acc.omega_dot_body
    assert np.allclose(m * (a_o + np.cross(wd, c) + np.cross(w, np.cross(w, c))), f, rtol=0, atol=1e-10)
    assert np.allclose(j @ wd + np.cross(w, j @ w) + m * np.cross(c, a_o), mo, rtol=0, atol=1e-10)


def test_bad_input():
    sums = mw.gull_wing().compile().mass_sums(np.zeros(6), np.zeros(6), np.zeros(6))
    with pytest.raises(mw.InputError, match="omega_body"):
        body_accelerations(sums, [30.0, 0.0, 0.0], [0.0, np.nan, 0.0])
