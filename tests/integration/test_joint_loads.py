"""Generalized actuator forces, power and energy (docs/physics.md section 6)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import morphwing as mw
from morphwing.description.atmosphere import G0
from morphwing.flight import FlightModel, quaternion_to_matrix
from morphwing.flight.loads import EXACT_TERMS
from reference.composition import Composition, lattice_point_forces
from reference.dynamics import element_masses, kinetic_energy


@pytest.fixture(scope="module")
def gull():
    return mw.gull_wing()


def random_state(ac, seed):
    rng = np.random.default_rng(seed)
    nj = len(ac.joint_names)
    return dict(
        q=ac.q0 + 0.3 * rng.normal(size=nj),
        qdot=rng.normal(size=nj),
        qddot=3.0 * rng.normal(size=nj),
        velocity_body=np.array([55.0, 2.0, 3.0]),
        omega_body=0.3 * rng.normal(size=3),
        acceleration_body=rng.normal(size=3),
        angular_acceleration_body=0.3 * rng.normal(size=3),
        attitude=np.array([0.95, 0.1, -0.2, 0.2]),
    )


@pytest.mark.parametrize("aero", ["none", "quasi-steady", "quasi-unsteady"])
def test_terms_sum_to_the_total(gull, aero):
    """docs/physics.md section 6: cm + rotation + coriolis + morph_accel +
    morph_hessian + aero + gravity = Q_j, to round-off."""
    jl = mw.joint_loads(gull, aero=aero, **random_state(gull, 1))
    parts = sum(getattr(jl, t) for t in EXACT_TERMS)
    assert np.abs(parts - jl.total).max() < 1e-12 * np.abs(jl.total).max()
    assert np.abs(jl.aero).max() > 0.0 if aero != "none" else np.all(jl.aero == 0.0)


def test_exact_q_equals_the_lagrangian_along_a_trajectory(gull):
    """docs/physics.md section 6: Q_j = d/dt(dT/dqdot_j) - dT/dq_j - Q_ext,j, with T
    differentiated numerically (partials at fixed body-axis V_f and omega),
    along a simulated free flight under gravity while the wings morph.
    dT/dqdot is exact by central differences (T is quadratic in qdot); the
    time derivative is a fourth-order central difference of the recorded
    dT/dqdot at dt = 1 ms (error ~1e-12), dT/dq a central difference with
    h = 1e-5 (error ~1e-10 relative). Q_ext,j = m g_b . dr_cm,j."""
    ac = gull
    q0 = ac.q0
    amp = np.array([0.4, -0.5, 0.2, 0.3, -0.4, -0.1])
    r = mw.simulate(
        ac,
        None,
        t_end=0.4,
        dt=1e-3,
        output_dt=1e-3,  # every step: the differences are taken along the recorded times
        aero="none",
        commands=lambda t: q0 + amp * math.sin(6.0 * t),
        initial={"velocity_body": [6.0, 0.5, -0.4], "omega_body": [0.4, -0.3, 0.5], "altitude": 100.0},
        progress=False,
    )
    m = element_masses(ac)
    nj = len(ac.joint_names)
    eye = np.eye(nj)

    def momenta(k):
        x = (r.q[k], r.qdot[k], r.velocity_body[k], r.omega_body[k])
        return np.array(
            [
                (
                    kinetic_energy(ac, m, x[0], x[1] + eye[j], x[2], x[3])
                    - kinetic_energy(ac, m, x[0], x[1] - eye[j], x[2], x[3])
                )
                / 2.0
                for j in range(nj)
            ]
        )

    dt = r.time[1] - r.time[0]
    for k in (100, 200, 300):
        p = [momenta(k + s) for s in (-2, -1, 1, 2)]
        p_dot = (p[0] - 8 * p[1] + 8 * p[2] - p[3]) / (12 * dt)
        h = 1e-5
        dT_dq = np.array(
            [
                (
                    kinetic_energy(ac, m, r.q[k] + h * eye[j], r.qdot[k], r.velocity_body[k], r.omega_body[k])
                    - kinetic_energy(
                        ac, m, r.q[k] - h * eye[j], r.qdot[k], r.velocity_body[k], r.omega_body[k]
                    )
                )
                / (2 * h)
                for j in range(nj)
            ]
        )
        q_ext = -r.joint_moment_gravity[k]  # + m g_b . dr_cm,j
        lagrange = p_dot - dT_dq - q_ext
        scale = np.abs(r.joint_moment[k]).max()
        assert np.abs(lagrange - r.joint_moment[k]).max() < 1e-7 * scale, (k, lagrange, r.joint_moment[k])


def _external_power(flight: FlightModel, lattice, x, ev) -> float:
    """Power of gravity, the lattice, drag and thrust at their points (body axes)."""
    lay = flight.layout
    ac = flight.aircraft
    v, w, q, qd = x[lay.velocity_body], x[lay.omega_body], x[lay.q], x[lay.qdot]
    mp_sums = flight.model.mass_sums(q, qd, ev.qddot)
    m, md, mdr = mp_sums["mass"], mp_sums["first_moment"], mp_sums["first_moment_rate"]
    g_b = quaternion_to_matrix(x[lay.attitude]).T @ np.array([0.0, 0.0, G0])
    power = float(g_b @ (m * v + np.cross(w, md) + mdr))  # m g . v_cm
    acc = np.concatenate([ev.accelerations.velocity_dot_body, ev.accelerations.omega_dot_body])
    body, pts0, forces = lattice_point_forces(lattice, ev.aero, acc)
    pos, vel, _ = flight.model.point_kinematics(body, np.ascontiguousarray(pts0), q, qd)
    power += float(np.sum(forces * (v[None, :] + np.cross(w[None, :], pos) + vel)))
    ref = np.asarray(ac.reference.point)
    power += float(ev.drag_force @ (v + np.cross(w, ref)))
    power += float(ev.thrust_force @ (v + np.cross(w, np.asarray(ac.thrust.point))))
    return power


@pytest.mark.parametrize("mode", ["quasi-steady", "quasi-unsteady"])
def test_energy_balance_at_random_morphing_states(gull, mode):
    """docs/physics.md section 6: dT/dt = sum_j Q_j qdot_j + power of the external
    forces at their points (gravity, lattice, drag, thrust), with Vdot_f and
    omegadot from section 3 under the same loads: the flight kernel's
    derivative and Q_j, the point forces of the reference composition at the
    same instant. dT/dt is the central difference of T along the state
    derivative (h = 1e-6 s, error ~1e-9)."""
    ac = gull
    m = element_masses(ac)
    rng = np.random.default_rng(7)
    q0 = ac.q0
    amp = 0.3 * rng.normal(size=6)
    flight = FlightModel(ac, lambda t: q0 + amp * math.sin(4.0 * t), aero=mode, thrust=80.0)
    ref = Composition(flight)
    lay = flight.layout
    for seed in range(3):
        rs = np.random.default_rng(seed)
        x = flight.initial_state(
            velocity_body=(60.0, 1.0, 3.0),
            omega_body=0.2 * rs.normal(size=3),
            attitude=(0.98, 0.05, 0.1, -0.1),
            position_ned=(0.0, 0.0, -500.0),
            q=q0 + 0.2 * rs.normal(size=6),
            qdot=rs.normal(size=6),
        )
        t = 0.3
        qdd = flight.joint_accelerations(t, x[lay.q], x[lay.qdot], x)
        dx, rec, _ = flight.record(t, x, qdd)  # the kernel's derivative and Q_j
        q_j = rec[dict(flight.record_fields())["joint_moment"]]
        _, ev = ref.evaluate(t, x)  # the point forces of the same instant

        def energy(y):
            return kinetic_energy(ac, m, y[lay.q], y[lay.qdot], y[lay.velocity_body], y[lay.omega_body])

        h = 1e-6
        dT = (energy(x + h * dx) - energy(x - h * dx)) / (2 * h)
        balance = float(q_j @ x[lay.qdot]) + _external_power(flight, ref.lattice, x, ev)
        assert dT == pytest.approx(balance, rel=1e-7, abs=1e-6)


def test_energy_over_a_maneuver_equals_actuator_work_plus_gravity_work(gull):
    """The integrated balance (docs/physics.md section 6) in vacuum, at every record:
    T(t) - T(0) = sum_j joint_energy_j(t) + m g (z_cm(t) - z_cm(0)) (NED,
    z down). In free fall gravity does no work on the relative motion, so
    the actuators' work is the kinetic energy of the morphing. The recorded
    joint energy is a trapezoid integral of the recorded power: the residual
    is its O(dt^2) error, so it must fall by ~4 when the records halve
    (1 ms -> 0.5 ms) and stay below 1e-4 of the peak work."""
    ac = gull
    man = mw.Maneuver("f", 1.0, (mw.Command(("left_wing", "right_wing"), "smooth", 0.1, 0.0, 0.4),), None)
    m = element_masses(ac)
    mass = ac.mass_properties().mass
    residuals = []
    for dt in (1e-3, 5e-4):
        r = mw.simulate(
            ac,
            man,
            dt=dt,
            output_dt=dt,  # the trapezoid of the records is the integral under test
            aero="none",
            initial={"velocity_body": [20.0, 0.0, 0.0], "omega_body": [0.0, 0.3, 0.1], "altitude": 200.0},
            progress=False,
        )
        ks = list(range(0, len(r), round(0.01 / dt)))
        energy = np.array(
            [kinetic_energy(ac, m, r.q[k], r.qdot[k], r.velocity_body[k], r.omega_body[k]) for k in ks]
        )
        z_cm = np.array(
            [
                r.position_ned[k, 2]
                + (quaternion_to_matrix(r.attitude[k]) @ ac.mass_properties(r.q[k]).cm_body)[2]
                for k in ks
            ]
        )
        work_actuators = r.joint_energy[ks].sum(axis=1)
        peak = np.abs(work_actuators).max()
        assert peak > 1.0
        residuals.append(
            np.abs(energy - energy[0] - work_actuators - mass * G0 * (z_cm - z_cm[0])).max() / peak
        )
        np.testing.assert_allclose(r.joint_energy, r.joint_energy_drawn - r.joint_energy_returned, atol=1e-9)
        assert r.joint_energy_drawn.min() >= 0.0 and r.joint_energy_returned.min() >= 0.0
    assert residuals[0] < 1e-4
    assert 3.0 < residuals[0] / residuals[1] < 5.0


def _one_hinge(mass=2.0, arm=0.5, with_wing=False):
    data = {
        "name": "hinge",
        "reference": {"area": 1.0, "span": 2.0, "chord": 0.5},
        "body": [
            {"name": "root", "mass": 10.0, "cm": [0, 0, 0], "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]},
            {
                "name": "wing",
                "parent": "root",
                "joint": {"type": "revolute", "axis": [1.0, 0.0, 0.0], "origin": [0.0, 0.0, 0.0]},
                "point_masses": [[mass, 0.0, arm, 0.0]],
            },
        ],
        "surface": [
            {
                "name": "w",
                "body": "wing",
                "sections": [{"le": [0.2, 0.1, 0.0], "chord": 0.5}, {"le": [0.1, 1.0, 0.0], "chord": 0.3}],
                "chordwise": 3,
                "spanwise": 6,
            }
        ],
        "actuator": [{"joint": "wing", "omega": 10.0, "zeta": 0.7}],
    }
    return mw.parse_aircraft(data)


def test_locked_joint_holds_the_static_reaction_by_hand():
    """A hinge along x through O carrying a point mass m at y = L, joints
    locked, level attitude: by hand, gravity's generalized force is
    m g . (s x r) = m g L (z down), so the actuator must supply Q = -m g L;
    the lattice adds -sum_i F_i . (s x x_i) = -sum_i (y_i F_z,i - z_i F_y,i)."""
    ac = _one_hinge(mass=2.0, arm=0.5)
    zero = np.zeros(1)
    common = dict(
        q=zero,
        qdot=zero,
        qddot=zero,
        velocity_body=[30.0, 0.0, 2.0],
        omega_body=[0, 0, 0],
        acceleration_body=[0, 0, 0],
        angular_acceleration_body=[0, 0, 0],
    )
    jl = mw.joint_loads(ac, aero="none", **common)
    assert jl.total[0] == pytest.approx(-2.0 * G0 * 0.5, rel=1e-14)
    with_aero = mw.joint_loads(ac, aero="quasi-steady", density=1.2, **common)
    from reference.aeroloads import LatticeLoads

    ev = LatticeLoads(ac).evaluate(np.array([30.0, 0.0, 2.0]), np.zeros(3), zero, zero, density=1.2)
    x, f = ev.force_points, ev.panel_force
    by_hand = -np.sum(x[:, 1] * f[:, 2] - x[:, 2] * f[:, 1])
    assert with_aero.aero[0] == pytest.approx(by_hand, rel=1e-12)
    assert with_aero.aero[0] > 0.0  # lift (-z) on a right wing pushes the tip up: the actuator resists
    assert with_aero.total[0] == pytest.approx(by_hand - 2.0 * G0 * 0.5, rel=1e-12)


def test_a_hinge_along_x_carries_no_moment_from_a_force_along_x():
    """s x (x - c) is normal to s = x, so a force along x does no virtual work
    in the hinge: its generalized force is exactly zero."""
    ac = _one_hinge()
    rng = np.random.default_rng(0)
    pts = rng.normal(size=(20, 3))
    forces = np.column_stack([rng.normal(size=20) * 100.0, np.zeros(20), np.zeros(20)])
    for q in (0.0, 0.4, -1.1):
        jl = mw.flight.loads.generalized_forces(
            ac,
            np.array([q]),
            np.zeros(1),
            np.zeros(1),
            np.zeros(3),
            np.zeros(3),
            np.zeros(3),
            np.zeros(3),
            np.zeros(3),
            np.ones(20, dtype=np.int64),
            pts,
            forces,
        )
        assert jl.aero[0] == 0.0


def test_the_paper_view_differs_from_the_exact_loads_as_spec_states(gull):
    """docs/physics.md section 6: with Eq. 30 read with dr_e/dq_j, paper - exact =
    Q_Panel-Rate + d(1/2 omega^T J omega)/dq_j; read literally, paper -
    exact = Q_Panel-Rate + sum m (omega x v') . r_j + (omega x m dr_cm +
    m dr_cm') . (omega x dr_cm,j). d(1/2 omega^T J omega)/dq_j by central
    differences of J (h = 1e-6)."""
    st = random_state(gull, 5)
    jl = mw.joint_loads(gull, aero="none", **st)
    model = gull.compile()
    w = st["omega_body"]
    nj = len(gull.joint_names)
    h = 1e-6
    zero = np.zeros(nj)
    d_rot = np.array(
        [
            (
                0.5 * w @ model.mass_sums(st["q"] + h * e, zero, zero)["inertia"] @ w
                - 0.5 * w @ model.mass_sums(st["q"] - h * e, zero, zero)["inertia"] @ w
            )
            / (2 * h)
            for e in np.eye(nj)
        ]
    )
    assert np.abs(jl.paper_minus_exact - (jl.paper_panel_rate + d_rot)).max() < 1e-7 * np.abs(jl.total).max()
    s = model.mass_sums(st["q"], st["qdot"], st["qddot"])
    lhs = np.cross(w, s["first_moment"]) + s["first_moment_rate"]
    literal_extra = np.array([lhs @ np.cross(w, s["cm_jacobian"][:, j]) for j in range(nj)])
    literal = jl.paper_total - jl.paper_mixed + jl.paper_mixed_literal
    expected = jl.paper_panel_rate + 0.5 * jl.coriolis + literal_extra
    assert np.abs((literal - jl.total) - expected).max() < 1e-10 * np.abs(jl.total).max()


def test_dropping_the_hessian_removes_exactly_its_terms(gull):
    """hessian=False (the paper's Eq. 34): morph_hessian and Q_Panel-Rate
    vanish; every other term is unchanged."""
    st = random_state(gull, 2)
    a = mw.joint_loads(gull, aero="none", **st)
    b = mw.joint_loads(gull, aero="none", hessian=False, **st)
    assert np.all(b.morph_hessian == 0.0) and np.all(b.paper_panel_rate == 0.0)
    assert np.abs(a.morph_hessian).max() > 0.0
    np.testing.assert_allclose(b.total, a.total - a.morph_hessian, rtol=0, atol=1e-12)
    for t in ("cm", "rotation", "coriolis", "morph_accel", "gravity"):
        np.testing.assert_array_equal(getattr(a, t), getattr(b, t))


def test_gull_wing_flattening_loads_match_the_papers_findings(gull):
    """docs/physics.md section 7: in trimmed flight only external loads act on the
    joints (aero and gravity; no inertial term), aerodynamic loads dominate
    the actuator moments, Q_Panel-Rate is small beside the peak moment, and
    power flows only while morphing, negative at times."""
    man = mw.Maneuver(
        "f",
        1.2,
        (mw.Command(("left_wing", "right_wing", "left_winglet", "right_winglet"), "step", 0.1, 0.0),),
        mw.TrimSpec(70.0, 1000.0),
    )
    r = mw.simulate(gull, man, dt=0.005, progress=False)
    before = r.time < 0.1
    inertial = sum(
        np.abs(getattr(r, f"joint_moment_{t}")[before]).max()
        for t in ("cm", "rotation", "coriolis", "morph_accel", "morph_hessian")
    )
    assert inertial < 1e-9
    assert np.abs(r.joint_power[before]).max() < 1e-12
    # per-phase energy (the whole run as one phase) = the recorded running integral
    whole = r.phase_records()[0]
    assert whole["phase"] == "all"
    frame = r.energy_by_phase()
    assert list(frame.index.get_level_values("phase").unique()) == ["all"] + [p.name for p in man.phases]
    for j, n in enumerate(gull.joint_names):
        assert whole["energy_drawn_J"][n] == pytest.approx(r.joint_energy_drawn[-1, j], rel=1e-12, abs=1e-12)
        assert whole["energy_returned_J"][n] == pytest.approx(
            r.joint_energy_returned[-1, j], rel=1e-12, abs=1e-12
        )
        assert frame.loc[("all", n), "energy_drawn_J"] == whole["energy_drawn_J"][n]
        assert frame.loc[("all", n), "peak_abs_power_W"] == pytest.approx(np.abs(r.joint_power[:, j]).max())
    names = gull.joint_names
    wing = names.index("left_wing")
    aero_peak = np.abs(r.joint_moment_aero[:, wing]).max()
    for t in ("cm", "rotation", "coriolis", "morph_accel", "morph_hessian", "gravity"):
        assert np.abs(getattr(r, f"joint_moment_{t}")[:, wing]).max() < aero_peak
    peak = np.abs(r.joint_moment).max()
    assert np.abs(r.joint_moment_paper_panel_rate).max() < 0.05 * peak
    assert r.joint_power.min() < 0.0 < r.joint_power.max()


def test_slower_actuators_need_proportionally_less_peak_power(gull):
    """docs/physics.md section 7 (the paper's Figs. 10-11): with the bandwidth halved
    the peak actuator power nearly halves (aerodynamic loads dominate and do
    not depend on the bandwidth), while the energy of the flattening hardly
    changes (the same work against the same loads, done more slowly)."""
    runs = {}
    for scale in (1.0, 0.5):
        man = mw.Maneuver(
            "f",
            2.5,
            (mw.Command(("left_wing", "right_wing", "left_winglet", "right_winglet"), "step", 0.1, 0.0),),
            mw.TrimSpec(70.0, 1000.0),
            omega_scale=scale,
        )
        runs[scale] = mw.simulate(gull, man, dt=0.005, progress=False)
    k = gull.joint_names.index("left_wing")
    ratio = runs[0.5].joint_power[:, k].max() / runs[1.0].joint_power[:, k].max()
    assert 0.4 < ratio < 0.6
    energy = runs[0.5].joint_energy_drawn[-1, k] / runs[1.0].joint_energy_drawn[-1, k]
    assert 0.8 < energy < 1.25


def test_first_order_flight_drops_the_hessian_everywhere(gull):
    """simulate(hessian=False), the paper's Eq. 34: the element accelerations
    keep only sum_k r_k qddot_k, so M4 = -sum m r x (sum_k r_k qddot_k) (from
    the explicit Jacobians) and the loads carry no morph_hessian term; the
    exact run differs while the joints move."""
    man = mw.Maneuver(
        "f", 0.5, (mw.Command(("left_wing", "right_wing"), "step", 0.1, 0.0),), mw.TrimSpec(70.0, 1000.0)
    )
    first = mw.simulate(gull, man, dt=0.005, hessian=False, progress=False)
    exact = mw.simulate(gull, man, dt=0.005, progress=False)
    assert np.all(first.joint_moment_morph_hessian == 0.0)
    assert np.abs(exact.joint_moment_morph_hessian).max() > 0.0
    k = int(np.argmax(np.abs(first.qdot[:, 0])))
    m = element_masses(gull)
    pos, jac, _, _, _ = gull.compile().element_kinematics(first.q[k], first.qdot[k], first.qddot[k])
    acc = np.einsum("ejc,j->ec", jac, first.qddot[k])
    m4 = -np.sum(m[:, None] * np.cross(pos, acc), axis=0)
    np.testing.assert_allclose(first.morphing_moment_m4[k], m4, rtol=1e-10, atol=1e-10)
    assert np.abs(first.morphing_moment_m4[k] - exact.morphing_moment_m4[k]).max() > 1e-6


def test_loads_at_many_instants_in_one_call(gull):
    """joint_loads over arrays of instants equals the loads the flight
    kernel recorded at those states (the same Q_j of docs/physics.md
    section 6, evaluated apart from the run), and one call per instant."""
    man = mw.Maneuver(
        "f",
        0.6,
        (mw.Command(("left_wing", "right_wing"), "step", 0.1, 0.0),),
        mw.TrimSpec(70.0, 1000.0),
    )
    r = mw.simulate(gull, man, progress=False)
    k = np.searchsorted(r.time, [0.05, 0.15, 0.3, 0.45])
    state = dict(
        q=r.q[k],
        qdot=r.qdot[k],
        qddot=r.qddot[k],
        velocity_body=r.velocity_body[k],
        omega_body=r.omega_body[k],
        acceleration_body=r.velocity_dot_body[k],
        angular_acceleration_body=r.omega_dot_body[k],
        attitude=r.attitude[k],
        density=r.density[k],
    )
    many = mw.joint_loads(gull, **state)
    assert many.total.shape == (4, len(gull.joint_names))
    scale = np.abs(r.joint_moment).max()
    np.testing.assert_allclose(many.total, r.joint_moment[k], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(many.aero, r.joint_moment_aero[k], rtol=0, atol=1e-9 * scale)
    one = mw.joint_loads(gull, **{key: v[2] for key, v in state.items()})
    assert one.total.shape == (len(gull.joint_names),)
    np.testing.assert_array_equal(one.total, many.total[2])
    with pytest.raises(mw.InputError, match="the arrays of instants differ in length"):
        mw.joint_loads(gull, **{**state, "qdot": r.qdot[k[:3]]})
    with pytest.raises(
        mw.InputError, match=r"velocity_body = an array of shape \(4, 2\) is invalid: it must be 3 finite"
    ):
        mw.joint_loads(gull, **{**state, "velocity_body": r.velocity_body[k, :2]})
