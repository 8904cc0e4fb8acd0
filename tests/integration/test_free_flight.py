"""Free flight while morphing: conservation of momentum (SPEC.md section 6)."""

from __future__ import annotations

import numpy as np
import pytest

import morphwing as mw
from morphwing.flight import FlightModel, inertial_momenta


@pytest.fixture(scope="module")
def flight():
    """The gull-wing in vacuum, no gravity, wings and winglets flapping
    smoothly and asymmetrically (commands are smooth, so the actuated joint
    motion is smooth)."""
    ac = mw.gull_wing()
    q0 = ac.q0
    amp = np.array([0.3, 0.2, 0.05, -0.25, 0.15, 0.0])
    freq = np.array([0.7, 1.1, 0.5, 0.9, 1.3, 0.4])
    return FlightModel(ac, commands=lambda t: q0 + amp * np.sin(freq * t), gravity=False)


def _drift(flight, t_end, dt):
    """Largest relative change of p and H_cm along the trajectory."""
    x0 = flight.initial_state(velocity_body=(20.0, 0.5, 1.0), omega_body=(0.1, 0.2, -0.1))
    ts, xs = flight.rk4(x0, t_end, dt)
    momenta = [inertial_momenta(flight, x, t) for t, x in zip(ts, xs, strict=True)]
    p0, h0 = momenta[0]
    dp = max(np.linalg.norm(p - p0) for p, _ in momenta) / np.linalg.norm(p0)
    dh = max(np.linalg.norm(h - h0) for _, h in momenta) / np.linalg.norm(h0)
    return dp, dh


def test_momentum_conserved_to_1e8_over_10_s(flight):
    """SPEC.md section 6: in free flight (no gravity, aero or thrust) while
    morphing, inertial linear momentum and angular momentum about the system
    CM stay constant; RK4 at dt = 1 ms keeps both within 1e-8 relative over 10 s."""
    dp, dh = _drift(flight, 10.0, 1e-3)
    assert dp < 1e-8 and dh < 1e-8, (dp, dh)


def test_momentum_drift_falls_at_fourth_order(flight):
    """The drift is integration error only: halving the step divides it by
    about 2^4 = 16 (classical RK4; measured 17 and 19 for p and H_cm)."""
    coarse = _drift(flight, 2.0, 0.02)
    fine = _drift(flight, 2.0, 0.01)
    for c, f in zip(coarse, fine, strict=True):
        assert 12.0 < c / f < 24.0, (coarse, fine)


def test_torque_free_rigid_body_conserves_energy_and_momentum():
    """A rigid (joints held, qdot = 0) asymmetric body, torque-free: kinetic
    energy T = 1/2 m |V|^2 + V . (omega x m dr_cm) + 1/2 omega . J omega and the
    momenta are constant (Euler's torque-free motion, Goldstein Sec. 5.6),
    while omega itself tumbles. RK4 at 1 ms over 5 s holds them to 1e-9."""
    ac = mw.gull_wing()
    flight = FlightModel(ac, gravity=False)
    x0 = flight.initial_state(velocity_body=(5.0, 1.0, -2.0), omega_body=(0.8, 0.3, 1.5))
    _, xs = flight.rk4(x0, 5.0, 1e-3)
    lay = flight.layout
    zero = np.zeros(len(ac.joint_names))
    s = flight.model.mass_sums(ac.q0, zero, zero)

    def energy(x):
        v, w = x[lay.velocity_body], x[lay.omega_body]
        return 0.5 * s["mass"] * v @ v + v @ np.cross(w, s["first_moment"]) + 0.5 * w @ s["inertia"] @ w

    e0 = energy(xs[0])
    assert max(abs(energy(x) - e0) for x in xs) < 1e-9 * e0
    p0, h0 = inertial_momenta(flight, xs[0])
    p1, h1 = inertial_momenta(flight, xs[-1])
    assert np.linalg.norm(p1 - p0) < 1e-9 * np.linalg.norm(p0)
    assert np.linalg.norm(h1 - h0) < 1e-9 * np.linalg.norm(h0)
    # The body-axis rate changes (tumbling): the test is not trivially static.
    assert np.linalg.norm(xs[-1][lay.omega_body] - xs[0][lay.omega_body]) > 0.1
    assert np.all(xs[:, lay.qdot] == 0.0)
