"""Simulate a morphing aircraft in flight: :func:`simulate`.

The run starts from trimmed level flight (``trim``) or a given state
(``initial``), follows a maneuver's joint commands through the actuators, and
records every state and every load at each output time into a
:class:`~morphwing.simulation.SimulationResult`.

Integration (``method``):

- ``"rk4"`` (default): classical fourth-order Runge-Kutta at a fixed step
  ``dt``; after each step the quaternion is renormalized and the joint limits
  applied. The step must resolve the fastest dynamics: the actuators
  (natural frequency w up to ~10-20 rad/s, so w dt <= 0.1-0.2 keeps RK4's
  error small) and the short-period mode; ``dt = 5 ms`` is the default (the
  shipped maneuvers take 10 ms, converged to 1.3e-7 of the joint moments) and
  a step command at a multiple of dt is met by the step boundary (the last
  stage takes the command's left limit), so RK4 keeps its fourth order
  across it; put command times on the grid. With commands of time alone
  the step is partitioned (the joints' own RK4 step, the flight's midpoint
  stages at their cubic-Hermite midpoint: ``morphwing.integrate.rk4_step``), so the
  shape changes twice per step, not four times; the step keeps RK4's
  fourth order (``tests/integration/test_kernel.py``). A step in which a
  joint's rate limit engages is split at that instant (its acceleration
  drops to zero there), which is recorded twice, just before and just after
  the drop (the loads jump there: a rate-limited motion's peaks).
- any :func:`scipy.integrate.solve_ivp` method (``"RK45"``, ``"DOP853"``,
  ``"Radau"``, ...): adaptive steps to ``rtol``/``atol``, dense output
  sampled at the output times, quaternion renormalized at the samples. The
  joint limits act through the saturated actuator accelerations only (no
  projection between steps); a step command's discontinuity is crossed by the
  step-size control, so adaptive runs of step maneuvers cost more steps
  around each step.

A run that fails (NaN, divergence, leaving the lattice's range of angle of
attack, an error from the core) stops; with ``raise_on_failure`` (default) a
:class:`~morphwing.errors.SimulationError` carries the time, the reason and
the result up to that time, otherwise the result is returned with
``status = "failed"``.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..aero.unsteady import check_flight_wake_step, largest_flight_wake_step, strip_chords
from ..description.aircraft import FLIGHT_AERO_MODES, Aircraft
from ..description.commands import JointCommands
from ..errors import InputError, MorphwingError, MorphwingWarning, SimulationError
from ..flight.model import FlightModel, LatticeOptions
from ..flight.stability import linearize
from ..flight.trim import ALPHA_LIMIT_DEG, TrimResult
from ..flight.trim import trim as trim_aircraft
from ..integrate.rk4 import rk4_stable_step
from ..integrate.runners import INTEGRATORS
from ..io.maneuver import Maneuver, TrimSpec, as_maneuver
from .recorder import Recorder
from .result import SimulationResult

Vector = NDArray[np.float64]

#: The default spacing of the recorded times, s: 10 ms resolves the
#: actuators (natural frequency 10 rad/s on the shipped aircraft: 63 samples
#: per period) and the faster flight modes, and keeps a 60-s run's NetCDF at
#: a few MB. The shipped maneuvers step at 10 ms, so every step is recorded
#: (and the instants where a rate limit engages, twice); against a record
#: every 2.5 ms, for ``flatten`` the peak |Q_j| is the same (it falls on a
#: command instant, an output time), the peak |P_j| within 0.6 % and the
#: energies within 0.2 % (``docs/outputs.md``).
OUTPUT_DT = 0.01

_INITIAL_KEYS = ("attitude", "velocity_body", "omega_body", "q", "qdot", "position_ned", "altitude")


def _resolve_trim(
    trim: Any, maneuver: Maneuver | None, initial: Mapping | None
) -> TrimSpec | TrimResult | None:
    if trim is False:
        return None
    if isinstance(trim, TrimResult | TrimSpec):
        return trim
    if isinstance(trim, Mapping):
        unknown = sorted(set(trim) - {"speed", "altitude"})
        if unknown or "speed" not in trim:
            raise InputError(
                f"trim = {dict(trim)!r} is invalid: give speed (m/s) and optionally altitude (m)"
            )
        return TrimSpec(float(trim["speed"]), float(trim.get("altitude", 0.0)))
    if trim is None or trim is True:
        if maneuver is not None and maneuver.trim is not None and (initial is None or trim is True):
            return maneuver.trim
        if trim is True:
            raise InputError("trim = True needs a maneuver with a [trim] table (speed, altitude)")
        return None
    raise InputError(
        f"trim = {trim!r} is invalid: give True, False, a TrimResult or {{'speed':, 'altitude':}}"
    )


#: The largest omega dt (of the fastest actuator) a fixed-step run takes
#: without a warning: 12.6 steps per 2 pi / omega.
COARSE_OMEGA_DT = 0.5


def _check_step(aircraft: Aircraft, dt: float, omega_scale: float) -> None:
    """Refuse a fixed RK4 step at which an actuator's own dynamics are
    unstable (the run cannot be trusted from its first step), and warn of
    one that resolves the fastest actuator coarsely (the run goes on)."""
    # (the ideal actuators' laws; a load-driven joint's own frequency comes
    # out of the equations of motion)
    acts = [a for a in aircraft.actuators if a.joint in aircraft.joint_names and not a.driven]
    if not acts:
        return
    for a in acts:
        omega = a.omega * omega_scale
        h = rk4_stable_step(omega, a.zeta)
        if dt > h:
            raise InputError(
                f"dt = {dt:g} s is too large: RK4 is unstable for the actuator of joint {a.joint!r} "
                f"(omega {omega:g} rad/s, zeta {a.zeta:g}) above dt = {h:.4g} s; take dt <= "
                f"{COARSE_OMEGA_DT / omega:.3g} s to resolve it (the shipped maneuvers use 0.01 s)"
            )
    fastest = max(acts, key=lambda a: a.omega)
    omega = fastest.omega * omega_scale
    if omega * dt > COARSE_OMEGA_DT:
        warnings.warn(
            f"dt = {dt:g} s resolves the actuator of joint {fastest.joint!r} (omega {omega:g} rad/s) with "
            f"{2 * math.pi / (omega * dt):.1f} steps per 2 pi / omega; its loads and power are coarse: "
            f"take dt <= {COARSE_OMEGA_DT / omega:.3g} s",
            MorphwingWarning,
            stacklevel=3,
        )


def _fastest_mode(
    aircraft: Aircraft, start: Any, omega_scale: float, alpha_limit_deg: float
) -> tuple[float, str] | None:
    """The largest |eigenvalue| (1/s) of the aircraft linearized on the
    quasi-steady lattice at ``start`` (a ``TrimSpec``: the quasi-steady
    trim there; a ``TrimResult`` or a state mapping: that state), its
    actuators' frequencies times ``omega_scale``, and that mode's name; None
    when there is no such point (no airspeed, a trim or a linearization that
    fails): the wake's rows then follow the impulsive start's rule."""
    if isinstance(start, Mapping) and not np.linalg.norm(start["velocity_body"]) > 0.0:
        return None  # no airspeed, no flight modes
    try:
        if isinstance(start, TrimSpec):
            start = trim_aircraft(aircraft, start.speed, start.altitude, alpha_limit_deg=alpha_limit_deg)
        modes = linearize(aircraft, start, omega_scale=omega_scale).modes()
    except (MorphwingError, ArithmeticError, np.linalg.LinAlgError):
        return None  # (a trim that fails fails again, on the unsteady lattice, with its own message)
    if not modes:
        return None
    fastest = max(modes, key=lambda m: abs(m.eigenvalue))
    lam = abs(fastest.eigenvalue)
    return (lam, fastest.name) if math.isfinite(lam) and lam > 0.0 else None


def _wake_attr(
    aero: str | LatticeOptions, step: float = 0.0, fastest: tuple[float, str] | None = None
) -> str:
    """How the run's wake is modelled, for its attributes: shed every
    ``step`` s against the fastest mode ``fastest``."""
    mode = aero if isinstance(aero, str) else aero.mode
    if mode != "unsteady":
        return "along -x of the body frame"
    free = isinstance(aero, LatticeOptions) and aero.wake is not None and aero.wake.free
    against = (
        f"{fastest[0] * step:.3g} rad of the fastest mode, {fastest[1]} at |lambda| {fastest[0]:.4g} 1/s"
        if fastest
        else "no mode known: rows of at most half the shortest strip chord"
    )
    return f"shed into the air every {step:g} s ({against}), " + (
        "free (moved by the induced velocity)" if free else "prescribed"
    )


def simulate(
    aircraft: Aircraft,
    maneuver: Maneuver | str | Any = None,
    *,
    t_end: float | None = None,
    dt: float | None = None,
    aero: str | LatticeOptions | None = None,
    gravity: bool = True,
    thrust: bool | float | Callable[[float], float] = True,
    trim: Any = None,
    initial: Mapping[str, Any] | None = None,
    commands: Any = None,
    method: str = "rk4",
    rtol: float = 1e-8,
    atol: float = 1e-10,
    output_dt: float | None = None,
    alpha_limit_deg: float = ALPHA_LIMIT_DEG,
    progress: bool | None = None,
    raise_on_failure: bool = True,
    hessian: bool = True,
    wake_at: Sequence[float] = (),
) -> SimulationResult:
    """Fly ``aircraft`` through ``maneuver`` and record everything.

    Args:
        maneuver: a :class:`~morphwing.io.Maneuver`, a shipped name
            (``"flatten"``, ``"flatten-slow"``, ``"turn"``), a TOML path, or
            None (hold the joints; pass ``commands`` for other schedules).
        t_end: duration, s (default: the maneuver's).
        dt: RK4 step, s (default: the maneuver's, else 0.005; with
            ``aero="unsteady"`` that step divided by the smallest whole number
            that sheds a wake row per 0.1 rad of the aircraft's fastest mode,
            linearized at the start, and rows of at most four shortest strip
            chords; half a strip chord when no mode is known:
            docs/physics.md section 5, the unsteady lattice in flight).
        aero: ``"quasi-steady"`` (default), ``"quasi-unsteady"``,
            ``"unsteady"`` (a wake shed into the air every step, RK4 only),
            ``"none"``, or :class:`~morphwing.flight.LatticeOptions` (the
            lattice's mode, how the kernel reuses it, the unsteady wake).
        gravity: include gravity.
        thrust: True: the trim thrust (0 without trim); False: none; a number
            (N) or a callable of t.
        trim: None (trim if the maneuver declares ``[trim]`` and no
            ``initial`` is given), True, False, a ``TrimResult``, or
            ``{"speed": m/s, "altitude": m}`` (with ``aero="unsteady"``,
            trimmed on the unsteady lattice's steady flight).
        initial: state overrides: ``attitude`` (scalar-first quaternion),
            ``velocity_body``, ``omega_body``, ``q``, ``qdot``,
            ``position_ned`` or ``altitude``; applied over the trim state.
        commands: joint commands replacing the maneuver's: a callable of t or
            (t, state) returning q_c, or a mapping joint -> schedule/constant.
        method: ``"rk4"`` or a ``solve_ivp`` method name.
        output_dt: spacing of the recorded times, s (default
            :data:`OUTPUT_DT`, 10 ms; for RK4 a multiple of dt, the multiple
            nearest 10 ms by default, and ``output_dt = dt`` records every
            step).
        alpha_limit_deg: stop when |alpha| exceeds this, deg.
        progress: show a progress bar (default: on a terminal).
        raise_on_failure: raise SimulationError on failure (else return the
            partial result with status "failed").
        hessian: False drops the second-order geometric terms everywhere:
            in the element accelerations of the equations of motion (F1, M4)
            and in the joint loads (the paper's Eq. 34), so that the cost of
            the approximation can be seen against an exact run.
        wake_at: with ``aero="unsteady"``, times (s) at which to keep the
            lattice and its wake (``result.wakes``, at the steps nearest
            them; ``WakeSnapshot.write_vtk`` for ParaView,
            :func:`morphwing.plotting.plot_wake` for a figure).
    """
    man = as_maneuver(maneuver) if maneuver is not None and not callable(maneuver) else None
    if maneuver is not None and callable(maneuver) and not isinstance(maneuver, Maneuver):
        commands = maneuver if commands is None else commands
    if man is not None:
        man.check(aircraft)
    t_end = float(t_end if t_end is not None else (man.t_end if man is not None else math.nan))
    if not (math.isfinite(t_end) and t_end > 0):
        raise InputError(f"t_end = {t_end!r} is invalid: give a duration > 0 s (or a maneuver that has one)")
    dt_given = dt is not None
    output_given = output_dt is not None
    dt = float(dt if dt is not None else (man.dt if man is not None and man.dt else 0.005))
    if not (math.isfinite(dt) and 0 < dt <= t_end):
        raise InputError(f"dt = {dt!r} is invalid: it must be > 0 s and <= t_end = {t_end:g} s")
    if output_dt is None:
        output_dt = dt * max(1, round(OUTPUT_DT / dt)) if method == "rk4" else OUTPUT_DT
    else:
        given = output_dt
        try:
            output_dt = float(given)
        except (TypeError, ValueError):
            output_dt = math.nan
        if not (math.isfinite(output_dt) and 0 < output_dt <= t_end):
            raise InputError(
                f"output_dt = {given!r} is invalid: it must be a number of seconds > 0 and "
                f"<= t_end = {t_end:g} s"
            )
    aero = aero if aero is not None else (man.aero if man is not None and man.aero else "quasi-steady")
    if method not in INTEGRATORS:
        raise InputError(f"method = {method!r} is invalid: choose one of {', '.join(INTEGRATORS)}")
    if not isinstance(aero, LatticeOptions) and aero not in FLIGHT_AERO_MODES:
        raise InputError(f"aero = {aero!r} is invalid: choose one of {', '.join(FLIGHT_AERO_MODES)}")
    mode = aero if isinstance(aero, str) else aero.mode
    try:
        wake_at = tuple(float(t) for t in wake_at)
    except (TypeError, ValueError):
        raise InputError(f"wake_at = {wake_at!r} is invalid: give times in seconds") from None
    if wake_at and mode != "unsteady":
        raise InputError(f"wake_at = {list(wake_at)} is invalid: only aero = 'unsteady' sheds a wake")
    outside = [t for t in wake_at if not (math.isfinite(t) and 0.0 <= t <= t_end)]
    if outside:
        raise InputError(f"wake_at: {outside} is invalid: a wake time must lie within [0, {t_end:g}] s")
    if mode == "unsteady" and method != "rk4":
        raise InputError(
            f"method = {method!r} is invalid with aero = 'unsteady': the wake sheds one row per step of a "
            "fixed-step integrator; use method = 'rk4'"
        )
    if method == "rk4":
        _check_step(aircraft, dt, man.omega_scale if man is not None else 1.0)
    if initial is not None:
        unknown = sorted(set(initial) - set(_INITIAL_KEYS))
        if unknown:
            raise InputError(f"initial: unknown keys {unknown} (known: {', '.join(_INITIAL_KEYS)})")

    # Starting state: trim, then the overrides.
    spec = _resolve_trim(trim, man, initial)
    trimmed = spec if isinstance(spec, TrimResult) else None
    stepped = False  # whether the unsteady lattice's step is chosen

    wake = aero.wake if isinstance(aero, LatticeOptions) else None
    shed_step = wake.step if wake is not None else None

    fastest: tuple[float, str] | None = None  # the start's fastest mode, for the wake's step

    def wake_step(speed: float, q: Vector, start: Any) -> None:
        """The unsteady lattice's step at ``speed``: the given one checked,
        else the maneuver's divided until its rows are short enough, against
        the fastest mode of the aircraft linearized at ``start``."""
        nonlocal dt, output_dt, stepped, fastest
        chords = strip_chords(aircraft, q)
        fastest = _fastest_mode(aircraft, start, man.omega_scale if man is not None else 1.0, alpha_limit_deg)
        if shed_step is not None:
            check_flight_wake_step(shed_step, speed, chords, fastest, name="wake.step")
            k = t_end / shed_step
            if abs(k - round(k)) > 1e-9 * max(k, 1.0):
                raise InputError(
                    f"wake.step = {shed_step:g} s is invalid: it must divide t_end = {t_end:g} s (the wake "
                    "sheds at whole multiples of it)"
                )
            if not dt_given:  # the largest step no longer than the maneuver's that divides it
                dt = shed_step / math.ceil(shed_step / dt - 1e-9)
                if not output_given:
                    output_dt = dt * max(1, round(OUTPUT_DT / dt))
        elif dt_given:
            check_flight_wake_step(dt, speed, chords, fastest)
        elif speed > 0.0:
            dt /= math.ceil(dt / largest_flight_wake_step(speed, chords, fastest and fastest[0]) - 1e-9)
            if not output_given:
                output_dt = dt * max(1, round(OUTPUT_DT / dt))
        stepped = True

    if isinstance(spec, TrimSpec):
        if mode == "unsteady":
            wake_step(spec.speed, aircraft.q0, spec)
        trimmed = trim_aircraft(
            aircraft,
            spec.speed,
            spec.altitude,
            alpha_limit_deg=alpha_limit_deg,
            **({"aero": "unsteady", "dt": shed_step or dt, "wake": wake} if mode == "unsteady" else {}),
        )
    nj = len(aircraft.joint_names)
    state: dict[str, Any] = {
        "attitude": (1.0, 0.0, 0.0, 0.0),
        "velocity_body": (0.0, 0.0, 0.0),
        "omega_body": (0.0, 0.0, 0.0),
        "q": aircraft.q0,
        "qdot": np.zeros(nj),
        "position_ned": (0.0, 0.0, 0.0),
    }
    if trimmed is not None:
        state.update(
            attitude=trimmed.attitude,
            velocity_body=trimmed.velocity_body,
            q=trimmed.q,
            position_ned=trimmed.position_ned,
        )
    for key, value in (initial or {}).items():
        if key == "altitude":
            state["position_ned"] = (0.0, 0.0, -float(value))
        else:
            state[key] = value
    for key, n in (
        ("attitude", 4),
        ("velocity_body", 3),
        ("omega_body", 3),
        ("q", nj),
        ("qdot", nj),
        ("position_ned", 3),
    ):
        arr = np.asarray(state[key], dtype=float)
        if arr.shape != (n,) or not np.all(np.isfinite(arr)):
            raise InputError(f"initial[{key!r}] = {state[key]!r} is invalid: it must be {n} finite numbers")
        if key == "attitude" and not np.linalg.norm(arr) > 0:
            raise InputError("initial['attitude'] is invalid: the quaternion must not be zero")
        state[key] = arr
    q_start = state["q"]
    if trimmed is not None and trimmed.q_command is not None and "q" not in (initial or {}):
        # a servo held off its command by the load keeps the command of the trim
        q_start = np.asarray(trimmed.q_command, dtype=float)

    # Commands and thrust.
    if commands is None:
        cmd = man.schedule(aircraft, q_start) if man is not None else (lambda t: q_start)
    elif isinstance(commands, Mapping):
        cmd = JointCommands(aircraft, commands)
    elif callable(commands):
        cmd = commands
    else:
        raise InputError(
            f"commands = {commands!r} is invalid: give a callable or a mapping joint -> schedule"
        )
    if thrust is True:
        thrust_value: float | Callable[[float], float] = trimmed.thrust if trimmed is not None else 0.0
    elif thrust is False:
        thrust_value = 0.0
    else:
        thrust_value = thrust  # type: ignore[assignment]
    if mode == "unsteady":
        speed = float(np.linalg.norm(state["velocity_body"]))
        if not stepped:
            keys = ("attitude", "velocity_body", "omega_body", "q", "qdot", "position_ned")
            start = {k: state[k] for k in keys}
            start["thrust"] = 0.0 if callable(thrust_value) else float(thrust_value)
            wake_step(speed, q_start, start)
        else:  # chosen at the trim; the state may differ from it (initial=)
            check_flight_wake_step(
                shed_step or dt,
                speed,
                strip_chords(aircraft, q_start),
                fastest,
                name="wake.step" if shed_step else "dt",
            )
    flight = FlightModel(
        aircraft,
        cmd,
        aero=aero,
        gravity=gravity,
        thrust=thrust_value,
        omega_scale=man.omega_scale if man is not None else 1.0,
        hessian=hessian,
        dt=dt if mode == "unsteady" else None,
        steps=round(t_end / dt) if mode == "unsteady" else 0,
    )
    x0 = flight.initial_state(
        **{k: state[k] for k in ("velocity_body", "omega_body", "attitude", "position_ned", "q", "qdot")}
    )
    v0 = float(np.linalg.norm(x0[flight.layout.velocity_body]))
    attrs: dict[str, Any] = {
        "aircraft": aircraft.name,
        "maneuver": man.name if man is not None else "",
        "joint_types": [aircraft.joint_types[n] for n in aircraft.joint_names],
        "aero": mode,
        "method": method,
        "dt": dt,
        "output_dt": output_dt,
        "t_end": t_end,
        "gravity": int(bool(gravity)),
        "hessian": int(bool(hessian)),
        "wake": _wake_attr(aero, shed_step or dt, fastest),
        "omega_scale": man.omega_scale if man is not None else 1.0,
        "phases": [[p.name, p.t0, p.t1] for p in man.phases] if man is not None else [],
        # the load-driven joints' drives (servo, spring, free), by joint
        "drives": {a.joint: a.kind for a in aircraft.actuators if a.driven},
        "servo_torque_max": {a.joint: a.torque_max for a in aircraft.actuators if a.kind == "servo"},
    }
    if trimmed is not None:
        attrs["trim"] = trimmed.to_dict()
    if isinstance(aero, str) and aero == "none":
        alpha_limit_deg = math.inf  # no lattice, no range of validity in alpha
    result = INTEGRATORS[method](
        flight,
        Recorder,
        x0,
        t_end,
        dt=dt,
        output_dt=output_dt,
        method=method,
        rtol=rtol,
        atol=atol,
        alpha_limit=alpha_limit_deg,
        v0=v0,
        progress=progress,
        attrs=attrs,
        **({"wake_at": wake_at} if wake_at else {}),
    )
    if result.status == "failed" and raise_on_failure:
        raise SimulationError(
            f"simulation stopped at t = {result.failure_time:.6g} s: {result.failure_reason}",
            float(result.failure_time or 0.0),
            str(result.failure_reason),
            result,
        )
    return result
