"""Free flight while morphing: conservation of momentum (docs/physics.md section 6)."""

from __future__ import annotations

import numpy as np
import pytest

import morphwing as mw
from morphwing.flight import FlightModel, inertial_momenta
from morphwing.integrate import rk4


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
    ts, xs = rk4(flight, x0, t_end, dt)
    momenta = [inertial_momenta(flight, x, t) for t, x in zip(ts, xs, strict=True)]
    p0, h0 = momenta[0]
    dp = max(np.linalg.norm(p - p0) for p, _ in momenta) / np.linalg.norm(p0)
    dh = max(np.linalg.norm(h - h0) for _, h in momenta) / np.linalg.norm(h0)
    return dp, dh


def test_momentum_conserved_to_1e8_over_10_s(flight):
    """docs/physics.md section 6: in free flight (no gravity, aero or thrust) while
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
    _, xs = rk4(flight, x0, 5.0, 1e-3)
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


def test_lattice_loads_equal_the_steady_analysis_when_frozen():
    """With the joints still and no rotation, the flight loads are the steady
    vortex-lattice analysis of the posed aircraft (same onset, same lattice)."""
    from reference.aeroloads import LatticeLoads

    ac = mw.gull_wing()
    loads = LatticeLoads(ac)
    q = ac.q0 + np.array([-0.2, 0.1, 0.02, -0.2, 0.1, 0.02])
    op = mw.OperatingPoint(speed=60.0, alpha_deg=2.0, density=1.1)
    ev = loads.evaluate(op.velocity_body, np.zeros(3), q, np.zeros(6), density=1.1)
    force, moment = ev.force, ev.moment
    steady = mw.AeroModel(ac, q=q).analyze(op)
    assert np.allclose(force, steady.force_body, rtol=1e-12, atol=1e-9)
    assert np.allclose(moment, steady.moment_body, rtol=1e-12, atol=1e-9)  # reference point is O


def test_morphing_velocity_enters_the_boundary_condition():
    """Panel motion velocities enter the onset (docs/physics.md section 5): raising the
    wings (qdot > 0 on both wing joints) in forward flight moves the panels
    up, so the air meets them from above and lift drops; lowering them adds
    lift. The symmetric motion leaves no side force, roll or yaw."""
    from reference.aeroloads import LatticeLoads

    ac = mw.gull_wing()
    loads = LatticeLoads(ac)
    q = ac.q0
    names = ac.joint_names
    up = np.array([1.0 if n.endswith("_wing") else 0.0 for n in names])

    def at(qdot):
        ev = loads.evaluate(np.array([60.0, 0.0, 2.0]), np.zeros(3), q, qdot)
        return ev.force, ev.moment

    f_still, _ = at(np.zeros(6))
    f_up, m_up = at(2.0 * up)
    f_down, _ = at(-2.0 * up)
    assert f_up[2] > f_still[2] > f_down[2]  # z down: less lift when raising
    assert abs(f_up[1]) < 1e-9 * abs(f_up[2]) and abs(m_up[0]) < 1e-9 * abs(f_up[2])
    assert abs(m_up[2]) < 1e-9 * abs(f_up[2])


def test_symmetric_morphing_flight_has_no_lateral_motion():
    """A symmetric aircraft in symmetric flight with symmetric morphing (both
    wings and both winglets commanded alike) under vortex-lattice loads and
    gravity stays in its plane of symmetry: side velocity, roll and yaw rates,
    lateral position and the roll and yaw parts of the attitude stay at
    round-off (mirror symmetry of docs/physics.md sections 3 and 5)."""
    ac = mw.gull_wing()
    q0 = ac.q0
    wings = np.array([-0.35 if n.endswith(("_wing", "_winglet")) else 0.0 for n in ac.joint_names])
    wings[[i for i, n in enumerate(ac.joint_names) if n.endswith("_winglet")]] = 0.3
    flight = FlightModel(ac, commands=lambda t: q0 + wings * min(t / 0.3, 1.0) ** 2, aero="quasi-steady")
    x0 = flight.initial_state(velocity_body=(60.0, 0.0, 1.5))
    _, xs = rk4(flight, x0, 0.5, 5e-3)
    lay = flight.layout
    lateral = np.concatenate(
        [
            xs[:, 1:2],
            xs[:, lay.velocity_body][:, 1:2],
            xs[:, lay.omega_body][:, [0, 2]],
            xs[:, lay.attitude][:, [1, 3]],
        ],
        axis=1,
    )
    assert np.abs(lateral).max() < 1e-10
    # ...while the longitudinal motion is far from trivial.
    assert np.abs(xs[:, lay.omega_body][:, 1]).max() > 1e-2
    assert np.allclose(xs[:, lay.q][:, 0], xs[:, lay.q][:, 3], rtol=0, atol=1e-15)
