"""Static and dynamic stability of a morphing aircraft at any shape.

- :func:`stability_derivatives`: the aerodynamic derivatives of the vortex
  lattice at an operating point and a joint configuration (AVL's stability
  and control derivatives, body and stability axes), the neutral point and
  the static margin.
- :func:`linearize`: the linear model ``xdot = A x + B u, y = C x + D u`` of
  the whole flight model (rigid body, joints and their actuators, the
  lattice) about a trim point or any state, and :meth:`LinearModel.modes`:
  its eigenvalues, named (short period, phugoid, roll subsidence, spiral,
  Dutch roll, the actuator modes of each joint).
- :func:`modes_along`: the modes at each frozen shape of a joint path
  (re-trimmed at each shape, or not).

Conventions (the physics page's sections 1 and 5): body axes x forward, y
right, z down; alpha and beta define the velocity of the reference point
relative to the air, ``V (cos a cos b, sin b, sin a cos b)``; moments and
rates are about the reference point; rates are made dimensionless as
``p b / 2V``, ``q c / 2V``, ``r b / 2V``. Stability axes are the body axes
turned about y by alpha (x along the projection of the velocity on the body
x-z plane).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..aero.steady import AeroModel, OperatingPoint
from ..description.aircraft import Actuator, Aircraft, check_instant_aero
from ..description.atmosphere import G0
from ..errors import ConfigError, InputError, MorphwingError
from .model import FlightModel, LatticeOptions, euler_to_quaternion, quaternion_to_euler
from .trim import ALPHA_LIMIT_DEG, TrimResult

Vector = NDArray[np.float64]

#: Coefficients whose derivatives are reported, in this order.
COEFFICIENTS = ("CL", "CD", "CY", "Cl", "Cm", "Cn")


def _shape(aircraft: Aircraft, q: Any, where: str = "q") -> Vector:
    """A joint configuration checked against the joints' declared limits."""
    names = aircraft.joint_names
    if q is None:
        return aircraft.q0.copy()
    try:
        arr = np.array(q, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(
            f"{where} = {q!r} is invalid: give {len(names)} numbers, one per joint ({', '.join(names)})"
        ) from None
    if arr.shape != (len(names),) or not np.all(np.isfinite(arr)):
        raise InputError(
            f"{where} = {q!r} is invalid: give {len(names)} finite numbers, one per joint "
            f"({', '.join(names) or 'none'})"
        )
    kinds = aircraft.joint_types
    for k, (name, lo, hi) in enumerate(zip(names, *aircraft.joint_limits(), strict=True)):
        if not lo - 1e-12 <= arr[k] <= hi + 1e-12:
            rev = kinds[name] == "revolute"
            f, unit = (math.degrees, "deg") if rev else ((lambda v: v), "m")
            raise InputError(
                f"{where}[{name!r}] = {f(arr[k]):.6g} {unit} lies outside the joint's actuator limits "
                f"[{f(lo):g}, {f(hi):g}] {unit}"
            )
    return arr


# ---------------------------------------------------------------------------
# Stability derivatives of the lattice


@dataclass(frozen=True)
class StabilityDerivatives:
    """The lattice's derivatives at one operating point and shape.

    Attributes:
        operating_point: the point (speed, alpha, beta, rates, density).
        q: the joint coordinates, rad (m for prismatic joints).
        joint_names: the joints whose control derivatives are given.
        coefficients: CL, CD (induced, near field), CY, Cl, Cm, Cn at the
            point, body axes, moments about the reference point.
        derivatives: read-only mapping ``"<coefficient>_<variable>"`` -> value:
            every coefficient of :data:`COEFFICIENTS` against ``alpha``,
            ``beta`` (per rad), ``p``, ``q``, ``r`` (per unit p b/2V, q c/2V,
            r b/2V; rates about the reference point) and each joint (per rad,
            per m for prismatic joints), body axes.
        stability_axis: the same in stability axes: ``Cl_s``, ``Cn_s`` (the
            rolling and yawing moments about the stability x and z axes)
            against ``alpha``, ``beta``, ``p_s``, ``q``, ``r_s`` (stability-axis
            rates) and the joints; CL, CD, CY, Cm are the same in both frames
            (their rate derivatives are taken against ``p_s``, ``r_s``).
        neutral_point: (3,) m, body axes: the point on the body x axis
            through the reference point about which the pitching moment does
            not change with alpha, ``x_ref + c Cm_alpha / CN_alpha`` with CN =
            -F_z / (q S) the normal-force coefficient (AVL's ``Xnp = Xref -
            Cref Cma / CLa``, in its x-aft axes, takes CL_alpha for CN_alpha;
            the two differ by about CD).
        static_margin: ``(x_cm - x_np) / c``, the CM of the aircraft at ``q``
            (O for an aircraft without masses; positive: the neutral point aft
            of the CM).
        cm_body: (3,) the CM at ``q``, m, body axes.
        control_step: the joint step of the control derivatives' central
            differences (rad or m; Richardson-extrapolated from it and half of it).
    """

    operating_point: OperatingPoint
    q: Vector = field(repr=False)
    joint_names: tuple[str, ...]
    coefficients: Mapping[str, float]
    derivatives: Mapping[str, float] = field(repr=False)
    stability_axis: Mapping[str, float] = field(repr=False)
    neutral_point: Vector = field(repr=False)
    static_margin: float
    cm_body: Vector = field(repr=False)
    control_step: float = field(repr=False)

    def __getitem__(self, key: str) -> float:
        return self.derivatives[key]

    def to_dict(self) -> dict[str, Any]:
        op = self.operating_point
        return {
            "speed": op.speed,
            "alpha_deg": op.alpha_deg,
            "beta_deg": op.beta_deg,
            "rates": list(op.rates),
            "density": op.density,
            "q": [float(v) for v in self.q],
            "joint_names": list(self.joint_names),
            "coefficients": dict(self.coefficients),
            "derivatives": dict(self.derivatives),
            "stability_axis": dict(self.stability_axis),
            "neutral_point": [float(v) for v in self.neutral_point],
            "static_margin": self.static_margin,
            "cm_body": [float(v) for v in self.cm_body],
        }

    def table(self) -> str:
        """An AVL-like table (body axes, then stability axes)."""
        op = self.operating_point
        lines = [
            f"V = {op.speed:g} m/s, alpha = {op.alpha_deg:.6g} deg, beta = {op.beta_deg:.6g} deg, "
            f"rho = {op.density:.6g} kg/m^3",
            "  " + "  ".join(f"{k} = {v: .6f}" for k, v in self.coefficients.items()),
            "",
            "body axes (moments and rates about the reference point; per rad, per unit p b/2V, q c/2V, "
            "r b/2V)",
        ]
        variables = ["alpha", "beta", "p", "q", "r", *self.joint_names]
        w = max(12, *(len(v) + 2 for v in variables))
        lines.append(f"  {'':6s}" + "".join(f"{v:>{w}s}" for v in variables))
        for c in COEFFICIENTS:
            lines.append(f"  {c:6s}" + "".join(f"{self.derivatives[f'{c}_{v}']:{w}.6f}" for v in variables))
        lines += ["", "stability axes (rates p_s, r_s about the stability axes)"]
        svars = ["alpha", "beta", "p_s", "q", "r_s", *self.joint_names]
        lines.append(f"  {'':6s}" + "".join(f"{v:>{w}s}" for v in svars))
        for c in ("CL", "CD", "CY", "Cl_s", "Cm", "Cn_s"):
            lines.append(f"  {c:6s}" + "".join(f"{self.stability_axis[f'{c}_{v}']:{w}.6f}" for v in svars))
        np_ = self.neutral_point
        lines += [
            "",
            f"  neutral point  x = {np_[0]:.6f} m (body axes); CM x = {self.cm_body[0]:.6f} m; "
            f"static margin {self.static_margin:.4f} c",
        ]
        return "\n".join(lines) + "\n"


def _coefficients(
    force: Vector, moment: Vector, lift: Vector, vel_hat: Vector, qs: float, span: float, chord: float
) -> Vector:
    """(CL, CD, CY, Cl, Cm, Cn) of a body-axis force (N) and moment about the
    reference point (N m), lift and drag on the given axes (linear in both, so
    it reduces their derivatives too)."""
    return np.array(
        [
            force @ lift / qs,
            -force @ vel_hat / qs,
            force[1] / qs,
            moment[0] / (qs * span),
            moment[1] / (qs * chord),
            moment[2] / (qs * span),
        ]
    )


def stability_derivatives(
    aircraft: Aircraft,
    op: OperatingPoint,
    *,
    q: Any = None,
    alpha_limit_deg: float = ALPHA_LIMIT_DEG,
    control_step: float = 2e-3,
    controls: bool = True,
) -> StabilityDerivatives:
    """The lattice's stability and control derivatives at ``op`` and shape ``q``.

    The lattice is linear in its onset: six unit solutions (the velocity of
    the reference point along x, y, z and the rotations about the reference
    point) give the circulations and the local velocities at the force points
    of any rigid-body onset, and the panel forces ``rho Gamma (V_local x l)``
    are a quadratic form in the six onset coefficients. The derivatives with
    respect to alpha, beta and the rates are that form's exact derivatives
    composed with the analytic derivatives of the onset (no differences).
    The control derivatives move the lattice itself (a joint turns or slides
    its panels): they are central differences of whole-lattice solutions at
    ``q +- h`` and ``q +- h/2``, Richardson-extrapolated (error O(h^4), about
    1e-10 relative at the default ``h``).

    Args:
        aircraft: the aircraft.
        op: the operating point; here its velocity is the reference point's
            and its rates are about the reference point (``analyze`` reads the
            velocity as that of ``op.about``, O by default: the two agree at
            zero rates, with the reference point at O, or with ``about`` the
            reference point, as :func:`~morphwing.aero.avl_operating_point`
            sets it). An ``about`` elsewhere is refused.
        q: joint coordinates (default ``aircraft.q0``), inside the actuators'
            declared limits.
        alpha_limit_deg: the largest |alpha| the lattice is trusted at, deg.
        control_step: h of the control derivatives, rad (m for prismatic joints).
        controls: compute the control derivatives (False: the joints' columns
            are left out, and the cost is one lattice instead of 1 + 4 per joint).
    """
    if not isinstance(op, OperatingPoint):
        raise InputError(f"op = {op!r} is invalid: give a morphwing.OperatingPoint")
    if op.about is not None and not np.allclose(op.about, aircraft.reference.point, rtol=0.0, atol=1e-12):
        raise InputError(
            f"op.about = {op.about} is invalid here: the derivatives take the velocity of the reference "
            f"point {aircraft.reference.point}; give about=None or the reference point"
        )
    if abs(op.alpha_deg) > alpha_limit_deg:
        raise InputError(
            f"op.alpha_deg = {op.alpha_deg:g} is outside the lattice's range "
            f"(|alpha| <= {alpha_limit_deg:g} deg)"
        )
    if not (math.isfinite(control_step) and 0.0 < control_step <= 0.05):
        raise InputError(f"control_step = {control_step!r} is invalid: it must be in (0, 0.05] rad (or m)")
    qv = _shape(aircraft, q)
    names = aircraft.joint_names
    taken = {"alpha", "beta", "p", "q", "r", "p_s", "r_s"} & set(names)
    if taken:
        raise ConfigError(
            f"joint {sorted(taken)[0]!r}: its name is also a derivative variable "
            "(alpha, beta, p, q, r, p_s, r_s); rename the body"
        )
    ref = aircraft.reference
    xref = np.asarray(ref.point, dtype=float)
    model = AeroModel(aircraft, q=qv)
    lat = model.lattice_at(op.mach)
    cpts, fpts = model.collocation_points, model.force_points
    comps = aircraft.panel_components()  # the force points see other components through finite cores
    n = cpts.shape[0]
    # Six unit onsets: air velocity relative to a point x per unit V_ref_k
    # and per unit omega_k about the reference point.
    on_c = np.empty((6, n, 3))
    on_f = np.empty((6, n, 3))
    eye = np.eye(3)
    for k in range(3):
        on_c[k], on_f[k] = -eye[k], -eye[k]
        on_c[3 + k] = -np.cross(eye[k], cpts - xref)
        on_f[3 + k] = -np.cross(eye[k], fpts - xref)
    rhs = -np.einsum("kni,ni->nk", on_c, model.normals)
    gam = lat.solve_system(np.ascontiguousarray(rhs)).T  # (6, n)
    # Local velocity at the force points per unit: onset + induced.
    vloc = np.empty((6, n, 3))
    for k in range(6):
        vloc[k] = on_f[k] + lat.induced_velocity(fpts, np.ascontiguousarray(gam[k]), components=comps)
    legs = model.bound_vectors
    rho = op.density
    a, b = math.radians(op.alpha_deg), math.radians(op.beta_deg)
    speed = op.speed
    c0 = np.concatenate([op.velocity_body, np.asarray(op.rates, dtype=float)])
    g = c0 @ gam
    vl = np.einsum("k,kni->ni", c0, vloc)
    panel = rho * g[:, None] * np.cross(vl, legs)
    arm = fpts - xref
    force = panel.sum(axis=0)
    moment = np.cross(arm, panel).sum(axis=0)
    # d(panel forces)/d(c_k) = rho (Gamma_k (V x l) + Gamma (V_k x l)).
    vxl = np.cross(vl, legs)
    dforce = np.empty((6, 3))
    dmoment = np.empty((6, 3))
    for k in range(6):
        dp = rho * (gam[k][:, None] * vxl + g[:, None] * np.cross(vloc[k], legs))
        dforce[k] = dp.sum(axis=0)
        dmoment[k] = np.cross(arm, dp).sum(axis=0)
    qs = op.dynamic_pressure * ref.area
    vel = op.velocity_body
    vhat = vel / speed
    lift = np.array([math.sin(a), 0.0, -math.cos(a)])
    coefs_of = lambda f, m: _coefficients(f, m, lift, vhat, qs, ref.span, ref.chord)  # noqa: E731
    coeffs = dict(zip(COEFFICIENTS, (float(c) for c in coefs_of(force, moment)), strict=True))
    dv_da = speed * np.array([-math.sin(a) * math.cos(b), 0.0, math.cos(a) * math.cos(b)])
    dv_db = speed * np.array([-math.cos(a) * math.sin(b), math.cos(b), -math.sin(a) * math.sin(b)])
    columns: dict[str, Vector] = {}
    for var, dc, dvh in (
        ("alpha", np.concatenate([dv_da, np.zeros(3)]), dv_da / speed),
        ("beta", np.concatenate([dv_db, np.zeros(3)]), dv_db / speed),
        ("p", np.array([0, 0, 0, 2 * speed / ref.span, 0, 0]), np.zeros(3)),
        ("q", np.array([0, 0, 0, 0, 2 * speed / ref.chord, 0]), np.zeros(3)),
        ("r", np.array([0, 0, 0, 0, 0, 2 * speed / ref.span]), np.zeros(3)),
    ):
        col = coefs_of(dc @ dforce, dc @ dmoment)
        col[1] -= force @ dvh / qs  # the drag axis turns with the velocity
        if var == "alpha":  # the lift direction turns with alpha
            col[0] += force @ np.array([math.cos(a), 0.0, math.sin(a)]) / qs
            dfz_alpha = float((dc @ dforce)[2])
        columns[var] = col

    # Control derivatives: the lattice moved by each joint, at the same flight
    # condition (the velocity is the reference point's, the rates about it).
    op_o = dataclasses.replace(op, about=tuple(float(x) for x in xref))
    h = float(control_step)
    for j, name in enumerate(names if controls else ()):
        vals = {}
        for s in (-1.0, -0.5, 0.5, 1.0):
            qq = qv.copy()
            qq[j] += s * h
            r = AeroModel(aircraft, q=qq).analyze(op_o)
            vals[s] = coefs_of(r.force_body, r.moment_body)  # on the reference point's velocity
        d1 = (vals[1.0] - vals[-1.0]) / (2 * h)
        d2 = (vals[0.5] - vals[-0.5]) / h
        columns[name] = (4.0 * d2 - d1) / 3.0

    derivs: dict[str, float] = {}
    for var, col in columns.items():
        for c, v in zip(COEFFICIENTS, col, strict=True):
            derivs[f"{c}_{var}"] = float(v)
    # Stability axes.
    ca, sa = math.cos(a), math.sin(a)
    stab: dict[str, float] = {}
    shown = names if controls else ()
    svars = {"alpha": "alpha", "beta": "beta", "q": "q", **{nm: nm for nm in shown}}

    def to_stability_axes(sv: str, col: Vector) -> None:
        vals = dict(zip(COEFFICIENTS, col, strict=True))
        vals["Cl_s"] = ca * vals["Cl"] + sa * vals["Cn"]
        vals["Cn_s"] = -sa * vals["Cl"] + ca * vals["Cn"]
        for cname in ("CL", "CD", "CY", "Cl_s", "Cm", "Cn_s"):
            stab[f"{cname}_{sv}"] = float(vals[cname])

    for sv, var in svars.items():
        to_stability_axes(sv, columns[var])
    # d/dp_s = cos a d/dp + sin a d/dr; d/dr_s = -sin a d/dp + cos a d/dr.
    to_stability_axes("p_s", ca * columns["p"] + sa * columns["r"])
    to_stability_axes("r_s", -sa * columns["p"] + ca * columns["r"])
    cm = aircraft.mass_properties(qv).cm_body if aircraft.bodies else np.zeros(3)
    # The point on the body x axis through the reference point about which
    # the pitching moment does not change with alpha: M_y - (x_ref - x) F_z
    # stationary. (Body x points forward: a negative Cm_alpha puts it aft.)
    x_np = xref[0] - derivs["Cm_alpha"] * qs * ref.chord / dfz_alpha
    return StabilityDerivatives(
        operating_point=op,
        q=qv,
        joint_names=tuple(shown),
        coefficients=MappingProxyType(coeffs),
        derivatives=MappingProxyType(derivs),
        stability_axis=MappingProxyType(stab),
        neutral_point=np.array([x_np, xref[1], xref[2]]),
        static_margin=float((cm[0] - x_np) / ref.chord),
        cm_body=np.asarray(cm, dtype=float),
        control_step=h,
    )


# ---------------------------------------------------------------------------
# Linear models of the whole flight model


@dataclass(frozen=True)
class Mode:
    """One eigenvalue of a linear model (one of each complex-conjugate pair).

    Attributes:
        name: what the mode is (``"short period"``, ``"phugoid"``, ``"roll
            subsidence"``, ``"spiral"``, ``"Dutch roll"``, ``"actuator
            <joint>"``, ``"heading"``, ...), from its shape and frequency;
            a mode of load-driven joints is named by their drive and the
            one or two joints it lies in (``"spring left_wing,
            right_wing 1"``).
        eigenvalue: lambda, 1/s (imaginary part >= 0).
        natural_frequency: |lambda|, rad/s.
        frequency_hz: damped frequency |Im lambda| / 2 pi, Hz (0 for a real root).
        damping_ratio: -Re lambda / |lambda| (1 or -1 for a real root, 0 for lambda = 0).
        period: 2 pi / |Im lambda|, s (inf for a real root).
        time_to_half: ln 2 / -Re lambda for a stable mode, s (None otherwise).
        time_to_double: ln 2 / Re lambda for an unstable mode, s (None otherwise).
        dominant_state: the state with the largest normalized component of the
            eigenvector (velocities over the airspeed, rates and joint rates
            over |lambda|).
        shape: the eigenvector, normalized the same way, largest component 1.
    """

    name: str
    eigenvalue: complex
    natural_frequency: float
    frequency_hz: float
    damping_ratio: float
    period: float
    time_to_half: float | None
    time_to_double: float | None
    dominant_state: str
    shape: NDArray[np.complex128] = field(repr=False)

    @property
    def stable(self) -> bool:
        return self.eigenvalue.real < 0.0

    def to_dict(self) -> dict[str, Any]:
        lam = self.eigenvalue
        return {
            "name": self.name,
            "eigenvalue": [lam.real, lam.imag],
            "natural_frequency": self.natural_frequency,
            "frequency_hz": self.frequency_hz,
            "damping_ratio": self.damping_ratio,
            "period": None if math.isinf(self.period) else self.period,
            "time_to_half": self.time_to_half,
            "time_to_double": self.time_to_double,
            "dominant_state": self.dominant_state,
        }


_LONGITUDINAL = {"x_ned", "z_ned", "theta", "u", "w", "q"}
_LATERAL = {"y_ned", "phi", "psi", "v", "p", "r"}
_NEUTRAL_NAMES = {
    "psi": "heading",
    "x_ned": "position north",
    "y_ned": "position east",
    "z_ned": "altitude",
}
_NEUTRAL = tuple(_NEUTRAL_NAMES.values())
#: How the modes of joints are named: by their drive (an ideal actuator's "actuator").
_JOINT_MODES = ("actuator", "servo", "spring", "free")

_ORDER = ("short period", "phugoid", "roll subsidence", "Dutch roll", "spiral")


def modes_table(modes: Sequence[Mode]) -> str:
    """A table of modes: name, eigenvalue, frequency, damping, time to half or double."""
    lines = [
        f"  {'mode':<28s} {'eigenvalue (1/s)':>26s} {'f (Hz)':>8s} {'period (s)':>10s} {'zeta':>8s} "
        f"{'t_half/t_double (s)':>20s}  dominant"
    ]
    for m in modes:
        lam = m.eigenvalue
        ev = f"{lam.real: .5f} {'+' if lam.imag >= 0 else '-'} {abs(lam.imag):.5f}i"
        per = "-" if math.isinf(m.period) else f"{m.period:.3f}"
        if m.time_to_half is not None:
            t = f"half {m.time_to_half:.3f}"
        elif m.time_to_double is not None:
            t = f"double {m.time_to_double:.3f}"
        else:
            t = "neutral"
        lines.append(
            f"  {m.name:<28s} {ev:>26s} {m.frequency_hz:8.4f} {per:>10s} {m.damping_ratio:8.4f} {t:>20s}"
            f"  {m.dominant_state}"
        )
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class LinearModel:
    """``xdot = A x + B u``, ``y = C x + D u``: the flight model linearized
    about a point (deviations from it; SI units, angles in rad).

    States (``state_names``): ``x_ned``, ``y_ned``, ``z_ned`` (m, NED, if
    asked), the Euler 3-2-1 angles ``phi``, ``theta``, ``psi`` (rad), the
    body-axis velocity ``u``, ``v``, ``w`` of O (m/s), the body rates ``p``,
    ``q``, ``r`` (rad/s) and, per joint, ``q_<joint>`` and ``qdot_<joint>``
    (rad, rad/s; m, m/s for prismatic joints). Inputs (``input_names``): the
    joint commands ``q_command_<joint>`` (rad or m) and ``thrust`` (N).
    Outputs (``output_names``): the states, ``airspeed`` (m/s), ``alpha``,
    ``beta`` (rad) and the actuator loads ``joint_moment_<joint>`` (N m, N
    for prismatic joints; docs/physics.md section 6's exact Q_j).

    Attributes:
        x0, u0, y0: the point (states, inputs, outputs) the model is taken about.
        residual: the state derivative at the point (zero at an equilibrium;
            a trim's residuals to its tolerance), per state.
        trim: the trim the point came from, or None.
        jacobian_error: the largest estimated error of a Jacobian entry
            relative to the largest entry of its column (Richardson estimate
            of the central differences).
        aero: the aerodynamic model linearized.
        speed, span, chord: the airspeed and the reference lengths (the
            modes' normalization).
        joint_drives: each joint's drive (``Actuator.kind``: ``ideal``,
            ``servo``, ``spring``, ``free``), ``joint_names``' order: the
            modes of load-driven joints are named by it.
    """

    A: Vector = field(repr=False)
    B: Vector = field(repr=False)
    C: Vector = field(repr=False)
    D: Vector = field(repr=False)
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    output_names: tuple[str, ...]
    x0: Vector = field(repr=False)
    u0: Vector = field(repr=False)
    y0: Vector = field(repr=False)
    residual: Vector = field(repr=False)
    trim: TrimResult | None = field(repr=False)
    jacobian_error: float
    aero: str
    speed: float
    span: float
    chord: float
    joint_names: tuple[str, ...] = ()
    joint_drives: tuple[str, ...] = ()

    def to_scipy(self):
        """The model as a ``scipy.signal.StateSpace``."""
        from scipy.signal import StateSpace

        return StateSpace(self.A, self.B, self.C, self.D)

    def _scales(self, lam_abs: float) -> Vector:
        """Divisors that make the eigenvector components comparable angles."""
        w = max(lam_abs, 1e-9)
        out = np.ones(len(self.state_names))
        for k, s in enumerate(self.state_names):
            if s in ("u", "v", "w"):
                out[k] = self.speed
            elif s in ("p", "q", "r") or s.startswith("qdot_"):
                out[k] = w
            elif s in ("x_ned", "y_ned", "z_ned"):
                out[k] = self.speed / w
        return out

    def _eig(self) -> tuple[NDArray[np.complex128], NDArray[np.complex128], list[str | None]]:
        """Eigenvalues, eigenvectors and, where the structure of A gives it,
        what each eigenvalue belongs to.

        Joints driven by their actuators whatever the flight (docs/physics.md section
        4) make A block triangular: no flight state enters a joint's row, and
        each joint's (q, qdot) block is its own. Their eigenvalues are taken
        per joint (identical actuators give repeated eigenvalues, whose
        eigenvectors a whole-matrix solver would mix between joints) and
        tagged ``actuator <joint>``; each eigenvector is completed with the
        flight's forced response ``(lambda I - A_ff)^-1 A_fj v_j``. Flight
        states that enter no equation (zero columns: heading, north and east
        position, and the altitude at a constant density) give zero
        eigenvalues with unit eigenvectors, tagged ``neutral <state>``; the
        other eigenvectors are completed in those states by
        ``A_ir v_r / lambda``."""
        A = self.A
        names = self.state_names
        n = len(names)
        # (a load-driven joint answers the flight: its states are the flight's here)
        ideal = [j for j in self.joint_names if self._drive_label(j) == "actuator"]
        blocks = [(j, names.index(f"q_{j}"), names.index(f"qdot_{j}")) for j in ideal]
        jrows = [k for _, a, b in blocks for k in (a, b)]
        frows = [k for k in range(n) if k not in jrows]
        if jrows:
            inside = np.zeros_like(A, dtype=bool)
            for _, a, b in blocks:
                inside[np.ix_([a, b], [a, b])] = True
            jj = np.zeros_like(A, dtype=bool)
            jj[np.ix_(jrows, jrows)] = True
            if np.any(A[np.ix_(jrows, frows)]) or np.any(A[jj & ~inside]):
                lam, vec = np.linalg.eig(A)  # joints that answer the flight: no structure to use
                return lam, vec, [None] * lam.size
        ign = [k for k in frows if not np.any(A[:, k])]
        rest = [k for k in frows if k not in ign]
        lams: list[complex] = []
        vecs: list[NDArray[np.complex128]] = []
        tags: list[str | None] = []
        for k in ign:
            v = np.zeros(n, dtype=complex)
            v[k] = 1.0
            lams.append(0j)
            vecs.append(v)
            tags.append(f"neutral {names[k]}")
        if rest:
            lam_r, vec_r = np.linalg.eig(A[np.ix_(rest, rest)])
            coupling = A[np.ix_(ign, rest)]
            for k in range(lam_r.size):
                v = np.zeros(n, dtype=complex)
                v[rest] = vec_r[:, k]
                if ign and abs(lam_r[k]) > 1e-9 * max(1.0, float(np.abs(lam_r).max())):
                    v[ign] = coupling @ vec_r[:, k] / lam_r[k]
                lams.append(complex(lam_r[k]))
                vecs.append(v)
                tags.append(None)
        a_ff = A[np.ix_(frows, frows)]
        for j, a, b in blocks:
            lj, vj = np.linalg.eig(A[np.ix_([a, b], [a, b])])
            for k in range(lj.size):
                v = np.zeros(n, dtype=complex)
                v[[a, b]] = vj[:, k]
                forcing = A[np.ix_(frows, [a, b])] @ vj[:, k]
                lhs = lj[k] * np.eye(len(frows)) - a_ff
                v[frows] = np.linalg.lstsq(lhs, forcing, rcond=None)[0]
                lams.append(complex(lj[k]))
                vecs.append(v)
                tags.append(f"{self._drive_label(j)} {j}")
        return np.array(lams), np.array(vecs).T, tags

    def _drive_label(self, joint: str) -> str:
        """How a joint's modes are named: ``actuator`` for an ideal actuator,
        else its drive (``servo``, ``spring``, ``free``)."""
        drives = dict(zip(self.joint_names, self.joint_drives, strict=True)) if self.joint_drives else {}
        kind = drives.get(joint, "ideal")
        return "actuator" if kind == "ideal" else kind

    def modes(self) -> tuple[Mode, ...]:
        """Every eigenvalue of A (one of each conjugate pair), named; computed
        once per model (the naming rules: below)."""
        return self._modes

    @cached_property
    def _modes(self) -> tuple[Mode, ...]:
        """Every eigenvalue of A (one of each conjugate pair), named.

        Names: the actuator modes are those whose eigenvector lies mostly in
        one joint's (q, qdot); zero eigenvalues are named by their state
        (``heading``, ``position``); the rest are longitudinal (u, w, q, theta)
        or lateral (v, p, r, phi, psi) by their eigenvector. Longitudinal
        oscillations: the fastest is the short period, the slowest the
        phugoid; lateral ones: the Dutch roll (and a roll-spiral oscillation
        if the roll and spiral roots have merged); lateral real roots: the
        fastest is the roll subsidence, the slowest the spiral.
        """
        lam, vec, tags = self._eig()
        names = self.state_names
        scale_rate = 2.0 * self.speed / max(self.span, self.chord)
        joints = self.joint_names
        picked: list[dict[str, Any]] = []
        tol = 1e-9 * max(1.0, float(np.abs(lam).max(initial=0.0)))
        for k in np.argsort(-np.abs(lam)):
            lk = complex(lam[k])
            if lk.imag < -tol:  # A is real: its conjugate, with Im > 0, is in the list
                continue
            if abs(lk.imag) <= tol:
                lk = complex(lk.real, 0.0)
                v = vec[:, k].real.astype(complex)
            else:
                v = vec[:, k]
            if abs(lk) <= 1e-9 * scale_rate:
                lk = 0j
            a = abs(lk)
            shape = v / self._scales(a if a > 0 else scale_rate)
            shape = shape / shape[np.argmax(np.abs(shape))]
            energy = np.abs(shape) ** 2
            total = float(energy.sum())
            long = sum(float(energy[i]) for i, s in enumerate(names) if s in _LONGITUDINAL) / total
            lat = sum(float(energy[i]) for i, s in enumerate(names) if s in _LATERAL) / total
            dom = names[int(np.argmax(np.abs(shape)))]
            tag = tags[k]
            if tag is not None and tag.startswith(_JOINT_MODES):
                kind = tag
            elif tag is not None:  # neutral: a state that enters no equation
                kind, dom = "zero", tag.split(" ", 1)[1]
            elif a <= 1e-9 * scale_rate:
                kind = "zero"
            elif joints:
                # A mode not tagged by A's structure (the joints that answer
                # the flight have none): the eigenvector's share in the
                # joints decides.
                share = {
                    j: float(energy[names.index(f"q_{j}")] + energy[names.index(f"qdot_{j}")]) / total
                    for j in joints
                }
                in_joints = sum(share.values())
                if in_joints > 0.5:
                    # a mode of the joints: named by the drive of the joints
                    # it lies in (a load-driven pair moves together, say)
                    ranked = sorted(share, key=lambda j: -share[j])
                    members = [j for j in ranked if share[j] > 0.25 * in_joints][:2]
                    kind = f"{self._drive_label(members[0])} {', '.join(sorted(members))}"
                else:
                    kind = "long" if long >= lat else "lat"
            else:
                kind = "long" if long >= lat else "lat"
            picked.append({"lam": lk, "shape": shape, "dom": dom, "kind": kind, "tagged": tag is not None})
        # Names within each family.
        g_over_v = math.sqrt(2.0) * G0 / self.speed  # Lanchester's phugoid frequency
        for fam in ("long", "lat"):
            osc = sorted(
                (m for m in picked if m["kind"] == fam and m["lam"].imag > 0), key=lambda m: -abs(m["lam"])
            )
            real = sorted(
                (m for m in picked if m["kind"] == fam and m["lam"].imag == 0), key=lambda m: -abs(m["lam"])
            )
            if fam == "long":
                for i, m in enumerate(osc):
                    if len(osc) >= 2:
                        m["name"] = (
                            "short period" if i == 0 else ("phugoid" if i == len(osc) - 1 else "longitudinal")
                        )
                    else:
                        m["name"] = "phugoid" if abs(m["lam"]) < 3 * g_over_v else "short period"
                for m in real:
                    if m["dom"] == "z_ned":
                        m["name"] = "height mode"
                    else:
                        slow = abs(m["lam"]) < 3 * g_over_v
                        m["name"] = "phugoid (real root)" if slow else "short period (real root)"
            else:
                for i, m in enumerate(osc):
                    m["name"] = "Dutch roll" if i == 0 else "roll-spiral oscillation"
                for i, m in enumerate(real):
                    if i == 0 and len(real) >= 2:
                        m["name"] = "roll subsidence"
                    elif i == len(real) - 1:
                        m["name"] = "spiral" if len(real) >= 2 or not osc else "lateral real root"
                    else:
                        m["name"] = "lateral real root"
        # Zero roots: those of a state that enters no equation are named for
        # it; the others (the heading once the position is a state, coupled to
        # it; the altitude, along which a trim at held thrust has neighbours
        # at other speeds) take the neutral states' names that are left.
        left = [st for st in ("psi", "z_ned") if st in names]
        for m in picked:
            if m["kind"] == "zero" and m["dom"] in left and m.get("tagged"):
                left.remove(m["dom"])
        for m in picked:
            if m["kind"] == "zero":
                if not m.get("tagged"):
                    m["dom"] = left.pop(0) if left else m["dom"]
                m["name"] = _NEUTRAL_NAMES.get(m["dom"], f"neutral ({m['dom']})")
            elif m["kind"].startswith(_JOINT_MODES):
                m["name"] = m["kind"]
        # Roots that share a name (two real short-period roots, say) are numbered.
        for name in {m["name"] for m in picked}:
            same = sorted((m for m in picked if m["name"] == name), key=lambda m: -abs(m["lam"]))
            if len(same) > 1:
                for i, m in enumerate(same, start=1):
                    m["name"] = f"{name} {i}"

        def order(m: dict) -> tuple:
            name = m["name"]
            rank = (
                _ORDER.index(name)
                if name in _ORDER
                else (
                    len(_ORDER) + 2
                    if name.startswith(_JOINT_MODES)
                    else len(_ORDER) + (1 if m["kind"] == "zero" else 0)
                )
            )
            return (rank, name, -abs(m["lam"]))

        out = []
        for m in sorted(picked, key=order):
            lk = m["lam"]
            a = abs(lk)
            re = lk.real
            out.append(
                Mode(
                    name=m["name"],
                    eigenvalue=lk,
                    natural_frequency=a,
                    frequency_hz=abs(lk.imag) / (2 * math.pi),
                    damping_ratio=(-re / a) if a > 0 else 0.0,
                    period=(2 * math.pi / lk.imag) if lk.imag > 0 else math.inf,
                    time_to_half=(math.log(2.0) / -re) if re < 0 else None,
                    time_to_double=(math.log(2.0) / re) if re > 0 else None,
                    dominant_state=m["dom"],
                    shape=m["shape"],
                )
            )
        return tuple(out)

    def mode(self, name: str) -> Mode:
        """The mode of that name (KeyError listing the names if there is none)."""
        found = [m for m in self.modes() if m.name == name]
        if not found:
            raise KeyError(f"no mode named {name!r}; the modes are {[m.name for m in self.modes()]}")
        return found[0]

    def modes_table(self) -> str:
        return modes_table(self.modes())

    def index(self, state: str) -> int:
        """Position of a state in ``state_names``."""
        return self.state_names.index(state)


_POINT_KEYS = (
    "velocity_body",
    "omega_body",
    "attitude",
    "euler",
    "q",
    "qdot",
    "q_command",
    "position_ned",
    "altitude",
    "thrust",
)


#: Relative step of the linear model's central differences: rad for angles
#: and joints, times the airspeed for velocities, times 2V/b for rates, times
#: the weight for thrust, times the chord for prismatic joints; 1 m for
#: positions.
STEP = 2.5e-4


class _Plant:
    """The flight model in the linear model's coordinates: f(z, u) and y(z, u)."""

    def __init__(
        self,
        aircraft: Aircraft,
        point: TrimResult | Mapping[str, Any],
        *,
        aero: str,
        commands: str,
        position: bool,
        gravity: bool,
        loads: Callable | None,
        density: float | None,
        omega_scale: float = 1.0,
    ) -> None:
        check_instant_aero(aero)
        if commands not in ("inputs", "frozen"):
            raise InputError(
                f"commands = {commands!r} is invalid: 'inputs' (joints and actuators as states, their "
                "commands as inputs) or 'frozen' (the shape held)"
            )
        names = aircraft.joint_names
        nj = len(names)
        self.joints = commands == "inputs" and nj > 0
        if commands == "inputs" and nj:
            act = {a.joint for a in aircraft.actuators}
            missing = [n for n in names if n not in act]
            if missing:
                raise ConfigError(
                    f"actuator: joints {missing} have no [[actuator]]; their actuator modes need one "
                    "(or linearize with commands='frozen')"
                )
        base = self._point(aircraft, point)
        if not self.joints and isinstance(point, TrimResult):
            base["q_command"] = base["q"]  # a frozen shape: every joint held where the trim left it
        if not self.joints and nj and (np.any(base["qdot"]) or np.any(base["q_command"] != base["q"])):
            raise InputError(
                "state_or_trim: with commands='frozen' the shape is held (qdot = 0, no command); "
                "give qdot = 0 and no q_command, or linearize with commands='inputs'"
            )
        self.aircraft = aircraft
        self.trim = point if isinstance(point, TrimResult) else None
        lattice = None if aero == "none" else LatticeOptions(mode=aero, interpolate=False)
        ok_thrust = aircraft.thrust is not None
        if base["thrust"] != 0.0 and not ok_thrust:
            raise ConfigError("thrust: this aircraft declares no [thrust] (point and direction)")
        self._thrust = float(base["thrust"])
        qc = np.asarray(base["q_command"], dtype=float)
        # A frozen shape asks no actuator for anything (qddot = 0): joints
        # without one get a placeholder so that the flight model accepts them.
        flown = aircraft if self.joints else _with_placeholder_actuators(aircraft)
        flight = FlightModel(
            flown,
            commands=lambda t: qc,
            aero=lattice if lattice is not None else "none",
            gravity=gravity,
            thrust=1.0 if ok_thrust else 0.0,
            density=density,
            loads=loads,
            omega_scale=omega_scale,
        )
        flight.thrust_fn = lambda t: self._thrust
        self.flight = flight
        self.aero = aero
        self.position = position
        self.nj = nj
        self.names = names
        self.base = base
        states = ["x_ned", "y_ned", "z_ned"] if position else []
        states += ["phi", "theta", "psi", "u", "v", "w", "p", "q", "r"]
        if self.joints:
            states += [f"q_{n}" for n in names] + [f"qdot_{n}" for n in names]
        self.state_names = tuple(states)
        inputs = [f"q_command_{n}" for n in names] if self.joints else []
        if ok_thrust:
            inputs.append("thrust")
        self.input_names = tuple(inputs)
        self.output_names = (
            *self.state_names,
            "airspeed",
            "alpha",
            "beta",
            *(f"joint_moment_{n}" for n in names),
        )
        euler = base["euler"]
        if abs(euler[1]) > math.radians(80.0):
            raise InputError(
                f"attitude: pitch angle theta = {math.degrees(euler[1]):.3g} deg; the Euler angles of the "
                "linear model need |theta| < 80 deg"
            )
        z0 = list(base["position_ned"]) if position else []
        z0 += [*euler, *base["velocity_body"], *base["omega_body"]]
        if self.joints:
            z0 += [*base["q"], *base["qdot"]]
        self.z0 = np.array(z0, dtype=float)
        u0 = [*qc] if self.joints else []
        if ok_thrust:
            u0.append(self._thrust)
        self.u0 = np.array(u0, dtype=float)
        self._moments = dict(flight.record_fields())["joint_moment"]

    @staticmethod
    def _point(aircraft: Aircraft, point: Any) -> dict[str, Any]:
        nj = len(aircraft.joint_names)
        if isinstance(point, TrimResult):
            return {
                "velocity_body": np.asarray(point.velocity_body, dtype=float),
                "omega_body": np.zeros(3),
                "euler": quaternion_to_euler(point.attitude),
                "q": np.asarray(point.q, dtype=float),
                "qdot": np.zeros(nj),
                "q_command": np.asarray(point.q if point.q_command is None else point.q_command, dtype=float),
                "position_ned": np.asarray(point.position_ned, dtype=float),
                "thrust": float(point.thrust),
            }
        if not isinstance(point, Mapping):
            raise InputError(
                f"state_or_trim = {point!r} is invalid: give a TrimResult or a mapping of the state "
                f"({', '.join(_POINT_KEYS)})"
            )
        unknown = sorted(set(point) - set(_POINT_KEYS))
        if unknown:
            raise InputError(f"state_or_trim: unknown keys {unknown} (known: {', '.join(_POINT_KEYS)})")
        if "velocity_body" not in point:
            raise InputError("state_or_trim: give velocity_body (m/s, body axes)")
        if "attitude" in point and "euler" in point:
            raise InputError("state_or_trim: give attitude (quaternion) or euler (rad), not both")

        def entry(key: str, n: int, default: Any, what: str) -> Vector:
            value = point.get(key, default)
            try:
                arr = np.asarray(value, dtype=float) if not isinstance(value, str) else np.array([])
            except (TypeError, ValueError):
                arr = np.array([])
            if arr.shape != (n,) or not np.all(np.isfinite(arr)):
                raise InputError(f"state_or_trim[{key!r}] = {value!r} is invalid: give {what}")
            return arr

        out: dict[str, Any] = {
            "velocity_body": entry("velocity_body", 3, None, "3 finite numbers, m/s"),
            "omega_body": entry("omega_body", 3, np.zeros(3), "3 finite numbers, rad/s"),
            "qdot": entry("qdot", nj, np.zeros(nj), f"{nj} finite numbers, one per joint"),
        }
        q = entry("q", nj, aircraft.q0, f"{nj} finite numbers, one per joint")
        out["q"] = _shape(aircraft, q, "state_or_trim['q']")
        out["q_command"] = entry("q_command", nj, out["q"], f"{nj} finite numbers, one per joint")
        if "attitude" in point:
            quat = entry("attitude", 4, None, "a nonzero scalar-first quaternion")
            if not np.linalg.norm(quat) > 0:
                raise InputError("state_or_trim['attitude'] is invalid: the quaternion must not be zero")
            out["euler"] = quaternion_to_euler(quat)
        else:
            out["euler"] = entry("euler", 3, (0.0, 0.0, 0.0), "3 angles, rad")
        if "position_ned" in point and "altitude" in point:
            raise InputError("state_or_trim: give position_ned or altitude, not both")
        if "altitude" in point:
            alt = point["altitude"]
            if not (isinstance(alt, int | float) and math.isfinite(alt)):
                raise InputError(f"state_or_trim['altitude'] = {alt!r} is invalid: give a finite number of m")
            out["position_ned"] = np.array([0.0, 0.0, -float(alt)])
        else:
            out["position_ned"] = entry("position_ned", 3, (0.0, 0.0, 0.0), "3 finite numbers, m")
        thrust = point.get("thrust", 0.0)
        if not (isinstance(thrust, int | float) and math.isfinite(thrust)):
            raise InputError(f"state_or_trim['thrust'] = {thrust!r} is invalid: give a finite number of N")
        out["thrust"] = float(thrust)
        return out

    def full_state(self, z: Vector) -> Vector:
        k = 3 if self.position else 0
        b = self.base
        pos = z[:3] if self.position else b["position_ned"]
        euler = z[k : k + 3]
        nj = self.nj
        x = np.empty(13 + 2 * nj)
        x[0:3] = pos
        x[3:7] = euler_to_quaternion(*euler)
        x[7:13] = z[k + 3 : k + 9]
        if self.joints:
            x[13:] = z[k + 9 :]
        else:
            x[13 : 13 + nj] = b["q"]
            x[13 + nj :] = 0.0
        return x

    def __call__(self, z: Vector, u: Vector) -> tuple[Vector, Vector]:
        """(zdot, y) at the state z and inputs u."""
        fl = self.flight
        nj = self.nj
        x = self.full_state(z)
        if self.joints:
            qc = u[:nj]
            q, qd = x[13 : 13 + nj], x[13 + nj :]
            wn, zeta = fl.omega_n, fl.zeta
            qdd = -2.0 * zeta * wn * qd - wn**2 * (q - qc)
            if fl.has_driven:  # a servo's loop reads the command input
                held = np.array(qc)
                fl.commands = lambda t: held
        else:
            qdd = np.zeros(nj)
        if "thrust" in self.input_names:
            self._thrust = float(u[-1])
        dx, rec, _ = fl.record(0.0, x, qdd)
        if fl.has_driven:  # the load-driven joints' accelerations, solved with the body's
            qdd = np.where(fl.driven, dx[13 + nj :], qdd)
        moments = rec[self._moments]
        k = 3 if self.position else 0
        phi, theta, _ = z[k : k + 3]
        p, q_, r = x[10:13]
        sf, cf = math.sin(phi), math.cos(phi)
        ct, tt = math.cos(theta), math.tan(theta)
        euler_rate = [p + (q_ * sf + r * cf) * tt, q_ * cf - r * sf, (q_ * sf + r * cf) / ct]
        zdot = list(dx[0:3]) if self.position else []
        zdot += [*euler_rate, *dx[7:13]]
        if self.joints:
            zdot += [*dx[13 : 13 + nj], *qdd]
        v = x[7:10]
        speed = float(np.linalg.norm(v))
        extra = [speed, math.atan2(v[2], v[0]), math.asin(max(-1.0, min(1.0, v[1] / speed)))]
        y = np.concatenate([z, extra, moments])
        return np.asarray(zdot, dtype=float), y

    def steps(self) -> tuple[Vector, Vector]:
        """Central-difference steps of each state and input."""
        ref = self.aircraft.reference
        speed = float(np.linalg.norm(self.base["velocity_body"]))
        rate = 2.0 * max(speed, 1.0) / ref.span
        kinds = self.aircraft.joint_types
        out = []
        for s in self.state_names:
            if s in ("x_ned", "y_ned", "z_ned"):
                out.append(1.0)
            elif s in ("phi", "theta", "psi"):
                out.append(STEP)
            elif s in ("u", "v", "w"):
                out.append(STEP * max(speed, 1.0))
            elif s in ("p", "q", "r") or s.startswith("qdot_"):
                out.append(STEP * rate)
            else:  # a joint coordinate
                out.append(STEP if kinds[s[2:]] == "revolute" else STEP * ref.chord)
        ins = []
        weight = G0 * (self.aircraft.mass_properties().mass if self.aircraft.bodies else 1.0)
        for s in self.input_names:
            if s == "thrust":
                ins.append(STEP * weight)
            else:
                ins.append(STEP if kinds[s[10:]] == "revolute" else STEP * ref.chord)
        return np.array(out), np.array(ins)


def _with_placeholder_actuators(aircraft: Aircraft) -> Aircraft:
    """The aircraft with an ideal actuator on every joint that has none or a
    load-driven one (for a frozen shape, which never asks them for anything:
    qddot = 0, every joint held)."""
    from dataclasses import replace

    have = {a.joint for a in aircraft.actuators if not a.driven}
    if all(n in have for n in aircraft.joint_names):
        return aircraft
    kept = tuple(a for a in aircraft.actuators if not a.driven)
    extra = tuple(Actuator(joint=n, omega=1.0, zeta=1.0) for n in aircraft.joint_names if n not in have)
    return replace(aircraft, actuators=kept + extra)


def _jacobian(plant: _Plant, z0: Vector, u0: Vector) -> tuple[Vector, Vector, Vector, Vector, float]:
    """A, B, C, D by central differences at steps h and h/2, Richardson-extrapolated."""
    hz, hu = plant.steps()
    _, y0 = plant(z0, u0)
    nz, nu, ny = z0.size, u0.size, y0.size
    A, B = np.empty((nz, nz)), np.empty((nz, nu))
    C, D = np.empty((ny, nz)), np.empty((ny, nu))
    worst = 0.0
    # Columns that keep the shape first, the joint coordinates last (each of
    # their evaluations poses and solves a new lattice).
    shape_cols = [k for k, s in enumerate(plant.state_names) if s.startswith("q_")]
    order = [("u", k) for k in range(nu)] + [("z", k) for k in range(nz) if k not in shape_cols]
    order += [("z", k) for k in shape_cols]
    for which, k in order:
        h = (hz if which == "z" else hu)[k]
        vals = {}
        for s in (-1.0, -0.5, 0.5, 1.0):
            z, u = z0.copy(), u0.copy()
            if which == "z":
                z[k] += s * h
            else:
                u[k] += s * h
            f, y = plant(z, u)
            vals[s] = np.concatenate([f, y])
        d1 = (vals[1.0] - vals[-1.0]) / (2 * h)
        d2 = (vals[0.5] - vals[-0.5]) / h
        col = (4.0 * d2 - d1) / 3.0
        big = float(np.abs(col).max())
        if big > 0:
            e = float(np.abs(d2 - d1).max()) / 3.0 / big
            worst = max(worst, e)
        if which == "z":
            A[:, k], C[:, k] = col[:nz], col[nz:]
        else:
            B[:, k], D[:, k] = col[:nz], col[nz:]
    return A, B, C, D, worst


def linearize(
    aircraft: Aircraft,
    state_or_trim: TrimResult | Mapping[str, Any],
    *,
    aero: str = "quasi-steady",
    commands: str = "inputs",
    position: bool = False,
    gravity: bool = True,
    loads: Callable | None = None,
    density: float | None = None,
    omega_scale: float = 1.0,
) -> LinearModel:
    """The flight model linearized about a trim or a state.

    The Jacobians are those of the nonlinear state derivative the simulator
    integrates (the Rust flight kernel, in every aerodynamic mode), every
    shape solved exactly. They are central differences at steps h and
    h/2, Richardson-extrapolated (error O(h^4); ``jacobian_error`` reports
    the estimate): exact to round-off where the model is quadratic (the
    lattice loads in the velocities, rates and joint rates at a held shape;
    the actuators; the inertial terms), and accurate to about 1e-9 elsewhere
    (attitude, drag, density, the shape). The actuators are linearized
    without their angle and rate limits.

    Args:
        aircraft: the aircraft.
        state_or_trim: a :class:`~morphwing.flight.TrimResult`, or a mapping:
            ``velocity_body`` (m/s, required), ``omega_body`` (rad/s),
            ``attitude`` (quaternion) or ``euler`` (rad), ``q``, ``qdot``,
            ``q_command`` (default q), ``position_ned`` or ``altitude``,
            ``thrust`` (N).
        aero: ``"quasi-steady"``, ``"quasi-unsteady"`` or ``"none"``.
        commands: ``"inputs"``: each joint's q and qdot are states, driven
            by its actuator, and its command is an input; ``"frozen"``: the
            shape is held (a rigid aircraft at that shape).
        position: include the NED position (the density's altitude
            dependence enters through z_ned).
        gravity: include gravity.
        loads: further external loads ``(t, state, q, qdot) -> (force N,
            moment N m about O)``, body axes, as in ``FlightModel``.
        density: a constant air density, kg/m^3 (default: ISA at the altitude).
        omega_scale: multiplies the actuators' natural frequencies (rad/s),
            as a maneuver's ``[actuators] omega_scale`` does in a flight.
    """
    plant = _Plant(
        aircraft,
        state_or_trim,
        aero=aero,
        commands=commands,
        position=position,
        gravity=gravity,
        loads=loads,
        density=density,
        omega_scale=omega_scale,
    )
    z0, u0 = plant.z0, plant.u0
    f0, y0 = plant(z0, u0)
    A, B, C, D, err = _jacobian(plant, z0, u0)
    ref = aircraft.reference
    return LinearModel(
        A=A,
        B=B,
        C=C,
        D=D,
        state_names=plant.state_names,
        input_names=plant.input_names,
        output_names=plant.output_names,
        x0=z0,
        u0=u0,
        y0=y0,
        residual=f0,
        trim=plant.trim,
        jacobian_error=err,
        aero=aero,
        speed=float(np.linalg.norm(plant.base["velocity_body"])),
        span=ref.span,
        chord=ref.chord,
        joint_names=aircraft.joint_names if plant.joints else (),
        joint_drives=tuple(
            {a.joint: a.kind for a in aircraft.actuators}.get(n, "ideal") for n in aircraft.joint_names
        )
        if plant.joints
        else (),
    )


# ---------------------------------------------------------------------------
# Modes along a morphing path


@dataclass(frozen=True)
class ModesAlong:
    """The modes at each frozen shape of a joint path.

    Attributes:
        q: (n_shapes, n_joints) the shapes, rad (m for prismatic joints).
        coordinate: (n_shapes,) the path's coordinate: the first moving
            joint's value (rad or m), or the time of a result's shapes (s).
        coordinate_name: what ``coordinate`` is (``"q_<joint>"`` or ``"time"``).
        coordinate_unit: its unit (``"rad"``, ``"m"`` or ``"s"``).
        models: the linear model at each shape (None where it failed).
        failures: (shape index, reason) where no model was made (a trim
            that failed, a shape outside the lattice's range).
        retrimmed: whether each shape was trimmed anew.
        joint_names: the joints, ``q``'s column order.
    """

    q: Vector = field(repr=False)
    coordinate: Vector = field(repr=False)
    coordinate_name: str
    coordinate_unit: str
    models: tuple[LinearModel | None, ...] = field(repr=False)
    failures: tuple[tuple[int, str], ...]
    retrimmed: bool
    joint_names: tuple[str, ...]

    @cached_property
    def modes(self) -> tuple[tuple[Mode, ...], ...]:
        """The modes at each shape (empty where the model failed)."""
        return tuple(m.modes() if m is not None else () for m in self.models)

    def mode_names(self, actuators: bool = False, neutral: bool = False) -> tuple[str, ...]:
        """Every mode name met along the path, in the modes' order (the
        actuator modes and the neutral ones, heading and position, only if asked)."""
        seen: list[str] = []
        for ms in self.modes:
            for m in ms:
                if m.name in seen:
                    continue
                if m.name.startswith("actuator") and not actuators:
                    continue
                if m.name in _NEUTRAL and not neutral:
                    continue
                seen.append(m.name)
        return tuple(seen)

    def eigenvalues(self, name: str) -> NDArray[np.complex128]:
        """(n_shapes,) the eigenvalue of the mode ``name`` at each shape (nan where absent)."""
        out = np.full(len(self.models), np.nan + 0j)
        for k, ms in enumerate(self.modes):
            for m in ms:
                if m.name == name:
                    out[k] = m.eigenvalue
                    break
        return out

    def table(self) -> str:
        lines = []
        for k, ms in enumerate(self.modes):
            c = self.coordinate[k]
            shown, unit = (
                (math.degrees(c), "deg") if self.coordinate_unit == "rad" else (c, self.coordinate_unit)
            )
            lines.append(f"{self.coordinate_name} = {shown:.6g} {unit}")
            if not ms:
                reason = dict(self.failures).get(k, "no model")
                lines.append(f"  failed: {reason}")
                continue
            lines.append(modes_table([m for m in ms if not m.name.startswith("actuator")]).rstrip("\n"))
        return "\n".join(lines) + "\n"

    def to_dict(self) -> dict[str, Any]:
        return {
            "coordinate_name": self.coordinate_name,
            "coordinate": [float(c) for c in self.coordinate],
            "coordinate_unit": self.coordinate_unit,
            "q": self.q.tolist(),
            "joint_names": list(self.joint_names),
            "retrimmed": self.retrimmed,
            "modes": [[m.to_dict() for m in ms] for ms in self.modes],
            "failures": [[k, r] for k, r in self.failures],
        }

    def plot(self, title: str | None = None):
        """Eigenvalues against the path coordinate and a root-locus view."""
        from ..plotting import plot_modes_along

        return plot_modes_along(self, title)


def _path_shapes(aircraft: Aircraft, path: Any, times: Any, fill: Vector) -> tuple[Vector, Vector, str, bool]:
    """(shapes, coordinate, coordinate name, coordinate is an angle) of a
    path; joints a mapping does not name take their values from ``fill``."""
    names = aircraft.joint_names
    kinds = aircraft.joint_types
    if hasattr(path, "time") and hasattr(path, "q"):  # a simulation's result
        if times is None:
            raise InputError("times: give the times (s) of the result's shapes to analyse")
        t = np.atleast_1d(np.asarray(times, dtype=float))
        if t.size == 0 or not np.all(np.isfinite(t)):
            raise InputError(f"times = {times!r} is invalid: give finite times, s")
        lo, hi = float(path.time[0]), float(path.time[-1])
        bad = t[(t < lo) | (t > hi)]
        if bad.size:
            raise InputError(f"times: {bad[0]:g} s is outside the result's time span [{lo:g}, {hi:g}] s")
        qs = np.column_stack([np.interp(t, path.time, path.q[:, j]) for j in range(len(names))])
        return qs, t, "time", False
    if times is not None:
        raise InputError("times: only for a path given as a SimulationResult")
    if isinstance(path, Mapping):
        if not path:
            raise InputError("path: give at least one joint and its values")
        unknown = [k for k in path if k not in names]
        if unknown:
            raise InputError(
                f"path: {unknown[0]!r} is not a joint of this aircraft (joints: {', '.join(names)})"
            )
        cols = {k: np.atleast_1d(np.asarray(v, dtype=float)) for k, v in path.items()}
        sizes = {v.size for v in cols.values()}
        if len(sizes) != 1:
            raise InputError(f"path: every joint needs the same number of values (got {sorted(sizes)})")
        n = sizes.pop()
        qs = np.tile(fill, (n, 1))
        for k, v in cols.items():
            if not np.all(np.isfinite(v)):
                raise InputError(f"path[{k!r}] = {path[k]!r} is invalid: finite values, rad (m)")
            qs[:, names.index(k)] = v
        first = next(iter(cols))
        return qs, cols[first], f"q_{first}", kinds[first] == "revolute"
    try:
        arr = np.asarray(path, dtype=float)
    except (TypeError, ValueError):
        arr = np.zeros((0, 0))
    if arr.ndim != 2 or arr.shape[1] != len(names) or arr.shape[0] == 0 or not np.all(np.isfinite(arr)):
        raise InputError(
            f"path (shape {arr.shape}) is invalid: give a mapping joint -> values, a (n_shapes, "
            f"{len(names)}) array of finite shapes, or a SimulationResult with times"
        )
    moving = np.flatnonzero(np.ptp(arr, axis=0) > 0)
    j = int(moving[0]) if moving.size else 0
    return arr, arr[:, j], f"q_{names[j]}", kinds[names[j]] == "revolute"


def modes_along(
    aircraft: Aircraft,
    path: Any,
    *,
    speed: float | None = None,
    altitude: float = 0.0,
    state: TrimResult | Mapping[str, Any] | None = None,
    retrim: bool = True,
    times: Any = None,
    aero: str = "quasi-steady",
    commands: str = "inputs",
    progress: bool | None = None,
) -> ModesAlong:
    """The linear model and its modes at each frozen shape of a path.

    Args:
        aircraft: the aircraft.
        path: the shapes: a mapping joint -> values (rad, m for prismatic;
            the other joints at q0, or at the point's values without
            ``retrim``), e.g. ``{"left_wing": np.linspace(a, 0,
            11), "right_wing": ...}``; a (n_shapes, n_joints) array; or a
            :class:`~morphwing.simulation.SimulationResult` with ``times``.
        speed: the flight condition's airspeed, m/s (``retrim``: each
            shape is trimmed there, its trim joints moving from the shape).
        altitude: the flight condition's altitude, m.
        state: without ``retrim``, the point each shape is linearized at
            (its shape replaced by the path's: joints the path does not name
            keep the point's values, the trim joints their trim deflection;
            default: the trim at ``speed`` and ``altitude`` of the first
            shape). Such a point is not an equilibrium of the other shapes;
            each model's ``residual`` says how far.
        retrim: trim at every shape (default) or not.
        times: the times (s) of a result's shapes.
        aero: as in :func:`linearize`.
        commands: as in :func:`linearize`.
        progress: show a progress bar (default: on a terminal).
    """
    from dataclasses import replace

    from tqdm.auto import tqdm

    from .trim import trim as trim_aircraft

    if retrim and state is not None:
        raise InputError("state: only without retrim (a re-trimmed shape takes its own trim)")
    if (retrim or state is None) and speed is None:
        raise InputError("speed: give the airspeed (m/s) of the trims")
    base: TrimResult | Mapping[str, Any] | None = state
    if base is None and not retrim:
        first, *_ = _path_shapes(aircraft, path, times, aircraft.q0)
        base = trim_aircraft(aircraft, speed, altitude, q=first[0])  # type: ignore[arg-type]
    if retrim:
        fill = aircraft.q0
    elif isinstance(base, TrimResult):
        fill = np.asarray(base.q, dtype=float)
    else:
        assert base is not None
        fill = _shape(aircraft, base.get("q"), "state['q']")
    qs, coord, cname, revolute = _path_shapes(aircraft, path, times, fill)
    for k in range(qs.shape[0]):
        _shape(aircraft, qs[k], f"path shape {k}")
    models: list[LinearModel | None] = []
    failures: list[tuple[int, str]] = []
    bar = tqdm(
        range(qs.shape[0]),
        disable=None if progress is None else not progress,
        leave=False,
        desc="modes along the path",
    )
    for k in bar:
        qk = qs[k]
        try:
            if retrim:
                point: TrimResult | Mapping[str, Any] = trim_aircraft(
                    aircraft,
                    speed,  # type: ignore[arg-type]
                    altitude,
                    q=qk,
                )
            elif isinstance(base, TrimResult):
                point = replace(base, q=qk.copy())
            else:
                assert base is not None
                point = {**base, "q": qk}
            models.append(linearize(aircraft, point, aero=aero, commands=commands))
        except MorphwingError as e:
            models.append(None)
            failures.append((k, f"{type(e).__name__}: {e}"))
    return ModesAlong(
        q=qs,
        coordinate=np.asarray(coord, dtype=float),
        coordinate_name=cname,
        coordinate_unit="s" if cname == "time" else ("rad" if revolute else "m"),
        models=tuple(models),
        failures=tuple(failures),
        retrimmed=bool(retrim),
        joint_names=aircraft.joint_names,
    )
