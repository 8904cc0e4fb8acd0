"""The reference composition's extended rigid-body equations of a morphing
aircraft (docs/physics.md section 3), in Python (test-only).

:func:`body_accelerations` solves the coupled translational and rotational
equations about the body-frame origin O for (Vdot_f, omegadot) at one instant,
given the mass sums of the Rust model at (q, qdot, qddot), the body velocity
and rates, and the external loads, and reports the paper's morphing forces
F1..F4 and moments M1..M4 with the solved accelerations:

    m (Vdot_f + omega x V_f) + m omegadot x dr_cm = F_ext + m g_b + F1 + F2 + F4
    J omegadot + m dr_cm x (Vdot_f + omega x V_f)
        = tau_ext + m dr_cm x g_b - omega x J omega + M1 + M3 + M4

    F1 = -m dr_cm'', F2 = -2 m omega x dr_cm', F3 = -m omegadot x dr_cm,
    F4 = -m omega x (omega x dr_cm), M1 = -Jdot omega,
    M2 = -m dr_cm x (Vdot_f + omega x V_f), M3 = -omega x sum m r x v',
    M4 = -sum m r x v'dot.

F3 and M2 hold the unknown accelerations, so the two equations form one 6x6
system whose matrix [[m 1, -m [dr_cm x]], [m [dr_cm x], J]] is the spatial
inertia at O; it is solved every evaluation (nothing is lagged). Every vector
is in body axes F; forces in N, moments in N m about O.

The reference composition (:mod:`reference.composition`) calls it at every
evaluation through :func:`solve_accelerations` (the same solve without the
argument checks), with the lattice's apparent-mass matrix in quasi-unsteady
mode.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from morphwing._validate import cross, vector3
from morphwing.errors import InputError


def _cross_matrix(v: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


@dataclass(frozen=True)
class BodyAccelerations:
    """Solved accelerations and the morphing loads at one instant (body axes).

    Attributes:
        velocity_dot_body: Vdot_f, the body-axis derivative of V_f, m/s^2.
        omega_dot_body: omegadot, rad/s^2.
        morphing_force_f1 .. morphing_force_f4: F1..F4, N.
        morphing_moment_m1 .. morphing_moment_m4: M1..M4, N m about O.
    """

    velocity_dot_body: NDArray[np.float64]
    omega_dot_body: NDArray[np.float64]
    morphing_force_f1: NDArray[np.float64]
    morphing_force_f2: NDArray[np.float64]
    morphing_force_f3: NDArray[np.float64]
    morphing_force_f4: NDArray[np.float64]
    morphing_moment_m1: NDArray[np.float64]
    morphing_moment_m2: NDArray[np.float64]
    morphing_moment_m3: NDArray[np.float64]
    morphing_moment_m4: NDArray[np.float64]


def body_accelerations(
    sums: dict[str, Any],
    velocity_body: Any,
    omega_body: Any,
    force_body: Any = (0.0, 0.0, 0.0),
    moment_body: Any = (0.0, 0.0, 0.0),
    gravity_body: Any = (0.0, 0.0, 0.0),
    load_matrix: Any = None,
) -> BodyAccelerations:
    """Solve docs/physics.md section 3's equations at one instant.

    Args:
        sums: the mass sums at (q, qdot, qddot), as returned by
            ``Aircraft.compile().mass_sums(q, qdot, qddot)``.
        velocity_body: V_f, m/s. omega_body: omega, rad/s.
        force_body: external force other than gravity (aerodynamic, thrust), N.
        moment_body: its moment about O, N m.
        gravity_body: g_b = C^T g, m/s^2 (gravity acts at the CM).
        load_matrix: (6, 6) derivative of (force, moment) with respect to
            (Vdot_f, omegadot) for loads that depend on the accelerations
            (the quasi-unsteady lattice); the loads are then
            ``force_body, moment_body`` plus this matrix times the solved
            accelerations, and the matrix moves to the left-hand side.
    """
    v = vector3("velocity_body", velocity_body)
    w = vector3("omega_body", omega_body)
    f_ext = vector3("force_body", force_body)
    m_ext = vector3("moment_body", moment_body)
    g = vector3("gravity_body", gravity_body)
    if not float(sums["mass"]) > 0.0:
        raise InputError(f"sums['mass'] = {sums['mass']!r} is invalid: the aircraft needs a positive mass")
    if load_matrix is not None:
        load_matrix = np.asarray(load_matrix, dtype=float)
        if load_matrix.shape != (6, 6) or not np.all(np.isfinite(load_matrix)):
            raise InputError(f"load_matrix: expected a finite (6, 6) array, got shape {load_matrix.shape}")
    return solve_accelerations(sums, v, w, f_ext, m_ext, g, load_matrix)


def solve_accelerations(
    sums: dict[str, Any],
    v: NDArray[np.float64],
    w: NDArray[np.float64],
    f_ext: NDArray[np.float64],
    m_ext: NDArray[np.float64],
    g: NDArray[np.float64],
    load_matrix: NDArray[np.float64] | None = None,
) -> BodyAccelerations:
    """:func:`body_accelerations` without the argument checks (the
    per-evaluation path of the flight model, whose inputs are its own)."""
    m = float(sums["mass"])
    md = sums["first_moment"]  # m dr_cm
    md_rate = sums["first_moment_rate"]  # m dr_cm'
    md_accel = sums["first_moment_accel"]  # m dr_cm''
    j = sums["inertia"]
    j_rate = sums["inertia_rate"]
    h_rel = sums["relative_angular_momentum"]
    h_rel_rate = sums["relative_angular_momentum_rate"]

    f1 = -md_accel
    f2 = -2.0 * cross(w, md_rate)
    f4 = -cross(w, cross(w, md))
    m1 = -j_rate @ w
    m3 = -cross(w, h_rel)
    m4 = -h_rel_rate
    rhs = np.concatenate(
        [
            f_ext + m * g + f1 + f2 + f4,
            m_ext + cross(md, g) - cross(w, j @ w) + m1 + m3 + m4,
        ]
    )
    dx = _cross_matrix(md)
    spatial_inertia = np.zeros((6, 6))
    spatial_inertia[0, 0] = spatial_inertia[1, 1] = spatial_inertia[2, 2] = m
    spatial_inertia[:3, 3:] = -dx
    spatial_inertia[3:, :3] = dx
    spatial_inertia[3:, 3:] = j
    if load_matrix is not None:
        b = load_matrix
        # loads = L0 + B_V Vdot + B_w omegadot with Vdot = a_O - omega x V
        rhs = rhs - b[:, :3] @ cross(w, v)
        spatial_inertia = spatial_inertia - b
    sol = np.linalg.solve(spatial_inertia, rhs)
    a_o, w_dot = sol[:3], sol[3:]
    return BodyAccelerations(
        velocity_dot_body=a_o - cross(w, v),
        omega_dot_body=w_dot,
        morphing_force_f1=f1,
        morphing_force_f2=f2,
        morphing_force_f3=-cross(w_dot, md),
        morphing_force_f4=f4,
        morphing_moment_m1=m1,
        morphing_moment_m2=-cross(md, a_o),
        morphing_moment_m3=m3,
        morphing_moment_m4=m4,
    )


def element_masses(ac) -> NDArray[np.float64]:
    """Element masses in the compiled model's order (bodies topologically)."""
    by_name = {b.name: b for b in ac.bodies}
    return np.concatenate([by_name[n].mass_elements()[:, 0] for n in ac.body_order])


def kinetic_energy(ac, masses, q, qdot, v, w) -> float:
    """T = 1/2 sum m_e |V_f + omega x r_e + v'_e|^2 (docs/physics.md section 6)."""
    pos, _, _, vel, _ = ac.compile().element_kinematics(q, qdot, np.zeros_like(q))
    u = v[None, :] + np.cross(w[None, :], pos) + vel
    return 0.5 * float(np.sum(masses * np.einsum("ei,ei->e", u, u)))
