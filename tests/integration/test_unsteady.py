"""The quasi-unsteady lattice (docs/physics.md section 5)."""

from __future__ import annotations

import numpy as np

import morphwing as mw
from reference.aeroloads import LatticeLoads


def test_gamma_rate_is_the_time_derivative_of_the_linear_system():
    """docs/physics.md section 5: dGamma/dt from A dGamma/dt = bdot - Adot Gamma
    (with the panels morphing, the body accelerating and rotating) equals the
    central difference of the quasi-steady Gamma(t) along the same motion;
    the difference falls as h^2 (second-order difference), so it is the
    difference's error and not a modelling gap."""
    ac = mw.gull_wing()
    unsteady, steady = LatticeLoads(ac, "quasi-unsteady"), LatticeLoads(ac)
    rng = np.random.default_rng(1)
    q0, qd, qdd = ac.q0, rng.normal(size=6), 5.0 * rng.normal(size=6)
    v0, w0 = np.array([60.0, 1.0, 3.0]), np.array([0.1, -0.2, 0.05])
    vd, wd = np.array([1.0, -0.5, 2.0]), np.array([0.3, 0.2, -0.1])

    def gamma(t):
        q = q0 + qd * t + 0.5 * qdd * t * t
        return steady.evaluate(v0 + vd * t, w0 + wd * t, q, qd + qdd * t).gamma

    exact = unsteady.gamma_rate(v0, w0, q0, qd, qdd, vd, wd)
    errs = [
        np.abs((gamma(h) - gamma(-h)) / (2 * h) - exact).max() / np.abs(exact).max() for h in (1e-3, 1e-4)
    ]
    assert errs[1] < 1e-7
    assert 50.0 < errs[0] / errs[1] < 150.0  # h^2


def _plate(aspect_ratio: float, chordwise: int) -> mw.Aircraft:
    b = aspect_ratio
    return mw.parse_aircraft(
        {
            "name": "plate",
            "reference": {"area": b, "span": b, "chord": 1.0},
            "body": [
                {"name": "b", "mass": 1.0, "cm": [0, 0, 0], "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}
            ],
            "surface": [
                {
                    "name": "w",
                    "body": "b",
                    "sections": [{"le": [0, -b / 2, 0], "chord": 1.0}, {"le": [0, b / 2, 0], "chord": 1.0}],
                    "chordwise": chordwise,
                    "spanwise": int(2 * b),
                    "spacing": "cosine",
                }
            ],
        }
    )


def test_plunge_apparent_mass_tends_to_the_thin_airfoil_value():
    """Analytic 2D limit of this model: a flat plate of chord c plunging with
    acceleration hddot has the quasi-steady thin-airfoil loading
    gamma(x) = 2 hdot sqrt((c - x)/x) (total Gamma = pi c hdot), and the
    unsteady pressure rho d(dphi)/dt integrates to
    rho hddot int_0^c int_0^x gamma = rho hddot 2 c^2 B(1/2, 5/2) =
    (3 pi / 4) rho c^2 hddot per unit span (Katz and Plotkin's lumped-vortex
    pressure term with a steady wake). The lattice's d(force_z)/d(wdot) per
    unit span, extrapolated in 1/AR from AR 40 and 80 (the finite-wing
    reduction is first order in 1/AR), approaches it as the chordwise panels
    are refined; the residual is the first-order error of lumping dphi at
    the panels (about 1/(3 N) relative), so 16 panels must be within 2.5 %
    and closer than 8."""
    target = 3.0 * np.pi / 4.0
    errors = []
    for nc in (8, 16):
        per_span = []
        for ar in (40.0, 80.0):
            ev = LatticeLoads(_plate(ar, nc), "quasi-unsteady").evaluate(
                np.array([30.0, 0.0, 0.0]), np.zeros(3), np.zeros(0), np.zeros(0), np.zeros(0), 1.0
            )
            assert ev.load_matrix is not None
            per_span.append(-ev.load_matrix[2, 2] / ar)  # opposes the acceleration
        errors.append(abs((2 * per_span[1] - per_span[0]) / target - 1.0))
    assert errors[1] < 0.025 and errors[1] < errors[0]


def test_quasi_unsteady_flight_differs_only_while_morphing_or_accelerating():
    """In trimmed flight (nothing accelerates) the two modes are the same
    model; during a flattening the unsteady term changes the loads, but by
    a small fraction of the weight (the apparent mass is ~1 kg of 50)."""
    ac = mw.gull_wing()
    man = mw.Maneuver(
        "f",
        0.6,
        (mw.Command(("left_wing", "right_wing"), "step", 0.2, 0.0),),
        mw.TrimSpec(70.0, 1000.0),
    )
    a = mw.simulate(ac, man, dt=0.01, progress=False)
    b = mw.simulate(ac, man, dt=0.01, aero="quasi-unsteady", progress=False)
    before = a.time < 0.2
    np.testing.assert_allclose(b.aero_force_body[before], a.aero_force_body[before], rtol=1e-9, atol=1e-9)
    diff = np.abs(b.aero_force_body[~before] - a.aero_force_body[~before]).max()
    weight = ac.mass_properties().mass * 9.80665
    assert 1e-4 * weight < diff < 0.2 * weight


def test_unchanged_shape_superposition_equals_the_full_solve():
    """docs/physics.md section 5 is linear in the onset: while the panels stay put
    in body axes (q bitwise unchanged) the lattice is not rebuilt and the
    onset -(V_f + omega x x + sum_j x_j qdot_j) is a superposition of
    6 + n_joints unit solutions; it equals the assembled-and-factored solve
    to round-off (1e-12 relative), morphing rates included."""
    ac = mw.gull_wing()
    fast = LatticeLoads(ac)
    rng = np.random.default_rng(4)
    q = ac.q0 + 0.2 * rng.normal(size=6)
    fast.evaluate(np.array([60.0, 0, 3.0]), np.zeros(3), q, np.zeros(6))  # builds and caches the lattice
    for _ in range(3):
        v, w, qd = (
            np.array([55.0, 2.0, 4.0]) + rng.normal(size=3),
            0.3 * rng.normal(size=3),
            rng.normal(size=6),
        )
        a = fast.evaluate(v, w, q, qd, density=1.1)
        b = LatticeLoads(ac).evaluate(v, w, q, qd, density=1.1)  # fresh: full path
        assert fast._cache is not None and fast._cache["basis"] is not None
        scale = np.abs(b.panel_force).max()
        assert np.abs(a.panel_force - b.panel_force).max() < 1e-12 * scale
        assert np.abs(a.gamma - b.gamma).max() < 1e-12 * np.abs(b.gamma).max()
        np.testing.assert_allclose(a.moment, b.moment, rtol=1e-11, atol=1e-11 * scale)


def test_shape_tolerance_reuses_the_lattice_within_1e_10():
    """A joint motion below shape_tolerance (1e-12 rad) moves the panels by
    ~1e-12 m: reusing the cached lattice changes every panel force by less
    than 1e-10 of the largest (docs/physics.md section 5's solve is smooth in the
    geometry: ~1e-12 per 1e-12 rad on this mesh), and a motion above it
    rebuilds the lattice."""
    ac = mw.gull_wing()
    loads = LatticeLoads(ac)
    q = ac.q0.copy()
    v, w, qd = np.array([60.0, 1.0, 3.0]), np.array([0.1, 0.2, 0.0]), np.full(6, 0.3)
    loads.evaluate(v, w, q, qd)
    cached = loads._cache
    near = loads.evaluate(v, w, q + 5e-13, qd)
    assert loads._cache is cached  # reused
    exact = LatticeLoads(ac, reuse=False).evaluate(v, w, q + 5e-13, qd)
    assert np.abs(near.panel_force - exact.panel_force).max() < 1e-10 * np.abs(exact.panel_force).max()
    loads.evaluate(v, w, q + 2e-12, qd)
    assert loads._cache is not cached  # rebuilt
