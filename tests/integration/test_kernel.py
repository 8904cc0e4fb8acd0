"""The Rust flight kernel (``_core.FlightKernel``) and the partitioned RK4
step: the same state derivative and loads as the reference composition of
the core's parts (``tests/reference``), in every aerodynamic mode, the same
loads whether the lattice is reused or rebuilt, and the order of the
integrator."""

from __future__ import annotations

import numpy as np
import pytest

import morphwing as mw
from morphwing import _core
from morphwing.errors import InputError
from morphwing.flight import FlightModel, LatticeOptions
from morphwing.flight.loads import EXACT_TERMS
from morphwing.io.aircraft_file import parse_aircraft
from morphwing.io.maneuver import Command, Maneuver
from morphwing.simulation.schema import OUTPUTS
from reference.composition import Composition

JOINTS = ("left_wing", "right_wing", "left_winglet", "right_winglet")


@pytest.fixture(scope="module")
def gull():
    return mw.gull_wing()


def random_flight_state(fm: FlightModel, seed: int):
    rng = np.random.default_rng(seed)
    lay = fm.layout
    x = fm.initial_state(
        velocity_body=[66.0, 2.0, 4.0],
        omega_body=0.2 * rng.normal(size=3),
        attitude=[1.0, 0.1, 0.05, -0.2],
        position_ned=[10.0, -3.0, -800.0],
    )
    x[lay.q] += 0.2 * rng.normal(size=lay.n_joints)
    x[lay.qdot] = rng.normal(size=lay.n_joints)
    return x, 4.0 * rng.normal(size=lay.n_joints)


@pytest.mark.parametrize("aero", ["none", "quasi-steady", "quasi-unsteady"])
@pytest.mark.parametrize("hessian", [True, False])
def test_kernel_derivative_equals_the_reference_composition(gull, aero, hessian):
    """The kernel's one-call derivative equals the one composed in Python
    from the reference lattice loads, the mass sums and the 6x6 solve of
    docs/physics.md section 3 (``reference.composition``), with drag, thrust and a
    further load, at random morphing states: both evaluate the same
    equations, so they agree to round-off (1e-12 of the largest entry). In
    quasi-unsteady mode both take dGamma/dt from the same central
    differences along the motion, whose round-off is amplified by 1/h: 1e-11
    there."""

    def push(t, x, q, qd):
        return np.array([3.0, -1.0, 2.0]), np.array([0.5, 1.0, -0.2])

    fm = FlightModel(gull, aero=aero, thrust=60.0, loads=push, hessian=hessian)
    ref = Composition(fm)
    tol = 1e-11 if aero == "quasi-unsteady" else 1e-12
    for seed in range(3):
        x, qdd = random_flight_state(fm, seed)
        fast = fm.derivative_at(0.3, x, qdd)
        slow, _ = ref.evaluate(0.3, x, qdd)
        assert np.abs(fast - slow).max() < tol * np.abs(slow).max()


@pytest.mark.parametrize("aero", ["quasi-steady", "quasi-unsteady"])
def test_kernel_record_equals_the_reference_loads(gull, aero):
    """The record of one kernel evaluation (accelerations, F1..M4, external
    loads, generalized forces by term) equals what the reference composition
    computes from the same state, its Q_j from ``loads.generalized_forces``
    on the reference's panel forces (the unsteady ones at the centroids in
    quasi-unsteady mode; docs/physics.md section 6)."""
    fm = FlightModel(gull, aero=aero, thrust=50.0)
    ref = Composition(fm)
    x, qdd = random_flight_state(fm, 7)
    _, rec, _ = fm.record(0.0, x, qdd)
    fields = {name: rec[sl] for name, sl in fm.record_fields()}
    assert fm.record_fields()[-1][1].stop == rec.size
    _, ev = ref.evaluate(0.0, x, qdd)
    acc = ev.accelerations
    # dGamma/dt's central differences amplify round-off by 1/h (quasi-unsteady)
    rtol = 1e-11 if aero == "quasi-unsteady" else 1e-12
    np.testing.assert_allclose(fields["velocity_dot_body"], acc.velocity_dot_body, rtol=rtol, atol=rtol)
    np.testing.assert_allclose(fields["morphing_moment_m4"], acc.morphing_moment_m4, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(fields["aero_force_body"], ev.aero_force, rtol=rtol, atol=1e-9)
    np.testing.assert_allclose(fields["drag_moment_body"], ev.drag_moment, rtol=1e-12, atol=1e-12)
    jl = ref.joint_loads(x, ev)
    scale = np.abs(jl.total).max()
    tol = 1e-10 if aero == "quasi-unsteady" else 1e-11
    assert np.abs(fields["joint_moment"] - jl.total).max() < tol * scale
    for term in EXACT_TERMS:
        assert np.abs(fields[f"joint_moment_{term}"] - getattr(jl, term)).max() < tol * scale
    # every record field is an output of the schema, from the kernel
    assert all(OUTPUTS[name].source == "kernel" for name in fields)


def test_quasi_unsteady_flight_equals_the_reference(gull):
    """Over the onset of the flattening (trim, the step at 0.1 s, the wings
    swinging at their rate limit), the quasi-unsteady kernel, its shapes
    interpolated along the joints' straight path and its dGamma/dt from the
    interpolant's derivative there, flies as the reference composition,
    which poses, solves and differentiates every shape afresh (docs/physics.md
    section 5): the same flight and joint moments to 1e-10 of their peaks."""
    man = flatten_onset(0.3)
    kernel = mw.simulate(gull, man, aero="quasi-unsteady", progress=False)
    fm = FlightModel(gull, aero="quasi-unsteady", thrust=kernel.attrs["trim"]["thrust"])
    ref = Composition(fm)
    lay = fm.layout
    worst = 0.0
    # the kernel's states, the reference's derivative and loads at each
    for k in range(0, kernel.time.size, 6):
        x = np.concatenate(
            [kernel.position_ned[k], kernel.attitude[k], kernel.velocity_body[k], kernel.omega_body[k],
             kernel.q[k], kernel.qdot[k]]
        )  # fmt: skip
        _, ev = ref.evaluate(kernel.time[k], x, kernel.qddot[k])
        jl = ref.joint_loads(x, ev)
        worst = max(
            worst,
            np.abs(ev.accelerations.omega_dot_body - kernel.omega_dot_body[k]).max()
            / np.abs(kernel.omega_dot_body).max(),
            np.abs(jl.total - kernel.joint_moment[k]).max() / np.abs(kernel.joint_moment).max(),
        )
    assert worst < 1e-10, worst
    assert lay.n_joints == len(gull.joint_names)
    stats = kernel.attrs["lattice_stats"]
    assert stats["interpolated"] > 0 and stats["segments"] >= 1, stats


def flatten_onset(t_end: float = 0.6):
    return Maneuver("flat", t_end, (Command(JOINTS, "step", 0.1, 0.0),), mw.TrimSpec(70.0, 1000.0))


def test_reused_lattice_flies_as_the_rebuilt_one(gull):
    """The fast paths (superposition while the shape holds, refitted
    lattices with borrowed factors while it moves) against a lattice
    assembled, factored and solved from scratch at every evaluation, over the
    onset of the flattening: the same flight and joint moments to 1e-10 of
    their peaks (what the shape tolerance of 1e-12 rad allows, far below it
    in practice), with far fewer factorizations."""
    runs = {}
    for reuse in (True, False):
        runs[reuse] = mw.simulate(gull, flatten_onset(0.4), aero=LatticeOptions(reuse=reuse), progress=False)
    a, b = runs[True], runs[False]
    for name in ("joint_moment", "omega_body", "velocity_body", "aero_force_body"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.abs(x - y).max() < 1e-10 * np.abs(y).max(), name
    fast, slow = a.attrs["lattice_stats"], b.attrs["lattice_stats"]
    assert slow["factorizations"] == slow["direct_solves"]  # one per evaluation
    # two shapes per step instead of a lattice per evaluation, and while the
    # wings swing at their rate limit every other shape borrows its factors
    assert fast["factorizations"] + fast["refits"] < 0.6 * slow["factorizations"]
    assert fast["factorizations"] < 0.3 * slow["factorizations"]
    assert fast["superposed"] == slow["direct_solves"]  # every evaluation superposed


@pytest.mark.parametrize("winglet_omega", [10.0, 14.0])
def test_interpolated_shapes_fly_as_exact_ones(gull, winglet_omega):
    """Shapes interpolated from exact solutions (morphwing_core::shapes)
    against every shape solved exactly, over 1.5 s of the flattening: the
    same flight and joint moments to 1e-10 of their peaks. With identical
    actuators the joints move in proportion and the segments along their
    straight path replace all but their nodes; with faster winglets the path
    curves and the settling stencil takes over the tail."""
    if winglet_omega == 10.0:
        ac = gull
    else:
        data = gull.to_dict()
        for a in data["actuator"]:
            if "winglet" in a["joint"]:
                a["omega"] = winglet_omega
        ac = parse_aircraft(data, "gull wing, faster winglets")
    man = flatten_onset(1.6)
    runs = {}
    for interpolate in (True, False):
        runs[interpolate] = mw.simulate(ac, man, aero=LatticeOptions(interpolate=interpolate), progress=False)
    a, b = runs[True], runs[False]
    for name in ("joint_moment", "omega_body", "velocity_body", "aero_force_body"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.abs(x - y).max() < 1e-10 * np.abs(y).max(), name
    fast, slow = a.attrs["lattice_stats"], b.attrs["lattice_stats"]
    exact_fast = fast["factorizations"] + fast["refits"]
    exact_slow = slow["factorizations"] + slow["refits"]
    assert fast["interpolated"] > 0 and slow["interpolated"] == 0
    if winglet_omega == 10.0:
        assert fast["segments"] >= 1 and fast["interpolants"] == 0, fast
        assert exact_fast <= 13 * (fast["segments"] + fast["segments_rejected"]) + 3, fast
        assert exact_fast < 0.2 * exact_slow, (fast, slow)
    else:
        assert fast["segments"] == 0 and fast["interpolants"] >= 1, fast
        assert exact_fast < 0.8 * exact_slow, (fast, slow)


def test_interpolation_options_are_checked(gull):
    """A negative or non-finite stencil step is refused, naming it."""
    for bad in (-1e-4, float("nan")):
        with pytest.raises(InputError, match="interpolation_step"):
            LatticeOptions(interpolation_step=bad)


def test_partitioned_rk4_is_fourth_order_and_agrees_with_the_coupled_step(gull):
    """The partitioned step (the joints' own RK4 step, the flight's midpoint
    stages at the joints' cubic-Hermite midpoint) keeps RK4's order: the pitch
    rate of the flattening onset changes by a factor ~16 less from dt = 5 ms to
    2.5 ms than from 10 ms to 5 ms, and the coupled step on the whole state
    (taken for commands that read the state) converges to the same flight."""
    man = flatten_onset(0.4)
    grid = np.arange(0, 401, 40) * 1e-3  # common times, on every grid
    rates = {}
    for dt in (0.01, 0.005, 0.0025):
        r = mw.simulate(gull, man, dt=dt, progress=False)
        rates[dt] = np.interp(grid, r.time, r.omega_body[:, 1])
    d1 = np.abs(rates[0.01] - rates[0.005]).max()
    d2 = np.abs(rates[0.005] - rates[0.0025]).max()
    assert 10.0 < d1 / d2 < 25.0, (d1, d2)
    plain = mw.simulate(gull, man, dt=0.005, progress=False)
    q_end = plain.q[0].copy()
    idx = [gull.joint_names.index(n) for n in JOINTS]
    q_end[idx] = 0.0

    def feedback(t, x):  # the same step, through the coupled path
        return q_end if t >= 0.1 else plain.q[0]

    coupled = mw.simulate(gull, man, commands=feedback, dt=0.005, progress=False)
    d = np.abs(coupled.omega_body[:, 1] - plain.omega_body[:, 1]).max()
    assert d < 0.5 * d1, (d, d1)  # both within RK4's error at 5 ms (~d1 / 16 each)


def test_stacked_joint_rates_and_limits_equal_the_separate_ones():
    """``Actuators.rates`` and ``limit_joints`` (the joint state y = [q, qdot]
    of the partitioned step) return what ``accelerations`` and ``limit`` do
    (docs/physics.md section 4's actuator law and its limits), bit for bit, inside
    and at the limits."""
    rng = np.random.default_rng(3)
    n = 5
    act = _core.Actuators(
        np.full(n, 10.0), np.full(n, 0.8), np.full(n, -0.5), np.full(n, 0.5), np.full(n, 2.0)
    )
    for _ in range(50):
        q, qd, qc = rng.uniform(-0.7, 0.7, n), rng.uniform(-3.0, 3.0, n), rng.uniform(-1.0, 1.0, n)
        y = np.concatenate([q, qd])
        assert np.array_equal(act.rates(y, qc), np.concatenate([qd, act.accelerations(q, qd, qc)]))
        assert np.array_equal(act.limit_joints(y), np.concatenate(act.limit(q, qd)))
    with pytest.raises(InputError, match="y: expected shape"):
        act.rates(np.zeros(n), np.zeros(n))


def test_kernel_refuses_bad_input_with_the_argument_named(gull):
    """Bad input at the Rust boundary is an InputError naming the argument."""
    fm = FlightModel(gull, aero="quasi-steady")
    x, qdd = random_flight_state(fm, 1)
    with pytest.raises(InputError, match="x: expected shape"):
        fm.kernel.derivative(x[:-1], qdd, 1.0)
    bad = x.copy()
    bad[8] = np.nan
    with pytest.raises(InputError, match=r"state\[8\] is not finite"):
        fm.kernel.derivative(bad, qdd, 1.0)
    with pytest.raises(InputError, match="density"):
        fm.kernel.derivative(x, qdd, -1.0)
    with pytest.raises(InputError, match="actuator omega"):
        _core.Actuators(np.zeros(1), np.ones(1), -np.ones(1), np.ones(1), np.ones(1))
    with pytest.raises(InputError, match="corners, strips and panel_body"):
        _core.FlightKernel(fm.model, np.zeros((2, 4, 3)))
