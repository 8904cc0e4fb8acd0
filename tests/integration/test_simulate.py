"""simulate(): trim, maneuvers, limits, results, failures (docs/physics.md sections 3-5)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import morphwing as mw
from morphwing.io.maneuver import Command, Maneuver


@pytest.fixture(scope="module")
def gull():
    return mw.gull_wing()


def test_trimmed_gull_wing_holds_altitude_and_speed_for_60_s(gull):
    """Trim is an equilibrium of the same equations the simulation integrates
    (docs/physics.md section 3): its residuals are below 1e-10 m/s^2 and rad/s^2, so
    over 60 s the altitude can drift at most 1/2 r t^2 ~ 2e-7 m and the speed
    r t ~ 6e-9 m/s (RK4 adds nothing at an equilibrium). Tolerances 1e-5 m and
    1e-7 m/s leave room for round-off; a wrong trim (a residual of 1e-6 g)
    would move the aircraft by centimetres and fail. Every mode of the
    trimmed gull-wing is stable (docs/gull-wing.md), so the round-off left
    between the mirrored meshes does not grow: the lateral rates stay below
    1e-9 rad/s."""
    tr = mw.trim(gull, 70.0, 1000.0)
    assert np.abs(tr.residuals).max() < 1e-9
    r = mw.simulate(gull, None, t_end=60.0, dt=0.02, trim=tr, progress=False)
    assert r.status == "completed" and r.time[-1] == pytest.approx(60.0)
    assert np.abs(r.altitude - 1000.0).max() < 1e-5
    assert np.abs(r.airspeed - 70.0).max() < 1e-7
    assert np.abs(r.omega_body[:, 1]).max() < 1e-9
    assert np.abs(r.omega_body[:, [0, 2]]).max() < 1e-9
    # The recorded loads balance: lattice + drag + thrust + weight = 0 (body axes).
    m = gull.mass_properties().mass
    g_b = np.array([-math.sin(tr.alpha), 0.0, math.cos(tr.alpha)]) * mw.description.atmosphere.G0
    total = r.aero_force_body[0] + r.drag_force_body[0] + r.thrust_force_body[0] + m * g_b
    assert np.abs(total).max() < 1e-8 * m * mw.description.atmosphere.G0


def test_trim_reports_the_ruddervon_deflection_and_thrust(gull):
    """Steady level flight needs positive thrust (drag), a small alpha, and
    equal and opposite ruddervon angles (their axes are mirrored, so the
    symmetric deflection is q_L = -q_R)."""
    tr = mw.trim(gull, 70.0, 1000.0)
    names = gull.joint_names
    ql, qr = tr.q[names.index("left_ruddervon")], tr.q[names.index("right_ruddervon")]
    assert ql == pytest.approx(-qr, abs=1e-15) and ql != 0.0
    assert 0.0 < tr.thrust < gull.thrust.max
    assert abs(tr.alpha_deg) < 5.0
    assert tr.density == pytest.approx(mw.isa(1000.0).density)


def test_isa_matches_the_standard_table():
    """ISA (ICAO Doc 7488 table): 1000 m: 281.65 K, 89875 Pa, 1.1116 kg/m^3;
    11000 m: 216.65 K, 22632 Pa, 0.36392 kg/m^3; 20000 m: 5474.9 Pa."""
    a = mw.isa(1000.0)
    assert a.temperature == pytest.approx(281.65, abs=1e-9)
    assert a.pressure == pytest.approx(89874.6, rel=1e-5)
    assert a.density == pytest.approx(1.11164, rel=1e-4)
    b = mw.isa(11000.0)
    assert b.pressure == pytest.approx(22632.1, rel=1e-5) and b.density == pytest.approx(0.363918, rel=1e-4)
    assert mw.isa(20000.0).pressure == pytest.approx(5474.89, rel=1e-4)
    with pytest.raises(mw.InputError, match="altitude = 30000"):
        mw.isa(30000.0)
    # The flight model's shortcut is the same density, rewritten as rho0 (T/T0)^(g/(L R) - 1)
    # in the troposphere, to round-off across both layers, and refuses the same altitudes.
    from morphwing.description.atmosphere import isa_density

    for h in (-5000.0, -1.0, 0.0, 1000.0, 10999.0, 11000.0, 15000.0, 20000.0):
        assert isa_density(h) == pytest.approx(mw.isa(h).density, rel=1e-14)
    with pytest.raises(mw.InputError, match="altitude = 30000"):
        isa_density(30000.0)


def test_no_trim_within_the_limits_is_a_clear_error(gull):
    """Ruddervons limited to +-0.5 deg cannot trim the pitching moment: the
    error names the joint, the angle needed and the limits."""
    data = gull.to_dict()
    for a in data["actuator"]:
        if a["joint"].endswith("ruddervon"):
            a["limits_deg"] = [-0.5, 0.5]
    ac = mw.parse_aircraft(data)
    with pytest.raises(
        mw.TrimError, match=r"joint 'left_ruddervon' would need .* outside its actuator limits"
    ):
        mw.trim(ac, 70.0, 1000.0)
    data.pop("thrust")
    with pytest.raises(mw.ConfigError, match=r"thrust: steady level flight needs a \[thrust\]"):
        mw.trim(mw.parse_aircraft(data), 70.0)


def test_symmetric_flattening_produces_no_lateral_motion(gull):
    """Mirror symmetry (docs/physics.md sections 3 and 5): the symmetric flattening
    from trimmed flight keeps side velocity, roll and yaw rates, roll and yaw
    angles and the lateral position at round-off. The trimmed state's lateral
    residuals are ~1e-11 (the mirrored meshes agree to round-off), so 1e-8
    over 1.5 s is the bound."""
    man = Maneuver(
        "flat",
        1.5,
        (Command(("left_wing", "right_wing", "left_winglet", "right_winglet"), "step", 0.2, 0.0),),
        mw.TrimSpec(70.0, 1000.0),
    )
    r = mw.simulate(gull, man, dt=0.01, progress=False)
    lateral = np.concatenate(
        [r.position_ned[:, 1:2], r.velocity_body[:, 1:2], r.omega_body[:, [0, 2]], r.euler_angles[:, [0, 2]]],
        axis=1,
    )
    assert np.abs(lateral).max() < 1e-8
    assert np.abs(r.omega_body[:, 1]).max() > 1e-2  # the longitudinal motion is not trivial


def test_flattening_starts_with_a_nose_down_pitch_rate_driven_by_m4(gull):
    """The paper's finding (docs/physics.md section 7): after the flattening command
    the first pitch-rate excursion is negative, driven by M4 (most of the
    wings' mass lies behind O), which precedes the aerodynamic pitching moment
    with the opposite sign."""
    man = Maneuver(
        "flat",
        0.6,
        (Command(("left_wing", "right_wing", "left_winglet", "right_winglet"), "step", 0.1, 0.0),),
        mw.TrimSpec(70.0, 1000.0),
    )
    r = mw.simulate(gull, man, dt=0.005, progress=False)
    k = r.time > 0.1
    q = r.omega_body[k, 1]
    first = q[np.argmax(np.abs(q) > 1e-4)]
    assert first < 0.0
    m4 = r.morphing_moment_m4[k, 1]
    aero = r.aero_moment_body[k, 1] - r.aero_moment_body[0, 1]
    assert m4[0] < 0.0 and abs(m4[0]) > 5 * abs(aero[0])  # M4 first, nose down
    assert aero[np.argmax(np.abs(aero))] > 0.0  # then the aerodynamic moment, nose up
    # M4 dominates the other morphing moments at the onset
    for other in ("morphing_moment_m1", "morphing_moment_m3"):
        assert np.abs(getattr(r, other)[k, 1]).max() < 0.5 * np.abs(m4).max()


def test_rigid_aircraft_matches_an_independent_newton_euler_integration():
    """docs/physics.md section 3: with no morphing the equations are Newton-Euler.
    Reference: the classical equations about the CM, m (Vdot_cm + omega x
    V_cm) = F + m g_b, I_cm omegadot + omega x I_cm omega = M_cm, written here
    independently and integrated by scipy (DOP853, rtol 1e-12), for a body
    whose CM is off O, under gravity and a thrust force at a point off the CM."""
    from scipy.integrate import solve_ivp

    from morphwing.flight import quaternion_rate, quaternion_to_matrix

    data = {
        "name": "brick",
        "reference": {"area": 1.0, "span": 1.0, "chord": 1.0},
        "thrust": {"point": [-0.5, 0.1, 0.05], "direction": [1.0, 0.05, -0.1]},
        "body": [
            {
                "name": "b",
                "mass": 7.0,
                "cm": [0.12, -0.03, 0.05],
                "inertia": [[0.9, 0.05, -0.1], [0.05, 1.6, 0.02], [-0.1, 0.02, 2.1]],
            }
        ],
        "surface": [
            {
                "name": "w",
                "body": "b",
                "sections": [{"le": [0, -1, 0], "chord": 0.3}, {"le": [0, 1, 0], "chord": 0.3}],
                "chordwise": 2,
                "spanwise": 4,
            }
        ],
    }
    ac = mw.parse_aircraft(data)
    thrust = 20.0
    init = {
        "velocity_body": [10.0, 1.0, -0.5],
        "omega_body": [0.3, -0.2, 0.5],
        "attitude": [0.9, 0.1, -0.2, 0.3],
    }
    r = mw.simulate(ac, None, t_end=3.0, dt=2e-3, aero="none", thrust=thrust, initial=init, progress=False)

    mp = ac.mass_properties()
    m, c, icm = mp.mass, mp.cm_body, mp.inertia_cm
    f_b = thrust * np.asarray(ac.thrust.direction)
    m_cm = np.cross(np.asarray(ac.thrust.point) - c, f_b)

    def rhs(t, y):
        quat, vcm, w = y[3:7] / np.linalg.norm(y[3:7]), y[7:10], y[10:13]
        cmat = quaternion_to_matrix(quat)
        g_b = cmat.T @ np.array([0.0, 0.0, 9.80665])
        vdot = (f_b + m * g_b) / m - np.cross(w, vcm)
        wdot = np.linalg.solve(icm, m_cm - np.cross(w, icm @ w))
        return np.concatenate([cmat @ vcm, quaternion_rate(quat, w), vdot, wdot])

    q0 = np.asarray(init["attitude"]) / np.linalg.norm(init["attitude"])
    w0 = np.asarray(init["omega_body"])
    vcm0 = np.asarray(init["velocity_body"]) + np.cross(w0, c)
    y0 = np.concatenate([quaternion_to_matrix(q0) @ c, q0, vcm0, w0])
    ref = solve_ivp(rhs, (0.0, 3.0), y0, method="DOP853", rtol=1e-12, atol=1e-12, t_eval=r.time)
    pos_cm = np.array([r.position_ned[k] + quaternion_to_matrix(r.attitude[k]) @ c for k in range(len(r))])
    assert np.abs(pos_cm - ref.y[:3].T).max() < 1e-8 * np.abs(ref.y[:3]).max()
    assert np.abs(r.omega_body - ref.y[10:13].T).max() < 1e-8
    assert np.abs(r.attitude - ref.y[3:7].T).max() < 1e-8
    for f in (
        "morphing_force_f1",
        "morphing_force_f2",
        "morphing_moment_m1",
        "morphing_moment_m3",
        "morphing_moment_m4",
    ):
        assert np.abs(getattr(r, f)).max() == 0.0


def test_actuator_angle_and_rate_limits_are_enforced(gull):
    """docs/physics.md section 4: a command beyond the angle limit is clipped and the
    joint stops at the limit; the rate never exceeds the rate limit."""
    data = gull.to_dict()
    for a in data["actuator"]:
        if a["joint"] == "left_wing":
            a["limits_deg"] = [-10.0, 30.0]
            a["rate_limit_deg"] = 40.0
    ac = mw.parse_aircraft(data)
    k = ac.joint_names.index("left_wing")
    r = mw.simulate(
        ac,
        None,
        t_end=2.0,
        dt=0.005,
        aero="none",
        gravity=False,
        commands={"left_wing": mw.Step(0.1, ac.q0[k], math.radians(-60.0))},
        initial={"velocity_body": [0.0, 0.0, 0.0]},
        progress=False,
    )
    q, qd = np.degrees(r.q[:, k]), np.degrees(r.qdot[:, k])
    assert q.min() >= -10.0 - 1e-9 and q.min() < -9.99  # reached the stop
    assert np.abs(qd).max() <= 40.0 + 1e-9 and np.abs(qd).max() > 39.9  # rate saturated
    assert np.degrees(r.q_command[:, k]).min() == pytest.approx(-10.0)


def test_result_round_trips_through_netcdf_and_csv(gull, tmp_path):
    """save/load_result keep every variable, the joint names and the run's
    attributes (NetCDF via xarray; CSV with name[unit] headers)."""
    man = Maneuver("m", 0.2, (Command(("left_wing",), "ramp", 0.05, 10.0, 0.15),), mw.TrimSpec(70.0, 500.0))
    r = mw.simulate(gull, man, dt=0.01, progress=False)
    for name in ("r.nc", "r.csv"):
        back = mw.load_result(r.save(tmp_path / name))
        assert back.joint_names == r.joint_names and back.status == "completed"
        np.testing.assert_allclose(back.time, r.time, rtol=0, atol=1e-12)
        for key, arr in r.data.items():
            np.testing.assert_allclose(back.data[key], arr, rtol=1e-12, atol=1e-12, err_msg=key)
        assert back.attrs["maneuver"] == "m" and back.attrs["trim"]["speed"] == 70.0
    df = r.to_dataframe()
    assert df.attrs["units"]["velocity_body[x]"] == "m/s" and "q[left_wing]" in df.columns
    with pytest.raises(mw.InputError, match=r"suffix must be \.nc or \.csv"):
        r.save(tmp_path / "r.txt")


def test_a_failed_simulation_carries_time_reason_and_partial_result(gull):
    """Leaving the lattice's range of angle of attack stops the run with the
    time, the reason and everything computed until then."""
    init = {"velocity_body": [40.0, 0.0, 5.0], "omega_body": [0.0, 3.0, 0.0], "altitude": 500.0}
    with pytest.raises(mw.SimulationError) as info:
        mw.simulate(gull, None, t_end=5.0, dt=0.01, initial=init, thrust=False, progress=False)
    err = info.value
    assert "angle of attack" in err.reason and 0.0 < err.time < 5.0
    part = err.result
    assert part.status == "failed" and part.time[-1] <= err.time and len(part) > 5
    assert np.degrees(np.abs(part.alpha)).max() <= 20.0
    ok = mw.simulate(
        gull, None, t_end=5.0, dt=0.01, initial=init, thrust=False, progress=False, raise_on_failure=False
    )
    assert ok.status == "failed" and ok.failure_time == pytest.approx(err.time)


def test_adaptive_integration_agrees_with_rk4(gull):
    """solve_ivp (DOP853, rtol 1e-9) and RK4 at 5 ms integrate the same
    equations; on a smooth maneuver they agree to RK4's error (~1e-6), and so
    do the loads they record (the RK4 run's from the kernel's records, the
    adaptive run's from the Python composition)."""
    man = Maneuver(
        "s", 0.5, (Command(("left_wing", "right_wing"), "smooth", 0.0, 15.0, 0.4),), mw.TrimSpec(70.0, 1000.0)
    )
    a = mw.simulate(gull, man, dt=0.005, output_dt=0.05, progress=False)
    b = mw.simulate(
        gull, man, dt=0.005, output_dt=0.05, method="DOP853", rtol=1e-9, atol=1e-11, progress=False
    )
    np.testing.assert_allclose(b.time, a.time, atol=1e-12)
    assert np.abs(a.omega_body - b.omega_body).max() < 1e-6
    assert np.abs(a.velocity_body - b.velocity_body).max() < 1e-5
    assert np.abs(a.q - b.q).max() < 1e-8
    for name in ("joint_moment", "aero_force_body", "morphing_moment_m4", "velocity_dot_body"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.abs(x - y).max() < 1e-5 * np.abs(y).max(), name


def test_commands_can_close_the_loop_on_the_state(gull):
    """A callable of (t, state) is a feedback controller: a pitch-attitude
    hold on the ruddervons (attitude and rate feedback) keeps the pitch
    attitude within half of its open-loop excursion over the 10 s after a
    flattening."""
    from morphwing.flight import quaternion_to_euler

    names = gull.joint_names
    kl, kr = names.index("left_ruddervon"), names.index("right_ruddervon")
    tr = mw.trim(gull, 70.0, 1000.0)
    base = mw.Maneuver(
        "f", 10.0, (Command(("left_wing", "right_wing"), "step", 0.2, 10.0),), mw.TrimSpec(70.0, 1000.0)
    ).schedule(gull, tr.q)

    # the sign of the symmetric ruddervon's pitch control derivative
    from reference.aeroloads import LatticeLoads

    loads, e = LatticeLoads(gull), np.zeros(len(names))
    e[kl], e[kr] = 0.01, -0.01
    m_delta = (
        loads.evaluate(tr.velocity_body, np.zeros(3), tr.q + e, 0 * e).moment[1]
        - loads.evaluate(tr.velocity_body, np.zeros(3), tr.q - e, 0 * e).moment[1]
    )
    sign = -np.sign(m_delta)  # deflect against the pitch error (rad per rad, per rad/s)

    def hold(t, x):
        qc = base(t)
        d = sign * (0.3 * (quaternion_to_euler(x[3:7])[1] - tr.alpha) + 0.05 * x[11])
        qc[kl] += d
        qc[kr] -= d
        return qc

    def excursion(r):
        return max(abs(quaternion_to_euler(a)[1] - tr.alpha) for a in r.attitude)

    open_loop = mw.simulate(gull, None, t_end=10.0, dt=0.01, trim=tr, commands=base, progress=False)
    closed = mw.simulate(gull, None, t_end=10.0, dt=0.01, trim=tr, commands=hold, progress=False)
    assert excursion(closed) < 0.5 * excursion(open_loop)
    assert not np.allclose(closed.q[:, kl], tr.q[kl])


def test_cli_run_writes_result_summary_and_figures_that_load_back(tmp_path):
    """`morphwing run FILE --out DIR` writes result.nc/.csv, the summary and
    the PNGs; `morphwing plot` redraws them from the saved result."""
    from morphwing.cli import main

    man = tmp_path / "short.toml"
    man.write_text(
        'name = "short"\nt_end = 0.3\ndt = 0.01\n[trim]\nspeed = 70.0\naltitude = 1000.0\n'
        '[[command]]\njoints = ["left_wing", "right_wing"]\nt = 0.1\nq_deg = 0.0\n'
        '[[phase]]\nname = "morphing"\nt0 = 0.1\nt1 = 0.3\n',
        encoding="utf-8",
    )
    out = tmp_path / "out"
    assert main(["run", str(man), "--out", str(out), "--no-progress", "--format", "nc,csv"]) == 0
    for name in (
        "result.nc",
        "result.csv",
        "summary.json",
        "summary.txt",
        "state.png",
        "morphing_moments.png",
        "joint_moments.png",
        "joint_moments_paper.png",
        "joint_power.png",
    ):
        assert (out / name).stat().st_size > 0, name
    back = mw.load_result(out / "result.nc")
    assert back.time[-1] == pytest.approx(0.3) and back.attrs["maneuver"] == "short"
    assert main(["plot", str(out / "result.csv"), "--out", str(tmp_path / "again")]) == 0
    assert (tmp_path / "again" / "joint_angles.png").exists()
    assert main(["run", str(tmp_path / "missing.toml"), "--out", str(out)]) == 2
    lean = tmp_path / "lean"
    assert (
        main(["run", str(man), "--out", str(lean), "--no-progress", "--no-plots", "--output-dt", "0.02"]) == 0
    )
    assert sorted(p.name for p in lean.iterdir()) == ["result.nc", "summary.json", "summary.txt"]
    assert len(mw.load_result(lean / "result.nc")) == 16  # 0.3 s every 20 ms
    assert main(["run", str(man), "--out", str(lean), "--format", "nc,hdf"]) == 2
    assert main(["run", str(man), "--out", str(tmp_path / "never"), "--output-dt", "-1"]) == 2
    assert not (tmp_path / "never").exists()  # a refused run leaves no folder behind


def test_recorded_coefficients_equal_the_steady_analysis_in_trim(gull):
    """In trimmed flight the recorded CL, CY, Cl, Cm, Cn are the steady
    lattice analysis of the trimmed aircraft at the trim point (same onset,
    same lattice), and CD adds the declared non-lifting drag to it:
    CD = CD_i + cd0 + fuselage_area / S (docs/physics.md section 5)."""
    tr = mw.trim(gull, 70.0, 1000.0)
    r = mw.simulate(gull, None, t_end=0.1, dt=0.01, trim=tr, progress=False)
    op = mw.OperatingPoint(speed=70.0, alpha_deg=tr.alpha_deg, density=tr.density)
    steady = mw.AeroModel(gull, q=tr.q).analyze(op)
    for c in ("CL", "CY", "Cl", "Cm", "Cn"):
        assert getattr(r, c)[0] == pytest.approx(getattr(steady, c), rel=1e-10, abs=1e-12), c
    cd_extra = gull.drag.cd0 + gull.drag.fuselage_area / gull.reference.area
    assert r.CD[0] == pytest.approx(steady.CD_i + cd_extra, rel=1e-10)
    assert r.unit("CL") == "1" and r.unit("aero_force_body") == "N"
