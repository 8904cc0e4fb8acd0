"""Actuator loads (docs/physics.md section 6): the generalized force Q_j each joint's
actuator must supply, exactly, with the terms that sum to it, and the
paper's Eqs. 27-30 as a second view.

    Q_j = sum_e m_e a_e . r_{e,j} - sum_i F_i . x_{i,j} - m g_b . dr_cm,j

Terms (each per joint, N m; N for prismatic joints): ``cm`` (m a_O .
dr_cm,j, the paper's Q_CM), ``rotation``, ``coriolis`` (factor 2),
``morph_accel``, ``morph_hessian``, ``aero``, ``gravity``; they sum to
``total`` to round-off. The paper's view: ``paper_cm`` (= ``cm``),
``paper_panel`` (Eq. 28, Coriolis factor 3), ``paper_panel_rate`` (Eq. 29),
``paper_mixed`` (Eq. 30 read with dr_e/dq_j), ``paper_mixed_literal`` (read
with dr_cm/dq_j); ``paper_total`` = Q_CM + Q_Panel + Q_Panel-Rate + Q_Mixed
+ aero + gravity, and ``paper_minus_exact`` its difference from ``total``
(docs/physics.md: Q_Panel-Rate + d(1/2 omega^T J omega)/dq_j).

The sums over elements and panel points run in the Rust core, one pass for
all joints (``MultibodyModel.generalized_forces``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._validate import vector3
from ..description.aircraft import Aircraft
from ..description.atmosphere import RHO_SEA_LEVEL
from ..errors import InputError
from .model import AERO_MODES, LatticeOptions, StateLayout, flight_kernel, record_slices

Vector = NDArray[np.float64]

EXACT_TERMS = ("cm", "rotation", "coriolis", "morph_accel", "morph_hessian", "aero", "gravity")
PAPER_TERMS = ("paper_cm", "paper_panel", "paper_panel_rate", "paper_mixed", "paper_mixed_literal")


@dataclass(frozen=True)
class JointLoads:
    """Generalized actuator forces at one instant, ordered as ``joint_names``,
    N m for revolute joints (N for prismatic ones), body-frame quantities.

    ``total`` and one array per term of :data:`EXACT_TERMS` and
    :data:`PAPER_TERMS`, plus ``paper_total`` and ``paper_minus_exact``.
    """

    joint_names: tuple[str, ...]
    total: Vector
    cm: Vector
    rotation: Vector
    coriolis: Vector
    morph_accel: Vector
    morph_hessian: Vector
    aero: Vector
    gravity: Vector
    paper_cm: Vector
    paper_panel: Vector
    paper_panel_rate: Vector
    paper_mixed: Vector
    paper_mixed_literal: Vector
    paper_total: Vector
    paper_minus_exact: Vector

    def as_dict(self) -> dict[str, Vector]:
        return {
            k: getattr(self, k)
            for k in ("total", *EXACT_TERMS, *PAPER_TERMS, "paper_total", "paper_minus_exact")
        }


def paper_sum(term: Callable[[str], Vector]) -> Vector:
    """The paper's total Q_CM + Q_Panel + Q_Panel-Rate + Q_Mixed + aero +
    gravity (its Eqs. 27-30 with the external terms), from ``term(name)``
    for the core's term names (N m, or N for prismatic joints)."""
    return (
        term("cm")
        + term("paper_panel")
        + term("paper_panel_rate")
        + term("paper_mixed")
        + term("aero")
        + term("gravity")
    )


def _from_core(names: tuple[str, ...], g: dict[str, Any]) -> JointLoads:
    paper_total = paper_sum(lambda term: g[term])
    core_keys = ("total", *EXACT_TERMS, *(t for t in PAPER_TERMS if t != "paper_cm"))
    return JointLoads(
        joint_names=names,
        paper_cm=g["cm"],
        paper_total=paper_total,
        paper_minus_exact=paper_total - g["total"],
        **{k: g[k] for k in core_keys},
    )


def generalized_forces(
    aircraft: Aircraft,
    q: Vector,
    qdot: Vector,
    qddot: Vector,
    velocity_body: Vector,
    omega_body: Vector,
    velocity_dot_body: Vector,
    omega_dot_body: Vector,
    gravity_body: Vector,
    point_body: NDArray[np.int64] | None = None,
    points0: Vector | None = None,
    forces: Vector | None = None,
    hessian: bool = True,
) -> JointLoads:
    """Q_j from the motion and external point forces (``points0`` in F at
    q = 0 on bodies ``point_body``, ``forces`` in F, N)."""
    model = aircraft.compile()
    if point_body is None:
        point_body, points0, forces = np.zeros(0, dtype=np.int64), np.zeros((0, 3)), np.zeros((0, 3))
    g = model.generalized_forces(
        np.ascontiguousarray(q, dtype=float),
        np.ascontiguousarray(qdot, dtype=float),
        np.ascontiguousarray(qddot, dtype=float),
        velocity_body,
        omega_body,
        velocity_dot_body,
        omega_dot_body,
        gravity_body,
        np.ascontiguousarray(point_body, dtype=np.int64),
        np.ascontiguousarray(points0, dtype=float),
        np.ascontiguousarray(forces, dtype=float),
        hessian,
    )
    return _from_core(aircraft.joint_names, g)


def joint_loads(
    aircraft: Aircraft,
    *,
    q: Any,
    qdot: Any,
    qddot: Any,
    velocity_body: Any,
    omega_body: Any,
    acceleration_body: Any,
    angular_acceleration_body: Any,
    attitude: Any = (1.0, 0.0, 0.0, 0.0),
    aero: str = "quasi-steady",
    gravity: bool = True,
    density: float = RHO_SEA_LEVEL,
    hessian: bool = True,
) -> JointLoads:
    """The generalized actuator forces at a single instant.

    Args:
        q, qdot, qddot: joint coordinates, rates, accelerations (rad, rad/s,
            rad/s^2; m for prismatic), ``aircraft.joint_names`` order.
        velocity_body: V_f, m/s. omega_body: rad/s.
        acceleration_body: Vdot_f, the body-axis derivative of V_f (u-dot,
            v-dot, w-dot), m/s^2. angular_acceleration_body: omegadot, rad/s^2.
        attitude: scalar-first quaternion (body to NED), for gravity.
        aero: ``"quasi-steady"``, ``"quasi-unsteady"`` or ``"none"``.
        gravity: include gravity. density: air density, kg/m^3.
        hessian: False drops the second-order geometric terms (paper Eq. 34).
    """

    nj = len(aircraft.joint_names)
    arrays = {}
    for name, value in (("q", q), ("qdot", qdot), ("qddot", qddot)):
        try:
            a = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            a = np.array([np.nan])  # not numbers (a string, a mapping): refused below
        if a.shape != (nj,) or not np.all(np.isfinite(a)):
            raise InputError(
                f"{name} = {value!r} is invalid: it must be {nj} finite numbers "
                f"(one per joint of {list(aircraft.joint_names)})"
            )
        arrays[name] = a
    v = vector3("velocity_body", velocity_body)
    w = vector3("omega_body", omega_body)
    vd = vector3("acceleration_body", acceleration_body)
    wd = vector3("angular_acceleration_body", angular_acceleration_body)
    quat = np.asarray(attitude, dtype=float)
    if quat.shape != (4,) or not np.all(np.isfinite(quat)) or not np.linalg.norm(quat) > 0:
        raise InputError(f"attitude = {attitude!r} is invalid: it must be a non-zero scalar-first quaternion")
    if aero not in AERO_MODES:
        raise InputError(f"aero = {aero!r} is invalid: choose one of {', '.join(AERO_MODES)}")
    if not (isinstance(density, int | float) and math.isfinite(density) and density >= 0.0):
        raise InputError(f"density = {density!r} is invalid: it must be a finite number >= 0 kg/m^3")
    kernel = flight_kernel(
        aircraft, None if aero == "none" else LatticeOptions(mode=aero), gravity=gravity, hessian=hessian
    )
    lay = StateLayout(nj)
    x = np.zeros(lay.size)
    x[lay.attitude] = quat / np.linalg.norm(quat)
    x[lay.velocity_body], x[lay.omega_body] = v, w
    x[lay.q], x[lay.qdot] = arrays["q"], arrays["qdot"]
    # Only the lattice's point forces enter Q_j (drag and thrust act on the root).
    _, rec = kernel.loads_at(x, arrays["qddot"], [*vd, *wd], float(density))
    fields = {name: rec[sl] for name, sl in record_slices(nj)}
    g = {
        term: fields[f"joint_moment_{term}"]
        for term in (*EXACT_TERMS, "paper_panel", "paper_panel_rate", "paper_mixed", "paper_mixed_literal")
    }
    g["total"] = fields["joint_moment"]
    return _from_core(aircraft.joint_names, g)
