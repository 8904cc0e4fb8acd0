"""The unsteady lattice as the flight kernel's aerodynamic stage
(docs/physics.md, section 5, the unsteady lattice in flight): its steady
flight, its loads along prescribed motions against unsteady thin-airfoil
theory, the energy balance of section 6 with its loads, the order of the
coupled scheme in the time step, and its bad input."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from scipy.special import hankel2

import morphwing as mw
from morphwing.aero.unsteady import check_flight_wake_step
from morphwing.errors import InputError
from morphwing.flight import FlightModel, LatticeOptions
from morphwing.io.aircraft_file import parse_aircraft
from morphwing.io.maneuver import parse_maneuver
from reference.dynamics import element_masses, kinetic_energy

RHO = 1.2
U = 10.0


def theodorsen(k: float) -> complex:
    """Theodorsen's function C(k) = H1(k) / (H1(k) + i H0(k)), Hankel
    functions of the second kind (Theodorsen 1935, NACA Report 496)."""
    h1, h0 = hankel2(1, k), hankel2(0, k)
    return complex(h1 / (h1 + 1j * h0))


def flying_wing(aspect_ratio: float, chord: float, chordwise: int, spanwise: int) -> mw.Aircraft:
    """A flat rectangular wing on a rigid 5-kg body (mirrored, ``spanwise``
    strips per half)."""
    b = aspect_ratio * chord
    return parse_aircraft(
        {
            "name": "wing",
            "reference": {"area": b * chord, "span": b, "chord": chord, "point": [0.0, 0.0, 0.0]},
            "body": [
                {
                    "name": "body",
                    "mass": 5.0,
                    "cm": [0.0, 0.0, 0.0],
                    "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
                }
            ],
            "surface": [
                {
                    "name": "wing",
                    "body": "body",
                    "sections": [{"le": [0, 0, 0], "chord": chord}, {"le": [0, b / 2, 0], "chord": chord}],
                    "chordwise": chordwise,
                    "spanwise": spanwise,
                    "mirror": True,
                }
            ],
        }
    )


@pytest.fixture(scope="module")
def coarse_gull() -> mw.Aircraft:
    """The shipped gull-wing with a third of its strips and 3 panels per
    chord (66 panels): the same bodies, joints and actuators."""
    text = (Path(mw.__file__).parent / "data" / "gull_wing.toml").read_text()
    data = tomllib.loads(text)
    for s in data["surface"]:
        s["chordwise"] = 3
        s["spanwise"] = max(2, s["spanwise"] // 3)
    return parse_aircraft(data)


def test_a_steady_flight_is_the_lattices_steady_limit():
    """docs/physics.md, section 5: the flight starts from the wake of a
    steady flight flown forever, so a steady flight stays steady (the loads
    of every step equal the first's to round-off, no unsteady term), and it
    is the steady lattice with its trailing legs along the flight path to
    the wake's alignment, a difference of order alpha^2 (within 1e-3 at 1
    deg; the standalone lattice's long-time limit measures the scaling)."""
    wing = flying_wing(6.0, 0.3, 4, 6)
    alpha, speed, dt = math.radians(-1.0), 30.0, 0.002
    v = speed * np.array([math.cos(alpha), 0.0, math.sin(alpha)])
    op = mw.OperatingPoint(speed, alpha_deg=-1.0, density=RHO)
    steady = mw.AeroModel(wing, trailing=(-math.cos(alpha), 0.0, -math.sin(alpha))).analyze(op)
    flight = FlightModel(wing, aero="unsteady", dt=dt, steps=20, gravity=False, density=RHO)
    fields = dict(flight.record_fields())
    qbar = 0.5 * RHO * speed**2 * wing.reference.area
    forces = []
    for k in range(10):
        x = flight.initial_state(velocity_body=v, position_ned=v * k * dt)
        if k > 0:
            flight.advance(k * dt, x, np.zeros(0))
        _, rec, _ = flight.record_at(k * dt, x, np.zeros(0), np.zeros(6))
        forces.append(np.concatenate([rec[fields["aero_force_body"]], rec[fields["aero_moment_body"]]]))
    forces = np.array(forces)
    assert np.abs(forces - forces[0]).max() < 1e-12 * np.abs(forces[0]).max()
    lift = -(forces[0, 2] * math.cos(alpha) - forces[0, 0] * math.sin(alpha)) / qbar
    assert lift == pytest.approx(steady.CL, rel=1e-3)
    assert forces[0, 4] / (qbar * wing.reference.chord) == pytest.approx(steady.Cm, rel=2e-3)


def _plunge_lift(
    k: float, chordwise: int, periods: int, row_phase: float | None = None
) -> tuple[complex, complex]:
    """The first harmonic of the lift per unit span of a wing of aspect ratio
    1000 plunging through the flight kernel (the body's velocity and
    acceleration given, loads_at) over its last two periods, and
    Theodorsen's: L = -pi rho b^2 hddot - 2 pi rho U b C(k) hdot (h up, b the
    semichord). A row is shed every ``row_phase`` rad of the motion, else
    every panel chord of travel."""
    b, h0 = 0.5, 0.01
    om = k * U / b
    wing = flying_wing(1000.0, 1.0, chordwise, 1)
    period = 2 * math.pi / om
    dt = row_phase / om if row_phase else 1.0 / chordwise / U
    n = round(periods * period / dt)
    flight = FlightModel(wing, aero="unsteady", dt=dt, steps=n + 1, gravity=False, density=RHO)
    fields = dict(flight.record_fields())
    times, lift = [], []
    for s in range(n + 1):
        t = s * dt
        h, hd, hdd = h0 * math.sin(om * t), h0 * om * math.cos(om * t), -h0 * om * om * math.sin(om * t)
        x = flight.initial_state(velocity_body=(U, 0.0, -hd), position_ned=(U * t, 0.0, -h))
        if s > 0:
            flight.advance(t, x, np.zeros(0))
        _, rec, _ = flight.record_at(t, x, np.zeros(0), np.array([0.0, 0.0, -hdd, 0.0, 0.0, 0.0]))
        times.append(t)
        lift.append(-rec[fields["aero_force_body"]][2] / 1000.0)
    t, lift = np.array(times), np.array(lift)
    m = t >= (periods - 2) * period
    basis = np.stack([np.ones(m.sum()), np.cos(om * t[m]), np.sin(om * t[m])], axis=1)
    _, a, bb = np.linalg.lstsq(basis, lift[m], rcond=None)[0]
    h_hat = -1j * h0  # h = h0 sin(om t) = Re(h_hat e^(i om t))
    exact = -math.pi * RHO * b * b * (-(om**2) * h_hat) - 2 * math.pi * RHO * U * b * theodorsen(k) * (
        1j * om * h_hat
    )
    return complex(a - 1j * bb), exact


@pytest.mark.parametrize("k", [0.1, 0.2])
def test_plunge_through_the_kernel_at_low_frequency_is_theodorsens(k):
    """Theodorsen (1935, NACA Report 496): a wing plunging through the flight
    kernel, whose unsteady term takes its apparent mass from the body's
    acceleration, lifts as the plunging airfoil to 0.5 % in amplitude and 1
    degree in phase at reduced frequencies 0.1 and 0.2 with 8 panels per
    chord (measured: 0.03 % and 0.33 deg, 0.02 % and 0.68 deg)."""
    got, exact = _plunge_lift(k, 8, periods=4)
    assert abs(got) == pytest.approx(abs(exact), rel=0.005)
    assert abs(math.degrees(np.angle(got / exact))) < 1.0


@pytest.mark.parametrize("k", [0.5, 1.0])
def test_plunge_through_the_kernel_at_high_frequency_converges_to_theodorsen(k):
    """Theodorsen at k = 0.5 and 1, where the apparent mass dominates: the
    error falls with the panel chord (by more than 1.6 from 8 to 16 panels
    per chord; measured 0.77 -> 0.38 % at k = 0.5, 2.7 -> 0.7 % at 1), within
    1 % at 16 panels and 1 degree in phase."""
    errors = []
    for nc in (8, 16):
        got, exact = _plunge_lift(k, nc, periods=3)
        errors.append(abs(got) / abs(exact) - 1.0)
    assert abs(errors[1]) < 0.01
    assert abs(math.degrees(np.angle(got / exact))) < 1.0
    assert abs(errors[0]) / abs(errors[1]) > 1.6


@pytest.mark.parametrize("k", [0.02, 0.1])
def test_plunge_on_rows_of_a_tenth_of_a_radian_is_theodorsens(k):
    """docs/physics.md section 5, the unsteady lattice in flight: a flight's
    rows need only resolve its motion. Shed every 0.1 rad of the motion's
    phase (rows of 2.5 chords at k = 0.02, half a chord at 0.1), a wing of
    aspect ratio 1000 plunging through the flight kernel lifts as
    Theodorsen's airfoil (1935, NACA Report 496) to 1.5 % in amplitude and 1
    degree in phase (measured 0.28 % and 0.21 deg, 1.11 % and 0.01 deg), and
    its error is first order in the rows' length: rows of 0.05 rad divide it
    by more than 1.5 (measured 1.65 and 2.1)."""
    errors = []
    for phase in (0.1, 0.05):
        got, exact = _plunge_lift(k, 8, periods=4, row_phase=phase)
        errors.append(abs(got) / abs(exact) - 1.0)
        if phase == 0.1:
            assert abs(errors[0]) < 0.015
            assert abs(math.degrees(np.angle(got / exact))) < 1.0
    assert abs(errors[0]) / abs(errors[1]) > 1.5


def test_energy_balance_with_the_unsteady_loads(coarse_gull):
    """docs/physics.md section 6: dT/dt = sum_j Q_j qdot_j + the power of the
    external forces at their points, with the unsteady lattice's loads:
    Kutta-Joukowski and the unsteady term at the body accelerations solved
    with them. The external power is F.V_f + M.omega about O (the totals the
    equations of motion use) less sum_j Q_aero,j qdot_j (the power of the
    panel forces on the panels' motion relative to the body, from the point
    forces the joint loads use); it closes only if the two agree. dT/dt is
    the central difference of T along the state derivative (h = 1e-6 s)."""
    ac = coarse_gull
    masses = element_masses(ac)
    rng = np.random.default_rng(3)
    amp = 0.3 * rng.normal(size=6)
    q0 = ac.q0
    flight = FlightModel(
        ac, lambda t: q0 + amp * math.sin(4.0 * t), aero="unsteady", gravity=False, dt=1e-3, steps=10
    )
    lay = flight.layout
    fields = dict(flight.record_fields())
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
        flight.kernel.restart()  # each state its own wake
        t = 0.3
        qdd = flight.joint_accelerations(t, x[lay.q], x[lay.qdot], x)
        dx, rec, _ = flight.record(t, x, qdd)
        qdot = x[lay.qdot]
        v, w = x[lay.velocity_body], x[lay.omega_body]

        def energy(y):
            return kinetic_energy(ac, masses, y[lay.q], y[lay.qdot], y[lay.velocity_body], y[lay.omega_body])

        h = 1e-6
        d_t = (energy(x + h * dx) - energy(x - h * dx)) / (2 * h)
        force = rec[fields["aero_force_body"]] + rec[fields["drag_force_body"]]
        moment = rec[fields["aero_moment_body"]] + rec[fields["drag_moment_body"]]
        external = force @ v + moment @ w - rec[fields["joint_moment_aero"]] @ qdot
        balance = rec[fields["joint_moment"]] @ qdot + external
        assert abs(rec[fields["joint_moment_aero"]] @ qdot) > 1.0  # the panels' own motion does work
        assert d_t == pytest.approx(balance, rel=1e-7, abs=1e-6)


def test_the_coupled_flight_is_fourth_order_in_the_step_at_a_fixed_wake(coarse_gull):
    """The order of the coupled scheme in the flight's step: with the wake's
    step held (a row shed every 1/600 s, WakeOptions.step), the flight's RK4
    step halved twice (1/600, 1/1200, 1/2400 s) while the coarse gull-wing
    folds its wings 10 deg in 0.15 s. Between commits of the wake the
    aerodynamics is a smooth function of the state (the committed wake fixed
    in the air), and a commit falls on a step's end, so RK4 keeps its
    fourth order: the differences of the end state between successive
    halvings fall by more than 8 (measured 16-37; 2^4 = 16). The wake's own
    resolution, a row per wake step, is first order in the panel chord
    (the plunge tests above)."""
    man = mw.Maneuver(
        "fold", 0.2, (mw.Command(("left_wing", "right_wing"), "smooth", 0.02, 10.0, 0.17),), None
    )
    opts = LatticeOptions(mode="unsteady", wake=mw.WakeOptions(step=1.0 / 600))
    tr = mw.trim(coarse_gull, 70.0, 1000.0, aero="unsteady", dt=1.0 / 600)
    ends = []
    for dt in (1.0 / 600, 1.0 / 1200, 1.0 / 2400):
        r = mw.simulate(coarse_gull, man, dt=dt, output_dt=0.01, aero=opts, trim=tr, progress=False)
        ends.append([r.omega_body[-1, 1], r.velocity_body[-1, 2], r.joint_moment[-1, 0]])
    ends = np.array(ends)
    d1, d2 = np.abs(ends[0] - ends[1]), np.abs(ends[1] - ends[2])
    assert np.all(d2 > 0.0)
    assert np.all(d1 / d2 > 8.0), d1 / d2


def test_a_trimmed_unsteady_flight_holds_its_trim(coarse_gull):
    """Trimmed on the unsteady lattice's steady flight (its wake laid along
    the flight path), the coarse gull-wing holds its trim on that lattice:
    a fixed point of the coupled flight, accelerations below 1e-9 of g over
    0.1 s of the default step (5 ms: the actuators, at |lambda| = 10 1/s the
    fastest mode, allow 10 ms)."""
    tr = mw.trim(coarse_gull, 70.0, 1000.0, aero="unsteady", dt=0.005)
    held = mw.simulate(coarse_gull, None, t_end=0.1, aero="unsteady", trim=tr, progress=False)
    assert np.abs(held.velocity_dot_body).max() < 1e-9 * 9.81
    assert np.abs(held.omega_dot_body).max() < 1e-9 * 9.81
    assert held.attrs["aero"] == "unsteady" and held.attrs["dt"] == pytest.approx(0.005)
    assert "0.05 rad of the fastest mode, actuator" in held.attrs["wake"]


def test_settled_joints_hold_their_shape(coarse_gull):
    """docs/physics.md section 5, the unsteady lattice in flight: joints
    whose lattice points move slower than 1e-9 of the air's speed have
    settled, and their shape is factored once. The wings commanded flat at
    0 s settle within 3 s (an actuator at 10 rad/s, zeta 0.8): flown on to
    3.5 s the flight factors no new shape after 3 s, where a moving shape
    factors one at each evaluation or two (measured: 510 shapes by 3 s, and
    by 3.5 s)."""
    man = parse_maneuver(
        {
            "name": "settle",
            "t_end": 3.5,
            "dt": 0.01,
            "trim": {"speed": 70.0, "altitude": 1000.0},
            "command": [{"joints": ["left_wing", "right_wing"], "t": 0.0, "q_deg": 0.0}],
        }
    )
    shapes = {}
    for t_end in (3.0, 3.5):
        r = mw.simulate(coarse_gull, man, t_end=t_end, aero="unsteady", progress=False)
        shapes[t_end] = r.attrs["lattice_stats"]["factorizations"]
    assert shapes[3.0] > 300  # the 300 steps' moving shapes
    assert shapes[3.5] == shapes[3.0]


def test_the_wake_is_paced_by_the_fastest_mode_at_the_maneuvers_bandwidth():
    """docs/physics.md section 5: the wake's step follows the fastest mode
    of the aircraft linearized at its start, the actuators at the maneuver's
    bandwidth (section 4: lambda = omega (-zeta +- i sqrt(1 - zeta^2)),
    |lambda| = omega). The gull-wing's actuators at 10 rad/s outpace its
    short period; at half their bandwidth (5 rad/s) the short period, |lambda|
    6.5 1/s (modes_table at 70 m/s), does. Its 0.1 rad would allow 15 ms,
    rows of 1.07 m at 70 m/s: four shortest strip chords (0.2283 m) cap
    them at 13 ms."""
    from morphwing.aero.unsteady import largest_flight_wake_step, strip_chords
    from morphwing.io.maneuver import TrimSpec
    from morphwing.simulation.run import _fastest_mode

    ac = mw.gull_wing()
    lam, name = _fastest_mode(ac, TrimSpec(70.0, 1000.0), 1.0, 20.0)
    assert lam == pytest.approx(10.0, rel=1e-12) and name.startswith("actuator")
    lam, name = _fastest_mode(ac, TrimSpec(70.0, 1000.0), 0.5, 20.0)
    assert name == "short period" and 5.0 < lam < 8.0
    half = mw.linearize(ac, mw.trim(ac, 70.0, 1000.0), omega_scale=0.5).modes()
    actuators = [abs(m.eigenvalue) for m in half if m.name.startswith("actuator")]
    assert len(actuators) == 6 and max(abs(a / 5.0 - 1.0) for a in actuators) < 1e-9
    assert 0.1 / lam > 0.015
    chords = strip_chords(ac)
    assert largest_flight_wake_step(70.0, chords, lam) == pytest.approx(0.013)
    assert 4.0 * chords.min() / 70.0 == pytest.approx(0.013, abs=5e-5)


def test_without_airspeed_the_rows_follow_the_chord(coarse_gull):
    """docs/physics.md section 5: with no airspeed there is no flight mode
    to pace the wake, and the step keeps the impulsive start's rule (the
    attributes say which rule chose it). The aircraft then falls, and the
    run stops at the lattice's range in alpha."""
    r = mw.simulate(
        coarse_gull,
        None,
        aero="unsteady",
        trim=False,
        initial={"altitude": 100.0},
        t_end=0.02,
        progress=False,
        raise_on_failure=False,
    )
    assert "no mode known: rows of at most half the shortest strip chord" in r.attrs["wake"]
    assert r.status == "failed" and "angle of attack" in r.failure_reason


def test_bad_input_is_refused_with_the_rule(coarse_gull):
    """An unsteady flight needs a fixed step that sheds short rows and a
    lattice the unsteady model covers; each refusal names the rule."""
    with pytest.raises(InputError, match="method = 'RK45' is invalid with aero = 'unsteady'"):
        mw.simulate(coarse_gull, "flatten", t_end=0.1, aero="unsteady", method="RK45", progress=False)
    phase = (
        r"dt = 0.02 s is too large for the wake: each row spans 0.2 rad of the aircraft's fastest mode "
        r"\(actuator .*, \|lambda\| = 10 1/s\), more than 0.1; use dt <= 0.01 s"
    )
    with pytest.raises(InputError, match=phase):
        mw.simulate(coarse_gull, "flatten", t_end=0.1, dt=0.02, aero="unsteady", progress=False)
    with pytest.raises(InputError, match="the unsteady lattice sheds one wake row per step"):
        FlightModel(coarse_gull, aero="unsteady")
    with pytest.raises(InputError, match="mode = 'unsteadyy' is invalid"):
        LatticeOptions(mode="unsteadyy")
    with pytest.raises(InputError, match="trim the 'quasi-steady' or the 'unsteady' lattice"):
        mw.trim(coarse_gull, 70.0, aero="quasi-unsteady")
    with pytest.raises(InputError, match="dt and wake are options of the unsteady lattice's trim"):
        mw.trim(coarse_gull, 70.0, dt=1e-3)
    with pytest.raises(InputError, match=r"wake.max_rows = 1 is invalid in a flight"):
        FlightModel(
            coarse_gull, aero=LatticeOptions(mode="unsteady", wake=mw.WakeOptions(max_rows=1)), dt=1e-3
        )
    stepped = LatticeOptions(mode="unsteady", wake=mw.WakeOptions(step=0.0015))
    with pytest.raises(InputError, match=r"wake.step = 0.0015 s is invalid: it must divide t_end = 0.05 s"):
        mw.simulate(coarse_gull, "flatten", t_end=0.05, aero=stepped, progress=False)
    long_rows = LatticeOptions(mode="unsteady", wake=mw.WakeOptions(step=0.025))
    with pytest.raises(InputError, match=r"wake.step = 0.025 s is too large.*use wake.step <= 0.01"):
        mw.simulate(coarse_gull, "flatten", t_end=0.05, aero=long_rows, progress=False)
    # a slow aircraft's rows: at most four shortest strip chords
    with pytest.raises(InputError, match=r"dt = 0.02 s .* 1.4 m long, more than 4 times the shortest"):
        check_flight_wake_step(0.02, 70.0, np.array([0.3, 0.5]), (1.0, "phugoid"))
    data = tomllib.loads((Path(mw.__file__).parent / "data" / "gull_wing.toml").read_text())
    data["surface"][0]["wake"] = False
    with pytest.raises(InputError, match="wake = false"):
        FlightModel(parse_aircraft(data), aero="unsteady", dt=1e-3, steps=1)


def test_the_wake_of_a_flight_is_kept_drawn_and_written(coarse_gull, tmp_path):
    """simulate(wake_at=...) keeps the lattice and its wake at the steps
    nearest the times asked for: the lattice where the flight put it, the
    newest wake row on the shedding lines a quarter of a step's travel
    behind the trailing edges (docs/physics.md section 5); a VTK file
    ParaView reads (the lattice's and the wake's cells) and a figure of the
    near wake only."""
    meshio = pytest.importorskip("meshio")
    from morphwing.plotting import plot_wake

    r = mw.simulate(coarse_gull, "flatten", t_end=0.05, aero="unsteady", wake_at=[0.02, 0.05], progress=False)
    assert sorted(r.wakes) == [0.02, 0.05]
    snap = r.wakes[0.05]
    n = len(coarse_gull.strip_of_panel())
    assert snap.panel_corners.shape == (n, 4, 3) and snap.gamma.shape == (n,)
    rows, ns = snap.wake_gamma.shape
    assert snap.wake_nodes.shape == (rows + 1, ns, 2, 3) and ns == len(set(coarse_gull.strip_of_panel()))
    # the newest row is the shedding line: each strip's trailing edge plus a
    # quarter of the air's travel over a step, -(1/4) dt V_f at the start
    # (held since, no joint moving), in the body's axes at that time
    rot = mw.flight.quaternion_to_matrix(r.attitude[-1])
    strips = coarse_gull.strip_of_panel()
    last = np.r_[np.nonzero(np.diff(strips))[0], len(strips) - 1]
    te = snap.panel_corners[last][:, 2:4]  # (strips, [te_a, te_b], 3), NED
    offset = rot @ (-0.25 * r.attrs["dt"] * r.velocity_body[0])
    np.testing.assert_allclose(snap.wake_nodes[0], te + offset, atol=1e-9)
    # the lattice where the flight put it: its root trailing edge at the recorded position's
    body = coarse_gull.panel_corners(r.q[-1])
    np.testing.assert_allclose(snap.panel_corners[0, 0], rot @ body[0, 0] + r.position_ned[-1], atol=1e-9)
    path = snap.write_vtk(tmp_path / "wake.vtu")
    mesh = meshio.read(path)
    assert mesh.cell_data["circulation"][0].size == n + rows * ns
    near = plot_wake(snap, extent=3.0 * coarse_gull.reference.span)
    assert len(near.axes[0].collections) == 2  # the lattice and the wake
    assert len(plot_wake(snap, extent=0.01).axes[0].collections) == 1  # no ring that close
    with pytest.raises(InputError, match="only aero = 'unsteady' sheds a wake"):
        mw.simulate(coarse_gull, "flatten", t_end=0.05, wake_at=[0.02], progress=False)
    with pytest.raises(InputError, match=r"a wake time must lie within \[0, 0.05\] s"):
        mw.simulate(coarse_gull, "flatten", t_end=0.05, aero="unsteady", wake_at=[0.1], progress=False)


def test_a_free_wake_sinks_behind_the_flying_aircraft(coarse_gull):
    """Helmholtz: a free wake moves with the flow, and behind a lifting wing
    the flow is the downwash: flown 0.05 s on a free wake, the gull-wing's
    wake rows shed in flight lie below (NED z larger) those of the same
    flight's prescribed wake, the older the lower (by 10 cm after 0.05 s
    on 2-ms rows, measured), while the aircraft's
    motion differs by less than 1e-3 of its speed (the downwash moves the
    wake, not the lift)."""
    free = LatticeOptions(mode="unsteady", wake=mw.WakeOptions(free=True))
    runs = {}
    for name, aero in (("free", free), ("prescribed", "unsteady")):
        runs[name] = mw.simulate(
            coarse_gull, "flatten", t_end=0.05, dt=0.002, aero=aero, wake_at=[0.05], progress=False
        )
    a, b = runs["free"].wakes[0.05], runs["prescribed"].wakes[0.05]
    # the rows shed in flight, within 0.05 s of travel of the shedding line
    travel = np.linalg.norm(b.wake_nodes[:, :, :, :] - b.wake_nodes[0], axis=-1).max(axis=(1, 2))
    rows = int(np.count_nonzero(travel < 0.05 * 70.0))
    sink = (a.wake_nodes[1:rows, :, :, 2] - b.wake_nodes[1:rows, :, :, 2]).mean(axis=(1, 2))
    assert rows > 10 and np.all(sink > 0.0)
    assert np.all(np.diff(sink) > 0.0)
    assert runs["free"].attrs["wake"].endswith("free (moved by the induced velocity)")
    v_free, v_fixed = runs["free"].velocity_body[-1], runs["prescribed"].velocity_body[-1]
    assert np.abs(v_free - v_fixed).max() < 1e-3 * np.linalg.norm(v_fixed)
