"""State, kinematics and the state derivative of a morphing aircraft in flight
(SPEC.md sections 3 and 4), with a fixed-step RK4 integrator.

State vector (``StateLayout``): NED position R_f (m), attitude quaternion
(scalar first, rotating F into NED), V_f (m/s, body axes), omega (rad/s, body
axes), joint coordinates q and rates qdot (one per joint, in
``aircraft.joint_names`` order).

Kinematics: Rdot_f = C V_f and quat_dot = 1/2 quat (x) (0, omega), with C the
rotation matrix of the quaternion (body to NED); g_b = C^T g with g = (0, 0,
9.80665) in NED. Each joint follows its actuator, qddot = -2 zeta w qdot -
w^2 (q - q_c(t)) (SPEC.md section 4), whatever the loads.

This module is the core the flight-dynamics work builds on: external loads
enter through a callable, so aerodynamics, thrust and trim can be added
without changing it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .aircraft import Aircraft
from .dynamics import BodyAccelerations, body_accelerations
from .errors import ConfigError

#: Standard gravity, m/s^2 (SPEC.md section 1).
G0 = 9.80665

Vector = NDArray[np.float64]
#: External loads other than gravity: (t, state, q, qdot) -> (force_body N, moment_body N m about O).
LoadsFn = Callable[[float, Vector, Vector, Vector], tuple[Vector, Vector]]
#: Joint commands: t -> q_c (one per joint, rad or m).
CommandFn = Callable[[float], Vector]


def quaternion_to_matrix(quat: Vector) -> Vector:
    """Rotation matrix C (body to NED) of a unit quaternion (w, x, y, z)."""
    w, x, y, z = quat
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def quaternion_rate(quat: Vector, omega_body: Vector) -> Vector:
    """quat_dot = 1/2 quat (x) (0, omega) (scalar first)."""
    w, x, y, z = quat
    p, q, r = omega_body
    return 0.5 * np.array(
        [-x * p - y * q - z * r, w * p + y * r - z * q, w * q + z * p - x * r, w * r + x * q - y * p]
    )


@dataclass(frozen=True)
class StateLayout:
    """Slices of the state vector for an aircraft with ``n_joints`` joints."""

    n_joints: int

    @property
    def size(self) -> int:
        return 13 + 2 * self.n_joints

    position_ned = slice(0, 3)
    attitude = slice(3, 7)
    velocity_body = slice(7, 10)
    omega_body = slice(10, 13)

    @property
    def q(self) -> slice:
        return slice(13, 13 + self.n_joints)

    @property
    def qdot(self) -> slice:
        return slice(13 + self.n_joints, 13 + 2 * self.n_joints)


class FlightModel:
    """The state derivative of an aircraft whose joints follow their actuators.

    The actuators' declared angle and rate limits are not enforced yet (the
    flight-dynamics work adds them); commands should stay inside them.

    Args:
        aircraft: the aircraft; every joint needs an ``[[actuator]]``.
        commands: joint commands q_c(t) (default: hold the reference q0).
        loads: external loads other than gravity (default: none, vacuum).
        gravity: include gravity (m g_b at the CM).
    """

    def __init__(
        self,
        aircraft: Aircraft,
        commands: CommandFn | None = None,
        loads: LoadsFn | None = None,
        gravity: bool = True,
    ) -> None:
        self.aircraft = aircraft
        self.model = aircraft.compile()
        names = aircraft.joint_names
        act = {a.joint: a for a in aircraft.actuators}
        missing = [n for n in names if n not in act]
        if missing:
            raise ConfigError(
                f"actuator: joints {missing} have no [[actuator]]; every joint needs one to fly"
            )
        self.omega_n = np.array([act[n].omega for n in names])
        self.zeta = np.array([act[n].zeta for n in names])
        self.layout = StateLayout(len(names))
        q0 = aircraft.q0
        self.commands = commands if commands is not None else (lambda t: q0)
        self.loads = loads
        self.gravity = gravity

    def joint_accelerations(self, t: float, q: Vector, qdot: Vector) -> Vector:
        """qddot = -2 zeta w qdot - w^2 (q - q_c(t)) (SPEC.md section 4)."""
        qc = np.asarray(self.commands(t), dtype=float)
        return -2.0 * self.zeta * self.omega_n * qdot - self.omega_n**2 * (q - qc)

    def evaluate(self, t: float, x: Vector) -> tuple[Vector, BodyAccelerations]:
        """The state derivative and the solved accelerations at (t, x)."""
        lay = self.layout
        quat = x[lay.attitude]
        v, w = x[lay.velocity_body], x[lay.omega_body]
        q, qd = x[lay.q], x[lay.qdot]
        qdd = self.joint_accelerations(t, q, qd)
        c = quaternion_to_matrix(quat / np.linalg.norm(quat))
        g_b = c.T @ np.array([0.0, 0.0, G0]) if self.gravity else np.zeros(3)
        f, m = self.loads(t, x, q, qd) if self.loads is not None else (np.zeros(3), np.zeros(3))
        sums = self.model.mass_sums(np.ascontiguousarray(q), np.ascontiguousarray(qd), qdd)
        acc = body_accelerations(sums, v, w, f, m, g_b)
        dx = np.empty_like(x)
        dx[lay.position_ned] = c @ v
        dx[lay.attitude] = quaternion_rate(quat, w)
        dx[lay.velocity_body] = acc.velocity_dot_body
        dx[lay.omega_body] = acc.omega_dot_body
        dx[lay.q] = qd
        dx[lay.qdot] = qdd
        return dx, acc

    def initial_state(
        self,
        velocity_body: Vector = (0.0, 0.0, 0.0),
        omega_body: Vector = (0.0, 0.0, 0.0),
        attitude: Vector = (1.0, 0.0, 0.0, 0.0),
        position_ned: Vector = (0.0, 0.0, 0.0),
        q: Vector | None = None,
        qdot: Vector | None = None,
    ) -> Vector:
        """A state vector (q defaults to q0, qdot to zero)."""
        lay = self.layout
        x = np.zeros(lay.size)
        x[lay.position_ned] = position_ned
        x[lay.attitude] = np.asarray(attitude, dtype=float) / np.linalg.norm(attitude)
        x[lay.velocity_body] = velocity_body
        x[lay.omega_body] = omega_body
        x[lay.q] = self.aircraft.q0 if q is None else q
        x[lay.qdot] = 0.0 if qdot is None else qdot
        return x

    def rk4(self, x0: Vector, t_end: float, dt: float) -> tuple[Vector, Vector]:
        """Classical fourth-order Runge-Kutta with a fixed step; the
        quaternion is renormalized after each step. Returns (times, states)."""
        n = round(t_end / dt)
        times = np.arange(n + 1) * dt
        xs = np.empty((n + 1, x0.size))
        xs[0] = x0
        x = x0.copy()
        att = self.layout.attitude
        for k in range(n):
            t = times[k]
            k1 = self.evaluate(t, x)[0]
            k2 = self.evaluate(t + dt / 2, x + dt / 2 * k1)[0]
            k3 = self.evaluate(t + dt / 2, x + dt / 2 * k2)[0]
            k4 = self.evaluate(t + dt, x + dt * k3)[0]
            x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            x[att] /= np.linalg.norm(x[att])
            xs[k + 1] = x
        return times, xs


def inertial_momenta(flight: FlightModel, x: Vector, t: float = 0.0) -> tuple[Vector, Vector]:
    """Inertial linear momentum (kg m/s) and angular momentum about the system
    CM (kg m^2/s), both in NED axes, at state x (SPEC.md section 6)."""
    lay = flight.layout
    q, qd = x[lay.q], x[lay.qdot]
    qdd = flight.joint_accelerations(t, q, qd)
    s = flight.model.mass_sums(np.ascontiguousarray(q), np.ascontiguousarray(qd), qdd)
    c = quaternion_to_matrix(x[lay.attitude])
    v, w = x[lay.velocity_body], x[lay.omega_body]
    m, md, mdr = s["mass"], s["first_moment"], s["first_moment_rate"]
    p_b = m * v + np.cross(w, md) + mdr
    h_o = s["inertia"] @ w + s["relative_angular_momentum"] + np.cross(md, v)
    d = md / m
    h_cm = h_o - np.cross(d, p_b)  # H_cm = H_O - r_cm x p
    return c @ p_b, c @ h_cm


class LatticeLoads:
    """Quasi-steady vortex-lattice loads on a morphing aircraft (SPEC.md
    section 5), usable as :class:`FlightModel`'s ``loads``.

    At each evaluation the panels are posed with their bodies at q, the
    lattice is assembled and factored, and the onset at every collocation and
    force point is ``-(V_f + omega x x_i + xdot_i)`` with ``xdot_i`` the
    panel's morphing velocity from the exact joint Jacobians. Returns the
    total aerodynamic force (N) and its moment about O (N m), body axes.

    Args:
        aircraft: the aircraft.
        density: air density, kg/m^3.
    """

    def __init__(self, aircraft: Aircraft, density: float = 1.225) -> None:
        from . import _core
        from .aero import AeroModel

        self.aircraft = aircraft
        self.density = float(density)
        self.model = aircraft.compile()
        zero = np.zeros(len(aircraft.joint_names))
        flat = AeroModel(aircraft, q=zero)  # the panels in F at q = 0
        self._strips = flat.strip_of_panel
        self._corners0 = flat.corners
        order = aircraft.body_order
        self._body = np.concatenate(
            [np.full(s.n_panels, order.index(s.body or order[0]), dtype=np.int64) for s in aircraft.surfaces]
        )
        self._points0 = np.ascontiguousarray(np.concatenate([flat.collocation_points, flat.force_points]))
        self._body2 = np.concatenate([self._body, self._body])
        self._lattice_type = _core.VortexLattice

    def panel_solution(self, velocity_body: Vector, omega_body: Vector, q: Vector, qdot: Vector):
        """(lattice, gamma, panel forces) at one instant."""
        rot, trans = self.model.body_poses(np.ascontiguousarray(q))
        corners = np.einsum("pij,pkj->pki", rot[self._body], self._corners0) + trans[self._body][:, None, :]
        lattice = self._lattice_type(np.ascontiguousarray(corners), self._strips)
        pos, vel, _ = self.model.point_kinematics(
            self._body2, self._points0, np.ascontiguousarray(q), np.ascontiguousarray(qdot)
        )
        onset = -(velocity_body[None, :] + np.cross(omega_body[None, :], pos) + vel)
        n = self._body.size
        gamma, force, _ = lattice.solve(
            np.ascontiguousarray(onset[:n]), np.ascontiguousarray(onset[n:]), self.density
        )
        return lattice, gamma, force

    def __call__(self, t: float, x: Vector, q: Vector, qdot: Vector) -> tuple[Vector, Vector]:
        lay = StateLayout(len(q))
        v, w = x[lay.velocity_body], x[lay.omega_body]
        lattice, _, force = self.panel_solution(v, w, q, qdot)
        moment = np.cross(lattice.force_points, force).sum(axis=0)
        return force.sum(axis=0), moment
