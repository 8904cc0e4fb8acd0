"""The flight kernel's multibody dynamics (docs/physics.md sections 3, 6 and
8) against an independent rigid-body engine: Pinocchio (Carpentier et al.,
"The Pinocchio C++ library", IEEE/SICE SII 2019), whose articulated-body
algorithm, composite-rigid-body mass matrix and recursive Newton-Euler
inverse dynamics share no code and no formulation with the kernel's mass
sums over elements. The engine's model is built here from the aircraft
file's description alone (joint axes and origins, each body's mass, CM and
inertia), not from the kernel's compiled elements."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import morphwing as mw
from morphwing.flight.model import FlightModel, quaternion_to_matrix
from morphwing.io.aircraft_file import parse_aircraft

G = 9.80665

#: A small plate on the base: an aircraft needs a surface, and these fly in vacuum (aero = "none").
PLATE = {
    "name": "plate",
    "sections": [{"le": [0.0, -0.1, 0.0], "chord": 0.1}, {"le": [0.0, 0.1, 0.0], "chord": 0.1}],
    "chordwise": 1,
    "spanwise": 1,
}

#: (name, parent, joint type, drive) of the random trees: a chain of four
#: below the base (revolute, prismatic, revolute, revolute) and a branch of
#: two, every drive kind among them.
TREE = [
    ("a", "base", "revolute", "spring"),
    ("b", "a", "prismatic", "ideal"),
    ("c", "b", "revolute", "free"),
    ("d", "c", "revolute", "ideal"),
    ("e", "base", "revolute", "servo"),
    ("f", "e", "prismatic", "free"),
]


def _unit(rng) -> list[float]:
    v = rng.normal(size=3)
    return list(v / np.linalg.norm(v))


def _inertia(rng) -> list[list[float]]:
    """A random physically realizable inertia tensor about the CM, kg m^2:
    random principal moments (triangle inequality held) in random axes."""
    d = rng.uniform(0.05, 0.3, 3)
    d[2] = rng.uniform(abs(d[0] - d[1]) + 0.01, d[0] + d[1] - 0.01)
    r, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return (r @ np.diag(d) @ r.T).tolist()


def random_aircraft(rng, drives: dict[str, str] | None = None) -> mw.Aircraft:
    """A random tree of :data:`TREE` (axes, origins, masses, CMs, inertias
    drawn from ``rng``; body ``c`` described by point masses), its joints'
    drive kinds as in :data:`TREE` unless ``drives`` says otherwise."""
    bodies = [{"name": "base", "mass": 3.0, "cm": [0.05, -0.02, 0.01], "inertia": _inertia(rng)}]
    actuators = []
    for name, parent, kind, drive in TREE:
        body = {
            "name": name,
            "parent": parent,
            "joint": {"type": kind, "axis": _unit(rng), "origin": list(rng.normal(0.0, 0.3, 3))},
        }
        if name == "c":
            rows = [[float(rng.uniform(0.2, 0.8)), *rng.normal(0.0, 0.3, 3)] for _ in range(4)]
            body["point_masses"] = rows
        else:
            body |= {"mass": float(rng.uniform(0.5, 2.0)), "cm": list(rng.normal(0.0, 0.3, 3))}
            body["inertia"] = _inertia(rng)
        bodies.append(body)
        drive = (drives or {}).get(name, drive)
        act = {"joint": name, "kind": drive}
        if drive == "ideal":
            act |= {"omega": 9.0, "zeta": 0.7}
        elif drive == "spring":
            act |= {"stiffness": 7.0, "damping": 0.3, "rotor_inertia": 0.01, "gear_ratio": 3.0}
        elif drive == "servo":
            act |= {"kp": 20.0, "kd": 1.5, "torque_max": 5.0, "rotor_inertia": 2e-4, "gear_ratio": 20.0}
        actuators.append(act)
    return parse_aircraft(
        {
            "name": "random tree",
            "reference": {"area": 1.0, "span": 1.0, "chord": 1.0},
            "body": bodies,
            "surface": [PLATE],
            "actuator": actuators,
        }
    )


def engine_model(ac: mw.Aircraft, armature) -> pin.Model:
    """The Pinocchio model of ``ac``, from its description: a free-flyer at
    O, and each joint's frame at its origin, parallel to F at q = 0 (every
    body frame coincides with F there), so a joint's placement in its
    parent's is the difference of their origins and its axis is the file's;
    each body's inertia about its joint's origin, from its mass, CM and
    inertia (or its point masses); gravity +z, F's z pointing down."""
    # the engine's joints in the kernel's order, so that q, v and the armature line up
    assert ac.joint_names == tuple(b.name for b in ac.bodies[1:])
    model = pin.Model()
    model.gravity = pin.Motion(np.array([0.0, 0.0, G]), np.zeros(3))
    base = ac.bodies[0]
    root = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "base")
    model.appendBodyToJoint(root, _body_inertia(base, np.zeros(3)), pin.SE3.Identity())
    index = {base.name: (root, np.zeros(3))}
    for body in ac.bodies[1:]:
        parent, parent_origin = index[body.parent]
        joint = body.joint
        origin, axis = np.asarray(joint.origin, float), np.asarray(joint.axis, float)
        revolute = joint.type == "revolute"
        kind = pin.JointModelRevoluteUnaligned if revolute else pin.JointModelPrismaticUnaligned
        placement = pin.SE3(np.eye(3), origin - parent_origin)
        jid = model.addJoint(parent, kind(axis), placement, body.name)
        model.appendBodyToJoint(jid, _body_inertia(body, origin), pin.SE3.Identity())
        index[body.name] = (jid, origin)
    model.armature = np.concatenate([np.zeros(6), armature])
    return model


def _body_inertia(body, origin) -> pin.Inertia:
    """A body's spatial inertia about ``origin`` (F at q = 0)."""
    if body.point_masses is not None:
        total = pin.Inertia.Zero()
        for m, *r in body.point_masses:
            total += pin.Inertia(float(m), np.asarray(r, float) - origin, np.zeros((3, 3)))
        return total
    return pin.Inertia(body.mass, np.asarray(body.cm, float) - origin, np.asarray(body.inertia, float))


def _random_state(rng, flight: FlightModel):
    nj = flight.layout.n_joints
    return flight.initial_state(
        velocity_body=rng.normal(0.0, 3.0, 3),
        omega_body=rng.normal(0.0, 0.8, 3),
        attitude=rng.normal(size=4),
        q=rng.normal(0.0, 0.3, nj),
        qdot=rng.normal(0.0, 1.0, nj),
    )


def _engine_state(flight: FlightModel, x):
    """Pinocchio's (q, v) of the kernel's state x: the free-flyer's
    position (irrelevant in uniform gravity) and orientation, then the joint
    coordinates; the base's velocity of O and its angular velocity in body
    axes, then the joint rates."""
    lay = flight.layout
    rot = quaternion_to_matrix(x[lay.attitude])
    quat = pin.Quaternion(rot).coeffs()  # x, y, z, w
    q = np.concatenate([np.zeros(3), quat, x[lay.q]])
    v = np.concatenate([x[lay.velocity_body], x[lay.omega_body], x[lay.qdot]])
    return q, v


def _mass_matrix(model, data, q) -> np.ndarray:
    upper = pin.crba(model, data, q)
    return np.triu(upper) + np.triu(upper, 1).T


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
def test_forward_dynamics_of_load_driven_joints_match_the_articulated_body_algorithm(seed):
    """Every joint load-driven (springs with geared rotors, a servo, free
    hinges), on a free base under gravity with no other load: the kernel's
    base accelerations (Vdot_f, omegadot, the body-axis derivatives of the
    velocity of O and of the angular velocity) and joint accelerations equal
    Pinocchio's articulated-body algorithm with the drives' forces as joint
    torques, the free-flyer's torque zero and each rotor's reflected inertia
    as the joint's armature, to 1e-9 relative."""
    rng = np.random.default_rng(seed)
    ac = random_aircraft(rng, drives={"b": "spring", "d": "free"})
    flight = FlightModel(ac, aero="none", gravity=True)
    assert flight.driven.all()
    lay = flight.layout
    model = engine_model(ac, flight.drive_inertia)
    data = model.createData()
    for _ in range(4):
        x = _random_state(rng, flight)
        dx = flight.derivative_at(0.0, x, np.zeros(lay.n_joints))
        q, v = _engine_state(flight, x)
        tau = np.concatenate([np.zeros(6), flight.drive_forces(0.0, x)])
        a = pin.aba(model, data, q, v, tau)
        mine = np.concatenate([dx[lay.velocity_body], dx[lay.omega_body], dx[lay.qdot]])
        np.testing.assert_allclose(mine, a, rtol=0, atol=1e-9 * max(np.abs(a).max(), 1.0))


@pytest.mark.parametrize("seed", [6, 7, 8, 9, 10])
def test_mixed_prescribed_and_load_driven_joints_match_the_engines_equations_of_motion(seed):
    """Prescribed (ideal) and load-driven joints mixed (docs/physics.md
    section 8): with the prescribed joints' accelerations given, the kernel's
    base and load-driven accelerations solve the engine's equations of
    motion M(q) a + h(q, v) = tau (M from the composite-rigid-body algorithm
    with the rotors' armature, h from recursive Newton-Euler at zero
    acceleration, gravity in it) on the base's and the load-driven joints'
    rows, and the kernel's exact actuator moments Q_j of the prescribed
    joints are the engine's torques on theirs (Newton-Euler at the full
    acceleration), those of the load-driven ones their drives' forces less
    their rotors' N^2 J_r qddot_j, to 1e-9 relative."""
    rng = np.random.default_rng(seed)
    ac = random_aircraft(rng)
    flight = FlightModel(ac, aero="none", gravity=True)
    lay, driven = flight.layout, flight.driven
    assert driven.any() and not driven.all()
    model = engine_model(ac, flight.drive_inertia)
    data = model.createData()
    moment = dict(flight.record_fields())["joint_moment"]
    for _ in range(4):
        x = _random_state(rng, flight)
        qdd_given = rng.normal(0.0, 2.0, lay.n_joints)
        dx, rec, _ = flight.record(0.0, x, qdd_given)
        q, v = _engine_state(flight, x)
        mass = _mass_matrix(model, data, q)
        h = pin.rnea(model, data, q, v, np.zeros(model.nv))
        unknown = np.concatenate([np.ones(6, bool), driven])
        tau = np.concatenate([np.zeros(6), flight.drive_forces(0.0, x)])
        a = np.concatenate([np.zeros(6), qdd_given])
        a[unknown] = np.linalg.solve(
            mass[np.ix_(unknown, unknown)], (tau - h - mass[:, ~unknown] @ a[~unknown])[unknown]
        )
        mine = np.concatenate([dx[lay.velocity_body], dx[lay.omega_body], dx[lay.qdot]])
        scale = max(np.abs(a).max(), 1.0)
        np.testing.assert_allclose(mine, a, rtol=0, atol=1e-9 * scale)
        # Newton-Euler at the solved accelerations: the prescribed joints'
        # torques are the kernel's actuator moments; the rest close the rows solved
        torque = pin.rnea(model, data, q, v, a)
        size = max(np.abs(torque).max(), 1.0)
        np.testing.assert_allclose(rec[moment][~driven], torque[6:][~driven], rtol=0, atol=1e-9 * size)
        np.testing.assert_allclose(torque[unknown], tau[unknown], rtol=0, atol=1e-9 * size)
        # a load-driven joint's Q_j is its drive's force less its rotor's N^2 J_r qddot_j
        rotor = flight.drive_inertia * a[6:]
        np.testing.assert_allclose(rec[moment][driven], (tau[6:] - rotor)[driven], rtol=0, atol=1e-9 * size)


@pytest.mark.parametrize("seed", [11, 12, 13])
def test_prescribed_motion_loads_match_recursive_newton_euler(seed):
    """Every joint prescribed (the paper's ideal actuators): the kernel's
    base accelerations and every joint's exact actuator moment Q_j equal
    the engine's forward dynamics of the base with the joints' accelerations
    given and its Newton-Euler torques at the result, to 1e-9 relative."""
    rng = np.random.default_rng(seed)
    ac = random_aircraft(rng, drives={name: "ideal" for name, *_ in TREE})
    flight = FlightModel(ac, aero="none", gravity=True)
    lay = flight.layout
    assert not flight.driven.any()
    model = engine_model(ac, np.zeros(lay.n_joints))
    data = model.createData()
    moment = dict(flight.record_fields())["joint_moment"]
    for _ in range(4):
        x = _random_state(rng, flight)
        qdd = rng.normal(0.0, 2.0, lay.n_joints)
        dx, rec, _ = flight.record(0.0, x, qdd)
        q, v = _engine_state(flight, x)
        mass = _mass_matrix(model, data, q)
        h = pin.rnea(model, data, q, v, np.concatenate([np.zeros(6), qdd]))
        base = np.linalg.solve(mass[:6, :6], -h[:6])
        a = np.concatenate([base, qdd])
        mine = np.concatenate([dx[lay.velocity_body], dx[lay.omega_body]])
        np.testing.assert_allclose(mine, base, rtol=0, atol=1e-9 * max(np.abs(base).max(), 1.0))
        torque = pin.rnea(model, data, q, v, a)
        assert np.abs(torque[:6]).max() < 1e-9 * np.abs(h).max()
        np.testing.assert_allclose(rec[moment], torque[6:], rtol=0, atol=1e-9 * np.abs(torque[6:]).max())
