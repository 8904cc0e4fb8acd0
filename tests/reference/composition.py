"""The reference composition: the state derivative of a flight and its
actuator loads composed in Python from the core's parts (the reference
lattice loads of :mod:`reference.aeroloads`, the mass sums of
``MultibodyModel.mass_sums``, the 6x6 solve of :mod:`reference.dynamics`,
``MultibodyModel.generalized_forces``), written independently of the Rust
flight kernel's stages. The package never imports it; the tests hold the
kernel to it (docs/physics.md sections 3 to 6).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from morphwing._validate import cross
from morphwing.description.atmosphere import G0
from morphwing.flight import FlightModel, quaternion_rate, quaternion_to_matrix
from morphwing.flight.loads import JointLoads, generalized_forces

from .aeroloads import AeroEvaluation, LatticeLoads
from .dynamics import BodyAccelerations, solve_accelerations

Vector = NDArray[np.float64]


@dataclass(frozen=True)
class Evaluation:
    """Everything one evaluation of the state derivative computed.

    Attributes:
        accelerations: the solved (Vdot_f, omegadot) and F1..F4, M1..M4.
        qddot: joint accelerations, rad/s^2 (m/s^2).
        density: air density, kg/m^3.
        aero_force, aero_moment: lattice force (N) and moment about O (N m),
            unsteady part at the solved accelerations included.
        drag_force, drag_moment: non-lifting drag and its moment about O.
        thrust_force, thrust_moment: thrust and its moment about O.
        aero: the lattice evaluation (panel forces), or None.
    """

    accelerations: BodyAccelerations
    qddot: Vector
    density: float
    aero_force: Vector
    aero_moment: Vector
    drag_force: Vector
    drag_moment: Vector
    thrust_force: Vector
    thrust_moment: Vector
    aero: AeroEvaluation | None


def lattice_point_forces(lattice: LatticeLoads, ev: AeroEvaluation, accelerations: Vector):
    """(point_body, points0, forces) of a lattice evaluation: the
    Kutta-Joukowski forces at the force points and, in quasi-unsteady mode,
    the unsteady forces at the panel centroids at the solved accelerations."""
    n = lattice.n_panels
    body = lattice._body
    points = lattice._points0[n:]
    forces = ev.panel_force
    unsteady = ev.unsteady_panel_force(accelerations)
    if unsteady is not None:
        body = np.concatenate([body, body])
        points = np.concatenate([points, lattice._centroids0])
        forces = np.concatenate([forces, unsteady])
    return body, points, forces


class Composition:
    """The flight model ``flight`` (its aircraft, commands, thrust, density,
    loads, gravity, Hessian terms) with its derivative composed in Python
    on a reference lattice (``reuse=False``: every evaluation posed, assembled
    and solved afresh, unless ``lattice`` is given)."""

    def __init__(self, flight: FlightModel, lattice: LatticeLoads | None = None) -> None:
        self.flight = flight
        if lattice is None and flight.lattice is not None:
            lattice = LatticeLoads(flight.aircraft, mode=flight.lattice.mode, reuse=False)
        self.lattice = lattice

    def evaluate(self, t: float, x: Vector, qddot: Vector | None = None) -> tuple[Vector, Evaluation]:
        """The state derivative and everything computed with it at (t, x)
        (joint accelerations from the actuators unless ``qddot`` is given)."""
        fl = self.flight
        lay = fl.layout
        quat = x[lay.attitude]
        v, w = x[lay.velocity_body], x[lay.omega_body]
        q, qd = x[lay.q], x[lay.qdot]
        qdd = fl.joint_accelerations(t, q, qd, x) if qddot is None else qddot
        c = quaternion_to_matrix(quat / np.linalg.norm(quat))
        g_b = c.T @ np.array([0.0, 0.0, G0]) if fl.gravity else np.zeros(3)
        zero = np.zeros(3)
        ac = fl.aircraft
        drag_area = ac.drag.cd0 * ac.reference.area + ac.drag.fuselage_area
        rho = fl.air_density(x) if (self.lattice is not None or drag_area) else 0.0
        f_ext, m_ext = np.zeros(3), np.zeros(3)
        aero_ev = None
        load_matrix = None
        if self.lattice is not None:
            aero_ev = self.lattice.evaluate(v, w, q, qd, qdd, rho)
            f_ext += aero_ev.force
            m_ext += aero_ev.moment
            load_matrix = aero_ev.load_matrix
        drag_f, drag_m = zero, zero
        if drag_area > 0.0 and self.lattice is not None:
            u = -v  # air relative to O (no wind)
            drag_f = 0.5 * rho * float(np.linalg.norm(u)) * drag_area * u
            drag_m = cross(np.asarray(ac.reference.point), drag_f)
            f_ext += drag_f
            m_ext += drag_m
        thr_f, thr_m = zero, zero
        if fl.has_thrust:
            spec = ac.thrust
            assert spec is not None
            thr_f = float(fl.thrust_fn(t)) * np.asarray(spec.direction)
            thr_m = cross(np.asarray(spec.point), thr_f)
            f_ext += thr_f
            m_ext += thr_m
        if fl.loads is not None:
            fu, mu = fl.loads(t, x, q, qd)
            f_ext += fu
            m_ext += mu
        sums = fl.model.mass_sums(np.ascontiguousarray(q), np.ascontiguousarray(qd), qdd, fl.hessian)
        acc = solve_accelerations(sums, v, w, f_ext, m_ext, g_b, load_matrix)
        af = aero_ev.force if aero_ev is not None else zero
        am = aero_ev.moment if aero_ev is not None else zero
        if load_matrix is not None:
            extra = load_matrix @ np.concatenate([acc.velocity_dot_body, acc.omega_dot_body])
            af, am = af + extra[:3], am + extra[3:]
        dx = np.empty_like(x)
        dx[lay.position_ned] = c @ v
        dx[lay.attitude] = quaternion_rate(quat, w)
        dx[lay.velocity_body] = acc.velocity_dot_body
        dx[lay.omega_body] = acc.omega_dot_body
        dx[lay.q] = qd
        dx[lay.qdot] = qdd
        return dx, Evaluation(acc, qdd, rho, af, am, drag_f, drag_m, thr_f, thr_m, aero_ev)

    def joint_loads(self, x: Vector, ev: Evaluation, hessian: bool | None = None) -> JointLoads:
        """The generalized actuator forces Q_j and their terms (docs/physics.md
        section 6) of an evaluation ``ev`` at state ``x``."""
        fl = self.flight
        lay = fl.layout
        acc = ev.accelerations
        accel = np.concatenate([acc.velocity_dot_body, acc.omega_dot_body])
        quat = x[lay.attitude] / np.linalg.norm(x[lay.attitude])
        g_b = quaternion_to_matrix(quat).T @ np.array([0.0, 0.0, G0]) if fl.gravity else np.zeros(3)
        body = points = forces = None
        if self.lattice is not None and ev.aero is not None:
            body, points, forces = lattice_point_forces(self.lattice, ev.aero, accel)
        return generalized_forces(
            fl.aircraft,
            x[lay.q],
            x[lay.qdot],
            ev.qddot,
            x[lay.velocity_body],
            x[lay.omega_body],
            acc.velocity_dot_body,
            acc.omega_dot_body,
            g_b,
            body,
            points,
            forces,
            fl.hessian if hessian is None else hessian,
        )
