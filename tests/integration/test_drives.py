"""Load-driven joints (docs/physics.md section 8): springs and free hinges,
their accelerations solved with the body's from their drives' forces."""

from __future__ import annotations

import dataclasses
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

import morphwing as mw
from morphwing.flight.model import FlightModel, inertial_momenta
from morphwing.io.aircraft_file import parse_aircraft
from reference.dynamics import element_masses, kinetic_energy

I_BASE, I_ARM = 0.7, 0.3  # kg m^2 about z
G0 = 9.80665  # m/s^2, standard gravity


#: A small plate on the base: an aircraft needs a surface, and these fly in vacuum (aero = "none").
PLATE = {
    "name": "plate",
    "sections": [{"le": [0.0, -0.1, 0.0], "chord": 0.1}, {"le": [0.0, 0.1, 0.0], "chord": 0.1}],
    "chordwise": 1,
    "spanwise": 1,
}


def gull_with_drives(drives: dict, coarse: bool = False) -> mw.Aircraft:
    """The shipped gull-wing with the actuators of its ``wing``, ``winglet``
    or ``ruddervon`` joints (both sides) replaced by the drive keys given for
    that part; ``coarse``: a third of the strips and 3 panels per chord."""
    data = tomllib.loads((Path(mw.__file__).parent / "data" / "gull_wing.toml").read_text())
    if coarse:
        for surface in data["surface"]:
            surface["chordwise"] = 3
            surface["spanwise"] = max(2, surface["spanwise"] // 3)

    def drive(a: dict) -> dict:
        part = a["joint"].split("_", 1)[1]  # wing, winglet, ruddervon
        return {"joint": a["joint"], **drives[part]} if part in drives else a

    data["actuator"] = [drive(a) for a in data["actuator"]]
    return parse_aircraft(data)


def two_bodies(actuator: dict, arm_cm=(0.0, 0.0, 0.0)) -> mw.Aircraft:
    """A base and an arm on a revolute joint about z through the origin (a
    small plate on the base, unused in vacuum); the arm's CM at ``arm_cm``."""
    return parse_aircraft(
        {
            "name": "two bodies",
            "reference": {"area": 1.0, "span": 1.0, "chord": 1.0},
            "body": [
                {
                    "name": "base",
                    "mass": 2.0,
                    "cm": [0.0, 0.0, 0.0],
                    "inertia": [[0.5, 0.0, 0.0], [0.0, 0.6, 0.0], [0.0, 0.0, I_BASE]],
                },
                {
                    "name": "arm",
                    "parent": "base",
                    "joint": {"type": "revolute", "axis": [0.0, 0.0, 1.0], "origin": [0.0, 0.0, 0.0]},
                    "mass": 1.0,
                    "cm": list(arm_cm),
                    "inertia": [[0.1, 0.0, 0.0], [0.0, 0.2, 0.0], [0.0, 0.0, I_ARM]],
                },
            ],
            "surface": [PLATE],
            "actuator": [{"joint": "arm", **actuator}],
        }
    )


def test_a_torsion_spring_between_two_bodies_on_a_free_base_rings_at_its_closed_form_frequency():
    """Two rigid bodies turning about one axis through both CMs, joined by a
    torsion spring k and a damper c, on a free base with no load: the
    angular momentum about the axis stays zero, so the relative angle obeys
    I_eff qddot = -k q - c qdot with I_eff = I1 I2 / (I1 + I2) (a
    two-mass oscillator's reduced inertia): it rings at sqrt(k / I_eff) and
    decays as exp(-c t / (2 I_eff)); the base turns the other way by I2 /
    (I1 + I2) of the relative angle."""
    k, c, q0 = 40.0, 0.2, 0.1
    ac = two_bodies({"kind": "spring", "stiffness": k, "damping": c})
    i_eff = I_BASE * I_ARM / (I_BASE + I_ARM)
    r = mw.simulate(
        ac, t_end=2.0, dt=0.001, aero="none", gravity=False, thrust=False, trim=False,
        initial={"q": [q0]}, progress=False,
    )  # fmt: skip
    t, q = r.time, r.q[:, 0]
    lam = c / (2 * i_eff)
    wd = math.sqrt(k / i_eff - lam * lam)
    exact = q0 * np.exp(-lam * t) * (np.cos(wd * t) + lam / wd * np.sin(wd * t))
    assert np.abs(q - exact).max() < 1e-7 * q0
    yaw = r.euler_angles[:, 2]
    np.testing.assert_allclose(yaw, -(q - q0) * I_ARM / (I_BASE + I_ARM), atol=1e-9)


def test_a_sprung_arm_off_its_hinge_keeps_the_momenta_and_the_energy_balance():
    """An arm whose CM lies off its hinge, on a spring and a damper, on a free
    base with no external load (docs/physics.md sections 6 and 8): the
    inertial linear momentum and the angular momentum about the system's CM
    stay zero (to RK4's error) while the base tumbles with the arm, and the kinetic energy
    plus the spring's energy plus what the damper dissipated (the integral of
    c qdot^2) stays at its start."""
    k, c, q0 = 25.0, 0.05, 0.3
    ac = two_bodies({"kind": "spring", "stiffness": k, "damping": c}, arm_cm=(0.3, 0.2, 0.1))
    r = mw.simulate(
        ac, t_end=2.0, dt=0.001, output_dt=0.001, aero="none", gravity=False, thrust=False, trim=False,
        initial={"q": [q0]}, progress=False,
    )  # fmt: skip
    flight = FlightModel(ac, aero="none", gravity=False)
    masses = element_masses(ac)
    energy, p_max, h_max = [], 0.0, 0.0
    for i in range(len(r.time)):
        x = flight.initial_state(
            velocity_body=r.velocity_body[i], omega_body=r.omega_body[i], attitude=r.attitude[i],
            q=r.q[i], qdot=r.qdot[i],
        )  # fmt: skip
        p, h = inertial_momenta(flight, x)
        p_max, h_max = max(p_max, np.abs(p).max()), max(h_max, np.abs(h).max())
        t_kin = kinetic_energy(ac, masses, r.q[i], r.qdot[i], r.velocity_body[i], r.omega_body[i])
        energy.append(t_kin + 0.5 * k * r.q[i, 0] ** 2)
    dissipated = np.concatenate(
        [[0.0], np.cumsum(0.5 * np.diff(r.time) * (c * r.qdot[1:, 0] ** 2 + c * r.qdot[:-1, 0] ** 2))]
    )
    total = np.array(energy) + dissipated
    assert np.abs(r.omega_body).max() > 0.1  # the base does move
    assert dissipated[-1] > 0.01 * total[0]
    assert np.abs(total - total[0]).max() < 1e-6 * total[0]
    # the arm's own momentum about the hinge sets the scale (RK4's error, 1e-10 of it, measured)
    scale = 1.0 * np.linalg.norm([0.3, 0.2, 0.1]) * np.abs(r.qdot[:, 0]).max()
    assert p_max < 1e-8 * scale and h_max < 1e-8 * scale


def test_a_torque_limited_servo_follows_its_hand_integration():
    """A servo (a position loop kp (q_c - q) - kd qdot, its torque within
    +-torque_max and, while it drives, under its torque-speed line
    torque_max (1 - |qdot| / speed_max)) turning an arm about the axis
    through both bodies' CMs: the relative angle obeys I_eff qddot = tau
    with I_eff = I1 I2 / (I1 + I2) and the rotor's reflected inertia N^2
    J_r added (section 8), integrated here by hand (scipy's DOP853 at 1e-11)
    for a 1-rad step command: the flight's q converges to it (within 1e-5
    rad at a 0.5-ms step, its error at least 3x smaller than at 1 ms: RK4
    steps across the saturation's kinks), the torque saturates for a while
    and the speed stays below its no-load value."""
    from scipy.integrate import solve_ivp

    kp, kd, t_max, s_max, gear, j_r = 50.0, 2.0, 4.0, 6.0, 10.0, 2e-4
    ac = two_bodies(
        {"kind": "servo", "kp": kp, "kd": kd, "torque_max": t_max, "speed_max": s_max, "gear_ratio": gear,
         "rotor_inertia": j_r}
    )  # fmt: skip
    i_eff = I_BASE * I_ARM / (I_BASE + I_ARM) + gear**2 * j_r

    def torque(q, qd):
        loop = kp * (1.0 - q) - kd * qd
        avail = t_max * max(0.0, 1.0 - abs(qd) / s_max) if loop * qd > 0 else t_max
        return min(max(loop, -avail), avail)

    hand = solve_ivp(
        lambda t, y: [y[1], torque(y[0], y[1]) / i_eff], (0.0, 2.0), [0.0, 0.0], method="DOP853",
        rtol=1e-11, atol=1e-13, dense_output=True,
    )  # fmt: skip
    err = {}
    for dt in (0.001, 0.0005):
        r = mw.simulate(
            ac, t_end=2.0, dt=dt, output_dt=0.001, aero="none", gravity=False, thrust=False, trim=False,
            commands=lambda t: np.array([1.0]), progress=False,
        )  # fmt: skip
        err[dt] = np.abs(r.q[:, 0] - hand.sol(r.time)[0]).max()
    # (RK4 steps across the saturation's kinks: second order there)
    assert err[0.0005] < 1e-5 and err[0.0005] < err[0.001] / 3.0
    tau = r.joint_moment[:, 0] + gear**2 * j_r * r.qddot[:, 0]  # the drive's torque: Q + N^2 J_r qddot
    np.testing.assert_allclose(r.joint_drive_torque[:, 0], tau, rtol=0, atol=1e-9 * t_max)
    assert (np.abs(tau) > 0.999 * t_max).sum() > 50
    assert 0.5 * s_max < np.abs(r.qdot[:, 0]).max() < s_max
    # saturated where the loop asks for more than the limit or the torque-speed line gives
    loop = kp * (1.0 - r.q[:, 0]) - kd * r.qdot[:, 0]
    avail = np.where(
        loop * r.qdot[:, 0] > 0, t_max * np.maximum(0.0, 1.0 - np.abs(r.qdot[:, 0]) / s_max), t_max
    )
    np.testing.assert_array_equal(r.joint_saturated[:, 0] > 0.5, np.abs(loop) > avail)
    spans = r.saturation_intervals("arm")
    assert spans and spans[0][0] == 0.0  # the 1-rad step saturates it at once
    assert sum(b - a for a, b in spans) == pytest.approx(0.001 * r.joint_saturated[:, 0].sum(), abs=1.5e-3)


def test_a_servo_too_stiff_for_the_step_is_stepped_within_rk4s_stability():
    """A servo whose damping kd on a light joint puts the flight's fast
    eigenvalue at -kd / I_eff ~ -470 1/s (two bodies on one axis through
    both CMs: I_eff qddot = kp (q_c - q) - kd qdot, I_eff = I1 I2 / (I1 +
    I2)) flown at a 10-ms step, |lambda| dt ~ 4.7, beyond RK4's stability
    (2.79 on the real axis): the step sees it from its stages and takes
    substeps, so the flight follows the closed-form overdamped step response
    q_c (1 - (s2 e^{s1 t} - s1 e^{s2 t}) / (s2 - s1)) (s1,2 the roots of I_eff
    s^2 + kd s + kp) to 1e-4 rad, where the plain step would grow without
    bound; a flight it cannot step within 256 substeps is refused, naming the
    rate and the step it needs."""
    kp, kd, qc = 400.0, 100.0, 0.5
    ac = two_bodies({"kind": "servo", "kp": kp, "kd": kd, "torque_max": 1e6})
    i_eff = I_BASE * I_ARM / (I_BASE + I_ARM)
    s1, s2 = np.roots([i_eff, kd, kp])
    assert abs(min(s1, s2)) * 0.01 > 2.79
    r = mw.simulate(
        ac, t_end=1.0, dt=0.01, aero="none", gravity=False, thrust=False, trim=False,
        commands=lambda t: np.array([qc]), progress=False,
    )  # fmt: skip
    t = r.time
    exact = qc * (1.0 - (s2 * np.exp(s1 * t) - s1 * np.exp(s2 * t)) / (s2 - s1))
    assert np.abs(r.q[:, 0] - exact).max() < 1e-4
    assert r.attrs["split_steps"] > 0 and r.attrs["substeps"] >= 2 * r.attrs["split_steps"]
    stiff = two_bodies({"kind": "servo", "kp": kp, "kd": 1e6, "torque_max": 1e9})
    with pytest.raises(mw.SimulationError, match=r"needs steps under .* s for RK4's stability"):
        mw.simulate(
            stiff, t_end=0.1, dt=0.01, aero="none", gravity=False, thrust=False, trim=False,
            commands=lambda t: np.array([qc]), progress=False,
        )  # fmt: skip


def test_the_energy_balance_closes_along_a_flight_with_springs_servos_and_the_lattice():
    """docs/physics.md sections 6 and 8, along a simulated flight in air: the
    gull-wing (a coarse lattice) with its wings on springs and dampers with
    rotors, its winglets on geared servos with rotors following a smooth
    command, its ruddervons ideal, trimmed at 70 m/s and flown 0.6 s under
    gravity, the lattice, drag and thrust. With E = T (the elements' kinetic
    energy) + sum 1/2 I_r qdot^2 (the rotors') + sum 1/2 k (q - rest)^2 (the
    springs'), E(t) - E(0) = the integral of sum_ideal Q_j qdot_j + sum_servo
    tau_j qdot_j - sum c qdot^2 + the power of the lattice's, drag's and
    thrust's forces at their points, plus gravity's work m g (z_cm(t) -
    z_cm(0)). The servo torque is recomputed from its gains and the recorded
    command, the lattice's power from its recorded force, moment about O and
    joint term: F . V_f + M . omega - sum_j Q_aero,j qdot_j. The integral is a
    trapezoid over every step: the residual is its O(dt^2) error, falling by
    ~4 when the step halves, and below 1e-5 of the energy exchanged."""
    from morphwing.flight.model import quaternion_to_matrix

    kp, kd, limit = 60.0, 2.0, 40.0
    drives = {
        "wing": {"kind": "spring", "stiffness": 1500.0, "damping": 5.0, "rotor_inertia": 0.01},
        "winglet": {"kind": "servo", "kp": kp, "kd": kd, "torque_max": limit}
        | {"rotor_inertia": 2e-5, "gear_ratio": 50.0},
    }
    ac = gull_with_drives(drives, coarse=True)
    kinds = [{a.joint: a.kind for a in ac.actuators}[j] for j in ac.joint_names]
    assert kinds.count("spring") == 2 and kinds.count("servo") == 2 and kinds.count("ideal") == 2
    spring = np.array([k == "spring" for k in kinds])
    servo = np.array([k == "servo" for k in kinds])
    stiffness = np.where(spring, 1500.0, 0.0)
    damping = np.where(spring, 5.0, 0.0)
    rotor = np.where(spring, 0.01, np.where(servo, 2e-5 * 50.0**2, 0.0))  # reflected: N^2 J_r
    man = mw.Maneuver(
        "winglets", 0.6, (mw.Command(("left_winglet", "right_winglet"), "smooth", 0.05, -10.0, 0.35),)
    )
    trim = mw.trim(ac, speed=70.0, altitude=1000.0)
    masses = element_masses(ac)
    mass = ac.mass_properties().mass
    residuals = []
    for dt in (1e-3, 5e-4):
        r = mw.simulate(ac, man, dt=dt, output_dt=dt, trim=trim, progress=False)
        q, qd = r.q, r.qdot
        energy = np.array(
            [
                kinetic_energy(ac, masses, q[i], qd[i], r.velocity_body[i], r.omega_body[i])
                for i in range(len(r))
            ]
        )
        energy += 0.5 * (rotor * qd**2).sum(axis=1) + 0.5 * (stiffness * (q - ac.q0) ** 2).sum(axis=1)
        tau = np.clip(kp * (r.q_command - q) - kd * qd, -limit, limit)
        power = (np.where(~(spring | servo), r.joint_moment, 0.0) * qd).sum(axis=1)
        power += (np.where(servo, tau, 0.0) * qd).sum(axis=1) - (damping * qd**2).sum(axis=1)
        for force, moment in (("aero", "aero"), ("drag", "drag"), ("thrust", "thrust")):
            power += np.einsum("ij,ij->i", getattr(r, f"{force}_force_body"), r.velocity_body)
            power += np.einsum("ij,ij->i", getattr(r, f"{moment}_moment_body"), r.omega_body)
        power -= (r.joint_moment_aero * qd).sum(axis=1)
        work = np.concatenate([[0.0], np.cumsum(0.5 * np.diff(r.time) * (power[1:] + power[:-1]))])
        z_cm = r.position_ned[:, 2] + np.array(
            [
                (quaternion_to_matrix(r.attitude[i]) @ ac.mass_properties(q[i]).cm_body)[2]
                for i in range(len(r))
            ]
        )
        work += mass * G0 * (z_cm - z_cm[0])
        exchanged = np.abs(energy - energy[0]).max()
        assert exchanged > 10.0  # J: the flight does exchange energy
        assert np.abs(tau[:, servo]).max() > 1.0 and np.abs(qd[:, spring]).max() > 0.01  # both drives work
        residuals.append(np.abs(energy - energy[0] - work).max() / exchanged)
    assert residuals[0] < 1e-5
    assert 3.5 < residuals[0] / residuals[1] < 4.5


def test_a_load_driven_flight_is_fourth_order_in_the_step():
    """The coupled step (classical RK4 on the whole state; Hairer, Norsett
    and Wanner, Solving ODEs I, sec. II.1: fourth order) on a flight in air
    with springs and servos moving (a coarse gull-wing, its winglet servos following a smooth
    command from a trim): halving the step divides the joints' error (against
    a step sixteen times finer) by 16 +- 3."""
    drives = {
        "wing": {"kind": "spring", "stiffness": 1500.0, "damping": 5.0, "rotor_inertia": 0.01},
        "winglet": {"kind": "servo", "kp": 60.0, "kd": 2.0, "torque_max": 400.0, "rotor_inertia": 2e-5},
    }
    ac = gull_with_drives(drives, coarse=True)
    man = mw.Maneuver("w", 0.4, (mw.Command(("left_winglet", "right_winglet"), "smooth", 0.0, -10.0, 0.3),))
    trim = mw.trim(ac, speed=70.0, altitude=1000.0)
    runs = {
        dt: mw.simulate(ac, man, dt=dt, output_dt=0.008, trim=trim, progress=False)
        for dt in (0.008, 0.004, 0.0005)
    }
    errors = [np.abs(runs[dt].q - runs[0.0005].q).max() for dt in (0.008, 0.004)]
    assert errors[1] > 1e-9  # above round-off: the ratio is the scheme's
    assert 13.0 < errors[0] / errors[1] < 19.0


def test_a_servo_motors_electrical_power_is_its_mechanical_power_plus_its_losses():
    """The motor model (docs/physics.md section 8): with no winding
    resistance, an ideal gear and regeneration, the electrical power
    tau_m omega_m is the joint's mechanical power Q qdot plus the rate of the
    rotor's kinetic energy (tau_m = Q / N + J_r N qddot, omega_m = N qdot), so
    the electrical energy is the mechanical energy plus 1/2 I_r qdot^2; a
    resistance and a lossy gear only add (I^2 R and the gear's loss), and
    without regeneration the power is never negative. The summary reports
    the servo's tracking error and its electrical energy."""
    from morphwing.cli import _summary

    base = {"kind": "servo", "kp": 50.0, "kd": 2.0, "torque_max": 4.0, "speed_max": 6.0, "gear_ratio": 10.0,
            "rotor_inertia": 2e-4, "torque_constant": 0.05}  # fmt: skip
    runs = {}
    for name, extra in (("ideal", {"regeneration": True}), ("lossy", {"resistance": 0.8, "efficiency": 0.7})):
        ac = two_bodies({**base, **extra})
        runs[name] = mw.simulate(
            ac, t_end=2.0, dt=0.001, output_dt=0.001, aero="none", gravity=False, thrust=False, trim=False,
            commands=lambda t: np.array([1.0]), progress=False,
        )  # fmt: skip
    r = runs["ideal"]
    rotor = 0.5 * 100.0 * 2e-4 * r.qdot[:, 0] ** 2
    scale = np.abs(r.joint_energy[:, 0]).max()
    assert np.abs(r.joint_electrical_energy[:, 0] - r.joint_energy[:, 0] - rotor).max() < 1e-4 * scale
    assert r.joint_electrical_power[:, 0].min() < 0.0  # it regenerates while braking
    lossy = runs["lossy"]
    assert lossy.joint_electrical_power[:, 0].min() >= 0.0
    assert lossy.joint_electrical_energy[-1, 0] > r.joint_electrical_energy[-1, 0] + 0.1 * scale
    load, qd = lossy.joint_moment[:, 0], lossy.qdot[:, 0]
    tau_m = np.where(load * qd >= 0, load / (10.0 * 0.7), load * 0.7 / 10.0) + 2e-4 * 10.0 * lossy.qddot[:, 0]
    np.testing.assert_allclose(lossy.joint_current[:, 0] * 0.05, tau_m, rtol=1e-12, atol=1e-12)
    s = _summary(lossy)["joints"]["arm"]
    assert s["drive"] == "servo" and 0.0 < s["peak_tracking_error_deg"] <= 57.3
    assert s["electrical_energy_J"] == pytest.approx(lossy.joint_electrical_energy[-1, 0])


def test_a_servo_given_a_bandwidth_takes_its_gains_from_the_joints_inertia():
    """kp = omega^2 I and kd = 2 zeta omega I, I the joint's own inertia
    (sum_e m_e |dr_e/dq_j|^2, the base held: the arm's I_zz about its CM on
    the axis) plus its rotor's reflected one."""
    ac = two_bodies({"kind": "servo", "omega": 8.0, "zeta": 0.7, "torque_max": 5.0, "rotor_inertia": 1e-3,
                     "gear_ratio": 5.0})  # fmt: skip
    flight = FlightModel(ac, aero="none", gravity=False)
    inertia = I_ARM + 25.0 * 1e-3
    assert flight._kp[0] == pytest.approx(64.0 * inertia, rel=1e-12)
    assert flight._kd[0] == pytest.approx(2 * 0.7 * 8.0 * inertia, rel=1e-12)


def test_a_free_hinge_in_free_fall_does_not_swing():
    """A free hinge whose arm's CM lies off the hinge, on a free base falling
    under gravity in vacuum from rest: every element falls alike (the
    equivalence principle), so the hinge stays where it was and carries no
    moment."""
    ac = two_bodies({"kind": "free"}, arm_cm=(0.3, 0.2, 0.1))
    r = mw.simulate(
        ac, t_end=1.0, dt=0.01, aero="none", gravity=True, thrust=False, trim=False,
        initial={"q": [0.4]}, progress=False,
    )  # fmt: skip
    assert np.abs(r.q[:, 0] - 0.4).max() < 1e-12
    assert np.abs(r.joint_moment).max() < 1e-12
    assert r.velocity_body[-1, 2] == pytest.approx(9.80665, rel=1e-9)


@pytest.fixture(scope="module")
def flexible_gull():
    """The shipped gull-wing with its wing joints on springs (1500 N m/rad,
    a rotor of 0.01 kg m^2) and its winglets on free hinges."""
    return gull_with_drives(
        {
            "wing": {"kind": "spring", "stiffness": 1500.0, "damping": 5.0, "rotor_inertia": 0.01},
            "winglet": {"kind": "free"},
        }
    )


def test_forward_dynamics_inverts_the_inverse_dynamics(flexible_gull):
    """docs/physics.md section 8: the accelerations solved for the
    load-driven joints, prescribed back to the inverse dynamics (section 6's
    exact Q_j, the joints all prescribed), give each driven joint the load
    its drive applies less its rotor's inertia force, tau_j - I_r qddot_j, to
    round-off; the body accelerations are the same."""
    ac = flexible_gull
    flight = FlightModel(ac, aero="quasi-steady", density=1.1)
    lay = flight.layout
    rng = np.random.default_rng(3)
    x = flight.initial_state(
        velocity_body=(69.0, 1.5, -1.2), omega_body=(0.1, -0.2, 0.05),
        attitude=(0.99, 0.02, -0.05, 0.1), q=ac.q0 + rng.normal(0.0, 0.05, ac.q0.size),
        qdot=rng.normal(0.0, 0.5, ac.q0.size),
    )  # fmt: skip
    qdd = flight.joint_accelerations(0.0, x[lay.q], x[lay.qdot], x)
    dx, rec, _ = flight.record(0.0, x, qdd)
    solved = dx[lay.qdot]
    assert np.array_equal(solved[~flight.driven], qdd[~flight.driven])
    fields = dict(flight.record_fields())
    prescribed = FlightModel(mw.gull_wing(), aero="quasi-steady", density=1.1)
    dx2, rec2 = prescribed.kernel.evaluate(x, solved, 1.1, 0.0, joint_loads=True)
    q_exact = rec2[fields["joint_moment"]]
    tau = flight.drive_forces(0.0, x) - flight.drive_inertia * solved
    d = flight.driven
    assert np.abs(q_exact[d] - tau[d]).max() < 1e-9 * max(np.abs(q_exact).max(), 1.0)
    np.testing.assert_allclose(dx2[7:13], dx[7:13], rtol=0, atol=1e-10 * np.abs(dx[7:13]).max())
    np.testing.assert_allclose(rec[fields["joint_moment"]][d], tau[d], rtol=0, atol=1e-9 * np.abs(tau).max())


def test_the_flexible_gull_wing_trims_at_rest_and_holds(flexible_gull):
    """Trim solves the load-driven joints with the flight (their
    accelerations as residuals, docs/physics.md section 8): the lift bends
    the wing springs up by a degree or two, the free winglets trail (about
    -93 deg against their -61 deg reference), and flown from there the
    aircraft holds (the flattening's commands to those joints are not used,
    and a warning says so); the recorded wing-root moment is the spring's."""
    ac = flexible_gull
    tr = mw.trim(ac, 70.0, 1000.0)
    k, w = ac.joint_names.index("right_wing"), ac.joint_names.index("right_winglet")
    bend = math.degrees(tr.q[k] - ac.q0[k])
    assert 0.5 < bend < 3.0 and math.degrees(tr.q[w]) < -80.0
    with pytest.warns(mw.MorphwingWarning, match="load-driven"):
        r = mw.simulate(ac, "flatten", t_end=2.0, progress=False)
    assert r.status == "completed"
    assert np.abs(r.q - tr.q).max() < 1e-8 and np.abs(r.qddot).max() < 1e-6
    spring = -1500.0 * (r.q[:, k] - ac.q0[k]) - 5.0 * r.qdot[:, k] - 0.01 * r.qddot[:, k]
    np.testing.assert_allclose(r.joint_moment[:, k], spring, rtol=0, atol=1e-8 * np.abs(spring).max())


def test_a_servo_held_off_its_command_by_the_load_trims_and_holds():
    """A servo's loop holds its joint off its command by load / kp (section
    8): trim finds that rest position and keeps the command it holds
    against (``TrimResult.q_command``), which the flight then starts from,
    so the trimmed flight holds still."""
    ac = gull_with_drives({"wing": {"kind": "servo", "kp": 2000.0, "kd": 100.0, "torque_max": 300.0}})
    tr = mw.trim(ac, 70.0, 1000.0)
    k = ac.joint_names.index("right_wing")
    offset = tr.q[k] - tr.q_command[k]
    assert tr.q_command[k] == ac.q0[k] and 1e-4 < abs(offset) < 0.1
    r = mw.simulate(ac, "flatten", t_end=0.5, progress=False)
    assert np.abs(r.q - tr.q).max() < 1e-8
    np.testing.assert_allclose(r.q_command[0], tr.q_command, atol=1e-15)
    # the joint's load is the loop's torque at that offset
    assert r.joint_moment[0, k] == pytest.approx(-2000.0 * offset, rel=1e-8)


def test_the_linear_model_has_the_spring_mode_of_its_closed_form():
    """The linear model (the flight linearized through the same kernel) of
    two bodies joined by a spring and damper on a free base in vacuum has
    the two-mass oscillator's roots, -c / (2 I_eff) +- i sqrt(k / I_eff -
    (c / (2 I_eff))^2), named by the joint's drive."""
    k, c = 40.0, 0.2
    ac = two_bodies({"kind": "spring", "stiffness": k, "damping": c})
    lm = mw.linearize(ac, {"velocity_body": (1e-9, 0.0, 0.0)}, aero="none", gravity=False)
    (mode,) = [m for m in lm.modes() if m.name == "spring arm"]
    i_eff = I_BASE * I_ARM / (I_BASE + I_ARM)
    lam = c / (2 * i_eff)
    assert mode.eigenvalue == pytest.approx(complex(-lam, math.sqrt(k / i_eff - lam * lam)), rel=1e-6)


def test_the_sprung_gull_wings_modes_are_named_apart_from_the_flights():
    """Linearized at its trim, the gull-wing with its wing joints on springs
    (the other joints on their actuators) keeps its flight modes (short
    period, phugoid, roll subsidence, Dutch roll, spiral, each stable here),
    its actuators' modes, and adds the wing springs' two modes, named for
    them, above the flight's frequencies."""
    ac = gull_with_drives({"wing": {"kind": "spring", "stiffness": 1500.0, "damping": 5.0}})
    lm = mw.linearize(ac, mw.trim(ac, 70.0, 1000.0))
    names = {m.name: m for m in lm.modes()}
    for flight_mode in ("short period", "phugoid", "roll subsidence", "Dutch roll", "spiral"):
        assert flight_mode in names and names[flight_mode].eigenvalue.real < 0.0
    assert {"actuator left_ruddervon", "actuator right_winglet"} <= set(names)
    springs = [m for n, m in names.items() if n.startswith("spring left_wing, right_wing")]
    assert len(springs) == 2
    fastest_flight = max(abs(names[n].eigenvalue) for n in ("short period", "Dutch roll"))
    assert all(abs(m.eigenvalue) > 2.0 * fastest_flight for m in springs)


def _pitching_section(span: float, chord: float = 0.2, e: float = 0.03, k: float = 20.0) -> mw.Aircraft:
    """A rectangular wing of ``span`` on a pitch hinge (a spanwise torsion
    spring ``k``) a distance ``e`` behind its quarter chord, on a base too
    heavy to move (1e8 kg): the typical section of aeroelasticity, finite."""
    x_ea, big = -0.25 * chord - e, 1e8
    heavy = [[big, 0.0, 0.0], [0.0, big, 0.0], [0.0, 0.0, big]]
    return parse_aircraft(
        {
            "name": "section",
            "reference": {"area": span * chord, "span": span, "chord": chord, "point": [x_ea, 0.0, 0.0]},
            "body": [
                {"name": "clamp", "mass": big, "cm": [0.0, 0.0, 0.0], "inertia": heavy},
                {
                    "name": "wing",
                    "parent": "clamp",
                    "joint": {"type": "revolute", "axis": [0.0, 1.0, 0.0], "origin": [x_ea, 0.0, 0.0]},
                    "mass": 0.5,
                    "cm": [x_ea, 0.0, 0.0],
                    "inertia": [[0.05, 0.0, 0.0], [0.0, 0.002, 0.0], [0.0, 0.0, 0.05]],
                },
            ],
            "surface": [
                {
                    "name": "wing",
                    "body": "wing",
                    "sections": [
                        {"le": [0.0, -span / 2, 0.0], "chord": chord},
                        {"le": [0.0, span / 2, 0.0], "chord": chord},
                    ],
                    "chordwise": 4,
                    "spanwise": 16,
                }
            ],
            "actuator": [{"joint": "wing", "kind": "spring", "stiffness": k, "damping": 0.01}],
        }
    )


def test_a_torsion_spring_wing_diverges_at_the_typical_sections_dynamic_pressure():
    """Divergence of the typical section (Hodges and Pierce, Introduction to
    Structural Dynamics and Aeroelasticity, 2nd ed., 2011, Sec. 5.1): a wing
    on a torsion spring K about an axis e behind its aerodynamic centre
    diverges at q_D = K / (S e CL_alpha). On the flight kernel's linear
    model the spring mode's |lambda|^2 = (K - q S c Cm_alpha) / I falls
    linearly with the dynamic pressure and reaches zero at the q_D that the
    steady lattice's Cm_alpha about the hinge gives, to 1e-6; beyond it the
    mode is a real positive root. As the aspect ratio grows the lattice's
    q_D approaches the 2-D section's K / (S e 2 pi) (0.71 of it at AR 5,
    0.90 at AR 20)."""
    rho, k, chord, e = 1.2, 20.0, 0.2, 0.03
    ratio = {}
    for span in (1.0, 4.0):  # AR 5 and 20
        ac = _pitching_section(span, chord, e, k)
        area = span * chord
        d = mw.stability_derivatives(ac, mw.OperatingPoint(10.0, alpha_deg=0.0, density=rho))
        q_d = k / (area * chord * d["Cm_alpha"])
        qs, lam2 = [], []
        for frac in (0.15, 0.35, 0.55):
            speed = math.sqrt(2.0 * frac * q_d / rho)
            lm = mw.linearize(ac, {"velocity_body": (speed, 0.0, 0.0)}, gravity=False, density=rho)
            mode = max(
                (m for m in lm.modes() if m.name.startswith("spring")), key=lambda m: abs(m.eigenvalue)
            )
            qs.append(0.5 * rho * speed**2)
            lam2.append(abs(mode.eigenvalue) ** 2)
        slope, at_zero = np.polyfit(qs, lam2, 1)
        assert -at_zero / slope == pytest.approx(q_d, rel=1e-6)
        beyond = mw.linearize(
            ac, {"velocity_body": (math.sqrt(2.2 * q_d / rho), 0.0, 0.0)}, gravity=False, density=rho
        )
        assert max(m.eigenvalue.real for m in beyond.modes()) > 1.0
        ratio[span] = (k / (area * e * 2.0 * math.pi)) / q_d
    assert 0.6 < ratio[1.0] < ratio[4.0] < 1.0 and abs(1 - ratio[4.0]) < 0.5 * abs(1 - ratio[1.0])


def _random_tree(rng) -> mw.Aircraft:
    """A base and three bodies on random joints (a revolute chain with a
    prismatic link, a revolute branch), random masses, CMs and inertias; the
    first joint on a spring, the second prescribed, the third free."""

    def body(name, parent, kind, origin):
        axis = rng.normal(size=3)
        return {
            "name": name,
            "parent": parent,
            "joint": {"type": kind, "axis": list(axis / np.linalg.norm(axis)), "origin": list(origin)},
            "mass": float(rng.uniform(0.5, 2.0)),
            "cm": list(rng.normal(0.0, 0.3, 3)),
            "inertia": np.diag(rng.uniform(0.2, 0.3, 3)).tolist(),
        }

    return parse_aircraft(
        {
            "name": "random tree",
            "reference": {"area": 1.0, "span": 1.0, "chord": 1.0},
            "body": [
                {
                    "name": "base",
                    "mass": 3.0,
                    "cm": [0.05, -0.02, 0.01],
                    "inertia": np.diag([0.5, 0.6, 0.7]).tolist(),
                },
                body("a", "base", "revolute", (0.1, 0.3, 0.0)),
                body("b", "a", "prismatic", (0.2, 0.5, 0.1)),
                body("c", "base", "revolute", (-0.3, -0.2, 0.05)),
            ],
            "surface": [PLATE],
            "actuator": [
                {"joint": "a", "kind": "spring", "stiffness": 7.0, "damping": 0.3, "rotor_inertia": 0.01},
                {"joint": "b", "omega": 9.0, "zeta": 0.7},
                {"joint": "c", "kind": "free"},
            ],
        }
    )


def test_forward_dynamics_against_the_mass_matrix_assembled_element_by_element():
    """docs/physics.md section 8 assembled independently, element by element
    from the model's element kinematics (positions r_e, Jacobians r_{e,j},
    velocity and Hessian terms): the rows sum_e m_e a_e = m g_b, sum_e m_e
    r_e x a_e = sum m_e r_e x g_b and sum_e m_e a_e . r_{e,j} = tau_j + sum_e
    m_e g_b . r_{e,j}, with a_e = a_O + omegadot x r_e + omega x (omega x
    r_e) + 2 omega x v'_e + sum_kl r_{e,kl} qdot_k qdot_l + sum_k r_{e,k}
    qddot_k, solved for (a_O, omegadot) and the load-driven joints'
    accelerations, the prescribed joint's given: the kernel's to 1e-9 on
    random trees with a spring, a prescribed and a free joint, in free flight
    under gravity."""
    from morphwing.flight.model import quaternion_to_matrix

    rng = np.random.default_rng(11)
    for _ in range(3):
        ac = _random_tree(rng)
        flight = FlightModel(ac, aero="none", gravity=True)
        lay = flight.layout
        nj = len(ac.joint_names)
        att = rng.normal(size=4)
        x = flight.initial_state(
            velocity_body=rng.normal(0.0, 3.0, 3), omega_body=rng.normal(0.0, 0.8, 3), attitude=att,
            q=rng.normal(0.0, 0.3, nj), qdot=rng.normal(0.0, 1.0, nj),
        )  # fmt: skip
        qdd_given = rng.normal(0.0, 2.0, nj)
        dx, _, _ = flight.record(0.0, x, qdd_given)
        q, qd, w, v = x[lay.q], x[lay.qdot], x[lay.omega_body], x[lay.velocity_body]
        pos, jac, _, vel, hess = ac.compile().element_kinematics(q, qd, np.zeros(nj))
        m = element_masses(ac)
        g_b = quaternion_to_matrix(x[lay.attitude]).T @ np.array([0.0, 0.0, 9.80665])
        b = np.cross(w, np.cross(w, pos)) + 2.0 * np.cross(w, vel) + hess  # the known part of a_e
        # a_e = L_e u + b_e, u = (a_O, omegadot, qddot)
        n_u = 6 + nj
        lin = np.zeros((len(m), 3, n_u))
        lin[:, :, 0:3] = np.eye(3)
        for e, r in enumerate(pos):
            lin[e, :, 3:6] = -np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
        lin[:, :, 6:] = np.transpose(jac, (0, 2, 1))
        rows, rhs = [], []
        rows.append(np.einsum("e,eij->ij", m, lin))
        rhs.append(np.einsum("e,ei->i", m, g_b - b))
        rows.append(np.einsum("e,eij->ij", m, np.cross(pos[:, :, None], lin, axis=1)))
        rhs.append(np.einsum("e,ei->i", m, np.cross(pos, g_b - b)))
        tau = flight.drive_forces(0.0, x)
        mat = np.vstack(rows)
        vec = np.concatenate(rhs)
        joint_rows = np.einsum("e,ejk,ekn->jn", m, jac, lin)
        joint_rhs = np.einsum("e,ejk,ek->j", m, jac, g_b - b)
        driven = flight.driven
        # the load-driven joints' rows, each with its rotor's inertia on its own
        # acceleration; the prescribed joint's column moved to the right-hand side
        rotor = np.zeros((nj, n_u))
        rotor[:, 6:] = np.diag(flight.drive_inertia)
        full = np.vstack([mat, (joint_rows + rotor)[driven]])
        full_rhs = np.concatenate([vec, (joint_rhs + tau)[driven]])
        unknown = np.concatenate([np.ones(6, bool), driven])
        sol = np.linalg.solve(full[:, unknown], full_rhs - full[:, ~unknown] @ qdd_given[~driven])
        a_o, w_dot, qdd_driven = sol[:3], sol[3:6], sol[6:]
        scale = max(np.abs(sol).max(), 1.0)
        np.testing.assert_allclose(dx[lay.omega_body], w_dot, rtol=0, atol=1e-9 * scale)
        np.testing.assert_allclose(dx[lay.velocity_body] + np.cross(w, v), a_o, rtol=0, atol=1e-9 * scale)
        np.testing.assert_allclose(dx[lay.qdot][driven], qdd_driven, rtol=0, atol=1e-9 * scale)
        np.testing.assert_array_equal(dx[lay.qdot][~driven], qdd_given[~driven])


def test_servo_sizing_finds_the_smallest_torque_that_tracks():
    """size_servos scales the servo's torque limit down to the smallest with
    which the peak tracking error of a smooth 1-rad step stays within 0.2 rad
    of the command (a torque-limited servo lags more the weaker it is), and
    within 0.05 rad of the motion with unlimited torque (the default
    reference): at each limit found the error is within it, 3 % below it the
    error is not; an error below what the loop leaves with unlimited torque
    is refused, naming the cause; the tries are kept, in order."""
    ac = two_bodies({"kind": "servo", "kp": 400.0, "kd": 18.0, "torque_max": 8.0})

    def smooth(t):  # a 1-rad smooth step over 0.5 s
        return np.array([0.5 * (1.0 - math.cos(math.pi * min(t, 0.5) / 0.5))])

    kw = dict(t_end=1.5, dt=0.002, aero="none", gravity=False, thrust=False, trim=False, commands=smooth)

    def flight(limit):
        acts = tuple(dataclasses.replace(x, torque_max=limit) for x in ac.actuators)
        return mw.simulate(dataclasses.replace(ac, actuators=acts), None, progress=False, **kw)

    sized = mw.size_servos(ac, None, 0.2, reference="command", rel_tol=0.01, progress=False, **kw)
    assert sized.error["arm"] <= 0.2 and sized.flights < 20 and sized.unlimited_error["arm"] < 0.2
    assert len(sized.tries) == sized.flights and sized.tries[0][0] == 1e6
    scales = [sc for sc, _ in sized.tries]
    assert len(set(scales)) == len(scales)  # no scale flown twice

    def peak(limit):
        r = flight(limit)
        return np.abs(r.q[:, 0] - r.q_command[:, 0]).max()

    assert peak(sized.torque_max["arm"]) <= 0.2 < peak(0.97 * sized.torque_max["arm"])
    free = flight(1e9).q[:, 0]
    lag = mw.size_servos(ac, None, 0.05, rel_tol=0.01, progress=False, **kw)
    assert lag.reference == "unlimited" and lag.unlimited_error["arm"] == 0.0

    def lag_of(limit):
        return np.abs(flight(limit).q[:, 0] - free).max()

    assert lag_of(lag.torque_max["arm"]) <= 0.05 < lag_of(0.97 * lag.torque_max["arm"])
    with pytest.raises(mw.InputError, match="no torque limit"):
        mw.size_servos(ac, None, 1e-4, reference="command", progress=False, **kw)
    with pytest.raises(mw.InputError, match="raise_on_failure"):
        mw.size_servos(ac, None, 0.2, progress=False, raise_on_failure=False, **kw)
    with pytest.raises(mw.InputError, match="reference = 'ideal' is invalid"):
        mw.size_servos(ac, None, 0.2, reference="ideal", progress=False, **kw)


def test_with_servos_keeps_the_ideal_actuators_bandwidth():
    """Aircraft.with_servos: the ideal actuators (but the trim joints') become
    servos with the same omega and zeta as their loops' bandwidth, the given
    torque limits and servo keys; unknown keys are refused by name."""
    ac = mw.gull_wing().with_servos({"left_wing": 200.0, "right_wing": 200.0, "left_winglet": 60.0,
                                     "right_winglet": 60.0}, speed_max=5.0)  # fmt: skip
    drives = {a.joint: a for a in ac.actuators}
    ideal = {a.joint: a for a in mw.gull_wing().actuators}
    assert drives["left_wing"].kind == "servo" and drives["left_wing"].omega == ideal["left_wing"].omega
    assert drives["right_winglet"].torque_max == 60.0 and drives["right_winglet"].speed_max == 5.0
    assert drives["left_ruddervon"].kind == "ideal"  # a trim joint
    with pytest.raises(mw.InputError, match="kp"):
        mw.gull_wing().with_servos(100.0, kp=3.0)
    limits = {n: 100.0 for n in ("left_wing", "right_wing", "left_winglet", "right_winglet")}
    with pytest.raises(mw.InputError, match=r"'tail' is not a joint that gets a servo here"):
        mw.gull_wing().with_servos(limits | {"tail": 5.0})
    with pytest.raises(mw.InputError, match=r"'left_ruddervon' is not a joint that gets a servo here"):
        mw.gull_wing().with_servos(limits | {"left_ruddervon": 5.0})
    with pytest.raises(mw.InputError, match=r"torque_max = -1.0 for joint 'left_wing' is invalid"):
        mw.gull_wing().with_servos(limits | {"left_wing": -1.0})


def test_a_motor_holding_a_load_draws_steady_power_on_both_sides():
    """docs/physics.md section 8's motor model at rest: the symmetric
    gull-wing's servos holding the trim's load (qdot zero up to round-off)
    draw a constant electrical power, the same on the left and the right (a
    joint at rest is held by its motor: the rate's round-off does not switch
    the gear's efficiency), and the phase records carry the electrical
    energy, a phase beyond the run ending with it."""
    ac = mw.gull_wing().with_servos(
        150.0, gear_ratio=100.0, rotor_inertia=2e-5, torque_constant=0.05, resistance=0.3, efficiency=0.8
    )
    r = mw.simulate(ac, "flatten", t_end=1.0, progress=False)
    for side in ("wing", "winglet"):
        left, right = (ac.joint_names.index(f"{s}_{side}") for s in ("left", "right"))
        p = r.joint_electrical_power
        assert p[0, left] > 0.01  # W: holding the load costs power
        assert np.ptp(p[:, left]) < 1e-9 * p[0, left]
        np.testing.assert_allclose(p[:, right], p[:, left], rtol=1e-9)
    phases = {ph["phase"]: ph for ph in r.phase_records()}
    trimmed = phases["trimmed"]
    assert trimmed["t1"] == pytest.approx(1.0)  # the phase runs to 15 s; the run ends at 1 s
    k = ac.joint_names.index("left_wing")
    assert trimmed["electrical_energy_J"]["left_wing"] == pytest.approx(r.joint_electrical_energy[-1, k])
    df = r.energy_by_phase()
    assert np.isnan(df.loc[("trimmed", "left_ruddervon"), "electrical_energy_J"])


def test_a_frozen_linear_model_holds_the_load_driven_joints_too():
    """commands = 'frozen' holds every joint where the trim left it: with the
    wings on springs, the frozen linear model is the ideal aircraft's frozen
    at the same shape (its A to round-off), and a servo's trim, whose
    command differs from its rest position, linearizes frozen."""
    sprung = gull_with_drives({"wing": {"kind": "spring", "stiffness": 1500.0, "damping": 5.0}})
    tr = mw.trim(sprung, 70.0, 1000.0)
    frozen = mw.linearize(sprung, tr, commands="frozen")
    ideal = mw.linearize(mw.gull_wing(), tr, commands="frozen")
    np.testing.assert_allclose(frozen.A, ideal.A, rtol=0, atol=1e-7 * np.abs(ideal.A).max())
    servo = mw.gull_wing().with_servos(300.0, joints=["left_wing", "right_wing"])
    assert mw.linearize(servo, mw.trim(servo, 70.0, 1000.0), commands="frozen").A.shape == frozen.A.shape


def test_trim_holds_a_servo_against_the_shape_asked_for():
    """trim(q=...): a servo's loop holds against the q asked for, which the
    result reports as its command."""
    ac = mw.gull_wing().with_servos(300.0, joints=["left_wing", "right_wing"])
    q = ac.q0.copy()
    k = ac.joint_names.index("right_wing")
    q[k] -= 0.05
    q[ac.joint_names.index("left_wing")] -= 0.05
    tr = mw.trim(ac, 70.0, 1000.0, q=q)
    assert tr.q_command[k] == pytest.approx(q[k], abs=1e-15)
    kp = FlightModel(ac)._kp[k]
    flight = FlightModel(
        ac, aero="quasi-steady", commands=lambda t: tr.q_command, density=tr.density, thrust=tr.thrust
    )
    x = flight.initial_state(velocity_body=tr.velocity_body, attitude=tr.attitude, q=tr.q)
    dx = flight.derivative(0.0, x)
    assert abs(dx[flight.layout.qdot][k]) < 1e-6 and kp > 0


def test_drives_round_trip_through_the_aircraft_file(flexible_gull, tmp_path):
    path = tmp_path / "flexible.toml"
    path.write_text(mw.aircraft_to_toml(flexible_gull), encoding="utf-8")
    back = mw.load_aircraft(path)
    assert back.to_dict() == flexible_gull.to_dict()
    assert [a.kind for a in back.actuators] == [a.kind for a in flexible_gull.actuators]


@pytest.mark.parametrize(
    "actuator, match",
    [
        ({"kind": "motor", "omega": 10.0, "zeta": 0.8}, "kind"),
        ({"kind": "servo", "omega": 10.0, "zeta": 0.8}, "torque_max"),
        ({"kind": "servo", "kp": 1.0, "kd": 0.1, "omega": 3.0, "torque_max": 1.0}, "not both"),
        ({"kind": "servo", "kp": 1.0, "kd": 0.1, "torque_max": 1.0, "stiffness": 3.0}, "stiffness"),
        ({"kind": "servo", "kp": 1.0, "kd": 0.1, "torque_max": 1.0, "resistance": 1.0}, "torque_constant"),
        (
            {
                "kind": "servo",
                "kp": 1.0,
                "kd": 0.1,
                "torque_max": 1.0,
                "torque_constant": 0.1,
                "efficiency": 1.5,
            },
            "efficiency",
        ),
        ({"kind": "spring", "stiffness": 1.0, "torque_constant": 0.1}, "torque_constant"),
        ({"kind": "spring", "stiffness": 1.0, "rest": 0.1, "rest_deg": 3.0}, "rest"),
        ({"kind": "spring", "stiffness": 10.0, "omega": 5.0}, "omega"),
        ({"kind": "spring"}, "stiffness"),
        ({"kind": "spring", "stiffness": -1.0}, "stiffness"),
        ({"kind": "free", "stiffness": 3.0}, "stiffness"),
        ({"kind": "free", "rate_limit": 1.0}, "rate_limit"),
        ({"omega": 10.0, "zeta": 0.8, "stiffness": 2.0}, "stiffness"),
    ],
)
def test_bad_drives_are_refused_by_name(actuator, match):
    with pytest.raises(mw.ConfigError, match=match):
        two_bodies(actuator)


def test_load_driven_joints_do_not_fly_the_unsteady_lattice(flexible_gull):
    with pytest.raises(mw.InputError, match="load-driven"):
        FlightModel(flexible_gull, aero="unsteady", dt=0.001, steps=2)
