"""Steady level flight (docs/physics.md sections 3 and 5): at a given speed and
altitude, find the pitch attitude theta (= angle of attack alpha, the flight
path being level), the deflection delta of the trim joints (q_j = q0_j +
gain_j delta, e.g. both ruddervons deflected symmetrically) and the thrust T
at which the equations of motion give zero accelerations.

The unknowns (alpha, delta, T) are solved by Newton's method on the three
longitudinal residuals (udot, wdot, qdot of the body), with a Jacobian by
central differences and a backtracking line search; the three lateral
residuals (vdot, pdot, rdot) are reported with them (zero to round-off on a
symmetric aircraft). Load-driven joints (springs, free hinges:
docs/physics.md section 8) are unknowns too, with their accelerations as
residuals: they come to rest where their drives balance their loads (a
spring's static deflection, the angle at which a free hinge trails). The
air density is the ISA density at the altitude. A trim outside the trim
joints' actuator limits, with negative thrust or thrust above
``thrust.max``, or beyond the angle of attack the lattice is valid for,
raises :class:`~morphwing.errors.TrimError`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..aero.steady import ALPHA_LIMIT_DEG
from ..aero.unsteady import MAX_FLIGHT_ROW_CHORDS, check_wake_step, strip_chords
from ..description.aircraft import Aircraft
from ..description.atmosphere import G0, isa
from ..errors import ConfigError, InputError, TrimError
from .model import FlightModel, LatticeOptions

Vector = NDArray[np.float64]


@dataclass(frozen=True)
class TrimResult:
    """A steady level-flight point.

    Attributes:
        speed: airspeed, m/s. altitude: m. density: kg/m^3.
        alpha: angle of attack = pitch attitude, rad.
        delta: trim-joint deflection, rad (m for prismatic joints).
        thrust: N.
        q: joint coordinates at trim, ``aircraft.joint_names`` order (the
            load-driven joints' where they rest).
        velocity_body: V_f, m/s. attitude: scalar-first quaternion.
        residuals: (6,) udot, vdot, wdot (m/s^2), pdot, qdot, rdot (rad/s^2).
        iterations: Newton iterations.
        trim_joints: (name, gain) pairs that were moved.
        joint_types: each joint's type, ``q``'s order.
        delta_unit: ``"rad"`` (revolute trim joints) or ``"m"`` (prismatic).
    """

    speed: float
    altitude: float
    density: float
    alpha: float
    delta: float
    thrust: float
    q: Vector
    velocity_body: Vector
    attitude: Vector
    residuals: Vector
    iterations: int
    trim_joints: tuple[tuple[str, float], ...]
    joint_types: tuple[str, ...] = ()
    delta_unit: str = "rad"
    #: The joint commands that hold this trim, rad (m for prismatic joints),
    #: ``aircraft.joint_names`` order: ``q``, but a servo's command where its
    #: loop holds the joint off it by the load (None: ``q``).
    q_command: Vector | None = None

    @property
    def alpha_deg(self) -> float:
        return math.degrees(self.alpha)

    @property
    def delta_deg(self) -> float:
        return math.degrees(self.delta)

    @property
    def position_ned(self) -> Vector:
        return np.array([0.0, 0.0, -self.altitude])

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: angles in deg where the key says so; ``q`` and
        ``delta`` in SI units (rad, m for prismatic joints)."""
        d: dict[str, Any] = {
            "speed": self.speed,
            "altitude": self.altitude,
            "density": self.density,
            "alpha_deg": self.alpha_deg,
            "delta": self.delta,
            "thrust": self.thrust,
            "q": [float(v) for v in self.q],
            **({"q_command": [float(v) for v in self.q_command]} if self.q_command is not None else {}),
            "joint_types": list(self.joint_types),
            "residuals": [float(r) for r in self.residuals],
            "iterations": self.iterations,
        }
        if self.delta_unit == "rad":
            d["delta_deg"] = self.delta_deg
        return d


def _level_state(alpha: float, speed: float):
    v = speed * np.array([math.cos(alpha), 0.0, math.sin(alpha)])
    quat = np.array([math.cos(alpha / 2), 0.0, math.sin(alpha / 2), 0.0])
    return v, quat


def trim(
    aircraft: Aircraft,
    speed: float,
    altitude: float = 0.0,
    *,
    joints: dict[str, float] | None = None,
    q: NDArray[np.float64] | None = None,
    alpha_limit_deg: float = ALPHA_LIMIT_DEG,
    tolerance: float = 1e-10,
    max_iterations: int = 40,
    aero: str = "quasi-steady",
    dt: float | None = None,
    wake: Any = None,
) -> TrimResult:
    """Trim ``aircraft`` for steady level flight at ``speed`` (m/s) and
    ``altitude`` (m).

    Args:
        joints: trim joints and gains (default: the aircraft's ``[trim]``).
        q: the shape trimmed, rad (m for prismatic joints; default
            ``aircraft.q0``); the trim joints move from it.
        alpha_limit_deg: largest |alpha| accepted, deg.
        tolerance: on the largest longitudinal residual, in units of g
            (m/s^2 / 9.80665, and rad/s^2 / 9.80665).
        aero: the lattice trimmed: ``"quasi-steady"`` (default) or
            ``"unsteady"``, the unsteady lattice's steady flight (its wake
            laid along the flight path, rings instead of horseshoes: the
            state an unsteady flight starts from at rest), with ``dt`` the
            wake's step (its rows' length, at most four shortest strip
            chords; the flight to come must take the same step for the trim
            to be its fixed point) and ``wake`` its
            :class:`~morphwing.WakeOptions` (those of the flight to come).
    """
    if aero not in ("quasi-steady", "unsteady"):
        raise InputError(f"aero = {aero!r} is invalid: trim the 'quasi-steady' or the 'unsteady' lattice")
    if aero == "quasi-steady" and (dt is not None or wake is not None):
        raise InputError("dt and wake are options of the unsteady lattice's trim (aero = 'unsteady')")

    if not (isinstance(speed, int | float) and math.isfinite(speed) and speed > 0.0):
        raise InputError(f"speed = {speed!r} is invalid: it must be a finite number > 0 m/s")
    atm = isa(altitude)
    if aircraft.thrust is None:
        raise ConfigError("thrust: steady level flight needs a [thrust] table (point, direction)")
    pairs = tuple(joints.items()) if joints is not None else aircraft.trim_joints
    if not pairs:
        raise ConfigError(
            "trim: name the trim joints and their gains ([trim] joints = { name = gain, ... } "
            "in the aircraft file, or joints= here)"
        )
    names = aircraft.joint_names
    gains = np.zeros(len(names))
    for name, gain in pairs:
        if name not in names:
            raise InputError(f"joints: {name!r} is not a joint of this aircraft (joints: {', '.join(names)})")
        if not (math.isfinite(gain) and gain != 0.0):
            raise InputError(f"joints[{name!r}] = {gain!r} is invalid: the gain must be finite and not 0")
        gains[names.index(name)] = float(gain)
    if q is None:
        q0 = aircraft.q0
    else:
        try:
            q0 = np.array(q, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            q0 = np.array([])
        if q0.shape != (len(names),) or not np.all(np.isfinite(q0)):
            raise InputError(
                f"q = {q!r} is invalid: give {len(names)} finite numbers, one per joint ({', '.join(names)})"
            )
    # The trim's shapes differ by the trim joints' Newton and difference
    # steps: each is solved exactly (no interpolants along paths it does not fly).
    lattice: Any = LatticeOptions(mode="quasi-steady", interpolate=False)
    if aero == "unsteady":
        if dt is None or not (isinstance(dt, int | float) and math.isfinite(dt) and dt > 0.0):
            raise InputError(
                f"dt = {dt!r} is invalid: the unsteady lattice's trim needs its wake step, > 0 s"
            )
        # a steady wake's rows all carry their strip's circulation: only the
        # shedding lines, a quarter of a row behind the trailing edges, move
        # with dt, as a flight's may
        chords = strip_chords(aircraft, q0)
        check_wake_step(float(dt), float(speed), chords, most_chords=MAX_FLIGHT_ROW_CHORDS)
        lattice = (
            "unsteady" if wake is None else LatticeOptions(mode="unsteady", wake=replace(wake, step=None))
        )
    flight = FlightModel(
        aircraft,
        commands=lambda t: q0,  # a servo holds against the shape asked for
        aero=lattice,
        gravity=True,
        thrust=1.0,
        density=atm.density,
        dt=dt if aero == "unsteady" else None,
        steps=1,
    )
    restart = aero == "unsteady"  # each state its own steady wake
    lay = flight.layout
    direction = np.asarray(aircraft.thrust.direction)
    held = np.zeros(len(names))  # the joints held where they are (qddot = 0)
    # Load-driven joints (springs, free hinges) are unknowns too: at rest where
    # their drive balances their load (their qddot a residual).
    driven = np.nonzero(flight.driven)[0]
    if np.any(gains[driven] != 0.0):
        name = names[int(driven[np.nonzero(gains[driven])[0][0]])]
        raise InputError(
            f"joints: {name!r} is load-driven (a servo, a spring or a free hinge); it cannot be a trim joint"
        )
    n_z = 3 + driven.size

    def residuals(z: Vector) -> Vector:
        alpha, delta, thrust = z[:3]
        q = q0 + gains * delta
        q[driven] = z[3:]
        v, quat = _level_state(alpha, speed)
        x = flight.initial_state(velocity_body=v, attitude=quat, position_ned=(0, 0, -altitude), q=q)
        if restart:
            flight.kernel.restart()
        dx = flight.kernel.derivative(x, held, atm.density, float(thrust), **flight.drive_arguments(0.0, x))
        return np.concatenate([dx[lay.velocity_body], dx[lay.omega_body], dx[lay.qdot][driven]]) / G0

    long = [0, 2, 4, *range(6, 6 + driven.size)]
    weight = aircraft.mass_properties().mass * G0
    z = np.concatenate([[0.0, 0.0, 0.05 * weight / max(abs(direction[0]), 0.1)], q0[driven]])
    steps = np.concatenate([[1e-6, 1e-6, 1e-4 * weight], np.full(driven.size, 1e-6)])
    r = residuals(z)
    it = 0
    for it in range(1, max_iterations + 1):
        if np.abs(r[long]).max() < tolerance:
            it -= 1
            break
        jac = np.empty((n_z, n_z))
        for k in range(n_z):
            e = np.zeros(n_z)
            e[k] = steps[k]
            jac[:, k] = (residuals(z + e)[long] - residuals(z - e)[long]) / (2 * steps[k])
        try:
            dz = np.linalg.solve(jac, -r[long])
        except np.linalg.LinAlgError:
            raise TrimError(
                "trim: the trim Jacobian is singular (do the trim joints move the pitching moment?)", z
            ) from None
        lam = 1.0
        while True:
            z_new = z + lam * dz
            r_new = residuals(z_new)
            if np.abs(r_new[long]).max() < np.abs(r[long]).max() or lam < 1e-4:
                break
            lam /= 2
        z, r = z_new, r_new
    if np.abs(r[long]).max() >= tolerance:
        raise TrimError(
            f"trim: no steady level flight found at {speed:g} m/s, {altitude:g} m after {it} iterations "
            f"(largest residual {np.abs(r[long]).max():.3g} g; alpha {math.degrees(z[0]):.3g} deg, "
            f"delta {math.degrees(z[1]):.3g} deg, thrust {z[2]:.4g} N)",
            z,
        )
    alpha, delta, thrust = (float(v) for v in z[:3])
    q = q0 + gains * delta
    q[driven] = z[3:]
    v, quat = _level_state(alpha, speed)
    result = TrimResult(
        speed=float(speed),
        altitude=float(altitude),
        density=atm.density,
        alpha=alpha,
        delta=delta,
        thrust=thrust,
        q=q,
        q_command=np.where(flight.servo, q0 + gains * delta, q),
        velocity_body=v,
        attitude=quat,
        residuals=r[:6] * G0,
        iterations=it,
        trim_joints=tuple((n, float(g)) for n, g in pairs),
        joint_types=tuple(aircraft.joint_types[n] for n in names),
        delta_unit="m" if any(aircraft.joint_types[n] == "prismatic" for n, _ in pairs) else "rad",
    )
    where = f"trim at {speed:g} m/s, {altitude:g} m"
    if abs(math.degrees(alpha)) > alpha_limit_deg:
        raise TrimError(
            f"{where}: alpha = {math.degrees(alpha):.3g} deg lies beyond the lattice's range "
            f"(|alpha| <= {alpha_limit_deg:g} deg)",
            result,
        )
    if thrust < 0.0:
        raise TrimError(
            f"{where}: thrust = {thrust:.4g} N is negative (the aircraft would need a brake)", result
        )
    tmax = aircraft.thrust.max
    if tmax is not None and thrust > tmax:
        raise TrimError(f"{where}: thrust = {thrust:.4g} N exceeds thrust.max = {tmax:g} N", result)
    for k, name in enumerate(names):
        if gains[k] == 0.0:
            continue
        if not flight.q_min[k] <= q[k] <= flight.q_max[k]:
            raise TrimError(
                f"{where}: joint {name!r} would need {math.degrees(q[k]):.3g} deg, outside its actuator "
                f"limits [{math.degrees(flight.q_min[k]):g}, {math.degrees(flight.q_max[k]):g}] deg",
                result,
            )
    return result
