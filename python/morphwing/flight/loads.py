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

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..description.aircraft import Aircraft, check_instant_aero
from ..description.atmosphere import RHO_SEA_LEVEL
from ..errors import InputError
from .model import LatticeOptions, StateLayout, flight_kernel, record_slices

Vector = NDArray[np.float64]

EXACT_TERMS = ("cm", "rotation", "coriolis", "morph_accel", "morph_hessian", "aero", "gravity")
PAPER_TERMS = ("paper_cm", "paper_panel", "paper_panel_rate", "paper_mixed", "paper_mixed_literal")


@dataclass(frozen=True)
class JointLoads:
    """Generalized actuator forces at one instant (arrays of shape
    (n_joints,)) or at many ((n_instants, n_joints)), ordered as
    ``joint_names``, N m for revolute joints (N for prismatic ones),
    body-frame quantities.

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


def _instants(name: str, value: Any, width: int | None, what: str) -> NDArray[np.float64]:
    """``value`` as (n, width) float64 rows (one row per instant; a single
    row for an instant given alone), or an InputError naming ``name``.
    ``width`` None: a scalar per instant, (n, 1)."""
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        a = np.array([np.nan])  # not numbers (a string, a mapping): refused below
    shape = (width,) if width is not None else ()
    ok = a.shape == shape or (a.ndim == len(shape) + 1 and a.shape[1:] == shape and a.shape[0] >= 1)
    if not ok or not np.all(np.isfinite(a)):
        shown = f"an array of shape {a.shape}" if a.ndim > 1 or a.size > 12 else repr(value)
        raise InputError(
            f"{name} = {shown} is invalid: it must be {what}, or an array of them with one row per instant"
        )
    return a.reshape(-1, width if width is not None else 1)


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
    density: Any = RHO_SEA_LEVEL,
    hessian: bool = True,
) -> JointLoads:
    """The generalized actuator forces at one instant, or at many in one call.

    Each argument is the value at one instant, or an array of them with one
    row per instant (``q`` of shape (n, n_joints), ``velocity_body`` (n, 3),
    ``density`` (n,), ...); values given once hold for every instant. With
    rows, every array of the result has a leading axis of the n instants.

    Args:
        aircraft: the aircraft.
        q: joint coordinates, rad (m for prismatic joints), ``aircraft.joint_names`` order.
        qdot: joint rates, rad/s (m/s).
        qddot: joint accelerations, rad/s^2 (m/s^2).
        velocity_body: V_f, the velocity of O in body axes, m/s.
        omega_body: the angular velocity in body axes, rad/s.
        acceleration_body: Vdot_f, the body-axis derivative of V_f (u-dot,
            v-dot, w-dot), m/s^2.
        angular_acceleration_body: omegadot, rad/s^2.
        attitude: scalar-first quaternion (body to NED), for gravity.
        aero: ``"quasi-steady"``, ``"quasi-unsteady"`` or ``"none"``.
        gravity: include gravity.
        density: air density, kg/m^3.
        hessian: False drops the second-order geometric terms (paper Eq. 34).
    """

    names = aircraft.joint_names
    nj = len(names)
    per_joint = f"{nj} finite numbers (one per joint of {list(names)})"
    rows = {
        "q": _instants("q", q, nj, per_joint),
        "qdot": _instants("qdot", qdot, nj, per_joint),
        "qddot": _instants("qddot", qddot, nj, per_joint),
        "velocity_body": _instants("velocity_body", velocity_body, 3, "3 finite numbers"),
        "omega_body": _instants("omega_body", omega_body, 3, "3 finite numbers"),
        "acceleration_body": _instants("acceleration_body", acceleration_body, 3, "3 finite numbers"),
        "angular_acceleration_body": _instants(
            "angular_acceleration_body", angular_acceleration_body, 3, "3 finite numbers"
        ),
        "attitude": _instants("attitude", attitude, 4, "a non-zero scalar-first quaternion (4 numbers)"),
        "density": _instants("density", density, None, "a finite number >= 0 kg/m^3"),
    }
    counts = {len(r) for r in rows.values()} - {1}
    if len(counts) > 1:
        given = {k: len(r) for k, r in rows.items() if len(r) > 1}
        raise InputError(
            f"the arrays of instants differ in length: {given}; give one row per instant in each"
        )
    n = counts.pop() if counts else 1
    single = (
        all(np.ndim(v) <= 1 for v in (q, qdot, qddot))
        and all(
            np.ndim(v) <= 1 for v in (velocity_body, omega_body, acceleration_body, angular_acceleration_body)
        )
        and np.ndim(attitude) <= 1
        and np.ndim(density) == 0
    )
    norms = np.linalg.norm(rows["attitude"], axis=1)
    if not np.all(norms > 0):
        raise InputError(f"attitude = {attitude!r} is invalid: it must be a non-zero scalar-first quaternion")
    if np.any(rows["density"] < 0.0):
        raise InputError(f"density = {density!r} is invalid: it must be a finite number >= 0 kg/m^3")
    check_instant_aero(aero)
    kernel = flight_kernel(
        aircraft, None if aero == "none" else LatticeOptions(mode=aero), gravity=gravity, hessian=hessian
    )
    lay = StateLayout(nj)
    terms = (*EXACT_TERMS, "paper_panel", "paper_panel_rate", "paper_mixed", "paper_mixed_literal")
    out: dict[str, list[Vector]] = {t: [] for t in ("total", *terms)}
    slices = record_slices(nj)

    def row(key: str, k: int) -> Vector:
        r = rows[key]
        return r[k if len(r) > 1 else 0]

    for k in range(n):
        x = np.zeros(lay.size)
        quat = row("attitude", k)
        x[lay.attitude] = quat / np.linalg.norm(quat)
        x[lay.velocity_body], x[lay.omega_body] = row("velocity_body", k), row("omega_body", k)
        x[lay.q], x[lay.qdot] = row("q", k), row("qdot", k)
        accel = [*row("acceleration_body", k), *row("angular_acceleration_body", k)]
        # Only the lattice's point forces enter Q_j (drag and thrust act on the root).
        _, rec = kernel.loads_at(x, row("qddot", k), accel, float(row("density", k)[0]))
        fields = {name: rec[sl] for name, sl in slices}
        for t in terms:
            out[t].append(fields[f"joint_moment_{t}"])
        out["total"].append(fields["joint_moment"])
    g = {t: (v[0] if single else np.array(v)) for t, v in out.items()}
    return _from_core(names, g)
