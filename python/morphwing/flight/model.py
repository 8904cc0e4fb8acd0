"""State, kinematics and the state derivative of a morphing aircraft in flight
(docs/physics.md sections 3 and 4): the flight model over the Rust flight kernel.

State vector (``StateLayout``): NED position R_f (m), attitude quaternion
(scalar first, rotating F into NED), V_f (m/s, body axes), omega (rad/s, body
axes), joint coordinates q and rates qdot (one per joint, in
``aircraft.joint_names`` order).

Kinematics: Rdot_f = C V_f and quat_dot = 1/2 quat (x) (0, omega), with C the
rotation matrix of the quaternion (body to NED); g_b = C^T g with g = (0, 0,
9.80665) in NED. Each joint follows its actuator, qddot = -2 zeta w qdot -
w^2 (q - q_c(t)) (docs/physics.md section 4), whatever the loads.

External loads: the vortex lattice (``aero``: quasi-steady, quasi-unsteady,
unsteady or none; :class:`LatticeOptions` for how it is solved), non-lifting drag at
the reference point (``aircraft.drag``), thrust along ``aircraft.thrust`` (a
constant or a schedule of time, N), and any further loads through a callable.
Air density comes from the ISA at the current altitude (or is held
constant).

Actuator limits (docs/physics.md section 4) are enforced: the command is clipped to
the joint's angle limits; the joint stops at a limit (no acceleration
outward, and :meth:`FlightModel.project` zeroes an outward rate and clips the
angle after each step); the rate saturates at the rate limit (no acceleration
beyond it, and the rate is clipped after each step).

Where it runs: every derivative, in every aerodynamic mode, is one call of
the Rust flight kernel (``_core.FlightKernel``, ``rust/core/src/flight/``:
kinematics, mass sums, external loads, the coupled solve, joint loads, the
record), which keeps the lattice of the current shape (superposed while the
shape holds, refitted, split into mirror halves or interpolated while it
moves). The commands and the RK4 step stay in Python; with commands of time
alone the step is partitioned (:func:`morphwing.integrate.rk4_step`).
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _core
from .._validate import cross
from ..aero.unsteady import WakeOptions, check_unsteady_surfaces, wake_core_radius
from ..description.aircraft import AERO_MODES, FLIGHT_AERO_MODES, Aircraft
from ..description.atmosphere import isa_density
from ..errors import ConfigError, InputError

Vector = NDArray[np.float64]
#: External loads other than gravity: (t, state, q, qdot) -> (force_body N, moment_body N m about O).
LoadsFn = Callable[[float, Vector, Vector, Vector], tuple[Vector, Vector]]
#: Joint commands: t -> q_c, or (t, state) -> q_c (one per joint, rad or m).
CommandFn = Callable[..., Vector]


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


def quaternion_to_euler(quat: Any) -> Vector:
    """Euler 3-2-1 angles (roll phi, pitch theta, yaw psi), rad, of scalar-first
    quaternions (..., 4) rotating F into NED (normalized here); returns (..., 3)."""
    q = np.asarray(quat, dtype=float)
    w, x, y, z = np.moveaxis(q / np.linalg.norm(q, axis=-1, keepdims=True), -1, 0)
    return np.stack(
        [
            np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)),
            np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0)),
            np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)),
        ],
        axis=-1,
    )


def euler_to_quaternion(phi: float, theta: float, psi: float) -> Vector:
    """The scalar-first quaternion (rotating F into NED) of Euler 3-2-1 angles, rad."""
    cf, sf = math.cos(phi / 2), math.sin(phi / 2)
    ct, st = math.cos(theta / 2), math.sin(theta / 2)
    cp, sp = math.cos(psi / 2), math.sin(psi / 2)
    return np.array(
        [
            cf * ct * cp + sf * st * sp,
            sf * ct * cp - cf * st * sp,
            cf * st * cp + sf * ct * sp,
            cf * ct * sp - sf * st * cp,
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


@dataclass(frozen=True)
class LatticeOptions:
    """The vortex lattice of a flight and how the kernel solves it.

    Attributes:
        mode: ``"quasi-steady"`` (the circulation follows the instantaneous
            boundary condition), ``"quasi-unsteady"`` (plus the unsteady
            pressure term rho A n d(dphi)/dt from the time derivative of the
            linear system, its part in the body accelerations an apparent
            mass solved with them) or ``"unsteady"`` (ring vortices and a
            wake shed into the air once per step, the wake a state of the
            flight: RK4 at a fixed step only; ``reuse``, ``shape_tolerance``
            and the interpolation do not apply).
        reuse: keep the factored lattice while the shape stays put and
            superpose unit solutions, refit it when the shape moves (default);
            False poses, assembles, factors and solves the lattice at every
            evaluation (the baseline of the benchmarks).
        shape_tolerance: joint motion (rad, or m for prismatic joints) below
            which the shape counts as unchanged (panels moved by about that
            times their distance from the joints); 0 reuses the lattice only
            for a bitwise-equal q.
        interpolate: interpolate shapes between exact solutions of the
            lattice (with ``reuse``). Joints moving in proportion (commanded
            together through identical actuators) follow a straight path in
            joint space: along it, the lattice is solved exactly at Chebyshev
            points of segments whose length adapts so that the interpolant's
            estimated error stays below 1e-12 of each quantity. A settling
            shape off such a path gets a quadratic through a stencil of exact
            shapes about it (quasi-steady only: the quasi-unsteady lattice
            solves such shapes exactly). False solves every new shape exactly.
        interpolation_step: step (rad, or m) of the settling stencil: built
            once the joints' estimated remaining travel is below half of it
            (error of order step^3); 0 for no stencil.
        wake: the shed wake of ``"unsteady"`` (:class:`~morphwing.WakeOptions`;
            default a prescribed wake, coarsened with distance).
    """

    mode: str = "quasi-steady"
    reuse: bool = True
    shape_tolerance: float = 1e-12
    interpolate: bool = True
    interpolation_step: float = 1e-4
    wake: WakeOptions | None = None

    def __post_init__(self) -> None:
        if self.mode not in ("quasi-steady", "quasi-unsteady", "unsteady"):
            raise InputError(
                f"mode = {self.mode!r} is invalid: a lattice is 'quasi-steady', 'quasi-unsteady' or "
                "'unsteady'"
            )
        if self.wake is not None and not isinstance(self.wake, WakeOptions):
            raise InputError(f"wake = {self.wake!r} is invalid: give a morphwing.WakeOptions")
        for name in ("shape_tolerance", "interpolation_step"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0.0):
                raise InputError(f"{name} = {value!r} is invalid: it must be a finite number >= 0")


def lattice_options(aero: str | LatticeOptions) -> LatticeOptions | None:
    """The lattice of an ``aero`` argument (None for the vacuum)."""
    if isinstance(aero, LatticeOptions):
        return aero
    if aero == "none":
        return None
    if aero not in FLIGHT_AERO_MODES:
        raise InputError(f"aero = {aero!r} is invalid: choose one of {', '.join(FLIGHT_AERO_MODES)}")
    return LatticeOptions(mode=aero)


def record_slices(n_joints: int) -> list[tuple[str, slice]]:
    """``(name, slice)`` of each entry of a kernel record with the joint
    loads (``_core.FlightKernel.record_fields``), for ``n_joints`` joints."""
    out, start = [], 0
    for name, size in _core.FlightKernel.record_fields(n_joints, True):
        out.append((name, slice(start, start + size)))
        start += size
    return out


def flight_kernel(
    aircraft: Aircraft,
    lattice: LatticeOptions | None,
    *,
    gravity: bool = True,
    hessian: bool = True,
    dt: float | None = None,
    steps: int = 0,
):
    """The Rust flight kernel (``_core.FlightKernel``) of ``aircraft``: its
    compiled model, its panels at q = 0 with their strips and bodies (if
    ``lattice``), drag area, reference point and thrust line; an unsteady
    lattice also needs the flight's fixed step ``dt`` (s) and its number of
    ``steps``."""
    ac = aircraft
    kw: dict = {"aero": "none"}
    if lattice is not None and lattice.mode == "unsteady":
        check_unsteady_surfaces(aircraft)
        if dt is None or not (math.isfinite(dt) and dt > 0.0):
            raise InputError(
                f"dt = {dt!r} is invalid: the unsteady lattice sheds one wake row per step of a fixed-step "
                "flight and needs that step, > 0 s"
            )
        wake = lattice.wake or WakeOptions()
        if wake.max_rows == 1:
            raise InputError(
                "wake.max_rows = 1 is invalid in a flight: keep 0 (every row) or at least 2 rows per strip"
            )
        step = float(dt) if wake.step is None else float(wake.step)
        multiple = step / float(dt)
        if abs(multiple - round(multiple)) > 1e-6 or round(multiple) < 1:
            raise InputError(
                f"wake.step = {wake.step!r} is invalid: the wake's step must be a whole multiple of the "
                f"flight's step dt = {dt:g} s"
            )
        unsteady = dict(
            dt=step,
            steps=math.ceil(steps / round(multiple)),
            wake_free=wake.free,
            wake_core_radius=wake_core_radius(aircraft, wake),
            wake_max_rows=wake.max_rows,
            wake_coarsen=float(wake.coarsen),
        )
    if lattice is not None:
        kw = {
            "corners": np.ascontiguousarray(ac.panel_corners(np.zeros(len(ac.joint_names))), dtype=float),
            "strips": ac.strip_of_panel(),
            "panel_body": ac.body_of_panel(),
            "aero": lattice.mode,
            "reuse": lattice.reuse,
            "shape_tolerance": lattice.shape_tolerance,
            "interpolate": lattice.interpolate,
            "interpolation_step": lattice.interpolation_step,
            "drag_area": ac.drag.cd0 * ac.reference.area + ac.drag.fuselage_area,
            "incidence": ac.panel_incidence(),
            "placement": ac.panel_placement(),
            "components": ac.panel_components(),
            "no_wake": ac.panel_no_wake(),
            "chord_legs": ac.panel_chord_legs(),
        }
        if lattice.mode == "unsteady":
            for key in ("placement", "components", "no_wake"):
                kw.pop(key)  # refused above when given
            kw.pop("chord_legs")  # the rings follow the panels whatever the legs
            kw.update(unsteady)
    if ac.thrust is not None:
        kw["thrust_point"] = [float(v) for v in ac.thrust.point]
        kw["thrust_direction"] = [float(v) for v in ac.thrust.direction]
    return _core.FlightKernel(
        ac.compile(),
        gravity=bool(gravity),
        hessian=bool(hessian),
        reference_point=[float(v) for v in ac.reference.point],
        **kw,
    )


def _takes_state(fn: Callable) -> bool:
    """Whether a command callable takes (t, state) rather than (t)."""
    try:
        params = [
            p
            for p in inspect.signature(fn).parameters.values()
            if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD) and p.default is p.empty
        ]
    except (TypeError, ValueError):
        return False
    return len(params) >= 2


#: A servo joint moving slower than this (rad/s, or m/s) is held by its
#: motor (the motor model's driving branch), whatever the sign of the rate's
#: round-off.
HOLDING_RATE = 1e-9


class FlightModel:
    """The state derivative of an aircraft whose joints follow their actuators.

    Args:
        aircraft: the aircraft; every joint needs an ``[[actuator]]``.
        commands: joint commands q_c(t) or q_c(t, state) (default: hold q0).
        aero: ``"none"`` (vacuum), ``"quasi-steady"``, ``"quasi-unsteady"``,
            or :class:`LatticeOptions`.
        gravity: include gravity (m g_b at the CM).
        thrust: thrust magnitude, N: a constant or a callable of t (needs
            ``aircraft.thrust``; 0 for none).
        density: air density, kg/m^3; None (default) takes the ISA density at
            the current altitude.
        loads: further external loads (t, state, q, qdot) -> (force N,
            moment about O N m), body axes.
        omega_scale: multiplies every actuator's natural frequency (the
            bandwidth studies of the paper's Figs. 10-11).
        dt, steps: the fixed step (s) and number of steps of the flight, for
            ``aero="unsteady"`` (its wake sheds one row per accepted step,
            :meth:`advance`).
        hessian: False drops the second-order geometric terms of the element
            accelerations v'dot (so of F1 and M4), the paper's first-order
            approximation (its Eq. 34); the default keeps them (exact).
    """

    def __init__(
        self,
        aircraft: Aircraft,
        commands: CommandFn | None = None,
        *,
        aero: str | LatticeOptions = "none",
        gravity: bool = True,
        thrust: float | Callable[[float], float] = 0.0,
        density: float | None = None,
        loads: LoadsFn | None = None,
        omega_scale: float = 1.0,
        hessian: bool = True,
        dt: float | None = None,
        steps: int = 0,
    ) -> None:
        self.aircraft = aircraft
        self.hessian = bool(hessian)
        self.model = aircraft.compile()
        names = aircraft.joint_names
        act = {a.joint: a for a in aircraft.actuators}
        missing = [n for n in names if n not in act]
        if missing:
            raise ConfigError(
                f"actuator: joints {missing} have no [[actuator]]; every joint needs one to fly"
            )
        if not (math.isfinite(omega_scale) and omega_scale > 0.0):
            raise InputError(f"omega_scale = {omega_scale!r} is invalid: it must be a finite number > 0")
        #: Load-driven joints (docs/physics.md section 8): their motion is solved
        #: from their drives' forces; the actuator law's arrays carry 1 there.
        self.driven = np.array([act[n].driven for n in names], dtype=bool)
        self.has_driven = bool(self.driven.any())
        self.omega_n = np.array([1.0 if act[n].driven else act[n].omega for n in names]) * omega_scale
        self.zeta = np.array([1.0 if act[n].driven else act[n].zeta for n in names])
        drives = [act[n] for n in names]
        self._stiffness = np.array([a.stiffness or 0.0 for a in drives])
        self._damping = np.array([a.damping for a in drives])
        self._rest = np.array(
            [
                a.rest_si() if a.rest_si() is not None else q0_
                for a, q0_ in zip(drives, aircraft.q0, strict=True)
            ]
        )
        #: Each load-driven joint's rotor inertia reflected through its gear,
        #: N^2 J_r: kg m^2 (kg for a prismatic joint); 0 on the prescribed ones.
        self.drive_inertia = np.array(
            [a.rotor_inertia * a.gear_ratio**2 if a.driven else 0.0 for a in drives]
        )
        self.servo = np.array([a.kind == "servo" for a in drives], dtype=bool)
        self._motors = [(j, a) for j, a in enumerate(drives) if a.kind == "servo" and a.torque_constant]
        self._kp, self._kd = np.zeros(len(names)), np.zeros(len(names))
        self._torque_max = np.full(len(names), np.inf)
        self._speed_max = np.full(len(names), np.inf)
        if self.servo.any():
            own = joint_inertias(aircraft)
            for j, a in enumerate(drives):
                if a.kind != "servo":
                    continue
                if a.kp is not None:
                    self._kp[j], self._kd[j] = a.kp, a.kd
                else:  # the loop's bandwidth on the joint's own inertia and its rotor's
                    w = a.omega * omega_scale  # type: ignore[operator]
                    inertia = own[j] + self.drive_inertia[j]
                    self._kp[j], self._kd[j] = w * w * inertia, 2.0 * a.zeta * w * inertia  # type: ignore[operator]
                self._torque_max[j] = a.torque_max  # type: ignore[assignment]
                if a.speed_max is not None:
                    self._speed_max[j] = a.speed_max
        self.q_min, self.q_max = aircraft.joint_limits()
        self.rate_max = aircraft.joint_rate_limits()
        self.layout = StateLayout(len(names))
        q0 = aircraft.q0
        self.commands: CommandFn = commands if commands is not None else (lambda t: q0)
        self.commands_take_state = _takes_state(self.commands)
        #: The lattice and how it is solved (None: the vacuum).
        self.lattice = lattice_options(aero)
        self.aero_mode = "none" if self.lattice is None else self.lattice.mode
        if callable(thrust):
            self.thrust_fn: Callable[[float], float] = thrust
        else:
            value = float(thrust)
            if not math.isfinite(value):
                raise InputError(f"thrust = {thrust!r} is invalid: it must be a finite number of N")
            self.thrust_fn = lambda t, value=value: value
        self.has_thrust = callable(thrust) or float(thrust) != 0.0
        if self.has_thrust and aircraft.thrust is None:
            raise ConfigError("thrust: this aircraft declares no [thrust] (point and direction)")
        if density is not None and not (math.isfinite(density) and density >= 0.0):
            raise InputError(f"density = {density!r} is invalid: it must be a finite number >= 0 kg/m^3")
        self.density = density
        self.loads = loads
        self.gravity = gravity
        self.actuators = _core.Actuators(
            np.ascontiguousarray(self.omega_n, dtype=float),
            np.ascontiguousarray(self.zeta, dtype=float),
            np.ascontiguousarray(self.q_min, dtype=float),
            np.ascontiguousarray(self.q_max, dtype=float),
            np.ascontiguousarray(self.rate_max, dtype=float),
        )
        self.limited = bool(
            np.isfinite(self.q_min).any() or np.isfinite(self.q_max).any() or np.isfinite(self.rate_max).any()
        )
        #: Whether a joint has a finite rate limit (whose engagement the RK4 runner locates).
        self.rate_limited = bool(np.isfinite(self.rate_max).any())
        self._last_command: tuple[CommandFn, float, float, Vector] | None = None
        self._needs_air = bool(
            self.lattice is not None or self.aircraft.drag.cd0 or self.aircraft.drag.fuselage_area
        )
        if self.has_driven and self.aero_mode == "unsteady":
            names_d = [n for n, d in zip(names, self.driven, strict=True) if d]
            raise InputError(
                f"aero = 'unsteady' with load-driven joints ({', '.join(names_d)}): they fly on the "
                "quasi-steady or quasi-unsteady lattice (or none)"
            )
        #: The Rust state derivative (``_core.FlightKernel``), every mode.
        self.kernel = flight_kernel(
            aircraft, self.lattice, gravity=gravity, hessian=self.hessian, dt=dt, steps=steps
        )

    def command(self, t: float, x: Vector) -> Vector:
        """The joint command q_c at (t, x), clipped to the angle limits (a
        command of time alone is evaluated once per distinct t in a row, or
        once per interval over which it says it is constant)."""
        if not self.commands_take_state:
            last = self._last_command
            if last is not None and last[0] is self.commands and (last[1] <= t < last[2] or t == last[1]):
                return last[3]
        qc = self.commands(t, x) if self.commands_take_state else self.commands(t)
        qc = np.asarray(qc, dtype=float)
        if qc.shape != (self.layout.n_joints,):
            raise InputError(
                f"commands returned shape {qc.shape} at t = {t:g} s; expected one value per joint "
                f"({', '.join(self.aircraft.joint_names)})"
            )
        if self.limited:
            qc = np.minimum(np.maximum(qc, self.q_min), self.q_max)
        if not self.commands_take_state:
            # Commands that say where they stay constant (a maneuver's) are
            # evaluated once per constant interval, others once per t.
            interval = getattr(self.commands, "constant_interval", None)
            span = interval(t) if interval is not None else None
            lo, hi = span if span is not None else (t, t)
            self._last_command = (self.commands, lo, hi, qc)
        return qc

    def constant_command(self, t: float, dt: float) -> Vector | None:
        """The command q_c (rad or m, one per joint) over the step [t, t +
        dt] (s) of a command of time alone that says it stays constant there
        (a maneuver's between its events), else None."""
        if self.commands_take_state:
            return None
        qc = self.command(t, None)  # type: ignore[arg-type]
        last = self._last_command
        if last is None or last[0] is not self.commands or not (last[1] <= t and t + dt < last[2]):
            return None
        return qc

    def joint_accelerations(self, t: float, q: Vector, qdot: Vector, x: Vector | None = None) -> Vector:
        """qddot = -2 zeta w qdot - w^2 (q - q_c(t)) (docs/physics.md section 4), with
        the angle and rate limits enforced."""
        qc = self.command(t, x) if self.commands_take_state else self.command(t, None)  # type: ignore[arg-type]
        return self.actuator_accelerations(q, qdot, qc)

    def law_accelerations(self, t: float, q: Vector, qdot: Vector) -> Vector:
        """The actuator law -2 zeta w qdot - w^2 (q - q_c(t)) without the
        rate and angle limits (commands of time alone): the left limit of
        the joint accelerations at the instant a rate limit engages."""
        qc = self.command(t, None)  # type: ignore[arg-type]
        return -2.0 * self.zeta * self.omega_n * qdot - self.omega_n**2 * (q - qc)

    def actuator_accelerations(self, q: Vector, qdot: Vector, qc: Vector) -> Vector:
        """The actuator law at command ``qc`` (clipped to the angle limits):
        no acceleration beyond the rate limit or outward at an angle limit
        (``_core.Actuators``)."""
        return self.actuators.accelerations(q, qdot, qc)

    def _limit(self, q: Vector, qd: Vector) -> tuple[Vector, Vector]:
        """(q, qdot) inside the joint limits (``_core.Actuators.limit``): the
        rate clipped, an outward rate at an angle limit zeroed, the angle
        clipped."""
        if not self.limited:
            return q, qd
        return self.actuators.limit(np.ascontiguousarray(q), np.ascontiguousarray(qd))

    def project(self, x: Vector) -> Vector:
        """Keep a state inside the joint limits (after an integration step):
        the angle clipped, an outward rate at a limit zeroed, the rate clipped."""
        lay = self.layout
        x[lay.q], x[lay.qdot] = self._limit(x[lay.q], x[lay.qdot])
        return x

    def air_density(self, x: Vector) -> float:
        """Density at the state's altitude (ISA), or the constant given."""
        if self.density is not None:
            return self.density
        return isa_density(-float(x[2]))

    def derivative(self, t: float, x: Vector) -> Vector:
        """The state derivative alone (for ODE solvers)."""
        lay = self.layout
        return self.derivative_at(t, x, self.joint_accelerations(t, x[lay.q], x[lay.qdot], x))

    def _external(self, t: float, x: Vector) -> tuple[float, float, Vector | None, Vector | None]:
        """Density, thrust and the further loads at (t, x), for the kernel."""
        rho = self.air_density(x) if self._needs_air else 0.0
        thrust = float(self.thrust_fn(t)) if self.has_thrust else 0.0
        if self.loads is None:
            return rho, thrust, None, None
        lay = self.layout
        fu, mu = self.loads(t, x, x[lay.q], x[lay.qdot])
        return rho, thrust, np.asarray(fu, dtype=float), np.asarray(mu, dtype=float)

    def drive_forces(self, t: float, x: Vector) -> Vector:
        """The load-driven joints' drive forces at (t, x), N m (N): a servo's
        kp (q_c - q) - kd qdot within its torque limit, less where it drives
        along its torque-speed line (full while it brakes); a spring's
        -stiffness (q - rest) - damping qdot; 0 for a free hinge (and on the
        prescribed joints)."""
        lay = self.layout
        q, qd = x[lay.q], x[lay.qdot]
        qc = None
        if self.servo.any():
            qc = self.command(t, x) if self.commands_take_state else self.command(t, None)  # type: ignore[arg-type]
        return self.drive_law(q, qd, qc)[0]

    def drive_law(self, q: Vector, qdot: Vector, q_command: Vector | None) -> tuple[Vector, Vector]:
        """``(tau, saturated)`` of the drives at joint coordinates, rates and
        commands of any shape (..., n_joints): the drive forces of
        :meth:`drive_forces` (0 on the prescribed joints) and where a servo's
        loop asks for more than its torque limit or torque-speed line gives
        (the torque clipped there)."""
        tau = -self._stiffness * (q - self._rest) - self._damping * qdot
        saturated = np.zeros(np.shape(tau), dtype=bool)
        if self.servo.any():
            loop = self._kp * (q_command - q) - self._kd * qdot
            driving = loop * qdot > 0.0
            avail = np.where(
                driving,
                self._torque_max * np.maximum(0.0, 1.0 - np.abs(qdot) / self._speed_max),
                self._torque_max,
            )
            saturated = self.servo & (np.abs(loop) > avail)
            tau = np.where(self.servo, np.clip(loop, -avail, avail), tau)
        return np.where(self.driven, tau, 0.0), saturated

    def electrical(self, qdot: Vector, qddot: Vector, moment: Vector) -> tuple[Vector, Vector]:
        """``(current, power)`` (n, n_joints) of the servo motors along a
        record (``qdot``, ``qddot``, ``joint_moment`` Q, each (n, n_joints)),
        NaN on joints without a motor model (docs/physics.md section 8). The
        motor's torque is the load through its gear, tau_m = Q / (N eta)
        while it drives the joint (Q qdot >= 0) and Q eta / N while the
        joint drives it, plus its rotor's J_r N qddot; its current tau_m /
        K_t and its electrical power I^2 R + tau_m N qdot, clipped at 0
        without regeneration. A joint at rest (|qdot| below
        :data:`HOLDING_RATE`) is held by its motor: the rate's round-off does
        not switch the gear's efficiency."""
        shape = np.shape(moment)
        current, power = np.full(shape, np.nan), np.full(shape, np.nan)
        for j, a in self._motors:
            n, eta = a.gear_ratio, a.efficiency
            q_load = moment[:, j]
            drives = (q_load * qdot[:, j] >= 0.0) | (np.abs(qdot[:, j]) < HOLDING_RATE)
            tau_m = np.where(drives, q_load / (n * eta), q_load * eta / n) + a.rotor_inertia * n * qddot[:, j]
            i = tau_m / a.torque_constant  # type: ignore[operator]
            p = i * i * a.resistance + tau_m * n * qdot[:, j]
            current[:, j] = i
            power[:, j] = p if a.regeneration else np.maximum(p, 0.0)
        return current, power

    def drive_arguments(self, t: float, x: Vector) -> dict:
        """The kernel's keyword arguments for the load-driven joints at (t,
        x) (``driven``, ``drive_force``, ``drive_inertia``; none without such
        joints)."""
        if not self.has_driven:
            return {}
        force = self.drive_forces(t, x)
        return {"driven": self.driven, "drive_force": force, "drive_inertia": self.drive_inertia}

    def derivative_at(self, t: float, x: Vector, qddot: Vector) -> Vector:
        """The state derivative at (t, x) with the joint accelerations given
        (the load-driven joints' solved: they are the derivative's)."""
        rho, thrust, fu, mu = self._external(t, x)
        return self.kernel.derivative(x, qddot, rho, thrust, fu, mu, **self.drive_arguments(t, x))

    def record(self, t: float, x: Vector, qddot: Vector) -> tuple[Vector, Vector, float]:
        """``(dx, record, density)`` from the kernel, the record holding the
        accelerations, F1..F4, M1..M4, the external loads and the
        generalized actuator forces (``_core.FlightKernel.record_fields``);
        the load-driven joints' accelerations are ``dx``'s."""
        rho, thrust, fu, mu = self._external(t, x)
        drives = self.drive_arguments(t, x)
        dx, rec = self.kernel.evaluate(x, qddot, rho, thrust, fu, mu, joint_loads=True, **drives)
        return dx, rec, rho

    def record_at(
        self, t: float, x: Vector, qddot: Vector, accelerations: Vector
    ) -> tuple[Vector, Vector, float]:
        """:meth:`record` with the body accelerations (Vdot_f, omegadot) (6,)
        given instead of solved: the loads of a prescribed motion."""
        rho, thrust, fu, mu = self._external(t, x)
        acc = [float(a) for a in np.asarray(accelerations, dtype=float).reshape(6)]
        dx, rec = self.kernel.loads_at(x, qddot, acc, rho, thrust, fu, mu)
        return dx, rec, rho

    def advance(self, t: float, x: Vector, qddot: Vector) -> None:
        """Tell the aerodynamics that the step to (t, x) was accepted (the
        unsteady lattice sheds its wake; the other models have no state)."""
        self.kernel.advance(t, x, qddot, self.air_density(x) if self._needs_air else 0.0)

    def record_fields(self) -> list[tuple[str, slice]]:
        """``(name, slice)`` of each entry of a record (:meth:`record`)."""
        return record_slices(self.layout.n_joints)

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


def joint_inertias(aircraft: Aircraft, q: Vector | None = None) -> Vector:
    """Each joint's own inertia at ``q`` (default q0), the base and the other
    joints held: sum_e m_e |dr_e/dq_j|^2, kg m^2 (kg for a prismatic
    joint), the diagonal of docs/physics.md section 8's M_q."""
    model = aircraft.compile()
    qv = np.ascontiguousarray(aircraft.q0 if q is None else q, dtype=float)
    nj = qv.size
    by_name = {b.name: b for b in aircraft.bodies}
    masses = np.concatenate([by_name[n].mass_elements()[:, 0] for n in aircraft.body_order])
    out = np.empty(nj)
    for j in range(nj):
        unit = np.zeros(nj)
        unit[j] = 1.0
        vel = model.element_kinematics(qv, unit, np.zeros(nj))[3]
        out[j] = float(np.sum(masses * np.einsum("ei,ei->e", vel, vel)))
    return out


def inertial_momenta(flight: FlightModel, x: Vector, t: float = 0.0) -> tuple[Vector, Vector]:
    """Inertial linear momentum (kg m/s) and angular momentum about the system
    CM (kg m^2/s), both in NED axes, at state x (docs/physics.md section 6)."""
    lay = flight.layout
    q, qd = x[lay.q], x[lay.qdot]
    qdd = flight.joint_accelerations(t, q, qd)
    s = flight.model.mass_sums(np.ascontiguousarray(q), np.ascontiguousarray(qd), qdd)
    c = quaternion_to_matrix(x[lay.attitude])
    v, w = x[lay.velocity_body], x[lay.omega_body]
    m, md, mdr = s["mass"], s["first_moment"], s["first_moment_rate"]
    p_b = m * v + cross(w, md) + mdr
    h_o = s["inertia"] @ w + s["relative_angular_momentum"] + cross(md, v)
    d = md / m
    h_cm = h_o - cross(d, p_b)  # H_cm = H_O - r_cm x p
    return c @ p_b, c @ h_cm


__all__ = [
    "AERO_MODES",
    "FlightModel",
    "LatticeOptions",
    "StateLayout",
    "euler_to_quaternion",
    "inertial_momenta",
    "quaternion_rate",
    "quaternion_to_euler",
    "quaternion_to_matrix",
]
