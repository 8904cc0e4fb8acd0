"""Stability derivatives, linear models and modes (morphwing.flight.stability)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import morphwing as mw
from conftest import REPO
from morphwing.flight import euler_to_quaternion, quaternion_to_euler, quaternion_to_matrix

COEFS = ("CL", "CD", "CY", "Cl", "Cm", "Cn")


def _coefficients(r: mw.SteadyResult) -> np.ndarray:
    return np.array([r.CL, r.CD_i, r.CY, r.Cl, r.Cm, r.Cn])


def _op_from_velocity(v: np.ndarray, rates, density: float) -> mw.OperatingPoint:
    speed = float(np.linalg.norm(v))
    return mw.OperatingPoint(
        speed=speed,
        alpha_deg=math.degrees(math.atan2(v[2], v[0])),
        beta_deg=math.degrees(math.asin(v[1] / speed)),
        rates=tuple(rates),
        density=density,
    )


@pytest.fixture(scope="module")
def gull():
    return mw.gull_wing()


@pytest.fixture(scope="module")
def gull_trim(gull):
    return mw.trim(gull, 70.0, 1000.0)


@pytest.fixture(scope="module")
def gull_linear(gull, gull_trim):
    return mw.linearize(gull, gull_trim)


@pytest.mark.parametrize("which", ["gull-wing", "simple-wing"])
def test_derivatives_equal_central_differences_of_analyze(which, gull):
    """Reference: the derivatives are the exact derivatives of the lattice's
    coefficients, so central differences of ``analyze`` (step 1e-4, error
    ~1e-8 relative) must agree to 1e-6 of each column's largest entry. The
    simple wing's reference point is 0.5 m behind O, so its rate derivatives
    (about the reference point, at the reference point's velocity) are
    compared with analyses whose velocity of O is V_ref - omega x x_ref."""
    ac = gull if which == "gull-wing" else mw.load_aircraft(REPO / "examples" / "simple_wing.toml")
    op = mw.OperatingPoint(speed=40.0, alpha_deg=4.0, beta_deg=3.0, density=1.1)
    sd = mw.stability_derivatives(ac, op)
    model = mw.AeroModel(ac)
    ref = ac.reference
    xref = np.asarray(ref.point)
    h = 1e-4
    for var in ("alpha", "beta", "p", "q", "r"):
        vals = []
        for s in (1.0, -1.0):
            if var in ("alpha", "beta"):
                kw = {"alpha_deg": op.alpha_deg, "beta_deg": op.beta_deg}
                kw[f"{var}_deg"] += math.degrees(s * h)
                p = mw.OperatingPoint(speed=op.speed, density=op.density, **kw)
            else:
                k = "pqr".index(var)
                w = np.zeros(3)
                w[k] = s * h * 2 * op.speed / (ref.chord if var == "q" else ref.span)
                p = _op_from_velocity(op.velocity_body - np.cross(w, xref), w, op.density)
            r = model.analyze(p)
            if var in ("alpha", "beta"):
                vals.append(_coefficients(r))
            else:  # lift and drag on the reference point's velocity, which stays
                f, mom = r.force_body, r.moment_body
                qs = op.dynamic_pressure * ref.area
                a = math.radians(op.alpha_deg)
                lift = np.array([math.sin(a), 0.0, -math.cos(a)])
                vhat = op.velocity_body / op.speed
                vals.append(
                    np.array(
                        [f @ lift, -f @ vhat, f[1], mom[0] / ref.span, mom[1] / ref.chord, mom[2] / ref.span]
                    )
                    / qs
                )
        fd = (vals[0] - vals[1]) / (2 * h)
        exact = np.array([sd[f"{c}_{var}"] for c in COEFS])
        assert np.abs(exact - fd).max() <= 1e-6 * np.abs(exact).max(), var


def test_control_derivatives_converge(gull):
    """Reference: central differences converge to the derivative; the
    Richardson-extrapolated control derivatives at h = 2e-3 agree with a
    plain central difference at h = 2e-5 (truncation ~1e-10, round-off
    ~1e-9) to 1e-6 of the largest entry."""
    op = mw.OperatingPoint(speed=70.0, alpha_deg=2.0, density=1.11)
    sd = mw.stability_derivatives(gull, op)
    q0 = gull.q0
    h = 2e-5
    for j, name in enumerate(gull.joint_names):
        vals = []
        for s in (1.0, -1.0):
            q = q0.copy()
            q[j] += s * h
            vals.append(_coefficients(mw.AeroModel(gull, q=q).analyze(op)))
        fd = (vals[0] - vals[1]) / (2 * h)
        exact = np.array([sd[f"{c}_{name}"] for c in COEFS])
        assert np.abs(exact - fd).max() <= 1e-6 * np.abs(exact).max(), name


def test_neutral_point_and_stability_axes(gull):
    """References: (1) the pitching moment about the neutral point does not
    change with alpha (its definition): d/dalpha of (M_ref + (r_ref - r_np) x
    F)_y from central differences of ``analyze`` vanishes to 1e-6 of
    Cm_alpha; (2) a rotation about the stability x axis (omega = p_s (cos a,
    0, sin a)) rolls the aircraft about that axis: central differences of
    the stability-axis rolling moment give Cl_s_p_s."""
    op = mw.OperatingPoint(speed=70.0, alpha_deg=5.0, density=1.11)
    sd = mw.stability_derivatives(gull, op)
    ref = gull.reference
    model = mw.AeroModel(gull)
    d = np.asarray(ref.point) - sd.neutral_point
    h = 1e-4
    m = []
    for s in (1.0, -1.0):
        r = model.analyze(mw.OperatingPoint(speed=70.0, alpha_deg=5.0 + math.degrees(s * h), density=1.11))
        m.append(
            (r.moment_body + np.cross(d, r.force_body))[1] / (op.dynamic_pressure * ref.area * ref.chord)
        )
    assert abs((m[0] - m[1]) / (2 * h)) <= 1e-6 * abs(sd["Cm_alpha"])
    assert sd.static_margin == pytest.approx((sd.cm_body[0] - sd.neutral_point[0]) / ref.chord)
    assert sd["Cm_alpha"] < 0 and sd.neutral_point[0] < sd.cm_body[0]  # stable: the point aft of the CM
    a = math.radians(op.alpha_deg)
    axis = np.array([math.cos(a), 0.0, math.sin(a)])
    roll = []
    for s in (1.0, -1.0):
        w = s * h * 2 * op.speed / ref.span * axis
        r = model.analyze(mw.OperatingPoint(speed=70.0, alpha_deg=5.0, density=1.11, rates=tuple(w)))
        roll.append(r.moment_body @ axis / (op.dynamic_pressure * ref.area * ref.span))
    assert sd.stability_axis["Cl_s_p_s"] == pytest.approx((roll[0] - roll[1]) / (2 * h), rel=1e-6)


def test_euler_quaternion_round_trip():
    """Reference: the Euler 3-2-1 angles and their quaternion are inverse maps,
    and the quaternion's matrix is R_z(psi) R_y(theta) R_x(phi) (body to NED)."""
    e = np.array([0.3, -0.2, 1.1])
    quat = euler_to_quaternion(*e)
    assert np.allclose(quaternion_to_euler(quat), e, atol=1e-14)
    many = np.array([quat, euler_to_quaternion(-0.4, 0.7, -2.0)])
    assert np.allclose(quaternion_to_euler(many), [e, [-0.4, 0.7, -2.0]], atol=1e-14)
    f, t, p = e
    rx = np.array([[1, 0, 0], [0, math.cos(f), -math.sin(f)], [0, math.sin(f), math.cos(f)]])
    ry = np.array([[math.cos(t), 0, math.sin(t)], [0, 1, 0], [-math.sin(t), 0, math.cos(t)]])
    rz = np.array([[math.cos(p), -math.sin(p), 0], [math.sin(p), math.cos(p), 0], [0, 0, 1]])
    assert np.allclose(quaternion_to_matrix(quat), rz @ ry @ rx, atol=1e-14)


# Nelson, R. C., "Flight Stability and Automatic Control", 2nd ed. (1998): the
# Navion at sea level, u0 = 176 ft/s, W = 2750 lb, Ix 1048, Iy 3000, Iz 3530
# slug ft^2; dimensional derivatives (per unit mass or inertia) and the
# eigenvalues the book prints for them (longitudinal: ch. 4; lateral: ch. 5).
NAVION = {
    "Xu": -0.045, "Xw": 0.036, "Zu": -0.369, "Zw": -2.02, "Mu": 0.0, "Mw": -0.05, "Mwdot": -0.0051,
    "Mq": -2.05, "Ybeta": -45.72, "Lbeta": -15.98, "Lp": -8.4, "Lr": 2.19, "Nbeta": 4.49, "Np": -0.35,
    "Nr": -0.76,
}  # fmt: skip
NAVION_EIGENVALUES = {
    "short period": complex(-2.51, 2.59),
    "phugoid": complex(-0.017, 0.213),
    "roll subsidence": complex(-8.435, 0.0),
    "Dutch roll": complex(-0.487, 2.335),
    "spiral": complex(-0.0087, 0.0),
}


def test_navion_modes_from_the_whole_flight_model():
    """Reference: Nelson (1998), the Navion's longitudinal and lateral modes
    (table above). The aircraft is one rigid body flown by the nonlinear
    flight model, its aerodynamics the book's derivative model given as
    external loads (the M_wdot term with wdot from the Z equation, which
    holds no wdot); ``linearize`` + ``modes`` must find and name the book's
    five modes: within 1 % of |lambda| (the spiral, printed to two digits,
    within 3 %)."""
    ft, slugft2, g = 0.3048, 1.3558179483314004, 9.80665
    n = NAVION
    m = 2750 * 0.45359237
    ix, iy, iz = 1048 * slugft2, 3000 * slugft2, 3530 * slugft2
    u0 = 176 * ft
    wing = mw.Surface(
        "wing",
        (mw.Section((0, 0, 0), 5.7 * ft), mw.Section((0, 16.7 * ft, 0), 5.7 * ft)),
        chordwise=1,
        spanwise=2,
        mirror=True,
    )
    body = mw.Body("airframe", mass=m, cm=(0, 0, 0), inertia=((ix, 0, 0), (0, iy, 0), (0, 0, iz)))
    ac = mw.Aircraft("navion", mw.Reference(184 * ft**2, 33.4 * ft, 5.7 * ft), (wing,), bodies=(body,))

    def loads(t, x, q, qd):
        u, v, w = x[7:10]
        p, qq, r = x[10:13]
        g_b = quaternion_to_matrix(x[3:7]).T @ np.array([0.0, 0.0, g])
        beta = v / u0
        fx = m * (n["Xu"] * (u - u0) + n["Xw"] * w)
        fz = m * (n["Zu"] * (u - u0) + n["Zw"] * w) - m * g  # lift carries the weight at trim
        wdot = fz / m + g_b[2] - (p * v - qq * u)
        my = iy * (n["Mu"] * (u - u0) + n["Mw"] / ft * w + n["Mwdot"] / ft * wdot + n["Mq"] * qq)
        fy = m * n["Ybeta"] * ft * beta
        mx = ix * (n["Lbeta"] * beta + n["Lp"] * p + n["Lr"] * r)
        mz = iz * (n["Nbeta"] * beta + n["Np"] * p + n["Nr"] * r)
        return np.array([fx, fy, fz]), np.array([mx, my, mz])

    lm = mw.linearize(ac, {"velocity_body": [u0, 0.0, 0.0]}, aero="none", loads=loads)
    assert np.abs(lm.residual).max() < 1e-12
    for name, lam in NAVION_EIGENVALUES.items():
        got = lm.mode(name).eigenvalue
        tol = 0.03 if name == "spiral" else 0.01
        assert abs(got - lam) <= tol * abs(lam), (name, got, lam)
    assert lm.mode("heading").eigenvalue == 0


def test_gull_wing_actuator_modes_and_trim_residual(gull, gull_linear, gull_trim):
    """References: docs/physics.md section 4 (each joint follows pdot = -2 zeta w p -
    w^2 (q - q_c), whatever the loads): each joint contributes the roots
    -zeta w +- i w sqrt(1 - zeta^2), named for it, and its command enters
    qddot with w^2; the trim is an equilibrium of the linearized model (its
    state derivative below 1e-9); the outputs at the point are docs/physics.md
    section 6's actuator loads at the trim."""
    lm = gull_linear
    assert np.abs(lm.residual).max() < 1e-9
    act = {a.joint: a for a in gull.actuators}
    for j in gull.joint_names:
        mode = lm.mode(f"actuator {j}")
        w, z = act[j].omega, act[j].zeta
        assert mode.eigenvalue == pytest.approx(complex(-z * w, w * math.sqrt(1 - z * z)), rel=1e-9)
        k = lm.index(f"qdot_{j}")
        assert lm.B[k, lm.input_names.index(f"q_command_{j}")] == pytest.approx(w * w, rel=1e-9)
    names = {m.name for m in lm.modes()}
    assert {"short period", "phugoid", "roll subsidence", "Dutch roll", "spiral", "heading"} <= names
    ss = lm.to_scipy()
    assert ss.A.shape == (21, 21) and ss.B.shape == (21, 7) and ss.D.shape == (len(lm.output_names), 7)
    # The outputs at the point are the actuator loads of docs/physics.md section 6 at the trim.
    nj = len(gull.joint_names)
    jl = mw.joint_loads(
        gull, q=gull_trim.q, qdot=np.zeros(nj), qddot=np.zeros(nj), velocity_body=gull_trim.velocity_body,
        omega_body=[0, 0, 0], acceleration_body=[0, 0, 0], angular_acceleration_body=[0, 0, 0],
        attitude=gull_trim.attitude, density=gull_trim.density,
    )  # fmt: skip
    rows = [lm.output_names.index(f"joint_moment_{j}") for j in gull.joint_names]
    assert np.allclose(lm.y0[rows], jl.total, rtol=1e-6, atol=1e-9 * np.abs(jl.total).max())


def test_jacobian_steps_converge(gull, gull_trim):
    """Reference: a central difference's error is c h^2 + O(h^4): halving the
    step divides the change between successive differences by 4 (to 20 %)
    in the columns where the model is not quadratic (attitude, v, w, the
    shape), and the model's own error estimate stays below 1e-6."""
    from morphwing.flight.stability import _Plant

    plant = _Plant(
        gull, gull_trim, aero="quasi-steady", commands="inputs", position=False, gravity=True,
        loads=None, density=None,
    )  # fmt: skip
    hz, _ = plant.steps()
    for name in ("phi", "theta", "w", "q_left_winglet"):
        k = plant.state_names.index(name)
        diffs = []
        for f in (4.0, 2.0, 1.0):
            z = plant.z0.copy()
            z[k] += f * hz[k]
            fp, _ = plant(z, plant.u0)
            z[k] -= 2 * f * hz[k]
            fm, _ = plant(z, plant.u0)
            diffs.append((fp - fm) / (2 * f * hz[k]))
        e1 = np.abs(diffs[0] - diffs[1]).max()
        e2 = np.abs(diffs[1] - diffs[2]).max()
        assert 3.2 < e1 / e2 < 4.8, name
    lm = mw.linearize(gull, gull_trim)
    assert lm.jacobian_error < 1e-6


def _modal_exponent(lm, mode, result, z0) -> complex:
    """The exponent of the modal coordinate of ``mode`` in a response."""
    names = lm.state_names
    e = quaternion_to_euler(result.attitude)
    z = np.column_stack([result.position_ned, e, result.velocity_body, result.omega_body])
    dz = z - z0[: len(names)]
    lam, vec = np.linalg.eig(lm.A)
    k = int(np.argmin(np.abs(lam - mode.eigenvalue)))
    left = np.linalg.inv(vec)[k]  # left eigenvector, left @ vec[:, k] = 1
    eta = dz @ left
    t = result.time
    keep = np.abs(eta) > 0
    log_a = np.log(np.abs(eta[keep]))
    phase = np.unwrap(np.angle(eta[keep]))
    re = np.polyfit(t[keep], log_a, 1)[0]
    im = np.polyfit(t[keep], phase, 1)[0]
    return complex(re, abs(im))


@pytest.mark.parametrize(
    ("name", "t_end"),
    [
        ("short period", 2.0),
        ("phugoid", 70.0),
        ("roll subsidence", 2.0),
        ("Dutch roll", 4.0),
        ("spiral", 20.0),
    ],
)
def test_linear_modes_match_the_nonlinear_flight(gull, gull_trim, name, t_end):
    """Reference: the linearization's definition. Started from the trim plus
    a small displacement along one mode (1e-4 of its shape; shape frozen,
    the rigid states only), the nonlinear ``simulate`` follows that mode
    alone: the modal coordinate's growth and frequency, fitted over a few
    periods or time constants, equal the eigenvalue to 1 % of |lambda|. The
    position is in the model (the ISA density changes with the altitude the
    phugoid trades for speed)."""
    lm = mw.linearize(gull, gull_trim, commands="frozen", position=True)
    mode = lm.mode(name)
    lam, vec = np.linalg.eig(lm.A)
    k = int(np.argmin(np.abs(lam - mode.eigenvalue)))
    v = vec[:, k] / np.abs(vec[:, k]).max()
    scale = np.array([70, 70, 70, 1, 1, 1, 70, 70, 70, 1, 1, 1]) * 1e-4
    v = v / np.abs(v / scale).max()
    dz = v.real  # the real part excites the conjugate pair alike
    z0 = lm.x0
    z = z0 + dz
    r = mw.simulate(
        gull,
        None,
        t_end=t_end,
        trim=gull_trim,
        initial={
            "position_ned": z[0:3],
            "attitude": euler_to_quaternion(*z[3:6]),
            "velocity_body": z[6:9],
            "omega_body": z[9:12],
        },
        progress=False,
    )
    got = _modal_exponent(lm, mode, r, z0)
    assert abs(got - mode.eigenvalue) <= 0.01 * abs(mode.eigenvalue), (got, mode.eigenvalue)


def test_phugoid_period_matches_the_flattening(gull_linear):
    """Reference: the flattening maneuver (docs/paper-reproduction.md) leaves
    the gull-wing, back in its gull shape from 21 s, in a phugoid of about
    33 s; a damped sinusoid fitted to its airspeed over 25-60 s has the
    linear model's phugoid period to 3 %."""
    from scipy.optimize import curve_fit

    r = mw.simulate(mw.gull_wing(), "flatten", progress=False)
    keep = r.time >= 25.0
    t, v = r.time[keep], r.airspeed[keep]
    ph = gull_linear.mode("phugoid")

    def wave(t, c, a, s, w, f):
        return c + a * np.exp(s * (t - 25.0)) * np.cos(w * (t - 25.0) + f)

    guess = (v.mean(), (v.max() - v.min()) / 2, 0.0, ph.eigenvalue.imag, 0.0)
    best = None
    for f0 in np.linspace(-math.pi, math.pi, 8, endpoint=False):
        try:
            p, _ = curve_fit(wave, t, v, p0=(*guess[:4], f0), maxfev=20000)
        except RuntimeError:
            continue
        err = float(np.sum((wave(t, *p) - v) ** 2))
        if best is None or err < best[0]:
            best = (err, p)
    assert best is not None
    period = 2 * math.pi / abs(best[1][3])
    assert period == pytest.approx(ph.period, rel=0.03)


def test_modes_along_a_path(gull, gull_linear):
    """References: the first shape of a path starting at the trim's shape is
    the trim itself (same eigenvalues as ``linearize`` at it); the
    actuator modes do not depend on the shape (docs/physics.md section 4)."""
    q0 = gull.q0
    names = gull.joint_names
    path = {j: np.linspace(q0[names.index(j)], 0.0, 3) for j in ("left_wing", "right_wing")}
    along = mw.modes_along(gull, path, speed=70.0, altitude=1000.0, progress=False)
    assert not along.failures and along.coordinate_name == "q_left_wing" and along.coordinate_unit == "rad"
    assert along.eigenvalues("phugoid")[0] == pytest.approx(gull_linear.mode("phugoid").eigenvalue, rel=1e-6)
    # Each shape's trim (trim(q=shape)) is an equilibrium of its linear model.
    assert all(np.abs(m.residual).max() < 1e-9 for m in along.models)
    act = along.eigenvalues("actuator left_wing")
    assert np.allclose(act, act[0], rtol=1e-9)
    assert "heading" not in along.mode_names() and "heading" in along.mode_names(neutral=True)
    fig = along.plot()
    assert len(fig.axes) >= 3
    fixed = mw.modes_along(gull, path, speed=70.0, altitude=1000.0, retrim=False, progress=False)
    assert fixed.models[0] is not None and not fixed.retrimmed
    assert np.abs(fixed.models[-1].residual).max() > 1e-3  # another shape is no equilibrium of the first trim


def test_stability_bad_input(gull, gull_trim):
    """Bad input names the value and the rule."""
    with pytest.raises(mw.InputError, match="alpha_deg = 25"):
        mw.stability_derivatives(gull, mw.OperatingPoint(speed=70.0, alpha_deg=25.0))
    q = gull.q0.copy()
    q[0] = math.radians(120.0)
    with pytest.raises(mw.InputError, match=r"q\['left_wing'\] = 120 deg lies outside"):
        mw.stability_derivatives(gull, mw.OperatingPoint(speed=70.0), q=q)
    with pytest.raises(mw.InputError, match="commands = 'held' is invalid"):
        mw.linearize(gull, gull_trim, commands="held")
    with pytest.raises(mw.InputError, match="unknown keys"):
        mw.linearize(gull, {"velocity_body": [70, 0, 0], "speed": 70})
    with pytest.raises(mw.InputError, match=r"state_or_trim\['thrust'\] = 'a lot'"):
        mw.linearize(gull, {"velocity_body": [70, 0, 0], "thrust": "a lot"})
    with pytest.raises(mw.InputError, match=r"state_or_trim\['q'\] = \['a'\]"):
        mw.linearize(gull, {"velocity_body": [70, 0, 0], "q": ["a"]})
    with pytest.raises(mw.InputError, match="commands='frozen' the shape is held"):
        mw.linearize(gull, {"velocity_body": [70, 0, 0], "qdot": [0.1] * 6}, commands="frozen")
    with pytest.raises(mw.InputError, match="state: only without retrim"):
        mw.modes_along(gull, {"left_wing": [gull.q0[0]]}, speed=70.0, state=gull_trim)
    with pytest.raises(mw.InputError, match=r"path shape 1\['left_wing'\] = 120 deg"):
        mw.modes_along(gull, {"left_wing": [q0 := gull.q0[0], math.radians(120.0)]}, speed=70.0)
    assert q0 > 0
    with pytest.raises(mw.TrimError, match="5 m/s"):
        mw.modes_along(gull, {"left_wing": [gull.q0[0]]}, speed=5.0, retrim=False)
    from dataclasses import replace

    bare = replace(gull, actuators=())
    with pytest.raises(mw.ConfigError, match="actuator"):
        mw.linearize(bare, gull_trim)
    assert mw.linearize(bare, gull_trim, commands="frozen").state_names[-1] == "r"


def test_actuator_modes_near_a_flight_mode_keep_their_names(gull, gull_trim):
    """Reference: docs/physics.md section 4. Ruddervon actuators tuned close to the
    short period (w 6 rad/s, zeta 0.2: roots -1.2 +- 5.88i beside the short
    period's -1.47 +- 4.79i) keep their own roots and names; the short period
    is the same as with the shipped actuators (the flight block does not
    depend on the actuators)."""
    from dataclasses import replace

    acts = tuple(replace(a, omega=6.0, zeta=0.2) if "ruddervon" in a.joint else a for a in gull.actuators)
    ac = replace(gull, actuators=acts)
    lm = mw.linearize(ac, gull_trim)
    sp = mw.linearize(gull, gull_trim, commands="frozen").mode("short period").eigenvalue
    assert lm.mode("short period").eigenvalue == pytest.approx(sp, rel=1e-9)
    for side in ("left", "right"):
        lam = lm.mode(f"actuator {side}_ruddervon").eigenvalue
        assert lam == pytest.approx(complex(-1.2, 6.0 * math.sqrt(1 - 0.04)), rel=1e-9)
    assert sum(m.name.startswith("actuator") for m in lm.modes()) == len(gull.joint_names)


def test_neutral_modes_with_the_position(gull, gull_trim):
    """Reference: the north and east position enter no equation of motion
    (zero columns of A), and neither does the heading without them; the
    altitude enters only through the ISA density, and at held thrust a
    level trim has neighbours at other altitudes and speeds. So each of
    heading, north, east and altitude gives one zero root, named for it,
    with or without the density's dependence on the altitude."""
    for density in (None, gull_trim.density):
        lm = mw.linearize(gull, gull_trim, commands="frozen", position=True, density=density)
        names = [m.name for m in lm.modes()]
        for name in ("heading", "position north", "position east", "altitude"):
            assert names.count(name) == 1, names
            assert abs(lm.mode(name).eigenvalue) < 1e-9
        assert {"short period", "phugoid", "roll subsidence", "Dutch roll", "spiral"} <= set(names)


def test_rate_derivatives_and_control_derivatives_about_a_reference_point_off_o():
    """Reference: the derivatives are taken at one flight condition, the
    reference point's velocity and rotation; with rates and the reference
    point 0.5 m behind O the coefficients equal ``analyze`` at the velocity
    of O, V_ref - omega x x_ref, and the control derivatives of a joint equal
    central differences of such analyses (to 1e-6)."""
    wing = mw.Surface(
        "wing",
        (mw.Section((0.0, 0.05, 0.0), 1.0, 2.0), mw.Section((-0.2, 3.0, 0.0), 0.6, 2.0)),
        chordwise=4,
        spanwise=8,
        mirror=True,
    )
    fus = mw.Body("fuselage", mass=10.0, cm=(0.0, 0.0, 0.0), inertia=((1, 0, 0), (0, 2, 0), (0, 0, 2.5)))
    flap = mw.Body(
        "tail",
        parent="fuselage",
        joint=mw.Joint("revolute", (0.0, 1.0, 0.0), (-2.0, 0.0, 0.0)),
        mass=1.0,
        cm=(-2.2, 0.0, 0.0),
        inertia=((0.1, 0, 0), (0, 0.1, 0), (0, 0, 0.1)),
    )
    tail = mw.Surface(
        "tail", (mw.Section((-2.0, 0.0, 0.0), 0.5), mw.Section((-2.1, 0.8, 0.0), 0.4)), chordwise=2,
        spanwise=4, mirror=True, body="tail",
    )  # fmt: skip
    ac = mw.Aircraft(
        "offset", mw.Reference(5.0, 6.0, 0.8, (-0.5, 0.0, 0.0)), (wing, tail), bodies=(fus, flap)
    )
    op = mw.OperatingPoint(speed=30.0, alpha_deg=3.0, beta_deg=1.0, rates=(0.5, 0.3, 0.2), density=1.2)
    sd = mw.stability_derivatives(ac, op)
    xref = np.array([-0.5, 0.0, 0.0])
    w = np.asarray(op.rates)
    op_o = _op_from_velocity(op.velocity_body - np.cross(w, xref), w, op.density)
    ref = ac.reference
    qs = op.dynamic_pressure * ref.area
    a = math.radians(op.alpha_deg)
    lift, vhat = np.array([math.sin(a), 0.0, -math.cos(a)]), op.velocity_body / op.speed

    def coefs(q):
        r = mw.AeroModel(ac, q=np.array([q])).analyze(op_o)
        f, m = r.force_body, r.moment_body
        return np.array([f @ lift, -f @ vhat, f[1], m[0] / ref.span, m[1] / ref.chord, m[2] / ref.span]) / qs

    c0 = coefs(0.0)
    assert np.allclose([sd.coefficients[c] for c in COEFS], c0, rtol=1e-12, atol=1e-14)
    h = 1e-5
    fd = (coefs(h) - coefs(-h)) / (2 * h)
    exact = np.array([sd[f"{c}_tail"] for c in COEFS])
    assert np.abs(exact - fd).max() <= 1e-6 * np.abs(exact).max()


def test_quasi_unsteady_linearization(gull, gull_trim):
    """Reference: docs/physics.md section 5's quasi-unsteady term rho dGamma/dt acts
    only while the circulation changes, in proportion to its rate: at the
    trim (steady) the state derivative is the quasi-steady one (a residual
    below 1e-9), the slow modes (phugoid, spiral: reduced frequency omega c /
    2V below 0.001) equal the quasi-steady ones to 0.5 %, and the fast short
    period, whose angle of attack changes quickly, is more damped (the
    apparent mass and the lag of the lift: an alpha-dot effect)."""
    lu = mw.linearize(gull, gull_trim, aero="quasi-unsteady", commands="frozen")
    lq = mw.linearize(gull, gull_trim, commands="frozen")
    assert lu.aero == "quasi-unsteady" and np.abs(lu.residual).max() < 1e-9
    for name in ("phugoid", "spiral"):
        assert lu.mode(name).eigenvalue == pytest.approx(lq.mode(name).eigenvalue, rel=5e-3)
    assert lu.mode("short period").eigenvalue.real < lq.mode("short period").eigenvalue.real
